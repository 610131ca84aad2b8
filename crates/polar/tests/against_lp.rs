//! The polar method against an independent LP (microlp's simplex on the 1-norm LP): the same
//! least `s` to 1e-9 relative, the same verdict on balanceability, and every answer verified.

mod common;

use common::reference_s;
use sfc_core::{Distributor, Grasp, Linearization, Model, Tolerance, Wrench, verify};
use sfc_polar::Polar;
use sfc_scenarios::flask;
use sfc_scenarios::generate::{self, GraspSpec, ModelKind, Shape};

/// Agreement of two optima, relative to their size (both are sums of nonnegative numbers).
fn agree(s: f64, reference: f64) -> bool {
    (s - reference).abs() <= 1e-9 * s.abs().max(reference.abs()).max(1e-300)
}

/// Runs every wrench through warm and cold polar and the reference; returns (feasible, infeasible).
fn check(label: &str, grasp: &Grasp, wrenches: &[Wrench]) -> (usize, usize) {
    let mut warm = Polar::new(grasp.clone());
    let mut cold = Polar::new(grasp.clone()).warm_start(false);
    let (mut ok, mut inf) = (0, 0);
    for (i, w) in wrenches.iter().enumerate() {
        let reference =
            reference_s(grasp, w).unwrap_or_else(|e| panic!("{label} #{i}: {e}; {w:?}"));
        let a = warm.distribute(w);
        let b = cold.distribute(w);
        match (reference, &a, &b) {
            (Some(r), Ok(a), Ok(b)) => {
                assert!(
                    agree(a.s, r),
                    "{label} #{i}: warm s = {} reference {r}",
                    a.s
                );
                assert!(
                    agree(b.s, r),
                    "{label} #{i}: cold s = {} reference {r}",
                    b.s
                );
                for d in [a, b] {
                    if let Err(e) = verify(grasp.contacts(), w, d, Tolerance::default()) {
                        panic!("{label} #{i}: {e}");
                    }
                }
                ok += 1;
            }
            (
                None,
                Err(sfc_core::DistributeError::Infeasible),
                Err(sfc_core::DistributeError::Infeasible),
            ) => inf += 1,
            _ => panic!("{label} #{i}: reference {reference:?}, warm {a:?}, cold {b:?}"),
        }
    }
    (ok, inf)
}

#[test]
fn flask_both_models_k_1_to_4() {
    for model in [
        Model::soft_linear(0.2, 0.4).expect("valid"),
        Model::soft_elliptic(0.2, 0.4).expect("valid"),
    ] {
        let s = flask::scenario(301, model).expect("valid");
        for k in 1..=4 {
            let g = Grasp::new(
                s.contacts.clone(),
                Linearization::new(10, k).expect("valid"),
            )
            .expect("valid");
            let (ok, inf) = check(&format!("flask {} K={k}", model.name()), &g, &s.wrenches);
            assert_eq!((ok, inf), (301, 0));
        }
    }
}

/// Axis-aligned wrenches and the zero wrench, which hit degenerate faces of Q.
fn degenerate_wrenches(scale: f64) -> Vec<Wrench> {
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

#[test]
fn random_grasps_of_every_model_and_mixed() {
    let shapes = [
        Shape::Sphere { radius: 40.0 },
        Shape::Cylinder {
            radius: 25.0,
            half_height: 60.0,
        },
        Shape::Box {
            half: [20.0, 35.0, 50.0],
        },
    ];
    let mut families: Vec<Vec<ModelKind>> = ModelKind::ALL.iter().map(|k| vec![*k]).collect();
    families.push(ModelKind::ALL.to_vec());
    let mut rng = generate::rng(2005);
    let (mut grasps, mut feasible, mut infeasible) = (0, 0, 0);
    for seed in 0..1050u64 {
        let models = &families[(seed % families.len() as u64) as usize];
        let shape = shapes[(seed / 5 % 3) as usize];
        let m = 2 + (seed as usize * 7) % 19;
        let spec = GraspSpec {
            models: models.clone(),
            ..GraspSpec::new(shape, m, models[0])
        };
        let contacts = spec.sample(&mut rng).expect("valid spec");
        let j = 3 + (seed as usize) % 10;
        let k = 1 + (seed as usize / 10) % 3;
        let g = Grasp::new(contacts, Linearization::new(j, k).expect("valid")).expect("valid");
        let mut wrenches = generate::wrenches(&mut rng, 4, 2.0, 80.0);
        if seed % 3 == 0 {
            wrenches.extend(degenerate_wrenches(1.0));
        }
        let (ok, inf) = check(
            &format!("seed {seed} m={m} J={j} K={k} {models:?}"),
            &g,
            &wrenches,
        );
        grasps += 1;
        feasible += ok;
        infeasible += inf;
    }
    assert!(grasps >= 1000);
    // Not vacuous: both verdicts occur often.
    assert!(
        feasible > 1000 && infeasible > 200,
        "{feasible} feasible, {infeasible} infeasible"
    );
}

#[test]
fn symmetric_rings_are_degenerate_and_still_agree() {
    let mut count = 0;
    for m in [2, 3, 4, 6, 8] {
        for model in [
            Model::Frictionless,
            Model::point(0.5).expect("valid"),
            Model::soft_linear(0.3, 1.0).expect("valid"),
            Model::soft_elliptic(0.3, 1.0).expect("valid"),
        ] {
            let contacts = generate::ring(m, 30.0, 10.0, model).expect("valid");
            for (j, k) in [(4, 1), (8, 2), (12, 3)] {
                let g = Grasp::new(contacts.clone(), Linearization::new(j, k).expect("valid"))
                    .expect("valid");
                let mut wrenches = degenerate_wrenches(1.0);
                wrenches.extend(degenerate_wrenches(1e-6));
                check(&format!("ring m={m} {model:?} J={j} K={k}"), &g, &wrenches);
                count += 1;
            }
        }
    }
    assert_eq!(count, 60);
}

/// Grasps with at least 2048 primitive wrenches take the primal cold path (partial pricing);
/// frictionless fingers on a sphere (W of rank 3) exercise its hand-over to the walk from u = 0.
#[test]
fn large_grasps_take_the_primal_cold_path_and_still_agree() {
    let mut rng = generate::rng(77);
    let mut checked = 0;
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
        let shape = [
            Shape::Sphere { radius: 40.0 },
            Shape::Cylinder {
                radius: 25.0,
                half_height: 60.0,
            },
            Shape::Box {
                half: [20.0, 35.0, 50.0],
            },
        ][(seed % 3) as usize];
        let spec = GraspSpec {
            models,
            ..GraspSpec::new(shape, m, kind)
        };
        let contacts = spec.sample(&mut rng).expect("valid spec");
        let g = Grasp::new(contacts, Linearization::new(j, k).expect("valid")).expect("valid");
        if g.len() < 2048 {
            continue;
        }
        let mut wrenches = generate::wrenches(&mut rng, 3, 2.0, 80.0);
        wrenches.extend(degenerate_wrenches(1.0).into_iter().step_by(3));
        check(
            &format!("large seed {seed} ml={} {kind:?}", g.len()),
            &g,
            &wrenches,
        );
        checked += 1;
    }
    assert!(checked >= 20, "{checked}");
}
