//! The native exact solver against clarabel (an independent conic solver) on the agreement suite,
//! and against the polar method's inscribed and circumscribed cones on which wrenches can be
//! balanced; every answer judged by `verify` and every "infeasible" by its certificate.

use sfc_core::{
    Contact, DistributeError, Distributor, Grasp, Linearization, Tolerance, Wrench, verify,
};
use sfc_polar::Polar;
use sfc_scenarios::suite;
use sfc_socp::{Clarabel, GAP_TOL, Native, NativeSettings, Path};

/// Native and clarabel agree to this (relative), or the certificates say which is right.
const AGREE: f64 = 1e-8;

fn cases() -> Vec<suite::Case> {
    let mut cases = suite::flask_cases();
    cases.extend(suite::random_cases(240));
    cases.extend(suite::ring_cases());
    cases
}

/// The independent check of an infeasibility certificate (`sfc_core`'s, the one judge).
fn certifies(contacts: &[Contact], w: &Wrench, u: &Wrench) -> Result<(), String> {
    sfc_core::certifies_infeasible(contacts, w, u).map_err(|e| e.to_string())
}

#[test]
fn native_equals_clarabel_on_the_agreement_suite_or_its_certificates_say_why() {
    let (mut compared, mut infeasible) = (0, 0);
    let mut listed = Vec::new();
    for case in cases() {
        let mut native = Native::new(case.contacts.clone());
        let mut clarabel = Clarabel::with_tolerance(case.contacts.clone(), 1e-12).expect("builds");
        for (i, w) in case.wrenches.iter().enumerate() {
            let n = native.distribute(w);
            let c = clarabel.distribute(w);
            match (&n, &c) {
                (Ok(n), Ok(c)) => {
                    compared += 1;
                    if let Err(e) = verify(&case.contacts, w, n, Tolerance::default()) {
                        panic!("{} #{i}: native fails verify: {e}", case.label);
                    }
                    let (lower, upper) = native.bounds().expect("an optimum has bounds");
                    assert!(upper - lower <= GAP_TOL * upper.max(f64::MIN_POSITIVE) + 1e-300);
                    if (n.s - c.s).abs() > AGREE * c.s.max(f64::MIN_POSITIVE) {
                        // Clarabel's s below native's certified lower bound means its forces do
                        // not quite balance; above native's s, it is not optimal.
                        let native_right = c.s < lower || c.s > upper;
                        assert!(
                            native_right,
                            "{} #{i}: native {} (certified >= {lower}), clarabel {}",
                            case.label, n.s, c.s
                        );
                        listed.push(format!(
                            "{} #{i}: native {} clarabel {}",
                            case.label, n.s, c.s
                        ));
                    }
                }
                (
                    Err(DistributeError::Infeasible { certificate: u }),
                    Err(DistributeError::Infeasible { .. }),
                ) => {
                    infeasible += 1;
                    if let Err(e) = certifies(&case.contacts, w, u) {
                        panic!("{} #{i}: certificate refused: {e}", case.label);
                    }
                }
                _ => panic!("{} #{i}: native {n:?}, clarabel {c:?}", case.label),
            }
        }
    }
    // The cases where the two differ by more than AGREE, native certified the more accurate.
    for l in &listed {
        println!("{l}");
    }
    assert!(
        compared > 3000 && infeasible > 500,
        "{compared} {infeasible}"
    );
    assert!(
        listed.len() * 100 < compared,
        "{} of {compared}",
        listed.len()
    );
}

/// A ring of contacts solved along a history (seeded hard case 98569): its third wrench, a pure
/// moment, comes after two whose optima leave the active set far from its own, so that Newton
/// starts where the residual is mostly the multipliers' (linear, removed whole by one step).
/// Every answer equals clarabel's.
#[test]
fn a_ring_s_wrenches_after_a_history_equal_clarabel() {
    let case = sfc_scenarios::hard::case(98_569).expect("the case");
    let mut native = Native::new(case.contacts.clone());
    let mut clarabel = Clarabel::with_tolerance(case.contacts.clone(), 1e-12).expect("builds");
    for (i, w) in case.wrenches.iter().enumerate() {
        let n = native
            .distribute(w)
            .unwrap_or_else(|e| panic!("#{i}: native {e}"));
        let c = clarabel
            .distribute(w)
            .unwrap_or_else(|e| panic!("#{i}: clarabel {e}"));
        verify(&case.contacts, w, &n, Tolerance::default()).unwrap_or_else(|e| panic!("#{i}: {e}"));
        assert!(
            (n.s - c.s).abs() <= AGREE * c.s,
            "#{i}: native {}, clarabel {}",
            n.s,
            c.s
        );
    }
}

/// Without the seed LPs' start vertices (`lp_starts: false`, each cold solve from the LP's first
/// phase) the answers still equal clarabel's, or native's certificate says why.
#[test]
fn without_lp_starts_native_still_equals_clarabel() {
    let settings = NativeSettings {
        lp_starts: false,
        ..NativeSettings::default()
    };
    let mut compared = 0;
    for case in cases().into_iter().step_by(3) {
        let mut native = Native::with_settings(case.contacts.clone(), settings).expect("valid");
        let mut clarabel = Clarabel::with_tolerance(case.contacts.clone(), 1e-12).expect("builds");
        for (i, w) in case.wrenches.iter().enumerate() {
            match (native.distribute(w), clarabel.distribute(w)) {
                (Ok(n), Ok(c)) => {
                    compared += 1;
                    if let Err(e) = verify(&case.contacts, w, &n, Tolerance::default()) {
                        panic!("{} #{i}: native fails verify: {e}", case.label);
                    }
                    let (lower, upper) = native.bounds().expect("an optimum has bounds");
                    assert!(
                        (n.s - c.s).abs() <= AGREE * c.s.max(f64::MIN_POSITIVE)
                            || c.s < lower
                            || c.s > upper,
                        "{} #{i}: native {} (certified >= {lower}), clarabel {}",
                        case.label,
                        n.s,
                        c.s
                    );
                }
                (
                    Err(DistributeError::Infeasible { certificate: u }),
                    Err(DistributeError::Infeasible { .. }),
                ) => {
                    if let Err(e) = certifies(&case.contacts, w, &u) {
                        panic!("{} #{i}: certificate refused: {e}", case.label);
                    }
                }
                (n, c) => panic!("{} #{i}: native {n:?}, clarabel {c:?}", case.label),
            }
        }
    }
    assert!(compared > 1000, "{compared}");
}

#[test]
fn what_the_exact_cones_cannot_balance_no_inscribed_cone_can_and_circumscribed_cones_agree() {
    for case in cases().into_iter().step_by(4) {
        let mut native = Native::new(case.contacts.clone());
        let lin = Linearization::new(case.j, case.k).expect("valid");
        let grasp = |l: Linearization| Grasp::new(case.contacts.clone(), l).expect("valid");
        let mut inner = Polar::new(grasp(lin));
        let mut outer = Polar::new(grasp(lin.circumscribed()));
        for (i, w) in case.wrenches.iter().enumerate() {
            let n = native.distribute(w);
            let (p, q) = (inner.distribute(w), outer.distribute(w));
            match &n {
                Err(DistributeError::Infeasible { .. }) => assert!(
                    matches!(p, Err(DistributeError::Infeasible { .. })),
                    "{} #{i}: exact infeasible, inscribed {p:?}",
                    case.label
                ),
                Ok(d) => {
                    if let Ok(p) = &p {
                        assert!(d.s <= p.s * (1.0 + 1e-8), "{} #{i}", case.label);
                    }
                    // The circumscribed cones contain the exact ones.
                    let q = q.unwrap_or_else(|e| panic!("{} #{i}: outer {e}", case.label));
                    assert!(q.s <= d.s * (1.0 + 1e-8), "{} #{i}", case.label);
                }
                Err(e) => panic!("{} #{i}: native {e}", case.label),
            }
        }
    }
}

#[test]
fn zero_wrench_needs_no_force_and_a_rank_deficient_grasp_refuses_what_it_cannot_make() {
    // Six frictionless fingers on a sphere: their moments are round-off (normals through the
    // centre), so a pure moment cannot be balanced, with a certificate; a force can.
    let cases = suite::random_cases(300);
    let case = cases
        .iter()
        .find(|c| c.label.contains("[Frictionless]") && c.contacts.len() >= 6)
        .expect("a frictionless grasp");
    let mut native = Native::new(case.contacts.clone());
    let zero = native.distribute(&Wrench::zeros()).expect("zero wrench");
    assert_eq!(zero.s, 0.0);
    let moment = Wrench::new(0.0, 0.0, 0.0, 0.0, 0.0, 40.0);
    let Err(DistributeError::Infeasible { certificate: u }) = native.distribute(&moment) else {
        panic!("a pure moment cannot be balanced");
    };
    certifies(&case.contacts, &moment, &u).expect("the certificate holds");
}

/// The two ways of the native solver are independent methods (Newton's method on the active
/// set read off an LP, and an interior point): on the flask in both soft models, cold, every
/// point is answered by the active set, and equals the interior point's answer to `AGREE`
/// (the interior point's forces balance the wrench to `FEAS_TOL` only, which moves its `s` by
/// about that much; the active set's balance it to round-off); on the agreement suite they
/// agree to 1e-6 wherever both answer (forces far larger than the wrench, where the interior
/// point's residual moves its `s` most, are common there; the suite's test above holds the
/// active set to `AGREE` against clarabel at its tightest).
#[test]
fn the_active_set_and_the_interior_point_agree() {
    let check = |label: &str, i: usize, a: &Native, b: &Native, sa: f64, sb: f64, rel: f64| {
        let tol = rel * sa.abs().max(sb.abs()) + 1e-300;
        assert!(
            (sa - sb).abs() <= tol,
            "{label} #{i}: active set {sa}, interior point {sb}, bounds {:?} {:?}",
            a.bounds(),
            b.bounds()
        );
    };
    for model in [
        sfc_core::Model::soft_linear(0.2, 0.4).expect("valid"),
        sfc_core::Model::soft_elliptic(0.2, 0.4).expect("valid"),
    ] {
        let s = sfc_scenarios::flask::scenario(301, model).expect("the flask");
        let mut active = Native::new(s.contacts.clone()).warm_start(false);
        let mut ipm = Native::new(s.contacts.clone())
            .warm_start(false)
            .interior_point_only();
        for (i, w) in s.wrenches.iter().enumerate() {
            let a = active.distribute(w).expect("force closure");
            assert_eq!(active.last_path(), Some(Path::ActiveSet), "flask #{i}");
            verify(&s.contacts, w, &a, Tolerance::default()).expect("verify");
            let b = ipm.distribute(w).expect("force closure");
            assert_eq!(ipm.last_path(), Some(Path::InteriorPoint));
            check("flask", i, &active, &ipm, a.s, b.s, AGREE);
        }
    }
    let (mut both, mut by_active) = (0, 0);
    for case in cases() {
        let mut active = Native::new(case.contacts.clone());
        let mut ipm = Native::new(case.contacts.clone()).interior_point_only();
        for (i, w) in case.wrenches.iter().enumerate() {
            if let (Ok(a), Ok(b)) = (active.distribute(w), ipm.distribute(w)) {
                both += 1;
                if active.last_path() == Some(Path::ActiveSet) {
                    by_active += 1;
                }
                check(&case.label, i, &active, &ipm, a.s, b.s, 1e-6);
            }
        }
    }
    // The active set is the main path: it answers nearly everything the interior point does
    // (measured: 90%; the rest are mostly the exact rings, whose optimal forces are not unique,
    // so that Newton's system is singular at the optimum, and the interior point answers them).
    assert!(
        both > 3000 && by_active * 100 > 85 * both,
        "{by_active} of {both}"
    );
}

/// A grasp of many contacts (240 soft-elliptic fingers on a sphere, random wrenches): the
/// interior point on a working set of the most loaded blocks, grown until its optimum loads no
/// other block above 1, equals clarabel on the whole problem to `AGREE`.
#[test]
fn many_contacts_are_solved_on_a_working_set() {
    use sfc_scenarios::generate::{self, GraspSpec, ModelKind, Shape};
    let spec = GraspSpec::new(Shape::Sphere { radius: 40.0 }, 240, ModelKind::SoftElliptic);
    let mut rng = generate::rng(11);
    let contacts = spec.sample(&mut rng).expect("a grasp");
    let wrenches = generate::wrenches(&mut rng, 8, 2.0, 80.0);
    let mut native = Native::new(contacts.clone()).warm_start(false);
    let mut clarabel = Clarabel::with_tolerance(contacts.clone(), 1e-12).expect("builds");
    let mut working = 0;
    for (i, w) in wrenches.iter().enumerate() {
        let n = native.distribute(w).expect("force closure");
        verify(&contacts, w, &n, Tolerance::default()).expect("verify");
        if native.last_path() == Some(Path::WorkingSet) {
            working += 1;
        }
        let c = clarabel.distribute(w).expect("force closure");
        assert!(
            (n.s - c.s).abs() <= AGREE * c.s,
            "#{i}: native {} ({:?}), clarabel {}",
            n.s,
            native.last_path(),
            c.s
        );
    }
    assert!(working > 0, "the working set answered none");
}

/// Degenerate optima of the hard cases' rings (a pure moment on two or eight point contacts on a
/// ring, soft fingers on a ring): the optimality conditions have no unique solution (`y` moves
/// along an edge of optima), which the least-norm Newton step handles; native then answers,
/// certified, what clarabel answers.
/// The last five: two antipodal soft-elliptic fingers of `mu` between 0.003 and 0.023, solved
/// after the case's earlier wrenches as the soak solves them. Near the optimum a full
/// interior-point step unbalanced forces already balanced to 1e-9 and the iterate then stuck at
/// a cone's boundary: the normal equations' matrix had eigenvalues below its round-off (on
/// 76374, `mu = 0.003`, spin friction 49 mm on a grasp of 1.2 mm, from 1.5e8 down to 4e-9), and
/// the forces' steps, formed as differences of terms `1e8` times larger, unbalanced them. The
/// Newton system is now solved as the least-squares problem it is (`lsq.rs`).
#[test]
fn degenerate_optima_on_rings_are_answered_and_equal_clarabel() {
    for (seed, wrench) in [
        (7824, 2),
        (10424, 2),
        (17664, 2),
        (29464, 2),
        (27609, 0),
        (72544, 0),
        (1031869, 0),
        (1068449, 1),
        (1074239, 0),
        (76374, 0),
    ] {
        let case = sfc_scenarios::hard::case(seed).expect("the case");
        let w = case.wrenches[wrench];
        let mut native = Native::new(case.contacts.clone());
        // The case's wrenches in order up to this one, as the soak solves them.
        for earlier in &case.wrenches[..wrench] {
            let _ = native.distribute(earlier);
        }
        let a = native
            .distribute(&w)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        verify(&case.contacts, &w, &a, Tolerance::uniform(1e-8))
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let (lower, upper) = native.bounds().expect("certified bounds");
        assert!(
            upper - lower <= GAP_TOL * upper,
            "seed {seed}: {lower} {upper}"
        );
        let mut clarabel = Clarabel::with_tolerance(case.contacts.clone(), 1e-12).expect("built");
        let b = clarabel.distribute(&w).expect("clarabel answers");
        assert!(
            (a.s - b.s).abs() <= 1e-6 * b.s,
            "seed {seed}: native {} clarabel {}",
            a.s,
            b.s
        );
    }
}

/// Hard cases whose polar set is unbounded along directions the objective does not see: the
/// interior point's iterate drifted out along them, so that its point at the limit was too long
/// for its loads' round-off (the first seven) or it broke down before the limit (the next two).
/// The bounded problem's point proves them; clarabel's own certificate agrees. The next broke
/// down with no point to offer: the ray of the circumscribed cones proves it. The last (nine
/// coplanar contacts of spin friction down to 0.0025 mm on a grasp of 4000 mm) broke down at a
/// cone's boundary while it climbed, until the Newton system was solved as a least-squares
/// problem.
#[test]
fn wrenches_that_cannot_be_balanced_are_proven_where_the_iterate_drifts() {
    let drifting = [
        (5218, 1),
        (21136, 2),
        (45017, 2),
        (55807, 0),
        (79768, 1),
        (93196, 1),
        (94546, 0),
        (31615, 0),
        (57486, 2),
        (1019101, 1),
        (34966, 1),
        // Coplanar: the first box's solve ends on neither, a larger box proves it.
        (49811, 2),
    ];
    for (seed, wrench) in drifting {
        let case = sfc_scenarios::hard::case(seed).expect("the case");
        let w = case.wrenches[wrench];
        let mut native = Native::new(case.contacts.clone());
        let u = match native.distribute(&w) {
            Err(DistributeError::Infeasible { certificate }) => certificate,
            other => panic!("seed {seed} wrench {wrench}: {other:?}"),
        };
        certifies(&case.contacts, &w, &u)
            .unwrap_or_else(|e| panic!("seed {seed} wrench {wrench}: {e}"));
        let mut clarabel = Clarabel::with_tolerance(case.contacts.clone(), 1e-12).expect("built");
        let v = match clarabel.distribute(&w) {
            Err(DistributeError::Infeasible { certificate }) => certificate,
            other => panic!("seed {seed} wrench {wrench}: clarabel {other:?}"),
        };
        certifies(&case.contacts, &w, &v)
            .unwrap_or_else(|e| panic!("seed {seed} wrench {wrench}, clarabel: {e}"));
    }
}
