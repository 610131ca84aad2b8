//! The paper's Step 4 (eq. 20) fails on non-simplicial faces; the corrected method does not.

mod common;

use sfc_core::{Distributor, Grasp, Linearization, Model, Tolerance, VerifyError, Wrench, verify};
use sfc_polar::{Polar, Step4};
use sfc_scenarios::generate;

/// Four hard fingers on a ring, J = 4: the face of Q that the optimum touches holds four
/// primitive wrenches of rank three, so W_1^+ spreads lambda over all four, one of them negative.
fn ring_of_four() -> (Grasp, Wrench) {
    let contacts = generate::ring(4, 30.0, 0.0, Model::point(0.5).expect("valid")).expect("valid");
    let g = Grasp::new(contacts, Linearization::new(4, 1).expect("valid")).expect("valid");
    (g, Wrench::new(1.0, 0.0, 0.0, 0.0, 0.0, 20.0))
}

#[test]
fn paper_step4_gives_a_negative_coefficient_and_the_correction_repairs_it() {
    let (g, w) = ring_of_four();
    let reference = common::reference_s(&g, &w)
        .expect("reference solves")
        .expect("balanceable");

    let mut paper = Polar::new(g.clone()).step4(Step4::Paper);
    let d = paper.distribute(&w).expect("balanceable");
    assert_eq!(d.counters.step4_corrections, 1);
    // Eq. (20) as written leaves the cone: a negative normal force.
    match verify(g.contacts(), &w, &d, Tolerance::default()) {
        Err(VerifyError::Cone { force, .. }) => assert!(force[0] < -1e-3, "{force:?}"),
        other => panic!("expected the paper's Step 4 to leave the cone, got {other:?}"),
    }

    let mut fixed = Polar::new(g.clone());
    let d = fixed.distribute(&w).expect("balanceable");
    assert_eq!(d.counters.step4_corrections, 1);
    verify(g.contacts(), &w, &d, Tolerance::default()).expect("corrected forces pass");
    assert!(
        (d.s - reference).abs() <= 1e-9 * reference,
        "{} vs {reference}",
        d.s
    );
}

#[test]
fn simplicial_faces_need_no_correction() {
    // The paper's example: J = 10, K = 1, every point of the trajectory.
    let s = sfc_scenarios::flask::scenario(301, Model::soft_linear(0.2, 0.4).expect("valid"))
        .expect("valid");
    let g = Grasp::new(
        s.contacts.clone(),
        Linearization::new(10, 1).expect("valid"),
    )
    .expect("valid");
    let mut paper = Polar::new(g.clone()).step4(Step4::Paper);
    for w in &s.wrenches {
        let d = paper.distribute(w).expect("force-closure");
        assert_eq!(d.counters.step4_corrections, 0);
        verify(g.contacts(), w, &d, Tolerance::default()).expect("valid");
    }
}
