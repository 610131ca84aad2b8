//! The exact optimum from its active set: Newton's method on the optimality conditions of the
//! polar problem, started from the linearized problem's optimum.
//!
//! # The conditions
//!
//! At the optimum `y` of `max c^T y  s.t.  e - A_b y in Q^N` (the iteration's coordinates, see
//! `Metric`), every block `b` is in one of four states:
//!
//! - **inactive**: its load `phi_b(y) = (A_b y)_0 + |(A_b y)_t|` is below 1 and its force is 0;
//! - **curved** (`N >= 3`): `phi_b(y) = 1` with a nonzero tail, and the force lies on the cone's
//!   boundary along the load's gradient, `z_b = lambda_b (1, t_b)`, `t_b = (A_b y)_t / |(A_b y)_t|`,
//!   `lambda_b >= 0`: the contact slides (eq. 5, 6 with equality);
//! - **flat** (`N <= 2`): one half-plane of the block is tight, `(A_b y)_0 + d (A_b y)_1 = 1` with
//!   `d` in `{-1, +1}` (none for `N = 1`), and `z_b = lambda_b (1, d)`;
//! - **apex**: `A_b y = e`, and `z_b` is any point of `Q^N` (the contact sticks).
//!
//! Given the states, the optimum solves the square system
//!
//! ```text
//! sum_{curved, flat} lambda_b A_b^T (1, t_b(y)) + sum_{apex} A_b^T z_b = c
//! phi_b(y) = 1  (curved, flat),        A_b y = e  (apex)
//! ```
//!
//! in `y`, the `lambda_b` and the apex blocks' `z_b`, whose Jacobian is the symmetric matrix
//! `[H, G; G^T, 0]`: `G` the gradients of the tight constraints, `H = sum lambda_b /
//! |(A_b y)_t| A_t^T (I - t_b t_b^T) A_t` the curvature of the curved blocks. Newton's method
//! converges to it quadratically from a start near it. At a degenerate optimum the Jacobian is
//! singular: on a ring of contacts, or with fewer tight blocks than the rows' span has
//! directions, `y` is not unique (an edge or face of optima), and with more tight blocks than
//! the wrench needs the forces are not; each step is then the least-norm solution of the same
//! system, which moves only along the directions the conditions pin down (Gauss-Newton), and
//! converges as fast where the system is consistent, as it is at such an optimum.
//!
//! # The start
//!
//! LP (24) on an inner polyhedral approximation of the exact polar set, each block's tail
//! circle or sphere replaced by a polygon (polyhedron) around it, `g_n + max_d d^T g_t / r <= 1`
//! over a few unit directions `d` with `r` their inradius (the polar of a circumscribed cone:
//! eq. (9) and (10) with the edges pushed out to touch the exact cone's section from outside;
//! `N <= 2` blocks are polyhedral already and stay exact). Its points lie in the exact polar
//! set, so its optimum is bounded whenever the exact one is. It is solved by the polar method's
//! LP ([`sfc_polar::lp::PolarLp`]), coarse polygons first, then fine ones: its optimum `u_b` is
//! the start `y`, its active columns give each block's state (no active column: inactive; fewer
//! than `N`: curved or flat; `N` or more: apex), their multipliers the start `lambda_b` and `z_b`.
//! Along a trajectory the last optimum is the start instead, and an interior point's iterate
//! can be one too ([`ActiveSet::solve_from`]).
//!
//! The states can be wrong (the linearization moves the optimum). A solve whose answer breaks
//! a condition the system does not hold (a negative `lambda_b`, an apex force outside its cone,
//! an inactive block loaded above 1) changes one state of each kind and solves again, at most
//! `max_rounds` times ([`Settings`]); the caller accepts the answer only through the certificates of the
//! interior-point method (`mod.rs`), and otherwise goes on to that method.

use super::V6;
use super::cone::dot6;
use super::seed::{Level, Seed, Seeded};
use super::settings::Settings;
use sfc_polar::lp::Outcome;

/// One block as the active-set path sees it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Face {
    pub(super) n: usize,
    /// The block's rows, `n` of them (the rest zero).
    pub(super) a: [V6; 4],
    /// `A_t^T A_t` of the tail rows.
    pub(super) tail_gram: [[f64; 6]; 6],
}

impl Face {
    pub(super) fn times(&self, y: &V6) -> [f64; 4] {
        std::array::from_fn(|k| if k < self.n { dot6(&self.a[k], y) } else { 0.0 })
    }

    /// The load `phi_b(y)` from `A_b y`.
    pub(super) fn load(&self, ay: &[f64; 4]) -> f64 {
        ay[0] + tail(ay, self.n)
    }
}

pub(super) fn tail(x: &[f64; 4], n: usize) -> f64 {
    x[1..n].iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The state of one block (see the module's doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum State {
    Inactive,
    Curved,
    Flat(f64),
    Apex,
}

/// A guess of the optimum: every block's state, `y`, and the multipliers (`lambda_b` in `z[0]`
/// for curved and flat blocks, `z_b` for apex blocks).
#[derive(Debug, Clone)]
pub(crate) struct Guess {
    pub(super) states: Vec<State>,
    pub(super) y: V6,
    pub(super) z: Vec<[f64; 4]>,
}

/// The active-set path of one grasp: its blocks and the LP of the inner approximation.
#[derive(Debug, Clone)]
pub(crate) struct ActiveSet {
    pub(super) faces: Vec<Face>,
    /// The LPs, coarse first.
    seeds: Vec<Seed>,
    /// The last optimum found by this path (the warm start's guess).
    last: Option<Guess>,
    /// Solves, and of those that tried the LPs' guesses how many were certified (halved
    /// together now and then, so that they follow the recent wrenches).
    solves: u32,
    /// Newton steps since the last [`ActiveSet::solve`] began, the failed guesses' included:
    /// what choosing a start cost.
    pub(super) steps_spent: std::cell::Cell<u32>,
    seed_tries: u32,
    seed_wins: u32,
    /// The coarse LP's optimum for the last objective it was solved for.
    lp_point: Option<(V6, V6)>,
    pub(super) settings: Settings,
}

/// How the active-set path ends for an objective.
pub(crate) enum Solved {
    /// An answer to be certified.
    Optimal(Answer),
    /// A seed LP is unbounded: its ray's point ([`Seeded::Ray`]), the evidence that no forces
    /// balance the wrench, to be checked on the original data.
    Unbounded(V6),
}

/// An answer of the active-set path: `y` and every block's force `z_b` in block coordinates.
pub(crate) struct Answer {
    pub(crate) y: V6,
    pub(crate) z: Vec<[f64; 4]>,
    /// Newton steps taken, over every round.
    pub(crate) steps: u32,
    /// The LP's pivots (0 when started from the last optimum).
    pub(crate) pivots: u64,
    /// Whether the LP was solved for the guess.
    pub(crate) lp: bool,
}

impl ActiveSet {
    /// The path for `blocks` (each block's rows, in the iteration's coordinates); `None` if the
    /// LP cannot be built (then every solve uses the interior-point method).
    pub(crate) fn new(blocks: &[Vec<V6>], settings: Settings) -> Option<Self> {
        let mut faces = Vec::with_capacity(blocks.len());
        for rows in blocks {
            let n = rows.len();
            if n == 0 || n > 4 {
                return None;
            }
            let mut a = [[0.0; 6]; 4];
            a[..n].copy_from_slice(rows);
            let mut tail_gram = [[0.0; 6]; 6];
            for row in &a[1..n] {
                for i in 0..6 {
                    for j in 0..6 {
                        tail_gram[i][j] += row[i] * row[j];
                    }
                }
            }
            faces.push(Face { n, a, tail_gram });
        }
        let seeds = [Level::Coarse, Level::Fine]
            .into_iter()
            .filter_map(|level| Seed::new(&faces, level, settings.lp_starts))
            .collect::<Vec<_>>();
        if seeds.is_empty() {
            return None;
        }
        Some(ActiveSet {
            faces,
            seeds,
            last: None,
            solves: 0,
            steps_spent: std::cell::Cell::new(0),
            seed_tries: 0,
            seed_wins: 0,
            lp_point: None,
            settings,
        })
    }

    /// Forgets the last optimum.
    pub(crate) fn forget(&mut self) {
        self.last = None;
    }

    /// The coarse LP's optimum for `c` (a point of the exact polar set near the exact optimum:
    /// the working set's start), solved unless the last solve did; `None` if it has none.
    pub(crate) fn lp_point(&mut self, c: &V6) -> Option<V6> {
        if let Some((last, y)) = self.lp_point
            && last == *c
        {
            return Some(y);
        }
        let seed = self.seeds.first_mut()?;
        seed.lp.reset();
        match seed.lp.solve(c) {
            Ok(Outcome::Optimal) => {
                let y = *seed.lp.u();
                self.lp_point = Some((*c, y));
                Some(y)
            }
            _ => None,
        }
    }

    /// Counts a certified answer from an LP's guess (see [`ActiveSet::solve`]).
    pub(crate) fn seed_won(&mut self) {
        self.seed_wins += 1;
    }

    /// Whether a last optimum is kept to start from.
    pub(crate) fn has_last(&self) -> bool {
        self.last.is_some()
    }

    /// The optimum for the objective `c`: from the last optimum's active set if `warm` (and one
    /// is kept), else from the LPs' guesses, coarse first. `None` when no guess converges to a
    /// point that keeps the conditions; the caller then uses the interior-point method. On a
    /// grasp where the LPs' guesses are certified less than half the time (many contacts close
    /// together, whose optimum the polyhedra misplace), they are skipped, but for every
    /// [`sfc_core::EXPLORE`]-th solve, and the interior point's crossover finds the active set
    /// instead.
    /// A seed LP that is unbounded ends the path with its ray's point at objective `reach`.
    /// Returns with it the work the solve cost, in Newton steps (an LP solve counted as about
    /// two), failed guesses included: what a warm or a cold start is judged by.
    pub(crate) fn solve(&mut self, c: &V6, warm: bool, reach: f64) -> (Option<Solved>, f64) {
        self.steps_spent.set(0);
        let mut lp_work = 0.0;
        let solved = self.solve_counted(c, warm, reach, &mut lp_work);
        (solved, f64::from(self.steps_spent.get()) + lp_work)
    }

    fn solve_counted(
        &mut self,
        c: &V6,
        warm: bool,
        reach: f64,
        lp_work: &mut f64,
    ) -> Option<Solved> {
        if warm && let Some(guess) = self.last.take() {
            if let Some(a) = self.refine(guess, c, 0, false) {
                return Some(Solved::Optimal(a));
            }
        }
        self.last = None;
        self.solves = self.solves.wrapping_add(1);
        let paying = self.seed_tries < 4 || 2 * self.seed_wins >= self.seed_tries;
        if !paying && self.solves % sfc_core::EXPLORE != 0 {
            return None;
        }
        self.seed_tries += 1;
        if self.seed_tries == 64 {
            self.seed_tries /= 2;
            self.seed_wins /= 2;
        }
        let mut pivots = 0;
        for i in 0..self.seeds.len() {
            let seeded = self.seeds[i].guess(&self.faces, c, reach);
            *lp_work += 2.0 + self.seeds[i].lp.pivots() as f64 / 4.0;
            let (guess, p) = match seeded {
                Seeded::Guess(guess, p) => (guess, p),
                Seeded::Ray(y) => return Some(Solved::Unbounded(y)),
                Seeded::Nothing => continue,
            };
            if i == 0 {
                self.lp_point = Some((*c, *self.seeds[0].lp.u()));
            }
            pivots += p;
            if let Some(a) = self.refine(guess, c, pivots, true) {
                return Some(Solved::Optimal(a));
            }
        }
        None
    }

    /// The optimum from another method's last point `y` with slacks `s` and multipliers `z`
    /// per block (an interior point's iterate near the optimum): a block whose multiplier
    /// outweighs its slack's distance from the cone's boundary (`z_0 / max z_0 >= s_0 -
    /// |s_t|`) is tight, at the apex if its slack is
    /// nearly zero and its multiplier well inside the cone, else curved or flat (on the side of
    /// `z`); the others are inactive.
    pub(crate) fn solve_from(
        &mut self,
        y: &V6,
        s: &[[f64; 4]],
        z: &[[f64; 4]],
        c: &V6,
    ) -> Option<Answer> {
        let zmax = z.iter().map(|z| z[0]).fold(0.0_f64, f64::max);
        if zmax.is_nan()
            || zmax <= 0.0
            || s.len() != self.faces.len()
            || z.len() != self.faces.len()
        {
            return None;
        }
        let mut states = Vec::with_capacity(self.faces.len());
        let mut zs = Vec::with_capacity(self.faces.len());
        for ((f, s), z) in self.faces.iter().zip(s).zip(z) {
            let (zt, st) = (tail(z, f.n), tail(s, f.n));
            let state = if z[0] / zmax < s[0] - st {
                State::Inactive
            } else if f.n > 1
                && s[0] + st <= self.settings.apex_slack
                && z[0] - zt > self.settings.apex_inside * z[0]
            {
                State::Apex
            } else {
                match f.n {
                    1 => State::Flat(0.0),
                    2 => State::Flat(if z[1] < 0.0 { -1.0 } else { 1.0 }),
                    _ => State::Curved,
                }
            };
            zs.push(match state {
                State::Inactive => [0.0; 4],
                State::Apex => *z,
                _ => [z[0], 0.0, 0.0, 0.0],
            });
            states.push(state);
        }
        let guess = Guess {
            states,
            y: *y,
            z: zs,
        };
        self.refine(guess, c, 0, false)
    }

    /// Newton's method from `guess`, then the conditions the system does not hold; a broken
    /// one changes the blocks' states and solves again (at most `max_rounds` times).
    fn refine(&mut self, mut guess: Guess, c: &V6, pivots: u64, lp: bool) -> Option<Answer> {
        let mut steps = 0;
        for _ in 0..=self.settings.max_rounds {
            steps += self.newton(&mut guess, c)?;
            if !self.repair_states(&mut guess) {
                let z = self.forces(&guess);
                let answer = Answer {
                    y: guess.y,
                    z,
                    steps,
                    pivots,
                    lp,
                };
                self.last = Some(guess);
                return Some(answer);
            }
        }
        None
    }

    /// Every block's force from the guess (`z_b` in block coordinates).
    fn forces(&self, g: &Guess) -> Vec<[f64; 4]> {
        self.faces
            .iter()
            .zip(&g.states)
            .zip(&g.z)
            .map(|((f, s), z)| match *s {
                State::Inactive => [0.0; 4],
                State::Flat(d) => {
                    let mut out = [z[0], 0.0, 0.0, 0.0];
                    if f.n == 2 {
                        out[1] = d * z[0];
                    }
                    out
                }
                State::Curved => {
                    let ay = f.times(&g.y);
                    let t = tail(&ay, f.n);
                    let mut out = [z[0], 0.0, 0.0, 0.0];
                    for k in 1..f.n {
                        out[k] = z[0] * ay[k] / t;
                    }
                    out
                }
                State::Apex => *z,
            })
            .collect()
    }

    /// Changes the states whose conditions the last solve broke, one of each kind per round
    /// (as active-set methods do: a change moves the optimum, and other violations with it):
    /// the tight block with the most negative multiplier (or the apex force farthest outside its
    /// cone) leaves or moves to the boundary, and the inactive block with the largest load
    /// above 1 becomes tight. Returns whether any changed.
    fn repair_states(&self, g: &mut Guess) -> bool {
        let mut leave: Option<(usize, f64)> = None;
        let mut enter: Option<(usize, f64)> = None;
        for (b, f) in self.faces.iter().enumerate() {
            let z = g.z[b];
            let (violation, slot) = match g.states[b] {
                State::Curved | State::Flat(_) => (-z[0], &mut leave),
                State::Apex => (tail(&z, f.n) - z[0], &mut leave),
                State::Inactive => (
                    f.load(&f.times(&g.y)) - 1.0 - self.settings.load_tol,
                    &mut enter,
                ),
            };
            if violation > 0.0 && slot.is_none_or(|(_, v)| violation > v) {
                *slot = Some((b, violation));
            }
        }
        if let Some((b, _)) = leave {
            let (f, z) = (&self.faces[b], g.z[b]);
            if g.states[b] == State::Apex {
                g.states[b] = match f.n {
                    1 => State::Flat(0.0),
                    2 => State::Flat(if z[1] < 0.0 { -1.0 } else { 1.0 }),
                    _ => State::Curved,
                };
                g.z[b] = [z[0].max(0.0), 0.0, 0.0, 0.0];
            } else {
                g.states[b] = State::Inactive;
                g.z[b] = [0.0; 4];
            }
        }
        if let Some((b, _)) = enter {
            let f = &self.faces[b];
            let ay = f.times(&g.y);
            g.states[b] = match f.n {
                1 => State::Flat(0.0),
                2 => State::Flat(if ay[1] < 0.0 { -1.0 } else { 1.0 }),
                _ => State::Curved,
            };
            g.z[b] = [0.0; 4];
        }
        leave.is_some() || enter.is_some()
    }
}
