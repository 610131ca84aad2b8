//! The study against independent references: the check value of docs/equations.md for the flask, inscription
//! (linearized `s` >= exact `s`), refinement (a finer `J` is more accurate), and the row logic of
//! the recommendation and the Pareto front on hand-made rows.

use sfc_study::recommend::{pareto, recommend};
use sfc_study::sweep::{self, SweepRow};
use sfc_study::timing::Budget;
use sfc_study::{Config, Method, Silent, sets};
use std::time::Duration;

fn tiny() -> Config {
    Config {
        j_values: vec![3, 4, 10, 24],
        k_values: vec![1, 2],
        flask_points: 11,
        m_values: vec![4, 7],
        grasps_per_shape_m: 1,
        wrenches_per_grasp: 3,
        timing_grasps: 1,
        timing_flask_points: 3,
        budget: Budget {
            time: Duration::from_millis(1),
            min_samples: 1,
            max_samples: 3,
        },
        scaling_max_ml: 200,
        scaling_wrenches: 4,
        scaling_budget: Budget {
            time: Duration::from_millis(1),
            min_samples: 1,
            max_samples: 3,
        },
    }
}

fn sweep_rows() -> Vec<SweepRow> {
    let config = tiny();
    let sets = sets::sets(&config);
    sweep::run(
        &config,
        &sets,
        &[
            Method::PolarCold,
            Method::L1lp("microlp"),
            Method::Socp("native"),
        ],
        &Silent,
    )
    .0
}

#[test]
fn sweep_is_inscribed_refines_with_j_and_every_answer_verifies() {
    let rows = sweep_rows();
    assert!(!rows.is_empty());
    for r in &rows {
        assert_eq!(r.failures, 0, "{r:?}");
        assert_eq!(r.unproven, 0, "{r:?}");
        // The inscribed cones of different J are not nested, so a grasp that is force-closure
        // at J = 3 may not be at J = 4: such wrenches count as infinite excess.
        if r.infeasible > 0 {
            assert_eq!(r.excess_max, Some(f64::INFINITY), "{r:?}");
        }
        if r.method != "socp" {
            // Inscribed cones: never better than the exact optimum (up to the SOCP's 1e-10 and
            // the polar LP's tolerance).
            let min = r.excess_median.expect("compared");
            assert!(min >= -1e-7, "{r:?}");
            assert!(r.excess_max >= r.excess_p95 && r.excess_p95 >= r.excess_median);
            assert!(r.time_median_ns.is_some_and(|t| t > 0.0), "{r:?}");
            // The certificate holds the exact optimum and bounds the true excess.
            assert_eq!(r.bracket_violations, 0, "{r:?}");
            if r.method == "polar" {
                let (g, e) = (r.gap_max.expect("gap"), r.excess_max.expect("excess"));
                assert!(g >= e - 1e-6, "gap {g} below excess {e}: {r:?}");
            }
        } else {
            assert!(r.j.is_none() && r.excess_p95.is_none());
        }
    }
    // Every set has the MuJoCo row, the elliptic ones GraspIt's too.
    for model in ["point", "soft-linear", "soft-elliptic"] {
        assert!(
            rows.iter()
                .any(|r| r.model == model && r.label == "mujoco-condim4")
        );
    }
    assert!(rows.iter().any(|r| r.model == "soft-elliptic"
        && r.label == "graspit"
        && r.edges_per_contact == Some(20)));
    // Refinement: at K = 1, the p95 excess falls from J = 3 to 10 to 24 in every set.
    for scenario in ["flask", "random"] {
        for model in ["point", "soft-linear", "soft-elliptic"] {
            let p95 = |j: usize| {
                rows.iter()
                    .find(|r| {
                        r.scenario == scenario
                            && r.model == model
                            && r.method == "polar"
                            && r.linearization == "paper"
                            && r.j == Some(j)
                            && r.k == Some(1)
                    })
                    .and_then(|r| r.excess_p95)
            };
            if let (Some(a), Some(b), Some(c)) = (p95(3), p95(10), p95(24)) {
                assert!(a > b && b > c, "{scenario} {model}: {a} {b} {c}");
            } else {
                assert!(
                    scenario == "flask" && model == "point",
                    "{scenario} {model} missing"
                );
            }
        }
    }
}

/// Q1 of the inscribed cones never exceeds the exact cones' (up to the exact bracket's width),
/// falls with `J`, and the stand-ins (all inscribed in the soft-finger cone, the point cone the
/// most) are judged on every grasp whose exact Q1 is known.
#[test]
fn q1_errors_are_inscribed_refine_with_j_and_judge_the_standins() {
    let config = tiny();
    let sets = sets::sets(&config);
    let (rows, summaries, standins) = sweep::run(&config, &sets, &[Method::PolarCold], &Silent);
    let tol = sfc_study::q1::TOL;
    for r in rows.iter().filter(|r| r.method == "polar") {
        assert_eq!(r.q1_failures, 0, "{r:?}");
        let (Some(med), Some(max)) = (r.q1_error_median, r.q1_error_max) else {
            panic!("no Q1 error: {r:?}");
        };
        assert!(med >= -tol && max <= 1.0, "{r:?}");
        assert!(r.q1_time_median_ns.is_some_and(|t| t > 0.0), "{r:?}");
    }
    for r in rows.iter().filter(|r| r.method == "socp") {
        assert!(r.q1_error_p95.is_none() && r.q1_samples == 0, "{r:?}");
    }
    for scenario in ["flask", "random"] {
        for model in ["point", "soft-linear", "soft-elliptic"] {
            let p95 = |j: usize| {
                rows.iter()
                    .find(|r| {
                        r.scenario == scenario
                            && r.model == model
                            && r.method == "polar"
                            && r.linearization == "paper"
                            && r.j == Some(j)
                            && r.k == Some(1)
                    })
                    .and_then(|r| r.q1_error_p95)
            };
            if let (Some(a), Some(b)) = (p95(3), p95(24)) {
                assert!(a > 5.0 * b, "{scenario} {model}: J = 3 {a}, J = 24 {b}");
            }
        }
    }
    for set in &summaries {
        let of_set: Vec<_> = standins
            .iter()
            .filter(|r| r.scenario == set.scenario && r.model == set.model)
            .collect();
        if set.model == "point" {
            assert!(of_set.is_empty());
            continue;
        }
        assert_eq!(of_set.len(), 3, "{set:?}");
        for r in of_set {
            assert_eq!(r.q1_samples + r.q1_failures, set.q1_bracketed, "{r:?}");
            assert!(r.q1_error_median.is_some_and(|e| e >= -tol), "{r:?}");
        }
    }
}

#[test]
fn flask_figure_matches_the_check_value_of_docs_equations() {
    let (rows, failures) = sfc_study::flask::run(&tiny());
    assert_eq!(failures, 0);
    let at0 = |method: &str| {
        rows.iter()
            .find(|r| r.t == 0.0 && r.model == "soft-linear" && r.method == method)
            .map(|r| r.s)
            .expect("t = 0 solved")
    };
    // docs/equations.md: about 15.693 N at t = 0, soft-linear, J = 10, K = 1.
    assert!((at0("polar") - 15.693).abs() < 5e-4, "{}", at0("polar"));
    let exact = at0("socp");
    assert!(
        exact < at0("polar") && exact > 0.99 * at0("polar"),
        "{exact}"
    );
    // Three fingers per point and method, s the sum of the normal forces.
    let polar0: Vec<_> = rows
        .iter()
        .filter(|r| r.t == 0.0 && r.model == "soft-linear" && r.method == "polar")
        .collect();
    assert_eq!(polar0.len(), 3);
    let sum: f64 = polar0.iter().map(|r| r.f_n).sum();
    assert!((sum - polar0[0].s).abs() < 1e-9 * sum);
}

fn row(j: usize, edges: usize, p95: f64, time: f64) -> SweepRow {
    SweepRow {
        scenario: "random".into(),
        model: "point".into(),
        j: Some(j),
        k: Some(1),
        linearization: "paper".into(),
        label: String::new(),
        edges_per_contact: Some(edges),
        primitive_wrenches: Some(edges * 3),
        method: "polar".into(),
        accuracy_samples: 10,
        excess_median: Some(p95 / 2.0),
        excess_p95: Some(p95),
        excess_max: Some(p95 * 2.0),
        infeasible: 0,
        time_median_ns: Some(time),
        timing_samples: 3,
        iterations_median: Some(3.0),
        step4_corrections: 0,
        solves: 10,
        failures: 0,
        unproven: 0,
        gap_median: Some(p95),
        gap_max: Some(p95 * 3.0),
        bracket_violations: 0,
        q1_error_median: None,
        q1_error_p95: None,
        q1_error_max: None,
        q1_samples: 0,
        q1_failures: 0,
        q1_time_median_ns: None,
    }
}

/// A row whose Q1 errors are known: `q1` its p95, the Q1's time `q1_time`.
fn row_q1(j: usize, p95: f64, q1: f64, q1_time: f64) -> SweepRow {
    SweepRow {
        q1_error_median: Some(q1 / 2.0),
        q1_error_p95: Some(q1),
        q1_error_max: Some(q1),
        q1_samples: 5,
        q1_time_median_ns: Some(q1_time),
        ..row(j, j, p95, 100.0)
    }
}

/// The recommendation judged by Q1 reads the Q1 column only, and comes after the excess's.
#[test]
fn recommendation_by_q1_is_the_fewest_edges_whose_q1_error_is_within_tolerance() {
    let rows = vec![
        row_q1(4, 0.5, 0.09, 10.0),
        row_q1(8, 0.05, 0.2, 20.0),
        row_q1(16, 0.009, 0.008, 40.0),
        row_q1(24, 0.0005, 0.002, 60.0),
        row_q1(32, 0.0004, 0.0009, 80.0),
    ];
    let rec = recommend(&rows);
    assert_eq!(rec.len(), 6);
    let by = |judge: &str| -> Vec<Option<usize>> {
        rec.iter()
            .filter(|r| r.judged_by == judge)
            .map(|r| r.j)
            .collect()
    };
    assert_eq!(by("excess"), vec![Some(8), Some(16), Some(24)]);
    // J = 4 is within 10% on Q1 though not on the excess; 0.1% needs J = 32.
    assert_eq!(by("q1"), vec![Some(4), Some(16), Some(32)]);
    assert!(rec[..3].iter().all(|r| r.judged_by == "excess"));
    assert_eq!(rec[3].q1_error_p95, Some(0.09));
    assert_eq!(rec[3].q1_time_median_ns, Some(10.0));
}

#[test]
fn recommendation_is_the_fewest_edges_within_tolerance() {
    let rows = vec![
        row(3, 3, 0.5, 100.0),
        row(8, 8, 0.05, 300.0),
        row(6, 6, 0.08, 900.0),
        row(16, 16, 0.009, 500.0),
        row(32, 32, 0.0005, 800.0),
    ];
    let rec = recommend(&rows);
    assert_eq!(rec.len(), 3);
    // 0.1: J = 6 (6 edges) beats J = 8 despite its time; 0.01: J = 16; 0.001: J = 32.
    assert_eq!(rec[0].j, Some(6));
    assert_eq!(rec[1].j, Some(16));
    assert_eq!(rec[2].j, Some(32));
    let none = recommend(&rows[..1]);
    assert!(none.iter().all(|r| r.j.is_none() || r.tolerance >= 0.5));
}

#[test]
fn pareto_front_keeps_only_undominated_cells() {
    let rows = vec![
        row(3, 3, 0.5, 100.0),
        row(6, 6, 0.08, 900.0),
        row(8, 8, 0.05, 300.0),
        row(16, 16, 0.009, 500.0),
    ];
    let by_time = pareto(&rows, |r| r.time_median_ns);
    // J = 6 is slower and less accurate than J = 8.
    assert_eq!(by_time, vec![true, false, true, true]);
    let by_edges = pareto(&rows, |r| r.edges_per_contact.map(|e| e as f64));
    assert_eq!(by_edges, vec![true, true, true, true]);
}

#[test]
fn scaling_fits_every_method_and_every_answer_verifies() {
    let config = tiny();
    let rows = sfc_study::scaling::run(
        &config,
        &[Method::PolarCold, Method::Socp("native")],
        &Silent,
    );
    assert!(
        rows.iter().all(|r| r.failures == 0 && r.ml <= 200),
        "{rows:?}"
    );
    // m-series points at ml = 36, 72, 144: three points, so a slope with an interval.
    let polar_m: Vec<_> = rows
        .iter()
        .filter(|r| r.method == "polar" && r.series == "m")
        .collect();
    assert_eq!(polar_m.len(), 3);
    assert!(
        polar_m
            .iter()
            .all(|r| r.slope.is_some() && r.slope_low <= r.slope)
    );
}

/// A user's set: timed wrenches evenly spaced over all its wrenches (grasp after grasp), a mix
/// of models labelled `mixed` and swept on the widest model's grid, an empty set refused.
#[test]
fn a_users_set_spreads_its_timing_and_names_a_mix_of_models() {
    use sfc_core::Model;
    use sfc_scenarios::generate::ModelKind;
    let linear = sfc_scenarios::flask::scenario(10, Model::SoftLinear { mu: 0.2, mu_s: 0.4 })
        .expect("the flask");
    let elliptic = sfc_scenarios::flask::scenario(4, Model::SoftElliptic { mu: 0.2, mu_s: 0.4 })
        .expect("the flask");
    let inst = |s: &sfc_scenarios::Scenario| sets::Instance {
        contacts: s.contacts.clone(),
        wrenches: s.wrenches.clone(),
        times: s.times.clone(),
    };
    let set = sets::user("db", vec![inst(&linear), inst(&elliptic)], 7).expect("a set");
    assert_eq!(set.model, ModelKind::SoftElliptic);
    assert_eq!(set.model_label, "mixed");
    // 14 wrenches, 7 timed: every second one, 0, 2, .., 12, across both grasps.
    assert_eq!(set.timing, vec![vec![0, 2, 4, 6, 8], vec![0, 2]]);
    let all = sets::user("one", vec![inst(&linear)], 50).expect("a set");
    assert_eq!(all.model_label, "soft-linear");
    assert_eq!(all.timing, vec![(0..10).collect::<Vec<_>>()]);
    let mut empty = inst(&linear);
    empty.wrenches.clear();
    assert!(sets::user("none", vec![empty], 5).is_none());
}
