//! The independent check of "cannot be balanced": what [`crate::verify`] is for forces, this is
//! for an infeasibility certificate.
//!
//! A method that says a wrench cannot be balanced hands over a point `u` of the polar set of the
//! cones it used (eq. 22 for the linearized cones, `w_ij^T u <= 1`; for the exact cones every
//! contact's load `g_n + h(g) <= 1`, [`crate::Model::polar_load`]) whose objective `-w_ext^T u`
//! reaches [`MAX_AMPLIFICATION`] times the wrench's size. By weak duality (LP (24) and its dual,
//! the least-`s` distribution) every balancing distribution then has `s >= -w_ext^T u`: none
//! needs less than `MAX_AMPLIFICATION` times the wrench in normal force, which is the project's
//! meaning of "infeasible" (a Farkas ray of the polar set, scaled out, is such a point).

use crate::{Contact, Grasp, MAX_AMPLIFICATION, Wrench, characteristic_length};
use thiserror::Error;

/// Why a certificate was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CertificateError {
    /// The certificate has a NaN or infinite component.
    #[error("the certificate has a non-finite component")]
    NonFinite,
    /// `u` leaves the polar set at a contact (exact cones) or a primitive wrench (linearized).
    #[error("{what} {index}: load {load} above 1")]
    Outside {
        /// `contact` or `primitive wrench`.
        what: &'static str,
        /// Its index.
        index: usize,
        /// Its load.
        load: f64,
    },
    /// `-w_ext^T u` is below the amplification limit.
    #[error("objective {objective:e} below the limit {limit:e}")]
    Short {
        /// `-w_ext^T u`.
        objective: f64,
        /// `MAX_AMPLIFICATION` times the wrench's size.
        limit: f64,
    },
}

/// A load may exceed 1 by this (relative round-off of `g = G^T u`).
const LOAD_TOL: f64 = 1e-12;

/// The size of a wrench in normal-force units: `|(f, m / L)|`, `L` the grasp's
/// [`characteristic_length`] (moments weighed against forces as in [`crate::verify`]).
pub fn wrench_size(contacts: &[Contact], w: &Wrench) -> f64 {
    let l = characteristic_length(contacts);
    (0..6)
        .map(|i| (w[i] / if i < 3 { 1.0 } else { l }).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn objective(contacts: &[Contact], w: &Wrench, u: &Wrench) -> Result<(), CertificateError> {
    let objective = -w.dot(u);
    let limit = MAX_AMPLIFICATION * wrench_size(contacts, w);
    if objective >= limit * (1.0 - 1e-9) {
        Ok(())
    } else {
        Err(CertificateError::Short { objective, limit })
    }
}

/// A lower bound on the least `s` that balances `w_ext` in the **exact** cones of `contacts`,
/// proved by the point `u` (N^-1, (N mm)^-1): by weak duality (LP (24) with the exact cones),
/// every balancing distribution has `s >= -w_ext^T u / max(1, max_i load_i(u))`, `u` scaled back
/// into the polar set by its largest load ([`crate::Model::polar_load`]). The bound is rounded
/// against itself: the objective's round-off is subtracted and every load's added
/// ([`load_with_roundoff`]), so that no rounding of the sums makes it exceed the exact value.
/// `None` if `u` is not finite or proves nothing positive.
pub fn exact_lower_bound(contacts: &[Contact], w_ext: &Wrench, u: &Wrench) -> Option<f64> {
    if u.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let terms: f64 = (0..6).map(|i| (w_ext[i] * u[i]).abs()).sum();
    let objective = -w_ext.dot(u) - 4.0 * f64::EPSILON * terms;
    let mut worst = 1.0_f64;
    for c in contacts {
        let (load, err) = load_with_roundoff(c, u);
        if !(load + err).is_finite() {
            return None;
        }
        worst = worst.max(load + err);
    }
    let bound = objective / worst;
    (bound.is_finite() && bound > 0.0).then_some(bound)
}

/// A contact's exact load `g_n + h(g)` at `u` (`g = G_i^T u`, [`Contact::dual`]) and a bound on
/// its round-off. Each entry of `g` is two three-term dot products and their sum, the arm
/// `u_m x r` rounded too: at most six roundings of half an ulp, so within `3 eps` of the sum of
/// the terms' sizes, bounded here by `4 eps`; `h` is sublinear and even, so an error `e` in `g`
/// moves the load by at most `e_n + h(|e|)`, which is [`crate::Model::polar_load`] of the
/// entries' bounds; `h`'s own evaluation (a hypot and a product or two) adds `4 eps` of its
/// value. The objective's six products and five sums are within `3 eps` of their sizes, bounded
/// by `4 eps` in [`exact_lower_bound`].
pub fn load_with_roundoff(c: &Contact, u: &Wrench) -> (f64, f64) {
    let uv: [f64; 6] = std::array::from_fn(|i| u[i]);
    let g = c.dual(&uv);
    let load = c.model().polar_load(&g);
    let um = (u[3] * u[3] + u[4] * u[4] + u[5] * u[5]).sqrt();
    let arm = um * c.position().norm();
    let abs_dot =
        |d: &crate::Vec3, off: usize| (0..3).map(|k| (d[k] * u[off + k]).abs()).sum::<f64>();
    let e = |d: &crate::Vec3| 4.0 * f64::EPSILON * (abs_dot(d, 0) + arm);
    let entries = [
        e(c.normal()),
        e(c.o()),
        e(c.t()),
        4.0 * f64::EPSILON * abs_dot(c.normal(), 3),
    ];
    let err = c.model().polar_load(&entries) + 4.0 * f64::EPSILON * (load - g[0]).abs();
    (load, err)
}

/// Checks that `u` certifies that `w_ext` cannot be balanced in the **exact** cones (eq. 5, 6).
pub fn certifies_infeasible(
    contacts: &[Contact],
    w_ext: &Wrench,
    u: &Wrench,
) -> Result<(), CertificateError> {
    if u.iter().any(|x| !x.is_finite()) {
        return Err(CertificateError::NonFinite);
    }
    let uv: [f64; 6] = std::array::from_fn(|i| u[i]);
    for (index, c) in contacts.iter().enumerate() {
        let load = c.model().polar_load(&c.dual(&uv));
        if load.is_nan() || load > 1.0 + LOAD_TOL {
            return Err(CertificateError::Outside {
                what: "contact",
                index,
                load,
            });
        }
    }
    objective(contacts, w_ext, u)
}

/// Checks that `u` certifies that `w_ext` cannot be balanced in the **linearized** cones of
/// `grasp`: every primitive wrench (eq. 14) has `w_ij^T u <= 1` (eq. 22).
pub fn certifies_infeasible_linearized(
    grasp: &Grasp,
    w_ext: &Wrench,
    u: &Wrench,
) -> Result<(), CertificateError> {
    if u.iter().any(|x| !x.is_finite()) {
        return Err(CertificateError::NonFinite);
    }
    for (index, col) in grasp.columns().iter().enumerate() {
        let load: f64 = (0..6).map(|i| col[i] * u[i]).sum();
        if load.is_nan() || load > 1.0 + LOAD_TOL {
            return Err(CertificateError::Outside {
                what: "primitive wrench",
                index,
                load,
            });
        }
    }
    objective(grasp.contacts(), w_ext, u)
}

/// `u` scaled so that it may certify: as far out as the limit asks (twice the limit, a margin
/// for the objective's round-off) but no farther than the polar set allows. `loads` are the
/// pairs `(load, magnitude)` of every constraint at `u`, the magnitude the size of the terms the
/// load sums (its round-off is about `EPSILON` times that): a load of round-off size is a ray's
/// zero, not a bound, and a scaled load stays at most 1 with its round-off. `None` if the
/// objective is not positive.
fn scaled_out(
    u: &Wrench,
    loads: impl Iterator<Item = (f64, f64)>,
    objective: f64,
    limit: f64,
) -> Option<Wrench> {
    if !(objective > 0.0 && objective.is_finite()) {
        return None;
    }
    let mut t = 2.0 * limit / objective;
    for (load, magnitude) in loads {
        let bound = load + 8.0 * f64::EPSILON * magnitude;
        if !bound.is_finite() {
            return None;
        }
        if bound > 0.0 {
            t = t.min(1.0 / bound);
        }
    }
    Some(u * t)
}

/// A certificate that `w_ext` cannot be balanced in the **linearized** cones of `grasp`, from a
/// method's evidence, accepted only if [`certifies_infeasible_linearized`] accepts it. Tried in
/// order: each of `hints` (a method's own point of `u`-space: its optimal vertex of LP (24),
/// where the optimum exceeds the amplification limit, or its Farkas ray), scaled onto the polar
/// set (22); then the ray that nonnegative least squares finds, `r = D (c - W lambda)` at the
/// least distance of `c = -w_ext` from the cone of the primitive wrenches (moment rows scaled by
/// the characteristic length `D`): optimality of `lambda` gives `w_ij^T r <= 0` for every column
/// and `-w_ext^T r = |c - W lambda|^2 > 0` (in the scaled rows); last that ray recomputed to
/// keep its digits and pushed into the polar set off NNLS's support (see `pushed_ray`), for
/// wrenches just outside the cone whose rays are short beside the columns' round-off. `None` if
/// none certifies: the method must then not say "cannot be balanced".
pub fn linearized_certificate(grasp: &Grasp, w_ext: &Wrench, hints: &[Wrench]) -> Option<Wrench> {
    let contacts = grasp.contacts();
    let limit = MAX_AMPLIFICATION * wrench_size(contacts, w_ext);
    let accept = |u: &Wrench| {
        let loads = grasp.columns().iter().map(|col| {
            (0..6).fold((0.0, 0.0), |(l, m), i| {
                (l + col[i] * u[i], m + (col[i] * u[i]).abs())
            })
        });
        let u = scaled_out(u, loads, -w_ext.dot(u), limit)?;
        certifies_infeasible_linearized(grasp, w_ext, &u)
            .is_ok()
            .then_some(u)
    };
    if let Some(u) = hints.iter().find_map(accept) {
        return Some(u);
    }
    let l = characteristic_length(contacts);
    let d = |i: usize| if i < 3 { 1.0 } else { 1.0 / l };
    let cols: Vec<Vec<f64>> = grasp
        .columns()
        .iter()
        .map(|col| (0..6).map(|i| col[i] * d(i)).collect())
        .collect();
    let c: Vec<f64> = (0..6).map(|i| -w_ext[i] * d(i)).collect();
    let sol = crate::nnls(&cols, &c);
    let r = Wrench::from_fn(|i, _| {
        let wl: f64 = cols.iter().zip(&sol.x).map(|(col, x)| col[i] * x).sum();
        (c[i] - wl) * d(i)
    });
    accept(&r).or_else(|| {
        let support: Vec<usize> = (0..cols.len()).filter(|&j| sol.x[j] > 0.0).collect();
        let u = pushed_ray(&cols, &c, &support, limit)?;
        accept(&Wrench::from_fn(|i, _| u[i] * d(i)))
    })
}

/// The least-distance ray again, computed so that its loads on NNLS's support keep their
/// digits, and pushed into the polar set: `u = t r - mu z` in the scaled rows. `r` is the part
/// of `c` orthogonal to the support's columns `W_S`, from a Householder factorization
/// `W_S = Q R` (`r = c - Q Q^T c`, accurate to round-off of `|c|`, where `c - W_S lambda` loses
/// the digits of `|W_S| |lambda|`); `t` scales its objective `c^T r = |r|^2` to twice the
/// `limit`. Scaled that far, the round-off left in `w_j^T r` on the support (columns of
/// many decades, where `|w_j| |c|` dwarfs `|r|^2`) can still exceed 1, so `z`, the least-norm
/// point with `W_S^T z = 1`, is subtracted `mu` times, `mu` twice the largest such load: the
/// support's loads become negative, and the objective loses `mu c^T z = mu 1^T lambda_S`,
/// nothing beside the limit. `None` where the support's columns are dependent (no such `z`):
/// the plain ray has been tried already.
fn pushed_ray(cols: &[Vec<f64>], c: &[f64], support: &[usize], limit: f64) -> Option<Wrench> {
    let b = nalgebra::DVector::from_column_slice(c);
    if support.is_empty() || support.len() > 6 {
        return None;
    }
    let a = nalgebra::DMatrix::from_fn(6, support.len(), |i, k| cols[support[k]][i]);
    let qr = a.qr();
    let q = qr.q();
    let r = &b - &q * (q.transpose() * &b);
    let objective = b.dot(&r);
    if !(objective > 0.0 && objective.is_finite()) {
        return None;
    }
    let t = 2.0 * limit / objective;
    let ones = nalgebra::DVector::from_element(support.len(), 1.0);
    let y = qr.r().transpose().solve_lower_triangular(&ones)?;
    let z = &q * y;
    let worst = support
        .iter()
        .map(|&j| t * nalgebra::DVector::from_column_slice(&cols[j]).dot(&r))
        .fold(0.0_f64, f64::max);
    let mu = 2.0 * worst + 1.0;
    let u = &r * t - &z * mu;
    u.iter()
        .all(|x| x.is_finite())
        .then(|| Wrench::from_fn(|i, _| u[i]))
}

/// The linearization whose circumscribed cones give [`exact_certificate`] its last resort.
const OUTER_J: usize = 16;
/// See [`OUTER_J`].
const OUTER_K: usize = 4;

/// A certificate that `w_ext` cannot be balanced in the **exact** cones of `contacts`, from a
/// method's evidence (`hints`, as for [`linearized_certificate`]), scaled onto the exact polar
/// set (each contact's load [`crate::Model::polar_load`] at most 1) and accepted only if
/// [`certifies_infeasible`] accepts it. Failing the hints (a method's point of the polar set
/// can be too long for its loads' round-off), the ray of the circumscribed cones
/// (`J = 16, K = 4` scaled out, [`crate::Bound::Circumscribed`]) from [`linearized_certificate`]:
/// they hold the exact cones, so their polar set lies inside the exact one, and a wrench they
/// cannot balance the exact cones cannot either.
pub fn exact_certificate(contacts: &[Contact], w_ext: &Wrench, hints: &[Wrench]) -> Option<Wrench> {
    exact_from_hints(contacts, w_ext, hints).or_else(|| {
        let outer = crate::Linearization::new(OUTER_J, OUTER_K)
            .ok()?
            .circumscribed();
        let grasp = Grasp::new(contacts.to_vec(), outer).ok()?;
        // The hints were tried already; the circumscribed cones' own ray (nonnegative least
        // squares) is the new evidence.
        let u = linearized_certificate(&grasp, w_ext, &[])?;
        exact_from_hints(contacts, w_ext, &[u])
    })
}

/// [`exact_certificate`]'s hints, each scaled onto the exact polar set and checked.
fn exact_from_hints(contacts: &[Contact], w_ext: &Wrench, hints: &[Wrench]) -> Option<Wrench> {
    let limit = MAX_AMPLIFICATION * wrench_size(contacts, w_ext);
    hints.iter().find_map(|u| {
        let uv: [f64; 6] = std::array::from_fn(|i| u[i]);
        let (uf, um) = (
            (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt(),
            (u[3] * u[3] + u[4] * u[4] + u[5] * u[5]).sqrt(),
        );
        let loads = contacts.iter().map(|c| {
            // Each entry of g = G_i^T u sums terms up to |u_f| + |u_m| |p_i| in size.
            let size = uf + um * c.position().norm();
            let magnitude = size + c.model().polar_load(&[size; 4]).abs();
            (c.model().polar_load(&c.dual(&uv)), magnitude)
        });
        let u = scaled_out(u, loads, -w_ext.dot(u), limit)?;
        certifies_infeasible(contacts, w_ext, &u)
            .is_ok()
            .then_some(u)
    })
}

/// The dual point of an optimal distribution `lambda` (one entry per primitive wrench of
/// `grasp`): by complementary slackness the optimum `u` of LP (24) has `w_ij^T u = 1` on every
/// column that carries force, so `u` is the least-norm solution of those equations (in the rows
/// scaled by the characteristic length). For a method that gives no duals, as a hint for
/// [`linearized_certificate`] when the optimum exceeds the amplification limit.
pub fn support_dual(grasp: &Grasp, lambda: &[f64]) -> Option<Wrench> {
    let l = characteristic_length(grasp.contacts());
    let d = |i: usize| if i < 3 { 1.0 } else { 1.0 / l };
    let lmax = lambda.iter().copied().fold(0.0_f64, f64::max);
    let support: Vec<usize> = (0..lambda.len().min(grasp.columns().len()))
        .filter(|&j| lambda[j] > 1e-12 * lmax)
        .collect();
    if support.is_empty() {
        return None;
    }
    let cols = grasp.columns();
    let a = nalgebra::DMatrix::from_fn(support.len(), 6, |k, i| cols[support[k]][i] * d(i));
    let b = nalgebra::DVector::from_element(support.len(), 1.0);
    let x = a.svd(true, true).solve(&b, 1e-14).ok()?;
    Some(Wrench::from_fn(|i, _| x[i] * d(i)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Linearization, Model, Vec3};

    fn opposed() -> Vec<Contact> {
        let m = Model::point(0.5).expect("valid");
        [20.0, -20.0]
            .iter()
            .map(|&x| {
                Contact::new(Vec3::new(x, 0.0, 0.0), Vec3::new(-x, 0.0, 0.0), None, m)
                    .expect("valid")
            })
            .collect()
    }

    #[test]
    fn a_ray_of_the_polar_set_scaled_out_certifies_and_a_short_one_does_not() {
        // Two opposed hard fingers on the x axis cannot resist a moment about it: u along that
        // moment is seen by no contact (loads 0), so scaled out it certifies.
        let contacts = opposed();
        let w = Wrench::new(0.0, 0.0, 0.0, -2.0, 0.0, 0.0);
        let size = wrench_size(&contacts, &w);
        let u = Wrench::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0) * (MAX_AMPLIFICATION * size / 2.0);
        certifies_infeasible(&contacts, &w, &u).expect("certifies");
        let g =
            Grasp::new(contacts.clone(), Linearization::new(8, 1).expect("valid")).expect("valid");
        certifies_infeasible_linearized(&g, &w, &u).expect("certifies");
        assert!(matches!(
            certifies_infeasible(&contacts, &w, &(u * 0.5)),
            Err(CertificateError::Short { .. })
        ));
        // A balanceable wrench has no certificate: any u reaching the limit leaves the set.
        let push = Wrench::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
        let u = Wrench::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0) * (MAX_AMPLIFICATION * 2.0);
        assert!(matches!(
            certifies_infeasible(&contacts, &push, &u),
            Err(CertificateError::Outside { .. })
        ));
    }

    #[test]
    fn a_certificate_is_found_for_what_cannot_be_balanced_and_only_for_that() {
        let contacts = opposed();
        let g =
            Grasp::new(contacts.clone(), Linearization::new(8, 1).expect("valid")).expect("valid");
        // A moment about the fingers' axis: from the least-distance ray, no hint needed.
        let w = Wrench::new(0.0, 0.0, 0.0, -2.0, 0.0, 0.0);
        let u = linearized_certificate(&g, &w, &[]).expect("a ray");
        certifies_infeasible_linearized(&g, &w, &u).expect("accepted");
        assert!(exact_certificate(&contacts, &w, &[u]).is_some());
        // A push the fingers can resist has none, whatever the hint.
        let push = Wrench::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
        let hint = Wrench::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0);
        assert!(linearized_certificate(&g, &push, &[hint]).is_none());
        assert!(exact_certificate(&contacts, &push, &[hint]).is_none());
    }
}
