//! `sfc quality`: how good a grasp is. Ferrari and Canny's Q1 (exact for the linearized cones,
//! bracketed for the exact ones) and the friction margins ([`sfc_quality`]).

use crate::input::{Failure, grasp, input, linearization};
use serde_json::{Value, json};
use sfc_core::gradient::{Gradient, TIGHT, degenerate_exact};
use sfc_core::{Contact, Distributor, Grasp, Wrench};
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
    /// Q1's derivative with respect to each contact's fields ([`q1_gradient`]).
    pub gradient: bool,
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
        let mut report = json!({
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
            "solves": q.work.solves,
            "time_ns": time_ns,
            "margin_time_ns": margin_ns,
        });
        if spec.gradient {
            let grad = q
                .force_closure
                .then(|| q1_gradient(contacts, None, &q.worst_wrench, q.length, spec.length));
            add_gradient(&mut report, grad.flatten());
        }
        return Ok(report);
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
    let mut report = json!({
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
    });
    if spec.gradient {
        let grad = q
            .force_closure
            .then(|| q1_gradient(contacts, Some(&g), &q.worst_wrench, q.length, spec.length))
            .flatten()
            .map(|(g, degenerate)| (g, degenerate || q.tied));
        add_gradient(&mut report, grad);
    }
    Ok(report)
}

/// Q1's gradient ([`sfc_core::gradient::q1_gradient`]) from the least-`s` optimum at the worst
/// unit wrench: the polar method's on `grasp`'s cones (whose own verdict says whether it is
/// degenerate), or without a grasp the exact solver's, at the exact bracket's worst wrench (its
/// `s` there is `1 / Q1` to the bracket's width). With whether it is only a subgradient; `None`
/// where the solve gives no optimum with a dual point.
pub fn q1_gradient(
    contacts: &[Contact],
    grasp: Option<&Grasp>,
    worst: &Wrench,
    length: f64,
    given: Option<f64>,
) -> Option<(Gradient, bool)> {
    let (d, degenerate) = match grasp {
        Some(g) => {
            let d = sfc_polar::Polar::new(g.clone()).distribute(worst).ok()?;
            let flag = d.degenerate.unwrap_or(true);
            (d, flag)
        }
        None => {
            let d = sfc_socp::Native::new(contacts.to_vec())
                .distribute(worst)
                .ok()?;
            let flag = degenerate_exact(contacts, &d.forces, d.dual.as_ref()?, TIGHT);
            (d, flag)
        }
    };
    let u = d.dual?;
    (d.s > 0.0).then(|| {
        let g = sfc_core::gradient::q1_gradient(
            contacts,
            &d.forces,
            &u,
            worst,
            1.0 / d.s,
            length,
            given.is_none(),
        );
        (g, degenerate)
    })
}

/// `"grad"` (the derivative of Q1 with respect to each contact's fields, null where the grasp is
/// not force closure) and, where the optimum behind it is degenerate, `"gradient":
/// "subgradient"`.
fn add_gradient(report: &mut Value, grad: Option<(Gradient, bool)>) {
    let Value::Object(map) = report else {
        return;
    };
    let (value, sub) = match grad {
        Some((g, degenerate)) => (
            json!({
                "position": g.contacts.iter().map(|c| c.position).collect::<Vec<_>>(),
                "normal": g.contacts.iter().map(|c| c.normal).collect::<Vec<_>>(),
                "mu": g.contacts.iter().map(|c| c.mu).collect::<Vec<_>>(),
                "mu_s": g.contacts.iter().map(|c| c.mu_s).collect::<Vec<_>>(),
            }),
            degenerate,
        ),
        None => (Value::Null, false),
    };
    map.insert("grad".to_string(), value);
    if sub {
        map.insert("gradient".to_string(), json!("subgradient"));
    }
}
