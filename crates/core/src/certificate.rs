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
}
