//! The CSV files of reports/, with fixed columns: other tools read them by name, so
//! columns are only ever added, never renamed or reordered.
//!
//! Fields are numbers or plain words (no commas, quotes or newlines), so no quoting is needed.
//! An empty field means "does not apply" (no `J` for the SOCP, no excess where nothing was
//! compared); `inf` is an infinite excess (the linearized cones could not balance a wrench the
//! exact ones can).

use sfc_study::Study;
use std::fmt::Write as _;

/// `reports/sweep.csv`'s columns: the first release's first, then the added ones.
pub const SWEEP_COLUMNS: &[&str] = &[
    "scenario",
    "model",
    "j",
    "k",
    "edges_per_contact",
    "primitive_wrenches",
    "method",
    "excess_median",
    "excess_p95",
    "excess_max",
    "time_median_ns",
    "iterations_median",
    "step4_corrections",
    "linearization",
    "label",
    "accuracy_samples",
    "infeasible",
    "timing_samples",
    "solves",
    "failures",
    "pareto_time",
    "pareto_edges",
    "gap_median",
    "gap_max",
    "bracket_violations",
    "unproven",
    "q1_error_median",
    "q1_error_p95",
    "q1_error_max",
    "q1_samples",
    "q1_failures",
    "q1_time_median_ns",
];

/// `reports/scaling.csv`'s columns.
pub const SCALING_COLUMNS: &[&str] = &[
    "method",
    "m",
    "l",
    "ml",
    "time_median_ns",
    "slope",
    "slope_low",
    "slope_high",
    "series",
    "samples",
    "failures",
];

/// `reports/recommend.csv`'s columns.
pub const RECOMMEND_COLUMNS: &[&str] = &[
    "model",
    "tolerance",
    "j",
    "k",
    "edges_per_contact",
    "excess_p95",
    "time_median_ns",
    "scenario",
    "linearization",
    "judged_by",
    "q1_error_p95",
    "q1_time_median_ns",
];

/// `reports/q1-standins.csv`'s columns.
pub const Q1_STANDIN_COLUMNS: &[&str] = &[
    "scenario",
    "model",
    "standin",
    "edges_per_contact",
    "q1_error_median",
    "q1_error_p95",
    "q1_error_max",
    "q1_samples",
    "q1_failures",
];

/// `reports/flask-forces.csv`'s columns.
pub const FLASK_COLUMNS: &[&str] = &[
    "t", "method", "finger", "f_n", "f_o", "f_t", "f_s", "s", "model",
];

/// A CSV field.
trait Field {
    fn field(&self) -> String;
}

impl Field for f64 {
    fn field(&self) -> String {
        if self.is_nan() {
            String::new()
        } else if self.is_infinite() {
            if *self > 0.0 { "inf" } else { "-inf" }.to_string()
        } else if *self != 0.0 && (self.abs() < 1e-4 || self.abs() >= 1e15) {
            format!("{self:e}")
        } else {
            format!("{self}")
        }
    }
}
impl Field for usize {
    fn field(&self) -> String {
        self.to_string()
    }
}
impl Field for u64 {
    fn field(&self) -> String {
        self.to_string()
    }
}
impl Field for bool {
    fn field(&self) -> String {
        self.to_string()
    }
}
impl Field for String {
    fn field(&self) -> String {
        self.clone()
    }
}
impl<T: Field> Field for Option<T> {
    fn field(&self) -> String {
        self.as_ref().map_or(String::new(), Field::field)
    }
}

fn table(columns: &[&str], rows: impl Iterator<Item = Vec<String>>) -> String {
    let mut out = columns.join(",");
    out.push('\n');
    for r in rows {
        debug_assert_eq!(r.len(), columns.len());
        let _ = writeln!(out, "{}", r.join(","));
    }
    out
}

/// `sweep.csv`.
pub fn sweep(study: &Study) -> String {
    let rows = &study.sweep;
    let by_time = sfc_study::recommend::pareto(rows, |r| r.time_median_ns);
    let by_edges = sfc_study::recommend::pareto(rows, |r| r.edges_per_contact.map(|e| e as f64));
    table(
        SWEEP_COLUMNS,
        rows.iter().enumerate().map(|(i, r)| {
            vec![
                r.scenario.field(),
                r.model.field(),
                r.j.field(),
                r.k.field(),
                r.edges_per_contact.field(),
                r.primitive_wrenches.field(),
                r.method.field(),
                r.excess_median.field(),
                r.excess_p95.field(),
                r.excess_max.field(),
                r.time_median_ns.field(),
                r.iterations_median.field(),
                r.step4_corrections.field(),
                r.linearization.field(),
                r.label.field(),
                r.accuracy_samples.field(),
                r.infeasible.field(),
                r.timing_samples.field(),
                r.solves.field(),
                r.failures.field(),
                by_time[i].field(),
                by_edges[i].field(),
                r.gap_median.field(),
                r.gap_max.field(),
                r.bracket_violations.field(),
                r.unproven.field(),
                r.q1_error_median.field(),
                r.q1_error_p95.field(),
                r.q1_error_max.field(),
                r.q1_samples.field(),
                r.q1_failures.field(),
                r.q1_time_median_ns.field(),
            ]
        }),
    )
}

/// `scaling.csv`.
pub fn scaling(study: &Study) -> String {
    table(
        SCALING_COLUMNS,
        study.scaling.iter().map(|r| {
            vec![
                r.method.field(),
                r.m.field(),
                r.l.field(),
                r.ml.field(),
                r.time_median_ns.field(),
                r.slope.field(),
                r.slope_low.field(),
                r.slope_high.field(),
                r.series.field(),
                r.samples.field(),
                r.failures.field(),
            ]
        }),
    )
}

/// `recommend.csv`.
pub fn recommend(study: &Study) -> String {
    table(
        RECOMMEND_COLUMNS,
        study.recommend.iter().map(|r| {
            vec![
                r.model.field(),
                r.tolerance.field(),
                r.j.field(),
                r.k.field(),
                r.edges_per_contact.field(),
                r.excess_p95.field(),
                r.time_median_ns.field(),
                r.scenario.field(),
                r.linearization.field(),
                r.judged_by.field(),
                r.q1_error_p95.field(),
                r.q1_time_median_ns.field(),
            ]
        }),
    )
}

/// `q1-standins.csv`.
pub fn q1_standins(study: &Study) -> String {
    table(
        Q1_STANDIN_COLUMNS,
        study.q1_standins.iter().map(|r| {
            vec![
                r.scenario.field(),
                r.model.field(),
                r.standin.field(),
                r.edges_per_contact.field(),
                r.q1_error_median.field(),
                r.q1_error_p95.field(),
                r.q1_error_max.field(),
                r.q1_samples.field(),
                r.q1_failures.field(),
            ]
        }),
    )
}

/// `flask-forces.csv`.
pub fn flask(study: &Study) -> String {
    forces(&study.flask)
}

/// Forces along a trajectory in the columns of `flask-forces.csv` ([`FLASK_COLUMNS`]).
pub fn forces(rows: &[sfc_study::flask::FlaskRow]) -> String {
    table(
        FLASK_COLUMNS,
        rows.iter().map(|r| {
            vec![
                r.t.field(),
                r.method.field(),
                r.finger.field(),
                r.f_n.field(),
                r.f_o.field(),
                r.f_t.field(),
                r.f_s.field(),
                r.s.field(),
                r.model.field(),
            ]
        }),
    )
}
