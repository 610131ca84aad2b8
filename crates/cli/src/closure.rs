//! `sfc closure`: principle (ii) on the linearized grasp, with its margins.

use crate::input::{Failure, grasp, linearization};
use serde_json::{Value, json};
use sfc_core::Contact;
use sfc_polar::force_closure;

/// The report of `sfc closure` for `contacts` linearized with `(j, k)`: whether every wrench can
/// be balanced, the twelve test directions' `p(z)` and the force and moment margins.
pub fn closure_report(contacts: &[Contact], j: usize, k: usize) -> Result<Value, Failure> {
    let g = grasp(contacts, linearization(j, k)?)?;
    let c = force_closure(&g).map_err(|e| Failure::Internal(format!("closure test: {e}")))?;
    let directions: Vec<Value> = c
        .directions
        .iter()
        .map(|(z, p)| json!({ "wrench": z, "s": p }))
        .collect();
    Ok(json!({
        "force_closure": c.force_closure,
        "primitive_wrenches": c.primitive_wrenches,
        "j": j,
        "k": k,
        "force_margin": c.force_margin,
        "moment_margin": c.moment_margin,
        "directions": directions,
    }))
}
