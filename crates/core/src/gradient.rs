//! How an optimum's `s` changes with the grasp: the envelope theorem on the optimum's forces and
//! dual point, in closed form (docs/equations.md, "Gradients").
//!
//! At an optimum, `s = sum_i f_n,i` with `sum_i G_i f_i + w_ext = 0` and `f_i` in its cone, and
//! `u` the maximizer of LP (24) (`-w_ext^T u`, every load at most 1). The Lagrangian `sum_i f_n,i
//! - u^T (sum_i G_i f_i + w_ext)` is stationary in the forces, so a parameter `theta` of the
//! grasp moves `s` by `-u^T (sum_i dG_i/dtheta f_i + dw_ext/dtheta)`, the forces and `u` held.
//! Where the optimum is unique and strictly complementary this is the derivative; elsewhere it
//! is one subgradient ([`degenerate_linearized`], [`degenerate_exact`]).

use crate::{Contact, ContactForce, Grasp, Model, Vec3, Wrench};

/// A load within this of 1, or a force within this of zero (relative to the largest, or to `s`),
/// makes an optimum degenerate: the tolerance of `sfc solve --gradient`'s `"subgradient"` flag
/// and of [`crate::Distribution::degenerate`].
pub const TIGHT: f64 = 1e-7;

/// The derivative of `s` with respect to each field of a scenario file, as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Gradient {
    /// `ds / dw_ext = -u`.
    pub wrench: [f64; 6],
    /// Each contact's fields, in the file's order.
    pub contacts: Vec<ContactGradient>,
}

/// The derivative of `s` with respect to one contact's fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGradient {
    /// `ds / dr_i = u_m x F_i`, `F_i` the contact's force in the object frame.
    pub position: [f64; 3],
    /// `ds / dv_i` for the normal `v_i` as given ([`Contact::normal_chain`]): orthogonal to it.
    pub normal: [f64; 3],
    /// `ds / dmu_i = -(f_o g_o + f_t g_t) / mu_i` (`g = G_i^T u`); `None` where the model has no
    /// `mu`.
    pub mu: Option<f64>,
    /// `ds / dmu_s,i = -f_s g_s / mu_s,i`; `None` where the model has no `mu_s`.
    pub mu_s: Option<f64>,
}

/// The gradient of the optimum whose forces are `forces` (each contact's `[f_n, f_o, f_t, f_s]`)
/// and whose dual point is `u` (N^-1, (N mm)^-1). The same closed forms hold for the linearized
/// and the exact cones: both scale their tangential edges with `mu` and their spin edges with
/// `mu_s` (eq. 9, 10), so `f_o / mu`, `f_t / mu` and `f_s / mu_s` stay fixed as they change.
pub fn gradient(contacts: &[Contact], forces: &[ContactForce], u: &Wrench) -> Gradient {
    let uf = Vec3::new(u[0], u[1], u[2]);
    let um = Vec3::new(u[3], u[4], u[5]);
    let per_contact = contacts.iter().zip(forces).map(|(c, f)| {
        let [f_n, f_o, f_t, f_s] = *f;
        let world = c.normal() * f_n + c.o() * f_o + c.t() * f_t;
        // d(u^T G f)/dd for a frame vector d carrying the force component x: x (u_f + u_m x r),
        // and the spin's f_s u_m on the normal.
        let v = uf + um.cross(c.position());
        let a_n = -(v * f_n + um * f_s);
        let (a_o, a_t) = (-(v * f_o), -(v * f_t));
        // `g = G_i^T u` ([`Contact::dual`]): each frame vector's load is `d . v`.
        let d = [
            c.normal().dot(&v),
            c.o().dot(&v),
            c.t().dot(&v),
            c.normal().dot(&um),
        ];
        let (mu, mu_s) = match *c.model() {
            Model::Frictionless => (None, None),
            Model::Point { mu } => (Some(mu), None),
            Model::SoftLinear { mu, mu_s } | Model::SoftElliptic { mu, mu_s } => {
                (Some(mu), Some(mu_s))
            }
        };
        ContactGradient {
            position: um.cross(&world).into(),
            normal: c.normal_chain(&a_n, &a_o, &a_t).into(),
            mu: mu.map(|mu| -(f_o * d[1] + f_t * d[2]) / mu),
            mu_s: mu_s.map(|mu_s| -(f_s * d[3]) / mu_s),
        }
    });
    Gradient {
        wrench: std::array::from_fn(|i| -u[i]),
        contacts: per_contact.collect(),
    }
}

/// The derivative of a grasp's Q1 (Ferrari and Canny's, moments over `length`) with respect to
/// each contact's fields, from the least-`s` optimum at its worst unit wrench `worst` (forces
/// `forces`, dual point `u`, `s(worst) = 1 / q1`). `Q1 = 1 / max_{|(f, m / L)| = 1} s(w)`, so by
/// the envelope theorem `dQ1 = -Q1^2 ds(worst)`, the worst wrench held ([`gradient`]). Where `L`
/// is the grasp's characteristic length (`length_follows` true: `L^2` the mean of `|r_i|^2`), it
/// moves with the positions as well: the worst wrench is `(z_f, L z_m)` for a fixed unit `z`,
/// so `ds/dL = -u_m . worst_m / L`, and `dL/dr_i = r_i / (m L)`. The `wrench` entry is zero (Q1
/// depends on no wrench).
pub fn q1_gradient(
    contacts: &[Contact],
    forces: &[ContactForce],
    u: &Wrench,
    worst: &Wrench,
    q1: f64,
    length: f64,
    length_follows: bool,
) -> Gradient {
    let of_s = gradient(contacts, forces, u);
    let k = -q1 * q1;
    let m = contacts.len().max(1) as f64;
    // dQ1/dL = -Q1^2 ds/dL, spread over the positions by dL/dr_i.
    let moment = (3..6).map(|i| u[i] * worst[i]).sum::<f64>();
    let per_l = if length_follows {
        k * (-moment / length) / (m * length)
    } else {
        0.0
    };
    let contacts = contacts
        .iter()
        .zip(of_s.contacts)
        .map(|(c, g)| ContactGradient {
            position: std::array::from_fn(|i| k * g.position[i] + per_l * c.position()[i]),
            normal: g.normal.map(|x| k * x),
            mu: g.mu.map(|x| k * x),
            mu_s: g.mu_s.map(|x| k * x),
        })
        .collect();
    Gradient {
        wrench: [0.0; 6],
        contacts,
    }
}

/// Whether the optimum of LP (24) at `u` on the linearized `grasp` is degenerate, so that the
/// gradient is only a subgradient: it is unique and strictly complementary exactly when six
/// primitive wrenches are tight at `u` (`w_j^T u >= 1 - tight`), they are independent, and the
/// forces they carry, `W_T lambda = -w_ext`, are all positive (above `tight` of the largest).
pub fn degenerate_linearized(grasp: &Grasp, w_ext: &Wrench, u: &Wrench, tight: f64) -> bool {
    let uv: [f64; 6] = std::array::from_fn(|i| u[i]);
    let mut cols = [[0.0; 6]; 6];
    let mut found = 0;
    for w in grasp.columns() {
        if (0..6).map(|i| w[i] * uv[i]).sum::<f64>() >= 1.0 - tight {
            if found == 6 {
                return true;
            }
            cols[found] = *w;
            found += 1;
        }
    }
    if found != 6 {
        return true;
    }
    let l = crate::characteristic_length(grasp.contacts());
    let d = |i: usize| if i < 3 { 1.0 } else { 1.0 / l };
    let m = nalgebra::Matrix6::from_fn(|i, j| cols[j][i] * d(i));
    let lu = m.lu();
    let diag = lu.u().diagonal().map(f64::abs);
    let big = m.amax();
    if diag.min().is_nan() || diag.min() <= 1e-10 * big {
        return true;
    }
    let rhs = nalgebra::Vector6::from_fn(|i, _| -w_ext[i] * d(i));
    match lu.solve(&rhs) {
        Some(lambda) => {
            let top = lambda.amax();
            top.is_nan() || top <= 0.0 || lambda.iter().any(|&x| x.is_nan() || x <= tight * top)
        }
        None => true,
    }
}

/// Whether the optimum at `u` with `forces` in the exact cones is degenerate, so that the
/// gradient is only a subgradient: some contact is tight at `u` (load at least `1 - tight`) but
/// carries no force (below `tight` of `s`), which breaks strict complementarity; or the tight
/// contacts do not pin the optimum: their constraint directions (one per sliding contact, its
/// force's direction `G_i f_i / f_n`; every column of `G_i` the model uses for one that sticks,
/// strictly inside its cone) are dependent, so the forces are not unique, or they span fewer
/// than six directions and no sliding contact's curved section makes up the rest, so `u` is
/// not unique.
pub fn degenerate_exact(
    contacts: &[Contact],
    forces: &[ContactForce],
    u: &Wrench,
    tight: f64,
) -> bool {
    let uv: [f64; 6] = std::array::from_fn(|i| u[i]);
    let s: f64 = forces.iter().map(|f| f[0]).sum();
    let mut dirs: Vec<[f64; 6]> = Vec::new();
    let mut curved = 0usize;
    let l = crate::characteristic_length(contacts);
    let scaled = |w: nalgebra::Vector6<f64>| -> [f64; 6] {
        std::array::from_fn(|i| if i < 3 { w[i] } else { w[i] / l })
    };
    for (c, f) in contacts.iter().zip(forces) {
        let load = c.model().polar_load(&c.dual(&uv));
        let carries = f[0] > tight * s;
        if load >= 1.0 - tight && !carries {
            return true;
        }
        if !carries {
            continue;
        }
        let g = c.grasp_matrix();
        let dim = c.model().dim();
        if c.model().cone_margin(f) > tight * f[0] && dim > 1 {
            for k in 0..dim {
                dirs.push(scaled(g.column(k).into_owned()));
            }
        } else {
            let fv = nalgebra::Vector4::new(f[0], f[1], f[2], f[3]) / f[0];
            dirs.push(scaled(g * fv));
            curved += match c.model() {
                Model::Point { .. } => 1,
                Model::SoftElliptic { .. } => 2,
                // The friction circle is curved, the spin's half-planes are not.
                Model::SoftLinear { mu_s, .. } if f[3].abs() < (1.0 - tight) * mu_s * f[0] => 1,
                _ => 0,
            };
        }
    }
    let q = dirs.len();
    // More directions than six are dependent: the forces are not unique.
    if q > 6 {
        return true;
    }
    !independent(&dirs) || q + curved < 6
}

/// Whether the columns `dirs` (at most six) are independent: the pivoted Cholesky factorization
/// of their Gram matrix meets no pivot below `1e-20` of the largest diagonal (singular values
/// below `1e-10` of the largest).
fn independent(dirs: &[[f64; 6]]) -> bool {
    let q = dirs.len();
    let mut a = [[0.0; 6]; 6];
    for i in 0..q {
        for j in 0..q {
            a[i][j] = (0..6).map(|k| dirs[i][k] * dirs[j][k]).sum();
        }
    }
    let scale = (0..q).map(|i| a[i][i]).fold(0.0_f64, f64::max);
    let mut order: [usize; 6] = std::array::from_fn(|i| i);
    for k in 0..q {
        let p = (k..q)
            .max_by(|&x, &y| a[order[x]][order[x]].total_cmp(&a[order[y]][order[y]]))
            .unwrap_or(k);
        order.swap(k, p);
        let pk = order[k];
        let pivot = a[pk][pk];
        if pivot.is_nan() || pivot <= 1e-20 * scale {
            return false;
        }
        for x in k + 1..q {
            let i = order[x];
            let f = a[i][pk] / pivot;
            for y in k + 1..q {
                let j = order[y];
                a[i][j] -= f * a[pk][j];
            }
        }
    }
    true
}
