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
    bound: Bound,
}

/// Whether the polytope lies inside the exact section or contains it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Bound {
    /// Every edge on the exact cone's boundary (eq. 9-10): the polytope is inscribed, every
    /// answer is exactly feasible, and its `s` is an upper bound on the exact least `s`.
    #[default]
    Inscribed,
    /// The same edges scaled out until the polytope contains the exact section: a ring of `J`
    /// points by `1 / cos(pi / J)` (point contacts, and the soft-linear bicone, whose poles stay),
    /// the soft-elliptic polytope by `1 / rho`, `rho` its inradius in coordinates where the
    /// ellipsoid is the unit sphere ([`Linearization::inradius`]). Its least `s` is a lower bound
    /// on the exact one; its forces are not feasible.
    Circumscribed,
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
            bound: Bound::Inscribed,
        })
    }

    /// GraspIt!'s soft-contact linearization ([`Scheme::GraspIt`]). `j()` and `k()` report its
    /// widest ring (8) and its rings from the equator to a pole (2).
    pub fn graspit() -> Self {
        Linearization {
            j: 8,
            k: 2,
            scheme: Scheme::GraspIt,
            bound: Bound::Inscribed,
        }
    }

    /// The circumscribed twin of this linearization: the same edges scaled out
    /// ([`Bound::Circumscribed`]), the same counts.
    pub fn circumscribed(self) -> Self {
        Linearization {
            bound: Bound::Circumscribed,
            ..self
        }
    }

    /// The inscribed twin (eq. 9-10 as the paper writes it).
    pub fn inscribed(self) -> Self {
        Linearization {
            bound: Bound::Inscribed,
            ..self
        }
    }

    /// Inscribed or circumscribed.
    pub fn bound(&self) -> Bound {
        self.bound
    }

    /// The inradius `rho` of the inscribed soft-elliptic polytope in coordinates where the
    /// ellipsoid (eq. 8) is the unit sphere (`f_o / mu`, `f_t / mu`, `f_s / mu_s` at `f_n = 1`):
    /// the least distance from the origin to a facet plane. For the paper's rings (aligned, the
    /// same `J` azimuths at every latitude) the facets are the trapezoids between neighbouring
    /// rings and the triangles at the poles, whose planes pass at the mid-azimuth: in the
    /// meridian half-plane a ring at latitude `phi` sits at `(cos(pi / J) cos phi, sin phi)`, a
    /// pole at `(0, +-1)`, and `rho` is the least distance from the origin to the line through two
    /// neighbours (closed form). GraspIt!'s rings are not aligned: `rho` from their 3-D hull.
    pub fn inradius(&self) -> f64 {
        match self.scheme {
            Scheme::Paper => {
                let kk = self.k as i64;
                let c = (PI / self.j as f64).cos();
                let mut profile: Vec<(f64, f64)> = vec![(0.0, -1.0)];
                for k in (1 - kk)..kk {
                    let lat = (k as f64) * PI / (2.0 * kk as f64);
                    let (cl, sl) = if k == 0 {
                        (1.0, 0.0)
                    } else {
                        (lat.cos(), lat.sin())
                    };
                    profile.push((c * cl, sl));
                }
                profile.push((0.0, 1.0));
                profile
                    .windows(2)
                    .map(|p| {
                        let ((r1, z1), (r2, z2)) = (p[0], p[1]);
                        (r1 * z2 - r2 * z1).abs() / (r2 - r1).hypot(z2 - z1)
                    })
                    .fold(f64::INFINITY, f64::min)
            }
            Scheme::GraspIt => {
                let m = Model::SoftElliptic { mu: 1.0, mu_s: 1.0 };
                let points: Vec<[f64; 3]> = graspit_edges(&m)
                    .iter()
                    .map(|e| [e[1], e[2], e[3]])
                    .collect();
                hull_inradius(&points)
            }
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
    ///
    /// Circumscribed ([`Bound::Circumscribed`]): the same edges scaled out, so that the polytope
    /// contains the exact section.
    pub fn edges(&self, model: &Model) -> Vec<ContactForce> {
        let mut edges = self.inscribed_edges(model);
        if self.bound == Bound::Circumscribed {
            match model {
                Model::Frictionless => {}
                Model::Point { .. } | Model::SoftLinear { .. } => {
                    // The ring (f_s = 0) out to the polygon whose sides touch the circle; the
                    // bicone's poles stay.
                    let n = if self.scheme == Scheme::GraspIt {
                        8
                    } else {
                        self.j
                    };
                    let out = 1.0 / (PI / n as f64).cos();
                    for e in edges.iter_mut().filter(|e| e[3] == 0.0) {
                        e[1] *= out;
                        e[2] *= out;
                    }
                }
                Model::SoftElliptic { .. } => {
                    let out = 1.0 / self.inradius();
                    for e in edges.iter_mut() {
                        e[1] *= out;
                        e[2] *= out;
                        e[3] *= out;
                    }
                }
            }
        }
        edges
    }

    /// Eq. (10)'s edges, inscribed.
    fn inscribed_edges(&self, model: &Model) -> Vec<ContactForce> {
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

/// The facet planes `(n, d)`, `n . x <= d` with `|n| = 1`, of the convex hull of `points` (the
/// origin inside): the planes through three of them with every point on one side, by enumeration
/// of triples, for the few points of one contact's section (GraspIt!'s 20, or a test's).
pub fn hull_facets(points: &[[f64; 3]]) -> Vec<([f64; 3], f64)> {
    let sub = |a: &[f64; 3], b: &[f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let n = points.len();
    let mut out = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            for c in b + 1..n {
                let (u, v) = (sub(&points[b], &points[a]), sub(&points[c], &points[a]));
                let nrm = [
                    u[1] * v[2] - u[2] * v[1],
                    u[2] * v[0] - u[0] * v[2],
                    u[0] * v[1] - u[1] * v[0],
                ];
                let len = dot(&nrm, &nrm).sqrt();
                if len < 1e-12 {
                    continue;
                }
                let nrm = nrm.map(|x| x / len);
                let d = dot(&nrm, &points[a]);
                let (nrm, d) = if d < 0.0 {
                    (nrm.map(|x| -x), -d)
                } else {
                    (nrm, d)
                };
                if points.iter().all(|p| dot(&nrm, p) <= d + 1e-12) {
                    out.push((nrm, d));
                }
            }
        }
    }
    out
}

/// The inradius of the convex hull of `points` (the origin inside): the least distance from the
/// origin to a facet plane ([`hull_facets`]).
pub fn hull_inradius(points: &[[f64; 3]]) -> f64 {
    hull_facets(points)
        .iter()
        .map(|f| f.1)
        .fold(f64::INFINITY, f64::min)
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

    /// A section's points in coordinates where the exact section is the unit ball (elliptic),
    /// the unit bicone (linear) or the unit disc (point): `(f_o / mu, f_t / mu, f_s / mu_s)`.
    fn normalized(edges: &[ContactForce], mu: f64, mu_s: f64) -> Vec<[f64; 3]> {
        edges
            .iter()
            .map(|e| [e[1] / mu, e[2] / mu, e[3] / mu_s])
            .collect()
    }

    #[test]
    fn the_closed_form_inradius_is_the_hulls() {
        for j in [3, 4, 5, 6, 8, 10, 12] {
            for k in 1..=4 {
                let lin = Linearization::new(j, k).expect("valid");
                let m = Model::SoftElliptic { mu: 1.0, mu_s: 1.0 };
                let pts = normalized(&lin.edges(&m), 1.0, 1.0);
                let hull = hull_inradius(&pts);
                assert!(
                    (lin.inradius() - hull).abs() < 1e-12,
                    "J={j} K={k}: closed form {} hull {hull}",
                    lin.inradius()
                );
            }
        }
    }

    #[test]
    fn circumscribed_elliptic_polytopes_contain_the_ellipsoid_and_touch_it() {
        let (mu, mu_s) = (0.3, 2.5);
        let m = Model::SoftElliptic { mu, mu_s };
        let lins: Vec<Linearization> = [(3, 1), (4, 2), (10, 1), (10, 3), (7, 4)]
            .iter()
            .map(|&(j, k)| Linearization::new(j, k).expect("valid"))
            .chain([Linearization::graspit()])
            .collect();
        for lin in lins {
            let outer = lin.circumscribed();
            assert_eq!(outer.edges_per_contact(&m), lin.edges_per_contact(&m));
            let pts = normalized(&outer.edges(&m), mu, mu_s);
            let planes = hull_facets(&pts);
            // Containment: points of the sphere, dense in angle, satisfy every facet.
            for a in 0..360 {
                for b in 0..=180 {
                    let (az, lat) = ((a as f64).to_radians(), ((b as f64) - 90.0).to_radians());
                    let x = [az.cos() * lat.cos(), az.sin() * lat.cos(), lat.sin()];
                    for (n, d) in &planes {
                        let v = n[0] * x[0] + n[1] * x[1] + n[2] * x[2];
                        assert!(v <= d + 1e-12, "{lin:?}: {x:?} outside by {}", v - d);
                    }
                }
            }
            // Tight: the nearest facet touches the sphere.
            let rho = planes.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            assert!((rho - 1.0).abs() < 1e-12, "{lin:?}: outer inradius {rho}");
        }
    }

    #[test]
    fn circumscribed_rings_contain_the_circle_and_the_bicone_and_touch_them() {
        let (mu, mu_s) = (0.5, 0.8);
        for j in [3, 4, 5, 8, 10, 16] {
            let lin = Linearization::new(j, 1).expect("valid").circumscribed();
            // Point contact: every side of the polygon at distance exactly 1 from the centre.
            let ring = normalized(&lin.edges(&Model::Point { mu }), mu, 1.0);
            for i in 0..j {
                let (p, q) = (ring[i], ring[(i + 1) % j]);
                let mid = ((p[0] + q[0]) / 2.0).hypot((p[1] + q[1]) / 2.0);
                assert!((mid - 1.0).abs() < 1e-12, "J={j}: side at {mid}");
            }
            // Soft-linear: the bicone |f_t| / mu + |f_s| / mu_s <= 1 inside, touching.
            let m = Model::SoftLinear { mu, mu_s };
            let pts = normalized(&lin.edges(&m), mu, mu_s);
            let planes = hull_facets(&pts);
            for a in 0..720 {
                for b in 0..=100 {
                    let az = (a as f64 / 2.0).to_radians();
                    let z = (b as f64) / 50.0 - 1.0;
                    let r = 1.0 - z.abs();
                    let x = [r * az.cos(), r * az.sin(), z];
                    for (n, d) in &planes {
                        assert!(n[0] * x[0] + n[1] * x[1] + n[2] * x[2] <= d + 1e-12);
                    }
                }
            }
            // The poles stay on the bicone; the equator's sides touch its circle.
            assert!(pts.iter().any(|p| p == &[0.0, 0.0, 1.0]));
        }
    }

    #[test]
    fn circumscribed_frictionless_contacts_are_unchanged() {
        let lin = Linearization::new(6, 2).expect("valid");
        assert_eq!(
            lin.circumscribed().edges(&Model::Frictionless),
            lin.edges(&Model::Frictionless)
        );
        assert_eq!(lin.circumscribed().inscribed(), lin);
    }
}
