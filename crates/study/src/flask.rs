//! The paper's Fig. 3: each finger's forces along the flask trajectory, polar method and exact SOCP.

use crate::config::Config;
use crate::sets::{flask_model, model_name};
use sfc_core::{Distributor, Grasp, Linearization, Tolerance, verify};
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
    /// `soft-linear` or `soft-elliptic`.
    pub model: String,
    /// `polar` (`J = 10, K = 1`) or `socp`.
    pub method: String,
    /// Finger 1, 2 or 3 (the paper's numbering).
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
/// method (paper's `J`, `K`) and the SOCP; every answer passes `verify`, or the point is left out
/// and counted in the second return value.
pub fn run(config: &Config) -> (Vec<FlaskRow>, usize) {
    let mut rows = Vec::new();
    let mut failures = 0;
    for kind in [ModelKind::SoftLinear, ModelKind::SoftElliptic] {
        let Some(model) = flask_model(kind) else {
            continue;
        };
        let Ok(sc) = flask::scenario(config.flask_points, model) else {
            failures += 1;
            continue;
        };
        let mut methods: Vec<(&str, Box<dyn Distributor>)> = Vec::new();
        if let Ok(g) = Linearization::new(PAPER_J, PAPER_K)
            .and_then(|lin| Grasp::new(sc.contacts.clone(), lin))
        {
            methods.push(("polar", Box::new(Polar::new(g))));
        }
        methods.push(("socp", Box::new(Native::new(sc.contacts.clone()))));
        let times = sc.times.clone().unwrap_or_default();
        for (name, m) in &mut methods {
            for (t, w) in times.iter().zip(&sc.wrenches) {
                match m.distribute(w) {
                    Ok(d) if verify(&sc.contacts, w, &d, Tolerance::uniform(1e-6)).is_ok() => {
                        for (i, f) in d.forces.iter().enumerate() {
                            rows.push(FlaskRow {
                                t: *t,
                                model: model_name(kind).to_string(),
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
    }
    (rows, failures)
}
