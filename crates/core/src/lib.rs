//! `sfc-core`: the soft finger contact of Zheng & Qian (2005), linearized.
//!
//! Contacts and their models with exact cones (eq. 1, 5, 6), the linearization `{J, K}`
//! (eq. 9-10), the contact grasp matrix (eq. 3), the primitive wrenches `w_ij = G_i s_ij` (eq. 14)
//! and `W` (eq. 15), the [`Distributor`] trait every method implements, and [`verify`], the one
//! judge of an answer. This crate does no I/O and knows no solver.
//!
//! ```
//! use sfc_core::{Contact, Grasp, Linearization, Model, Vec3};
//!
//! // A soft finger (eq. 5) pressing along -x at (16, 0, 105) mm, the paper's first flask finger.
//! let finger = Contact::new(
//!     Vec3::new(16.0, 0.0, 105.0),
//!     Vec3::new(-1.0, 0.0, 0.0),
//!     Some(Vec3::z()),
//!     Model::soft_linear(0.2, 0.4)?,
//! )?;
//! // J = 10, K = 1: 12 edges (eq. 10), each a primitive wrench (eq. 14).
//! let grasp = Grasp::new(vec![finger], Linearization::new(10, 1)?)?;
//! assert_eq!(grasp.len(), 12);
//! // Every edge lies on the exact cone's boundary: the polytope is inscribed.
//! let model = grasp.contacts()[0].model();
//! assert!(grasp.edges(0).iter().all(|e| model.cone_margin(e).abs() < 1e-12));
//! # Ok::<(), sfc_core::CoreError>(())
//! ```

mod balance;
mod certificate;
mod contact;
mod distribution;
mod error;
pub mod gradient;
mod grasp;
mod linearization;
mod nnls;
mod rowspace;
mod verify;

/// Grasps the unit tests of several modules share.
#[cfg(test)]
mod testing;

pub use balance::Balance;
pub use certificate::{
    CertificateError, certifies_infeasible, certifies_infeasible_linearized, exact_certificate,
    exact_lower_bound, linearized_certificate, load_with_roundoff, support_dual, wrench_size,
};
pub use contact::{Contact, ContactForce, Model, Vec3, characteristic_length};
pub use distribution::{
    Counters, DistributeError, Distribution, Distributor, EXPLORE, EXPLORE_MAX, StartChoice, Wrench,
};
pub use error::CoreError;
pub use grasp::{Column, Grasp};
pub use linearization::{
    Bound, Linearization, MAX_EDGES_PER_CONTACT, Scheme, hull_facets, hull_inradius,
};
pub use nnls::{CONE_TOL, Nnls, nnls};
pub use rowspace::{MAX_AMPLIFICATION, ReducedRhs, RowSpace};
pub use verify::{EQUILIBRIUM_ROUNDOFF, Report, Tolerance, VerifyError, verify};
