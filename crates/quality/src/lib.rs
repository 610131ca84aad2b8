//! `sfc-quality`: how good a grasp is. Ferrari and Canny's Q1 for soft fingers, and the friction
//! a grasp can lose.
//!
//! Q1 is the radius of the largest ball about the origin inside the grasp wrench space `Q` (the
//! wrenches the fingers apply with total normal force at most 1, eq. 16), wrenches measured as
//! `|(f, m / L)|`. The least normal force that balances `w_ext` is the gauge of `Q` at `-w_ext`,
//! `s(w_ext) = p(-w_ext)` with `p` the support function of the polar set `P` (Theorem 1, eq.
//! 22-24), so
//!
//! ```text
//! Q1 = 1 / max_{|z| = 1} p(z) = 1 / max_{y in P} |y|
//! ```
//!
//! in the scaled rows (moments over `L`): the farthest point of the polar method's own
//! 6-dimensional set, or, the same number, the distance from the origin to the boundary of `Q`.
//! It is found by an expanding polytope on `Q`'s support function ([`depth`]): a hull of
//! points of `Q` grows towards `Q`'s nearest facet. For linearized cones `Q` is a polytope and
//! the expansion ends on its nearest facet exactly ([`linearized`]). For the exact cones (eq. 5,
//! 6) `Q` is curved: the hull's nearest facet bounds Q1 from below, the support value along its
//! normal (a point of the exact polar set) from above, and [`exact`] grows the hull until the
//! two are as close as asked. [`friction_margin`] is the
//! least factor on the friction coefficients at which the grasp stays force closure.
//!
//! ```
//! use sfc_core::{Distributor, Grasp, Linearization, Model};
//!
//! // The paper's flask at t = 0 (soft-linear fingers, J = 10, K = 1).
//! let flask = sfc_scenarios::flask::scenario(1, Model::soft_linear(0.2, 0.4)?)?;
//! let grasp = Grasp::new(flask.contacts.clone(), Linearization::new(10, 1)?)?;
//! let q = sfc_quality::linearized(&grasp, None)?;
//! assert!(q.force_closure && (q.q1 - 0.012184).abs() < 1e-6);
//! // The worst unit wrench costs exactly 1 / q1 in normal force.
//! let s = sfc_polar::Polar::new(grasp).distribute(&q.worst_wrench)?.s;
//! assert!((s * q.q1 - 1.0).abs() < 1e-9);
//! // The exact cones, bracketed to 1e-3.
//! let e = sfc_quality::exact(&flask.contacts, None, 1e-3)?;
//! assert!(e.q1_lower <= e.q1_upper && e.q1_upper <= e.q1_lower * (1.0 + 1e-3));
//! assert!(q.q1 <= e.q1_lower * (1.0 + 1e-9)); // the inscribed cones give the lower bound's side
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod epa;
mod exact;
mod hull;
mod linear;
mod margin;
#[cfg(test)]
mod testing;

pub use epa::{Depth, EpaError, Support, depth};
pub use exact::{ExactQ1, exact};
pub use hull::{HullError, V6};
pub use linear::{Q1, linearized};
pub use margin::{
    Cones, EXACT_J, EXACT_K, MARGIN_TOL, Margin, Scale, force_closure, friction_margin,
};

use sfc_core::CoreError;
use thiserror::Error;

/// Why a quality was not computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum QualityError {
    /// The characteristic length is not a positive finite number.
    #[error("--length: must be a positive number of mm, got {0}")]
    Length(f64),
    /// The bracket's tolerance is not in `(0, 1)`.
    #[error("--tolerance: must be a relative width in (0, 1), e.g. 1e-3, got {0}")]
    Tolerance(f64),
    /// A grasp or contact could not be built.
    #[error("{0}")]
    Core(#[from] CoreError),
    /// The expanding polytope failed.
    #[error("{0}")]
    Epa(#[from] EpaError),
    /// The force-closure test failed.
    #[error("the force-closure test: {0}")]
    Closure(#[from] sfc_polar::LpError),
}

/// What a search cost.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Work {
    /// Points of the expanding polytope (support points kept).
    pub points: usize,
    /// Its facets made.
    pub facets: usize,
    /// Support-function queries.
    pub queries: usize,
    /// Solves of the exact problem that steered the upper bound of a curved set (its polar
    /// set's farthest points, see [`exact`]); 0 for a polytope.
    pub solves: usize,
}

/// The length `L` of the wrench norm `|(f, m / L)|`: `length` if given (checked), else the
/// grasp's characteristic length ([`sfc_core::characteristic_length`]).
pub fn length_of(contacts: &[sfc_core::Contact], length: Option<f64>) -> Result<f64, QualityError> {
    match length {
        Some(l) if l.is_finite() && l > 0.0 => Ok(l),
        Some(l) => Err(QualityError::Length(l)),
        None => Ok(sfc_core::characteristic_length(contacts)),
    }
}
