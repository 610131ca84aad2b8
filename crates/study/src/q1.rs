//! Ferrari and Canny's Q1 in the study: how far the linearized cones' Q1 falls below the exact
//! soft-finger cones' Q1 of the same grasp, per `(J, K)` cell, and the same for the stand-ins the
//! field uses in place of the soft finger.
//!
//! The reference is the exact cones' Q1 bracketed by [`sfc_quality::exact`] to
//! `q1_upper / q1_lower - 1 <= `[`TOL`], ten times narrower than the finest tolerance the study
//! judges (`1e-3`, [`crate::recommend::TOLERANCES`]). The error of a linearized Q1 is
//! `1 - Q1_lin / Q1_exact` against the bracket's middle: inscribed cones (eq. 9-10) give a Q1 of
//! at most the exact one, so the error lies in `[0, 1]` up to the bracket's width. A grasp that
//! the exact cones do not make force closure (Q1 = 0 for both) has no error and is left out; a
//! linearized Q1 of 0 where the exact one is positive is an error of 1.

use crate::sets::Set;
use crate::stats;
use sfc_core::{Contact, Grasp, Linearization, Model};
use sfc_scenarios::generate::ModelKind;
use std::hint::black_box;
use std::time::Instant;

/// The exact Q1's bracket width (relative) the study asks for.
pub const TOL: f64 = 1e-4;

/// The exact cones' Q1 of one grasp, as far as it is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reference {
    /// Force closure, `lower <= Q1 <= upper`.
    Bracket {
        /// An inscribed polytope's nearest facet.
        lower: f64,
        /// A point of the exact polar set.
        upper: f64,
    },
    /// Not force closure with the exact cones: Q1 = 0, nothing to compare.
    NotClosure,
    /// The exact Q1 could not be computed.
    Failed,
}

impl Reference {
    /// The exact Q1 of `contacts` (moments over the characteristic length).
    pub fn of(contacts: &[Contact]) -> Reference {
        match sfc_quality::exact(contacts, None, TOL) {
            Ok(q) if q.force_closure && q.q1_lower > 0.0 => Reference::Bracket {
                lower: q.q1_lower,
                upper: q.q1_upper,
            },
            Ok(_) => Reference::NotClosure,
            Err(_) => Reference::Failed,
        }
    }

    /// `1 - q1 / Q1_exact` against the bracket's middle; `None` where there is no bracket.
    pub fn error(&self, q1: f64) -> Option<f64> {
        match *self {
            Reference::Bracket { lower, upper } => Some(1.0 - q1 / (0.5 * (lower + upper))),
            _ => None,
        }
    }
}

/// The Q1 errors of one linearization over a set's grasps.
#[derive(Debug, Clone, Default)]
pub struct Errors {
    /// `1 - Q1_lin / Q1_exact`, one per grasp with a bracket.
    pub values: Vec<f64>,
    /// Grasps on which the linearized Q1 (or the grasp) failed while the exact Q1 is known.
    pub failures: usize,
}

impl Errors {
    /// Adds the grasp `contacts` linearized by `lin` against its reference.
    pub fn add(&mut self, contacts: &[Contact], lin: Linearization, reference: &Reference) {
        if !matches!(reference, Reference::Bracket { .. }) {
            return;
        }
        let q1 = Grasp::new(contacts.to_vec(), lin)
            .ok()
            .and_then(|g| sfc_quality::linearized(&g, None).ok());
        match q1.and_then(|q| reference.error(q.q1)) {
            Some(e) => self.values.push(e),
            None => self.failures += 1,
        }
    }

    /// Median, 95th percentile and largest error.
    pub fn summary(&self) -> (Option<f64>, Option<f64>, Option<f64>) {
        (
            stats::median(&self.values),
            stats::quantile(&self.values, 0.95),
            stats::max(&self.values),
        )
    }
}

/// Times the linearized Q1 of `contacts` at `lin`, single-threaded: one warm-up call, then
/// calls until `budget` is spent (at least its `min_samples`), repeated in chunks of about
/// [`crate::timing::CHUNK_NS`] where one call is shorter. Returns the time per call (ns), one
/// entry per sample; empty where the grasp cannot be built or its Q1 fails.
pub fn time(contacts: &[Contact], lin: Linearization, budget: &crate::timing::Budget) -> Vec<f64> {
    let Ok(grasp) = Grasp::new(contacts.to_vec(), lin) else {
        return Vec::new();
    };
    let start = Instant::now();
    if sfc_quality::linearized(&grasp, None).is_err() {
        return Vec::new();
    }
    let typical = (start.elapsed().as_nanos() as f64).max(1.0);
    let chunk = ((crate::timing::CHUNK_NS / typical).ceil() as usize).clamp(1, 1 << 16);
    let mut samples = Vec::new();
    let start = Instant::now();
    while samples.len() < budget.max_samples
        && (start.elapsed() < budget.time || samples.len() < budget.min_samples)
    {
        let t0 = Instant::now();
        for _ in 0..chunk {
            black_box(sfc_quality::linearized(black_box(&grasp), None).ok());
        }
        samples.push(t0.elapsed().as_nanos() as f64 / chunk as f64);
    }
    samples
}

/// What the field uses in place of the exact soft finger when it computes Q1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standin {
    /// MuJoCo's pyramid: the soft model at `J = 4, K = 1`.
    MujocoPyramid,
    /// GraspIt!'s rings on the soft model (20 edges on the elliptic one).
    Graspit,
    /// A point contact with the same `mu` and no spin friction, 8 edges: the usual dataset
    /// setting.
    PointCone8,
}

impl Standin {
    /// All three, in the reports' order.
    pub const ALL: [Standin; 3] = [
        Standin::MujocoPyramid,
        Standin::Graspit,
        Standin::PointCone8,
    ];

    /// The name in `reports/q1-standins.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Standin::MujocoPyramid => "mujoco-pyramid",
            Standin::Graspit => "graspit",
            Standin::PointCone8 => "point-cone-8",
        }
    }

    /// The linearization.
    pub fn linearization(self) -> Option<Linearization> {
        match self {
            Standin::MujocoPyramid => Linearization::new(4, 1).ok(),
            Standin::Graspit => Some(Linearization::graspit()),
            Standin::PointCone8 => Linearization::new(8, 1).ok(),
        }
    }

    /// The contacts the stand-in puts in place of `contacts`: the same, or point contacts of the
    /// same `mu` for [`Standin::PointCone8`] (frictionless contacts stay frictionless).
    pub fn contacts(self, contacts: &[Contact]) -> Option<Vec<Contact>> {
        match self {
            Standin::PointCone8 => contacts
                .iter()
                .map(|c| match c.model().mu() {
                    Some(mu) => Model::point(mu).ok().and_then(|m| c.with_model(m).ok()),
                    None => Some(c.clone()),
                })
                .collect(),
            _ => Some(contacts.to_vec()),
        }
    }
}

/// One row of `reports/q1-standins.csv`: a stand-in's Q1 against the exact soft-finger Q1 of
/// the same grasps.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StandinRow {
    /// The set.
    pub scenario: String,
    /// The set's (soft) model.
    pub model: String,
    /// [`Standin::name`].
    pub standin: String,
    /// The stand-in's edges per contact.
    pub edges_per_contact: Option<usize>,
    /// `1 - Q1_standin / Q1_exact`: median over the set's grasps.
    pub q1_error_median: Option<f64>,
    /// 95th percentile.
    pub q1_error_p95: Option<f64>,
    /// Largest.
    pub q1_error_max: Option<f64>,
    /// Grasps compared.
    pub q1_samples: usize,
    /// Grasps on which the stand-in's Q1 failed.
    pub q1_failures: usize,
}

/// The stand-ins of every set of a soft model, against `references[set][instance]`.
pub fn standins(sets: &[Set], references: &[Vec<Reference>]) -> Vec<StandinRow> {
    let mut out = Vec::new();
    for (set, refs) in sets.iter().zip(references) {
        if !matches!(set.model, ModelKind::SoftLinear | ModelKind::SoftElliptic) {
            continue;
        }
        for standin in Standin::ALL {
            let Some(lin) = standin.linearization() else {
                continue;
            };
            let mut errors = Errors::default();
            let mut edges = Vec::new();
            for (inst, r) in set.instances.iter().zip(refs) {
                match standin.contacts(&inst.contacts) {
                    Some(contacts) => {
                        if let Some(c) = contacts.first() {
                            edges.push(lin.edges_per_contact(c.model()));
                        }
                        errors.add(&contacts, lin, r);
                    }
                    None if matches!(r, Reference::Bracket { .. }) => errors.failures += 1,
                    None => {}
                }
            }
            edges.sort_unstable();
            let (median, p95, max) = errors.summary();
            out.push(StandinRow {
                scenario: set.scenario.clone(),
                model: set.model_label.to_string(),
                standin: standin.name().to_string(),
                edges_per_contact: edges.last().copied(),
                q1_error_median: median,
                q1_error_p95: p95,
                q1_error_max: max,
                q1_samples: errors.values.len(),
                q1_failures: errors.failures,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_error_is_measured_from_the_brackets_middle_and_skips_grasps_without_one() {
        let r = Reference::Bracket {
            lower: 0.99,
            upper: 1.01,
        };
        assert_eq!(r.error(0.5), Some(0.5));
        assert_eq!(r.error(0.0), Some(1.0));
        assert_eq!(Reference::NotClosure.error(0.5), None);
        assert_eq!(Reference::Failed.error(0.5), None);
    }

    #[test]
    fn the_point_cone_keeps_mu_and_drops_the_spin_friction() {
        let flask = sfc_scenarios::flask::scenario(1, Model::SoftElliptic { mu: 0.2, mu_s: 0.4 })
            .expect("the flask");
        let point = Standin::PointCone8
            .contacts(&flask.contacts)
            .expect("point contacts");
        for (p, c) in point.iter().zip(&flask.contacts) {
            assert_eq!(p.model(), &Model::Point { mu: 0.2 });
            assert_eq!(p.position(), c.position());
        }
    }
}
