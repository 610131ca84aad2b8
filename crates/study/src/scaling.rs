//! The scaling study behind the paper's "O(ml)" claim: time per solve against `ml`, varying `m`
//! at fixed `l` and `l` at fixed `m` ([`sfc_scenarios::scaling`]), every method, log-log slopes
//! with 95% intervals.

use crate::Progress;
use crate::config::Config;
use crate::methods::Method;
use crate::stats::{self, Fit, loglog_fit};
use crate::timing::measure;
use sfc_core::{Tolerance, verify};
use sfc_scenarios::scaling::{self, ScalingCase};

/// One row of `reports/scaling.csv`: one method at one point, with the slope fitted over its
/// series (the same on every row of the series).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScalingRow {
    /// The method.
    pub method: String,
    /// `m` (`m` varies, `l = 12`) or `l` (`l` varies, `m = 8`).
    pub series: String,
    /// Contacts.
    pub m: usize,
    /// Edges per contact.
    pub l: usize,
    /// `ml`.
    pub ml: usize,
    /// Median time per solve (ns); `None` if any answer failed (then the point is not fitted).
    pub time_median_ns: Option<f64>,
    /// Samples behind the median.
    pub samples: usize,
    /// Answers that were errors or failed `verify` (infeasible included: these grasps are
    /// force-closure, so every wrench has an answer).
    pub failures: usize,
    /// The fitted exponent of time in `ml` over the series.
    pub slope: Option<f64>,
    /// Its 95% interval, low end.
    pub slope_low: Option<f64>,
    /// High end.
    pub slope_high: Option<f64>,
}

/// The series, cut at `config.scaling_max_ml`.
pub fn series(config: &Config) -> Vec<(&'static str, Vec<ScalingCase>)> {
    vec![("m", scaling::m_series()), ("l", scaling::l_series())]
        .into_iter()
        .map(|(n, s)| {
            (
                n,
                s.into_iter()
                    .filter(|c| c.ml() <= config.scaling_max_ml)
                    .collect(),
            )
        })
        .collect()
}

/// Runs every method on every point, one at a time; then fits each method's slope per series.
pub fn run(config: &Config, methods: &[Method], progress: &dyn Progress) -> Vec<ScalingRow> {
    let all = series(config);
    let total: usize = all.iter().map(|(_, s)| s.len() * methods.len()).sum();
    progress.stage("scaling (single-threaded)", total as u64);
    let mut rows = Vec::new();
    for (name, cases) in &all {
        let start = rows.len();
        for case in cases {
            let contacts = scaling::contacts(*case);
            let wrenches = scaling::path(*case, config.scaling_wrenches);
            for &method in methods {
                let mut r = ScalingRow {
                    method: method.name(),
                    series: name.to_string(),
                    m: case.m,
                    l: case.l(),
                    ml: case.ml(),
                    time_median_ns: None,
                    samples: 0,
                    failures: wrenches.len(),
                    slope: None,
                    slope_low: None,
                    slope_high: None,
                };
                let built = match (&contacts, case.linearization()) {
                    (Ok(c), Ok(lin)) => method.build(c, lin).ok().map(|m| (c, m)),
                    _ => None,
                };
                if let Some((c, mut m)) = built {
                    let got = measure(m.as_mut(), &wrenches, &config.scaling_budget);
                    r.failures = got
                        .first
                        .iter()
                        .zip(&wrenches)
                        .filter(|(a, w)| {
                            !a.as_ref().is_ok_and(|d| {
                                verify(c, w, d, Tolerance::uniform(crate::sweep::VERIFY_TOL))
                                    .is_ok()
                            })
                        })
                        .count();
                    r.samples = got.samples_ns.len();
                    if r.failures == 0 {
                        r.time_median_ns = stats::median(&got.samples_ns);
                    }
                }
                rows.push(r);
                progress.tick();
            }
        }
        for method in methods {
            let name = method.name();
            let pts: Vec<(f64, f64)> = rows[start..]
                .iter()
                .filter(|r| r.method == name)
                .filter_map(|r| r.time_median_ns.map(|t| (r.ml as f64, t)))
                .collect();
            let fit: Option<Fit> = loglog_fit(&pts);
            for r in rows[start..].iter_mut().filter(|r| r.method == name) {
                r.slope = fit.map(|f| f.slope);
                r.slope_low = fit.map(|f| f.low);
                r.slope_high = fit.map(|f| f.high);
            }
        }
    }
    rows
}
