//! Each section of the findings on a small fixed study: the numbers it prints, computed by hand
//! from the rows below.

use super::*;
use sfc_study::q1::StandinRow;
use sfc_study::recommend::RecommendRow;
use sfc_study::scaling::ScalingRow;
use sfc_study::sweep::{CrossCheck, SetSummary};

/// A polar row of the paper's linearization.
fn polar(scenario: &str, model: &str, (j, k, edges): (usize, usize, usize)) -> SweepRow {
    SweepRow {
        scenario: scenario.into(),
        model: model.into(),
        j: Some(j),
        k: Some(k),
        linearization: "paper".into(),
        edges_per_contact: Some(edges),
        method: "polar".into(),
        ..SweepRow::default()
    }
}

fn method(scenario: &str, model: &str, name: &str, time_ns: f64) -> SweepRow {
    SweepRow {
        scenario: scenario.into(),
        model: model.into(),
        method: name.into(),
        time_median_ns: Some(time_ns),
        ..SweepRow::default()
    }
}

fn sweep() -> Vec<SweepRow> {
    let paper = SweepRow {
        accuracy_samples: 301,
        excess_median: Some(0.00123),
        excess_p95: Some(0.00456),
        excess_max: Some(0.00789),
        time_median_ns: Some(2000.0),
        iterations_median: Some(7.0),
        solves: 50,
        step4_corrections: 7,
        gap_max: Some(0.009),
        q1_error_median: Some(0.01),
        q1_error_p95: Some(0.02),
        q1_error_max: Some(0.03),
        q1_samples: 1,
        q1_time_median_ns: Some(350_000.0),
        ..polar("flask", "soft-linear", (10, 1, 10))
    };
    let coarse = SweepRow {
        accuracy_samples: 301,
        excess_p95: Some(0.05),
        excess_max: Some(0.06),
        time_median_ns: Some(1000.0),
        solves: 50,
        gap_max: Some(0.12),
        ..polar("flask", "soft-linear", (4, 1, 4))
    };
    let microlp = SweepRow {
        j: Some(10),
        k: Some(1),
        linearization: "paper".into(),
        excess_p95: Some(0.00456),
        excess_max: Some(0.00789),
        iterations_median: Some(12.0),
        ..method("flask", "soft-linear", "l1lp-microlp", 40_000.0)
    };
    let mujoco = SweepRow {
        label: "mujoco-condim4".into(),
        excess_p95: Some(0.2),
        time_median_ns: Some(1500.0),
        ..polar("random", "point", (4, 1, 4))
    };
    let fewer = SweepRow {
        excess_p95: Some(0.1),
        time_median_ns: Some(1200.0),
        ..polar("random", "point", (3, 1, 3))
    };
    let graspit = SweepRow {
        linearization: "graspit".into(),
        label: "graspit".into(),
        excess_p95: Some(0.03),
        time_median_ns: Some(9000.0),
        ..polar("random", "soft-elliptic", (8, 2, 20))
    };
    let finer = SweepRow {
        excess_p95: Some(0.02),
        time_median_ns: Some(8000.0),
        ..polar("random", "soft-elliptic", (6, 2, 14))
    };
    vec![
        paper,
        coarse,
        microlp,
        method("flask", "soft-linear", "socp", 3000.0),
        method("flask", "soft-linear", "socp-clarabel", 125_000.0),
        mujoco,
        fewer,
        graspit,
        finer,
    ]
}

fn scaling() -> Vec<ScalingRow> {
    let row =
        |method: &str, series: &str, (m, l): (usize, usize), t: f64, slope: [f64; 3]| ScalingRow {
            method: method.into(),
            series: series.into(),
            m,
            l,
            ml: m * l,
            time_median_ns: Some(t),
            samples: 100,
            failures: 0,
            slope: Some(slope[0]),
            slope_low: Some(slope[1]),
            slope_high: Some(slope[2]),
        };
    let (m_fit, l_fit) = ([1.02, 0.98, 1.06], [0.95, 0.9, 1.0]);
    vec![
        row("polar", "m", (2, 12), 1000.0, m_fit),
        row("polar", "m", (8, 12), 4000.0, m_fit),
        row("polar", "l", (8, 3), 500.0, l_fit),
        row("polar", "l", (8, 12), 4000.0, l_fit),
        row("polar-warm", "l", (8, 3), 200.0, l_fit),
        row("polar-warm", "l", (8, 12), 3800.0, l_fit),
    ]
}

fn recommend() -> Vec<RecommendRow> {
    let base = RecommendRow {
        scenario: "flask".into(),
        model: "soft-linear".into(),
        linearization: "paper".into(),
        tolerance: 0.01,
        ..RecommendRow::default()
    };
    vec![
        RecommendRow {
            judged_by: "excess".into(),
            j: Some(10),
            k: Some(1),
            edges_per_contact: Some(10),
            excess_p95: Some(0.00456),
            time_median_ns: Some(2000.0),
            ..base.clone()
        },
        RecommendRow {
            judged_by: "q1".into(),
            j: Some(8),
            k: Some(1),
            edges_per_contact: Some(8),
            q1_error_p95: Some(0.009),
            q1_time_median_ns: Some(300_000.0),
            ..base.clone()
        },
        RecommendRow {
            judged_by: "q1".into(),
            tolerance: 0.001,
            ..base
        },
    ]
}

fn study() -> Study {
    Study {
        sweep: sweep(),
        sets: vec![SetSummary {
            scenario: "flask".into(),
            model: "soft-linear".into(),
            q1_bracketed: 1,
            ..SetSummary::default()
        }],
        scaling: scaling(),
        q1_standins: vec![StandinRow {
            scenario: "random".into(),
            model: "soft-elliptic".into(),
            standin: "mujoco-pyramid".into(),
            edges_per_contact: Some(4),
            q1_error_median: Some(0.43),
            q1_error_p95: Some(0.46),
            q1_error_max: Some(0.5),
            q1_samples: 100,
            q1_failures: 0,
        }],
        recommend: recommend(),
        crosscheck: vec![CrossCheck {
            scenario: "flask".into(),
            model: "soft-linear".into(),
            compared: 76,
            infeasible: 0,
            max_rel: 3.2e-10,
            mismatches: 0,
        }],
        ..Study::default()
    }
}

fn holds(text: &str, line: &str) {
    assert!(text.contains(line), "missing `{line}` in:\n{text}");
}

#[test]
fn the_paper_example_gives_the_cell_s_excess_and_every_method_against_polar() {
    let o = paper_example(&study());
    holds(&o, "| soft-linear | 10 | 301 | 0.123% | 0.456% | 0.789% |");
    // 40 us against polar's 2 us.
    holds(
        &o,
        "| l1lp-microlp | 40.0 us | 20.0x | 12 | 0.456% | 0.789% |",
    );
    holds(&o, "| socp | 3.000 us | 1.5x | - | (reference) |  |");
}

#[test]
fn the_scaling_section_gives_the_slopes_and_where_warm_stops_paying() {
    let o = scaling_slopes(&study());
    holds(
        &o,
        "| polar | 1.02 [0.98, 1.06] | 0.95 [0.90, 1.00] | 24 .. 96 | 4.000 us (ml = 96) |",
    );
    // Warm takes 200 / 500 = 0.40 of cold at l = 3 and 3800 / 4000 = 0.95 at l = 12.
    holds(
        &o,
        "warm takes 0.40 of cold's time at l = 3, and from l = 12 on it saves less than a tenth (0.95 at l = 12)",
    );
}

#[test]
fn the_step4_section_gives_the_rate_of_corrections() {
    // 7 corrections in 50 + 50 solves.
    holds(
        &step4_rates(&study()),
        "| flask | soft-linear | 1 | 100 | 7 | 7.00% |",
    );
}

#[test]
fn the_front_section_names_what_dominates_mujoco_and_graspit() {
    let o = front_section(&study());
    holds(
        &o,
        "| MuJoCo condim = 4 (J = 4, K = 1) | random | point | 4 | 20.000% | 1.500 us | no | no | J = 3, K = 1 (3 edges, p95 10.000%) |",
    );
    holds(
        &o,
        "| GraspIt! (rings 1, 5, 8, 5, 1) | random | soft-elliptic | 20 | 3.000% | 9.000 us | no | no | J = 6, K = 2 (14 edges, p95 2.000%) |",
    );
}

#[test]
fn the_recommendation_section_gives_the_recommended_cell() {
    holds(
        &recommendation_section(&study()),
        "| flask | soft-linear | 0.01 | (10, 1) | 10 | 0.456% | 2.000 us |",
    );
}

#[test]
fn the_certificate_section_gives_the_gap_over_the_excess() {
    // 0.009 / 0.00789 = 1.14 and 0.12 / 0.06 = 2.00; their median 1.57.
    holds(
        &certificate_tightness(&study()),
        "| flask | soft-linear | 2 | 1.57 | 1.14 .. 2.00 | 0.900% | 0.789% | 0 |",
    );
}

#[test]
fn the_q1_section_gives_the_cell_each_tolerance_needs_and_the_stand_ins_errors() {
    let o = q1_section(&study());
    holds(
        &o,
        "- flask, soft-linear: Q1 within 1% needs (J, K) = (8, 1) (8 edges, p95 0.900%, 300.0 us per Q1); within 0.1% needs (J, K) = none in the grid.",
    );
    holds(
        &o,
        "| flask | soft-linear | 1 | 1.000% | 2.000% | 3.000% | 350.0 us |",
    );
    holds(
        &o,
        "- random, soft-elliptic: on Q1, MuJoCo's pyramid by 43.000% (median; p95 46.000%) err.",
    );
}

#[test]
fn the_exact_section_gives_where_linearizing_stops_paying() {
    let o = exact_section(&study());
    holds(&o, "| flask | soft-linear | 76 | 0 | 3.2e-10 | 0 |");
    // Both polar cells (2 us and 1 us) are cheaper than native's 3 us; the finer has 10 edges.
    holds(
        &o,
        "| flask | soft-linear | 3.000 us | 125.0 us | 2 of 2 | J = 10, K = 1 (10) |",
    );
}

#[test]
fn each_readme_holds_its_sections() {
    let st = study();
    let prov = Provenance::default();
    let o = readme(&st, &prov);
    let sections = [
        paper_example(&st),
        scaling_slopes(&st),
        step4_rates(&st),
        front_section(&st),
        recommendation_section(&st),
        certificate_tightness(&st),
        q1_section(&st),
        exact_section(&st),
    ];
    for s in &sections {
        assert!(o.contains(s.as_str()), "{s}");
    }
    let u = user_readme(&st, &prov);
    let all = |_: &str| true;
    for s in [
        user_sets(&st),
        recommendations(&st, all),
        exact_against_linearized(&st, all),
        against_front(&st, all),
        q1_findings(&st, all),
    ] {
        assert!(u.contains(s.as_str()), "{s}");
    }
}
