//! `sfc-core`: the soft finger contact of Zheng & Qian (2005), linearized.
//!
//! Contacts and their models with exact cones (eq. 1, 5, 6), the linearization `{J, K}`
//! (eq. 9-10), the contact grasp matrix (eq. 3), the primitive wrenches `w_ij = G_i s_ij` (eq. 14)
//! and `W` (eq. 15), the [`Distributor`] trait every method implements, and [`verify`], the one
//! judge of an answer. This crate does no I/O and knows no solver.

mod certificate;
mod contact;
mod distribution;
mod error;
mod grasp;
mod linearization;
mod nnls;
mod rowspace;
mod verify;

pub use certificate::{
    CertificateError, certifies_infeasible, certifies_infeasible_linearized, wrench_size,
};
pub use contact::{Contact, ContactForce, Model, Vec3, characteristic_length};
pub use distribution::{Counters, DistributeError, Distribution, Distributor, Wrench};
pub use error::CoreError;
pub use grasp::{Column, Grasp};
pub use linearization::{
    Bound, Linearization, MAX_EDGES_PER_CONTACT, Scheme, hull_facets, hull_inradius,
};
pub use nnls::{CONE_TOL, Nnls, nnls};
pub use rowspace::{MAX_AMPLIFICATION, ReducedRhs, RowSpace};
pub use verify::{Report, Tolerance, VerifyError, verify};
