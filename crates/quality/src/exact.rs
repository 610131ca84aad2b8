//! Q1 of the exact cones (eq. 5, 6), bracketed: `q1_lower <= Q1 <= q1_upper`.
//!
//! The exact wrench space `Q = {sum_i G_i f_i : f_i in its exact cone, sum_i f_in <= 1}` has the
//! support function `h(z) = max(0, max_i (g_n + h_i(g)))`, `g = G_i^T (D z)`, `h_i` the support
//! function of contact `i`'s exact section ([`sfc_core::Model::polar_load`]): `Q` is the hull of
//! the origin and every contact's unit-normal-force section, and the section's support function is
//! `h_i`. The point attaining it is `G_i s` for the edge `s` of [`sfc_core::Model::support_edge`],
//! a force on the exact cone's boundary with unit normal force. So [`crate::epa`] runs on `Q`
//! itself:
//!
//! - its expanding polytope is the hull of such points, an inscribed polytope: its nearest
//!   facet's distance is `q1_lower`;
//! - the least support value found, in a facet's unit normal or in a direction that the exact
//!   solver's dual points lead to from one (see [`crate::epa`]), is `q1_upper`: for that
//!   direction `n`, `u = D n / h(n)` is a point of the exact polar set (every contact's load
//!   `g_n + h_i(g)` at most 1) at distance `1 / h(n)` in the dual norm, which is what bounds Q1
//!   from above.

use crate::epa::{Depth, Support, depth};
use crate::hull::V6;
use crate::linear::{dual_of, scale, wrench_of};
use crate::{QualityError, Work, length_of};
use sfc_core::{Contact, Distributor, Wrench};
use sfc_socp::{Native, NativeSettings};

/// Points of the expanding polytope before [`exact`] gives up.
pub const MAX_POINTS: usize = 200_000;

/// Ferrari and Canny's Q1 of the exact cones, bracketed, with what proves each side.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactQ1 {
    /// The nearest facet's distance of an inscribed polytope (points of the exact wrench space):
    /// a lower bound on Q1.
    pub q1_lower: f64,
    /// `1 / |(u_f, L u_m)|` for `u = upper_point`, a point of the exact polar set: an upper
    /// bound on Q1.
    pub q1_upper: f64,
    /// `L` (mm).
    pub length: f64,
    /// Whether the exact cones make the grasp force closure (both bounds are 0 where not).
    pub force_closure: bool,
    /// The point of the exact polar set behind `q1_upper`, in the wrench's dual units: every
    /// contact's exact load `g_n + h_i(g)` is at most 1. `None` where the grasp is not force
    /// closure.
    pub upper_point: Option<Wrench>,
    /// The unit external wrench along the upper bound's normal (its least `s` is at least
    /// `1 / q1_upper`), or, where the grasp is not force closure, a unit wrench that no forces in
    /// the exact cones balance.
    pub worst_wrench: Wrench,
    /// What the search cost (its points are the inscribed polytope's vertices).
    pub work: Work,
}

/// The support function of the exact wrench space in the scaled rows, and its polar set's
/// farthest points by the exact problem's solver.
pub(crate) struct Exact<'a> {
    contacts: &'a [Contact],
    d: V6,
    /// The exact problem's solver, made at the first polar support point asked for.
    solver: Option<Native>,
}

impl<'a> Exact<'a> {
    pub(crate) fn new(contacts: &'a [Contact], length: f64) -> Self {
        Exact {
            contacts,
            d: scale(length),
            solver: None,
        }
    }
}

impl Support for Exact<'_> {
    fn support(&mut self, z: &V6) -> (f64, V6) {
        let u: [f64; 6] = std::array::from_fn(|i| z[i] * self.d[i]);
        let (mut best, mut point) = (0.0, [0.0; 6]);
        for c in self.contacts {
            let g = c.dual(&u);
            let load = c.model().polar_load(&g);
            if load > best {
                let w = c.wrench(&c.model().support_edge(&g));
                best = load;
                point = std::array::from_fn(|i| w[i] * self.d[i]);
            }
        }
        (best, point)
    }

    /// The exact problem's optimal dual point for the contact wrench `D^-1 z` (the external
    /// wrench `-D^-1 z`): a point `u` of the exact polar set maximizing `(D^-1 z)^T u`, that
    /// is `y = D^-1 u` maximizing `z^T y`. `None` where the solver gives no optimum.
    fn polar_support(&mut self, z: &V6) -> Option<V6> {
        let solver = match &mut self.solver {
            Some(s) => s,
            None => {
                // A few solves per grasp: no LP start vertices, which cost more than they save.
                let settings = NativeSettings {
                    lp_starts: false,
                    ..NativeSettings::default()
                };
                let native = Native::with_settings(self.contacts.to_vec(), settings).ok()?;
                self.solver.insert(native)
            }
        };
        let w = Wrench::from_fn(|i, _| -z[i] / self.d[i]);
        let u = solver.distribute(&w).ok()?.dual?;
        Some(std::array::from_fn(|i| u[i] / self.d[i]))
    }
}

/// Q1 of the exact cones of `contacts`, moments over `length` (default: the characteristic
/// length), bracketed to `q1_upper / q1_lower - 1 <= tolerance`.
pub fn exact(
    contacts: &[Contact],
    length: Option<f64>,
    tolerance: f64,
) -> Result<ExactQ1, QualityError> {
    if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
        return Err(QualityError::Tolerance(tolerance));
    }
    let length = length_of(contacts, length)?;
    let mut support = Exact::new(contacts, length);
    Ok(match depth(&mut support, tolerance, MAX_POINTS)? {
        Depth::Interior {
            lower,
            upper,
            normal,
            points,
            facets,
            queries,
            polar_solves,
            ..
        } => ExactQ1 {
            q1_lower: lower,
            q1_upper: upper,
            length,
            force_closure: true,
            upper_point: Some(dual_of(&normal.map(|v| v / upper), length)),
            worst_wrench: -wrench_of(&normal, length),
            work: Work {
                points,
                facets,
                queries,
                solves: polar_solves,
            },
        },
        Depth::Boundary { direction, queries } => ExactQ1 {
            q1_lower: 0.0,
            q1_upper: 0.0,
            length,
            force_closure: false,
            upper_point: None,
            worst_wrench: -wrench_of(&direction, length),
            work: Work {
                queries,
                ..Work::default()
            },
        },
    })
}
