//! Newton's method on the optimality conditions of an active set (see `active.rs`): the
//! symmetric system `[H, G; G^T, 0]` in `y`, the tight blocks' `lambda_b` and the apex blocks'
//! `z_b`, solved by elimination (`dense.rs`), or by its least-norm solution where it is
//! singular (a degenerate optimum).

use super::V6;
use super::active::{ActiveSet, Face, Guess, State, tail};
use super::cone::dot6;
use super::dense::{least_norm, solve_in_place};

/// The most unknowns of a system (`6 + sum` of the tight blocks' multipliers); larger active
/// sets are left to the interior-point method.
pub(super) const MAX_UNKNOWNS: usize = 18;

/// A residual must pass this, and `diverged` (`Settings`) times the first residual taken as at
/// least `DIVERGED_FIRST`, for the guess to be given up as diverging.
const DIVERGED_AT: f64 = 0.5;
/// See [`DIVERGED_AT`].
const DIVERGED_FIRST: f64 = 1e-3;

/// Two successive residuals below these are in Newton's quadratic range, where the next one can
/// be predicted from them (a larger first one can hold a part that is linear in the unknowns, the
/// multipliers', which one step removes whole and which says nothing of the curvature).
const QUADRATIC_FROM: f64 = 1e-3;
/// See [`QUADRATIC_FROM`].
const QUADRATIC_BELOW: f64 = 1e-6;
/// A step ends the solve when its next residual is predicted below this fraction of
/// `newton_tol`.
const PREDICTED: f64 = 0.1;

impl ActiveSet {
    /// Moves the guess by `t` times the step `delta` (`y` first, then the multipliers at their
    /// `offsets`).
    fn apply(
        &self,
        g: &mut Guess,
        offsets: &[(usize, usize)],
        delta: &[f64; MAX_UNKNOWNS],
        t: f64,
    ) {
        for i in 0..6 {
            g.y[i] += t * delta[i];
        }
        for &(b, o) in offsets {
            let k = if g.states[b] == State::Apex {
                self.faces[b].n
            } else {
                1
            };
            for i in 0..k {
                g.z[b][i] += t * delta[o + i];
            }
        }
    }

    /// Newton's method on the system of `g`'s states, in place; the steps taken, or `None` if
    /// the system is singular or does not converge.
    pub(super) fn newton(&self, g: &mut Guess, c: &V6) -> Option<u32> {
        // The unknowns after y: one per curved or flat block, n per apex block.
        let mut offsets = Vec::with_capacity(8);
        let mut n = 6;
        for (b, s) in g.states.iter().enumerate() {
            match s {
                State::Inactive => {}
                State::Apex => {
                    offsets.push((b, n));
                    n += self.faces[b].n;
                }
                _ => {
                    offsets.push((b, n));
                    n += 1;
                }
            }
        }
        if n > MAX_UNKNOWNS {
            return None;
        }
        let mut last = f64::INFINITY;
        // The last Newton step, the fraction of it taken, and how often it was halved.
        let mut delta = [0.0; MAX_UNKNOWNS];
        let mut taken = 0.0;
        let mut halvings = 0;
        let mut start: Option<f64> = None;
        // Once singular, the system's steps are least-norm ones (its degeneracy is the
        // optimum's: elimination would only find the small pivot again).
        let mut singular = false;
        // The residual before the last full step.
        let mut previous: Option<f64> = None;
        let mut sys = System::default();
        let s = &self.settings;
        for step in 0..s.max_newton {
            self.steps_spent.set(self.steps_spent.get() + 1);
            self.assemble(g, c, &offsets, n, &mut sys)?;
            let size = sys.res / (1.0 + sys.terms) + sys.con;
            if !size.is_finite() {
                return None;
            }
            if sys.res <= s.newton_tol * (1.0 + sys.terms) && sys.con <= s.newton_tol {
                return Some(step);
            }
            // Far beyond the first residual: Newton is not converging to this system's
            // solution from here (the states are wrong), and halving would not bring it back.
            let first = *start.get_or_insert(size);
            if size > s.diverged * first.max(DIVERGED_FIRST) && size > DIVERGED_AT {
                return None;
            }
            // Round-off: the residual has stopped shrinking near the solution.
            if step >= 2 && size > 0.25 * last && size <= s.stall {
                return (size <= 1e3 * s.newton_tol).then_some(step);
            }
            // Far from it, a step that makes the residual larger is halved (the first step from
            // a guess may: its states are a guess too); one that stays larger after
            // max_halvings means the guess is not this system's.
            if step >= 2 && size > last {
                if halvings == s.max_halvings {
                    return None;
                }
                halvings += 1;
                taken *= 0.5;
                self.apply(g, &offsets, &delta, -taken);
                continue;
            }
            halvings = 0;
            last = size;
            if singular {
                delta = least_norm(&sys.m, &sys.rhs, n, s.pivot_tol * sys.big)?;
            } else if !solve_in_place(&mut sys.m, &mut sys.rhs, n, s.pivot_tol * sys.big) {
                // Singular: the optimum is degenerate (its `y`, or its forces, are not unique:
                // rings, and more tight blocks than the wrench needs). The step is then the
                // least-norm solution of the same system.
                singular = true;
                self.assemble(g, c, &offsets, n, &mut sys)?;
                delta = least_norm(&sys.m, &sys.rhs, n, s.pivot_tol * sys.big)?;
            } else {
                delta = sys.rhs;
            }
            taken = 1.0;
            self.apply(g, &offsets, &delta, 1.0);
            // In the quadratic range (`size_{k+1} = C size_k^2`, `C` read off the last two
            // residuals of full steps) a step whose next residual is predicted far below the
            // tolerance ends the solve without the system that would only confirm it: the
            // caller's certificates judge the answer on the original data either way. Not for
            // least-norm steps: at a degenerate optimum they need not converge quadratically.
            if let Some(prev) = previous
                && !singular
                && prev <= QUADRATIC_FROM
                && size <= QUADRATIC_BELOW
                && (size / (prev * prev)) * size * size <= PREDICTED * s.newton_tol
            {
                return Some(step + 1);
            }
            previous = Some(size);
        }
        None
    }

    /// The Newton system of the active set `offsets` (block, first unknown) at `g`, into `sys`:
    /// the Jacobian `[H, G; G^T, 0]` in its leading `n x n` block and the right-hand side (minus
    /// the residuals), with the residuals' sizes. `None` where a curved block's tail vanishes.
    fn assemble(
        &self,
        g: &Guess,
        c: &V6,
        offsets: &[(usize, usize)],
        n: usize,
        sys: &mut System,
    ) -> Option<()> {
        sys.reset(c, n);
        for &(b, o) in offsets {
            let f = &self.faces[b];
            let ay = f.times(&g.y);
            match g.states[b] {
                State::Apex => sys.add_apex(f, &g.z[b], &ay, o),
                State::Inactive => {}
                state => sys.add_tight(f, tight_row(f, state, &ay, g.z[b][0])?, g.z[b][0], o),
            }
        }
        sys.finish(n);
        Some(())
    }
}

/// A curved or flat block's row of the system: its constraint's gradient, its residual
/// `phi_b(y) - 1`, and a curved block's curvature `lambda / rho A_t^T (I - t t^T) A_t`.
struct TightRow {
    col: V6,
    r: f64,
    bend: Bend,
}

/// A curved block's curvature `w A_t^T (I - t t^T) A_t`, `w = lambda / rho`.
enum Bend {
    /// A flat block's: none.
    None,
    /// A two-row tail's: `I - t t^T` is `s s^T` with `s` the unit normal to `t` in the tail's
    /// plane, so the curvature is `w q q^T`, `q = A_t^T s`.
    Rank1(f64, V6),
    /// A longer tail's: `w (A_t^T A_t - p p^T)`, `p = A_t^T t`.
    Gram(f64, V6),
}

/// The [`TightRow`] of block `f` in a curved or flat `state` at `ay = A_b y`, `lambda` its
/// multiplier; `None` where a curved block's tail vanishes.
#[inline(always)]
fn tight_row(f: &Face, state: State, ay: &[f64; 4], lambda: f64) -> Option<TightRow> {
    match state {
        State::Flat(d) => {
            let col: V6 =
                std::array::from_fn(|i| f.a[0][i] + if f.n == 2 { d * f.a[1][i] } else { 0.0 });
            let r = ay[0] + if f.n == 2 { d * ay[1] } else { 0.0 } - 1.0;
            Some(TightRow {
                col,
                r,
                bend: Bend::None,
            })
        }
        State::Curved => {
            let rho = tail(ay, f.n);
            if rho.is_nan() || rho <= 0.0 {
                return None;
            }
            let t: [f64; 4] =
                std::array::from_fn(|k| if k >= 1 && k < f.n { ay[k] / rho } else { 0.0 });
            let p: V6 = std::array::from_fn(|i| (1..f.n).map(|k| t[k] * f.a[k][i]).sum::<f64>());
            let col: V6 = std::array::from_fn(|i| f.a[0][i] + p[i]);
            let w = lambda / rho;
            let bend = if f.n == 3 {
                Bend::Rank1(
                    w,
                    std::array::from_fn(|i| t[1] * f.a[2][i] - t[2] * f.a[1][i]),
                )
            } else {
                Bend::Gram(w, p)
            };
            Some(TightRow {
                col,
                r: ay[0] + rho - 1.0,
                bend,
            })
        }
        State::Apex | State::Inactive => None,
    }
}

/// One Newton system ([`ActiveSet::assemble`]), with the sums its rows are judged by.
#[derive(Default)]
pub(super) struct System {
    m: [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS],
    rhs: [f64; MAX_UNKNOWNS],
    /// The equilibrium residual `sum_b A_b^T z_b - c`, while the rows are added.
    rx: V6,
    /// The largest equilibrium residual.
    res: f64,
    /// The forces' terms it is measured against.
    terms: f64,
    /// The largest constraint residual.
    con: f64,
    /// The size of the matrix's entries.
    big: f64,
}

impl System {
    /// Empties the leading `n x n` block and the sums, for the objective `c`.
    #[inline(always)]
    fn reset(&mut self, c: &V6, n: usize) {
        // Whole rows, a store of fixed length (a slice of length n is a call to memset each).
        for row in self.m.iter_mut().take(n) {
            *row = [0.0; MAX_UNKNOWNS];
        }
        self.rhs[..n].fill(0.0);
        self.rx = c.map(|v| -v);
        (self.terms, self.con, self.big) = (0.0, 0.0, 0.0);
    }

    /// An apex block's rows: `A_b^T z_b` in the equilibrium, `A_b y = e` as constraints.
    #[inline(always)]
    fn add_apex(&mut self, f: &Face, z: &[f64; 4], ay: &[f64; 4], o: usize) {
        for k in 0..f.n {
            let zk = z[k];
            for i in 0..6 {
                self.rx[i] += zk * f.a[k][i];
                self.m[i][o + k] = f.a[k][i];
                self.big = self.big.max(f.a[k][i].abs());
            }
            self.terms += zk.abs() * dot6(&f.a[k], &f.a[k]).sqrt();
            let r = ay[k] - if k == 0 { 1.0 } else { 0.0 };
            self.rhs[o + k] = -r;
            self.con = self.con.max(r.abs());
        }
    }

    /// A curved or flat block's row, `lambda` its multiplier, and a curved one's curvature.
    #[inline(always)]
    fn add_tight(&mut self, f: &Face, row: TightRow, lambda: f64, o: usize) {
        let col = row.col;
        for i in 0..6 {
            self.rx[i] += lambda * col[i];
            self.m[i][o] = col[i];
            self.big = self.big.max(col[i].abs());
        }
        self.terms += lambda.abs() * dot6(&col, &col).sqrt();
        self.rhs[o] = -row.r;
        self.con = self.con.max(row.r.abs());
        // The upper triangle of the curvature (`finish` mirrors it).
        match row.bend {
            Bend::None => {}
            Bend::Rank1(w, q) => {
                for i in 0..6 {
                    let wq = w * q[i];
                    for j in i..6 {
                        self.m[i][j] += wq * q[j];
                    }
                }
            }
            Bend::Gram(w, p) => {
                for i in 0..6 {
                    for j in i..6 {
                        self.m[i][j] += w * (f.tail_gram[i][j] - p[i] * p[j]);
                    }
                }
            }
        }
    }

    /// The equilibrium rows' right-hand side, the symmetric half of the matrix, and the sizes.
    #[inline(always)]
    fn finish(&mut self, n: usize) {
        self.res = self.rx.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        for i in 0..6 {
            self.rhs[i] = -self.rx[i];
            for j in 0..i {
                self.m[i][j] = self.m[j][i];
            }
            for j in 6..n {
                self.m[j][i] = self.m[i][j];
            }
        }
        for (i, row) in self.m.iter().enumerate().take(6) {
            self.big = self.big.max(row[i].abs());
        }
    }
}
