//! The agreement suite: the shared scenario set on which every method is checked against the
//! others (polar against an independent LP, each l1lp backend against polar, ...). Seeded, so
//! every crate's tests solve exactly the same problems.

use crate::flask;
use crate::generate::{self, GraspSpec, ModelKind, Shape};
use sfc_core::{Contact, Model, Wrench};

/// One grasp, its linearization and the wrenches to solve.
#[derive(Debug, Clone)]
pub struct Case {
    /// What the case is, for failure messages.
    pub label: String,
    /// The contacts.
    pub contacts: Vec<Contact>,
    /// `J`.
    pub j: usize,
    /// `K`.
    pub k: usize,
    /// The external wrenches.
    pub wrenches: Vec<Wrench>,
}

/// The three shapes of the random families: a sphere, a cylinder and a box of similar size (mm).
pub const SHAPES: [Shape; 3] = [
    Shape::Sphere { radius: 40.0 },
    Shape::Cylinder {
        radius: 25.0,
        half_height: 60.0,
    },
    Shape::Box {
        half: [20.0, 35.0, 50.0],
    },
];

/// The zero wrench and the twelve axis-aligned ones (moments 40 times the force scale), which hit
/// degenerate faces of `Q`.
pub fn degenerate_wrenches(scale: f64) -> Vec<Wrench> {
    let mut out = vec![Wrench::zeros()];
    for i in 0..6 {
        for sign in [1.0, -1.0] {
            let mut w = Wrench::zeros();
            w[i] = sign * if i < 3 { scale } else { 40.0 * scale };
            out.push(w);
        }
    }
    out
}

/// The flask trajectory (301 points), both soft models, `J = 10`, `K = 1..=4`.
pub fn flask_cases() -> Vec<Case> {
    let mut out = Vec::new();
    for model in [
        Model::SoftLinear { mu: 0.2, mu_s: 0.4 },
        Model::SoftElliptic { mu: 0.2, mu_s: 0.4 },
    ] {
        let Ok(s) = flask::scenario(301, model) else {
            continue;
        };
        for k in 1..=4 {
            out.push(Case {
                label: format!("flask {} K={k}", model.name()),
                contacts: s.contacts.clone(),
                j: 10,
                k,
                wrenches: s.wrenches.clone(),
            });
        }
    }
    out
}

/// `count` random grasps: every model alone and all mixed, `m = 2..=20`, on a sphere, cylinder
/// or box, `J = 3..=12`, `K = 1..=3`; four random wrenches each, plus the degenerate ones on
/// every third grasp.
pub fn random_cases(count: u64) -> Vec<Case> {
    let mut families: Vec<Vec<ModelKind>> = ModelKind::ALL.iter().map(|k| vec![*k]).collect();
    families.push(ModelKind::ALL.to_vec());
    let mut rng = generate::rng(2005);
    let mut out = Vec::new();
    for seed in 0..count {
        let models = families[(seed % families.len() as u64) as usize].clone();
        let shape = SHAPES[(seed / 5 % 3) as usize];
        let m = 2 + (seed as usize * 7) % 19;
        let spec = GraspSpec {
            models: models.clone(),
            ..GraspSpec::new(shape, m, models[0])
        };
        let Ok(contacts) = spec.sample(&mut rng) else {
            continue;
        };
        let j = 3 + (seed as usize) % 10;
        let k = 1 + (seed as usize / 10) % 3;
        let mut wrenches = generate::wrenches(&mut rng, 4, 2.0, 80.0);
        if seed % 3 == 0 {
            wrenches.extend(degenerate_wrenches(1.0));
        }
        out.push(Case {
            label: format!("seed {seed} m={m} J={j} K={k} {models:?}"),
            contacts,
            j,
            k,
            wrenches,
        });
    }
    out
}

/// Exactly symmetric rings of `m = 2, 3, 4, 6, 8` fingers of every model, three `(J, K)` each,
/// with the degenerate wrenches at scale 1 and 1e-6.
pub fn ring_cases() -> Vec<Case> {
    let mut out = Vec::new();
    for m in [2, 3, 4, 6, 8] {
        for model in [
            Model::Frictionless,
            Model::Point { mu: 0.5 },
            Model::SoftLinear { mu: 0.3, mu_s: 1.0 },
            Model::SoftElliptic { mu: 0.3, mu_s: 1.0 },
        ] {
            let Ok(contacts) = generate::ring(m, 30.0, 10.0, model) else {
                continue;
            };
            for (j, k) in [(4, 1), (8, 2), (12, 3)] {
                let mut wrenches = degenerate_wrenches(1.0);
                wrenches.extend(degenerate_wrenches(1e-6));
                out.push(Case {
                    label: format!("ring m={m} {model:?} J={j} K={k}"),
                    contacts: contacts.clone(),
                    j,
                    k,
                    wrenches,
                });
            }
        }
    }
    out
}

/// Grasps with at least 2048 primitive wrenches (the polar method's primal cold path), every
/// model and mixed; frictionless fingers on a sphere give a `W` of rank 3.
pub fn large_cases() -> Vec<Case> {
    let mut rng = generate::rng(77);
    let mut out = Vec::new();
    for seed in 0..24u64 {
        let kind = ModelKind::ALL[(seed % 4) as usize];
        let (m, j, k) = match kind {
            ModelKind::Frictionless => (2048 + seed as usize, 3, 1),
            ModelKind::Point => (4 + seed as usize % 5, 520, 1),
            ModelKind::SoftLinear => (3 + seed as usize % 4, 700, 1),
            ModelKind::SoftElliptic => (3 + seed as usize % 4, 40, 12),
        };
        let models = if seed % 8 == 7 {
            ModelKind::ALL.to_vec()
        } else {
            vec![kind]
        };
        let spec = GraspSpec {
            models,
            ..GraspSpec::new(SHAPES[(seed % 3) as usize], m, kind)
        };
        let Ok(contacts) = spec.sample(&mut rng) else {
            continue;
        };
        let mut wrenches = generate::wrenches(&mut rng, 3, 2.0, 80.0);
        wrenches.extend(degenerate_wrenches(1.0).into_iter().step_by(3));
        out.push(Case {
            label: format!("large seed {seed} {kind:?} m={m} J={j} K={k}"),
            contacts,
            j,
            k,
            wrenches,
        });
    }
    out
}

/// The first `random` random cases and the flask cases as scenario files (no times): what the
/// tests of the file readers read.
#[cfg(test)]
pub(crate) fn files(random: u64) -> Vec<String> {
    random_cases(random)
        .into_iter()
        .chain(flask_cases())
        .map(|c| {
            crate::Scenario {
                name: c.label,
                contacts: c.contacts,
                wrenches: c.wrenches,
                times: None,
            }
            .to_json()
        })
        .collect()
}
