//! Grasps on which an independent check of the exact solvers found a fault, kept as files in
//! `tests/cases/`. Each answer is judged by what does not depend on the solver that gave it:
//! `verify` on the forces, a rigorous lower bound (weak duality with its round-off bounded,
//! `sfc_core::exact_lower_bound`) from the other backend's dual point, and
//! `sfc_core::certifies_infeasible` on every "infeasible".

use sfc_core::{
    Contact, DistributeError, Distribution, Distributor, Tolerance, Wrench, certifies_infeasible,
    exact_lower_bound, verify,
};
use sfc_scenarios::Scenario;
use sfc_socp::{Clarabel, GAP_TOL, Native};

fn case(name: &str) -> Scenario {
    let path = format!("{}/tests/cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Scenario::from_json(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Both exact backends, the native one first.
fn backends(contacts: &[Contact]) -> [(&'static str, Box<dyn Distributor>); 2] {
    [
        ("native", Box::new(Native::new(contacts.to_vec()))),
        (
            "clarabel",
            Box::new(Clarabel::with_tolerance(contacts.to_vec(), 1e-12).expect("builds")),
        ),
    ]
}

/// The best rigorous lower bound that any backend's dual point gives for `w`.
fn rigorous_lower(contacts: &[Contact], w: &Wrench, answers: &[&Distribution]) -> f64 {
    answers
        .iter()
        .filter_map(|d| d.dual.as_ref())
        .filter_map(|u| exact_lower_bound(contacts, w, u))
        .fold(0.0, f64::max)
}

/// An optimal answer must not lie below the best rigorous lower bound by more than `GAP_TOL`.
fn not_below(label: &str, s: f64, lower: f64) {
    assert!(
        s >= lower - GAP_TOL * lower.max(f64::MIN_POSITIVE),
        "{label}: s = {s} lies {:.3e} (relative) below the rigorous bound {lower}",
        (lower - s) / lower
    );
}

#[test]
fn after_a_history_the_answer_is_the_optimum_of_the_wrench_alone() {
    let history = case("below-optimum-after-history");
    let alone = case("below-optimum-alone");
    let last = *history.wrenches.last().expect("wrenches");
    assert_eq!(alone.wrenches, vec![last]);
    for ((name, mut method), (_, mut fresh)) in backends(&history.contacts)
        .into_iter()
        .zip(backends(&alone.contacts))
    {
        let mut after = None;
        for (i, w) in history.wrenches.iter().enumerate() {
            match method.distribute(w) {
                Ok(d) => {
                    verify(&history.contacts, w, &d, Tolerance::default())
                        .unwrap_or_else(|e| panic!("{name} #{i}: {e}"));
                    after = Some(d);
                }
                Err(DistributeError::Infeasible { certificate }) => {
                    certifies_infeasible(&history.contacts, w, &certificate)
                        .unwrap_or_else(|e| panic!("{name} #{i}: {e}"));
                    after = None;
                }
                Err(e) => panic!("{name} #{i}: {e}"),
            }
        }
        let after = after.expect("the last wrench is balanced");
        let after = &after;
        let single = fresh
            .distribute(&last)
            .expect("the wrench alone is balanced");
        let lower = rigorous_lower(&history.contacts, &last, &[after, &single]);
        not_below(&format!("{name} after the history"), after.s, lower);
        not_below(&format!("{name} alone"), single.s, lower);
        // The optimum (28.2836215309 N) does not depend on what was solved before.
        assert!(
            (after.s - single.s).abs() <= 1e-9 * single.s,
            "{name}: {} after the history, {} alone",
            after.s,
            single.s
        );
        assert!(
            (single.s - 28.283_621_530_9).abs() <= 1e-8 * single.s,
            "{name}: {}",
            single.s
        );
    }
}

#[test]
fn balanceable_wrenches_on_a_near_duplicate_contact_are_answered_and_agree() {
    let sc = case("near-duplicate-balanceable");
    let [(_, mut native), (_, mut clarabel)] = backends(&sc.contacts);
    let mut optimal = 0;
    for (i, w) in sc.wrenches.iter().enumerate() {
        let n = native.distribute(w);
        let c = clarabel.distribute(w);
        match (&n, &c) {
            (Ok(n), Ok(c)) => {
                optimal += 1;
                verify(&sc.contacts, w, n, Tolerance::default())
                    .unwrap_or_else(|e| panic!("#{i}: {e}"));
                let lower = rigorous_lower(&sc.contacts, w, &[n, c]);
                not_below(&format!("native #{i}"), n.s, lower);
                assert!(
                    (n.s - c.s).abs() <= 1e-8 * c.s.max(1.0),
                    "#{i}: native {}, clarabel {}",
                    n.s,
                    c.s
                );
            }
            (Err(DistributeError::Infeasible { certificate }), _) => {
                certifies_infeasible(&sc.contacts, w, certificate)
                    .unwrap_or_else(|e| panic!("#{i}: {e}"));
                assert!(
                    c.is_err(),
                    "#{i}: clarabel balances what native calls infeasible"
                );
            }
            _ => panic!("#{i}: native {n:?}, clarabel {c:?}"),
        }
    }
    // Wrenches 1 and 5 lie inside contact 0's own cone.
    for i in [1, 5] {
        assert!(native.distribute(&sc.wrenches[i]).is_ok(), "#{i}");
    }
    let s1 = native.distribute(&sc.wrenches[1]).expect("balanced").s;
    assert!((s1 - 8.5624).abs() < 1e-4, "{s1}");
    assert!(optimal >= 2);
}

#[test]
fn a_wrench_just_off_a_coplanar_grasps_span_is_proven_infeasible() {
    let sc = case("coplanar-off-span");
    let w = sc.wrenches[0];
    let mut native = Native::new(sc.contacts.clone());
    match native.distribute(&w) {
        Err(DistributeError::Infeasible { certificate }) => {
            certifies_infeasible(&sc.contacts, &w, &certificate)
                .unwrap_or_else(|e| panic!("the certificate: {e}"));
        }
        other => panic!("{other:?}"),
    }
}
