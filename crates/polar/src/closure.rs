//! Principle (ii): the grasp is force-closure iff the origin is interior to `Q = conv{w_ij}`
//! (eq. 16), tested with the polar LP.

use crate::lp::{LpError, Outcome, PolarLp, Settings, V6};
use sfc_core::Grasp;

/// The answer of [`force_closure`].
#[derive(Debug, Clone, PartialEq)]
pub struct Closure {
    /// True iff every wrench can be balanced (the origin is interior to `Q`).
    pub force_closure: bool,
    /// `ml`.
    pub primitive_wrenches: usize,
    /// For each test direction `z` (the twelve `+-e_i`: three force axes, then three moment axes),
    /// `p(z)`, the least total normal force (N) with which the fingers apply the unit wrench `z`
    /// (1 N or 1 N mm), or `None` if they cannot apply it at all.
    pub directions: Vec<([f64; 6], Option<f64>)>,
    /// The least, over the six force directions, of `1 / p(z)`: the pure force (N) that one newton of
    /// total normal force can apply along every axis (0 if some axis cannot be served). By
    /// Theorem 1, `z / p(z)` is where the ray along `z` leaves `Q`, so this is the distance from
    /// the origin to the boundary of `Q` along the force axes.
    pub force_margin: f64,
    /// The same over the six moment directions, in N mm per N of total normal force.
    pub moment_margin: f64,
}

/// Tests principle (ii) on the linearized grasp: `Q*` (22) is bounded iff the origin is an
/// interior point of `Q`, and it is bounded iff LP (24) is bounded for the twelve directions
/// `+-e_i`, which positively span R^6 (every `z` is a nonnegative combination of them, so every
/// `z` can then be balanced). One LP, warm-started across the twelve solves.
pub fn force_closure(grasp: &Grasp) -> Result<Closure, LpError> {
    let mut lp = match PolarLp::new(
        grasp.columns(),
        sfc_core::characteristic_length(grasp.contacts()),
        Settings::default(),
    ) {
        Ok(lp) => lp,
        Err(_) => unreachable!("default settings are valid"),
    };
    let mut directions = Vec::with_capacity(12);
    let (mut force_margin, mut moment_margin) = (f64::INFINITY, f64::INFINITY);
    let mut closure = true;
    for axis in 0..6 {
        for sign in [1.0, -1.0] {
            let mut z: V6 = [0.0; 6];
            z[axis] = sign;
            let p = match lp.solve(&z)? {
                Outcome::Optimal => Some(lp.active().map(|(_, l)| l).sum::<f64>()),
                Outcome::Unbounded => None,
            };
            let reach = match p {
                Some(p) if p > 0.0 => 1.0 / p,
                Some(_) => f64::INFINITY,
                None => {
                    closure = false;
                    0.0
                }
            };
            if axis < 3 {
                force_margin = force_margin.min(reach);
            } else {
                moment_margin = moment_margin.min(reach);
            }
            directions.push((z, p));
        }
    }
    Ok(Closure {
        force_closure: closure,
        primitive_wrenches: grasp.len(),
        directions,
        force_margin,
        moment_margin,
    })
}
