//! Laws that hold for every grasp and wrench (proptest, fixed seed): duality (the polar LP's
//! optimum equals the 1-norm LP's), equilibrium and exact-cone membership of every answer, and
//! exact scaling of `s` with the wrench.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use sfc_core::{Distributor, Grasp, Linearization, Tolerance, Wrench, verify};
use sfc_l1lp::MicroLp;
use sfc_polar::Polar;
use sfc_scenarios::generate::{self, GraspSpec, ModelKind};
use sfc_scenarios::suite::SHAPES;

fn config() -> Config {
    Config {
        cases: 96,
        rng_seed: RngSeed::Fixed(2005),
        failure_persistence: None,
        ..Config::default()
    }
}

fn grasp(seed: u64, m: usize, kind: usize, j: usize, k: usize, shape: usize) -> Grasp {
    let models = if kind == 4 {
        ModelKind::ALL.to_vec()
    } else {
        vec![ModelKind::ALL[kind]]
    };
    let shape = SHAPES[shape];
    let spec = GraspSpec {
        models,
        ..GraspSpec::new(shape, m, ModelKind::Point)
    };
    let contacts = spec.sample(&mut generate::rng(seed)).expect("valid spec");
    Grasp::new(contacts, Linearization::new(j, k).expect("valid")).expect("valid")
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn polar_equals_the_direct_lp_and_both_answers_are_valid(
        seed in 0u64..1_000_000,
        m in 2usize..12,
        kind in 0usize..5,
        j in 3usize..16,
        k in 1usize..4,
        shape in 0usize..3,
        w in prop::array::uniform6(-2.0f64..2.0),
        scale in prop::sample::select(vec![1e-6, 1.0, 1e3]),
    ) {
        let g = grasp(seed, m, kind, j, k, shape);
        let w = Wrench::from([w[0], w[1], w[2], 40.0 * w[3], 40.0 * w[4], 40.0 * w[5]]) * scale;
        let p = Polar::new(g.clone()).distribute(&w);
        let l = MicroLp::new(g.clone()).expect("builds").distribute(&w);
        match (&p, &l) {
            (Ok(p), Ok(l)) => {
                prop_assert!((p.s - l.s).abs() <= 1e-7 * p.s.max(l.s), "{} vs {}", p.s, l.s);
                prop_assert!(verify(g.contacts(), &w, p, Tolerance::default()).is_ok());
                prop_assert!(verify(g.contacts(), &w, l, Tolerance::uniform(1e-7)).is_ok());
                // s scales exactly with the wrench.
                let q = Polar::new(g.clone()).distribute(&(w * 8.0));
                prop_assert!(q.is_ok());
                if let Ok(q) = q {
                    prop_assert!((q.s - 8.0 * p.s).abs() <= 1e-9 * q.s);
                }
            }
            (Err(a), Err(b)) => prop_assert_eq!(a, b),
            _ => prop_assert!(false, "polar {:?}, microlp {:?}", p, l),
        }
    }
}
