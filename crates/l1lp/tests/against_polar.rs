//! Every l1lp backend against the polar method on the agreement suite (the scenario set of the
//! polar method's own tests): the same least `s`, the same verdict on balanceability, and every
//! answer verified.

use sfc_core::{DistributeError, Distributor, Grasp, Linearization, Tolerance, verify};
use sfc_l1lp::{BACKENDS, CLARABEL_ACCURACY, backend};
use sfc_polar::Polar;
use sfc_scenarios::suite::{self, Case};

/// The relative agreement promised by each backend: the simplex backends to 1e-7, clarabel's
/// interior point to its stated accuracy.
fn tolerance(name: &str) -> f64 {
    if name == "clarabel" {
        CLARABEL_ACCURACY
    } else {
        1e-7
    }
}

fn check_case(case: &Case, counts: &mut [(usize, usize)]) {
    let g = Grasp::new(
        case.contacts.clone(),
        Linearization::new(case.j, case.k).expect("valid"),
    )
    .expect("valid grasp");
    let mut polar = Polar::new(g.clone());
    let reference: Vec<_> = case.wrenches.iter().map(|w| polar.distribute(w)).collect();
    for (b, name) in BACKENDS.iter().enumerate() {
        let mut method = backend(name, g.clone())
            .expect("compiled in")
            .unwrap_or_else(|e| panic!("{}: {name}: {e}", case.label));
        let tol = tolerance(name);
        for (i, (w, r)) in case.wrenches.iter().zip(&reference).enumerate() {
            let got = method.distribute(w);
            match (r, &got) {
                (Ok(r), Ok(d)) => {
                    let scale = r.s.max(d.s).max(1e-300);
                    assert!(
                        (d.s - r.s).abs() <= tol * scale,
                        "{} #{i}: {name} s = {} polar {} (rel {:e})",
                        case.label,
                        d.s,
                        r.s,
                        (d.s - r.s).abs() / scale
                    );
                    if let Err(e) = verify(g.contacts(), w, d, Tolerance::uniform(tol)) {
                        panic!("{} #{i}: {name}: {e}", case.label);
                    }
                    counts[b].0 += 1;
                }
                (
                    Err(DistributeError::Infeasible { .. }),
                    Err(DistributeError::Infeasible { .. }),
                ) => counts[b].1 += 1,
                _ => panic!("{} #{i}: polar {r:?}, {name} {got:?}", case.label),
            }
        }
    }
}

fn run(cases: &[Case]) -> Vec<(usize, usize)> {
    let mut counts = vec![(0, 0); BACKENDS.len()];
    for case in cases {
        check_case(case, &mut counts);
    }
    counts
}

#[test]
fn flask_trajectories() {
    let counts = run(&suite::flask_cases());
    assert!(counts.iter().all(|&c| c == (8 * 301, 0)), "{counts:?}");
}

#[test]
fn random_grasps() {
    let counts = run(&suite::random_cases(1050));
    assert!(
        counts.iter().all(|&(ok, inf)| ok > 1000 && inf > 200),
        "{counts:?}"
    );
}

#[test]
fn symmetric_rings() {
    let counts = run(&suite::ring_cases());
    assert!(
        counts.iter().all(|&(ok, inf)| ok > 100 && inf > 100),
        "{counts:?}"
    );
}

#[test]
fn large_grasps() {
    let counts = run(&suite::large_cases());
    assert!(counts.iter().all(|&(ok, _)| ok > 50), "{counts:?}");
}

#[test]
fn an_unknown_backend_is_none() {
    let case = &suite::ring_cases()[0];
    let g = Grasp::new(
        case.contacts.clone(),
        Linearization::new(4, 1).expect("valid"),
    )
    .expect("valid");
    assert!(backend("cplex", g).is_none());
}

/// The soak's independent comparator (HiGHS on the raw rows, none of the project's reductions)
/// against the polar method on the flask and the random grasps of the agreement suite: where
/// HiGHS reaches a verdict, the same verdict and the same `s` (to 1e-6: HiGHS's vertex is not
/// refined), and its forces pass `verify` at 1e-6.
#[cfg(feature = "highs")]
#[test]
fn the_raw_comparator_agrees_with_polar() {
    let mut cases = suite::flask_cases();
    cases.extend(suite::random_cases(60));
    let (mut agreed, mut unknown) = (0, 0);
    for case in &cases {
        let g = Grasp::new(
            case.contacts.clone(),
            Linearization::new(case.j, case.k).expect("valid"),
        )
        .expect("valid grasp");
        let mut polar = Polar::new(g.clone());
        let mut raw = sfc_l1lp::HighsRaw::new(g.clone());
        for (i, w) in case.wrenches.iter().enumerate() {
            match (polar.distribute(w), raw.distribute(w)) {
                (Ok(p), Ok(r)) => {
                    assert!(
                        (p.s - r.s).abs() <= 1e-6 * p.s.max(r.s),
                        "{} #{i}: polar {} raw {}",
                        case.label,
                        p.s,
                        r.s
                    );
                    verify(g.contacts(), w, &r, Tolerance::uniform(1e-6))
                        .unwrap_or_else(|e| panic!("{} #{i}: {e}", case.label));
                    agreed += 1;
                }
                (
                    Err(DistributeError::Infeasible { .. }),
                    Err(DistributeError::Infeasible { .. }),
                ) => agreed += 1,
                (_, Err(DistributeError::Failed { .. })) => unknown += 1,
                (p, r) => panic!("{} #{i}: polar {p:?}, raw {r:?}", case.label),
            }
        }
    }
    assert!(agreed > 500 && unknown * 100 < agreed, "{agreed} {unknown}");
}

/// The spin-only grasps of `sfc_scenarios::hard` (seeds 621722 and 501782: forces up to 3e7
/// times the wrench): every backend within 1e-6 of the raw comparator, clarabel's through its
/// crossover to the vertex.
#[cfg(feature = "highs")]
#[test]
fn every_backend_equals_the_raw_comparator_on_spin_only_grasps() {
    for (seed, i) in [(621_722_u64, 0_usize), (501_782, 0), (501_782, 1)] {
        let case = sfc_scenarios::hard::case(seed).expect("valid");
        let g = Grasp::new(case.contacts.clone(), case.lin).expect("valid grasp");
        let w = &case.wrenches[i];
        let raw = sfc_l1lp::HighsRaw::new(g.clone())
            .distribute(w)
            .expect("HiGHS balances it")
            .s;
        for name in BACKENDS {
            let mut b = backend(name, g.clone())
                .expect("compiled in")
                .expect("builds");
            let s = b
                .distribute(w)
                .unwrap_or_else(|e| panic!("{seed} #{i} {name}: {e}"))
                .s;
            assert!(
                (s - raw).abs() <= 1e-6 * raw,
                "{seed} #{i} {name}: {s} against {raw}"
            );
        }
    }
}
