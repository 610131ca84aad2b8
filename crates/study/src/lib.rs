//! `sfc-study`: the swept-`(J, K)` study and the scaling runs. It runs the methods and measures;
//! it draws nothing and writes no file (that is `sfc-report`'s job, and the harness's).
//!
//! - [`sweep`]: every cell of the `(J, K)` grid on the flask and on seeded random families, each
//!   answer checked with `verify` and compared with the exact SOCP on the same wrench; the
//!   accuracy pass runs in parallel (rayon), the timings one at a time.
//! - [`scaling`]: time per solve against `ml` for every method, with log-log slopes.
//! - [`flask`]: the paper's Fig. 3 data.
//! - [`q1`]: Ferrari and Canny's Q1 of every cell against the exact cones' of the same grasp,
//!   and of the field's stand-ins for the soft finger.
//! - [`recommend`]: the cheapest cell per tolerance (judged by the excess, and by Q1), and the
//!   Pareto front.
//! - [`certify`]: the certified gap (inscribed and circumscribed cones, no SOCP) and the
//!   cheapest `(J, K)` for a user's own grasp and wrenches.
//!
//! Timing is in-process ([`timing`]): the clock is read around solves, never around set-up, so a
//! method's grasp-only work (its constructor) is never counted as per-wrench cost.
//!
//! The cheapest linearization whose certified gap is within 5% on the paper's flask (what
//! `sfc recommend --tolerance 0.05` prints):
//!
//! ```
//! use sfc_core::Model;
//! use sfc_study::certify::{Limits, recommend};
//!
//! let flask = sfc_scenarios::flask::scenario(21, Model::SoftLinear { mu: 0.2, mu_s: 0.4 })?;
//! let r = recommend(&flask.contacts, &flask.wrenches, 0.05, false, Limits::default())?;
//! assert!(r.cell.gap_max <= 0.05);
//! // J = 10, the paper's choice, is certified only to about 5.3% there: a finer ring wins.
//! assert!(r.cell.lin.j() > 10);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod certify;
pub mod config;
pub mod flask;
pub mod methods;
pub mod q1;
pub mod recommend;
pub mod scaling;
pub mod sets;
pub mod soak;
pub mod stats;
pub mod sweep;
pub mod timing;
pub mod trajectory;

pub use config::Config;
pub use methods::Method;

/// Progress of a long run: a stage with a number of steps, then one tick per step. `Sync`, since
/// the parallel accuracy pass ticks from several threads.
pub trait Progress: Sync {
    /// A new stage of `total` steps.
    fn stage(&self, name: &str, total: u64);
    /// One step done.
    fn tick(&self);
}

/// No progress display.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn stage(&self, _: &str, _: u64) {}
    fn tick(&self) {}
}

/// Everything the study produces.
#[derive(Debug, Clone, Default)]
pub struct Study {
    /// `reports/sweep.csv`.
    pub sweep: Vec<sweep::SweepRow>,
    /// What each set of the sweep holds.
    pub sets: Vec<sweep::SetSummary>,
    /// `reports/scaling.csv`.
    pub scaling: Vec<scaling::ScalingRow>,
    /// `reports/q1-standins.csv`: the field's stand-ins for the soft finger, judged on Q1.
    pub q1_standins: Vec<q1::StandinRow>,
    /// `reports/recommend.csv`.
    pub recommend: Vec<recommend::RecommendRow>,
    /// `reports/flask-forces.csv`.
    pub flask: Vec<flask::FlaskRow>,
    /// Flask points left out of `flask` because an answer failed.
    pub flask_failures: usize,
    /// The exact reference (native) against clarabel on a sample of every set.
    pub crosscheck: Vec<sweep::CrossCheck>,
    /// A user's trajectories: the forces at the recommended cell against the exact answer.
    pub trajectories: Vec<trajectory::Trajectory>,
}

/// Runs the whole study on the built-in sets with every method compiled in: the sweep
/// ([`sweep_sets`]), the flask's Fig. 3 forces and the scaling study.
pub fn run(config: &Config, progress: &dyn Progress) -> Study {
    let methods = Method::all();
    let mut study = sweep_sets(config, &sets::sets(config), &methods, progress);
    progress.stage("flask forces", 1);
    (study.flask, study.flask_failures) = flask::run(config);
    progress.tick();
    study.scaling = scaling::run(config, &methods, progress);
    study
}

/// A user's study: the sweep of `sets` ([`sweep_sets`]) and, for every set that is one
/// trajectory (one grasp whose wrenches have times), the forces along it at the recommended
/// cell against the exact answer ([`trajectory::run`]).
pub fn user(
    config: &Config,
    sets: &[sets::Set],
    methods: &[Method],
    progress: &dyn Progress,
) -> Study {
    let mut study = sweep_sets(config, sets, methods, progress);
    progress.stage("forces along the trajectories", 1);
    study.trajectories = trajectory::run(sets, &study.sweep, &study.recommend);
    progress.tick();
    study
}

/// What both front doors share: the sweep of `sets` with `methods` (the polar method, cold, and
/// the native exact solver are always run: the accuracy pass and the reference are theirs),
/// the exact reference against clarabel on a sample, and the recommendations.
pub fn sweep_sets(
    config: &Config,
    sets: &[sets::Set],
    methods: &[Method],
    progress: &dyn Progress,
) -> Study {
    let mut methods = methods.to_vec();
    for needed in [Method::PolarCold, Method::Socp("native")] {
        if !methods.contains(&needed) {
            methods.insert(0, needed);
        }
    }
    let (sweep, summaries, q1_standins) = sweep::run(config, sets, &methods, progress);
    progress.stage("exact reference against clarabel (sample)", 1);
    let crosscheck = sweep::crosscheck(sets);
    progress.tick();
    let recommend = recommend::recommend(&sweep);
    Study {
        sweep,
        sets: summaries,
        q1_standins,
        recommend,
        crosscheck,
        ..Study::default()
    }
}
