//! `sfc inspect`: the linearized grasp, contact by contact, and `W`.

use crate::input::{Failure, grasp, linearization, load};
use serde_json::{Value, json};
use sfc_core::Contact;
use std::io::Read;

pub(crate) fn inspect(
    file: &str,
    stdin: &mut dyn Read,
    j: usize,
    k: usize,
) -> Result<Value, Failure> {
    let s = load(file, stdin)?;
    inspect_report(&s.name, &s.contacts, j, k)
}

/// The report of `sfc inspect` for the grasp `name` of `contacts`, linearized by `(j, k)`.
pub fn inspect_report(
    name: &str,
    contacts: &[Contact],
    j: usize,
    k: usize,
) -> Result<Value, Failure> {
    let g = grasp(contacts, linearization(j, k)?)?;
    let contacts: Vec<Value> = g
        .contacts()
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let gm = c.grasp_matrix();
            let dim = c.model().dim();
            let rows: Vec<Vec<f64>> = (0..6)
                .map(|r| (0..dim).map(|k| gm[(r, k)]).collect())
                .collect();
            json!({
                "model": c.model().name(),
                "mu": c.model().mu(),
                "mu_s": c.model().mu_s(),
                "position": c.position().as_slice(),
                "normal": c.normal().as_slice(),
                "o": c.o().as_slice(),
                "t": c.t().as_slice(),
                "edges": g.columns_of(i).len(),
                "grasp_matrix": rows,
            })
        })
        .collect();
    Ok(json!({
        "name": name,
        "j": g.linearization().j(),
        "k": g.linearization().k(),
        "contacts": contacts,
        "primitive_wrenches": g.len(),
        "W": g.columns(),
    }))
}
