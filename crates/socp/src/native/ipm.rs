//! The interior-point iteration (the native solver's fallback): a primal-dual path-following
//! method with Nesterov-Todd scaling and Mehrotra's predictor-corrector (as in ECOS and
//! Clarabel), on the blocks of `block.rs`.
//!
//! With `q = -c`, the pair is `min q^T x s.t. A x + s = e, s in K` (the polar problem, `x = u`)
//! and `max -e^T z s.t. A^T z = c, z in K` (the forces). The residuals are
//!
//! ```text
//! r_x   = A^T z - c             (the forces' equilibrium)
//! r_z   = A x + s - e           (zero at the start x = 0, s = e, and kept at round-off)
//! ```
//!
//! and the duality gap `e^T z - c^T x`. At an optimum `(x, z)` solve the pair; a wrench that
//! cannot be balanced lets `c^T x` grow without bound inside the polar set, and the iteration
//! stops once it reaches the amplification limit (a certificate). Each Newton system
//! reduces to `B^T B dx = r1 + B^T b`, `B = W^-1 A`, six unknowns: one Householder
//! factorization of `B` per iteration (`lsq.rs`, never `B^T B` itself, whose condition number is
//! the square of `B`'s), solved once for the predictor and once for the corrector. Each
//! block's `dz` is `W^-1` of its part of the least-squares residual `B dx - b`, which the
//! factorization gives to round-off of `b`: formed as `V^-1 (A dx + r) - z - ..`, its terms of
//! size `|W^-1|^2 |A dx|` cancelled, and near a degenerate optimum (a ring of two fingers, whose
//! optimal `u` lie on an edge the iterate moves along) their round-off unbalanced the forces.

use super::active::{ActiveSet, Answer};
use super::block::{Corrector, First, Rows, Second, Third};
use super::blocks::Blocks;
use super::check::certify;
use super::cone::dot6;
use super::lsq::Factor;
use super::metric::Metric;
use super::settings::Settings;
use super::{V6, failed};
use sfc_core::DistributeError;

/// What a solve of the normalized problem aims at, in its units (`s` of the original problem
/// is `scale` times the normalized one).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Goal {
    /// The amplification limit: a point of the polar set whose objective reaches it certifies
    /// "cannot be balanced".
    pub(crate) limit: f64,
    /// The wrench's size, `|D w_ext| / scale`: with the forces' terms, what the equilibrium
    /// residual is measured against.
    pub(crate) wrench: f64,
}

/// The normalized problem of one wrench: the objective `c` (the iteration's coordinates, `|c| =
/// 1`), what the solve aims at, the metric and the settings.
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    pub(crate) c: V6,
    pub(crate) goal: Goal,
    pub(crate) metric: Metric,
    pub(crate) settings: Settings,
}

/// How a solve of the normalized problem ended.
pub(crate) enum End {
    /// `y`, `z` are optimal to the tolerances ([`certify`]'s).
    Optimal,
    /// `y` (the iteration's coordinates) lies in the exact polar set with an objective at the
    /// amplification limit.
    Infeasible(V6),
    /// The active set read off an iterate gave an optimum that [`certify`] accepts.
    Crossed(Answer),
}

/// The start: `y = 0` and `s = e`, which is primal feasible and centred, and `z = zeta e` with
/// `zeta` the average size of the least-norm forces `A c` (the columns of `A` are orthonormal),
/// so that the forces start at the scale of the answer. Warm (`theta`): the last optimum pulled
/// back into the interior, `y = theta y_last`, `z` a tenth of the way to the cones' centre.
fn start(blocks: &mut Blocks, y: &mut V6, c: &V6, warm: Option<f64>) {
    let nu = blocks.degree();
    match warm {
        Some(theta) => {
            let mut zeta = 0.0;
            each_block!(blocks, b => zeta += b.z()[0]);
            let zeta = zeta / nu;
            *y = y.map(|v| v * theta);
            let y = *y;
            each_block!(blocks, b => {
                b.warm(&y, theta, zeta);
            });
        }
        None => {
            *y = [0.0; 6];
            let mut size = 0.0;
            each_block!(blocks, b => size += b.start(c));
            let zeta = (size / nu).max(f64::MIN_POSITIVE);
            each_block!(blocks, b => b.centre(zeta));
        }
    }
}

/// The active-set path's answer from the iterate `x` and the blocks' slacks and multipliers.
pub(crate) fn cross(blocks: &Blocks, x: &V6, c: &V6, set: &mut ActiveSet) -> Option<Answer> {
    set.solve_from(x, &blocks.slacks(), &blocks.multipliers(), c)
}

fn norm(v: &V6) -> f64 {
    dot6(v, v).sqrt()
}

/// Takes the step `alpha dx` from `y`, then writes the residuals, scaling, the Newton system's
/// rows and right-hand sides into `rows`. A step whose point rounds onto a cone's boundary is
/// shortened (back along the same direction, at most `backtracks` times) until every block's
/// scaling exists; `alpha` is left at the step taken.
#[inline(always)]
fn advance(
    blocks: &mut Blocks,
    y: &mut V6,
    (alpha, dx): (&mut f64, &V6),
    rows: &mut Rows,
    backtracks: usize,
) -> First {
    let mut f = First::default();
    let mut taken = 0.0;
    for _ in 0..backtracks {
        f = First::default();
        rows.clear();
        for i in 0..6 {
            y[i] += (*alpha - taken) * dx[i];
        }
        each_block!(blocks, b => b.first(*alpha - taken, y, &mut f, rows));
        taken = *alpha;
        if f.interior {
            break;
        }
        *alpha *= 0.5;
    }
    f
}

/// The certificates, each checked on the iterate `x` itself. `x` is kept primal feasible, so
/// its loads are below 1 but for round-off; `x / max(1, load)` lies in the polar set, and its
/// objective bounds `s` from below. The largest load costs a pass, so it is measured only when
/// a certificate is in reach.
#[inline(always)]
fn certificate(blocks: &Blocks, x: &V6, f: &First, feasible: bool, p: &Problem) -> Option<End> {
    let cx = dot6(&p.c, x);
    let upper = f.ez;
    let stop_gap = p.settings.stop_margin * p.settings.gap_tol * upper;
    if cx >= p.goal.limit || (feasible && (upper - cx).abs() <= stop_gap) {
        let mut worst = f64::NEG_INFINITY;
        each_block!(ref blocks, b => worst = worst.max(b.load(x)));
        let lower = cx / worst.max(1.0);
        // Infeasible: the bound reaches the amplification limit.
        if lower >= p.goal.limit {
            return Some(End::Infeasible(x.map(|v| v / worst.max(1.0))));
        }
        // Optimal: the forces z balance c to feas_tol, and their s is within gap_tol of the
        // bound, on either side (an s below it is a residual that x weighs).
        if feasible && (upper - lower).abs() <= stop_gap {
            return Some(End::Optimal);
        }
    }
    None
}

/// The predictor-corrector direction from the factorized Newton system: the affine-scaling
/// predictor, Mehrotra's centring `sigma = (mu_aff / mu)^3`, then the corrector. Returns `dx`
/// and the step length (`step_fraction` of the way to the cones' boundary, at most 1); `b` is
/// scratch.
#[inline(always)]
fn direction(
    blocks: &mut Blocks,
    rows: &mut Rows,
    newton: &Factor,
    (rx, f): (&V6, &First),
    b: &mut Vec<f64>,
    step_fraction: f64,
) -> (V6, f64) {
    let nu = blocks.degree();
    let mu = f.sz / nu;
    // Predictor (affine scaling): r1 = -r_x, b = W^-1 (s - r_z) = lambda - W^-1 r_z.
    b.clear();
    b.extend(rows.lambda.iter().zip(&rows.wrz).map(|(l, w)| l - w));
    let dx_a = newton.solve(&rows.a, &rx.map(|v| -v), b);
    let mut p = Second::default();
    rows.pc.clear();
    let mut e = b.as_slice();
    each_block!(blocks, blk => {
        let (mine, rest) = e.split_at(blk.rows_count().min(e.len()));
        blk.second(&dx_a, mine, &mut p, &mut rows.pc);
        e = rest;
    });
    let alpha_aff = p.alpha.min(1.0);
    let mu_aff = (f.sz + alpha_aff * p.lin + alpha_aff * alpha_aff * p.quad) / nu;
    let sigma = (mu_aff / mu).clamp(0.0, 1.0).powi(3);

    // Corrector: r1 = -eta r_x, b = W^-1 (s - eta r_z) + pc - sigma mu (lambda \ e).
    let k = Corrector {
        eta: 1.0 - sigma,
        sigma_mu: sigma * mu,
    };
    let r1: V6 = rx.map(|v| -k.eta * v);
    b.clear();
    b.extend(
        rows.lambda
            .iter()
            .zip(&rows.wrz)
            .zip(rows.pc.iter().zip(&rows.ql))
            .map(|((l, w), (pc, ql))| l - k.eta * w + pc - k.sigma_mu * ql),
    );
    let dx = newton.solve(&rows.a, &r1, b);
    let mut t = Third::default();
    let mut e = b.as_slice();
    each_block!(blocks, blk => {
        let (mine, rest) = e.split_at(blk.rows_count().min(e.len()));
        blk.third(&dx, mine, &k, &mut t);
        e = rest;
    });
    (dx, (step_fraction * t.alpha).min(1.0))
}

/// Iterates from `y` (and the blocks' `s`, `z`; warm from the last optimum with `theta`, else
/// from the start) on the normalized problem (rows scaled and rotated, coordinates from `rank`
/// on held at zero) until a certificate holds, or, with an active-set path, until the active
/// set read off an iterate at one of the `crossover` gaps gives a certified optimum. Returns
/// how it ended and the iterations used.
pub(crate) fn iterate(
    blocks: &mut Blocks,
    y: &mut V6,
    p: &Problem,
    warm: Option<f64>,
    mut crossover: Option<&mut ActiveSet>,
) -> (Result<End, DistributeError>, u32) {
    let s = &p.settings;
    let mut crossed = 0;
    start(blocks, y, &p.c, warm);
    let (mut alpha, mut dx) = (0.0, [0.0; 6]);
    let mut rows = Rows::default();
    let mut b = Vec::new();
    for it in 0..s.max_iter {
        let f = advance(blocks, y, (&mut alpha, &dx), &mut rows, s.backtracks);
        let rx: V6 = std::array::from_fn(|i| f.atz[i] - p.c[i]);
        let residual = norm(&p.metric.wrench(&rx));
        // Whether the forces balance c to feas_tol.
        let feasible = residual <= s.stop_margin * s.feas_tol * (p.goal.wrench + f.terms);
        let x = *y;
        if let Some(end) = certificate(blocks, &x, &f, feasible, p) {
            return (Ok(end), it);
        }
        let upper = f.ez;
        if let Some(set) = crossover.as_deref_mut()
            && crossed < s.crossover.len()
            && upper - dot6(&p.c, &x) <= s.crossover[crossed] * upper
            && residual <= s.crossover[crossed] * (p.goal.wrench + f.terms)
        {
            crossed += 1;
            if let Some(answer) = cross(blocks, &x, &p.c, set)
                && certify(blocks, p, &answer)
            {
                return (Ok(End::Crossed(answer)), it);
            }
            set.forget();
        }
        if !f.interior {
            let e = failed("an iterate left the cone (round-off at its boundary)");
            return (Err(e), it);
        }
        let Some(newton) = Factor::new(&mut rows.a, p.metric.rank, s.diagonal_floor) else {
            return (Err(failed("the Newton matrix is not finite")), it);
        };
        (dx, alpha) = direction(
            blocks,
            &mut rows,
            &newton,
            (&rx, &f),
            &mut b,
            s.step_fraction,
        );
        if !(alpha.is_finite() && dx.iter().all(|v| v.is_finite())) {
            return (Err(failed("the Newton direction is not finite")), it);
        }
    }
    let detail = format!("{} interior-point iterations", s.max_iter);
    let e = DistributeError::NotConverged {
        method: "socp".to_string(),
        detail,
    };
    (Err(e), s.max_iter)
}
