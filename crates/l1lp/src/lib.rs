//! `sfc-l1lp`: the baseline a researcher would write without the paper, the direct 1-norm LP
//!
//! ```text
//! minimize 1^T lambda   subject to   W lambda = -w_ext,  lambda >= 0
//! ```
//!
//! (the dual of LP (24), docs/equations.md) handed to a general LP solver, one [`Distributor`] per
//! backend: [`MicroLp`] (pure-Rust simplex, the default), [`Clarabel`] (pure-Rust interior point)
//! and, with the cargo feature `highs`, `Highs` (HiGHS's dual simplex, C++).
//!
//! Every backend is a fair, well-configured use of its solver: the per-grasp data (row scaling,
//! the row space of `W`, the sparse model) is built once; per wrench only the right-hand side
//! changes, in place where the solver allows it (clarabel's `update_b`, HiGHS's column bounds).
//! Each backend's status is mapped to [`DistributeError`] here, at the crate edge; forces follow
//! from `lambda` by eq. (11).
//!
//! ```
//! use sfc_core::{Distributor, Grasp, Linearization, Model};
//!
//! // The paper's flask at t = 0 on microlp: the same least s as the polar method, 15.693 N.
//! let flask = sfc_scenarios::flask::scenario(1, Model::soft_linear(0.2, 0.4)?)?;
//! let grasp = Grasp::new(flask.contacts, Linearization::new(10, 1)?)?;
//! let d = sfc_l1lp::MicroLp::new(grasp)?.distribute(&flask.wrenches[0])?;
//! assert!((d.s - 15.693).abs() < 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! [`Distributor`]: sfc_core::Distributor
//! [`DistributeError`]: sfc_core::DistributeError

mod clarabel_backend;
#[cfg(feature = "highs")]
mod highs_backend;
#[cfg(feature = "highs")]
mod highs_raw;
mod method;
mod microlp_backend;
mod reduce;

pub use clarabel_backend::{CLARABEL_ACCURACY, CLARABEL_TOL, Clarabel, ClarabelModel};
#[cfg(feature = "highs")]
pub use highs_backend::{Highs, HighsModel};
#[cfg(feature = "highs")]
pub use highs_raw::{HighsRaw, RAW_TOL};
pub use method::L1lp;
pub use microlp_backend::{MicroLp, MicroLpModel};
pub use sfc_core::MAX_AMPLIFICATION;

use sfc_core::{DistributeError, Distributor, Grasp};

/// The backends compiled into this build, by name.
pub const BACKENDS: &[&str] = &[
    "microlp",
    "clarabel",
    #[cfg(feature = "highs")]
    "highs",
];

/// The l1lp method on the backend `name` (`microlp`, `clarabel`, `highs`); `None` if no such
/// backend is compiled in.
pub fn backend(name: &str, grasp: Grasp) -> Option<Result<Box<dyn Distributor>, DistributeError>> {
    match name {
        #[cfg(feature = "highs")]
        "highs" => Some(Highs::new(grasp).map(|b| Box::new(b) as Box<dyn Distributor>)),
        _ => backend_send(name, grasp).map(|r| r.map(|b| b as Box<dyn Distributor>)),
    }
}

/// [`backend`] for the backends whose method objects may move between threads (`microlp`,
/// `clarabel`; HiGHS's model is a C object that may not); `None` for another name.
pub fn backend_send(
    name: &str,
    grasp: Grasp,
) -> Option<Result<Box<dyn Distributor + Send>, DistributeError>> {
    match name {
        "microlp" => Some(MicroLp::new(grasp).map(|b| Box::new(b) as Box<dyn Distributor + Send>)),
        "clarabel" => {
            Some(Clarabel::new(grasp).map(|b| Box::new(b) as Box<dyn Distributor + Send>))
        }
        _ => None,
    }
}
