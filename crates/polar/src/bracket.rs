//! Certified error bars without the SOCP: the polar method on the inscribed cones (an upper bound
//! on the exact least `s`) and on the circumscribed ones (a lower bound), per wrench.

use crate::Polar;
use sfc_core::{
    CoreError, DistributeError, Distribution, Distributor, Grasp, Linearization, Wrench,
};

/// One wrench's bracket `s_lower <= s_exact <= s`.
#[derive(Debug, Clone, PartialEq)]
pub enum Bracketed {
    /// Both polytopes balance the wrench: the inscribed answer (its forces are feasible for the
    /// exact cones) and the circumscribed optimum.
    Balanced {
        /// The inscribed polytope's answer (`s` its least `s`).
        upper: Distribution,
        /// The circumscribed polytope's least `s`.
        s_lower: f64,
    },
    /// The circumscribed polytope balances it, the inscribed one cannot: the exact cones may or
    /// may not (no certificate; the gap is infinite).
    Undecided {
        /// The circumscribed polytope's least `s`.
        s_lower: f64,
    },
    /// Not even the circumscribed polytope balances it: neither do the exact cones (certified).
    Infeasible {
        /// The circumscribed cones' certificate: their polar set lies inside the exact one, so
        /// it proves the exact cones cannot balance the wrench either.
        certificate: Wrench,
    },
}

impl Bracketed {
    /// `s / s_lower - 1`: how far the inscribed answer can be above the exact optimum, relative
    /// to it, at most. 0 for a zero wrench, infinite for [`Bracketed::Undecided`], `None` for
    /// [`Bracketed::Infeasible`].
    pub fn gap(&self) -> Option<f64> {
        match self {
            Bracketed::Balanced { upper, s_lower } => Some(gap(upper.s, *s_lower)),
            Bracketed::Undecided { .. } => Some(f64::INFINITY),
            Bracketed::Infeasible { .. } => None,
        }
    }

    /// The lower bound, if the circumscribed polytope balances the wrench.
    pub fn s_lower(&self) -> Option<f64> {
        match self {
            Bracketed::Balanced { s_lower, .. } | Bracketed::Undecided { s_lower } => {
                Some(*s_lower)
            }
            Bracketed::Infeasible { .. } => None,
        }
    }
}

/// `s / s_lower - 1`, with `0 / 0 = 0` (the zero wrench) and `s / 0 = inf`.
pub fn gap(s: f64, s_lower: f64) -> f64 {
    if s == s_lower {
        0.0
    } else if s_lower > 0.0 {
        (s / s_lower - 1.0).max(0.0)
    } else {
        f64::INFINITY
    }
}

/// The polar method on both polytopes of one linearization.
#[derive(Debug, Clone)]
pub struct Bracket {
    inner: Polar,
    outer: Polar,
    /// Time of the last inscribed solve (ns): the method's own cost, without the bound's.
    inner_ns: f64,
}

impl Bracket {
    /// Both grasps of `contacts` under `lin` (its inscribed and circumscribed twins).
    pub fn new(contacts: Vec<sfc_core::Contact>, lin: Linearization) -> Result<Self, CoreError> {
        let inner = Grasp::new(contacts.clone(), lin.inscribed())?;
        let outer = Grasp::new(contacts, lin.circumscribed())?;
        Ok(Bracket {
            inner: Polar::new(inner),
            outer: Polar::new(outer),
            inner_ns: 0.0,
        })
    }

    /// How long the last [`Bracket::bracket`]'s inscribed solve took (ns, one clock reading
    /// around that solve alone): what the method costs without the certificate.
    pub fn last_inner_ns(&self) -> f64 {
        self.inner_ns
    }

    /// One wrench through both. Errors other than "cannot be balanced" (and, on the inscribed
    /// cones, "unproven") are passed on.
    pub fn bracket(&mut self, w_ext: &Wrench) -> Result<Bracketed, DistributeError> {
        let outer = match self.outer.distribute(w_ext) {
            Ok(d) => Ok(d.s),
            Err(DistributeError::Infeasible { certificate }) => Err(certificate),
            Err(e) => return Err(e),
        };
        let start = std::time::Instant::now();
        let inner = self.inner.distribute(w_ext);
        self.inner_ns = start.elapsed().as_nanos() as f64;
        // Inscribed cones that cannot balance the wrench, proven or not, leave the gap
        // infinite: no bound on the excess either way.
        let inner = match inner {
            Ok(d) => Some(d),
            Err(DistributeError::Infeasible { .. } | DistributeError::Unproven { .. }) => None,
            Err(e) => return Err(e),
        };
        Ok(match (inner, outer) {
            // Round-off can put the bounds a hair apart the wrong way; s_lower <= s always.
            (Some(upper), Ok(s_lower)) => Bracketed::Balanced {
                s_lower: s_lower.min(upper.s),
                upper,
            },
            (None, Ok(s_lower)) => Bracketed::Undecided { s_lower },
            (None, Err(certificate)) => Bracketed::Infeasible { certificate },
            // The outer polytope contains the inner one; a numerical disagreement at the edge of
            // "cannot be balanced": no certificate.
            (Some(upper), Err(_)) => Bracketed::Balanced {
                upper,
                s_lower: 0.0,
            },
        })
    }
}
