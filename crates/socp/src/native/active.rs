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
//! [`MAX_ROUNDS`] times; the caller accepts the answer only through the certificates of the
//! interior-point method (`mod.rs`), and otherwise goes on to that method.

use super::V6;
use super::cone::dot6;
use sfc_polar::lp::{Outcome, PolarLp, Settings};

/// The most unknowns of a system (`6 + sum` of the tight blocks' multipliers); larger active
/// sets are left to the interior-point method.
const MAX_UNKNOWNS: usize = 18;

/// Newton steps of one active set before it is judged.
const MAX_NEWTON: u32 = 20;

/// Changes of the active set after the first guess.
const MAX_ROUNDS: u32 = 8;

/// A pivot of the Newton system below this fraction of the size of its entries (the largest
/// gradient entry or curvature diagonal) is singular (a degenerate optimum, or dependent tight
/// constraints): the step is then the least-norm one, which leaves out the singular values
/// below this fraction too.
const PIVOT_TOL: f64 = 1e-12;

/// The Newton iteration stops once its residuals are at round-off: the equilibrium rows below
/// this fraction of the forces' terms, the constraint rows below it absolutely (loads are 1).
const NEWTON_TOL: f64 = 1e-12;

/// A tight block of an interior point's iterate is at the apex when its slack is below this
/// (loads are 1) and its multiplier this far inside the cone (relative to `z_0`).
const APEX_SLACK: f64 = 1e-6;
const APEX_INSIDE: f64 = 1e-3;

/// How often a step that enlarges the residual is halved before the guess is given up.
const MAX_HALVINGS: u32 = 4;

/// Below this residual a step that does not shrink it by 4 is round-off.
const STALL: f64 = 1e-6;

/// A load this far above 1 makes an inactive block tight at the next round.
const LOAD_TOL: f64 = 1e-12;

/// One block as the active-set path sees it.
#[derive(Debug, Clone, Copy)]
struct Face {
    n: usize,
    /// The block's rows, `n` of them (the rest zero).
    a: [V6; 4],
    /// `A_t^T A_t` of the tail rows.
    tail_gram: [[f64; 6]; 6],
}

impl Face {
    fn times(&self, y: &V6) -> [f64; 4] {
        std::array::from_fn(|k| if k < self.n { dot6(&self.a[k], y) } else { 0.0 })
    }

    /// The load `phi_b(y)` from `A_b y`.
    fn load(&self, ay: &[f64; 4]) -> f64 {
        ay[0] + tail(ay, self.n)
    }
}

fn tail(x: &[f64; 4], n: usize) -> f64 {
    x[1..n].iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The state of one block (see the module's doc).
#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    Inactive,
    Curved,
    Flat(f64),
    Apex,
}

/// A guess of the optimum: every block's state, `y`, and the multipliers (`lambda_b` in `z[0]`
/// for curved and flat blocks, `z_b` for apex blocks).
#[derive(Debug, Clone)]
pub(crate) struct Guess {
    states: Vec<State>,
    y: V6,
    z: Vec<[f64; 4]>,
}

/// The active-set path of one grasp: its blocks and the LP of the inner approximation.
#[derive(Debug, Clone)]
pub(crate) struct ActiveSet {
    faces: Vec<Face>,
    /// The LPs, coarse first.
    seeds: Vec<Seed>,
    /// The last optimum found by this path (the warm start's guess).
    last: Option<Guess>,
    /// Solves, and of those that tried the LPs' guesses how many were certified (halved
    /// together now and then, so that they follow the recent wrenches).
    solves: u32,
    /// Newton steps since the last [`ActiveSet::solve`] began, the failed guesses' included:
    /// what choosing a start cost.
    steps_spent: std::cell::Cell<u32>,
    seed_tries: u32,
    seed_wins: u32,
    /// The coarse LP's optimum for the last objective it was solved for.
    lp_point: Option<(V6, V6)>,
}

/// The LP of one inner approximation, and where its columns come from.
#[derive(Debug, Clone)]
struct Seed {
    lp: PolarLp,
    /// For each LP column, its block and tail direction.
    columns: Vec<(usize, [f64; 3])>,
}

/// How finely a seed's polygons and polyhedra follow the cones' sections.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Level {
    /// 8 directions around a circle (inradius 0.92), 14 on a sphere (0.81).
    Coarse,
    /// 16 around a circle (0.98), 26 on a sphere (0.89).
    Fine,
}

/// The tail directions of a block of dimension `n` at a level.
fn directions(n: usize, level: Level) -> Vec<[f64; 3]> {
    match n {
        1 => vec![[0.0; 3]],
        2 => vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]],
        3 => {
            let j = circle(level);
            (0..j)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / j as f64;
                    [a.cos(), a.sin(), 0.0]
                })
                .collect()
        }
        _ => {
            // The octahedron's and the cube's vertices on the unit sphere, and at the fine
            // level the cube's edge midpoints.
            let mut out = Vec::with_capacity(26);
            for k in 0..3 {
                for s in [1.0, -1.0] {
                    let mut d = [0.0; 3];
                    d[k] = s;
                    out.push(d);
                }
            }
            let r = 1.0 / 3f64.sqrt();
            for i in 0..8 {
                out.push(std::array::from_fn(
                    |k| {
                        if (i >> k) & 1 == 0 { r } else { -r }
                    },
                ));
            }
            if level == Level::Fine {
                let h = std::f64::consts::FRAC_1_SQRT_2;
                for k in 0..3 {
                    for (a, b) in [(h, h), (h, -h), (-h, h), (-h, -h)] {
                        let mut d = [0.0; 3];
                        d[(k + 1) % 3] = a;
                        d[(k + 2) % 3] = b;
                        out.push(d);
                    }
                }
            }
            out
        }
    }
}

/// Directions around a circle at a level.
fn circle(level: Level) -> usize {
    match level {
        Level::Coarse => 8,
        Level::Fine => 16,
    }
}

/// `min_{|x| = 1} max_d d^T x` over the tail directions of a block of dimension `n`: the
/// directions divided by it span a polygon (polyhedron) around the unit circle (sphere), so
/// that `max_d d^T x / inradius >= |x|` for every `x`.
fn inradius(n: usize, level: Level) -> f64 {
    match (n, level) {
        (0..=2, _) => 1.0,
        (3, _) => (std::f64::consts::PI / circle(level) as f64).cos(),
        // Between an octahedron's vertex and a cube's, on their common great circle: x_1 = x_2
        // (sqrt 3 - 1), where x_1 = (x_1 + x_2) / sqrt 3.
        (_, Level::Coarse) => 1.0 / (5.0 - 2.0 * 3f64.sqrt()).sqrt(),
        // Where an octahedron's vertex, a cube's and an edge midpoint tie: x_3 = (x_1 + x_2 +
        // x_3) / sqrt 3 = (x_2 + x_3) / sqrt 2, so x_2 = (sqrt 2 - 1) x_3, x_1 = (sqrt 3 -
        // sqrt 2) x_3.
        (_, Level::Fine) => {
            let (a, b) = (3f64.sqrt() - 2f64.sqrt(), 2f64.sqrt() - 1.0);
            1.0 / (1.0 + a * a + b * b).sqrt()
        }
    }
}

impl Seed {
    /// The LP of the inner approximation at `level` for the blocks `faces`.
    fn new(faces: &[Face], level: Level) -> Option<Self> {
        let mut lp_columns = Vec::new();
        let mut columns = Vec::new();
        for (b, f) in faces.iter().enumerate() {
            let widen = 1.0 / inradius(f.n, level);
            for d in directions(f.n, level) {
                let col: V6 = std::array::from_fn(|c| {
                    f.a[0][c] + (1..f.n).map(|k| widen * d[k - 1] * f.a[k][c]).sum::<f64>()
                });
                lp_columns.push(col);
                columns.push((b, d));
            }
        }
        let mut lp = PolarLp::new(&lp_columns, 1.0, Settings::default()).ok()?;
        if lp.prepare_starts().is_err() {
            lp.reset();
        }
        Some(Seed { lp, columns })
    }

    /// What the LP says for `c` (cold: from the LP's start vertices): the guess read off its
    /// optimum, or where it is unbounded, the point of its ray whose objective is `reach`.
    fn guess(&mut self, faces: &[Face], c: &V6, reach: f64) -> Seeded {
        self.lp.reset();
        match self.lp.solve(c) {
            Ok(Outcome::Optimal) => {}
            Ok(Outcome::Unbounded) => return self.ray_point(c, reach),
            Err(_) => return Seeded::Nothing,
        }
        let m = faces.len();
        let mut count = vec![0usize; m];
        let mut z = vec![[0.0; 4]; m];
        let mut flat = vec![0.0; m];
        for (j, mu) in self.lp.active() {
            let (b, d) = self.columns[j];
            count[b] += 1;
            z[b][0] += mu;
            for k in 1..faces[b].n {
                z[b][k] += mu * d[k - 1];
            }
            flat[b] = d[0];
        }
        let states = (0..m)
            .map(|b| {
                let n = faces[b].n;
                match count[b] {
                    0 => State::Inactive,
                    k if k >= n && n > 1 => State::Apex,
                    _ if n <= 2 => State::Flat(flat[b]),
                    _ => State::Curved,
                }
            })
            .collect();
        let guess = Guess {
            states,
            y: *self.lp.u(),
            z,
        };
        Seeded::Guess(guess, self.lp.pivots())
    }

    /// The point `u + t d` of the LP's ray (its walk's point `u` and direction `d`, in the LP's
    /// scaled coordinates, taken back to `y`) at which the objective reaches `reach`.
    fn ray_point(&self, c: &V6, reach: f64) -> Seeded {
        let Some(d) = self.lp.ray() else {
            return Seeded::Nothing;
        };
        let (u, scale) = (self.lp.u(), self.lp.scale());
        let at = |v: &V6| -> V6 { std::array::from_fn(|i| scale[i] * v[i]) };
        let (u, d) = (at(u), at(d));
        let (cu, cd) = (dot6(c, &u), dot6(c, &d));
        if cd.is_nan() || cd <= 0.0 || !cu.is_finite() {
            return Seeded::Nothing;
        }
        let t = ((reach - cu) / cd).max(0.0);
        Seeded::Ray(std::array::from_fn(|i| u[i] + t * d[i]))
    }
}

/// What a seed LP gives for an objective.
enum Seeded {
    /// The guess of the active set read off its optimum, and its pivots.
    Guess(Guess, u64),
    /// It is unbounded: a point of its polyhedron (so of the exact polar set, which contains
    /// it) whose objective reaches the amplification limit.
    Ray(V6),
    /// Nothing to go on.
    Nothing,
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
    pub(crate) fn new(blocks: &[Vec<V6>]) -> Option<Self> {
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
            .filter_map(|level| Seed::new(&faces, level))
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
            } else if f.n > 1 && s[0] + st <= APEX_SLACK && z[0] - zt > APEX_INSIDE * z[0] {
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
    /// one changes the blocks' states and solves again (at most [`MAX_ROUNDS`] times).
    fn refine(&mut self, mut guess: Guess, c: &V6, pivots: u64, lp: bool) -> Option<Answer> {
        let mut steps = 0;
        for _ in 0..=MAX_ROUNDS {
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
                State::Inactive => (f.load(&f.times(&g.y)) - 1.0 - LOAD_TOL, &mut enter),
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
    fn newton(&self, g: &mut Guess, c: &V6) -> Option<u32> {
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
        let mut sys = System::default();
        for step in 0..MAX_NEWTON {
            self.steps_spent.set(self.steps_spent.get() + 1);
            self.assemble(g, c, &offsets, n, &mut sys)?;
            let size = sys.res / (1.0 + sys.terms) + sys.con;
            if !size.is_finite() {
                return None;
            }
            if sys.res <= NEWTON_TOL * (1.0 + sys.terms) && sys.con <= NEWTON_TOL {
                return Some(step);
            }
            // Round-off: the residual has stopped shrinking near the solution.
            if step >= 2 && size > 0.25 * last && size <= STALL {
                return (size <= 1e3 * NEWTON_TOL).then_some(step);
            }
            // Far from it, a step that makes the residual larger is halved (the first step from
            // a guess may: its states are a guess too); one that stays larger after
            // MAX_HALVINGS means the guess is not this system's.
            if step >= 2 && size > last {
                if halvings == MAX_HALVINGS {
                    return None;
                }
                halvings += 1;
                taken *= 0.5;
                self.apply(g, &offsets, &delta, -taken);
                continue;
            }
            halvings = 0;
            last = size;
            if !solve_in_place(&mut sys.m, &mut sys.rhs, n, sys.big) {
                // Singular: the optimum is degenerate (its `y`, or its forces, are not unique:
                // rings, and more tight blocks than the wrench needs). The step is then the
                // least-norm solution of the same system.
                self.assemble(g, c, &offsets, n, &mut sys)?;
                delta = least_norm(&sys.m, &sys.rhs, n, sys.big)?;
            } else {
                delta = sys.rhs;
            }
            taken = 1.0;
            self.apply(g, &offsets, &delta, 1.0);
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
        let (m, rhs) = (&mut sys.m, &mut sys.rhs);
        for row in m.iter_mut().take(n) {
            row[..n].fill(0.0);
        }
        rhs[..n].fill(0.0);
        let mut rx: V6 = c.map(|v| -v);
        let mut terms = 0.0;
        let mut con = 0.0_f64;
        let mut big = 0.0_f64;
        for &(b, o) in offsets {
            let f = &self.faces[b];
            let ay = f.times(&g.y);
            // A curved or flat block's gradient and residual, and a curved one's curvature
            // `lambda / rho (A_t^T A_t - p p^T)` as `(lambda / rho, p)`.
            let (col, r, bend) = match g.states[b] {
                State::Flat(d) => {
                    let col: V6 = std::array::from_fn(|i| {
                        f.a[0][i] + if f.n == 2 { d * f.a[1][i] } else { 0.0 }
                    });
                    let r = ay[0] + if f.n == 2 { d * ay[1] } else { 0.0 } - 1.0;
                    (col, r, None)
                }
                State::Curved => {
                    let rho = tail(&ay, f.n);
                    if rho.is_nan() || rho <= 0.0 {
                        return None;
                    }
                    let t: [f64; 4] =
                        std::array::from_fn(|k| if k >= 1 && k < f.n { ay[k] / rho } else { 0.0 });
                    let p: V6 =
                        std::array::from_fn(|i| (1..f.n).map(|k| t[k] * f.a[k][i]).sum::<f64>());
                    let col: V6 = std::array::from_fn(|i| f.a[0][i] + p[i]);
                    (col, ay[0] + rho - 1.0, Some((g.z[b][0] / rho, p)))
                }
                State::Apex => {
                    for k in 0..f.n {
                        let zk = g.z[b][k];
                        for i in 0..6 {
                            rx[i] += zk * f.a[k][i];
                            m[i][o + k] = f.a[k][i];
                            big = big.max(f.a[k][i].abs());
                        }
                        terms += zk.abs() * dot6(&f.a[k], &f.a[k]).sqrt();
                        let r = ay[k] - if k == 0 { 1.0 } else { 0.0 };
                        rhs[o + k] = -r;
                        con = con.max(r.abs());
                    }
                    continue;
                }
                State::Inactive => continue,
            };
            let lam = g.z[b][0];
            for i in 0..6 {
                rx[i] += lam * col[i];
                m[i][o] = col[i];
                big = big.max(col[i].abs());
            }
            terms += lam.abs() * dot6(&col, &col).sqrt();
            rhs[o] = -r;
            con = con.max(r.abs());
            if let Some((w, p)) = bend {
                for i in 0..6 {
                    for j in 0..6 {
                        m[i][j] += w * (f.tail_gram[i][j] - p[i] * p[j]);
                    }
                }
            }
        }
        let res = rx.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        for i in 0..6 {
            rhs[i] = -rx[i];
            for j in 6..n {
                m[j][i] = m[i][j];
            }
        }
        for (i, row) in m.iter().enumerate().take(6) {
            big = big.max(row[i].abs());
        }
        (sys.res, sys.terms, sys.con, sys.big) = (res, terms, con, big);
        Some(())
    }
}

/// One Newton system ([`ActiveSet::assemble`]).
#[derive(Default)]
struct System {
    m: [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS],
    rhs: [f64; MAX_UNKNOWNS],
    /// The largest equilibrium residual.
    res: f64,
    /// The forces' terms it is measured against.
    terms: f64,
    /// The largest constraint residual.
    con: f64,
    /// The size of the matrix's entries.
    big: f64,
}

/// The least-norm solution of `m x = b` (leading `n x n` block) in the least-squares sense, by
/// the singular value decomposition: directions whose singular value is below [`PIVOT_TOL`] of
/// `scale` are left out. `None` if it is not finite.
fn least_norm(
    m: &[[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS],
    b: &[f64; MAX_UNKNOWNS],
    n: usize,
    scale: f64,
) -> Option<[f64; MAX_UNKNOWNS]> {
    let a = nalgebra::DMatrix::from_fn(n, n, |i, j| m[i][j]);
    let rhs = nalgebra::DVector::from_fn(n, |i, _| b[i]);
    let x = a.svd(true, true).solve(&rhs, PIVOT_TOL * scale).ok()?;
    let mut out = [0.0; MAX_UNKNOWNS];
    for (o, v) in out.iter_mut().zip(x.iter()) {
        *o = *v;
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// Solves `m x = b` for the leading `n x n` block by Gaussian elimination with partial pivoting;
/// `x` replaces `b`. Returns `false` on a pivot below [`PIVOT_TOL`] of `scale`, the size of the
/// matrix's entries (its largest constraint-gradient entry or diagonal entry of the curvature).
fn solve_in_place(
    m: &mut [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS],
    b: &mut [f64; MAX_UNKNOWNS],
    n: usize,
    scale: f64,
) -> bool {
    let mut inverse = [0.0; MAX_UNKNOWNS];
    for k in 0..n {
        let mut p = k;
        let mut best = m[k][k].abs();
        for r in k + 1..n {
            let v = m[r][k].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        if best.is_nan() || best <= PIVOT_TOL * scale {
            return false;
        }
        if p != k {
            // Only the columns still to be eliminated (the rest is not read again).
            let (upper, lower) = m.split_at_mut(p);
            upper[k][k..n].swap_with_slice(&mut lower[0][k..n]);
            b.swap(p, k);
        }
        let inv = 1.0 / m[k][k];
        inverse[k] = inv;
        let (done, rest) = m.split_at_mut(k + 1);
        let pivot_row = &done[k][..n];
        let bk = b[k];
        for (row, br) in rest[..n - k - 1].iter_mut().zip(&mut b[k + 1..n]) {
            let f = row[k] * inv;
            if f != 0.0 {
                for (x, p) in row[k + 1..n].iter_mut().zip(&pivot_row[k + 1..]) {
                    *x -= f * p;
                }
                *br -= f * bk;
            }
        }
    }
    // Back substitution by columns, with the pivots' inverses: each unknown, once known, is
    // taken out of the rows above it (no serial chain of divisions and subtractions).
    for k in (0..n).rev() {
        let x = b[k] * inverse[k];
        b[k] = x;
        for (br, row) in b[..k].iter_mut().zip(m.iter()) {
            *br -= row[k] * x;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_singular_consistent_system_gets_its_least_norm_solution() {
        // Rank 2 in 3 unknowns: x_0 + x_1 = 2 (twice) and x_2 = 1; every (t, 2 - t, 1) solves
        // it, the least-norm one is (1, 1, 1).
        let mut m = [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS];
        m[0][..3].copy_from_slice(&[1.0, 1.0, 0.0]);
        m[1][..3].copy_from_slice(&[2.0, 2.0, 0.0]);
        m[2][..3].copy_from_slice(&[0.0, 0.0, 1.0]);
        let mut b = [0.0; MAX_UNKNOWNS];
        b[..3].copy_from_slice(&[2.0, 4.0, 1.0]);
        assert!(!solve_in_place(&mut m.clone(), &mut b.clone(), 3, 2.0));
        let x = least_norm(&m, &b, 3, 2.0).expect("finite");
        for (i, want) in [1.0, 1.0, 1.0].iter().enumerate() {
            assert!((x[i] - want).abs() < 1e-14, "{x:?}");
        }
    }

    #[test]
    fn elimination_solves_a_permuted_system() {
        let mut m = [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS];
        let rows = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, -1.0]];
        for (i, r) in rows.iter().enumerate() {
            m[i][..3].copy_from_slice(r);
        }
        let x = [1.0, -2.0, 0.5];
        let mut b = [0.0; MAX_UNKNOWNS];
        for i in 0..3 {
            b[i] = (0..3).map(|j| rows[i][j] * x[j]).sum();
        }
        assert!(solve_in_place(&mut m, &mut b, 3, 3.0));
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
        let mut singular = [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS];
        singular[0][0] = 1.0;
        singular[1][0] = 2.0;
        assert!(!solve_in_place(
            &mut singular,
            &mut [1.0; MAX_UNKNOWNS],
            2,
            2.0
        ));
    }

    #[test]
    fn the_widened_directions_cover_the_sphere() {
        // max_d d^T x >= inradius |x| for every x, with equality somewhere (sampled).
        for (n, level) in [3, 4]
            .into_iter()
            .flat_map(|n| [(n, Level::Coarse), (n, Level::Fine)])
        {
            let r = inradius(n, level);
            let dirs = directions(n, level);
            let mut least = f64::INFINITY;
            let k = 400;
            for i in 0..=k {
                for j in 0..k {
                    let (th, ph) = (
                        std::f64::consts::PI * i as f64 / k as f64,
                        std::f64::consts::TAU * j as f64 / k as f64,
                    );
                    let x = if n == 3 {
                        [ph.cos(), ph.sin(), 0.0]
                    } else {
                        [th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()]
                    };
                    let best = dirs
                        .iter()
                        .map(|d| d[0] * x[0] + d[1] * x[1] + d[2] * x[2])
                        .fold(f64::NEG_INFINITY, f64::max);
                    least = least.min(best);
                }
            }
            assert!(least >= r - 1e-12, "n = {n}: {least} < {r}");
            assert!(least <= r + 5e-3, "n = {n}: {least} far above {r}");
        }
    }

    #[test]
    fn directions_are_unit_tails() {
        for n in 1..=4 {
            for d in directions(n, Level::Fine) {
                let len: f64 = d.iter().map(|v| v * v).sum::<f64>().sqrt();
                assert!((len - if n == 1 { 0.0 } else { 1.0 }).abs() < 1e-15);
            }
        }
    }
}
