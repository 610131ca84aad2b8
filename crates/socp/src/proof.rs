//! The exact problem's proof lent to a linearized method.
//!
//! The linearized cones are inscribed in the exact ones (every edge lies on the exact cone,
//! eq. 9-10), so every primitive wrench `w_ij = G_i s_ij` (eq. 14) has `w_ij^T u <= g_n + h_i(g)`
//! at every `u`, `g = G_i^T u`, `h_i` the exact section's support function. A point of the exact
//! polar set (every contact's load `g_n + h_i(g) <= 1`) therefore lies in the polar set of every
//! inscribed linearization (22): a certificate that the exact cones cannot balance a wrench
//! proves it for the linearized cones as well. Where a linearized method's own evidence is too
//! short for its round-off (nearly degenerate grasps), the exact solver's is often not.

use crate::Native;
use sfc_core::{DistributeError, Distribution, Distributor, Grasp, Wrench};

/// A linearized method (`D`: polar, an l1lp backend) whose unproven verdicts are tried on the
/// exact problem: where `D` says [`DistributeError::Unproven`], the native exact solver solves
/// that wrench (built on the first such wrench, never for the others), and its certificate,
/// scaled onto the linearized polar set, is accepted if
/// [`sfc_core::certifies_infeasible_linearized`] accepts it. Every other answer of `D` is passed
/// on as it is.
#[derive(Debug, Clone)]
pub struct ExactProof<D> {
    method: D,
    grasp: Grasp,
    exact: Option<Native>,
}

impl<D: Distributor> ExactProof<D> {
    /// `method`, a linearized method on `grasp` (the grasp whose polar set its verdicts are about).
    pub fn new(method: D, grasp: Grasp) -> Self {
        ExactProof {
            method,
            grasp,
            exact: None,
        }
    }

    /// The method lent the proof.
    pub fn method(&self) -> &D {
        &self.method
    }

    /// The method lent the proof, mutably.
    pub fn method_mut(&mut self) -> &mut D {
        &mut self.method
    }

    /// The exact problem's certificate for `w_ext`, on the linearized polar set, if the exact
    /// problem proves it cannot be balanced.
    fn borrowed(&mut self, w_ext: &Wrench) -> Option<Wrench> {
        let contacts = self.grasp.contacts();
        let exact = self
            .exact
            .get_or_insert_with(|| Native::new(contacts.to_vec()));
        match exact.distribute(w_ext) {
            // As it is (the exact solver bounded its round-off in the exact loads, which bound
            // the linearized ones), else scaled onto the linearized polar set.
            Err(DistributeError::Infeasible { certificate }) => {
                match sfc_core::certifies_infeasible_linearized(&self.grasp, w_ext, &certificate) {
                    Ok(()) => Some(certificate),
                    Err(_) => sfc_core::linearized_certificate(&self.grasp, w_ext, &[certificate]),
                }
            }
            _ => None,
        }
    }
}

impl<D: Distributor> Distributor for ExactProof<D> {
    fn name(&self) -> &str {
        self.method.name()
    }

    fn distribute(&mut self, w_ext: &Wrench) -> Result<Distribution, DistributeError> {
        match self.method.distribute(w_ext) {
            Err(DistributeError::Unproven { method }) => match self.borrowed(w_ext) {
                Some(certificate) => Err(DistributeError::Infeasible { certificate }),
                None => Err(DistributeError::Unproven { method }),
            },
            other => other,
        }
    }
}
