//! Inscription for every grasp and wrench (proptest, fixed seed): the exact optimum is never
//! above the linearized one, and what the exact cones cannot balance no linearization can.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use sfc_core::{DistributeError, Distributor, Grasp, Linearization, Tolerance, Wrench, verify};
use sfc_polar::Polar;
use sfc_scenarios::generate::{self, GraspSpec, ModelKind};
use sfc_scenarios::suite::SHAPES;
use sfc_socp::{BACKENDS, SOCP_TOL, backend};

fn config() -> Config {
    Config {
        cases: 64,
        rng_seed: RngSeed::Fixed(2005),
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn exact_optimum_is_below_every_linearization(
        seed in 0u64..1_000_000,
        m in 2usize..10,
        kind in 0usize..5,
        j in 3usize..24,
        k in 1usize..5,
        w in prop::array::uniform6(-2.0f64..2.0),
    ) {
        let models = if kind == 4 { ModelKind::ALL.to_vec() } else { vec![ModelKind::ALL[kind]] };
        let spec = GraspSpec { models, ..GraspSpec::new(SHAPES[(seed % 3) as usize], m, ModelKind::Point) };
        let contacts = spec.sample(&mut generate::rng(seed)).expect("valid spec");
        let w = Wrench::from([w[0], w[1], w[2], 40.0 * w[3], 40.0 * w[4], 40.0 * w[5]]);
        let g = Grasp::new(contacts.clone(), Linearization::new(j, k).expect("valid")).expect("valid");
        let lin = Polar::new(g).distribute(&w);
        for name in BACKENDS {
            let exact = backend(name, contacts.clone(), true).expect("a backend").expect("builds").distribute(&w);
            match (&exact, &lin) {
                (Ok(e), Ok(p)) => {
                    prop_assert!(e.s <= p.s * (1.0 + 100.0 * SOCP_TOL) + 1e-12, "{name}: {} > {}", e.s, p.s);
                    prop_assert!(verify(&contacts, &w, e, Tolerance::uniform(1e-7)).is_ok());
                }
                (Ok(_), Err(DistributeError::Infeasible { .. })) => {}
                (Err(DistributeError::Infeasible { .. }), Err(DistributeError::Infeasible { .. })) => {}
                _ => prop_assert!(false, "{name}: socp {:?}, polar {:?}", exact, lin),
            }
        }
    }
}
