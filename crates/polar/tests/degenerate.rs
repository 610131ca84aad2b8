//! The polar method's own verdict on degeneracy (`Distribution::degenerate`, read off its
//! vertex) against `sfc_core::gradient::degenerate_linearized`, which decides it from the answer
//! alone (the tight columns counted again, and the forces they carry solved for by an LU
//! factorization of those six columns).

use sfc_core::gradient::{TIGHT, degenerate_linearized};
use sfc_core::{Distributor, Grasp, Linearization, Model, Wrench};
use sfc_polar::Polar;
use sfc_scenarios::generate::{self, GraspSpec, ModelKind, Shape};

/// Every optimum of `wrenches` on `grasp`: (verdicts that agree, optima, degenerate ones).
fn tally(grasp: &Grasp, wrenches: &[Wrench]) -> (usize, usize, usize) {
    let mut polar = Polar::new(grasp.clone());
    let (mut agree, mut optima, mut degenerate) = (0, 0, 0);
    for w in wrenches {
        let Ok(d) = polar.distribute(w) else {
            continue;
        };
        let u = d.dual.expect("the polar method gives its dual point");
        let own = d.degenerate.expect("the polar method gives its verdict");
        optima += 1;
        degenerate += usize::from(own);
        agree += usize::from(own == degenerate_linearized(grasp, w, &u, TIGHT));
    }
    (agree, optima, degenerate)
}

#[test]
fn the_flask_trajectory_is_judged_alike() {
    let s = sfc_scenarios::flask::scenario(301, Model::soft_linear(0.2, 0.4).expect("valid"))
        .expect("the flask");
    for (j, k) in [(10, 1), (6, 2), (4, 1)] {
        let g = Grasp::new(s.contacts.clone(), Linearization::new(j, k).expect("valid"))
            .expect("valid");
        let (agree, optima, _) = tally(&g, &s.wrenches);
        assert_eq!(optima, s.wrenches.len(), "J = {j}, K = {k}");
        assert_eq!(agree, optima, "J = {j}, K = {k}");
    }
}

#[test]
fn seeded_mixed_grasps_and_symmetric_rings_are_judged_alike() {
    let (mut agree, mut optima, mut degenerate) = (0, 0, 0);
    for seed in 0..200u64 {
        let mut rng = generate::rng(seed);
        let mut spec = GraspSpec::new(
            Shape::Sphere { radius: 40.0 },
            3 + (seed % 4) as usize,
            ModelKind::SoftElliptic,
        );
        spec.models = vec![
            ModelKind::Point,
            ModelKind::SoftLinear,
            ModelKind::SoftElliptic,
        ];
        let Ok(contacts) = spec.sample(&mut rng) else {
            continue;
        };
        let Ok(g) = Grasp::new(contacts, Linearization::new(6, 2).expect("valid")) else {
            continue;
        };
        let wrenches = generate::wrenches(&mut rng, 8, 5.0, 100.0);
        let (a, o, d) = tally(&g, &wrenches);
        (agree, optima, degenerate) = (agree + a, optima + o, degenerate + d);
    }
    // Symmetric grasps, whose optima are often degenerate (non-simplicial faces).
    for m in [2, 3, 4, 6] {
        let contacts = generate::ring(m, 30.0, 0.0, Model::soft_linear(0.5, 0.5).expect("valid"))
            .expect("valid");
        let g = Grasp::new(contacts, Linearization::new(4, 1).expect("valid")).expect("valid");
        let wrenches = [
            Wrench::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
            Wrench::new(1.0, 0.0, 0.0, 0.0, 0.0, 20.0),
            Wrench::new(0.3, -0.2, 0.5, 4.0, -2.0, 1.0),
        ];
        let (a, o, d) = tally(&g, &wrenches);
        (agree, optima, degenerate) = (agree + a, optima + o, degenerate + d);
    }
    assert!(optima >= 1_000, "{optima} optima");
    assert!(
        degenerate > 0 && degenerate < optima,
        "{degenerate} of {optima}"
    );
    assert_eq!(agree, optima, "{degenerate} degenerate");
}
