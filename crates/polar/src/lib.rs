//! `sfc-polar`: the polar-LP method of Zheng & Qian (2005), section 3.3.
//!
//! 1. Linearize the cones and compute the primitive wrenches (eq. 10, 14): [`sfc_core::Grasp`].
//! 2. Solve the small LP (24), maximize `-w_ext^T u` subject to `w_ij^T u <= 1`: [`PolarLp`], a
//!    simplex in the 6 free variables `u` that streams over the columns of `W` (see [`lp`] for
//!    why this shape, and its phase 1, warm start and anti-cycling).
//! 3. Take the primitive wrenches on the supporting hyperplane `H` (scale-relative test).
//! 4. `lambda_1 = -W_1^+ w_ext` (eq. 20), **corrected** when it has a negative coefficient, which
//!    the paper overlooks: the LP's optimal basis is used instead and the event is counted
//!    ([`Step4`]).
//! 5. Contact forces by eq. (11).
//!
//! [`force_closure`] tests principle (ii) with the same LP. [`Bracket`] runs the method on the
//! inscribed and the circumscribed cones ([`sfc_core::Bound`]): `s_lower <= s_exact <= s` per
//! wrench, without the SOCP.
//!
//! ```
//! use sfc_core::{Distributor, Grasp, Linearization, Model};
//! use sfc_polar::Polar;
//!
//! // The paper's example at t = 0: the least s is about 15.693 N (docs/equations.md).
//! let flask = sfc_scenarios::flask::scenario(1, Model::soft_linear(0.2, 0.4)?)?;
//! let grasp = Grasp::new(flask.contacts, Linearization::new(10, 1)?)?;
//! let d = Polar::new(grasp).distribute(&flask.wrenches[0])?;
//! assert!((d.s - 15.693).abs() < 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod bracket;
mod closure;
pub mod lp;
mod method;

pub use bracket::{Bracket, Bracketed, gap};
pub use closure::{Closure, force_closure};
pub use lp::{LpError, Outcome, PolarLp, Settings, SettingsError};
pub use method::{Polar, Step4};
