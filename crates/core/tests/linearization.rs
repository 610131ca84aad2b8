//! The linearization (eq. 9-10) against the exact cones (eq. 5, 6): edges on the boundary, the
//! edge count of eq. (10), and inscription (every nonnegative combination is exactly feasible).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sfc_core::{Linearization, Model, Scheme};

fn models() -> Vec<Model> {
    let mut out = vec![Model::Frictionless];
    for &(mu, mu_s) in &[(0.2, 0.4), (1.0, 1.0), (1e-3, 1e3), (10.0, 1e-3)] {
        out.push(Model::point(mu).expect("valid"));
        out.push(Model::soft_linear(mu, mu_s).expect("valid"));
        out.push(Model::soft_elliptic(mu, mu_s).expect("valid"));
    }
    out
}

/// The paper's grid and GraspIt!'s rings.
fn grid() -> impl Iterator<Item = Linearization> {
    [3usize, 4, 5, 7, 10, 16, 33, 64]
        .into_iter()
        .flat_map(|j| (1..=8).map(move |k| Linearization::new(j, k).expect("valid grid")))
        .chain(std::iter::once(Linearization::graspit()))
}

#[test]
fn every_edge_lies_on_the_exact_boundary() {
    for model in models() {
        for lin in grid() {
            for s in lin.edges(&model) {
                assert_eq!(s[0], 1.0, "edges are at f_n = 1");
                let margin = model.cone_margin(&s);
                if model == Model::Frictionless {
                    // The frictionless cone is the ray f_n >= 0 and its one edge is that ray.
                    assert_eq!(s, [1.0, 0.0, 0.0, 0.0]);
                } else {
                    assert!(
                        margin.abs() <= 1e-12,
                        "{model:?} {lin:?} {s:?}: margin {margin:e}"
                    );
                }
            }
        }
    }
}

#[test]
fn edge_count_follows_eq_10() {
    for model in models() {
        for lin in grid() {
            let (j, k) = (lin.j(), lin.k());
            let expect = match model {
                _ if lin.scheme() == Scheme::GraspIt => match model {
                    Model::Frictionless => 1,
                    Model::Point { .. } => 8,
                    Model::SoftLinear { .. } => 10,
                    Model::SoftElliptic { .. } => 1 + 5 + 8 + 5 + 1,
                },
                Model::Frictionless => 1,
                Model::Point { .. } => j,
                Model::SoftLinear { .. } => 2 * j - j + 2,
                Model::SoftElliptic { .. } => 2 * j * k - j + 2,
            };
            assert_eq!(lin.edges(&model).len(), expect, "{model:?} {lin:?}");
            assert_eq!(lin.edges_per_contact(&model), expect);
        }
    }
}

#[test]
fn nonnegative_combinations_are_inside_the_exact_cone() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for model in models() {
        for lin in grid() {
            let edges = lin.edges(&model);
            for _ in 0..20 {
                // Sparse and dense combinations: a few edges, or all of them.
                let mut f = [0.0; 4];
                let dense = rng.random::<bool>();
                for s in &edges {
                    if dense || rng.random::<f64>() < 3.0 / edges.len() as f64 {
                        let l = rng.random::<f64>() * 10f64.powi(rng.random_range(-3..3));
                        for (x, e) in f.iter_mut().zip(s) {
                            *x += l * e;
                        }
                    }
                }
                if f[0] == 0.0 {
                    continue;
                }
                assert!(
                    model.contains(&f, 1e-12, 0.0),
                    "{model:?} {lin:?}: {f:?} margin {}",
                    model.cone_margin(&f)
                );
            }
        }
    }
}

#[test]
fn a_point_outside_the_linearization_can_be_inside_the_cone() {
    // The converse does not hold: the inscribed polytope misses part of the cone, which is what
    // the accuracy study measures. Between two ring edges on the exact circle:
    let lin = Linearization::new(4, 1).expect("valid");
    let model = Model::point(1.0).expect("valid");
    let a = std::f64::consts::FRAC_PI_4;
    let f = [1.0, a.cos(), a.sin(), 0.0];
    assert!(model.cone_margin(&f).abs() < 1e-12);
    // The nearest combination of the edges at (1,0) and (0,1) with f_n = 1 is their midpoint,
    // strictly inside the circle: the linearization is inscribed, not equal.
    let mid = [1.0, 0.5, 0.5, 0.0];
    assert!(model.cone_margin(&mid) > 0.29);
    assert_eq!(lin.edges(&model).len(), 4);
}

#[test]
fn graspit_rings_sit_at_their_latitudes() {
    let model = Model::soft_elliptic(0.5, 2.0).expect("valid");
    let edges = Linearization::graspit().edges(&model);
    // South pole, 5 at -45 degrees, 8 on the equator, 5 at +45, north pole.
    let spins: Vec<f64> = edges.iter().map(|s| s[3] / 2.0).collect();
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let expect: Vec<f64> = std::iter::once(-1.0)
        .chain(std::iter::repeat_n(-h, 5))
        .chain(std::iter::repeat_n(0.0, 8))
        .chain(std::iter::repeat_n(h, 5))
        .chain(std::iter::once(1.0))
        .collect();
    assert_eq!(spins.len(), expect.len());
    for (a, b) in spins.iter().zip(&expect) {
        assert!((a - b).abs() < 1e-15, "{spins:?}");
    }
}
