//! `sfc scenario flask`: the paper's example as a scenario file.

use crate::input::{Failure, input};
use sfc_core::Model;
use sfc_scenarios::flask;

/// The most trajectory points `sfc scenario flask` writes.
pub const MAX_FLASK_POINTS: u64 = 10_000_000;

/// The fingers' models the flask is offered with, by name.
pub const FLASK_MODELS: &[&str] = &["soft-linear", "soft-elliptic"];

/// The whirling flask of section 4 with `points` trajectory points, as a scenario file (JSON).
/// `model` is one of [`FLASK_MODELS`].
pub fn flask_json(points: u64, model: &str, mu: f64, mu_s: f64) -> Result<String, Failure> {
    let model = match model {
        "soft-linear" => Model::soft_linear(mu, mu_s),
        "soft-elliptic" => Model::soft_elliptic(mu, mu_s),
        other => {
            return Err(input(format!(
                "--model: `{other}` is not a model of the flask; one of {}",
                FLASK_MODELS.join(", ")
            )));
        }
    }
    .map_err(|e| {
        let flag = if e.to_string().contains("`mu_s`") {
            "--mu-s"
        } else {
            "--mu"
        };
        input(format!("{flag}: {e}"))
    })?;
    if !(1..=MAX_FLASK_POINTS).contains(&points) {
        return Err(input(format!(
            "--points: must be from 1 to {MAX_FLASK_POINTS}, got {points}"
        )));
    }
    let points = usize::try_from(points).map_err(|_| input("--points: too large"))?;
    let s = flask::scenario(points, model).map_err(|e| input(e.to_string()))?;
    Ok(s.to_json())
}
