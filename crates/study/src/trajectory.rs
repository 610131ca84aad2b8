//! A user's trajectory: every contact's forces along it at the recommended cell, by the polar
//! method, against the exact answer (the paper's Fig. 3 drawn for the user's own grasp).

use crate::flask::{FlaskRow, forces};
use crate::recommend::RecommendRow;
use crate::sets::Set;
use crate::sweep::SweepRow;
use sfc_core::Linearization;

/// The tolerance whose recommended cell a trajectory is drawn at; failing a cell within it,
/// the next looser of [`crate::recommend::TOLERANCES`], and failing all, the grid's most
/// accurate cell (lowest p95 excess).
pub const DRAWN_TOLERANCE: f64 = 0.01;

/// One trajectory's forces.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The set (the file's name).
    pub scenario: String,
    /// The set's model, or `mixed`.
    pub model: String,
    /// The cell the polar method ran on: `J`.
    pub j: usize,
    /// Its `K` as the model uses it.
    pub k: usize,
    /// `paper` or `graspit`.
    pub linearization: String,
    /// The tolerance the cell is recommended for, `None` where no cell of the grid met any and
    /// the most accurate one was taken.
    pub tolerance: Option<f64>,
    /// Every finger at every instant by both methods, in the columns of `flask-forces.csv`.
    pub rows: Vec<FlaskRow>,
    /// Points left out because an answer failed `verify` (or was refused).
    pub failures: usize,
}

/// The cell a set's trajectory is drawn at (see [`DRAWN_TOLERANCE`]), with its tolerance.
fn chosen<'a>(
    set: &Set,
    sweep: &'a [SweepRow],
    recommend: &[RecommendRow],
) -> Option<(&'a SweepRow, Option<f64>)> {
    let polar = |r: &&SweepRow| {
        r.scenario == set.scenario && r.model == set.model_label && r.method == "polar"
    };
    let recommended = recommend
        .iter()
        .filter(|r| r.scenario == set.scenario && r.model == set.model_label)
        .filter(|r| r.judged_by == crate::recommend::Judge::Excess.name())
        .filter(|r| r.tolerance >= DRAWN_TOLERANCE && r.j.is_some())
        .min_by(|a, b| a.tolerance.total_cmp(&b.tolerance))
        .and_then(|rec| {
            sweep
                .iter()
                .filter(polar)
                .find(|r| r.j == rec.j && r.k == rec.k && r.linearization == rec.linearization)
                .map(|r| (r, Some(rec.tolerance)))
        });
    recommended.or_else(|| {
        sweep
            .iter()
            .filter(polar)
            .filter(|r| r.excess_p95.is_some())
            .min_by(|a, b| {
                a.excess_p95
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&b.excess_p95.unwrap_or(f64::INFINITY))
            })
            .map(|r| (r, None))
    })
}

/// The linearization of a row of the sweep.
fn linearization(row: &SweepRow) -> Option<Linearization> {
    if row.linearization == "graspit" {
        Some(Linearization::graspit())
    } else {
        Linearization::new(row.j?, row.k?).ok()
    }
}

/// The forces along every set that is one trajectory (a single grasp whose wrenches have
/// times), at its cell (see [`DRAWN_TOLERANCE`]).
pub fn run(sets: &[Set], sweep: &[SweepRow], recommend: &[RecommendRow]) -> Vec<Trajectory> {
    let mut out = Vec::new();
    for set in sets {
        let [inst] = set.instances.as_slice() else {
            continue;
        };
        let Some(times) = &inst.times else {
            continue;
        };
        let Some((row, tolerance)) = chosen(set, sweep, recommend) else {
            continue;
        };
        let (Some(lin), Some(j), Some(k)) = (linearization(row), row.j, row.k) else {
            continue;
        };
        let (rows, failures) = forces(&inst.contacts, &inst.wrenches, times, lin, set.model_label);
        out.push(Trajectory {
            scenario: set.scenario.clone(),
            model: set.model_label.to_string(),
            j,
            k,
            linearization: row.linearization.clone(),
            tolerance,
            rows,
            failures,
        });
    }
    out
}
