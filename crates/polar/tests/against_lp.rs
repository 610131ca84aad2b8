//! The polar method against an independent LP (microlp's simplex on the 1-norm LP): the same
//! least `s` to 1e-9 relative, the same verdict on balanceability, and every answer verified.

mod common;

use common::reference_s;
use sfc_core::{Distributor, Grasp, Linearization, Tolerance, Wrench, verify};
use sfc_polar::Polar;
use sfc_scenarios::suite::{self, Case};

/// Agreement of two optima, relative to their size (both are sums of nonnegative numbers).
fn agree(s: f64, reference: f64) -> bool {
    (s - reference).abs() <= 1e-9 * s.abs().max(reference.abs()).max(1e-300)
}

/// Runs every wrench through warm and cold polar and the reference; returns (feasible, infeasible).
fn check(label: &str, grasp: &Grasp, wrenches: &[Wrench]) -> (usize, usize) {
    let mut warm = Polar::new(grasp.clone());
    let mut cold = Polar::new(grasp.clone()).warm_start(false);
    let (mut ok, mut inf) = (0, 0);
    for (i, w) in wrenches.iter().enumerate() {
        let reference =
            reference_s(grasp, w).unwrap_or_else(|e| panic!("{label} #{i}: {e}; {w:?}"));
        let a = warm.distribute(w);
        let b = cold.distribute(w);
        match (reference, &a, &b) {
            (Some(r), Ok(a), Ok(b)) => {
                assert!(
                    agree(a.s, r),
                    "{label} #{i}: warm s = {} reference {r}",
                    a.s
                );
                assert!(
                    agree(b.s, r),
                    "{label} #{i}: cold s = {} reference {r}",
                    b.s
                );
                for d in [a, b] {
                    if let Err(e) = verify(grasp.contacts(), w, d, Tolerance::default()) {
                        panic!("{label} #{i}: {e}");
                    }
                }
                ok += 1;
            }
            (
                None,
                Err(sfc_core::DistributeError::Infeasible { .. }),
                Err(sfc_core::DistributeError::Infeasible { .. }),
            ) => inf += 1,
            _ => panic!("{label} #{i}: reference {reference:?}, warm {a:?}, cold {b:?}"),
        }
    }
    (ok, inf)
}

fn grasp_of(case: &Case) -> Grasp {
    Grasp::new(
        case.contacts.clone(),
        Linearization::new(case.j, case.k).expect("valid (J, K)"),
    )
    .expect("valid grasp")
}

#[test]
fn flask_both_models_k_1_to_4() {
    let cases = suite::flask_cases();
    assert_eq!(cases.len(), 8);
    for case in &cases {
        assert_eq!(
            check(&case.label, &grasp_of(case), &case.wrenches),
            (301, 0)
        );
    }
}

#[test]
fn random_grasps_of_every_model_and_mixed() {
    let cases = suite::random_cases(1050);
    assert!(cases.len() >= 1000);
    let (mut feasible, mut infeasible) = (0, 0);
    for case in &cases {
        let (ok, inf) = check(&case.label, &grasp_of(case), &case.wrenches);
        feasible += ok;
        infeasible += inf;
    }
    // Not vacuous: both verdicts occur often.
    assert!(
        feasible > 1000 && infeasible > 200,
        "{feasible} feasible, {infeasible} infeasible"
    );
}

#[test]
fn symmetric_rings_are_degenerate_and_still_agree() {
    let cases = suite::ring_cases();
    assert_eq!(cases.len(), 60);
    for case in &cases {
        check(&case.label, &grasp_of(case), &case.wrenches);
    }
}

/// Grasps with at least 2048 primitive wrenches take the primal cold path (partial pricing);
/// frictionless fingers on a sphere (W of rank 3) exercise its hand-over to the walk from u = 0.
#[test]
fn large_grasps_take_the_primal_cold_path_and_still_agree() {
    let cases = suite::large_cases();
    let mut checked = 0;
    for case in &cases {
        let g = grasp_of(case);
        if g.len() >= sfc_polar::lp::PRIMAL_COLD_MIN {
            check(&case.label, &g, &case.wrenches);
            checked += 1;
        }
    }
    assert!(checked >= 20, "{checked}");
}

/// The primal simplex of large cold solves cycled through degenerate pivots on an axis moment
/// (the random suite's seed 3, four soft-elliptic fingers, at J = 256, K = 32: 64 520 columns)
/// until the pivot limit: its Bland mode entered the first improving column of whatever segment
/// partial pricing stood at, not the lowest index of all. Every wrench of that grasp, warm and
/// cold, against the reference.
#[test]
fn the_primal_cold_path_does_not_cycle_on_a_degenerate_axis_moment() {
    let cases = suite::random_cases(4);
    let case = cases
        .iter()
        .find(|c| c.label.starts_with("seed 3 "))
        .expect("seed 3 is in the suite");
    let g = Grasp::new(
        case.contacts.clone(),
        Linearization::new(256, 32).expect("valid (J, K)"),
    )
    .expect("valid grasp");
    assert!(g.len() >= sfc_polar::lp::PRIMAL_COLD_MIN);
    let (ok, _) = check(&case.label, &g, &case.wrenches);
    assert!(ok >= 15, "{ok}");
}

/// Along a trajectory on a large grasp (eight soft-elliptic fingers at `J = 64, K = 4` and `J =
/// 128, K = 8`: 2 048 and 8 192 columns, a closed path of 64 wrenches), the warm start is the
/// primal simplex from the last optimum's basis: every answer equals the reference, and the warm
/// solves visit fewer columns than the cold ones.
#[test]
fn a_trajectory_on_a_large_grasp_is_followed_by_the_warm_primal_simplex() {
    for (j, k) in [(64, 4), (128, 8)] {
        let case = sfc_scenarios::scaling::ScalingCase { m: 8, j, k };
        let contacts = sfc_scenarios::scaling::contacts(case).expect("the grasp");
        let g = Grasp::new(contacts, Linearization::new(j, k).expect("valid (J, K)"))
            .expect("valid grasp");
        assert!(g.len() >= sfc_polar::lp::PRIMAL_COLD_MIN);
        let path = sfc_scenarios::scaling::path(case, 64);
        let (ok, _) = check(&format!("J = {j}, K = {k}"), &g, &path);
        assert_eq!(ok, path.len());
        let mut work = [0u64; 2];
        for (slot, warm) in [(0, true), (1, false)] {
            let mut p = Polar::new(g.clone()).warm_start(warm);
            for w in &path {
                p.distribute(w).expect("an answer");
                work[slot] += p.lp_mut().work();
            }
        }
        assert!(
            work[0] < work[1],
            "J = {j}, K = {k}: warm {} cold {}",
            work[0],
            work[1]
        );
    }
}
