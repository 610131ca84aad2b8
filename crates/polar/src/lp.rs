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
//! **Warm start**: `Q*` depends on the grasp only, so the last point `u` and its set `A` stay
//! feasible for every new `c`; along a trajectory the next solve starts there and usually needs no
//! pass over the columns at all (one 6x6 triangular solve shows that `A` is still optimal).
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
    /// Step 3: `w_j` lies on `H` if `1 - w_j^T u_b <= face_tol * max(1, max_j |w_j| |u_b|)`.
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
#[error("invalid solver setting `{field}`: {value} (tolerances must be finite and in (0, 1), limits at least 1)")]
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
    cols: Vec<V6>,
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
    face: Vec<usize>,
    face_valid: bool,
    /// Ratio-test candidates `(column, step, pivot)`, reused between passes.
    scratch: Vec<(usize, f64, f64)>,
    pivots: u64,
}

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
        let cols: Vec<V6> = columns
            .iter()
            .map(|w| std::array::from_fn(|i| w[i] * scale[i]))
            .collect();
        let wmax = cols.iter().map(norm).fold(0.0, f64::max);
        Ok(PolarLp {
            cols,
            scale,
            wmax,
            settings,
            u: [0.0; 6],
            active: [0; 6],
            k: 0,
            q: [[0.0; 6]; 6],
            r: [[0.0; 6]; 6],
            lambda: [0.0; 6],
            face: Vec::new(),
            face_valid: false,
            scratch: Vec::new(),
            pivots: 0,
        })
    }

    /// Forgets the warm start: the next solve begins at `u = 0`.
    pub fn reset(&mut self) {
        self.u = [0.0; 6];
        self.k = 0;
        self.face_valid = false;
    }

    /// The number of constraints (primitive wrenches).
    pub fn len(&self) -> usize {
        self.cols.len()
    }

    /// Never true for a grasp.
    pub fn is_empty(&self) -> bool {
        self.cols.is_empty()
    }

    /// The row scaling: `c_scaled = scale .* c`.
    pub fn scale(&self) -> &V6 {
        &self.scale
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

    /// A scaled column.
    pub fn column(&self, j: usize) -> &V6 {
        &self.cols[j]
    }

    /// Solves (24) for `c = -w_ext` (unscaled, N and N mm), from the current state.
    pub fn solve(&mut self, c_unscaled: &V6) -> Result<Outcome, LpError> {
        let c: V6 = std::array::from_fn(|i| c_unscaled[i] * self.scale[i]);
        let cnorm = norm(&c);
        self.pivots = 0;
        let mut degenerate = 0u32;
        loop {
            if self.pivots > self.settings.max_pivots {
                return Err(LpError::PivotLimit(self.settings.max_pivots));
            }
            let bland = degenerate >= self.settings.bland_after;
            let (y, d) = self.project(&c);
            let dnorm = norm(&d);
            if dnorm > self.settings.direction_tol * cnorm && self.k < 6 {
                let Some((j, slack, a)) = self.ratio_test(&d, dnorm, bland) else {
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
                self.face_valid = false;
                self.pivots += 1;
                continue;
            }
            // c lies in span(W_A): price the multipliers.
            let lambda = self.multipliers(&y);
            let total: f64 = lambda[..self.k].iter().map(|l| l.abs()).sum();
            let tol = self.settings.multiplier_tol * total;
            let mut leave: Option<usize> = None;
            for i in 0..self.k {
                if lambda[i] < -tol {
                    leave = match leave {
                        None => Some(i),
                        Some(b) if bland && self.active[i] < self.active[b] => Some(i),
                        Some(b) if !bland && lambda[i] < lambda[b] => Some(i),
                        keep => keep,
                    };
                }
            }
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

    /// The blocking constraint along `d`: `(column, slack, w^T d)`, or `None` if none blocks.
    fn ratio_test(&mut self, d: &V6, dnorm: f64, bland: bool) -> Option<(usize, f64, f64)> {
        let threshold = self.settings.pivot_tol * self.wmax * dnorm;
        let delta = self.settings.slack_tol;
        let u = self.u;
        let mut tmax = f64::INFINITY;
        self.scratch.clear();
        for (j, w) in self.cols.iter().enumerate() {
            let a = dot(w, d);
            if a > threshold {
                let slack = 1.0 - dot(w, &u);
                let bound = (slack.max(0.0) + delta) / a;
                if bound < tmax {
                    tmax = bound;
                }
                if slack.max(0.0) / a <= tmax {
                    self.scratch.push((j, slack, a));
                }
            }
        }
        let mut best: Option<(usize, f64, f64)> = None;
        for &(j, slack, a) in &self.scratch {
            if slack.max(0.0) / a > tmax {
                continue;
            }
            best = match best {
                None => Some((j, slack, a)),
                Some(b) if !bland && a > b.2 => Some((j, slack, a)),
                keep => keep,
            };
        }
        best
    }

    /// Adds column `j` to the active set (Gram-Schmidt, twice); false if it is dependent.
    fn push(&mut self, j: usize) -> bool {
        let k = self.k;
        let w = self.cols[j];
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
        for &j in &keep[..n] {
            // Columns that were independent stay independent.
            let added = self.push(j);
            debug_assert!(added);
        }
        self.face_valid = false;
    }

    /// Step 3: the columns on the supporting hyperplane `H = {w : u_b^T w = 1}`, i.e. with
    /// `1 - w_j^T u_b` within [`Settings::face_tol`] of zero. Cached until `u_b` moves.
    pub fn face(&mut self) -> &[usize] {
        if !self.face_valid {
            let tol = self.settings.face_tol * (self.wmax * norm(&self.u)).max(1.0);
            let u = self.u;
            self.face.clear();
            self.face.extend(
                self.cols
                    .iter()
                    .enumerate()
                    .filter(|(_, w)| 1.0 - dot(w, &u) <= tol)
                    .map(|(j, _)| j),
            );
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
        assert_eq!(lp.solve(&[1.0, 0.0, 0.0, 0.0, 0.0, -1.0]), Ok(Outcome::Unbounded));
        assert_eq!(lp.solve(&[1.0, 0.0, 0.0, 0.0, 0.0, 1.0]), Ok(Outcome::Optimal));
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
