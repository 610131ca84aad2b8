//! The recommended `(J, K)` per model and tolerance, read off the sweep.

use crate::sweep::SweepRow;

/// The tolerances of `reports/recommend.csv`.
pub const TOLERANCES: [f64; 3] = [0.1, 0.01, 0.001];

/// One row of `reports/recommend.csv`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RecommendRow {
    /// `flask` or `random`.
    pub scenario: String,
    /// The model.
    pub model: String,
    /// The tolerance on the p95 of what `judged_by` names.
    pub tolerance: f64,
    /// `excess` (the least `s` against the exact SOCP's, `s / s_exact - 1`) or `q1`
    /// (Ferrari and Canny's Q1 against the exact cones', `1 - Q1_lin / Q1_exact`).
    pub judged_by: String,
    /// The chosen cell, `None` if no cell of the grid is within the tolerance.
    pub j: Option<usize>,
    /// Its `K`.
    pub k: Option<usize>,
    /// `paper` or `graspit`.
    pub linearization: String,
    /// Its edges per contact.
    pub edges_per_contact: Option<usize>,
    /// Its p95 excess.
    pub excess_p95: Option<f64>,
    /// Its median time per solve (polar, cold), ns.
    pub time_median_ns: Option<f64>,
    /// Its p95 Q1 error.
    pub q1_error_p95: Option<f64>,
    /// Its median time per linearized Q1, ns.
    pub q1_time_median_ns: Option<f64>,
}

/// What a recommendation judges a cell by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Judge {
    /// The p95 relative excess of the least `s`.
    Excess,
    /// The p95 Q1 error.
    Q1,
}

impl Judge {
    /// `excess` or `q1`.
    pub fn name(self) -> &'static str {
        match self {
            Judge::Excess => "excess",
            Judge::Q1 => "q1",
        }
    }

    /// The p95 this judge reads off a row.
    pub fn p95(self, r: &SweepRow) -> Option<f64> {
        match self {
            Judge::Excess => r.excess_p95,
            Judge::Q1 => r.q1_error_p95,
        }
    }

    /// The time this judge breaks ties with.
    fn time(self, r: &SweepRow) -> Option<f64> {
        match self {
            Judge::Excess => r.time_median_ns,
            Judge::Q1 => r.q1_time_median_ns,
        }
    }
}

/// For every (scenario, model) of the sweep, every [`Judge`] and every tolerance: the cheapest
/// cell of the polar method whose p95 (excess, or Q1 error) is within the tolerance. Cheapest
/// means fewest edges per contact (the cost that does not depend on the machine), ties broken by
/// measured time (per solve, or per Q1). The rows judged by the excess come first.
pub fn recommend(sweep: &[SweepRow]) -> Vec<RecommendRow> {
    let polar: Vec<&SweepRow> = sweep.iter().filter(|r| r.method == "polar").collect();
    let mut groups: Vec<(&str, &str)> = Vec::new();
    for r in &polar {
        if !groups.contains(&(r.scenario.as_str(), r.model.as_str())) {
            groups.push((r.scenario.as_str(), r.model.as_str()));
        }
    }
    let mut out = Vec::new();
    for judge in [Judge::Excess, Judge::Q1] {
        for &(scenario, model) in &groups {
            if judge == Judge::Q1
                && !polar
                    .iter()
                    .any(|r| r.scenario == scenario && r.model == model && r.q1_samples > 0)
            {
                // No grasp of the set has an exact Q1 to judge by (none is force closure).
                continue;
            }
            for tol in TOLERANCES {
                let best = polar
                    .iter()
                    .filter(|r| r.scenario == scenario && r.model == model)
                    .filter(|r| judge.p95(r).is_some_and(|e| e <= tol))
                    .min_by(|a, b| {
                        let time = |r: &SweepRow| judge.time(r).unwrap_or(f64::INFINITY);
                        a.edges_per_contact
                            .cmp(&b.edges_per_contact)
                            .then(time(a).total_cmp(&time(b)))
                    });
                out.push(RecommendRow {
                    scenario: scenario.to_string(),
                    model: model.to_string(),
                    tolerance: tol,
                    judged_by: judge.name().to_string(),
                    j: best.and_then(|r| r.j),
                    k: best.and_then(|r| r.k),
                    linearization: best.map_or(String::new(), |r| r.linearization.clone()),
                    edges_per_contact: best.and_then(|r| r.edges_per_contact),
                    excess_p95: best.and_then(|r| r.excess_p95),
                    time_median_ns: best.and_then(|r| r.time_median_ns),
                    q1_error_p95: best.and_then(|r| r.q1_error_p95),
                    q1_time_median_ns: best.and_then(|r| r.q1_time_median_ns),
                });
            }
        }
    }
    out
}

/// Whether each row is on the Pareto front of its (scenario, model, method) group with respect
/// to `cost` (smaller is better) and p95 excess: no other row of the group is at most as costly
/// and at most as inexact, and strictly better in one.
pub fn pareto(rows: &[SweepRow], cost: impl Fn(&SweepRow) -> Option<f64>) -> Vec<bool> {
    rows.iter()
        .map(|a| {
            let (Some(ca), Some(ea)) = (cost(a), a.excess_p95) else {
                return false;
            };
            !rows.iter().any(|b| {
                if b.scenario != a.scenario || b.model != a.model || b.method != a.method {
                    return false;
                }
                let (Some(cb), Some(eb)) = (cost(b), b.excess_p95) else {
                    return false;
                };
                cb <= ca && eb <= ea && (cb < ca || eb < ea)
            })
        })
        .collect()
}
