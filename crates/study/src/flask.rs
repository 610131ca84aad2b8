//! The paper's Fig. 3: each finger's forces along the flask trajectory (or a user's), polar
//! method and exact SOCP.

use crate::config::Config;
use crate::sets::{flask_model, model_name};
use crate::sweep::VERIFY_TOL;
use sfc_core::{Contact, Distributor, Grasp, Linearization, Tolerance, Wrench, verify};
use sfc_polar::Polar;
use sfc_scenarios::flask;
use sfc_scenarios::generate::ModelKind;
use sfc_socp::Native;

/// The paper's linearization of the example: `J = 10`, `K = 1`.
pub const PAPER_J: usize = 10;
/// See [`PAPER_J`].
pub const PAPER_K: usize = 1;

/// One row of `reports/flask-forces.csv`: one finger at one instant by one method.
#[derive(Debug, Clone, PartialEq)]
pub struct FlaskRow {
    /// Time (s).
    pub t: f64,
    /// `soft-linear` or `soft-elliptic` (a user's set: its model, or `mixed`).
    pub model: String,
    /// `polar` (on the flask `J = 10, K = 1`; a user's trajectory: the recommended cell) or
    /// `socp`.
    pub method: String,
    /// The finger (contact), from 1: on the flask 1, 2 or 3 in the paper's numbering.
    pub finger: usize,
    /// Normal force (N).
    pub f_n: f64,
    /// Tangential force along `o` (N).
    pub f_o: f64,
    /// Tangential force along `t` (N).
    pub f_t: f64,
    /// Spin moment about the normal (N mm).
    pub f_s: f64,
    /// `s`, the sum of the normal forces at this instant (N).
    pub s: f64,
}

/// Solves the flask trajectory (`config.flask_points`) in both soft models with the polar
/// method (paper's `J`, `K`) and the SOCP ([`forces`]); every answer passes `verify`, or the
/// point is left out and counted in the second return value.
pub fn run(config: &Config) -> (Vec<FlaskRow>, usize) {
    let mut rows = Vec::new();
    let mut failures = 0;
    for kind in [ModelKind::SoftLinear, ModelKind::SoftElliptic] {
        let Some(model) = flask_model(kind) else {
            continue;
        };
        let (Ok(sc), Ok(lin)) = (
            flask::scenario(config.flask_points, model),
            Linearization::new(PAPER_J, PAPER_K),
        ) else {
            failures += 1;
            continue;
        };
        let times = sc.times.clone().unwrap_or_default();
        let (r, f) = forces(&sc.contacts, &sc.wrenches, &times, lin, model_name(kind));
        rows.extend(r);
        failures += f;
    }
    (rows, failures)
}

/// Every finger's forces along a trajectory (`times[i]` is the instant of `wrenches[i]`), by
/// the polar method on `lin` and by the exact SOCP: the rows of the Fig. 3 chart, `model`
/// naming the set's model. Every answer passes `verify`, or the point is left out of that
/// method's rows and counted in the second return value.
pub fn forces(
    contacts: &[Contact],
    wrenches: &[Wrench],
    times: &[f64],
    lin: Linearization,
    model: &str,
) -> (Vec<FlaskRow>, usize) {
    let mut rows = Vec::new();
    let mut failures = 0;
    let mut methods: Vec<(&str, Box<dyn Distributor>)> = Vec::new();
    match Grasp::new(contacts.to_vec(), lin) {
        Ok(g) => methods.push(("polar", Box::new(Polar::new(g)))),
        Err(_) => failures += wrenches.len(),
    }
    methods.push(("socp", Box::new(Native::new(contacts.to_vec()))));
    for (name, m) in &mut methods {
        for (t, w) in times.iter().zip(wrenches) {
            match m.distribute(w) {
                Ok(d) if verify(contacts, w, &d, Tolerance::uniform(VERIFY_TOL)).is_ok() => {
                    for (i, f) in d.forces.iter().enumerate() {
                        rows.push(FlaskRow {
                            t: *t,
                            model: model.to_string(),
                            method: name.to_string(),
                            finger: i + 1,
                            f_n: f[0],
                            f_o: f[1],
                            f_t: f[2],
                            f_s: f[3],
                            s: d.s,
                        });
                    }
                }
                _ => failures += 1,
            }
        }
    }
    (rows, failures)
}
