//! The scenario sets the sweep runs over: the flask trajectory in both soft models, and seeded
//! families of random grasps of every friction model on a sphere, a cylinder and a box.

use crate::config::Config;
use sfc_core::{Contact, Grasp, Linearization, Model, Wrench};
use sfc_scenarios::generate::{self, GraspSpec, ModelKind};
use sfc_scenarios::{flask, suite};

/// One grasp and its wrenches.
#[derive(Debug, Clone)]
pub struct Instance {
    /// The contacts.
    pub contacts: Vec<Contact>,
    /// The external wrenches, in order (a trajectory's order for the flask).
    pub wrenches: Vec<Wrench>,
    /// The instant of each wrench, for trajectories.
    pub times: Option<Vec<f64>>,
}

/// A named set of grasps.
#[derive(Debug, Clone)]
pub struct Set {
    /// `flask` or `random` for the built-in sets; a user's set is named after its file.
    pub scenario: String,
    /// The friction model whose grid is swept: every contact's, or in a set that mixes models
    /// the widest of them (soft-elliptic > soft-linear > point > frictionless), whose `K` is
    /// then swept too.
    pub model: ModelKind,
    /// The model's name in the reports ([`model_name`]), `mixed` in a set that mixes models.
    pub model_label: &'static str,
    /// The grasps.
    pub instances: Vec<Instance>,
    /// For each instance, the indices of its wrenches that are timed: all of a timed random
    /// grasp's, evenly spaced points of the flask (in trajectory order), none for the instances
    /// not timed (`Config::timing_grasps` of each family are, spread over its sizes).
    pub timing: Vec<Vec<usize>>,
}

/// The models the sweep covers (frictionless contacts have nothing to linearize).
pub const MODELS: [ModelKind; 3] = [
    ModelKind::Point,
    ModelKind::SoftLinear,
    ModelKind::SoftElliptic,
];

/// The name of a model kind in the reports: `point`, `soft-linear`, `soft-elliptic`.
pub fn model_name(kind: ModelKind) -> &'static str {
    match kind {
        ModelKind::Frictionless => "frictionless",
        ModelKind::Point => "point",
        ModelKind::SoftLinear => "soft-linear",
        ModelKind::SoftElliptic => "soft-elliptic",
    }
}

/// The flask in the paper's coefficients (`mu = 0.2`, `mu_s = 0.4` mm), for a soft model.
pub fn flask_model(kind: ModelKind) -> Option<Model> {
    match kind {
        ModelKind::SoftLinear => Some(Model::SoftLinear { mu: 0.2, mu_s: 0.4 }),
        ModelKind::SoftElliptic => Some(Model::SoftElliptic { mu: 0.2, mu_s: 0.4 }),
        _ => None,
    }
}

/// Every set of the sweep: the flask for the two soft models, then one random family per model.
///
/// Random grasps are kept only if they are force-closure with the coarsest cones of the grid
/// (`J = 3`, `K = 1`), so that no point of the family is infeasible for a reason that has nothing
/// to do with the linearization; the draws that are not are skipped (seeded, so the same ones
/// every run). Wrenches: forces up to 2 N, moments up to 80 N mm in a random direction.
pub fn sets(config: &Config) -> Vec<Set> {
    let mut out = Vec::new();
    for kind in MODELS {
        let Some(model) = flask_model(kind) else {
            continue;
        };
        let Ok(s) = flask::scenario(config.flask_points, model) else {
            continue;
        };
        let n = s.wrenches.len();
        let step = (n / config.timing_flask_points.max(1)).max(1);
        let timing = (0..n).step_by(step).collect();
        out.push(Set {
            scenario: "flask".to_string(),
            model: kind,
            model_label: model_name(kind),
            instances: vec![Instance {
                contacts: s.contacts,
                wrenches: s.wrenches,
                times: s.times,
            }],
            timing: vec![timing],
        });
    }
    let coarse = Linearization::new(3, 1).ok();
    for (index, kind) in MODELS.into_iter().enumerate() {
        let mut rng = generate::rng(20050 + index as u64);
        let mut instances = Vec::new();
        for &m in &config.m_values {
            for shape in suite::SHAPES {
                for _ in 0..config.grasps_per_shape_m {
                    // Up to 64 draws for one force-closure grasp.
                    for _ in 0..64 {
                        let Ok(contacts) = GraspSpec::new(shape, m, kind).sample(&mut rng) else {
                            continue;
                        };
                        let wrenches =
                            generate::wrenches(&mut rng, config.wrenches_per_grasp, 2.0, 80.0);
                        if coarse.is_some_and(|lin| closed(&contacts, lin)) {
                            instances.push(Instance {
                                contacts,
                                wrenches,
                                times: None,
                            });
                            break;
                        }
                    }
                }
            }
        }
        // Time a spread of sizes: the instances are in order of m, so take them evenly spaced.
        let t = config.timing_grasps.min(instances.len());
        let timing = (0..instances.len())
            .map(|i| {
                let timed = t > 0 && (0..t).any(|q| q * instances.len() / t == i);
                if timed {
                    (0..instances[i].wrenches.len()).collect()
                } else {
                    Vec::new()
                }
            })
            .collect();
        out.push(Set {
            scenario: "random".to_string(),
            model: kind,
            model_label: model_name(kind),
            instances,
            timing,
        });
    }
    out
}

fn closed(contacts: &[Contact], lin: Linearization) -> bool {
    Grasp::new(contacts.to_vec(), lin)
        .ok()
        .and_then(|g| sfc_polar::force_closure(&g).ok())
        .is_some_and(|c| c.force_closure)
}

/// The rank of a kind in [`Set::model`]'s order: the widest cone section sweeps the most.
fn width(kind: ModelKind) -> u8 {
    match kind {
        ModelKind::Frictionless => 0,
        ModelKind::Point => 1,
        ModelKind::SoftLinear => 2,
        ModelKind::SoftElliptic => 3,
    }
}

/// A user's set: the grasps of one file (a scenario, or a JSON Lines file of many), named
/// `scenario`. Up to `timed` wrenches are timed, evenly spaced over the set's wrenches in
/// order (grasp after grasp), so a trajectory keeps consecutive points together. `None` if the
/// set holds no wrench.
pub fn user(scenario: &str, instances: Vec<Instance>, timed: usize) -> Option<Set> {
    let kinds: Vec<ModelKind> = instances
        .iter()
        .flat_map(|i| i.contacts.iter().map(|c| ModelKind::of(c.model())))
        .collect();
    let model = kinds.iter().copied().max_by_key(|k| width(*k))?;
    let model_label = if kinds.iter().all(|k| *k == model) {
        model_name(model)
    } else {
        "mixed"
    };
    let total: usize = instances.iter().map(|i| i.wrenches.len()).sum();
    if total == 0 {
        return None;
    }
    let t = timed.min(total);
    // The q-th timed wrench is the (q * total / t)-th of the set.
    let mut picks = (0..t).map(|q| q * total / t).peekable();
    let mut first = 0;
    let timing = instances
        .iter()
        .map(|inst| {
            let end = first + inst.wrenches.len();
            let mut mine = Vec::new();
            while let Some(&p) = picks.peek().filter(|p| **p < end) {
                mine.push(p - first);
                picks.next();
            }
            first = end;
            mine
        })
        .collect();
    Some(Set {
        scenario: scenario.to_string(),
        model,
        model_label,
        instances,
        timing,
    })
}
