//! The exact problem's proof lent to the linearized methods (`ExactProof`): hard cases where
//! polar or microlp alone finds a wrench impossible to balance but holds no certificate of it,
//! and the exact cones' certificate, which holds for every inscribed linearization, proves it.

use sfc_core::{DistributeError, Distributor, Grasp, certifies_infeasible_linearized};
use sfc_polar::Polar;
use sfc_scenarios::hard;
use sfc_socp::ExactProof;

/// (seed, wrench) of `sfc_scenarios::hard`: coincident and coplanar grasps where the linearized
/// methods' own rays are too short beside their round-off.
const LENT: [(u64, usize); 4] = [(13_037, 2), (14_857, 1), (15_042, 1), (15_866, 1)];

fn proven(seed: u64, i: usize, r: Result<sfc_core::Distribution, DistributeError>, g: &Grasp) {
    let w = hard::case(seed).expect("the case").wrenches[i];
    match r {
        Err(DistributeError::Infeasible { certificate }) => {
            certifies_infeasible_linearized(g, &w, &certificate)
                .unwrap_or_else(|e| panic!("seed {seed} wrench {i}: {e}"));
        }
        other => panic!("seed {seed} wrench {i}: {other:?}"),
    }
}

#[test]
fn unproven_linearized_verdicts_are_proven_by_the_exact_cones() {
    for (seed, i) in LENT {
        let case = hard::case(seed).expect("the case");
        let g = Grasp::new(case.contacts.clone(), case.lin).expect("valid grasp");
        let w = case.wrenches[i];
        // Alone, neither linearized method proves it ...
        let alone = Polar::new(g.clone()).distribute(&w);
        assert!(
            matches!(alone, Err(DistributeError::Unproven { .. })),
            "seed {seed}: {alone:?}"
        );
        let simplex = sfc_l1lp::MicroLp::new(g.clone())
            .expect("builds")
            .distribute(&w);
        assert!(
            matches!(simplex, Err(DistributeError::Unproven { .. })),
            "seed {seed}: {simplex:?}"
        );
        // ... lent the exact proof, both do, with a certificate of the linearized cones.
        let mut polar = ExactProof::new(Polar::new(g.clone()), g.clone());
        proven(seed, i, polar.distribute(&w), &g);
        let mut lp = ExactProof::new(
            sfc_l1lp::MicroLp::new(g.clone()).expect("builds"),
            g.clone(),
        );
        proven(seed, i, lp.distribute(&w), &g);
        assert_eq!(polar.name(), "polar");
        assert_eq!(lp.name(), "l1lp-microlp");
    }
}

/// What the method answers itself is passed on untouched: optima and its own certificates.
#[test]
fn answers_the_method_decides_are_its_own() {
    let case = hard::case(13_037).expect("the case");
    let g = Grasp::new(case.contacts.clone(), case.lin).expect("valid grasp");
    let mut alone = Polar::new(g.clone());
    let mut lent = ExactProof::new(Polar::new(g.clone()), g.clone());
    for (i, w) in case.wrenches.iter().enumerate() {
        let (a, b) = (alone.distribute(w), lent.distribute(w));
        if !matches!(a, Err(DistributeError::Unproven { .. })) {
            assert_eq!(a, b, "wrench {i}");
        }
    }
}

/// Wrenches just outside the linearized cone (least distance 5e-5 to 8e-3 of the wrench) on
/// grasps whose columns span decades: the least-distance ray scaled out to the limit carries
/// loads of its round-off above 1 on its own support, and the exact cones balance these wrenches,
/// so no exact proof exists. The ray recomputed by Householder and pushed off its support
/// (`sfc_core::linearized_certificate`) proves them, for polar and for microlp alike.
#[test]
fn short_rays_beside_long_columns_are_pushed_into_the_polar_set() {
    for (seed, i) in [
        (8_325u64, 0usize),
        (8_501, 0),
        (11_177, 0),
        (11_177, 2),
        (11_341, 2),
    ] {
        let case = hard::case(seed).expect("the case");
        let g = Grasp::new(case.contacts.clone(), case.lin).expect("valid grasp");
        let w = case.wrenches[i];
        let exact = sfc_socp::Native::new(case.contacts.clone()).distribute(&w);
        assert!(
            exact.is_ok(),
            "seed {seed}: the exact cones balance it: {exact:?}"
        );
        proven(seed, i, Polar::new(g.clone()).distribute(&w), &g);
        proven(
            seed,
            i,
            sfc_l1lp::MicroLp::new(g.clone())
                .expect("builds")
                .distribute(&w),
            &g,
        );
    }
}

/// On the agreement suite (the flask, the random grasps, the exact rings), polar lent the exact
/// proof leaves no more wrenches unproven than the exact solver itself: where the exact cones
/// decide "cannot be balanced", their certificate holds for the inscribed cones too.
#[test]
fn polar_lent_the_exact_proof_leaves_no_more_unproven_than_the_exact_solver() {
    use sfc_scenarios::suite;
    let mut cases = suite::flask_cases();
    cases.extend(suite::random_cases(300));
    cases.extend(suite::ring_cases());
    let (mut wrenches, mut polar_unproven, mut exact_unproven) = (0, 0, 0);
    for case in cases {
        let lin = sfc_core::Linearization::new(case.j, case.k).expect("valid");
        let g = Grasp::new(case.contacts.clone(), lin).expect("valid grasp");
        let mut polar = ExactProof::new(Polar::new(g.clone()), g.clone());
        let mut exact = sfc_socp::Native::new(case.contacts.clone());
        for w in &case.wrenches {
            wrenches += 1;
            if matches!(polar.distribute(w), Err(DistributeError::Unproven { .. })) {
                polar_unproven += 1;
            }
            if matches!(exact.distribute(w), Err(DistributeError::Unproven { .. })) {
                exact_unproven += 1;
            }
        }
    }
    println!("{wrenches} wrenches: polar {polar_unproven} unproven, exact {exact_unproven}");
    assert!(wrenches > 3000, "{wrenches}");
    assert!(
        polar_unproven <= exact_unproven,
        "polar {polar_unproven}, exact {exact_unproven}"
    );
}
