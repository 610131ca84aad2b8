//! `verify()`: the single judge of a [`Distribution`].

use crate::{Contact, Distribution, Wrench};
use thiserror::Error;

/// Relative tolerances of [`verify`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Equilibrium residual, relative to the magnitudes that enter the sum; moments are divided by
    /// the grasp's [`crate::characteristic_length`] so that the check weighs them like forces and
    /// does not depend on the unit of length.
    pub equilibrium: f64,
    /// Cone margin, relative to the contact force's size in normal-force units, floored by `s`.
    pub cone: f64,
    /// `|s - sum f_n|` relative to `s`.
    pub sum: f64,
}

impl Tolerance {
    /// The same relative tolerance for all three checks.
    pub const fn uniform(tol: f64) -> Self {
        Tolerance {
            equilibrium: tol,
            cone: tol,
            sum: tol,
        }
    }
}

impl Default for Tolerance {
    /// `1e-9` everywhere: what a simplex method's answer meets.
    fn default() -> Self {
        Tolerance::uniform(1e-9)
    }
}

/// What [`verify`] measured on an answer that passed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Report {
    /// The equilibrium residual, relative.
    pub equilibrium: f64,
    /// The least cone margin over the contacts, relative (negative: slightly outside, within tolerance).
    pub cone_margin: f64,
    /// `|s - sum f_n| / s`.
    pub sum: f64,
}

/// Why an answer failed [`verify`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VerifyError {
    /// The distribution has a different number of forces than the grasp has contacts.
    #[error("{got} forces for {expected} contacts")]
    ContactCount {
        /// Contacts of the grasp.
        expected: usize,
        /// Forces in the distribution.
        got: usize,
    },
    /// A number in the distribution is NaN or infinite.
    #[error("the distribution holds a non-finite number")]
    NonFinite,
    /// The forces do not balance the wrench.
    #[error("equilibrium residual {residual:e} (relative) exceeds {tol:e}")]
    Equilibrium {
        /// Relative residual.
        residual: f64,
        /// The tolerance.
        tol: f64,
    },
    /// A contact force leaves its exact cone.
    #[error(
        "contact {contact}: force {force:?} leaves its exact cone (relative margin {margin:e})"
    )]
    Cone {
        /// The contact's index.
        contact: usize,
        /// Its force.
        force: [f64; 4],
        /// The relative margin.
        margin: f64,
    },
    /// `s` is not the sum of the normal forces.
    #[error("s = {s} but the normal forces sum to {sum}")]
    Sum {
        /// The distribution's `s`.
        s: f64,
        /// `sum_i f_in`.
        sum: f64,
    },
}

/// Judges a distribution for the external wrench `w_ext` on a grasp of `contacts`:
/// equilibrium `sum_i G_i f_i = -w_ext` (eq. 2-4), every `f_i` in its **exact** cone (eq. 5, 6),
/// and `s = sum_i f_in` (eq. 12, 17), each within the relative tolerance `tol`.
pub fn verify(
    contacts: &[Contact],
    w_ext: &Wrench,
    d: &Distribution,
    tol: Tolerance,
) -> Result<Report, VerifyError> {
    if d.forces.len() != contacts.len() {
        return Err(VerifyError::ContactCount {
            expected: contacts.len(),
            got: d.forces.len(),
        });
    }
    if !d.s.is_finite() || d.forces.iter().flatten().any(|x| !x.is_finite()) {
        return Err(VerifyError::NonFinite);
    }
    let mut total = [0.0; 6];
    let (mut scale_f, mut scale_m) = (0.0_f64, 0.0_f64);
    for (c, f) in contacts.iter().zip(&d.forces) {
        let w = c.wrench(f);
        for (t, x) in total.iter_mut().zip(&w) {
            *t += x;
        }
        scale_f += (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        scale_m += (w[3] * w[3] + w[4] * w[4] + w[5] * w[5]).sqrt();
    }
    let norm3 = |a: f64, b: f64, c: f64| (a * a + b * b + c * c).sqrt();
    scale_f += norm3(w_ext[0], w_ext[1], w_ext[2]);
    scale_m += norm3(w_ext[3], w_ext[4], w_ext[5]);
    let res_f = norm3(
        total[0] + w_ext[0],
        total[1] + w_ext[1],
        total[2] + w_ext[2],
    );
    let res_m = norm3(
        total[3] + w_ext[3],
        total[4] + w_ext[4],
        total[5] + w_ext[5],
    );
    let rel = |r: f64, s: f64| if r == 0.0 { 0.0 } else { r / s };
    let length = crate::characteristic_length(contacts);
    let residual = rel(res_f.hypot(res_m / length), scale_f + scale_m / length);
    if residual > tol.equilibrium {
        return Err(VerifyError::Equilibrium {
            residual,
            tol: tol.equilibrium,
        });
    }
    let sum: f64 = d.forces.iter().map(|f| f[0]).sum();
    let sum_err = rel((d.s - sum).abs(), d.s.abs().max(sum.abs()));
    if sum_err > tol.sum {
        return Err(VerifyError::Sum { s: d.s, sum });
    }
    let floor = d.s.abs();
    let mut least = f64::INFINITY;
    for (i, (c, f)) in contacts.iter().zip(&d.forces).enumerate() {
        let model = c.model();
        let scale = model.force_scale(f).max(floor);
        let margin = rel(model.cone_margin(f), scale);
        if !model.contains(f, tol.cone, floor) {
            return Err(VerifyError::Cone {
                contact: i,
                force: *f,
                margin,
            });
        }
        least = least.min(margin);
    }
    Ok(Report {
        equilibrium: residual,
        cone_margin: least,
        sum: sum_err,
    })
}
