//! The recommended `(J, K)` per model and tolerance, read off the sweep.

use crate::sweep::SweepRow;

/// The tolerances of `reports/recommend.csv`.
pub const TOLERANCES: [f64; 3] = [0.1, 0.01, 0.001];

/// One row of `reports/recommend.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct RecommendRow {
    /// `flask` or `random`.
    pub scenario: String,
    /// The model.
    pub model: String,
    /// The tolerance on the p95 relative excess.
    pub tolerance: f64,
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
}

/// For every (scenario, model) of the sweep and every tolerance: the cheapest cell of the polar
/// method whose p95 excess is within the tolerance. Cheapest means fewest edges per contact (the
/// cost that does not depend on the machine), ties broken by measured time.
pub fn recommend(sweep: &[SweepRow]) -> Vec<RecommendRow> {
    let polar: Vec<&SweepRow> = sweep.iter().filter(|r| r.method == "polar").collect();
    let mut groups: Vec<(&str, &str)> = Vec::new();
    for r in &polar {
        if !groups.contains(&(r.scenario.as_str(), r.model.as_str())) {
            groups.push((r.scenario.as_str(), r.model.as_str()));
        }
    }
    let mut out = Vec::new();
    for (scenario, model) in groups {
        for tol in TOLERANCES {
            let best = polar
                .iter()
                .filter(|r| r.scenario == scenario && r.model == model)
                .filter(|r| r.excess_p95.is_some_and(|e| e <= tol))
                .min_by(|a, b| {
                    a.edges_per_contact.cmp(&b.edges_per_contact).then(
                        a.time_median_ns
                            .unwrap_or(f64::INFINITY)
                            .total_cmp(&b.time_median_ns.unwrap_or(f64::INFINITY)),
                    )
                });
            out.push(RecommendRow {
                scenario: scenario.to_string(),
                model: model.to_string(),
                tolerance: tol,
                j: best.and_then(|r| r.j),
                k: best.and_then(|r| r.k),
                linearization: best.map_or(String::new(), |r| r.linearization.clone()),
                edges_per_contact: best.and_then(|r| r.edges_per_contact),
                excess_p95: best.and_then(|r| r.excess_p95),
                time_median_ns: best.and_then(|r| r.time_median_ns),
            });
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
