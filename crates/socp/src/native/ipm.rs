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
//! reduces to `H dx = r1 + B^T y` with `H = sum B^T B` (6 x 6), solved once for the predictor
//! and once for the corrector; the corrector's residual `A^T dz` is refined against when the
//! Schur complement's round-off (large near the optimum, where `W` spans many decades) would
//! spoil the step.

use super::active::ActiveSet;
use super::block::{Corrector, First, PACKED, Packed, Second, Third};
use super::cone::dot6;
use super::{Blocks, End, FEAS_TOL, GAP_TOL, MAX_ITER, Metric, V6, certify, failed};
use sfc_core::DistributeError;

/// A Cholesky pivot below this fraction of its diagonal entry is round-off (see [`Newton::factor`]).
const PIVOT_FLOOR: f64 = 1e-14;

/// The most refinement steps of one corrector direction.
const REFINE_STEPS: usize = 3;

/// The corrector's first-row residual is refined while it exceeds this fraction of what the
/// step is to remove (`eta |r_x|`) ...
const REFINE_REL: f64 = 1e-2;

/// ... and this fraction of the terms it is made of (below it, round-off).
const REFINE_FLOOR: f64 = 1e-14;

/// How often a step is halved when its point rounds onto a cone's boundary.
const BACKTRACKS: usize = 8;

/// The relative duality gaps (with the equilibrium residual as small, relative to the forces'
/// terms) at which the iteration hands its iterate to the active-set path: once the tight
/// blocks stand out from the others, Newton's method finishes in a few steps what the interior
/// point would take several iterations for.
const CROSSOVER: [f64; 3] = [1e-2, 1e-3, 1e-6];

/// The fraction of the way to the cone's boundary that a step goes.
const STEP_FRACTION: f64 = 0.99;

/// The Cholesky factor of the 6 x 6 Newton matrix.
#[derive(Debug, Clone, Copy)]
struct Newton {
    l: [[f64; 6]; 6],
    inv_diag: V6,
}

impl Newton {
    /// Factors `h` (its lower triangle) by Cholesky. Coordinates from `rank` on are outside the
    /// rows' span (see `Metric`): their block of `h` is zero and is replaced by the identity,
    /// so their steps are zero. A pivot that cancels to round-off of its diagonal entry is
    /// raised to that round-off, so that the step in that direction is finite; the rule is
    /// relative to each diagonal entry, so it does not depend on how the variables are scaled.
    #[inline(never)]
    fn factor(packed: &Packed, rank: usize) -> Option<Self> {
        let mut h = [[0.0; 6]; 6];
        for (k, &(i, j)) in PACKED.iter().enumerate() {
            h[i][j] = packed[k];
            h[j][i] = packed[k];
        }
        for i in rank..6 {
            for j in 0..6 {
                h[i][j] = 0.0;
                h[j][i] = 0.0;
            }
            h[i][i] = 1.0;
        }
        if !h.iter().flatten().all(|v| v.is_finite()) {
            return None;
        }
        let dmax = (0..6).map(|i| h[i][i]).fold(0.0_f64, f64::max);
        if dmax.is_nan() || dmax <= 0.0 {
            return None;
        }
        let mut l = [[0.0; 6]; 6];
        let mut inv_diag = [0.0; 6];
        for j in 0..6 {
            let mut d = h[j][j];
            for k in 0..j {
                d -= l[j][k] * l[j][k];
            }
            let floor = PIVOT_FLOOR * h[j][j].max(f64::MIN_POSITIVE * dmax.max(1.0));
            let ljj = d.max(floor).sqrt();
            l[j][j] = ljj;
            inv_diag[j] = 1.0 / ljj;
            for i in j + 1..6 {
                let mut v = h[i][j];
                for k in 0..j {
                    v -= l[i][k] * l[j][k];
                }
                l[i][j] = v * inv_diag[j];
            }
        }
        Some(Newton { l, inv_diag })
    }

    /// `H x = b`.
    #[inline(never)]
    fn solve(&self, b: &V6) -> V6 {
        let mut y = *b;
        for i in 0..6 {
            for k in 0..i {
                y[i] -= self.l[i][k] * y[k];
            }
            y[i] *= self.inv_diag[i];
        }
        for i in (0..6).rev() {
            for k in i + 1..6 {
                y[i] -= self.l[k][i] * y[k];
            }
            y[i] *= self.inv_diag[i];
        }
        y
    }
}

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

fn axpy(a: f64, x: &V6, y: &V6) -> V6 {
    std::array::from_fn(|i| a * x[i] + y[i])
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
    // Whether the last iterate's forces balanced c to FEAS_TOL.
    let mut feasible = false;
    for it in 0..MAX_ITER {
        // The last step, then residuals, scaling, the Newton matrix and right-hand sides. A step
        // whose point rounds onto a cone's boundary is shortened (back along the same direction)
        // until every block's scaling exists, and so is one that unbalances forces that were
        // balanced to FEAS_TOL: near a degenerate optimum the Schur complement is so ill
        // conditioned that a full step's direction can be wrong by more than the residual left,
        // and the iterate then stalled at a cone's boundary (two antipodal fingers of mu = 0.008,
        // hard case 72544).
        let mut f = First::default();
        let mut taken = 0.0;
        let mut rx = [0.0; 6];
        let was_feasible = feasible;
        for _ in 0..BACKTRACKS {
            f = First::default();
            for i in 0..6 {
                y[i] += (alpha - taken) * dx[i];
            }
            each_block!(blocks, b => b.first(alpha - taken, y, &mut f));
            taken = alpha;
            rx = std::array::from_fn(|i| f.atz[i] - c[i]);
            feasible = norm(&metric.wrench(&rx)) <= FEAS_TOL * (goal.wrench + f.terms);
            if f.interior && (feasible || !was_feasible) {
                break;
            }
            alpha *= 0.5;
        }
        let x = *y;
        let cx = dot6(c, &x);
        let mu = f.sz / nu;

        // Certificates, each checked on the iterate itself. x is kept primal feasible, so its
        // loads are below 1 but for round-off; x / max(1, load) lies in the polar set, and its
        // objective bounds s from below. The largest load costs a pass, so it is measured only
        // when a certificate is in reach.
        let upper = f.ez;
        if cx >= goal.limit || (feasible && upper - cx <= GAP_TOL * upper) {
            let mut worst = f64::NEG_INFINITY;
            each_block!(blocks, b => worst = worst.max(b.load(&x)));
            let lower = cx / worst.max(1.0);
            // Infeasible: the bound reaches the amplification limit.
            if lower >= goal.limit {
                return (Ok(End::Infeasible(x.map(|v| v / worst.max(1.0)))), it);
            }
            // Optimal: the forces z balance c to FEAS_TOL, and their s is within GAP_TOL of it.
            if feasible && upper - lower <= GAP_TOL * upper {
                return (Ok(End::Optimal { lower }), it);
            }
        }
        if let Some(set) = crossover.as_deref_mut()
            && crossed < CROSSOVER.len()
            && upper - cx <= CROSSOVER[crossed] * upper
            && norm(&metric.wrench(&rx)) <= CROSSOVER[crossed] * (goal.wrench + f.terms)
        {
            crossed += 1;
            if let Some(answer) = cross(blocks, &x, c, set)
                && let Some(lower) = certify(blocks, metric, goal, c, &answer)
            {
                return (Ok(End::Crossed { answer, lower }), it);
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
        let Some(newton) = Newton::factor(&f.h, rank) else {
            return (Err(failed("the Newton matrix is not finite")), it);
        };

        // Predictor (affine scaling): H dx = -r_x + A^T V^-1 (s - r_z), A^T V^-1 s = A^T z.
        let g: V6 = std::array::from_fn(|i| -rx[i] + f.atz[i] - f.rz[i]);
        let dx_a = newton.solve(&g);
        let mut p = Second::default();
        each_block!(blocks, b => b.second(&dx_a, &mut p));
        let alpha_aff = p.alpha.min(1.0);
        // Mehrotra's centring: sigma = (mu_aff / mu)^3.
        let mu_aff = (f.sz + alpha_aff * p.lin + alpha_aff * alpha_aff * p.quad) / nu;
        let sigma = (mu_aff / mu).clamp(0.0, 1.0).powi(3);

        // Corrector: H dx = -eta r_x + A^T V^-1 (-eta r_z + s + W (pc - sigma mu (lambda \ e))).
        let k = Corrector {
            eta: 1.0 - sigma,
            sigma_mu: sigma * mu,
        };
        let r1: V6 = rx.map(|v| -k.eta * v);
        let g: V6 = std::array::from_fn(|i| {
            r1[i] - k.eta * f.rz[i] + f.atz[i] + p.pc[i] - k.sigma_mu * f.ql[i]
        });
        dx = newton.solve(&g);
        let mut t = Third::default();
        each_block!(blocks, b => b.third(&dx, &k, &mut t));
        // Refinement against the first row, A^T dz = r1, while it helps: a correction that
        // makes the residual larger (the Schur complement's round-off exceeds what it corrects)
        // is taken back.
        let mut last = f64::INFINITY;
        let mut previous = dx;
        for _ in 0..=REFINE_STEPS {
            let res: V6 = std::array::from_fn(|i| r1[i] - t.atdz[i]);
            let r = norm(&res);
            if r > last {
                dx = previous;
                t = Third::default();
                each_block!(blocks, b => b.third(&dx, &k, &mut t));
                break;
            }
            if r <= REFINE_REL * norm(&r1) || r <= REFINE_FLOOR * t.atdz_terms {
                break;
            }
            last = r;
            previous = dx;
            dx = axpy(1.0, &newton.solve(&res), &dx);
            t = Third::default();
            each_block!(blocks, b => b.third(&dx, &k, &mut t));
        }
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
