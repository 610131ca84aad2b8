//! The certified gap against the exact SOCP (an independent solver, interior point on the
//! true cones): `s_lower <= s_socp <= s` for every wrench and every `(J, K)` tried, on the flask
//! and the random families of every model; the gap shrinks as the cones refine; and `sfc
//! recommend`'s search returns a cell whose true excess is within the tolerance with no cheaper
//! cell certified.

use sfc_core::Linearization;
use sfc_polar::{Bracket, Bracketed};
use sfc_study::certify::{self, Limits};
use sfc_study::sets::{self, Set};
use sfc_study::{Config, sweep};

/// The bracket's slack: the SOCP's tolerance (1e-10 gaps, `sfc_study::sweep::exact`) and the
/// polar method's refinement (1e-7), relative.
const TOL: f64 = 1e-6;

fn small() -> Config {
    Config {
        flask_points: 61,
        m_values: vec![3, 5, 9],
        grasps_per_shape_m: 1,
        wrenches_per_grasp: 4,
        ..Config::quick()
    }
}

/// Every wrench of `set` through the bracket at `lin`, against the SOCP: the number of wrenches
/// compared, and the largest certified gap.
fn check(set: &Set, exact: &sweep::Exact, lin: Linearization) -> (usize, f64) {
    let (mut compared, mut gap_max) = (0, 0.0_f64);
    for (inst, ex) in set.instances.iter().zip(&exact.s) {
        let mut b = Bracket::new(inst.contacts.clone(), lin).expect("valid grasp");
        for (i, (w, e)) in inst.wrenches.iter().zip(ex).enumerate() {
            let got = b.bracket(w).expect("the polar method answers");
            let label = format!("{} {:?} {lin:?} wrench {i}", set.scenario, set.model);
            match (&got, e) {
                (Bracketed::Balanced { upper, s_lower }, Some(se)) => {
                    let slack = TOL * se.abs().max(upper.s);
                    assert!(
                        *s_lower <= se + slack,
                        "{label}: s_lower {s_lower} > exact {se}"
                    );
                    assert!(
                        *se <= upper.s + slack,
                        "{label}: exact {se} > s {}",
                        upper.s
                    );
                    compared += 1;
                }
                // Inscribed cones that cannot balance a wrench: the gap is infinite, no law.
                (Bracketed::Undecided { s_lower }, Some(se)) => {
                    assert!(*s_lower <= se + TOL * se.abs(), "{label}");
                }
                (Bracketed::Infeasible { .. }, Some(se)) => {
                    panic!("{label}: the outer cones cannot balance what the exact ones do ({se})")
                }
                // The circumscribed cones' certificate proves the exact cones cannot either.
                (Bracketed::Infeasible { certificate }, None) => assert!(
                    sfc_core::certifies_infeasible(&inst.contacts, w, certificate).is_ok(),
                    "{label}: the outer cones' certificate is refused on the exact cones"
                ),
                (_, None) => assert!(
                    !matches!(got, Bracketed::Balanced { .. }),
                    "{label}: balanced by the inscribed cones, not by the exact ones"
                ),
            }
            if let Some(g) = got.gap() {
                gap_max = gap_max.max(g);
            }
        }
    }
    (compared, gap_max)
}

#[test]
fn the_bracket_holds_the_exact_optimum_and_tightens_on_every_model() {
    let sets = sets::sets(&small());
    assert_eq!(sets.len(), 5, "flask in two models, three random families");
    for set in &sets {
        let exact = sweep::exact(set);
        let elliptic = matches!(set.model, sfc_scenarios::generate::ModelKind::SoftElliptic);
        // Nested refinements: J doubling (and K doubling for the ellipsoid).
        let chain: Vec<(usize, usize)> = if elliptic {
            vec![(4, 1), (8, 2), (16, 4)]
        } else {
            vec![(4, 1), (8, 1), (16, 1), (32, 1)]
        };
        let mut last = f64::INFINITY;
        for (j, k) in chain {
            let lin = Linearization::new(j, k).expect("valid");
            let (compared, gap) = check(set, &exact, lin);
            assert!(
                compared > 0,
                "{} {:?}: nothing compared",
                set.scenario,
                set.model
            );
            assert!(
                gap < last,
                "{} {:?}: gap {gap} at ({j}, {k}) not below {last}",
                set.scenario,
                set.model
            );
            last = gap;
        }
        // And GraspIt!'s rings.
        check(set, &exact, Linearization::graspit());
    }
}

/// The flask of the paper (soft-linear, mu = 0.2, mu_s = 0.4 mm): `sfc recommend --tolerance
/// 0.01` picks a cell whose true excess (SOCP) is at most 1%, and every strictly cheaper cell of
/// the grid has a certified gap above 1%.
#[test]
fn recommend_on_the_flask_is_right_and_cheapest() {
    let s = sfc_scenarios::flask::scenario(301, sfc_core::Model::SoftLinear { mu: 0.2, mu_s: 0.4 })
        .expect("the flask");
    let limits = Limits::default();
    let r = certify::recommend(&s.contacts, &s.wrenches, 0.01, false, limits).expect("found");
    assert!(r.cell.gap_max <= 0.01);
    // The truth, by the SOCP.
    let exact = certify::exact_s(&s.contacts, &s.wrenches);
    assert!(
        exact.iter().all(Result::is_ok),
        "the exact solver answers every flask point"
    );
    let checked =
        certify::evaluate(&s.contacts, &s.wrenches, r.cell.lin, Some(&exact)).expect("evaluates");
    assert_eq!(checked.unanswered.count, 0);
    let excess = checked.excess_max.expect("with the SOCP");
    assert!(excess <= 0.01, "true excess {excess}");
    assert!(excess <= r.cell.gap_max + TOL, "the gap bounds the excess");
    // No cheaper cell is certified.
    let mut cheaper = 0;
    for (ml, lin) in certify::grid(&s.contacts, limits) {
        if ml >= r.cell.primitive_wrenches {
            break;
        }
        let c = certify::evaluate(&s.contacts, &s.wrenches, lin, None).expect("evaluates");
        assert!(
            c.gap_max > 0.01,
            "{lin:?} is cheaper and certified: {}",
            c.gap_max
        );
        cheaper += 1;
    }
    assert!(cheaper > 0);
    // With --exact the answer is at most as expensive, and within the tolerance by the SOCP.
    let e = certify::recommend(&s.contacts, &s.wrenches, 0.01, true, limits).expect("found");
    assert!(e.cell.primitive_wrenches <= r.cell.primitive_wrenches);
    assert!(e.cell.excess_max.is_some_and(|x| x <= 0.01));
}

#[test]
fn an_unreachable_tolerance_is_a_typed_error_naming_the_limits() {
    let s = sfc_scenarios::flask::scenario(5, sfc_core::Model::SoftLinear { mu: 0.2, mu_s: 0.4 })
        .expect("the flask");
    let limits = Limits {
        j_max: 12,
        k_max: 2,
        max_edges: 64,
    };
    let e = certify::recommend(&s.contacts, &s.wrenches, 1e-6, false, limits)
        .expect_err("1e-6 is out of reach of J <= 12");
    let msg = e.to_string();
    assert!(
        msg.contains("J <= 12") && msg.contains("certified gap"),
        "{msg}"
    );
}
