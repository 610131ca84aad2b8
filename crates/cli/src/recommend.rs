//! `sfc recommend`: the cheapest `(J, K)` within a tolerance on the user's wrenches.

use crate::input::{Failure, input};
use serde_json::{Value, json};
use sfc_core::{Contact, Wrench};
use sfc_study::certify::{CertifyError, Limits};

/// The report of `sfc recommend`: the cheapest cell whose certified gap (with `exact`, whose true
/// excess over the exact SOCP) is at most `tolerance` on every wrench it could judge
/// (`unanswered` counts the others, `first_unanswered` names the first). `file` names the input
/// in messages.
pub fn recommend_report(
    file: &str,
    contacts: &[Contact],
    wrenches: &[Wrench],
    tolerance: f64,
    exact: bool,
    limits: Limits,
) -> Result<Value, Failure> {
    recommend(file, contacts, wrenches, tolerance, exact, limits).map(|(v, _)| v)
}

/// [`recommend_report`], and the line for stderr where the cell left wrenches unjudged.
pub(crate) fn recommend(
    file: &str,
    contacts: &[Contact],
    wrenches: &[Wrench],
    tolerance: f64,
    exact: bool,
    limits: Limits,
) -> Result<(Value, Option<String>), Failure> {
    check(tolerance, limits)?;
    if wrenches.is_empty() {
        return Err(input(format!(
            "{file}: wrenches: empty, nothing to certify"
        )));
    }
    let r = sfc_study::certify::recommend(contacts, wrenches, tolerance, exact, limits).map_err(
        |e| match e {
            CertifyError::Solve(m) => Failure::Internal(m),
            other => input(format!("--tolerance: {other}")),
        },
    )?;
    let c = &r.cell;
    let mut out = json!({
        "j": c.lin.j(),
        "k": c.lin.k(),
        "edges_per_contact": c.edges_per_contact,
        "primitive_wrenches": c.primitive_wrenches,
        "gap_max": Some(c.gap_max).filter(|g| g.is_finite()),
        "time_median_ns": c.time_median_ns,
        "cells_tried": r.cells_tried,
        "tolerance": tolerance,
        "judged_by": if exact { "excess" } else { "gap" },
        "unanswered": c.unanswered.count,
        "first_unanswered": c.unanswered.first.as_ref().map(|(i, e)| json!({"wrench": i, "error": e})),
    });
    if let (true, Some(obj)) = (exact, out.as_object_mut()) {
        obj.insert(
            "excess_max".to_string(),
            json!(c.excess_max.filter(|e| e.is_finite())),
        );
    }
    let note = c.unanswered.first.as_ref().map(|(i, e)| {
        format!(
            "{} of {} wrenches could not be judged and were left out; the first: wrenches[{i}]: {e}",
            c.unanswered.count,
            wrenches.len()
        )
    });
    Ok((out, note))
}

/// The flags, refused before the file is read.
pub(crate) fn check(tolerance: f64, limits: Limits) -> Result<(), Failure> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(input(format!(
            "--tolerance: must be a positive number (a relative gap, e.g. 0.01), got {tolerance}"
        )));
    }
    if limits.j_max < 3 {
        return Err(input(format!(
            "--j-max: must be at least 3, got {}",
            limits.j_max
        )));
    }
    if limits.k_max < 1 {
        return Err(input("--k-max: must be at least 1, got 0"));
    }
    Ok(())
}
