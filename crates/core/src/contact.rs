//! Contacts, the four contact models and their exact friction cones (eq. 1, 5, 6).

use crate::CoreError;
use nalgebra::{Matrix6x4, Vector3};

/// A 3-vector in the object frame (mm for positions).
pub type Vec3 = Vector3<f64>;

/// A contact force `[f_n, f_o, f_t, f_s]` in the contact's `{n, o, t}` frame (eq. 1), in N and N mm.
///
/// Components a model does not transmit are zero: a frictionless contact uses `f_n` only, a hard
/// finger `f_n, f_o, f_t`.
pub type ContactForce = [f64; 4];

/// The contact model: which components a contact transmits and its exact friction cone.
///
/// Build with the validating constructors ([`Model::point`], ...) or check an enum literal with
/// [`Model::validate`]; [`Contact::new`] validates its model either way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Model {
    /// Frictionless point contact: `f = [f_n]`, `f_n >= 0`.
    Frictionless,
    /// Hard finger (point contact with friction): `f_n >= sqrt(f_o^2 + f_t^2) / mu`.
    Point {
        /// Coulomb friction coefficient (dimensionless).
        mu: f64,
    },
    /// Soft finger, linear model, eq. (5): `f_n >= sqrt(f_o^2 + f_t^2) / mu + |f_s| / mu_s`.
    SoftLinear {
        /// Coulomb friction coefficient (dimensionless).
        mu: f64,
        /// Spin friction coefficient `mu_s` (mm).
        mu_s: f64,
    },
    /// Soft finger, elliptical model, eq. (6): `f_n >= sqrt((f_o^2 + f_t^2) / mu^2 + f_s^2 / mu_s'^2)`.
    SoftElliptic {
        /// Coulomb friction coefficient (dimensionless).
        mu: f64,
        /// Spin friction coefficient `mu_s'` (mm).
        mu_s: f64,
    },
}

fn positive(field: &'static str, value: f64) -> Result<f64, CoreError> {
    if !value.is_finite() {
        Err(CoreError::NonFinite { field, value })
    } else if value <= 0.0 {
        Err(CoreError::NonPositive { field, value })
    } else {
        Ok(value)
    }
}

/// `sqrt(a^2 + b^2)`, as `f64::hypot` gives it to within an ulp or two, without its cost: the
/// squares are summed directly where they can neither overflow nor underflow (both below 1e150
/// and the larger above 1e-150), and `hypot` takes the rest.
#[inline]
pub(crate) fn norm2(a: f64, b: f64) -> f64 {
    let (x, y) = (a.abs(), b.abs());
    let (big, small) = if x >= y { (x, y) } else { (y, x) };
    if big < 1e150 && (big > 1e-150 || big == 0.0) && small.is_finite() {
        (a * a + b * b).sqrt()
    } else {
        a.hypot(b)
    }
}

impl Model {
    /// A hard finger with friction `mu > 0`.
    pub fn point(mu: f64) -> Result<Self, CoreError> {
        Ok(Model::Point {
            mu: positive("mu", mu)?,
        })
    }

    /// A soft finger, linear model (5), with `mu > 0` and `mu_s > 0`.
    pub fn soft_linear(mu: f64, mu_s: f64) -> Result<Self, CoreError> {
        Ok(Model::SoftLinear {
            mu: positive("mu", mu)?,
            mu_s: positive("mu_s", mu_s)?,
        })
    }

    /// A soft finger, elliptical model (6), with `mu > 0` and `mu_s' > 0`.
    pub fn soft_elliptic(mu: f64, mu_s: f64) -> Result<Self, CoreError> {
        Ok(Model::SoftElliptic {
            mu: positive("mu", mu)?,
            mu_s: positive("mu_s", mu_s)?,
        })
    }

    /// Checks the parameters of a model built as an enum literal.
    pub fn validate(&self) -> Result<(), CoreError> {
        match *self {
            Model::Frictionless => Ok(()),
            Model::Point { mu } => positive("mu", mu).map(|_| ()),
            Model::SoftLinear { mu, mu_s } | Model::SoftElliptic { mu, mu_s } => {
                positive("mu", mu)?;
                positive("mu_s", mu_s).map(|_| ())
            }
        }
    }

    /// The name used in scenario files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Frictionless => "frictionless",
            Model::Point { .. } => "point",
            Model::SoftLinear { .. } => "soft-linear",
            Model::SoftElliptic { .. } => "soft-elliptic",
        }
    }

    /// How many force components the model transmits: 1, 3, 4 or 4.
    pub fn dim(&self) -> usize {
        match self {
            Model::Frictionless => 1,
            Model::Point { .. } => 3,
            Model::SoftLinear { .. } | Model::SoftElliptic { .. } => 4,
        }
    }

    /// `mu`, or `None` for a frictionless contact.
    pub fn mu(&self) -> Option<f64> {
        match *self {
            Model::Frictionless => None,
            Model::Point { mu } | Model::SoftLinear { mu, .. } | Model::SoftElliptic { mu, .. } => {
                Some(mu)
            }
        }
    }

    /// `mu_s` (or `mu_s'`), or `None` for a model without spin friction.
    pub fn mu_s(&self) -> Option<f64> {
        match *self {
            Model::SoftLinear { mu_s, .. } | Model::SoftElliptic { mu_s, .. } => Some(mu_s),
            _ => None,
        }
    }

    /// The signed margin of `f` in the model's exact cone, in units of normal force (N).
    ///
    /// Positive inside, zero on the boundary, negative outside:
    /// - soft-linear, eq. (5): `f_n - sqrt(f_o^2 + f_t^2) / mu - |f_s| / mu_s`;
    /// - soft-elliptic, eq. (6): `f_n - sqrt((f_o^2 + f_t^2) / mu^2 + f_s^2 / mu_s'^2)`;
    /// - point: `f_n - sqrt(f_o^2 + f_t^2) / mu`;
    /// - frictionless: `f_n`.
    ///
    /// A component the model cannot transmit, if non-zero, makes the margin at most minus its
    /// magnitude (a frictionless contact's cone is the ray `f_n >= 0`, so its margin is never
    /// positive when `f_o`, `f_t` or `f_s` is not zero).
    pub fn cone_margin(&self, f: &ContactForce) -> f64 {
        let [f_n, f_o, f_t, f_s] = *f;
        let tangential = norm2(f_o, f_t);
        let (core, foreign) = match *self {
            Model::Frictionless => (f_n, f_o.abs() + f_t.abs() + f_s.abs()),
            Model::Point { mu } => (f_n - tangential / mu, f_s.abs()),
            Model::SoftLinear { mu, mu_s } => (f_n - tangential / mu - f_s.abs() / mu_s, 0.0),
            Model::SoftElliptic { mu, mu_s } => (f_n - norm2(tangential / mu, f_s / mu_s), 0.0),
        };
        if foreign > 0.0 {
            core.min(-foreign)
        } else {
            core
        }
    }

    /// The load `g_n + h(g_o, g_t, g_s)` of the polar constraint of the exact cone, for
    /// `g = G_i^T u` (eq. 22-24 with the exact cones in place of the linearized ones): `h` is the
    /// support function of the exact section at `f_n = 1` (eq. 7, 8), so `u` lies in the exact
    /// polar set when every contact's load is at most 1, and `f^T g <= f_n * load` for every `f`
    /// in the cone.
    /// - soft-linear (5): `h = max(mu |(g_o, g_t)|, mu_s |g_s|)`;
    /// - soft-elliptic (6): `h = sqrt(mu^2 (g_o^2 + g_t^2) + mu_s'^2 g_s^2)`;
    /// - point: `h = mu |(g_o, g_t)|`;
    /// - frictionless: `h = 0`.
    pub fn polar_load(&self, g: &[f64; 4]) -> f64 {
        let [g_n, g_o, g_t, g_s] = *g;
        let tangential = norm2(g_o, g_t);
        g_n + match *self {
            Model::Frictionless => 0.0,
            Model::Point { mu } => mu * tangential,
            Model::SoftLinear { mu, mu_s } => (mu * tangential).max(mu_s * g_s.abs()),
            Model::SoftElliptic { mu, mu_s } => norm2(mu * tangential, mu_s * g_s),
        }
    }

    /// The edge `s = [1, t]` of the exact cone at which [`Model::polar_load`] is attained for
    /// `g`: `t` the point of the exact section (eq. 7, 8) where the support function `h` is
    /// reached, so `s^T g = g_n + h(g)` and `s` lies on the cone's boundary. An edge at `t` is an
    /// inscribed edge (eq. 10) wherever on the section it lies: adding it to a linearization
    /// keeps the polytope inside the exact cone, and cuts its polar set at `g`.
    /// - soft-linear: the ring point `mu (g_o, g_t) / |(g_o, g_t)|` or the pole
    ///   `(0, 0, mu_s sign g_s)`, whichever gives the larger `h`;
    /// - soft-elliptic: `(mu^2 g_o, mu^2 g_t, mu_s'^2 g_s) / h`;
    /// - point: the ring point; frictionless: `[1, 0, 0, 0]`.
    ///
    /// Where the tangential part is zero any point of the ring attains `h`; the one along `o` is
    /// given.
    pub fn support_edge(&self, g: &[f64; 4]) -> ContactForce {
        let [_, g_o, g_t, g_s] = *g;
        let tangential = g_o.hypot(g_t);
        let ring = |mu: f64| {
            if tangential > 0.0 {
                [1.0, mu * g_o / tangential, mu * g_t / tangential, 0.0]
            } else {
                [1.0, mu, 0.0, 0.0]
            }
        };
        match *self {
            Model::Frictionless => [1.0, 0.0, 0.0, 0.0],
            Model::Point { mu } => ring(mu),
            Model::SoftLinear { mu, mu_s } => {
                if mu * tangential >= mu_s * g_s.abs() {
                    ring(mu)
                } else {
                    [1.0, 0.0, 0.0, mu_s.copysign(g_s)]
                }
            }
            Model::SoftElliptic { mu, mu_s } => {
                let h = (mu * tangential).hypot(mu_s * g_s);
                if h > 0.0 {
                    [
                        1.0,
                        mu * mu * g_o / h,
                        mu * mu * g_t / h,
                        mu_s * mu_s * g_s / h,
                    ]
                } else {
                    [1.0, mu, 0.0, 0.0]
                }
            }
        }
    }

    /// The model with `mu` times `friction` and `mu_s` times `spin` (a frictionless contact is
    /// unchanged; a hard finger takes `friction` only). Refused like any model whose coefficient
    /// is not a positive finite number.
    pub fn scaled(&self, friction: f64, spin: f64) -> Result<Self, CoreError> {
        let m = match *self {
            Model::Frictionless => Model::Frictionless,
            Model::Point { mu } => Model::Point { mu: mu * friction },
            Model::SoftLinear { mu, mu_s } => Model::SoftLinear {
                mu: mu * friction,
                mu_s: mu_s * spin,
            },
            Model::SoftElliptic { mu, mu_s } => Model::SoftElliptic {
                mu: mu * friction,
                mu_s: mu_s * spin,
            },
        };
        m.validate()?;
        Ok(m)
    }

    /// The size of `f` in units of normal force: `|f_n|` plus the friction components divided by
    /// their coefficients. Scale for the tolerance of [`Model::contains`].
    pub fn force_scale(&self, f: &ContactForce) -> f64 {
        let [f_n, f_o, f_t, f_s] = *f;
        let mu = self.mu().unwrap_or(1.0);
        let mu_s = self.mu_s().unwrap_or(1.0);
        f_n.abs() + f_o.hypot(f_t) / mu + f_s.abs() / mu_s
    }

    /// Exact cone membership with a relative tolerance: `margin >= -rel_tol * scale`, where
    /// `scale` is the larger of [`Model::force_scale`] of `f` and `floor` (pass the problem's total
    /// normal force so that a negligible contact is judged against the whole grasp).
    pub fn contains(&self, f: &ContactForce, rel_tol: f64, floor: f64) -> bool {
        let margin = self.cone_margin(f);
        margin.is_finite() && margin >= -rel_tol * self.force_scale(f).max(floor)
    }
}

/// One contact of a grasp: where it is, its local frame `{n, o, t}` and its model.
///
/// Built once by [`Contact::new`], which validates every number and orthonormalizes the frame, so
/// the rest of the workspace never sees a degenerate contact.
#[derive(Debug, Clone)]
pub struct Contact {
    position: Vec3,
    normal: Vec3,
    o: Vec3,
    t: Vec3,
    model: Model,
    /// One over the length of the normal as given (the frame's derivatives need it).
    inv_normal_length: f64,
    /// One over the length of the tangent's direction made orthogonal to the normal, before it
    /// was normalized into `o`.
    inv_orth_length: f64,
    /// The unit direction `o` was made orthogonal to the normal from: the tangent as given,
    /// or the chosen coordinate axis.
    tangent_dir: Vec3,
}

/// Two contacts are equal when they are the same contact: position, frame and model (not the
/// lengths the normal and tangent were given with).
impl PartialEq for Contact {
    fn eq(&self, other: &Self) -> bool {
        self.position == other.position
            && self.normal == other.normal
            && self.o == other.o
            && self.t == other.t
            && self.model == other.model
    }
}

fn finite3(field: &'static str, v: &Vec3) -> Result<(), CoreError> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(CoreError::NonFinite { field, value }),
        None => Ok(()),
    }
}

/// `v / |v|`, computed without overflow or underflow; `None` if `v` is zero.
fn normalized(v: &Vec3) -> Option<Vec3> {
    let m = v.amax();
    if m == 0.0 || !m.is_finite() {
        return None;
    }
    let scaled = v / m;
    Some(scaled / scaled.norm())
}

impl Contact {
    /// A contact at `position` (mm) with inward `normal` and optional first tangent `o`.
    ///
    /// The normal is normalized; the tangent is made orthogonal to it (Gram-Schmidt) and
    /// normalized; without a tangent, `o` is the coordinate axis least aligned with `n` (the lowest
    /// index on ties), projected. `t = n x o` completes the right-handed frame.
    ///
    /// Errors: a non-finite number, a zero normal or tangent, a tangent parallel to the normal
    /// (its component orthogonal to `n` below `1e-9` of its length), an invalid model.
    pub fn new(
        position: Vec3,
        normal: Vec3,
        tangent: Option<Vec3>,
        model: Model,
    ) -> Result<Self, CoreError> {
        finite3("position", &position)?;
        finite3("normal", &normal)?;
        model.validate()?;
        let n = normalized(&normal).ok_or(CoreError::ZeroVector { field: "normal" })?;
        let dir = match tangent {
            Some(tangent) => {
                finite3("tangent", &tangent)?;
                normalized(&tangent).ok_or(CoreError::ZeroVector { field: "tangent" })?
            }
            None => {
                let axis = (0..3)
                    .min_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
                    .unwrap_or(0);
                Vec3::ith(axis, 1.0)
            }
        };
        let orth = dir - n * n.dot(&dir);
        if tangent.is_some() && orth.norm() < 1e-9 {
            return Err(CoreError::ParallelTangent);
        }
        let o = orth.normalize();
        let t = n.cross(&o);
        Ok(Contact {
            position,
            normal: n,
            o,
            t,
            model,
            inv_normal_length: 1.0 / normal.norm(),
            inv_orth_length: 1.0 / orth.norm(),
            tangent_dir: dir,
        })
    }

    /// The same contact (position and frame) with another model, validated.
    pub fn with_model(&self, model: Model) -> Result<Self, CoreError> {
        model.validate()?;
        Ok(Contact {
            model,
            ..self.clone()
        })
    }

    /// The derivative with respect to the normal as given (the vector before it was normalized,
    /// the tangent held as given) of a function of the frame whose derivatives with respect to
    /// its unit vectors `n`, `o`, `t`, each taken as free, are `a_n`, `a_o`, `a_t`. With
    /// `n = v / |v|`, `o` the unit part of the tangent's direction `d` orthogonal to `n` and
    /// `t = n x o`: `dt = dn x o + n x do` moves `a_t` onto the other two; `do` is
    /// `(I - o o^T) / |d - n (n . d)|` times `-(n . d) dn - n (d . dn)`; and `dn = (I - n n^T) dv
    /// / |v|`, so the result lies in the plane orthogonal to `n`.
    ///
    /// Written so that its dot products are independent of one another: with `b_o = a_o + a_t x
    /// n`, `o . b_o = o . a_o + t . a_t` and `n . b_o = n . a_o` (`o`, `t` orthogonal to `n`), and
    /// the final projection's `n . d_n` follows from those.
    #[inline]
    pub fn normal_chain(&self, a_n: &Vec3, a_o: &Vec3, a_t: &Vec3) -> Vec3 {
        let (n, o, t, dir) = (&self.normal, &self.o, &self.t, &self.tangent_dir);
        let k = n.dot(dir);
        let t_at = t.dot(a_t);
        let b_o = a_o + a_t.cross(n);
        // do's factor c = (I - o o^T) b_o / |d - n (n . d)|, and c . n.
        let c = (b_o - o * (o.dot(a_o) + t_at)) * self.inv_orth_length;
        let c_n = n.dot(a_o) * self.inv_orth_length;
        let d_n = a_n + o.cross(a_t) - c * k - dir * c_n;
        let n_dn = n.dot(a_n) + t_at - 2.0 * k * c_n;
        (d_n - n * n_dn) * self.inv_normal_length
    }

    /// The contact point `r_i` in the object frame (mm).
    pub fn position(&self) -> &Vec3 {
        &self.position
    }
    /// The unit inward normal `n_i`.
    pub fn normal(&self) -> &Vec3 {
        &self.normal
    }
    /// The unit tangent `o_i`.
    pub fn o(&self) -> &Vec3 {
        &self.o
    }
    /// The unit tangent `t_i = n_i x o_i`.
    pub fn t(&self) -> &Vec3 {
        &self.t
    }
    /// The contact model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Eq. (3): the contact grasp matrix `G_i` (6 x 4), `w_i = G_i f_i`,
    /// `G_i = [n o t 0; r x n, r x o, r x t, n]`.
    ///
    /// All four columns are returned whatever the model; a model uses its first
    /// [`Model::dim`] columns (the others multiply components that are zero).
    pub fn grasp_matrix(&self) -> Matrix6x4<f64> {
        let r = &self.position;
        let mut g = Matrix6x4::zeros();
        for (c, d) in [&self.normal, &self.o, &self.t].into_iter().enumerate() {
            g.fixed_view_mut::<3, 1>(0, c).copy_from(d);
            g.fixed_view_mut::<3, 1>(3, c).copy_from(&r.cross(d));
        }
        g.fixed_view_mut::<3, 1>(3, 3).copy_from(&self.normal);
        g
    }

    /// `G_i^T u`: the wrench `u` (dual units, 1/N and 1/(N mm)) seen in the contact's frame,
    /// `[n . u_f + (r x n) . u_m, o . u_f + (r x o) . u_m, t . u_f + (r x t) . u_m, n . u_m]`.
    pub fn dual(&self, u: &[f64; 6]) -> [f64; 4] {
        let uf = Vec3::new(u[0], u[1], u[2]);
        let um = Vec3::new(u[3], u[4], u[5]);
        // (r x d) . u_m = d . (u_m x r)
        let arm = um.cross(&self.position);
        let g = |d: &Vec3| d.dot(&uf) + d.dot(&arm);
        [
            g(&self.normal),
            g(&self.o),
            g(&self.t),
            self.normal.dot(&um),
        ]
    }

    /// `w_i = G_i f_i` without forming `G_i`: the wrench `[force; moment]` this contact applies
    /// with force `f` (N, N mm).
    pub fn wrench(&self, f: &ContactForce) -> [f64; 6] {
        let force = self.normal * f[0] + self.o * f[1] + self.t * f[2];
        let moment = self.position.cross(&force) + self.normal * f[3];
        [
            force[0], force[1], force[2], moment[0], moment[1], moment[2],
        ]
    }
}

/// The characteristic length of a grasp (mm): the root mean square distance of its contacts from
/// the origin of the object frame, or 1 if they all sit there (or there are none).
///
/// It weighs moments (N mm) against forces (N) wherever the two are compared: in [`crate::verify`]
/// and in the solvers' row scaling. It comes from the geometry, not from the moments, because
/// contacts whose normals all pass through the origin have moments that are pure round-off; and
/// it scales with the unit of length, so both uses are the same in any unit.
pub fn characteristic_length(contacts: &[Contact]) -> f64 {
    let n = contacts.len().max(1) as f64;
    let ms = contacts
        .iter()
        .map(|c| c.position().norm_squared())
        .sum::<f64>()
        / n;
    if ms > 0.0 && ms.is_finite() {
        ms.sqrt()
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_chain_equals_finite_differences_through_the_loader() {
        // f(v) = a . n + b . o + c . t of the frame built from the raw normal v (tangent held):
        // its derivatives in the free frame vectors are a, b, c.
        let (a, b, c) = (
            Vec3::new(0.3, -1.2, 0.7),
            Vec3::new(-0.4, 0.5, 2.0),
            Vec3::new(1.1, 0.2, -0.6),
        );
        let model = Model::point(0.5).expect("valid");
        for (v, tangent) in [
            (Vec3::new(0.2, -0.9, 0.4), Some(Vec3::new(1.0, 0.3, 0.0))),
            (Vec3::new(2.0, 1.0, -3.0), None),
        ] {
            let p = Vec3::new(5.0, -2.0, 1.0);
            let f = |v: Vec3| {
                let k = Contact::new(p, v, tangent, model).expect("valid");
                a.dot(k.normal()) + b.dot(k.o()) + c.dot(k.t())
            };
            let g = Contact::new(p, v, tangent, model)
                .expect("valid")
                .normal_chain(&a, &b, &c);
            for i in 0..3 {
                let h = 1e-6;
                let (mut up, mut down) = (v, v);
                up[i] += h;
                down[i] -= h;
                let fd = (f(up) - f(down)) / (2.0 * h);
                assert!(
                    (g[i] - fd).abs() <= 1e-7 * (1.0 + fd.abs()),
                    "{i}: {} against {fd}",
                    g[i]
                );
            }
        }
    }

    #[test]
    fn the_support_edge_attains_the_load_and_lies_on_the_cone() {
        let g = [0.3, -1.2, 0.7, 2.5];
        for m in [
            Model::Frictionless,
            Model::Point { mu: 0.4 },
            Model::SoftLinear { mu: 0.4, mu_s: 0.9 },
            Model::SoftLinear { mu: 0.4, mu_s: 0.1 },
            Model::SoftElliptic { mu: 0.4, mu_s: 0.9 },
        ] {
            let s = m.support_edge(&g);
            let attained: f64 = s.iter().zip(&g).map(|(a, b)| a * b).sum();
            assert!((attained - m.polar_load(&g)).abs() < 1e-14, "{m:?}");
            // On the cone's boundary; the frictionless cone is the ray itself, so its edge has
            // the margin f_n = 1.
            let margin = m.cone_margin(&s);
            let expected = if matches!(m, Model::Frictionless) {
                1.0
            } else {
                0.0
            };
            assert!((margin - expected).abs() < 1e-14, "{m:?}: {margin}");
        }
    }

    #[test]
    fn frame_is_orthonormal_and_right_handed() {
        let c = Contact::new(
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(0.0, 3.0, 4.0),
            Some(Vec3::new(1.0, 1.0, 0.0)),
            Model::Frictionless,
        )
        .expect("valid contact");
        assert!((c.normal().norm() - 1.0).abs() < 1e-15);
        assert!((c.o().norm() - 1.0).abs() < 1e-15);
        assert!(c.normal().dot(c.o()).abs() < 1e-15);
        assert!((c.normal().cross(c.o()) - c.t()).norm() < 1e-15);
    }

    #[test]
    fn default_tangent_is_deterministic_and_orthogonal() {
        for n in [Vec3::x(), Vec3::y(), Vec3::z(), Vec3::new(1.0, 1.0, 1.0)] {
            let c = Contact::new(Vec3::zeros(), n, None, Model::Frictionless).expect("valid");
            let d = Contact::new(Vec3::zeros(), n, None, Model::Frictionless).expect("valid");
            assert_eq!(c, d);
            assert!(c.normal().dot(c.o()).abs() < 1e-15);
        }
    }

    #[test]
    fn invalid_vectors_are_typed_errors() {
        let m = Model::Frictionless;
        let z = Vec3::zeros();
        assert_eq!(
            Contact::new(z, z, None, m),
            Err(CoreError::ZeroVector { field: "normal" })
        );
        assert_eq!(
            Contact::new(z, Vec3::x(), Some(z), m),
            Err(CoreError::ZeroVector { field: "tangent" })
        );
        assert_eq!(
            Contact::new(z, Vec3::x(), Some(Vec3::x() * -3.0), m),
            Err(CoreError::ParallelTangent)
        );
        assert!(matches!(
            Contact::new(Vec3::new(f64::NAN, 0.0, 0.0), Vec3::x(), None, m),
            Err(CoreError::NonFinite {
                field: "position",
                ..
            })
        ));
        assert!(matches!(
            Contact::new(z, Vec3::new(f64::INFINITY, 0.0, 0.0), None, m),
            Err(CoreError::NonFinite {
                field: "normal",
                ..
            })
        ));
        // Huge but finite vectors normalize without overflow.
        let c = Contact::new(z, Vec3::new(1e300, 1e300, 0.0), None, m).expect("finite");
        assert!((c.normal().norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn invalid_friction_is_a_typed_error() {
        assert_eq!(
            Model::point(0.0),
            Err(CoreError::NonPositive {
                field: "mu",
                value: 0.0
            })
        );
        assert!(matches!(
            Model::soft_linear(0.2, -1.0),
            Err(CoreError::NonPositive { field: "mu_s", .. })
        ));
        assert!(matches!(
            Model::soft_elliptic(f64::NAN, 1.0),
            Err(CoreError::NonFinite { field: "mu", .. })
        ));
        let bad = Model::SoftLinear { mu: 0.2, mu_s: 0.0 };
        assert!(Contact::new(Vec3::zeros(), Vec3::x(), None, bad).is_err());
    }

    #[test]
    fn margins_of_each_model() {
        let lin = Model::soft_linear(0.5, 2.0).expect("valid");
        assert!((lin.cone_margin(&[1.0, 0.3, 0.4, 0.0]) - 0.0).abs() < 1e-15);
        assert!((lin.cone_margin(&[1.0, 0.0, 0.0, 1.0]) - 0.5).abs() < 1e-15);
        let ell = Model::soft_elliptic(0.5, 2.0).expect("valid");
        assert!((ell.cone_margin(&[1.0, 0.0, 0.0, 2.0])).abs() < 1e-15);
        let pt = Model::point(0.5).expect("valid");
        assert!(pt.cone_margin(&[1.0, 0.0, 0.0, 0.1]) < 0.0);
        assert_eq!(Model::Frictionless.cone_margin(&[2.0, 0.0, 0.0, 0.0]), 2.0);
        assert!(Model::Frictionless.cone_margin(&[2.0, 1e-3, 0.0, 0.0]) < 0.0);
    }

    #[test]
    fn wrench_equals_grasp_matrix_product() {
        let c = Contact::new(
            Vec3::new(16.0, -3.0, 105.0),
            Vec3::new(-1.0, 0.2, 0.0),
            Some(Vec3::z()),
            Model::soft_linear(0.2, 0.4).expect("valid"),
        )
        .expect("valid");
        let f = [2.0, 0.1, -0.3, 0.05];
        let direct = c.wrench(&f);
        let via_g = c.grasp_matrix() * nalgebra::Vector4::from(f);
        for i in 0..6 {
            assert!((direct[i] - via_g[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn dual_is_the_transposed_grasp_matrix_and_the_load_bounds_every_cone_force() {
        let model = Model::soft_linear(0.3, 2.0).expect("valid");
        let c = Contact::new(
            Vec3::new(16.0, -3.0, 105.0),
            Vec3::new(-1.0, 0.2, 0.0),
            Some(Vec3::z()),
            model,
        )
        .expect("valid");
        let u = [0.3, -0.1, 0.7, 0.01, -0.02, 0.005];
        let g = c.dual(&u);
        let gt = c.grasp_matrix().transpose() * nalgebra::Vector6::from(u);
        for k in 0..4 {
            assert!((g[k] - gt[k]).abs() < 1e-12);
        }
        // Support property: f . g <= f_n load(g) for f on the boundary of each exact cone, with
        // equality somewhere (the load is the least such bound).
        for model in [
            Model::Frictionless,
            Model::point(0.4).expect("valid"),
            model,
            Model::soft_elliptic(0.3, 2.0).expect("valid"),
        ] {
            let load = model.polar_load(&g);
            let mut best = f64::NEG_INFINITY;
            for i in 0..720 {
                let a = i as f64 * std::f64::consts::TAU / 720.0;
                for j in 0..=200 {
                    let b = j as f64 / 100.0 - 1.0;
                    let (mu, mu_s) = (model.mu().unwrap_or(0.0), model.mu_s().unwrap_or(0.0));
                    let f = match model {
                        Model::SoftLinear { .. } => {
                            let w = 1.0 - b.abs();
                            [1.0, w * mu * a.cos(), w * mu * a.sin(), b * mu_s]
                        }
                        Model::SoftElliptic { .. } => {
                            let w = (1.0 - b * b).sqrt();
                            [1.0, w * mu * a.cos(), w * mu * a.sin(), b * mu_s]
                        }
                        _ => [1.0, mu * a.cos(), mu * a.sin(), 0.0],
                    };
                    assert!(model.cone_margin(&f) > -1e-12);
                    let fg: f64 = (0..4).map(|k| f[k] * g[k]).sum();
                    assert!(fg <= load + 1e-12, "{model:?}: {fg} > {load}");
                    best = best.max(fg);
                }
            }
            assert!(best >= load - 1e-4, "{model:?}: {best} < {load}");
        }
    }
}
