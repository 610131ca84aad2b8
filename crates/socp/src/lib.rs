//! `sfc-socp`: the ground truth. The least `sum_i f_in` that balances `w_ext` with the **exact**
//! friction models, no `J` or `K`:
//!
//! ```text
//! minimize sum_i f_in  subject to  sum_i G_i f_i = -w_ext  (eq. 2-4),  f_i in its exact cone (eq. 5, 6)
//! ```
//!
//! Two backends, each a [`Distributor`] built once per grasp:
//! - [`Native`] (the default): the problem's dual in its six variables `u`, LP (24) with the
//!   exact cones' polar sets, on an interior-point method written for that shape (a 6 x 6 Newton
//!   system per iteration, assembled in O(m)). Every answer carries its certificate: an optimum
//!   stops only when a `u` in the exact polar set is within [`GAP_TOL`] of the forces' `s`, and
//!   "cannot be balanced" only with a `u` whose objective exceeds the amplification limit.
//! - [`Clarabel`]: the primal problem on clarabel, a general conic solver; the independent
//!   reference the native backend is checked against.
//!
//! [`ExactProof`] lends the exact problem's certificates to a linearized method: the exact polar
//! set lies inside the polar set of every inscribed linearization, so what the exact cones cannot
//! balance, the linearized ones cannot either.
//!
//! ```
//! use sfc_core::{Contact, Distributor, Model, Vec3, Wrench};
//! use sfc_socp::Native;
//!
//! // Two soft fingers squeeze a body and lift 3 N: friction alone holds it, s = 3 / mu.
//! let model = Model::soft_elliptic(0.5, 2.0)?;
//! let contacts = vec![
//!     Contact::new(Vec3::new(20.0, 0.0, 0.0), Vec3::new(-1.0, 0.0, 0.0), None, model)?,
//!     Contact::new(Vec3::new(-20.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), None, model)?,
//! ];
//! let mut exact = Native::new(contacts);
//! let d = exact.distribute(&Wrench::new(0.0, 0.0, -3.0, 0.0, 0.0, 0.0))?;
//! assert!((d.s - 6.0).abs() < 1e-8 * 6.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! [`Distributor`]: sfc_core::Distributor

mod clarabel;
pub mod native;
mod proof;

pub use clarabel::{Clarabel, SOCP_TOL};
pub use native::{FEAS_TOL, GAP_TOL, MAX_ITER, Native, Path, Settings as NativeSettings};
pub use proof::ExactProof;

use sfc_core::{Contact, DistributeError, Distributor};

/// The backends, by name; the first is the default.
pub const BACKENDS: &[&str] = &["native", "clarabel"];

/// The exact method on the backend `name` (`native` or `clarabel`); `None` for another name.
/// `warm` allows the native backend's warm start ([`Native::warm_start`]); clarabel has none.
pub fn backend(
    name: &str,
    contacts: Vec<Contact>,
    warm: bool,
) -> Option<Result<Box<dyn Distributor + Send>, DistributeError>> {
    match name {
        "native" => Some(Ok(Box::new(Native::new(contacts).warm_start(warm)))),
        "clarabel" => {
            Some(Clarabel::new(contacts).map(|b| Box::new(b) as Box<dyn Distributor + Send>))
        }
        _ => None,
    }
}
