//! Seeded generators of grasps and wrenches: the shared random scenarios of every test, bench and
//! study. The same seed gives the same grasp on every machine (ChaCha8).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sfc_core::{Contact, CoreError, Model, Vec3, Wrench};
use std::f64::consts::PI;

/// The seeded generator every scenario uses.
pub type SeededRng = ChaCha8Rng;

/// A generator from a seed.
pub fn rng(seed: u64) -> SeededRng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// The surface contacts are placed on (mm), centred at the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A sphere of this radius.
    Sphere {
        /// Radius (mm).
        radius: f64,
    },
    /// A cylinder along z: the side and the two caps.
    Cylinder {
        /// Radius (mm).
        radius: f64,
        /// Half of the height (mm).
        half_height: f64,
    },
    /// An axis-aligned box.
    Box {
        /// Half extents along x, y, z (mm).
        half: [f64; 3],
    },
}

impl Shape {
    /// The shape's name for reports.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Sphere { .. } => "sphere",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Box { .. } => "box",
        }
    }

    /// A uniformly random point on the surface and the inward normal there.
    pub fn sample(&self, rng: &mut impl Rng) -> (Vec3, Vec3) {
        match *self {
            Shape::Sphere { radius } => {
                let d = unit_vector(rng);
                (d * radius, -d)
            }
            Shape::Cylinder {
                radius,
                half_height,
            } => {
                let side = 2.0 * PI * radius * 2.0 * half_height;
                let caps = 2.0 * PI * radius * radius;
                let a = rng.random_range(0.0..2.0 * PI);
                if rng.random_range(0.0..side + caps) < side {
                    let z = rng.random_range(-half_height..half_height);
                    let (s, c) = a.sin_cos();
                    (Vec3::new(radius * c, radius * s, z), Vec3::new(-c, -s, 0.0))
                } else {
                    let r = radius * rng.random::<f64>().sqrt();
                    let top = rng.random::<bool>();
                    let z = if top { half_height } else { -half_height };
                    let (s, c) = a.sin_cos();
                    let n = Vec3::new(0.0, 0.0, if top { -1.0 } else { 1.0 });
                    (Vec3::new(r * c, r * s, z), n)
                }
            }
            Shape::Box { half } => {
                let areas = [half[1] * half[2], half[0] * half[2], half[0] * half[1]];
                let total: f64 = areas.iter().sum();
                let mut pick = rng.random_range(0.0..total);
                let mut axis = 2;
                for (i, a) in areas.iter().enumerate() {
                    if pick < *a {
                        axis = i;
                        break;
                    }
                    pick -= a;
                }
                let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
                let mut p = Vec3::zeros();
                for i in 0..3 {
                    p[i] = if i == axis {
                        sign * half[i]
                    } else {
                        rng.random_range(-half[i]..half[i])
                    };
                }
                (p, Vec3::ith(axis, -sign))
            }
        }
    }
}

/// A uniformly random unit vector.
pub fn unit_vector(rng: &mut impl Rng) -> Vec3 {
    loop {
        let v = Vec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

/// The kind of contact model, without its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// [`Model::Frictionless`].
    Frictionless,
    /// [`Model::Point`].
    Point,
    /// [`Model::SoftLinear`].
    SoftLinear,
    /// [`Model::SoftElliptic`].
    SoftElliptic,
}

impl ModelKind {
    /// All four kinds.
    pub const ALL: [ModelKind; 4] = [
        ModelKind::Frictionless,
        ModelKind::Point,
        ModelKind::SoftLinear,
        ModelKind::SoftElliptic,
    ];

    /// The model of this kind with these coefficients.
    pub fn with(self, mu: f64, mu_s: f64) -> Result<Model, CoreError> {
        match self {
            ModelKind::Frictionless => Ok(Model::Frictionless),
            ModelKind::Point => Model::point(mu),
            ModelKind::SoftLinear => Model::soft_linear(mu, mu_s),
            ModelKind::SoftElliptic => Model::soft_elliptic(mu, mu_s),
        }
    }

    /// The kind of a model.
    pub fn of(model: &Model) -> Self {
        match model {
            Model::Frictionless => ModelKind::Frictionless,
            Model::Point { .. } => ModelKind::Point,
            Model::SoftLinear { .. } => ModelKind::SoftLinear,
            Model::SoftElliptic { .. } => ModelKind::SoftElliptic,
        }
    }
}

/// What a random grasp looks like: the shape, the number of contacts, the models (each contact
/// draws one of them uniformly: one entry for a single-model grasp, several for a mix) and the
/// ranges friction is drawn from (uniformly in `log`, so a range over decades is sampled evenly).
#[derive(Debug, Clone, PartialEq)]
pub struct GraspSpec {
    /// Where contacts go.
    pub shape: Shape,
    /// Contacts, at least 1.
    pub m: usize,
    /// The models contacts draw from (not empty).
    pub models: Vec<ModelKind>,
    /// Range of `mu` (dimensionless), `lo <= hi`, both positive.
    pub mu: (f64, f64),
    /// Range of `mu_s` (mm), `lo <= hi`, both positive.
    pub mu_s: (f64, f64),
}

fn log_uniform(rng: &mut impl Rng, (lo, hi): (f64, f64)) -> f64 {
    if lo >= hi {
        lo
    } else {
        (rng.random_range(lo.ln()..hi.ln())).exp()
    }
}

impl GraspSpec {
    /// A spec with one model and the friction of the paper's example scaled to the shape
    /// (`mu` in 0.1..1, `mu_s` in 0.1..2 mm).
    pub fn new(shape: Shape, m: usize, model: ModelKind) -> Self {
        GraspSpec {
            shape,
            m,
            models: vec![model],
            mu: (0.1, 1.0),
            mu_s: (0.1, 2.0),
        }
    }

    /// Draws a grasp: `m` contacts on the surface, inward normals, random tangent orientation.
    pub fn sample(&self, rng: &mut impl Rng) -> Result<Vec<Contact>, CoreError> {
        (0..self.m)
            .map(|_| {
                let (p, n) = self.shape.sample(rng);
                let kind = if self.models.is_empty() {
                    ModelKind::Frictionless
                } else {
                    self.models[rng.random_range(0..self.models.len())]
                };
                let model = kind.with(log_uniform(rng, self.mu), log_uniform(rng, self.mu_s))?;
                Contact::new(p, n, Some(unit_vector(rng)), model)
            })
            .collect()
    }
}

/// `n` random wrenches: a uniformly random direction in force and in moment, magnitudes uniform
/// in `[0, force_scale]` (N) and `[0, moment_scale]` (N mm).
pub fn wrenches(rng: &mut impl Rng, n: usize, force_scale: f64, moment_scale: f64) -> Vec<Wrench> {
    (0..n)
        .map(|_| {
            let f = unit_vector(rng) * rng.random_range(0.0..=force_scale);
            let m = unit_vector(rng) * rng.random_range(0.0..=moment_scale);
            Wrench::new(f[0], f[1], f[2], m[0], m[1], m[2])
        })
        .collect()
}

/// `m` contacts equally spaced on a circle of `radius` in the plane `z = height`, normals to the
/// axis, `o` along z: an exactly symmetric (and degenerate) grasp.
pub fn ring(m: usize, radius: f64, height: f64, model: Model) -> Result<Vec<Contact>, CoreError> {
    (0..m)
        .map(|i| {
            // Quarter turns exactly, so that opposed fingers are exactly opposed.
            let (s, c) = match (4 * i % m == 0).then_some(4 * i / m % 4) {
                Some(0) => (0.0, 1.0),
                Some(1) => (1.0, 0.0),
                Some(2) => (0.0, -1.0),
                Some(3) => (-1.0, 0.0),
                _ => (2.0 * PI * i as f64 / m as f64).sin_cos(),
            };
            Contact::new(
                Vec3::new(radius * c, radius * s, height),
                Vec3::new(-c, -s, 0.0),
                Some(Vec3::z()),
                model,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normals_point_inward_and_points_lie_on_the_surface() {
        let shapes = [
            Shape::Sphere { radius: 40.0 },
            Shape::Cylinder {
                radius: 30.0,
                half_height: 60.0,
            },
            Shape::Box {
                half: [20.0, 30.0, 40.0],
            },
        ];
        let mut r = rng(7);
        for shape in shapes {
            for _ in 0..200 {
                let (p, n) = shape.sample(&mut r);
                assert!((n.norm() - 1.0).abs() < 1e-12);
                // Inward: moving along n from the surface goes towards the centre (convex shapes).
                assert!(p.dot(&n) < 0.0, "{shape:?} {p} {n}");
                let on = match shape {
                    Shape::Sphere { radius } => (p.norm() - radius).abs() < 1e-9,
                    Shape::Cylinder {
                        radius,
                        half_height,
                    } => {
                        (p.xy().norm() - radius).abs() < 1e-9
                            || (p.z.abs() - half_height).abs() < 1e-9
                    }
                    Shape::Box { half } => (0..3).any(|i| (p[i].abs() - half[i]).abs() < 1e-9),
                };
                assert!(on, "{shape:?} {p}");
            }
        }
    }

    #[test]
    fn same_seed_same_grasp() {
        let spec = GraspSpec {
            models: ModelKind::ALL.to_vec(),
            ..GraspSpec::new(Shape::Sphere { radius: 50.0 }, 6, ModelKind::Point)
        };
        let a = spec.sample(&mut rng(3)).expect("valid");
        let b = spec.sample(&mut rng(3)).expect("valid");
        assert_eq!(a, b);
        let c = spec.sample(&mut rng(4)).expect("valid");
        assert_ne!(a, c);
    }
}
