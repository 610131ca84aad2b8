//! The second solver of LP (24)'s pair: the two-phase primal simplex on the 1-norm LP
//! `min 1^T lambda, W lambda = c, lambda >= 0` (the dual of (24)), the solve of large grasps
//! (from [`super::PRIMAL_COLD_MIN`] columns), cold or from the last optimum's basis. Its optimal basis is a vertex of `Q*`, handed to
//! the active-set walk of `mod.rs` as its state.
//!
//! A pivot: the simplex multipliers `v = B^-T c_B`; pricing ([`Pricing`]: the candidates of the
//! last pass re-priced first, then one cache-sized segment of `W` per pass); the ratio test over
//! the six basic variables ([`leaving`]); the product-form update of `B^-1`, refactored every
//! `REFACTOR_EVERY` updates. At the end of phase 1 the artificials at level zero are driven out
//! of the basis ([`PolarLp::drive_out_artificials`]).

use super::{LpError, Outcome, PolarLp, REFACTOR_EVERY, V6, dot, norm};

/// Basis index of the first artificial column of [`PolarLp::primal`].
const ARTIFICIAL: usize = usize::MAX - 8;

/// Candidates kept per pricing pass (multiple pricing).
const CANDIDATES: usize = 16;

/// Columns per pricing segment: about 192 KiB of `W`, measured best of 2048..16384 at
/// `ml = 10^5`.
const SEGMENT: usize = 4096;

/// How far (in column index) from a basic column [`Pricing::local`] looks.
const NEIGHBOURS: usize = 32;

/// Reduced costs (relative to the costs 1) below this are zero.
const RC_TOL: f64 = 1e-9;

/// `out_j = w_j^T v` for the columns `range`: the pricing pass, six multiply-adds per column.
fn price_pass(rows: &[Vec<f64>; 6], v: &V6, out: &mut [f64], range: std::ops::Range<usize>) {
    let (lo, hi) = (range.start, range.end.min(out.len()).min(rows[0].len()));
    let n = hi.saturating_sub(lo);
    let (r0, r1, r2) = (&rows[0][lo..hi], &rows[1][lo..hi], &rows[2][lo..hi]);
    let (r3, r4, r5) = (&rows[3][lo..hi], &rows[4][lo..hi], &rows[5][lo..hi]);
    let out = &mut out[lo..hi];
    for i in 0..n {
        out[i] =
            r0[i] * v[0] + r1[i] * v[1] + r2[i] * v[2] + r3[i] * v[3] + r4[i] * v[4] + r5[i] * v[5];
    }
}

/// Partial pricing's state: the candidates of the last pass, the next segment, and how many
/// segments in a row had no candidate (optimality needs a sweep of all of them under one `v`).
struct Pricing {
    cand: Vec<usize>,
    segments: usize,
    seg_len: usize,
    segment: usize,
    clean: usize,
}

impl Pricing {
    fn new(n: usize) -> Self {
        let segments = n.div_ceil(SEGMENT).max(1);
        Pricing {
            cand: Vec::with_capacity(CANDIDATES),
            segments,
            seg_len: n.div_ceil(segments),
            segment: 0,
            clean: 0,
        }
    }

    /// Starts over (a new phase, or Bland's rule from the first segment).
    fn restart(&mut self) {
        self.cand.clear();
        self.clean = 0;
    }

    /// The best improving column among the neighbours of the basic columns (indices within
    /// [`NEIGHBOURS`] of one): the primitive wrenches of a contact are stored ring by ring,
    /// so these are the basic edges' neighbours on their rings, where the optimum moves first
    /// when the wrench changes a little. Pricing them costs a few hundred columns where a
    /// segment costs [`SEGMENT`].
    fn local(lp: &mut PolarLp, v: &V6, threshold: f64, basis: &[usize; 6]) -> Option<(usize, f64)> {
        let n = lp.len();
        let mut best: Option<(usize, f64)> = None;
        for &b in basis.iter().filter(|&&b| b < n) {
            let (lo, hi) = (b.saturating_sub(NEIGHBOURS), (b + NEIGHBOURS + 1).min(n));
            price_pass(&lp.rows, v, &mut lp.steps, lo..hi);
            lp.work += (hi - lo) as u64;
            for j in lo..hi {
                let price = lp.steps[j];
                if price > threshold && best.is_none_or(|(_, e)| price > e) && !basis.contains(&j) {
                    best = Some((j, price));
                }
            }
        }
        best
    }

    /// The entering column and its price `w_j^T v` (above `threshold`, not in `basis`), or
    /// `None` when a sweep of every segment finds none (optimal for this phase). Bland's rule
    /// takes the lowest-index improving column instead of the best.
    fn entering(
        &mut self,
        lp: &mut PolarLp,
        v: &V6,
        threshold: f64,
        basis: &[usize; 6],
        bland: bool,
    ) -> Option<(usize, f64)> {
        let mut entering: Option<(usize, f64)> = None;
        if !bland {
            for &j in &self.cand {
                let b = dot(&lp.column(j), v);
                if b > threshold && entering.is_none_or(|(_, e)| b > e) && !basis.contains(&j) {
                    entering = Some((j, b));
                }
            }
        }
        let n = lp.len();
        if entering.is_none() && !bland {
            entering = Self::local(lp, v, threshold, basis);
        }
        while entering.is_none() && self.clean < self.segments {
            let lo = self.segment * self.seg_len;
            let hi = (lo + self.seg_len).min(n);
            price_pass(&lp.rows, v, &mut lp.steps, lo..hi);
            lp.passes += 1;
            lp.work += (hi - lo) as u64;
            self.segment = (self.segment + 1) % self.segments;
            self.cand.clear();
            let steps = &lp.steps;
            let mut worst = threshold;
            for j in lo..hi {
                let b = steps[j];
                if b > threshold && !basis.contains(&j) {
                    if bland {
                        self.cand.push(j);
                        break;
                    }
                    if self.cand.len() < CANDIDATES {
                        self.cand.push(j);
                        if self.cand.len() == CANDIDATES {
                            worst = self
                                .cand
                                .iter()
                                .map(|&k| steps[k])
                                .fold(f64::INFINITY, f64::min);
                        }
                    } else if b > worst {
                        let (pos, _) = self
                            .cand
                            .iter()
                            .enumerate()
                            .map(|(p, &k)| (p, steps[k]))
                            .fold((0, f64::INFINITY), |m, x| if x.1 < m.1 { x } else { m });
                        self.cand[pos] = j;
                        worst = self
                            .cand
                            .iter()
                            .map(|&k| steps[k])
                            .fold(f64::INFINITY, f64::min);
                    }
                }
            }
            entering = self.cand.iter().map(|&j| (j, steps[j])).fold(
                None,
                |m: Option<(usize, f64)>, x| match m {
                    Some(best) if best.1 >= x.1 => Some(best),
                    _ => Some(x),
                },
            );
            if entering.is_none() {
                self.clean += 1;
            }
        }
        entering
    }
}

/// The ratio test over the basis for the entering column's `alpha = B^-1 w`: the basic
/// variable that reaches zero first and the step `theta`; ties within round-off go to the
/// largest `alpha` (Bland: the lowest basis index). `None` if nothing blocks.
fn leaving(alpha: &V6, lam: &V6, basis: &[usize; 6], bland: bool) -> Option<(usize, f64)> {
    let amax = alpha.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    let mut leave: Option<(usize, f64)> = None;
    for i in 0..6 {
        if alpha[i] > 1e-9 * amax {
            let t = lam[i].max(0.0) / alpha[i];
            leave = match leave {
                None => Some((i, t)),
                Some((_, tb)) if t < tb - 1e-15 * tb.abs() => Some((i, t)),
                Some((b, tb)) if t <= tb + 1e-15 * tb.abs() => {
                    let better = if bland {
                        basis[i] < basis[b]
                    } else {
                        alpha[i] > alpha[b]
                    };
                    if better { Some((i, t)) } else { Some((b, tb)) }
                }
                keep => keep,
            };
        }
    }
    leave
}

impl PolarLp {
    /// A column of the basis of [`PolarLp::primal`]: a real column, or artificial `i`
    /// (`artificial[i]`).
    fn basis_column(&self, idx: usize, artificial: &[V6; 6]) -> V6 {
        if idx >= ARTIFICIAL {
            artificial[idx - ARTIFICIAL]
        } else {
            self.column(idx)
        }
    }

    /// The primal simplex on the 1-norm LP `min 1^T lambda, W lambda = c, lambda >= 0` (the dual
    /// of (24)), the solve of large grasps: cold from the basis of six artificial columns
    /// `sign(c_i) e_i`, or warm from the last optimum's basis (`warm`, which needs one: `k = 6`
    /// with `B^-1` known). Warm, the basic columns whose `lambda = B^-1 c` is negative are
    /// replaced by artificial ones, their negatives, which carry `-lambda_i > 0`: the basis is
    /// feasible at once, phase 1 drives out only those, and along a trajectory few pivots
    /// remain, each pricing one segment rather than running a ratio test over every column.
    ///
    /// Each pivot prices one segment of the columns in a vectorized pass of `w_j^T v` (no
    /// division) and keeps the [`CANDIDATES`] best reduced costs; minor pivots re-price only
    /// those until none is left (multiple pricing), so a pass over `W` serves several pivots. The
    /// ratio test runs over the six basic variables. At the optimum the basis is a vertex `u = B^-T 1` of `Q*` with
    /// `lambda >= 0`, the state the warm start continues from.
    ///
    /// Returns `None` (and the caller starts over cold, or walks from `u = 0`) when an artificial
    /// column cannot leave the basis (`W` of rank below 6) or the numbers look doubtful.
    pub(super) fn primal(&mut self, c: &V6, warm: bool) -> Result<Option<Outcome>, LpError> {
        let n = self.len();
        let mut basis = [0usize; 6];
        let mut lam = [0.0; 6];
        let mut artificial = [[0.0; 6]; 6];
        let mut updates = 0u32;
        if warm {
            basis = self.active;
            updates = self.updates;
            lam = std::array::from_fn(|i| dot(&self.binv[i], c));
            for i in 0..6 {
                if lam[i] < 0.0 {
                    artificial[i] = self.column(basis[i]).map(|x| -x);
                    basis[i] = ARTIFICIAL + i;
                    lam[i] = -lam[i];
                    self.binv[i] = self.binv[i].map(|x| -x);
                }
            }
        } else {
            for i in 0..6 {
                let sign = if c[i] < 0.0 { -1.0 } else { 1.0 };
                basis[i] = ARTIFICIAL + i;
                lam[i] = c[i].abs();
                artificial[i][i] = sign;
                self.binv[i] = [0.0; 6];
                self.binv[i][i] = sign;
            }
        }
        let cabs: f64 = c.iter().map(|x| x.abs()).sum();
        self.phase1_infeasible = false;
        let mut phase = if basis.iter().any(|&b| b >= ARTIFICIAL) {
            1
        } else {
            2
        };
        let mut degenerate = 0u32;
        let mut pricing = Pricing::new(n);
        self.steps.resize(n, 0.0);
        loop {
            if self.pivots > self.settings.max_pivots {
                return Err(LpError::PivotLimit(self.settings.max_pivots));
            }
            let bland = degenerate >= self.settings.bland_after;
            if bland {
                // Bland's rule enters the lowest-index improving column of all of W: the sweep
                // starts at the first segment (from wherever partial pricing had got to, a cycle
                // of degenerate pivots survived: the suite's seed 3 at J = 256, K = 32).
                pricing.segment = 0;
                pricing.cand.clear();
            }
            // v = B^-T c_B: phase 1 costs 1 on artificials, phase 2 costs 1 on real columns.
            let cost = |idx: usize| -> f64 {
                match (phase, idx >= ARTIFICIAL) {
                    (1, true) | (2, false) => 1.0,
                    _ => 0.0,
                }
            };
            let mut v = [0.0; 6];
            for i in 0..6 {
                let cb = cost(basis[i]);
                if cb != 0.0 {
                    for r in 0..6 {
                        v[r] += cb * self.binv[i][r];
                    }
                }
            }
            let real_cost = if phase == 1 { 0.0 } else { 1.0 };
            // Reduced costs below round-off of w_j^T v are zero; basic columns never enter (with
            // |v| near 1e10 a basic column priced 1e-9 above its cost and the simplex pivoted it
            // in for itself until the pivot limit: robustness soak, seed 13092).
            let threshold = real_cost + RC_TOL.max(1e-13 * self.wmax * norm(&v));
            let Some((q, _)) = pricing.entering(self, &v, threshold, &basis, bland) else {
                if phase == 2 {
                    break;
                }
                // End of phase 1: infeasible if the artificials still carry the wrench.
                let art: f64 = (0..6)
                    .filter(|&i| basis[i] >= ARTIFICIAL)
                    .map(|i| lam[i])
                    .sum();
                if art > 1e-9 * cabs {
                    // Cold, the 1-norm LP is infeasible; warm, the cold start decides it.
                    self.phase1_infeasible = !warm;
                    return Ok(None);
                }
                if !self.drive_out_artificials(&mut basis, &mut lam) {
                    return Ok(None);
                }
                phase = 2;
                pricing.restart();
                continue;
            };
            let w = self.column(q);
            let alpha: V6 = std::array::from_fn(|r| dot(&self.binv[r], &w));
            let Some((p, theta)) = leaving(&alpha, &lam, &basis, bland) else {
                return Ok(None);
            };
            for i in 0..6 {
                lam[i] -= theta * alpha[i];
            }
            lam[p] = theta;
            self.pivot_basis(p, &alpha);
            basis[p] = q;
            pricing.cand.retain(|&j| j != q);
            pricing.clean = 0;
            degenerate = if theta == 0.0 { degenerate + 1 } else { 0 };
            self.pivots += 1;
            updates += 1;
            if updates >= REFACTOR_EVERY {
                let b =
                    nalgebra::Matrix6::from_fn(|r, i| self.basis_column(basis[i], &artificial)[r]);
                let inv = b.try_inverse().ok_or(LpError::Dependent)?;
                self.binv = std::array::from_fn(|i| std::array::from_fn(|r| inv[(i, r)]));
                lam = std::array::from_fn(|i| dot(&self.binv[i], c));
                updates = 0;
            }
            if phase == 1 && basis.iter().all(|&b| b < ARTIFICIAL) {
                // Every artificial has left: phase 1's objective is 0, its optimum, with no
                // sweep of the columns to prove it.
                phase = 2;
                pricing.restart();
            }
        }
        // Optimal: the basis is a vertex of Q*.
        self.active = basis;
        self.k = 6;
        self.binv_valid = true;
        self.updates = updates;
        let mut u = [0.0; 6];
        for i in 0..6 {
            for r in 0..6 {
                u[r] += self.binv[i][r];
            }
        }
        self.u = u;
        // Hand over only a clean answer: recompute lambda from B^-1 and check its sign.
        let lambda: V6 = std::array::from_fn(|i| dot(&self.binv[i], c));
        let total: f64 = lambda.iter().map(|l| l.abs()).sum();
        if lambda
            .iter()
            .any(|&l| l < -self.settings.multiplier_tol * total)
        {
            return Ok(None);
        }
        self.lambda = lambda.map(|l| l.max(0.0));
        self.face_valid = false;
        Ok(Some(Outcome::Optimal))
    }

    /// The end of phase 1 with the artificials at level zero: each leaves the basis for the
    /// real column with the largest `|B^-1 row . w_j|` (one full pass per artificial). `false`
    /// if one cannot leave (`W` of rank below 6).
    fn drive_out_artificials(&mut self, basis: &mut [usize; 6], lam: &mut V6) -> bool {
        let n = self.len();
        for i in 0..6 {
            if basis[i] < ARTIFICIAL {
                continue;
            }
            let rho = self.binv[i];
            price_pass(&self.rows, &rho, &mut self.steps, 0..n);
            self.passes += 1;
            self.work += n as u64;
            let best = self
                .steps
                .iter()
                .enumerate()
                .filter(|(j, _)| !basis.contains(j))
                .fold(None, |m: Option<(usize, f64)>, (j, &x)| match m {
                    Some(b) if b.1 >= x.abs() => Some(b),
                    _ => Some((j, x.abs())),
                });
            match best {
                Some((j, a)) if a > 1e-9 * self.wmax => {
                    let w = self.column(j);
                    let alpha: V6 = std::array::from_fn(|r| dot(&self.binv[r], &w));
                    self.pivot_basis(i, &alpha);
                    basis[i] = j;
                    lam[i] = 0.0;
                    self.pivots += 1;
                }
                _ => return false,
            }
        }
        true
    }
}
