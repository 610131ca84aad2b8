//! The friction a grasp can lose: the least common factor on the friction coefficients at which it
//! is still force closure.
//!
//! Scaling `mu` and `mu_s` by `c` scales every cone's section by `c` (eq. 5-10), so the cones grow
//! with `c`: the grasp is force closure for every factor above a threshold and for none below it.
//! The threshold is found by bisection (in the logarithm, to [`MARGIN_TOL`]) on the force-closure
//! test of principle (ii), LP (24) in the twelve axis directions ([`sfc_polar::force_closure`],
//! the test `sfc closure` runs). For the exact cones, inscribed polytopes need more friction than
//! the exact cones and circumscribed ones less, so the thresholds of a fine linearization's two
//! polytopes ([`EXACT_J`], [`EXACT_K`]) bracket the exact threshold.

use crate::QualityError;
use crate::linear::Columns;
use sfc_core::{Contact, Grasp, Linearization};

/// The linearization whose inscribed and circumscribed polytopes bracket the exact cones'
/// threshold: `J` points per ring ...
pub const EXACT_J: usize = 64;
/// ... and `K` rings (soft-elliptic contacts).
pub const EXACT_K: usize = 8;

/// Which coefficients are scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// `mu` and `mu_s` (and `mu_s'`) together.
    Friction,
    /// `mu_s` (and `mu_s'`) only: how much the grasp relies on the soft finger.
    Spin,
}

/// Which cones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cones {
    /// A linearization's.
    Linearized(Linearization),
    /// The exact cones (eq. 5, 6).
    Exact,
}

/// The threshold factor, bracketed: force closure at `upper`, not at `lower`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Margin {
    /// `lower < c* <= upper`.
    Factor {
        /// A factor at which the grasp is not force closure.
        lower: f64,
        /// A factor at which it is.
        upper: f64,
    },
    /// Force closure down to `MIN_FACTOR` (1e-6): the scaled coefficients are not needed (0).
    None,
    /// Not force closure at any factor up to `MAX_FACTOR` (1e9) (no friction suffices).
    Unreachable,
}

impl Margin {
    /// The bracket as numbers: `(0, 0)` for [`Margin::None`], `None` for
    /// [`Margin::Unreachable`].
    pub fn bracket(&self) -> Option<(f64, f64)> {
        match *self {
            Margin::Factor { lower, upper } => Some((lower, upper)),
            Margin::None => Some((0.0, 0.0)),
            Margin::Unreachable => None,
        }
    }
}

/// The relative width the bisection stops at.
pub const MARGIN_TOL: f64 = 1e-8;

/// The largest factor tried.
pub const MAX_FACTOR: f64 = 1e9;

/// The smallest factor tried. A grasp still force closure with a millionth of its friction holds
/// by squeezing (its normals alone balance, and friction, however small, takes the rest, at forces
/// growing as the friction shrinks): it needs none of its friction, and its margin is 0.
pub const MIN_FACTOR: f64 = 1e-6;

/// Whether `contacts`, their coefficients scaled by `c` (as `which` says), linearized by `lin`,
/// make a force-closure grasp.
pub fn force_closure(
    contacts: &[Contact],
    lin: Linearization,
    which: Scale,
    c: f64,
) -> Result<bool, QualityError> {
    let scaled = contacts
        .iter()
        .map(|k| {
            let (friction, spin) = match which {
                Scale::Friction => (c, c),
                Scale::Spin => (1.0, c),
            };
            k.with_model(k.model().scaled(friction, spin)?)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let g = Grasp::new(scaled, lin)?;
    match sfc_polar::force_closure(&g) {
        Ok(c) => Ok(c.force_closure),
        // The LP lost an active set's independence (columns of many decades, or nearly
        // dependent at a small factor): the first polytope of the expanding polytope decides.
        Err(e) => {
            let length = sfc_core::characteristic_length(g.contacts());
            crate::epa::contains_origin(&mut Columns::new(&g, length), FALLBACK_POINTS)
                .map_err(|_| QualityError::Closure(e))
        }
    }
}

/// The first polytope's points at most, where the LP cannot decide.
const FALLBACK_POINTS: usize = 20_000;

/// The least factor on the coefficients (`which`) at which `contacts`, linearized by `lin`, are
/// force closure.
fn threshold(
    contacts: &[Contact],
    lin: Linearization,
    which: Scale,
) -> Result<Margin, QualityError> {
    let fc = |c: f64| force_closure(contacts, lin, which, c);
    let (mut lo, mut hi) = if fc(1.0)? {
        if fc(MIN_FACTOR)? {
            return Ok(Margin::None);
        }
        (MIN_FACTOR, 1.0)
    } else {
        let mut hi = 2.0;
        while !fc(hi)? {
            if hi >= MAX_FACTOR {
                return Ok(Margin::Unreachable);
            }
            hi *= 4.0;
        }
        (hi / 4.0, hi)
    };
    // Bisection in the logarithm: a relative width, whatever the scale.
    while hi / lo - 1.0 > MARGIN_TOL {
        let mid = (lo * hi).sqrt();
        if fc(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Margin::Factor {
        lower: lo,
        upper: hi,
    })
}

/// The least factor on the coefficients (`which`) at which `contacts` are force closure with the
/// `cones`: a linearization's (to [`MARGIN_TOL`]), or the exact ones' (bracketed by the
/// circumscribed and inscribed polytopes of `EXACT_J`, `EXACT_K`).
pub fn friction_margin(
    contacts: &[Contact],
    cones: Cones,
    which: Scale,
) -> Result<Margin, QualityError> {
    match cones {
        Cones::Linearized(lin) => threshold(contacts, lin, which),
        Cones::Exact => {
            let fine = Linearization::new(EXACT_J, EXACT_K)?;
            let outer = threshold(contacts, fine.circumscribed(), which)?;
            let inner = threshold(contacts, fine.inscribed(), which)?;
            Ok(match (outer, inner) {
                (Margin::Unreachable, _) => Margin::Unreachable,
                (_, Margin::None) => Margin::None,
                (o, i) => {
                    let lower = o.bracket().map_or(0.0, |b| b.0);
                    let upper = i.bracket().map_or(f64::INFINITY, |b| b.1);
                    Margin::Factor { lower, upper }
                }
            })
        }
    }
}
