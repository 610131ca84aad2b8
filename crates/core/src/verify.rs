//! `verify()`: the single judge of a [`Distribution`].

use crate::{Contact, Distribution, Wrench};
use thiserror::Error;

/// The round-off [`verify`] allows in the sum of the contact wrenches, relative to their size:
/// forces that cancel to a wrench far smaller than themselves carry about 1e-16 of their size
/// per term, and a refined solve reaches about 1e-13 of it; this allows ten times that. At the
/// amplification limit (forces 1e8 times the wrench) it is 1e-4 of the wrench.
pub const EQUILIBRIUM_ROUNDOFF: f64 = 1e-12;

/// Relative tolerances of [`verify`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Equilibrium residual, relative to the wrench's size, with [`EQUILIBRIUM_ROUNDOFF`] of the
    /// contact wrenches' size allowed besides: the residual must be at most `equilibrium` times
    /// `|w_ext|` plus `EQUILIBRIUM_ROUNDOFF` times `sum_i |G_i f_i|`. Moments are divided by the
    /// grasp's [`crate::characteristic_length`] so that the check weighs them like forces and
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
    /// The equilibrium residual, relative to the wrench's size plus the round-off allowance
    /// (`EQUILIBRIUM_ROUNDOFF / tol.equilibrium` times the contact wrenches' size): at most
    /// `tol.equilibrium` for an answer that passes.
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
    let length = crate::characteristic_length(contacts);
    let norm3 = |a: f64, b: f64, c: f64| (a * a + b * b + c * c).sqrt();
    // A wrench's size: its force and its moment over the characteristic length.
    let size = |w: &[f64; 6]| norm3(w[0], w[1], w[2]) + norm3(w[3], w[4], w[5]) / length;
    let mut total = [0.0; 6];
    let mut forces_size = 0.0_f64;
    for (c, f) in contacts.iter().zip(&d.forces) {
        let w = c.wrench(f);
        for (t, x) in total.iter_mut().zip(&w) {
            *t += x;
        }
        forces_size += size(&w);
    }
    let r: [f64; 6] = std::array::from_fn(|i| total[i] + w_ext[i]);
    let res = norm3(r[0], r[1], r[2]).hypot(norm3(r[3], r[4], r[5]) / length);
    let allowance = if tol.equilibrium > 0.0 {
        EQUILIBRIUM_ROUNDOFF / tol.equilibrium
    } else {
        1.0
    };
    let rel = |r: f64, s: f64| if r == 0.0 { 0.0 } else { r / s };
    let residual = rel(res, size(&(*w_ext).into()) + allowance * forces_size);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Model;

    /// Two opposed frictionless fingers along x.
    fn opposed() -> Vec<Contact> {
        crate::testing::opposed(Model::Frictionless)
    }

    fn answer(f0: f64, f1: f64) -> Distribution {
        Distribution {
            s: f0 + f1,
            forces: vec![[f0, 0.0, 0.0, 0.0], [f1, 0.0, 0.0, 0.0]],
            counters: Default::default(),
            dual: None,
            degenerate: None,
        }
    }

    /// The residual is weighed against the wrench, the forces only for their round-off: a squeeze
    /// of 1e6 times the wrench that misses it by 1% is refused (the sum of the terms would have let
    /// it pass), one that misses it by round-off of the squeeze passes.
    #[test]
    fn equilibrium_is_weighed_against_the_wrench() {
        let c = opposed();
        // The wrench pushes along +x by 1 N: the finger at +10 (pushing along -x) takes 1 N more.
        let w = Wrench::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let tol = Tolerance::uniform(1e-6);
        let exact = answer(1e6 + 1.0, 1e6);
        assert!(verify(&c, &w, &exact, tol).is_ok());
        let off_by_a_percent = answer(1e6 + 1.01, 1e6);
        match verify(&c, &w, &off_by_a_percent, tol) {
            Err(VerifyError::Equilibrium { residual, .. }) => {
                assert!(residual > 1e-3, "{residual}")
            }
            other => panic!("{other:?}"),
        }
        // Round-off of the squeeze: 1e-13 of the terms, 2e-7 of the wrench.
        let rounded = answer(1e6 + 1.0 + 2e-7, 1e6);
        assert!(verify(&c, &w, &rounded, tol).is_ok());
        // Nothing to balance: only the round-off allowance.
        let zero = Wrench::zeros();
        assert!(verify(&c, &zero, &answer(5.0, 5.0), tol).is_ok());
        assert!(verify(&c, &zero, &answer(5.0 + 1e-9, 5.0), tol).is_err());
    }
}
