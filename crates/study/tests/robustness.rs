//! The robustness laws, across methods, on hard cases (`sfc_scenarios::hard`: every
//! model mixed, `mu` 1e-3..10, `mu_s` 1e-3..1e3 mm, positions 1e-3..1e4 mm, wrenches 1e-9..1e6,
//! coplanar, coincident, duplicated contacts and exact rings). Proptest with a fixed seed:
//!
//! - polar `s` = l1lp `s` (clarabel), and the two agree on which wrenches are infeasible (a
//!   verdict a method cannot prove, `DistributeError::Unproven`, is held to the same agreement:
//!   on a nearly degenerate grasp one method may find a certificate the other misses);
//!   microlp, whose simplex has absolute tolerances, answers the same `s` or says it failed
//!   (`DistributeError::Failed`), never a wrong number or a wrong "infeasible";
//! - socp `s` <= polar `s` (the linearized cones are inscribed), and a wrench the exact cones
//!   cannot balance the linearized ones cannot either;
//! - every answer passes `verify()`, and every "cannot be balanced" carries a certificate that the
//!   core's check accepts (`certifies_infeasible_linearized` for the linearized cones,
//!   `certifies_infeasible` for the exact ones);
//! - `s` scales exactly with the wrench, and is invariant under a change of the unit of length.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use sfc_core::{
    Contact, DistributeError, Distribution, Distributor, Grasp, Model, Tolerance, Wrench, verify,
};
use sfc_l1lp::{Clarabel, MicroLp};
use sfc_polar::Polar;
use sfc_scenarios::hard;
use sfc_socp::Native;

/// Relative agreement of two optima, and the verify tolerance (microlp and clarabel promise
/// 1e-7; the SOCP 1e-8).
const TOL: f64 = 1e-6;

fn config() -> Config {
    Config {
        cases: 160,
        rng_seed: RngSeed::Fixed(7),
        failure_persistence: None,
        ..Config::default()
    }
}

/// `Some(s)` for forces that verify, `None` for "cannot be balanced" (proven by a certificate
/// the core accepts, on `grasp`'s linearized cones, or on the exact cones without one) or
/// "unproven"; else why not.
fn s_of(
    contacts: &[Contact],
    grasp: Option<&Grasp>,
    w: &Wrench,
    r: Result<Distribution, DistributeError>,
) -> Result<Option<f64>, String> {
    match r {
        Ok(d) => verify(contacts, w, &d, Tolerance::uniform(TOL))
            .map(|_| Some(d.s))
            .map_err(|e| format!("fails verify: {e}")),
        Err(DistributeError::Infeasible { certificate }) => {
            let checked = match grasp {
                Some(g) => sfc_core::certifies_infeasible_linearized(g, w, &certificate),
                None => sfc_core::certifies_infeasible(contacts, w, &certificate),
            };
            checked
                .map(|()| None)
                .map_err(|e| format!("certificate refused: {e}"))
        }
        Err(DistributeError::Unproven { .. }) => Ok(None),
        Err(e) => Err(e.to_string()),
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    a == b || (a - b).abs() <= tol * a.abs().max(b.abs())
}

/// The contacts in another unit of length: positions and `mu_s` (a length) times `c`.
fn rescaled(contacts: &[Contact], c: f64) -> Vec<Contact> {
    contacts
        .iter()
        .map(|k| {
            let model = match *k.model() {
                Model::SoftLinear { mu, mu_s } => Model::SoftLinear { mu, mu_s: mu_s * c },
                Model::SoftElliptic { mu, mu_s } => Model::SoftElliptic { mu, mu_s: mu_s * c },
                m => m,
            };
            Contact::new(k.position() * c, *k.normal(), Some(*k.o()), model).expect("still valid")
        })
        .collect()
}

proptest! {
    #![proptest_config(config())]

    // Regression seeds found by this test: 775055338 (microlp's vertex missed the rows by 1e-4:
    // refined, else `Failed`), 295061857 (polar's Step 4 lost digits: refined), 992212942
    // (polar's face took columns 1e-4 below H when |u| was large: s 1.2e-4 high).
    #[test]
    fn methods_agree_on_hard_cases(seed in 0u64..1_000_000_000) {
        let case = hard::case(seed).expect("hard cases are valid");
        let g = Grasp::new(case.contacts.clone(), case.lin).expect("valid grasp");
        let mut polar = Polar::new(g.clone());
        let mut lp = Clarabel::new(g.clone()).expect("clarabel builds");
        let mut simplex = MicroLp::new(g.clone()).expect("builds");
        let mut socp = Native::new(case.contacts.clone());
        for (i, w) in case.wrenches.iter().enumerate() {
            let p = s_of(&case.contacts, Some(&g), w, polar.distribute(w));
            let l = s_of(&case.contacts, Some(&g), w, lp.distribute(w));
            let x = simplex.distribute(w);
            let e = s_of(&case.contacts, None, w, socp.distribute(w));
            let p = p.map_err(|e| TestCaseError::fail(format!("{:?} wrench {i}: polar {e}", case.family)))?;
            let l = l.map_err(|e| TestCaseError::fail(format!("{:?} wrench {i}: clarabel {e}", case.family)))?;
            match (&x, p) {
                (Err(DistributeError::Failed { .. }), _) => {}
                (Err(DistributeError::Infeasible { certificate }), None) => {
                    prop_assert!(sfc_core::certifies_infeasible_linearized(&g, w, certificate).is_ok(), "{:?} wrench {i}: microlp's certificate refused", case.family);
                }
                (Err(DistributeError::Unproven { .. }), None) => {}
                (Ok(d), Some(a)) => {
                    prop_assert!(close(d.s, a, TOL), "{:?} wrench {i}: microlp {:e} polar {a:e}", case.family, d.s);
                    prop_assert!(verify(&case.contacts, w, d, Tolerance::uniform(TOL)).is_ok(), "{:?} wrench {i}: microlp fails verify", case.family);
                }
                (x, p) => prop_assert!(false, "{:?} wrench {i}: microlp {x:?}, polar {p:?}", case.family),
            }
            let e = e.map_err(|e| TestCaseError::fail(format!("{:?} wrench {i}: socp {e}", case.family)))?;
            match (p, l) {
                (Some(a), Some(b)) => prop_assert!(close(a, b, TOL), "{:?} wrench {i}: polar {a:e} clarabel {b:e}", case.family),
                (None, None) => {}
                _ => prop_assert!(false, "{:?} wrench {i}: polar {p:?} clarabel {l:?}", case.family),
            }
            match (p, e) {
                // Inscribed: the exact optimum is never worse.
                (Some(a), Some(x)) => prop_assert!(x <= a * (1.0 + TOL) + 1e-12 * a.abs(), "{:?} wrench {i}: socp {x:e} > polar {a:e}", case.family),
                (Some(a), None) => prop_assert!(false, "{:?} wrench {i}: polar {a:e} but the exact cones cannot", case.family),
                _ => {}
            }
        }
    }

    #[test]
    fn s_scales_with_the_wrench_and_not_with_the_unit_of_length(
        seed in 0u64..1_000_000_000,
        c in prop::sample::select(vec![1e-3, 0.3, 8.0, 1e3]),
    ) {
        let case = hard::case(seed).expect("valid");
        let g = Grasp::new(case.contacts.clone(), case.lin).expect("valid");
        let scaled = rescaled(&case.contacts, c);
        let gu = Grasp::new(scaled.clone(), case.lin).expect("valid");
        let mut polar = Polar::new(g.clone());
        let mut unit = Polar::new(gu.clone());
        for (i, w) in case.wrenches.iter().enumerate() {
            let Ok(Some(s)) = s_of(&case.contacts, Some(&g), w, polar.distribute(w)) else { continue };
            // Scaling the wrench scales s.
            let ws = w * c;
            match s_of(&case.contacts, Some(&g), &ws, polar.distribute(&ws)) {
                Ok(Some(sc)) => prop_assert!(close(sc, c * s, 1e-9), "{:?} wrench {i}: s(cw) = {sc:e}, c s(w) = {:e}", case.family, c * s),
                other => prop_assert!(false, "{:?} wrench {i}: s(cw): {other:?}", case.family),
            }
            // Lengths times c: moments times c, forces unchanged, s unchanged, up to the LP's
            // conditioning (friction over six decades: 1e-8 seen, 1e-7 allowed).
            let wu = Wrench::new(w[0], w[1], w[2], w[3] * c, w[4] * c, w[5] * c);
            match s_of(&scaled, Some(&gu), &wu, unit.distribute(&wu)) {
                Ok(Some(su)) => prop_assert!(close(su, s, 1e-7), "{:?} wrench {i}: s in the new unit {su:e}, was {s:e}", case.family),
                other => prop_assert!(false, "{:?} wrench {i}: new unit: {other:?}", case.family),
            }
        }
    }
}

/// The seeds the proptest and the soak found, each once more by name (regression tests): the
/// proptest's 775055338, 295061857, 992212942 (above); the soak's 179, 1329, 3139 (exact rings of
/// tiny fingers with large spin friction: eq. (20) through the Gram matrix lost the force rows,
/// residual 6e-4; now by an SVD of W_1).
#[test]
fn regression_seeds_775055338_295061857_992212942_179_1329_3139() {
    for seed in [775_055_338u64, 295_061_857, 992_212_942, 179, 1329, 3139] {
        let case = hard::case(seed).expect("valid");
        let g = Grasp::new(case.contacts.clone(), case.lin).expect("valid");
        let mut polar = Polar::new(g.clone());
        let mut lp = Clarabel::new(g.clone()).expect("builds");
        let mut simplex = MicroLp::new(g.clone()).expect("builds");
        for w in &case.wrenches {
            let p = s_of(&case.contacts, Some(&g), w, polar.distribute(w)).expect("polar answers");
            let l = s_of(&case.contacts, Some(&g), w, lp.distribute(w)).expect("clarabel answers");
            match (p, l) {
                (Some(a), Some(b)) => assert!(close(a, b, TOL), "seed {seed}: {a:e} {b:e}"),
                (None, None) => {}
                other => panic!("seed {seed}: {other:?}"),
            }
            match (simplex.distribute(w), p) {
                (Ok(d), Some(a)) => assert!(close(d.s, a, TOL), "seed {seed}: microlp {:e}", d.s),
                (Err(DistributeError::Failed { .. }), _)
                | (
                    Err(DistributeError::Infeasible { .. } | DistributeError::Unproven { .. }),
                    None,
                ) => {}
                other => panic!("seed {seed}: microlp {other:?}"),
            }
        }
    }
}

/// Regression test named after the fuzzer's crash `crash-00c9e4074712feb3da29a7d06f131ce7e5383dfd`
/// (scenario_loader, 9 minutes in): a friction coefficient of 5.8e8 made opposite edges of one
/// contact cancel, the residual check summed them edge by edge, and polar returned forces off
/// equilibrium by 44%. Every answer must now verify, or be a typed error.
#[test]
fn fuzz_crash_00c9e407_huge_mu_balances_or_refuses() {
    let text = include_str!("fuzz-crash-00c9e407.json");
    let s = sfc_scenarios::Scenario::from_json(text).expect("the crash input is a valid scenario");
    let g = Grasp::new(
        s.contacts.clone(),
        sfc_core::Linearization::new(4, 1).expect("valid"),
    )
    .expect("valid grasp");
    let mut polar = Polar::new(g);
    for w in &s.wrenches {
        match polar.distribute(w) {
            Ok(d) => assert!(
                verify(&s.contacts, w, &d, Tolerance::uniform(TOL)).is_ok(),
                "{:?}",
                verify(&s.contacts, w, &d, Tolerance::uniform(TOL))
            ),
            Err(
                DistributeError::Infeasible { .. }
                | DistributeError::Unproven { .. }
                | DistributeError::Failed { .. },
            ) => {}
            Err(e) => panic!("{e}"),
        }
    }
}

/// Seeds of the soak against HiGHS (`cargo xtask soak --backend highs`), each a fixed bug:
/// 3132 (a coincident grasp's spin moments read as rank deficiency: the row space by an SVD),
/// 37010 (a rank-5 grasp: polar now projects onto the row space like the general solvers),
/// 1835 (HiGHS missed a 1e-10 on a column 1e5 times longer: columns normalized), 2769 (Step 4 on
/// a ring's degenerate vertex: NNLS on the face), 13092 (the primal simplex pivoted a basic
/// column in for itself), 66872 and 264974 (undecided: the distance from the cone decides),
/// 87033 (HiGHS's vertex bought s with a residual of 1e-8: re-solved at 1e-10), 87375 (a vertex
/// 2.8e-9 outside Q*, accepted within its gap), 249849 and 179719 (a wrong face balanced to 6e-6
/// of the wrench), 260234 (NNLS stopped on gradients of 3e-13 with a residual of 1e-7), 14072
/// (HiGHS undecided on an infeasible wrench). 171557 has its own test below.
const SOAK_SEEDS: [u64; 13] = [
    3132, 37010, 1835, 2769, 13092, 66872, 264974, 87033, 87375, 249849, 179719, 260234, 14072,
];

/// Soak seed 171557 (coincident contacts, `|u_b|` 8e6): polar's lambda once used columns within
/// the loose face tolerance but not on `H`, and `s` exceeded `u_b^T c` by 1.5e-6; now `s` is
/// certified by its own dual: `u_b / (1 + violation)` is feasible for (24), so
/// `u_b^T c / (1 + violation) <= s* <= s`, and the two bounds meet to 1e-8. (HiGHS and clarabel
/// answer 1.5e-6 above; HiGHS's own duality gap shows it, but a re-solve at 1e-10 does not
/// close it: the one disagreement of `cargo xtask soak` over seeds 0..300000.)
#[test]
fn soak_seed_171557_polar_is_certified_by_its_dual() {
    let case = hard::case(171_557).expect("valid");
    let g = Grasp::new(case.contacts.clone(), case.lin).expect("valid");
    let mut polar = Polar::new(g);
    for (i, w) in case.wrenches.iter().enumerate() {
        let Ok(d) = polar.distribute(w) else {
            panic!("seed 171557 wrench {i}: polar refused");
        };
        assert!(verify(&case.contacts, w, &d, Tolerance::uniform(TOL)).is_ok());
        if d.s == 0.0 {
            continue;
        }
        let lp = polar.lp_mut();
        let (scale, u) = (*lp.scale(), *lp.u());
        let lower: f64 =
            (0..6).map(|k| -w[k] * scale[k] * u[k]).sum::<f64>() / (1.0 + lp.violation().max(0.0));
        assert!(
            lower <= d.s * (1.0 + 1e-8) && d.s <= lower * (1.0 + 1e-8),
            "wrench {i}: s {:e}, dual bound {lower:e}",
            d.s
        );
    }
}

/// Polar on every soak seed in sequence (warm starts as in the soak): every answer verifies, and
/// clarabel (an interior point method, independent of both simplex codes) agrees or fails.
/// One known exception: seed 264974, wrench 0 (five coincident soft-linear fingers, `mu = 1e-3`,
/// `mu_s = 729 mm`) is balanceable at `s = 4089 N` (every general LP, and the exact cones at
/// 3964 N, agree), and polar says `Failed`: its walk ends outside `Q*` by 0.19 and the primal
/// simplex cannot repair the vertex. A failure, never a wrong status; the test holds it to that.
#[test]
fn soak_seeds_against_highs_polar_verifies_and_agrees_with_clarabel() {
    for seed in SOAK_SEEDS {
        let case = hard::case(seed).expect("valid");
        let g = Grasp::new(case.contacts.clone(), case.lin).expect("valid");
        let mut polar = Polar::new(g.clone());
        let mut lp = Clarabel::new(g.clone()).expect("builds");
        for (i, w) in case.wrenches.iter().enumerate() {
            let got = polar.distribute(w);
            if (seed, i) == (264_974, 0) {
                assert!(
                    matches!(got, Err(DistributeError::Failed { .. })),
                    "{got:?}"
                );
                let b =
                    s_of(&case.contacts, Some(&g), w, lp.distribute(w)).expect("clarabel answers");
                assert!(b.is_some_and(|b| close(b, 4089.382, 1e-6)), "{b:?}");
                continue;
            }
            let p = s_of(&case.contacts, Some(&g), w, got)
                .unwrap_or_else(|e| panic!("seed {seed} wrench {i}: polar {e}"));
            match (p, s_of(&case.contacts, Some(&g), w, lp.distribute(w))) {
                (Some(a), Ok(Some(b))) => {
                    assert!(
                        close(a, b, TOL + 1e-10 * polar.condition()),
                        "seed {seed} wrench {i}: polar {a:e} clarabel {b:e}"
                    )
                }
                (None, Ok(None)) | (_, Err(_)) => {}
                other => panic!("seed {seed} wrench {i}: {other:?}"),
            }
        }
    }
}

/// The same seeds through the soak itself against HiGHS: no disagreement but polar's known
/// failure on seed 264974, wrench 0 (see the test above), where HiGHS answers 4089 N.
#[cfg(feature = "highs")]
#[test]
fn soak_seeds_agree_with_highs() {
    for seed in SOAK_SEEDS {
        let r = sfc_study::soak::run(seed, 1, "highs", &sfc_study::Silent);
        let known = |d: &sfc_study::soak::Disagreement| {
            (d.seed, d.wrench) == (264_974, 0) && d.detail.starts_with("polar Err(")
        };
        assert!(r.disagreements.iter().all(known), "{:?}", r.disagreements);
    }
}

/// Hard cases 621722 and 501782: coincident contacts, soft fingers with `mu_s` of 1e-3..1e-2
/// mm at a grasp 7e3..9e3 mm across, so that the wrenches' moments are carried by spin alone
/// and the forces reach 3e7 times the wrench's size (`|(f, m / L)|`). Below the amplification
/// limit (1e8 times that size), these are answers: every method gives them, the linearized
/// methods within 1e-6 of HiGHS on the raw problem (its columns normalized, tolerances 1e-10,
/// none of the project's reductions: `sfc_l1lp::HighsRaw`, whose values are written here to all
/// their digits; clarabel's LP through its crossover to the vertex), and the exact cones' `s`
/// below theirs (the linearization is inscribed).
#[test]
fn spin_only_grasps_are_answered_by_every_method() {
    let raw = [
        (621_722_u64, 0_usize, 295_304.721_201_750_16),
        (501_782, 0, 3_154_542.198_466_493_7),
        (501_782, 1, 117_376_332.951_536_5),
    ];
    for (seed, i, highs_raw) in raw {
        let case = hard::case(seed).expect("valid");
        let w = &case.wrenches[i];
        let mut lin = Vec::new();
        for m in sfc_study::methods::Method::all() {
            let mut d = m.build(&case.contacts, case.lin).expect("builds");
            let got = d
                .distribute(w)
                .unwrap_or_else(|e| panic!("seed {seed} wrench {i}: {} {e}", m.name()));
            verify(&case.contacts, w, &got, Tolerance::uniform(1e-6))
                .unwrap_or_else(|e| panic!("seed {seed} wrench {i}: {} {e}", m.name()));
            if m.linearized() {
                assert!(
                    close(got.s, highs_raw, 1e-6),
                    "seed {seed} wrench {i}: {} {:e}, HiGHS raw {highs_raw:e}",
                    m.name(),
                    got.s
                );
                lin.push((m.name(), got.s));
            } else {
                assert!(
                    lin.iter().all(|(_, s)| got.s <= s * (1.0 + 1e-6)),
                    "{} {:e} above {lin:?}",
                    m.name(),
                    got.s
                );
            }
        }
        assert!(lin.len() >= 3, "{lin:?}");
    }
}
