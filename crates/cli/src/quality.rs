//! `sfc quality`: how good a grasp is. Ferrari and Canny's Q1 (exact for the linearized cones,
//! bracketed for the exact ones) and the friction margins ([`sfc_quality`]).

use crate::input::{Failure, grasp, input, linearization};
use serde_json::{Value, json};
use sfc_core::Contact;
use sfc_quality::{Cones, Margin, QualityError, Scale};
use std::time::Instant;

/// What `sfc quality`'s flags ask for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualitySpec {
    /// Points per latitude ring.
    pub j: usize,
    /// Rings (soft-elliptic contacts).
    pub k: usize,
    /// The exact cones, bracketed, instead of the linearization's.
    pub exact: bool,
    /// The bracket's relative width (with `exact`).
    pub tolerance: f64,
    /// `L` of the wrench norm `|(f, m / L)|` (`None`: the grasp's characteristic length).
    pub length: Option<f64>,
}

/// The default tolerance of the exact bracket.
pub const TOLERANCE: f64 = 1e-3;

impl QualitySpec {
    /// Every flag, refused before any grasp is seen.
    pub fn validate(&self) -> Result<(), Failure> {
        linearization(self.j, self.k)?;
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(input(format!(
                "--tolerance: must be a relative width in (0, 1), e.g. 1e-3, got {}",
                self.tolerance
            )));
        }
        if let Some(l) = self.length
            && !(l.is_finite() && l > 0.0)
        {
            return Err(input(format!(
                "--length: must be a positive number of mm, got {l}"
            )));
        }
        Ok(())
    }
}

fn failed(e: QualityError) -> Failure {
    match e {
        QualityError::Length(_) | QualityError::Tolerance(_) => input(e.to_string()),
        QualityError::Core(e) => input(format!("contacts: {e}")),
        other => Failure::Internal(format!("quality: {other}")),
    }
}

fn wrench(w: &sfc_core::Wrench) -> [f64; 6] {
    std::array::from_fn(|i| w[i])
}

/// The bracket of a margin: `(lower, upper)`, null where no friction suffices.
fn margin(m: Margin) -> (Option<f64>, Option<f64>) {
    match m.bracket() {
        Some((lo, hi)) => (Some(lo), Some(hi)),
        None => (None, None),
    }
}

/// The report of `sfc quality` for `contacts`.
pub fn quality_report(contacts: &[Contact], spec: &QualitySpec) -> Result<Value, Failure> {
    spec.validate()?;
    let lin = linearization(spec.j, spec.k)?;
    let g = grasp(contacts, lin)?;
    if spec.exact {
        let start = Instant::now();
        let q = sfc_quality::exact(contacts, spec.length, spec.tolerance).map_err(failed)?;
        let time_ns = start.elapsed().as_nanos() as f64;
        let start = Instant::now();
        let (fl, fu) = margin(
            sfc_quality::friction_margin(contacts, Cones::Exact, Scale::Friction)
                .map_err(failed)?,
        );
        let (sl, su) = margin(
            sfc_quality::friction_margin(contacts, Cones::Exact, Scale::Spin).map_err(failed)?,
        );
        let margin_ns = start.elapsed().as_nanos() as f64;
        return Ok(json!({
            "q1_lower": q.q1_lower,
            "q1_upper": q.q1_upper,
            "length": q.length,
            "worst_wrench": wrench(&q.worst_wrench),
            "force_closure": q.force_closure,
            "upper_point": q.upper_point.as_ref().map(wrench),
            "mu_scale_lower": fl,
            "mu_scale_upper": fu,
            "mu_s_scale_lower": sl,
            "mu_s_scale_upper": su,
            "tolerance": spec.tolerance,
            "j": spec.j,
            "k": spec.k,
            "points": q.work.points,
            "facets": q.work.facets,
            "queries": q.work.queries,
            "time_ns": time_ns,
            "margin_time_ns": margin_ns,
        }));
    }
    let start = Instant::now();
    let q = sfc_quality::linearized(&g, spec.length).map_err(failed)?;
    let time_ns = start.elapsed().as_nanos() as f64;
    let start = Instant::now();
    let cones = Cones::Linearized(lin);
    let (_, mu) =
        margin(sfc_quality::friction_margin(contacts, cones, Scale::Friction).map_err(failed)?);
    let (_, mu_s) =
        margin(sfc_quality::friction_margin(contacts, cones, Scale::Spin).map_err(failed)?);
    let margin_ns = start.elapsed().as_nanos() as f64;
    Ok(json!({
        "q1": q.q1,
        "length": q.length,
        "worst_wrench": wrench(&q.worst_wrench),
        "force_closure": q.force_closure,
        "vertex": q.vertex.as_ref().map(wrench),
        "mu_scale": mu,
        "mu_s_scale": mu_s,
        "j": spec.j,
        "k": spec.k,
        "primitive_wrenches": g.len(),
        "points": q.work.points,
        "facets": q.work.facets,
        "queries": q.work.queries,
        "time_ns": time_ns,
        "margin_time_ns": margin_ns,
    }))
}
