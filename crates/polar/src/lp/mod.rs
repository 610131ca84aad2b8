//! A solver for LP (24), written for its shape: 6 free variables, `ml` constraints.
//!
//! ```text
//! maximize  c^T u   subject to   w_j^T u <= 1   (j = 1..ml),      c = -w_ext
//! ```
//!
//! # Why an active-set simplex on the polar LP, not a revised simplex on the 1-norm LP
//!
//! The 1-norm LP `min 1^T lambda, W lambda = c, lambda >= 0` needs a phase 1 with artificial
//! variables, since no basis is known to be feasible. The polar LP (24) has a feasible point for
//! free: `u = 0` satisfies every constraint strictly, because the right-hand sides are all 1. So
//! this solver walks in `u`-space, keeping a set `A` of at most 6 linearly independent tight
//! constraints (a vertex of `Q*` when `|A| = 6`, a face of it otherwise):
//!
//! - **Move**: `d` is the projection of `c` onto the complement of `span{w_a : a in A}`. If `d != 0`,
//!   go along `d` (the objective grows at rate `|d|^2`) until a constraint blocks (the ratio test,
//!   one pass over the columns); add it to `A`. If none blocks, (24) is unbounded: `-w_ext` is not a
//!   nonnegative combination of the primitive wrenches and **cannot be balanced** (principle (i)).
//! - **Price**: if `d = 0`, `c = W_A lambda_A`. If `lambda_A >= 0` the point is optimal (KKT) and
//!   `lambda_A` solves the 1-norm LP, its dual. Otherwise drop the constraint with the most
//!   negative multiplier, which opens an ascent direction, and move again.
//!
//! With `|A| = 6` this is exactly the simplex method on (24) (equivalently, the dual simplex on the
//! 1-norm LP). **Phase 1** is the walk from `u = 0`: at most 6 moves reach a vertex, and a grasp
//! whose `W` has rank below 6 simply never fills `A` (no artificial variables, no redundant rows).
//!
//! **Cold starts** come in two kinds, both without information from earlier wrenches:
//! - small grasps (below [`PRIMAL_COLD_MIN`] columns) keep a few vertices of `Q*` computed once
//!   per grasp ([`PolarLp::prepare_starts`]) and start at the one with the best objective, a few
//!   pivots from the optimum (without them, [`PolarLp::reset`] then phase 1 from `u = 0`);
//! - large grasps run the primal simplex on the 1-norm LP from an artificial basis
//!   (`PolarLp::primal`, private), which prices one cache-sized segment of `W` per pivot
//!   instead of a ratio test over all of it, and hand its optimal basis to the walk above.
//!
//! **Warm start**: `Q*` depends on the grasp only, so the last point `u` and its set `A` stay
//! feasible for every new `c`; along a trajectory the next solve starts there and usually needs no
//! pass over the columns at all (one 6x6 triangular solve shows that `A` is still optimal). On
//! large grasps the walk's ratio test over every column per pivot costs more than the primal
//! simplex's pricing of one segment, so there the warm start is the primal simplex from the last
//! optimum's basis, its columns of negative multiplier swapped for artificial ones.
//!
//! **Anti-cycling**: ties in the ratio test go to the largest `w_j^T d` (the numerically safest
//! pivot); after [`Settings::bland_after`] consecutive degenerate moves (zero step), both choices
//! switch to Bland's rule (the lowest column index), which cannot cycle; a pivot limit stops the
//! solve with an error if anything else goes wrong.
//!
//! **Scale**: rows are scaled once so that forces (N) and moments (N mm) weigh alike: moment rows
//! are divided by a characteristic length `L` of the grasp. The multipliers `lambda` do not change
//! under row scaling, and the scaled problem is the same in any unit of length. All tolerances
//! below are relative to the scaled problem's magnitudes.

use thiserror::Error;

mod primal;

/// A 6-vector: a scaled wrench or a point of `u`-space.
pub type V6 = [f64; 6];

#[inline(always)]
fn dot(a: &V6, b: &V6) -> f64 {
    (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]) + (a[4] * b[4] + a[5] * b[5])
}

#[inline(always)]
fn norm(a: &V6) -> f64 {
    dot(a, a).sqrt()
}

/// Tolerances and limits of the solver, each relative to the problem's scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Stop with an error after this many changes of the active set in one solve.
    pub max_pivots: u64,
    /// Consecutive degenerate moves after which Bland's rule takes over.
    pub bland_after: u32,
    /// `c` counts as lying in `span(W_A)` when `|d| <= direction_tol * |c|`.
    pub direction_tol: f64,
    /// A constraint blocks a move only if `w_j^T d > pivot_tol * max_j |w_j| * |d|`.
    pub pivot_tol: f64,
    /// Harris' tolerance on slacks: constraints whose step is within
    /// `(slack + slack_tol) / (w_j^T d)` of the least tie, and the largest pivot among them wins.
    pub slack_tol: f64,
    /// A multiplier counts as nonnegative if `lambda_a >= -multiplier_tol * sum |lambda|`.
    pub multiplier_tol: f64,
    /// Step 3: `w_j` lies on `H` if `1 - w_j^T u_b <= max(face_tol, 1e-13 max_j |w_j| |u_b|)`:
    /// `face_tol` of the right-hand side 1, widened only to the round-off of `w_j^T u_b`. (Scaling
    /// `face_tol` itself by `|w| |u_b|` let columns 1e-4 below `H` into the face when `|u_b|` was
    /// large, and `s` grew by as much: robustness proptest, seed 992212942.)
    pub face_tol: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_pivots: 100_000,
            bland_after: 30,
            direction_tol: 1e-11,
            pivot_tol: 1e-9,
            slack_tol: 1e-12,
            multiplier_tol: 1e-11,
            face_tol: 1e-9,
        }
    }
}

/// An invalid [`Settings`] value.
#[derive(Debug, Clone, PartialEq, Error)]
#[error(
    "invalid solver setting `{field}`: {value} (tolerances must be finite and in (0, 1), limits at least 1)"
)]
pub struct SettingsError {
    /// The setting's name.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
}

impl Settings {
    /// Checks every setting once, at construction of a solver.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let tols = [
            ("direction_tol", self.direction_tol),
            ("pivot_tol", self.pivot_tol),
            ("slack_tol", self.slack_tol),
            ("multiplier_tol", self.multiplier_tol),
            ("face_tol", self.face_tol),
        ];
        for (field, value) in tols {
            if !(value.is_finite() && value > 0.0 && value < 1.0) {
                return Err(SettingsError { field, value });
            }
        }
        if self.max_pivots < 1 {
            return Err(SettingsError {
                field: "max_pivots",
                value: self.max_pivots as f64,
            });
        }
        if self.bland_after < 1 {
            return Err(SettingsError {
                field: "bland_after",
                value: f64::from(self.bland_after),
            });
        }
        Ok(())
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Optimal: the active set and its multipliers describe `u_b` and a nonnegative `lambda`.
    Optimal,
    /// (24) is unbounded: the wrench cannot be balanced.
    Unbounded,
}

/// The vectorized first pass of the ratio test: for every column, `pivot_j = w_j^T d` and
/// `step_j = max(0, 1 - w_j^T u) / pivot_j` (infinite unless `pivot_j > threshold`); returns
/// Harris' bound `min_j (max(0, 1 - w_j^T u) + delta) / pivot_j`. Branch-free over slices of one
/// length, so the compiler vectorizes it.
fn ratio_pass(
    rows: &[Vec<f64>; 6],
    d: &V6,
    u: &V6,
    threshold: f64,
    delta: f64,
    steps: &mut [f64],
    pivots: &mut [f64],
) -> f64 {
    let n = steps.len().min(pivots.len()).min(rows[0].len());
    let (r0, r1, r2) = (&rows[0][..n], &rows[1][..n], &rows[2][..n]);
    let (r3, r4, r5) = (&rows[3][..n], &rows[4][..n], &rows[5][..n]);
    let (steps, pivots) = (&mut steps[..n], &mut pivots[..n]);
    // Two simple loops rather than one clever one: each is a straight stream that the compiler
    // turns into vector code.
    for i in 0..n {
        pivots[i] =
            r0[i] * d[0] + r1[i] * d[1] + r2[i] * d[2] + r3[i] * d[3] + r4[i] * d[4] + r5[i] * d[5];
        let b =
            r0[i] * u[0] + r1[i] * u[1] + r2[i] * u[2] + r3[i] * u[3] + r4[i] * u[4] + r5[i] * u[5];
        let slack = 1.0 - b;
        steps[i] = if slack > 0.0 { slack } else { 0.0 };
    }
    const LANES: usize = 8;
    let mut acc = [f64::INFINITY; LANES];
    let mut s_chunks = steps.chunks_exact_mut(LANES);
    let mut p_chunks = pivots.chunks_exact(LANES);
    for (sc, pc) in (&mut s_chunks).zip(&mut p_chunks) {
        for l in 0..LANES {
            let a = pc[l];
            let ok = a > threshold;
            let a_safe = if ok { a } else { 1.0 };
            let slack = sc[l];
            let h = if ok {
                (slack + delta) / a_safe
            } else {
                f64::INFINITY
            };
            sc[l] = if ok { slack / a_safe } else { f64::INFINITY };
            acc[l] = if h < acc[l] { h } else { acc[l] };
        }
    }
    let mut tmax = acc
        .iter()
        .fold(f64::INFINITY, |m, x| if *x < m { *x } else { m });
    for (sl, &a) in s_chunks
        .into_remainder()
        .iter_mut()
        .zip(p_chunks.remainder())
    {
        if a > threshold {
            tmax = tmax.min((*sl + delta) / a);
            *sl /= a;
        } else {
            *sl = f64::INFINITY;
        }
    }
    tmax
}

/// From this many columns on, solves run `PolarLp::primal` (cold, or warm from the last
/// basis); below it a walk from a saved start vertex (or from `u = 0`, or the last optimum) is
/// faster (measured on the bench family: the
/// phase-1 walk and the primal simplex cross between 1 000 and 4 000 columns).
pub const PRIMAL_COLD_MIN: usize = 2048;

/// What one pivot at a vertex did.
enum VertexStep {
    Optimal,
    Unbounded,
    Moved { degenerate: bool },
}

/// The solver failed (it never does on well-posed input; the limit is a safety net).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LpError {
    /// More than [`Settings::max_pivots`] active-set changes.
    #[error("pivot limit {0} reached")]
    PivotLimit(u64),
    /// A blocking column turned out dependent on the active set (a tolerance is too loose).
    #[error("lost linear independence of the active set")]
    Dependent,
}

/// The LP (24) of one grasp, with its warm-start state.
#[derive(Debug, Clone)]
pub struct PolarLp {
    /// The scaled columns, structure of arrays: `rows[r][j]` is entry `r` of column `j`, so a pass
    /// over the columns is six contiguous streams that vectorize.
    rows: [Vec<f64>; 6],
    scale: V6,
    wmax: f64,
    settings: Settings,
    u: V6,
    active: [usize; 6],
    k: usize,
    q: [V6; 6],
    /// `r[i][j]`: entry `(i, j)` of the upper-triangular `R`, `W_A = Q R`.
    r: [[f64; 6]; 6],
    lambda: [f64; 6],
    /// At a vertex (`k = 6`): `B^-1`, the inverse of the matrix of active columns (row `i` belongs
    /// to `active[i]`), updated in product form at each swap and refactored periodically.
    binv: [V6; 6],
    binv_valid: bool,
    updates: u32,
    face: Vec<usize>,
    face_valid: bool,
    /// `max_j w_j^T u - 1` over all columns, computed with the face (Step 3's pass).
    violation: f64,
    /// The columns with `w_j^T u >= 1 - sfc_core::gradient::TIGHT`, counted in the same pass.
    near: usize,
    /// Solves whose walk ended at an infeasible `u` and were repaired by the primal simplex.
    repairs: u64,
    /// Ratio-test buffers (step and pivot per column), reused between passes.
    steps: Vec<f64>,
    pivots_buf: Vec<f64>,
    pivots: u64,
    passes: u64,
    /// Columns visited by the passes of the last solve (the cost a warm and a cold start are
    /// compared by).
    work: u64,
    fallbacks: u64,
    /// Whether the last cold [`PolarLp::primal`] ended phase 1 with the artificials carrying `c`.
    phase1_infeasible: bool,
    /// The direction of the ray that proved the last solve [`Outcome::Unbounded`], where the
    /// active-set walk found it ([`PolarLp::ray`]).
    ray: Option<V6>,
    /// Vertices of `Q*` computed once per grasp ([`PolarLp::prepare_starts`]); a cold solve
    /// starts at the one with the best objective.
    starts: Vec<Start>,
}

/// A saved vertex of `Q*`: the point, its active columns and `B^-1`.
#[derive(Debug, Clone)]
struct Start {
    u: V6,
    active: [usize; 6],
    binv: [V6; 6],
}

/// Product-form updates of `B^-1` between refactorizations.
const REFACTOR_EVERY: u32 = 32;

impl PolarLp {
    /// The LP for the primitive wrenches `columns` (N, N mm), moment rows divided by the grasp's
    /// characteristic `length` (mm; see [`sfc_core::characteristic_length`]).
    ///
    /// The length must come from the geometry, not from the moments themselves: contacts whose
    /// normals all pass through the origin have moments that are pure round-off, and scaling
    /// those up would turn noise into data.
    pub fn new(columns: &[V6], length: f64, settings: Settings) -> Result<Self, SettingsError> {
        settings.validate()?;
        let length = if length.is_finite() && length > 0.0 {
            length
        } else {
            1.0
        };
        let inv = 1.0 / length;
        let scale = [1.0, 1.0, 1.0, inv, inv, inv];
        let rows: [Vec<f64>; 6] =
            std::array::from_fn(|r| columns.iter().map(|w| w[r] * scale[r]).collect());
        let wmax = columns
            .iter()
            .map(|w| norm(&std::array::from_fn(|i| w[i] * scale[i])))
            .fold(0.0, f64::max);
        Ok(PolarLp {
            rows,
            scale,
            wmax,
            settings,
            u: [0.0; 6],
            active: [0; 6],
            k: 0,
            q: [[0.0; 6]; 6],
            r: [[0.0; 6]; 6],
            lambda: [0.0; 6],
            binv: [[0.0; 6]; 6],
            binv_valid: false,
            updates: 0,
            face: Vec::new(),
            face_valid: false,
            violation: 0.0,
            near: 0,
            repairs: 0,
            steps: Vec::new(),
            pivots_buf: Vec::new(),
            pivots: 0,
            passes: 0,
            work: 0,
            fallbacks: 0,
            ray: None,
            phase1_infeasible: false,
            starts: Vec::new(),
        })
    }

    /// Forgets the warm start: the next solve begins at the best saved start vertex if the grasp
    /// has some ([`PolarLp::prepare_starts`]), else by phase 1 from `u = 0` (or the primal simplex
    /// on large grasps).
    pub fn reset(&mut self) {
        self.u = [0.0; 6];
        self.k = 0;
        self.binv_valid = false;
        self.face_valid = false;
    }

    /// The number of constraints (primitive wrenches).
    pub fn len(&self) -> usize {
        self.rows[0].len()
    }

    /// Never true for a grasp.
    pub fn is_empty(&self) -> bool {
        self.rows[0].is_empty()
    }

    /// The row scaling: `c_scaled = scale .* c`.
    pub fn scale(&self) -> &V6 {
        &self.scale
    }

    /// Grasp-only work for fast cold solves: the optimal vertices of (24) for the twelve
    /// directions `+-e_i` and the eight `(+-1, +-1, +-1)` force and moment corners (in scaled
    /// coordinates). A cold solve then starts at the saved vertex with the largest `c^T u`,
    /// usually a few pivots from the optimum, instead of running phase 1 from `u = 0`. Vertices
    /// of `Q*` do not depend on the wrench, so every start is feasible for every wrench. Grasps
    /// without vertices (rank of `W` below 6) keep no starts.
    ///
    /// Large grasps (from [`PRIMAL_COLD_MIN`] columns) keep none: their cold solves use the primal
    /// simplex with partial pricing, which needs no start.
    pub fn prepare_starts(&mut self) -> Result<(), LpError> {
        self.starts.clear();
        if self.len() >= PRIMAL_COLD_MIN {
            return Ok(());
        }
        let mut dirs: Vec<V6> = Vec::new();
        for i in 0..6 {
            for sign in [1.0, -1.0] {
                let mut z = [0.0; 6];
                z[i] = sign;
                dirs.push(z);
            }
        }
        for bits in 0..8u32 {
            let sg = |b: u32| if bits >> b & 1 == 1 { -1.0 } else { 1.0 };
            dirs.push([sg(0), sg(1), sg(2), 0.0, 0.0, 0.0]);
            dirs.push([0.0, 0.0, 0.0, sg(0), sg(1), sg(2)]);
        }
        let mut starts = Vec::new();
        self.starts.clear();
        for z in dirs {
            self.reset();
            // z is in scaled coordinates: undo the scaling that solve() applies.
            let unscaled: V6 = std::array::from_fn(|i| z[i] / self.scale[i]);
            if self.solve(&unscaled)? == Outcome::Optimal && self.k == 6 && self.binv_valid {
                starts.push(Start {
                    u: self.u,
                    active: self.active,
                    binv: self.binv,
                });
            }
        }
        self.starts = starts;
        self.reset();
        Ok(())
    }

    /// Drops the saved start vertices: cold solves then run phase 1 from `u = 0`, as the paper's
    /// algorithm does at every point.
    pub fn clear_starts(&mut self) {
        self.starts.clear();
        self.reset();
    }

    /// Loads the saved start with the best objective for `c` (scaled); false if there is none.
    fn load_start(&mut self, c: &V6) -> bool {
        let best = self.starts.iter().map(|st| dot(&st.u, c)).enumerate().fold(
            None,
            |m: Option<(usize, f64)>, x| match m {
                Some(b) if b.1 >= x.1 => Some(b),
                _ => Some(x),
            },
        );
        match best {
            Some((i, _)) => {
                let st = &self.starts[i];
                self.u = st.u;
                self.active = st.active;
                self.binv = st.binv;
                self.k = 6;
                self.binv_valid = true;
                self.updates = 0;
                self.face_valid = false;
                true
            }
            None => false,
        }
    }

    /// Passes over all columns in the last solve (ratio tests, pricing, Step 3).
    pub fn passes(&self) -> u64 {
        self.passes
    }

    /// Columns visited by the passes of the last solve (a full pass visits every column, a pricing
    /// pass one segment).
    pub fn work(&self) -> u64 {
        self.work
    }

    /// Cold solves so far that the primal simplex handed to the walk from `u = 0`.
    pub fn fallbacks(&self) -> u64 {
        self.fallbacks
    }

    /// Active-set changes in the last solve.
    pub fn pivots(&self) -> u64 {
        self.pivots
    }

    /// The active set after a solve: columns and their multipliers (`lambda`, clamped at 0).
    pub fn active(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        (0..self.k).map(|i| (self.active[i], self.lambda[i]))
    }

    /// The number of active constraints.
    pub fn active_len(&self) -> usize {
        self.k
    }

    /// The optimum's point `u_b` in scaled coordinates.
    pub fn u(&self) -> &V6 {
        &self.u
    }

    /// After a solve that ended [`Outcome::Unbounded`] in the active-set walk: the direction `d`
    /// (scaled coordinates) along which the walk found no blocking column, so that `u + t d`
    /// stays in `Q*` for every `t >= 0` (to the ratio test's pivot threshold per unit of `t`)
    /// while the objective grows as `t c^T d`. `None` after any other end, and where the primal
    /// simplex decided.
    pub fn ray(&self) -> Option<&V6> {
        self.ray.as_ref()
    }

    /// A scaled column.
    pub fn column(&self, j: usize) -> V6 {
        std::array::from_fn(|r| self.rows[r][j])
    }

    /// Solves (24) for `c = -w_ext` (unscaled, N and N mm), from the current state.
    pub fn solve(&mut self, c_unscaled: &V6) -> Result<Outcome, LpError> {
        let c: V6 = std::array::from_fn(|i| c_unscaled[i] * self.scale[i]);
        let cnorm = norm(&c);
        self.pivots = 0;
        self.passes = 0;
        self.work = 0;
        self.ray = None;
        if self.k == 0 && cnorm > 0.0 && !self.starts.is_empty() {
            self.load_start(&c);
        }
        let vertex = self.k == 6 && self.binv_valid;
        if (self.k == 0 || vertex) && cnorm > 0.0 && self.len() >= PRIMAL_COLD_MIN {
            // A large grasp: the primal simplex on the 1-norm LP, from the last optimum's basis
            // if there is one, prices a cache-sized segment of W per pivot instead of running a
            // ratio test over all of it; a warm start that cannot finish starts over cold, and
            // only rank-deficient or doubtful cases hand over to the walk below.
            if vertex {
                if let Some(outcome) = self.primal(&c, true)? {
                    return Ok(outcome);
                }
                self.reset();
            }
            if let Some(outcome) = self.primal(&c, false)? {
                return Ok(outcome);
            }
            self.fallbacks += 1;
            self.reset();
        }
        let mut degenerate = 0u32;
        loop {
            if self.pivots > self.settings.max_pivots {
                return Err(LpError::PivotLimit(self.settings.max_pivots));
            }
            let bland = degenerate >= self.settings.bland_after;
            if self.k == 6 && self.binv_valid {
                match self.vertex_step(&c, bland)? {
                    VertexStep::Optimal => return Ok(Outcome::Optimal),
                    VertexStep::Unbounded => return Ok(Outcome::Unbounded),
                    VertexStep::Moved { degenerate: true } => degenerate += 1,
                    VertexStep::Moved { degenerate: false } => degenerate = 0,
                }
                self.pivots += 1;
                continue;
            }
            let (y, d) = self.project(&c);
            let dnorm = norm(&d);
            if dnorm > self.settings.direction_tol * cnorm && self.k < 6 {
                let Some((j, slack, a)) = self.ratio_test(&d, dnorm, bland) else {
                    self.ray = Some(d);
                    return Ok(Outcome::Unbounded);
                };
                let t = slack.max(0.0) / a;
                for (ui, di) in self.u.iter_mut().zip(&d) {
                    *ui += t * di;
                }
                degenerate = if slack <= self.settings.slack_tol {
                    degenerate + 1
                } else {
                    0
                };
                if !self.push(j) {
                    return Err(LpError::Dependent);
                }
                if self.k == 6 {
                    self.refactor()?;
                }
                self.face_valid = false;
                self.pivots += 1;
                continue;
            }
            // c lies in span(W_A): price the multipliers.
            let lambda = self.multipliers(&y);
            let leave = self.leaving(&lambda[..self.k], bland);
            match leave {
                None => {
                    for i in 0..self.k {
                        self.lambda[i] = lambda[i].max(0.0);
                    }
                    return Ok(Outcome::Optimal);
                }
                Some(i) => {
                    self.remove(i);
                    self.pivots += 1;
                }
            }
        }
    }

    /// Replaces basis position `p` in `B^-1` given `alpha = B^-1 w` of the entering column.
    fn pivot_basis(&mut self, p: usize, alpha: &V6) {
        let pivot_row = self.binv[p].map(|x| x / alpha[p]);
        for i in 0..6 {
            if i != p {
                let f = alpha[i];
                for (x, y) in self.binv[i].iter_mut().zip(&pivot_row) {
                    *x -= f * y;
                }
            }
        }
        self.binv[p] = pivot_row;
    }

    /// The active constraint to drop: among the multipliers below `-multiplier_tol * sum |lambda|`,
    /// the most negative (Bland: the lowest column index); `None` if all are nonnegative.
    fn leaving(&self, lambda: &[f64], bland: bool) -> Option<usize> {
        let total: f64 = lambda.iter().map(|l| l.abs()).sum();
        let tol = self.settings.multiplier_tol * total;
        let mut leave: Option<usize> = None;
        for (i, &l) in lambda.iter().enumerate() {
            if l < -tol {
                leave = match leave {
                    None => Some(i),
                    Some(b) if bland && self.active[i] < self.active[b] => Some(i),
                    Some(b) if !bland && l < lambda[b] => Some(i),
                    keep => keep,
                };
            }
        }
        leave
    }

    /// `y = Q^T c` and `d = c - Q y`, projected twice for accuracy.
    fn project(&self, c: &V6) -> (V6, V6) {
        let mut y = [0.0; 6];
        let mut d = *c;
        for _ in 0..2 {
            for i in 0..self.k {
                let r = dot(&self.q[i], &d);
                y[i] += r;
                for (dj, qj) in d.iter_mut().zip(&self.q[i]) {
                    *dj -= r * qj;
                }
            }
        }
        (y, d)
    }

    /// `lambda = R^-1 y`.
    fn multipliers(&self, y: &V6) -> V6 {
        let mut l = [0.0; 6];
        for i in (0..self.k).rev() {
            let mut acc = y[i];
            for j in i + 1..self.k {
                acc -= self.r[i][j] * l[j];
            }
            l[i] = acc / self.r[i][i];
        }
        l
    }

    /// One simplex pivot at a vertex: price `lambda = B^-1 c`; if some `lambda_p < 0`, leave
    /// constraint `p` along the edge `d = -B^-T e_p` (so `w_a^T d = 0` for the others and
    /// `w_p^T d = -1`), enter the blocking column and update `B^-1` in product form.
    fn vertex_step(&mut self, c: &V6, bland: bool) -> Result<VertexStep, LpError> {
        let lambda: V6 = std::array::from_fn(|i| dot(&self.binv[i], c));
        let leave = self.leaving(&lambda, bland);
        let Some(p) = leave else {
            for (l, x) in self.lambda.iter_mut().zip(&lambda) {
                *l = x.max(0.0);
            }
            return Ok(VertexStep::Optimal);
        };
        let d: V6 = self.binv[p].map(|x| -x);
        let dnorm = norm(&d);
        let Some((j, slack, a)) = self.ratio_test(&d, dnorm, bland) else {
            self.ray = Some(d);
            return Ok(VertexStep::Unbounded);
        };
        let t = slack.max(0.0) / a;
        for (ui, di) in self.u.iter_mut().zip(&d) {
            *ui += t * di;
        }
        // Product-form update: column p of B becomes w_j; alpha = B^-1 w_j, alpha_p = a.
        let w = self.column(j);
        let alpha: V6 = std::array::from_fn(|i| dot(&self.binv[i], &w));
        self.pivot_basis(p, &alpha);
        self.active[p] = j;
        self.face_valid = false;
        self.updates += 1;
        if self.updates >= REFACTOR_EVERY {
            self.refactor()?;
        }
        Ok(VertexStep::Moved {
            degenerate: slack <= self.settings.slack_tol,
        })
    }

    /// Recomputes `B^-1` from the active columns (LU with partial pivoting).
    fn refactor(&mut self) -> Result<(), LpError> {
        let b = nalgebra::Matrix6::from_fn(|r, i| self.rows[r][self.active[i]]);
        let inv = b.try_inverse().ok_or(LpError::Dependent)?;
        self.binv = std::array::from_fn(|i| std::array::from_fn(|r| inv[(i, r)]));
        self.binv_valid = true;
        self.updates = 0;
        Ok(())
    }

    /// The blocking constraint along `d`: `(column, slack, w^T d)`, or `None` if none blocks.
    ///
    /// Harris' two-pass test: the first pass (vectorized over the six row streams) computes each
    /// column's pivot `w_j^T d` and step `slack_j / w_j^T d` and the bound
    /// `t_max = min (slack_j + slack_tol) / w_j^T d`; the second takes, among the steps below
    /// `t_max`, the largest pivot (Bland: the lowest index).
    fn ratio_test(&mut self, d: &V6, dnorm: f64, bland: bool) -> Option<(usize, f64, f64)> {
        let threshold = self.settings.pivot_tol * self.wmax * dnorm;
        let delta = self.settings.slack_tol;
        let u = self.u;
        let n = self.len();
        self.steps.resize(n, 0.0);
        self.pivots_buf.resize(n, 0.0);
        self.passes += 1;
        self.work += n as u64;
        let tmax = ratio_pass(
            &self.rows,
            d,
            &u,
            threshold,
            delta,
            &mut self.steps,
            &mut self.pivots_buf,
        );
        if !tmax.is_finite() {
            return None;
        }
        let mut best: Option<usize> = None;
        for (j, (&t, &a)) in self.steps.iter().zip(&self.pivots_buf).enumerate() {
            if t <= tmax {
                best = match best {
                    None => Some(j),
                    Some(b) if !bland && a > self.pivots_buf[b] => Some(j),
                    keep => keep,
                };
            }
        }
        best.map(|j| {
            let w = self.column(j);
            (j, 1.0 - dot(&w, &u), self.pivots_buf[j])
        })
    }

    /// Adds column `j` to the active set (Gram-Schmidt, twice); false if it is dependent.
    fn push(&mut self, j: usize) -> bool {
        let k = self.k;
        let w = self.column(j);
        let mut v = w;
        let mut rcol = [0.0; 6];
        for _ in 0..2 {
            for i in 0..k {
                let r = dot(&self.q[i], &v);
                rcol[i] += r;
                for (vj, qj) in v.iter_mut().zip(&self.q[i]) {
                    *vj -= r * qj;
                }
            }
        }
        let nv = norm(&v);
        if nv <= 1e-12 * norm(&w) || nv == 0.0 {
            return false;
        }
        for (i, r) in rcol.iter().enumerate().take(k) {
            self.r[i][k] = *r;
        }
        self.r[k][k] = nv;
        self.q[k] = v.map(|x| x / nv);
        self.active[k] = j;
        self.k += 1;
        true
    }

    /// Removes the `i`-th active constraint and refactors the rest.
    fn remove(&mut self, i: usize) {
        let mut keep = [0usize; 6];
        let mut n = 0;
        for p in 0..self.k {
            if p != i {
                keep[n] = self.active[p];
                n += 1;
            }
        }
        self.k = 0;
        self.binv_valid = false;
        for &j in &keep[..n] {
            // Columns that were independent stay independent.
            let added = self.push(j);
            debug_assert!(added);
        }
        self.face_valid = false;
    }

    /// The slack `1 - w_j^T u` of column `j` at the current point.
    pub fn slack(&self, j: usize) -> f64 {
        1.0 - dot(&self.column(j), &self.u)
    }

    /// The round-off of `w_j^T u`: `4e-15 max_j |w_j| |u|`.
    pub fn round_off(&self) -> f64 {
        4e-15 * self.wmax * norm(&self.u)
    }

    /// [`Settings::face_tol`].
    pub fn settings_face_tol(&self) -> f64 {
        self.settings.face_tol
    }

    /// Step 3's tolerance: `max(face_tol, 1e-13 max_j |w_j| |u|)`.
    pub fn face_tolerance(&self) -> f64 {
        self.settings
            .face_tol
            .max(1e-13 * self.wmax * norm(&self.u))
    }

    /// The tolerance of the optimality check [`PolarLp::violation`]: 1e-9 of the constraints'
    /// right-hand side 1, widened only to the round-off of `w_j^T u` (1e-13 `max_j |w_j| |u|`).
    /// Tighter than the face tolerance, which may be loose when `|u|` is large.
    pub fn violation_tolerance(&self) -> f64 {
        1e-9_f64.max(1e-13 * self.wmax * norm(&self.u))
    }

    /// How far the current `u` leaves `Q*`: `max_j w_j^T u - 1` (computed with [`PolarLp::face`]).
    /// Positive beyond [`PolarLp::violation_tolerance`] means the vertex is not optimal: the walk let
    /// `u` pass a constraint whose pivot fell below `pivot_tol` (columns over many decades).
    pub fn violation(&mut self) -> f64 {
        self.face();
        self.violation
    }

    /// Solves whose walk ended outside `Q*` and were repaired ([`PolarLp::repair`]).
    pub fn repairs(&self) -> u64 {
        self.repairs
    }

    /// Re-solves `c` from scratch with the primal simplex on the 1-norm LP, whose reduced-cost
    /// test sees every violated constraint (it prices `1 - w_j^T u` for all `j`, with no pivot
    /// threshold). `Some(Optimal)` if it ends optimal with `u` inside `Q*`; `Some(Unbounded)` if
    /// its phase 1 ends with the artificial columns still carrying `c` (the 1-norm LP is
    /// infeasible, so (24) is unbounded); `None` if it cannot decide.
    pub fn repair(&mut self, c_unscaled: &V6) -> Result<Option<Outcome>, LpError> {
        let c: V6 = std::array::from_fn(|i| c_unscaled[i] * self.scale[i]);
        self.repairs += 1;
        self.reset();
        let outcome = self.primal(&c, false)?;
        Ok(match outcome {
            Some(Outcome::Optimal) if self.violation() <= self.violation_tolerance() => {
                Some(Outcome::Optimal)
            }
            None if self.phase1_infeasible => Some(Outcome::Unbounded),
            _ => None,
        })
    }

    /// The columns with `w_j^T u >= 1 - sfc_core::gradient::TIGHT` at the current point (counted
    /// with [`PolarLp::face`]).
    pub fn near_face(&mut self) -> usize {
        self.face();
        self.near
    }

    /// Step 3: the columns on the supporting hyperplane `H = {w : u_b^T w = 1}`, i.e. with
    /// `1 - w_j^T u_b` within [`Settings::face_tol`] of zero. Cached until `u_b` moves.
    pub fn face(&mut self) -> &[usize] {
        if !self.face_valid {
            let tol = self.face_tolerance();
            let u = self.u;
            let [r0, r1, r2, r3, r4, r5] = &self.rows;
            self.face.clear();
            let mut worst = f64::NEG_INFINITY;
            let mut near = 0;
            for j in 0..r0.len() {
                let b = r0[j] * u[0]
                    + r1[j] * u[1]
                    + r2[j] * u[2]
                    + r3[j] * u[3]
                    + r4[j] * u[4]
                    + r5[j] * u[5];
                worst = worst.max(b);
                near += usize::from(1.0 - b <= sfc_core::gradient::TIGHT);
                if 1.0 - b <= tol {
                    self.face.push(j);
                }
            }
            self.violation = worst - 1.0;
            self.near = near;
            self.face_valid = true;
        }
        &self.face
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(i: usize, s: f64) -> V6 {
        let mut v = [0.0; 6];
        v[i] = s;
        v
    }

    #[test]
    fn the_cross_polytope_gives_the_one_norm() {
        // Columns +-e_i: the least sum of lambda with W lambda = c is |c|_1.
        let cols: Vec<V6> = (0..6).flat_map(|i| [axis(i, 1.0), axis(i, -1.0)]).collect();
        let mut lp = PolarLp::new(&cols, 1.0, Settings::default()).expect("valid");
        let c = [1.0, -2.0, 0.5, 0.0, 3.0, -1.0];
        assert_eq!(lp.solve(&c), Ok(Outcome::Optimal));
        let s: f64 = lp.active().map(|(_, l)| l).sum();
        assert!((s - 7.5).abs() < 1e-12, "s = {s}");
    }

    #[test]
    fn a_missing_direction_is_unbounded() {
        let cols: Vec<V6> = (0..6).map(|i| axis(i, 1.0)).collect();
        let mut lp = PolarLp::new(&cols, 1.0, Settings::default()).expect("valid");
        assert_eq!(
            lp.solve(&[1.0, 0.0, 0.0, 0.0, 0.0, -1.0]),
            Ok(Outcome::Unbounded)
        );
        assert_eq!(
            lp.solve(&[1.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
            Ok(Outcome::Optimal)
        );
    }

    #[test]
    fn an_unbounded_solve_gives_its_ray_which_stays_feasible_and_climbs() {
        let cols: Vec<V6> = (0..6).map(|i| axis(i, 1.0)).collect();
        let mut lp = PolarLp::new(&cols, 1.0, Settings::default()).expect("valid");
        let c = [1.0, 0.0, 0.0, 0.0, 0.0, -1.0];
        assert_eq!(lp.solve(&c), Ok(Outcome::Unbounded));
        let d = *lp.ray().expect("the walk's ray");
        let u = *lp.u();
        assert!(dot(&c, &d) > 0.0);
        for t in [1.0, 1e3, 1e9] {
            let x: V6 = std::array::from_fn(|i| u[i] + t * d[i]);
            assert!(cols.iter().all(|w| dot(w, &x) <= 1.0 + 1e-12), "t = {t}");
        }
        assert_eq!(lp.solve(&[1.0; 6]), Ok(Outcome::Optimal));
        assert!(lp.ray().is_none());
    }

    #[test]
    fn invalid_settings_are_refused() {
        let bad = Settings {
            face_tol: f64::NAN,
            ..Settings::default()
        };
        assert_eq!(
            PolarLp::new(&[], 1.0, bad).err().map(|e| e.field),
            Some("face_tol")
        );
    }
}
