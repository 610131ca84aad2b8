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

use super::active::ActiveSet;
use super::block::{Corrector, First, Rows, Second, Third};
use super::cone::dot6;
use super::lsq::Factor;
use super::{Blocks, End, FEAS_TOL, GAP_TOL, MAX_ITER, Metric, V6, certify, failed};

/// How much tighter than [`GAP_TOL`] and [`FEAS_TOL`] the interior point stops: its forces are
/// then balanced onto the original data and judged with their round-off bounded
/// (`Native::accepted`), which must still find them within `GAP_TOL`. The last iterations
/// converge superlinearly, so the margin costs about one.
const STOP_MARGIN: f64 = 0.125;
use sfc_core::DistributeError;

/// How often a step is halved when its point rounds onto a cone's boundary.
const BACKTRACKS: usize = 8;

/// The relative duality gaps (with the equilibrium residual as small, relative to the forces'
/// terms) at which the iteration hands its iterate to the active-set path: once the tight
/// blocks stand out from the others, Newton's method finishes in a few steps what the interior
/// point would take several iterations for.
const CROSSOVER: [f64; 3] = [1e-2, 1e-3, 1e-6];

/// The fraction of the way to the cone's boundary that a step goes.
const STEP_FRACTION: f64 = 0.99;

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

/// The start: `y = 0` and `s = e`, which is primal feasible and centred, and `z = zeta e` with
/// `zeta` the average size of the least-norm forces `A c` (the columns of `A` are orthonormal),
/// so that the forces start at the scale of the answer.
fn start(blocks: &mut Blocks, c: &V6) {
    let mut size = 0.0;
    each_block!(blocks, b => size += b.start(c));
    let zeta = (size / blocks.degree()).max(f64::MIN_POSITIVE);
    each_block!(blocks, b => b.centre(zeta));
}

/// The active-set path's answer from the iterate `x` and the blocks' slacks and multipliers.
pub(crate) fn cross(
    blocks: &Blocks,
    x: &V6,
    c: &V6,
    set: &mut ActiveSet,
) -> Option<super::active::Answer> {
    set.solve_from(x, &blocks.slacks(), &blocks.multipliers(), c)
}

fn norm(v: &V6) -> f64 {
    dot6(v, v).sqrt()
}

/// Iterates from `y` (and the blocks' `s`, `z`) on the normalized problem (`|c| = 1`, rows
/// scaled and rotated, coordinates from `rank` on held at zero) until a certificate holds, or,
/// with an active-set path, until the active set read off an iterate at one of the
/// [`CROSSOVER`] gaps gives a certified optimum. Returns how it ended and the iterations used.
pub(crate) fn iterate(
    blocks: &mut Blocks,
    y: &mut V6,
    c: &V6,
    metric: &Metric,
    goal: &Goal,
    warm: Option<f64>,
    mut crossover: Option<&mut ActiveSet>,
) -> (Result<End, DistributeError>, u32) {
    let mut crossed = 0;
    let nu = blocks.degree();
    let rank = metric.rank;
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
            start(blocks, c);
        }
    }
    let (mut alpha, mut dx) = (0.0, [0.0; 6]);
    let mut rows = Rows::default();
    let mut b = Vec::new();
    for it in 0..MAX_ITER {
        // The last step, then residuals, scaling, the Newton system's rows and right-hand sides.
        // A step whose point rounds onto a cone's boundary is shortened (back along the same
        // direction) until every block's scaling exists.
        let mut f = First::default();
        let mut taken = 0.0;
        for _ in 0..BACKTRACKS {
            f = First::default();
            rows.clear();
            for i in 0..6 {
                y[i] += (alpha - taken) * dx[i];
            }
            each_block!(blocks, b => b.first(alpha - taken, y, &mut f, &mut rows));
            taken = alpha;
            if f.interior {
                break;
            }
            alpha *= 0.5;
        }
        let rx: V6 = std::array::from_fn(|i| f.atz[i] - c[i]);
        // Whether the forces balance c to FEAS_TOL.
        let feasible =
            norm(&metric.wrench(&rx)) <= STOP_MARGIN * FEAS_TOL * (goal.wrench + f.terms);
        let x = *y;
        let cx = dot6(c, &x);
        let mu = f.sz / nu;

        // Certificates, each checked on the iterate itself. x is kept primal feasible, so its
        // loads are below 1 but for round-off; x / max(1, load) lies in the polar set, and its
        // objective bounds s from below. The largest load costs a pass, so it is measured only
        // when a certificate is in reach.
        let upper = f.ez;
        let stop_gap = STOP_MARGIN * GAP_TOL * upper;
        if cx >= goal.limit || (feasible && (upper - cx).abs() <= stop_gap) {
            let mut worst = f64::NEG_INFINITY;
            each_block!(blocks, b => worst = worst.max(b.load(&x)));
            let lower = cx / worst.max(1.0);
            // Infeasible: the bound reaches the amplification limit.
            if lower >= goal.limit {
                return (Ok(End::Infeasible(x.map(|v| v / worst.max(1.0)))), it);
            }
            // Optimal: the forces z balance c to FEAS_TOL, and their s is within GAP_TOL of the
            // bound, on either side (an s below it is a residual that x weighs).
            if feasible && (upper - lower).abs() <= stop_gap {
                return (Ok(End::Optimal), it);
            }
        }
        if let Some(set) = crossover.as_deref_mut()
            && crossed < CROSSOVER.len()
            && upper - cx <= CROSSOVER[crossed] * upper
            && norm(&metric.wrench(&rx)) <= CROSSOVER[crossed] * (goal.wrench + f.terms)
        {
            crossed += 1;
            if let Some(answer) = cross(blocks, &x, c, set)
                && certify(blocks, metric, goal, c, &answer)
            {
                return (Ok(End::Crossed(answer)), it);
            }
            set.forget();
        }
        if !f.interior {
            return (
                Err(failed(
                    "an iterate left the cone (round-off at its boundary)",
                )),
                it,
            );
        }
        let Some(newton) = Factor::new(&mut rows.a, rank) else {
            return (Err(failed("the Newton matrix is not finite")), it);
        };

        // Predictor (affine scaling): r1 = -r_x, b = W^-1 (s - r_z) = lambda - W^-1 r_z.
        b.clear();
        b.extend(rows.lambda.iter().zip(&rows.wrz).map(|(l, w)| l - w));
        let dx_a = newton.solve(&rows.a, &rx.map(|v| -v), &mut b);
        let mut p = Second::default();
        rows.pc.clear();
        let mut e = b.as_slice();
        each_block!(blocks, blk => {
            let (mine, rest) = e.split_at(blk.rows_count().min(e.len()));
            blk.second(&dx_a, mine, &mut p, &mut rows.pc);
            e = rest;
        });
        let alpha_aff = p.alpha.min(1.0);
        // Mehrotra's centring: sigma = (mu_aff / mu)^3.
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
        dx = newton.solve(&rows.a, &r1, &mut b);
        let mut t = Third::default();
        let mut e = b.as_slice();
        each_block!(blocks, blk => {
            let (mine, rest) = e.split_at(blk.rows_count().min(e.len()));
            blk.third(&dx, mine, &k, &mut t);
            e = rest;
        });
        alpha = (STEP_FRACTION * t.alpha).min(1.0);
        if !(alpha.is_finite() && dx.iter().all(|v| v.is_finite())) {
            return (Err(failed("the Newton direction is not finite")), it);
        }
    }
    (
        Err(DistributeError::NotConverged {
            method: "socp".to_string(),
            detail: format!("{MAX_ITER} interior-point iterations"),
        }),
        MAX_ITER,
    )
}
