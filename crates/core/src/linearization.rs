//! The polyhedral linearization of the exact cones, eq. (9)-(10).

use crate::{ContactForce, CoreError, Model};
use std::f64::consts::PI;

/// The most edges one contact may have; a larger `(J, K)` is refused at construction rather than
/// exhausting memory later.
pub const MAX_EDGES_PER_CONTACT: usize = 1 << 22;

/// The linearization `{J, K}`: `J` points per latitude ring, `K` rings from the equator to a pole.
///
/// Validated at construction (`J >= 3`, `K >= 1`). `K` applies to soft-elliptic contacts only:
/// soft-linear contacts always use `K = 1` (a larger `K` would put vertices outside the bicone
/// `S_l`), hard fingers use the ring alone (`J` edges) and frictionless contacts their normal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Linearization {
    j: usize,
    k: usize,
    scheme: Scheme,
}

/// Which family of rings a [`Linearization`] places on the exact section.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Scheme {
    /// Eq. (9): `2K - 1` rings of `J` points at latitudes `k pi / 2K`, and the two poles.
    Paper,
    /// GraspIt!'s soft-contact friction ellipsoid: rings of 1, 5, 8, 5, 1 directions at latitudes
    /// 90, 45, 0, -45, -90 degrees (20 edges per soft-elliptic contact). Its 45-degree rings lie
    /// outside the bicone `S_l`, so soft-linear contacts keep the equator of 8 and the poles (10
    /// edges, still inscribed), hard fingers the equator of 8.
    GraspIt,
}

/// GraspIt!'s rings (points, latitude in degrees), south to north, poles excluded.
const GRASPIT_RINGS: [(usize, f64); 3] = [(5, -45.0), (8, 0.0), (5, 45.0)];

impl Linearization {
    /// `{J, K}` with `J >= 3`, `K >= 1`.
    pub fn new(j: usize, k: usize) -> Result<Self, CoreError> {
        if j < 3 {
            return Err(CoreError::InvalidJ(j));
        }
        if k < 1 {
            return Err(CoreError::InvalidK(k));
        }
        let edges = j
            .checked_mul(2 * k - 1)
            .and_then(|x| x.checked_add(2))
            .unwrap_or(usize::MAX);
        if edges > MAX_EDGES_PER_CONTACT {
            return Err(CoreError::TooManyEdges {
                j,
                k,
                edges,
                limit: MAX_EDGES_PER_CONTACT,
            });
        }
        Ok(Linearization {
            j,
            k,
            scheme: Scheme::Paper,
        })
    }

    /// GraspIt!'s soft-contact linearization ([`Scheme::GraspIt`]). `j()` and `k()` report its
    /// widest ring (8) and its rings from the equator to a pole (2).
    pub fn graspit() -> Self {
        Linearization {
            j: 8,
            k: 2,
            scheme: Scheme::GraspIt,
        }
    }

    /// The scheme: the paper's rings or GraspIt!'s.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// `J`, points per ring.
    pub fn j(&self) -> usize {
        self.j
    }

    /// `K` as given (the elliptical model's).
    pub fn k(&self) -> usize {
        self.k
    }

    /// The `K` a contact of this model actually uses: `K` for soft-elliptic, 1 otherwise.
    pub fn k_for(&self, model: &Model) -> usize {
        match model {
            Model::SoftElliptic { .. } => self.k,
            _ => 1,
        }
    }

    /// `l`, the number of edges of one contact: eq. (10) `2JK - J + 2` for soft contacts (with
    /// `K = 1` for the linear model: `J + 2`), `J` for a hard finger, 1 for a frictionless one.
    pub fn edges_per_contact(&self, model: &Model) -> usize {
        if self.scheme == Scheme::GraspIt {
            return match model {
                Model::Frictionless => 1,
                Model::Point { .. } => 8,
                Model::SoftLinear { .. } => 10,
                Model::SoftElliptic { .. } => {
                    2 + GRASPIT_RINGS.iter().map(|(n, _)| n).sum::<usize>()
                }
            };
        }
        match model {
            Model::Frictionless => 1,
            Model::Point { .. } => self.j,
            Model::SoftLinear { .. } | Model::SoftElliptic { .. } => {
                2 * self.j * self.k_for(model) - self.j + 2
            }
        }
    }

    /// The edges `s_j` (eq. 10) of one contact's linearized cone, each at `f_n = 1`.
    ///
    /// Eq. (9): `t_jk = [mu cos(2 pi j / J) cos(k pi / 2K), mu sin(2 pi j / J) cos(k pi / 2K),
    /// mu_s sin(k pi / 2K)]`, `k = -K..K`, one point at each pole `k = +-K` (set exactly to
    /// `[0, 0, +-mu_s]`), `J` points on every other ring. Every edge lies on the exact cone's
    /// boundary, so the polytope is inscribed and every nonnegative combination is exactly feasible.
    /// Order: the south pole, the rings from south to north (`j = 1..J` on each), the north pole.
    pub fn edges(&self, model: &Model) -> Vec<ContactForce> {
        if self.scheme == Scheme::GraspIt {
            return graspit_edges(model);
        }
        match *model {
            Model::Frictionless => vec![[1.0, 0.0, 0.0, 0.0]],
            Model::Point { mu } => (1..=self.j)
                .map(|j| {
                    let (o, t) = ring(j, self.j, mu);
                    [1.0, o, t, 0.0]
                })
                .collect(),
            Model::SoftLinear { mu, mu_s } | Model::SoftElliptic { mu, mu_s } => {
                let kk = self.k_for(model) as i64;
                let rings = ((1 - kk)..kk).map(|k| (self.j, (k as f64) * PI / (2.0 * kk as f64)));
                soft_edges(mu, mu_s, rings, self.edges_per_contact(model))
            }
        }
    }
}

/// Point `j` of a ring of `n`, at angle `2 pi j / n`, scaled: `(scale cos, scale sin)`.
/// Quarter turns are exact, so that symmetric grasps stay exactly symmetric.
fn ring(j: usize, n: usize, scale: f64) -> (f64, f64) {
    let (c, s) = match (4 * j % n == 0).then_some(4 * j / n % 4) {
        Some(0) => (1.0, 0.0),
        Some(1) => (0.0, 1.0),
        Some(2) => (-1.0, 0.0),
        Some(3) => (0.0, -1.0),
        _ => {
            let a = 2.0 * PI * (j as f64) / (n as f64);
            (a.cos(), a.sin())
        }
    };
    (scale * c, scale * s)
}

/// The soft edges: the south pole, `rings` (points, latitude in radians) south to north, the
/// north pole. A point at latitude `lat` and angle `a` is `[1, mu cos a cos lat, mu sin a cos lat,
/// mu_s sin lat]`, on the ellipsoid `S_e` (eq. 8), and on the bicone `S_l` when `lat = 0`.
fn soft_edges(
    mu: f64,
    mu_s: f64,
    rings: impl Iterator<Item = (usize, f64)>,
    capacity: usize,
) -> Vec<ContactForce> {
    let mut out = Vec::with_capacity(capacity);
    out.push([1.0, 0.0, 0.0, -mu_s]);
    for (n, lat) in rings {
        // Latitude 0 exactly, so that the equator has no spin component.
        let (c, s) = if lat == 0.0 {
            (1.0, 0.0)
        } else {
            (lat.cos(), lat.sin())
        };
        for j in 1..=n {
            let (o, t) = ring(j, n, mu * c);
            out.push([1.0, o, t, mu_s * s]);
        }
    }
    out.push([1.0, 0.0, 0.0, mu_s]);
    out
}

/// [`Scheme::GraspIt`]'s edges.
fn graspit_edges(model: &Model) -> Vec<ContactForce> {
    match *model {
        Model::Frictionless => vec![[1.0, 0.0, 0.0, 0.0]],
        Model::Point { mu } => (1..=8)
            .map(|j| {
                let (o, t) = ring(j, 8, mu);
                [1.0, o, t, 0.0]
            })
            .collect(),
        Model::SoftLinear { mu, mu_s } => soft_edges(mu, mu_s, [(8, 0.0)].into_iter(), 10),
        Model::SoftElliptic { mu, mu_s } => soft_edges(
            mu,
            mu_s,
            GRASPIT_RINGS.iter().map(|&(n, deg)| (n, deg.to_radians())),
            20,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_j_and_k_are_typed_errors() {
        assert_eq!(Linearization::new(2, 1), Err(CoreError::InvalidJ(2)));
        assert_eq!(Linearization::new(10, 0), Err(CoreError::InvalidK(0)));
        assert!(matches!(
            Linearization::new(usize::MAX / 2, 3),
            Err(CoreError::TooManyEdges { .. })
        ));
        assert!(Linearization::new(3, 1).is_ok());
    }

    #[test]
    fn paper_example_has_twelve_edges_per_soft_contact() {
        let lin = Linearization::new(10, 1).expect("valid");
        let m = Model::soft_linear(0.2, 0.4).expect("valid");
        assert_eq!(lin.edges_per_contact(&m), 12);
        assert_eq!(lin.edges(&m).len(), 12);
        // K is ignored for the linear model.
        let lin4 = Linearization::new(10, 4).expect("valid");
        assert_eq!(lin4.edges(&m), lin.edges(&m));
    }
}
