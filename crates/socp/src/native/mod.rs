//! The exact problem solved in its six dual variables: a primal-dual interior-point method on
//! the polar set of the exact cones, written for its shape.
//!
//! # The problem
//!
//! LP (24) with the exact cones in place of the linearized ones: with `c = -w_ext`,
//!
//! ```text
//! maximize  c^T u   subject to, for every contact i,   g_n + h_i(g_o, g_t, g_s) <= 1,   g = G_i^T u,
//! ```
//!
//! `h_i` the support function of the contact's exact section (eq. 5-8): soft-elliptic
//! `sqrt(mu^2 g_o^2 + mu^2 g_t^2 + mu_s'^2 g_s^2)`; soft-linear `max(mu |(g_o, g_t)|, mu_s |g_s|)`;
//! point `mu |(g_o, g_t)|`; frictionless 0. Its dual is the least-`s` distribution itself, and the
//! multipliers of the constraints are the contact forces. Each contact's constraint is one or
//! two blocks `s = e - A u` in a second-order cone ([`cone`]): soft-elliptic one 4-D block with
//! rows `(G_n, mu G_o, mu G_t, mu_s' G_s)`; point one 3-D block `(G_n, mu G_o, mu G_t)`;
//! soft-linear that 3-D block and a 2-D one `(G_n, mu_s G_s)` (`1 - g_n >= mu_s |g_s|`, two
//! half-planes); frictionless the half-line `G_n`. The soft-linear force is the sum of its two
//! blocks' multipliers, `f_n = z_0 + y_0`: the split of eq. (5) into its friction and spin parts. Six variables whatever `m` is, and `u = 0` (so `s = e`, the centre of every cone) is
//! strictly feasible.
//!
//! # The method
//!
//! Two ways to the same certificates, the first the main path:
//!
//! 1. **The active set** ([`active`]): LP (24) on an inner polyhedral approximation of the exact
//!    polar set, solved by the polar method's LP, names the blocks that are tight at the
//!    optimum and gives a point near it; Newton's method on the optimality conditions of those
//!    blocks (a system of `6 + k` unknowns, `k` the tight blocks' multipliers) then converges
//!    quadratically to the exact optimum. Along a trajectory the last optimum's active set is
//!    the guess, and the LP is not solved at all. Its cost does not grow with `m` but for one
//!    pass over the blocks to check the answer, and the LP's.
//! 2. **The interior point** ([`ipm`], the fallback, when the active set's answer fails a
//!    certificate or the LP has no optimum): a primal-dual path-following method with
//!    Nesterov-Todd scaling and Mehrotra's predictor-corrector (as in ECOS and Clarabel), whose
//!    iterates keep `s = e - A u` exactly primal feasible from the start `u = 0`, `s = e`
//!    (perfectly centred, because the right-hand sides are `e`), and whose multipliers `z`
//!    converge to the forces; a wrench that cannot be balanced drives `c^T u` up to the
//!    amplification limit inside the polar set. Each iteration's Newton system is the
//!    least-squares problem `B dx = b` in six unknowns, `B = W^-1 A` the blocks' rows scaled by
//!    their Nesterov-Todd scaling (written in one pass over the blocks, `N` rows per block),
//!    solved by a Householder factorization of `B` ([`lsq`]; never its normal equations
//!    `B^T B`, whose condition number is the square of `B`'s and exceeds double precision near
//!    a degenerate optimum), which also gives every block's force step from the residual; so
//!    an iteration costs O(m), and there is nothing of size `m x m` anywhere. On a grasp of many blocks it runs first on a working
//!    set (the blocks most loaded at the coarse LP's optimum, grown by those its optimum
//!    overloads: few contacts are tight at an optimum, so the set stays small), then, if that
//!    does not end on a certificate, on every block, handing its iterate to the active-set
//!    path at relative gaps 1e-2, 1e-3 and 1e-6 (the crossover) and once more when it ends
//!    without a certificate.
//!
//! Where no forces balance the wrench, the polar set is unbounded, often also along directions
//! the objective does not see, on which every load decreases; the barrier then grows without
//! bound along them, and the iterate drifts out along them as it climbs. Its point at the limit
//! can be so long that the loads near 1 are round-off, or it breaks down before the limit. The
//! certificate then comes from the **bounded problem**: the same interior point on the polar set
//! cut by a box (twelve half-lines) and with cones `1e-6` wider than the exact ones, in boxes
//! grown by what each one's optimum lacks of the limit; its point is short, and its loads keep a
//! margin over their round-off.
//!
//! # What it promises
//!
//! It stops only on a certificate, each checked on the original data:
//! - **optimal**: forces `z` in the exact cones (the interior point's iterates stay interior; the
//!   active set's forces lie on the cones' boundary or are checked to be inside) whose
//!   equilibrium residual is below [`FEAS_TOL`], and a `u` in the exact polar set (the point
//!   `u`, scaled back by its largest load if it leaves the set by round-off) whose objective
//!   `c^T u` is within [`GAP_TOL`] (relative) of `s = sum f_n`. Weak duality then puts the exact
//!   least `s` between the two. On the original data the forces are balanced onto the wrench and
//!   put back into their cones, and `s` must not lie below the dual point's bound with its
//!   round-off bounded (`Native::accepted`).
//! - **infeasible**: a `u` in the exact polar set with `c^T u` at least
//!   [`sfc_core::MAX_AMPLIFICATION`] times the wrench's size (`|D w_ext|`, moments over the
//!   grasp's characteristic length): every balancing distribution needs at least that much
//!   normal force. A ray of the polar set (a Farkas certificate), scaled, is one.
//!
//! An iteration limit or a numerical breakdown is `NotConverged` or `Failed`, never a status.

#[macro_use]
mod macros {
    /// Runs `$body` with `$b` bound to each block of every dimension in turn (`ref`: shared).
    macro_rules! each_block {
        (@ $iter:ident, $blocks:expr, $b:ident => $body:expr) => {{
            for $b in $blocks.b4.$iter() {
                $body;
            }
            for $b in $blocks.b3.$iter() {
                $body;
            }
            for $b in $blocks.b2.$iter() {
                $body;
            }
            for $b in $blocks.b1.$iter() {
                $body;
            }
        }};
        (ref $blocks:expr, $b:ident => $body:expr) => {
            each_block!(@ iter, $blocks, $b => $body)
        };
        ($blocks:expr, $b:ident => $body:expr) => {
            each_block!(@ iter_mut, $blocks, $b => $body)
        };
    }
}

mod active;
mod block;
mod cone;
mod ipm;
mod lsq;

use block::Block;
use cone::dot6;
use sfc_core::{
    Contact, ContactForce, Counters, DistributeError, Distribution, Distributor, MAX_AMPLIFICATION,
    Model, StartChoice, Vec3, Wrench,
};

/// A 6-vector: a scaled wrench or a point of `u`-space.
pub(crate) type V6 = [f64; 6];

/// How far back into the interior a warm start pulls the last optimum.
const WARM_THETA: f64 = 0.9;

/// The relative duality gap at which a solve stops: `s - c^T u <= GAP_TOL * s`.
pub const GAP_TOL: f64 = 1e-9;

/// The most normal force (relative to `s`) that putting an answer's forces back into their
/// cones may add (`Native::accepted`): such an answer is never below the optimum, and above it by
/// at most `GAP_TOL` plus what was added.
pub const PROJECTED_TOL: f64 = 8.0 * GAP_TOL;

/// How far past the amplification limit a seed LP's ray is followed (its objective), so that
/// the point is still past it once scaled into the exact polar set by its loads' round-off.
const RAY_REACH: f64 = 4.0;

/// Rounds of putting an answer's forces into their cones and balancing them again.
const PROJECTIONS: usize = 3;

/// The equilibrium residual of the forces at which a solve may stop, relative to the terms it
/// sums: `|D (sum_i G_i f_i + w_ext)| <= FEAS_TOL (|D w_ext| + sum_blocks |D G f_block|)`, moment
/// rows over the grasp's characteristic length as in [`sfc_core::verify`].
pub const FEAS_TOL: f64 = 1e-9;

/// Iterations before a solve gives up (`NotConverged`); a well-posed solve needs 8 to 20.
pub const MAX_ITER: u32 = 100;

/// The blocks of every dimension: 4 (soft-elliptic), 3 (point, soft-linear friction), 2
/// (soft-linear spin: `1 - g_n >= mu_s |g_s|` is the 2-D cone, two half-planes in one block) and
/// 1 (frictionless).
#[derive(Debug, Clone, Default)]
struct Blocks {
    b4: Vec<Block<4>>,
    b3: Vec<Block<3>>,
    b2: Vec<Block<2>>,
    b1: Vec<Block<1>>,
}

impl Blocks {
    /// The cone degree `nu`: one per block.
    fn degree(&self) -> f64 {
        self.len() as f64
    }

    /// The number of blocks.
    fn len(&self) -> usize {
        self.b4.len() + self.b3.len() + self.b2.len() + self.b1.len()
    }

    /// The blocks whose index (in [`each_block`]'s order) is marked in `keep`.
    fn subset(&self, keep: &[bool]) -> Blocks {
        let mut marks = keep.iter();
        let mut kept = || marks.next().copied().unwrap_or(false);
        Blocks {
            b4: self.b4.iter().filter(|_| kept()).copied().collect(),
            b3: self.b3.iter().filter(|_| kept()).copied().collect(),
            b2: self.b2.iter().filter(|_| kept()).copied().collect(),
            b1: self.b1.iter().filter(|_| kept()).copied().collect(),
        }
    }

    /// Every block's load `g_n + h(g)` at `y`, in [`each_block`]'s order.
    fn loads(&self, y: &V6) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.len());
        each_block!(ref self, b => out.push(b.load(y)));
        out
    }

    /// Every block's multipliers (zero-padded to 4), in [`each_block`]'s order.
    fn multipliers(&self) -> Vec<[f64; 4]> {
        let mut out = Vec::with_capacity(self.len());
        each_block!(ref self, b => out.push(padded(b.z())));
        out
    }

    /// Every block's slack `s = e - A u` (zero-padded to 4), in [`each_block`]'s order.
    fn slacks(&self) -> Vec<[f64; 4]> {
        let mut out = Vec::with_capacity(self.len());
        each_block!(ref self, b => out.push(padded(b.s())));
        out
    }
}

/// A block's vector of dimension at most 4, zero-padded.
fn padded(v: &[f64]) -> [f64; 4] {
    let mut out = [0.0; 4];
    out[..v.len()].copy_from_slice(v);
    out
}

/// Grasps of at least this many blocks run the interior point on a working set first.
const WORKING_MIN: usize = 48;

/// The working set's first size, and how many of the most loaded blocks outside it join per
/// round (at least; half the set's size if that is more).
const WORKING_START: usize = 24;
const WORKING_GROW: usize = 8;

/// A block outside the working set whose load exceeds 1 by this joins it.
const WORKING_TOL: f64 = 1e-12;

/// The first box of [`Native::bounded_point`], its half side in units of the amplification
/// limit (a point of `u`-space whose objective reaches the limit has length at least that,
/// in the scaled rows), and how many boxes are tried.
const BOX_START: f64 = 4.0;
const BOX_TRIES: usize = 4;

/// How much larger than the limit asks the next box is (see [`Native::prove`]).
const BOX_MARGIN: f64 = 64.0;

/// A box's optimum must exceed the last one's by this factor for the search to go on.
const BOX_GROWTH: f64 = 1.5;

/// How much wider than the exact cones the bounded problem's cones are (friction and spin
/// rows scaled by `1 + WIDEN`).
const WIDEN: f64 = 1e-6;

/// How far past the amplification limit the bounded problem climbs: the margin by which a
/// point scaled back onto the polar set (by its loads' round-off) still reaches the limit.
const BOX_REACH: f64 = 2.0;

/// Where a contact's force is read from.
#[derive(Debug, Clone, Copy)]
enum Layout {
    Frictionless {
        lin: usize,
    },
    Point {
        soc: usize,
        mu: f64,
    },
    SoftLinear {
        soc: usize,
        spin: usize,
        mu: f64,
        mu_s: f64,
    },
    SoftElliptic {
        soc: usize,
        mu: f64,
        mu_s: f64,
    },
}

/// Singular values of the stacked block rows below this fraction of the largest are round-off:
/// the grasp cannot act in their directions (frictionless fingers whose normals meet at the
/// origin have moment rows of size 1e-16).
pub const RANK_TOL: f64 = 1e-14;

/// The metric of `u`-space in which the iteration works: from the singular value decomposition
/// `A = U Sigma V^T` of the stacked block rows (scaled), the coordinates
/// `y_k = sigma_k v_k^T u` for the kept singular values, so that the rows become `A V Sigma^-1`,
/// whose columns are orthonormal: `sum A^T A = I`. Grasps whose rows span decades (coincident
/// contacts, spin friction of 1e-3 mm on a grasp of 1e4 mm) then pose a well-scaled problem, and
/// `u` of size `1e5` (forces `1e5` times the wrench) costs no digits in `A u`. Coordinates from
/// `rank` on are the directions no row sees; they are held at zero.
#[derive(Debug, Clone)]
struct Metric {
    rank: usize,
    /// `v_k`: kept first (largest `sigma` first), then the dropped directions.
    v: [V6; 6],
    /// `sigma_k` for the kept directions.
    sigma: V6,
}

impl Metric {
    fn new(rows: &[V6]) -> Self {
        let identity = Metric {
            rank: 6,
            v: std::array::from_fn(|k| std::array::from_fn(|c| if c == k { 1.0 } else { 0.0 })),
            sigma: [1.0; 6],
        };
        if rows.is_empty() {
            return identity;
        }
        // At least 6 rows (zero rows change nothing): nalgebra's right singular vectors of a
        // wide matrix are not orthogonal to its rows to round-off (one soft finger, 4 rows).
        let n = rows.len().max(6);
        let m = nalgebra::DMatrix::from_fn(n, 6, |i, j| rows.get(i).map_or(0.0, |r| r[j]));
        let svd = m.svd(false, true);
        let Some(vt) = svd.v_t else {
            return identity;
        };
        let sv = &svd.singular_values;
        let smax = sv.iter().copied().fold(0.0_f64, f64::max);
        if smax.is_nan() || smax <= 0.0 || smax.is_infinite() {
            return identity;
        }
        let mut order: Vec<usize> = (0..sv.len()).collect();
        order.sort_by(|&a, &b| sv[b].total_cmp(&sv[a]));
        let rank = order.iter().filter(|&&i| sv[i] > RANK_TOL * smax).count();
        // The kept directions, then an orthonormal completion (the singular vectors of the
        // dropped values, and more if the rows were fewer than 6).
        let mut v: Vec<V6> = order
            .iter()
            .map(|&i| std::array::from_fn(|c| vt[(i, c)]))
            .collect();
        v.truncate(rank);
        for e in 0..6 {
            if v.len() == 6 {
                break;
            }
            let mut w: V6 = std::array::from_fn(|c| if c == e { 1.0 } else { 0.0 });
            for _ in 0..2 {
                for b in &v {
                    let p = dot6(b, &w);
                    for c in 0..6 {
                        w[c] -= p * b[c];
                    }
                }
            }
            let n = dot6(&w, &w).sqrt();
            if n > 1e-6 {
                v.push(w.map(|x| x / n));
            }
        }
        let mut out = identity;
        out.rank = rank;
        for (k, b) in v.iter().enumerate().take(6) {
            out.v[k] = *b;
        }
        for k in 0..rank {
            out.sigma[k] = sv[order[k]];
        }
        out
    }

    /// A row in the iteration's coordinates: `(v_k^T a / sigma_k)_k`, zero beyond the rank.
    fn row(&self, a: &V6) -> V6 {
        std::array::from_fn(|k| {
            if k < self.rank {
                dot6(&self.v[k], a) / self.sigma[k]
            } else {
                0.0
            }
        })
    }

    /// The objective `c` in the iteration's coordinates, and its part outside the rows' span
    /// (in the original coordinates).
    fn objective(&self, c: &V6) -> (V6, V6) {
        let y = self.row(c);
        let mut outside = [0.0; 6];
        for k in self.rank..6 {
            let p = dot6(&self.v[k], c);
            for i in 0..6 {
                outside[i] += p * self.v[k][i];
            }
        }
        (y, outside)
    }

    /// A point `y` of the iteration back in `u`-space (scaled rows): `sum v_k y_k / sigma_k`.
    fn point(&self, y: &V6) -> V6 {
        let mut x = [0.0; 6];
        for k in 0..self.rank {
            for i in 0..6 {
                x[i] += self.v[k][i] * y[k] / self.sigma[k];
            }
        }
        x
    }

    /// A residual of the iteration's first row back in wrench space (scaled rows):
    /// `sum v_k sigma_k r_k`.
    fn wrench(&self, r: &V6) -> V6 {
        let mut x = [0.0; 6];
        for k in 0..self.rank {
            for i in 0..6 {
                x[i] += self.v[k][i] * r[k] * self.sigma[k];
            }
        }
        x
    }
}

/// The certificates of an optimum (the ones the interior point stops on) for an answer of the
/// active-set path, checked on the blocks' rows: its forces balance `c` to [`FEAS_TOL`] (they
/// lie in the exact cones by construction), and its `y`, scaled into the exact polar set by its
/// largest load, bounds the optimum from below within [`GAP_TOL`] of their `s`, on either side
/// (forces whose `s` lies below the bound do not quite balance `c`: a residual that `y` weighs
/// makes up the difference). [`Native::accepted`] then checks the answer on the original data.
fn certify(
    blocks: &Blocks,
    metric: &Metric,
    goal: &ipm::Goal,
    c: &V6,
    answer: &active::Answer,
) -> bool {
    let mut atz = [0.0; 6];
    let mut terms = 0.0;
    let mut worst = f64::NEG_INFINITY;
    let mut i = 0;
    each_block!(ref blocks, b => {
        b.add_forces(&answer.z[i], &mut atz, &mut terms);
        worst = worst.max(b.load(&answer.y));
        i += 1;
    });
    let upper: f64 = answer.z.iter().map(|z| z[0]).sum();
    let rx: V6 = std::array::from_fn(|k| atz[k] - c[k]);
    let r = metric.wrench(&rx);
    let feasible = dot6(&r, &r).sqrt() <= FEAS_TOL * (goal.wrench + terms);
    let lower = dot6(c, &answer.y) / worst.max(1.0);
    feasible && upper > 0.0 && (upper - lower).abs() <= GAP_TOL * upper && lower < goal.limit
}

/// How a solve of the normalized problem ended.
enum End {
    /// `y`, `z` are optimal to the tolerances ([`certify`]'s).
    Optimal,
    /// `y` (the iteration's coordinates) lies in the exact polar set with an objective at the
    /// amplification limit.
    Infeasible(V6),
    /// The active set read off an iterate gave an optimum that [`certify`] accepts.
    Crossed(active::Answer),
}

/// Which way the last optimal solve found its answer (see the module's doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path {
    /// Newton's method on the optimum's active set (the main path).
    ActiveSet,
    /// The interior-point method on a working set of the blocks (many contacts).
    WorkingSet,
    /// The interior-point method on every block (the fallback).
    InteriorPoint,
}

/// The exact problem on the structure-exploiting solver (an active set, an interior point behind
/// it), as a [`Distributor`]
/// (`socp` with `--backend native`).
#[derive(Debug, Clone)]
pub struct Native {
    contacts: Vec<Contact>,
    /// The correction of an interior point's forces onto equilibrium.
    balance: sfc_core::Balance,
    layout: Vec<Layout>,
    blocks: Blocks,
    /// `D`: 1 on force rows, `1 / L` on moment rows.
    scale: V6,
    /// The iteration's coordinates (see [`Metric`]).
    metric: Metric,
    /// The last solve's `y`.
    y: V6,
    /// The last optimal solve's certified bounds on the exact least `s`.
    bounds: Option<(f64, f64)>,
    /// Whether a solve may start from the last optimum (see [`Native::warm_start`]).
    warm: bool,
    /// Whether the blocks hold an optimum to start from.
    warm_ready: bool,
    /// Warm or cold, by the mean iterations of each.
    start: StartChoice,
    /// The main path: Newton's method on the optimum's active set (`None` where the rows do not
    /// span `u`-space; every solve then runs the interior-point method).
    active: Option<active::ActiveSet>,
    /// From the last optimum's active set or the LP's, by the work of each.
    active_start: StartChoice,
    /// Which way the last optimal solve went.
    path: Option<Path>,
}

/// Contacts that agree to this (positions relative to the characteristic length, frames and
/// friction coefficients relative) are one contact twice.
pub const SNAP: f64 = 1e-10;

/// `contacts` with every contact that repeats an earlier one to [`SNAP`] replaced by that one.
/// Two copies a hair apart (1e-12 of the grasp's size) give the stacked rows a singular value
/// of that size, which the metric ([`Metric`]) would blow up to 1 and with it the round-off of
/// every row; exact copies give a zero singular value, which it drops. The forces found balance
/// the snapped grasp; [`Native::accepted`] balances them onto the original one and checks them
/// there.
fn snapped(contacts: &[Contact], length: f64) -> Vec<Contact> {
    let close = |a: &Vec3, b: &Vec3, scale: f64| (a - b).norm() <= SNAP * scale;
    let same_model = |a: &Model, b: &Model| {
        let near = |x: f64, y: f64| (x - y).abs() <= SNAP * x.abs().max(y.abs());
        match (*a, *b) {
            (Model::Frictionless, Model::Frictionless) => true,
            (Model::Point { mu: x }, Model::Point { mu: y }) => near(x, y),
            (Model::SoftLinear { mu: x, mu_s: p }, Model::SoftLinear { mu: y, mu_s: q })
            | (Model::SoftElliptic { mu: x, mu_s: p }, Model::SoftElliptic { mu: y, mu_s: q }) => {
                near(x, y) && near(p, q)
            }
            _ => false,
        }
    };
    let mut out: Vec<Contact> = Vec::with_capacity(contacts.len());
    for c in contacts {
        let twin = out.iter().find(|d| {
            close(c.position(), d.position(), length)
                && close(c.normal(), d.normal(), 1.0)
                && close(c.o(), d.o(), 1.0)
                && same_model(c.model(), d.model())
        });
        out.push(twin.cloned().unwrap_or_else(|| c.clone()));
    }
    out
}

fn scaled_column(g: &nalgebra::Matrix6x4<f64>, k: usize, d: &V6, factor: f64) -> V6 {
    std::array::from_fn(|r| g[(r, k)] * d[r] * factor)
}

impl Native {
    /// The method for a grasp of `contacts`: the blocks and their rows, once. A contact that
    /// repeats an earlier one to `SNAP = 1e-10` (`snapped`) gets that one's rows.
    pub fn new(contacts: Vec<Contact>) -> Self {
        let length = sfc_core::characteristic_length(&contacts);
        let inv = 1.0 / length;
        let scale = [1.0, 1.0, 1.0, inv, inv, inv];
        let mut blocks = Blocks::default();
        let mut layout = Vec::with_capacity(contacts.len());
        for c in &snapped(&contacts, length) {
            let g = c.grasp_matrix();
            let col = |k: usize, f: f64| scaled_column(&g, k, &scale, f);
            layout.push(match *c.model() {
                Model::Frictionless => {
                    blocks.b1.push(Block::new([col(0, 1.0)]));
                    Layout::Frictionless {
                        lin: blocks.b1.len() - 1,
                    }
                }
                Model::Point { mu } => {
                    blocks
                        .b3
                        .push(Block::new([col(0, 1.0), col(1, mu), col(2, mu)]));
                    Layout::Point {
                        soc: blocks.b3.len() - 1,
                        mu,
                    }
                }
                Model::SoftLinear { mu, mu_s } => {
                    blocks
                        .b3
                        .push(Block::new([col(0, 1.0), col(1, mu), col(2, mu)]));
                    blocks.b2.push(Block::new([col(0, 1.0), col(3, mu_s)]));
                    Layout::SoftLinear {
                        soc: blocks.b3.len() - 1,
                        spin: blocks.b2.len() - 1,
                        mu,
                        mu_s,
                    }
                }
                Model::SoftElliptic { mu, mu_s } => {
                    blocks.b4.push(Block::new([
                        col(0, 1.0),
                        col(1, mu),
                        col(2, mu),
                        col(3, mu_s),
                    ]));
                    Layout::SoftElliptic {
                        soc: blocks.b4.len() - 1,
                        mu,
                        mu_s,
                    }
                }
            });
        }
        let mut all = Vec::new();
        each_block!(blocks, b => all.extend_from_slice(b.rows()));
        let metric = Metric::new(&all);
        each_block!(blocks, b => b.set_rows(b.rows().map(|row| metric.row(&row))));
        let mut rows = Vec::new();
        each_block!(blocks, b => rows.push(b.rows().to_vec()));
        let active = active::ActiveSet::new(&rows);
        Native {
            active,
            active_start: StartChoice::default(),
            path: None,
            metric,
            balance: sfc_core::Balance::new(&contacts),
            contacts,
            layout,
            blocks,
            scale,
            y: [0.0; 6],
            bounds: None,
            warm: true,
            warm_ready: false,
            start: StartChoice::default(),
        }
    }

    /// Allows the warm start (the default) or forbids it. Warm, the active-set path first tries
    /// the last optimum's active set from the last optimum (no LP), and the interior point, if
    /// it is needed, starts from the last optimum pulled back into the interior (`y = 0.9
    /// y_last`, `z` a tenth of the way to the cones' centre). Along a trajectory that is near
    /// the next optimum; for unrelated wrenches it is worse than the cold start. So each path
    /// keeps the mean work of both ways and starts warm only while warm solves are the cheaper,
    /// trying the other way every 16th solve ([`StartChoice`]).
    pub fn warm_start(mut self, warm: bool) -> Self {
        self.warm = warm;
        self
    }

    /// Turns the active-set path off: every solve runs the interior-point method (for measuring
    /// what the active set buys, and as an independent check of it).
    pub fn interior_point_only(mut self) -> Self {
        self.active = None;
        self
    }

    /// Which way the last optimal solve found its answer (`None` after a solve that found none).
    pub fn last_path(&self) -> Option<Path> {
        self.path
    }

    /// The contacts.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// The certified bounds `(lower, s)` of the last optimal solve: the answer's dual point,
    /// with its round-off bounded ([`sfc_core::exact_lower_bound`]), proves `s_exact >= lower`
    /// (weak duality); the forces returned, in the exact cones and balancing the wrench, have
    /// `s`, which is never below `lower` by more than `GAP_TOL s`. On a well-conditioned grasp
    /// `s - lower` is at most about `GAP_TOL s`; where the dual point's loads carry a large
    /// round-off the rigorous `lower` lies further below.
    pub fn bounds(&self) -> Option<(f64, f64)> {
        self.bounds
    }

    /// Whether this solve starts warm: when allowed and possible, while warm solves have been
    /// the cheaper ([`StartChoice`]).
    fn choose_warm(&mut self) -> bool {
        self.start.warm(self.warm && self.warm_ready)
    }

    /// A point `y` of the iteration in the wrench's dual units: `D x`, `x` the point of the
    /// scaled rows' `u`-space (the loads of `D x` on the original grasp are those of `y` on the
    /// iteration's rows).
    fn original_units(&self, y: &V6) -> Wrench {
        let x = self.metric.point(y);
        Wrench::from_fn(|i, _| x[i] * self.scale[i])
    }

    /// "Cannot be balanced" on the evidence of `y`, a point of the polar set (in the iteration's
    /// coordinates) whose objective reaches the amplification limit, if [`Native::prove`]
    /// proves it; otherwise the decision is not proven: [`DistributeError::Unproven`].
    fn infeasible(&self, w_ext: &Wrench, y: &V6, c: &V6, goal: &ipm::Goal) -> DistributeError {
        match self.prove(w_ext, Some(y), c, goal) {
            Some(certificate) => DistributeError::Infeasible { certificate },
            None => DistributeError::Unproven {
                method: "socp".to_string(),
            },
        }
    }

    /// The certificate of "cannot be balanced", if one that the core accepts is found
    /// ([`sfc_core::exact_certificate`]): first `y` if given (the interior point's point at the
    /// limit), back in the original units (`u = D x` has the loads of `y`, and `-w_ext^T u =
    /// scale c^T y`) and scaled onto the exact polar set, else (given or not) the core's own
    /// evidence, the ray of the circumscribed cones; then the point of the bounded problem
    /// ([`Native::bounded_point`]) in boxes grown by what each one's optimum lacks of the limit,
    /// until the objective stops growing with the box (the polar set is bounded in the
    /// objective's direction: the wrench can be balanced).
    fn prove(&self, w_ext: &Wrench, y: Option<&V6>, c: &V6, goal: &ipm::Goal) -> Option<Wrench> {
        let hint = y.map(|y| self.original_units(y));
        if let Some(u) = sfc_core::exact_certificate(&self.contacts, w_ext, hint.as_slice()) {
            return Some(u);
        }
        let (mut size, mut last) = (BOX_START, 0.0);
        for _ in 0..BOX_TRIES {
            match self.bounded_point(c, goal, size) {
                Some(Ok(y)) => {
                    let u = self.original_units(&y);
                    return sfc_core::exact_certificate(&self.contacts, w_ext, &[u]);
                }
                // Along a ray the objective grows with the box: the next box is as much larger
                // as the limit asks, and more, so that the point found is well inside the
                // polar set rather than on its boundary.
                Some(Err(q)) if q.is_finite() && q > BOX_GROWTH * last => {
                    size *= (BOX_MARGIN * BOX_REACH / q).max(4.0);
                    last = q;
                }
                _ => break,
            }
        }
        None
    }

    /// The blocks of the bounded problem: the polar set cut by the box `|x_i| <= size *
    /// MAX_AMPLIFICATION` (`x` the point in the scaled rows' `u`-space, [`Metric::point`]; a
    /// point whose objective reaches the limit has length at least `MAX_AMPLIFICATION` there),
    /// as twelve half-lines after the grasp's blocks, the cones' friction and spin rows scaled
    /// by `1 + WIDEN`.
    ///
    /// Where the polar set is unbounded along directions `d` that the objective does not see
    /// (`c^T d <= 0`) and every load decreases on, the barrier grows without bound along them:
    /// the interior point's iterate drifts out along them, until round-off at the cones'
    /// boundary stops it, or until it reaches the limit at a point `1e5` times longer than the
    /// objective needs, whose loads near 1 are computed from terms so large that their
    /// round-off exceeds the slack. In the box the barrier is bounded and the iterate stays as
    /// short as the box.
    fn bounded_blocks(&self, size: f64) -> Blocks {
        let mut blocks = self.blocks.clone();
        each_block!(blocks, b => {
            let mut rows = *b.rows();
            for row in rows.iter_mut().skip(1) {
                *row = row.map(|v| v * (1.0 + WIDEN));
            }
            b.set_rows(rows);
        });
        let bound = size * MAX_AMPLIFICATION;
        for i in 0..6 {
            let unit: V6 = std::array::from_fn(|k| if k == i { 1.0 } else { 0.0 });
            let row = self.metric.row(&unit);
            if dot6(&row, &row) > 0.0 {
                for sign in [1.0, -1.0] {
                    blocks.b1.push(Block::new([row.map(|v| sign * v / bound)]));
                }
            }
        }
        blocks
    }

    /// A point of the bounded problem's polar set ([`Native::bounded_blocks`], the box of
    /// `size`) whose objective reaches [`BOX_REACH`] times the
    /// amplification limit (`Ok`); or, if the box holds none, how far its optimum got, as a
    /// fraction of the limit (`Err`); `None` if the solve ended without either. The widened
    /// cones' polar set lies inside the exact one with a margin of `WIDEN h(g)` at every contact,
    /// so a contact whose load is near 1 at such a point is not near it in the exact cones
    /// unless its `g` is small, which keeps its round-off small too.
    fn bounded_point(&self, c: &V6, goal: &ipm::Goal, size: f64) -> Option<Result<V6, f64>> {
        let mut blocks = self.bounded_blocks(size);
        let reach = ipm::Goal {
            limit: BOX_REACH * goal.limit,
            wrench: goal.wrench,
        };
        let mut y = [0.0; 6];
        match ipm::iterate(&mut blocks, &mut y, c, &self.metric, &reach, None, None).0 {
            Ok(End::Infeasible(y)) => Some(Ok(y)),
            Ok(End::Optimal) => Some(Err(dot6(c, &y) / goal.limit)),
            _ => None,
        }
    }

    /// `D x` for a point `x` of the scaled rows' `u`-space.
    fn unscaled(&self, x: &V6) -> Wrench {
        Wrench::from_fn(|i, _| x[i] * self.scale[i])
    }

    /// The main path: the optimum from its active set (see [`active`]), accepted only through the
    /// certificates the interior-point method stops on ([`certify`]). Returns the counters
    /// (Newton steps as iterations, the LP's pivots), or `None` for the interior-point method.
    fn by_active_set(&mut self, c: &V6, goal: &ipm::Goal) -> Option<Result<Counters, V6>> {
        let set = self.active.as_mut()?;
        let warm = self.active_start.warm(self.warm && set.has_last());
        let (solved, work) = set.solve(c, warm, RAY_REACH * goal.limit);
        // A warm start is charged with everything it cost, a failed guess from the last
        // optimum and the LPs after it included.
        self.active_start.record(warm, work);
        let answer = match solved? {
            active::Solved::Optimal(answer) => answer,
            active::Solved::Unbounded(y) => {
                set.seed_won();
                return Some(Err(y));
            }
        };
        let counters = self.accept(&answer, c, goal)?;
        if answer.lp
            && let Some(set) = self.active.as_mut()
        {
            set.seed_won();
        }
        Some(Ok(counters))
    }

    /// The interior point on a working set of blocks (for grasps of [`WORKING_MIN`] blocks or
    /// more): the most loaded blocks at the coarse LP's optimum, grown by the most loaded
    /// blocks outside it until the working set's optimum loads none of them above 1. Its
    /// optimum is then the whole problem's (the other blocks' multipliers are zero), and is
    /// accepted on the same certificates; a working set whose polar set reaches the
    /// amplification limit inside the whole polar set certifies "cannot be balanced" (returned
    /// as `Err(y)`). `None` if it ends otherwise (the whole interior point then runs).
    fn by_working_set(&mut self, c: &V6, goal: &ipm::Goal) -> Option<Result<Counters, V6>> {
        let m = self.blocks.len();
        if m < WORKING_MIN {
            return None;
        }
        let y0 = self.active.as_mut()?.lp_point(c)?;
        let loads = self.blocks.loads(&y0);
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&a, &b| loads[b].total_cmp(&loads[a]));
        let mut keep = vec![false; m];
        for &b in order.iter().take(WORKING_START) {
            keep[b] = true;
        }
        let mut iterations = 0;
        let mut size = WORKING_START.min(m);
        while size < m {
            let mut sub = self.blocks.subset(&keep);
            let mut y = [0.0; 6];
            let (end, it) = ipm::iterate(&mut sub, &mut y, c, &self.metric, goal, None, None);
            iterations += it;
            let (point, optimal) = match end {
                Ok(End::Optimal) => (y, true),
                Ok(End::Infeasible(u)) => (u, false),
                _ => return None,
            };
            let loads = self.blocks.loads(&point);
            let mut over: Vec<usize> = (0..m)
                .filter(|&b| !keep[b] && loads[b] > 1.0 + WORKING_TOL)
                .collect();
            if over.is_empty() {
                if !optimal {
                    // Scaled into the whole polar set, it must still reach the limit.
                    let worst = loads.iter().copied().fold(1.0_f64, f64::max);
                    let u = point.map(|v| v / worst);
                    return (dot6(c, &u) >= goal.limit).then_some(Err(u));
                }
                let zs = sub.multipliers();
                let mut z = vec![[0.0; 4]; m];
                let mut next = zs.iter();
                for (b, zb) in z.iter_mut().enumerate() {
                    if keep[b] {
                        *zb = *next.next()?;
                    }
                }
                let answer = active::Answer {
                    y: point,
                    z,
                    steps: 0,
                    pivots: 0,
                    lp: true,
                };
                let mut counters = self.accept(&answer, c, goal)?;
                counters.iterations = u64::from(iterations);
                return Some(Ok(counters));
            }
            over.sort_by(|&a, &b| loads[b].total_cmp(&loads[a]));
            for &b in over.iter().take(WORKING_GROW.max(size / 2)) {
                keep[b] = true;
                size += 1;
            }
        }
        None
    }

    /// The interior point on every block: warm from the last optimum where that has been the
    /// cheaper start ([`StartChoice`]), retried cold if a warm start ends without a certificate
    /// (a start near the boundary of a degenerate grasp's cones can leave no room to converge).
    /// Returns how it ended and the iterations of the last run.
    fn interior_point(&mut self, c: &V6, goal: &ipm::Goal) -> (Result<End, DistributeError>, u32) {
        let warm = self.choose_warm().then_some(WARM_THETA);
        self.warm_ready = false;
        let run = |me: &mut Self, warm: Option<f64>| {
            ipm::iterate(
                &mut me.blocks,
                &mut me.y,
                c,
                &me.metric,
                goal,
                warm,
                me.active.as_mut(),
            )
        };
        let (mut end, mut iterations) = run(self, warm);
        // A warm start that needs the cold one after it is charged with both.
        let mut spent = iterations;
        if warm.is_some() && end.is_err() {
            (end, iterations) = run(self, None);
            spent += iterations;
        }
        if matches!(end, Ok(End::Optimal)) {
            self.warm_ready = true;
            self.start.record(warm.is_some(), f64::from(spent));
        }
        (end, iterations)
    }

    /// The fallback's last resort: when the interior point ends without a certificate (an
    /// iterate rounding onto a cone's boundary near the optimum, or no convergence), the active
    /// set read off its last iterate (see [`active::ActiveSet::solve_from`]), checked alike.
    fn by_last_iterate(&mut self, c: &V6, goal: &ipm::Goal) -> Option<Counters> {
        let answer = ipm::cross(&self.blocks, &self.y, c, self.active.as_mut()?)?;
        self.accept(&answer, c, goal)
    }

    /// An answer of the active-set path, if it holds the certificates of an optimum
    /// ([`certify`]); its blocks' multipliers are then the method's state (the next warm
    /// start's, and what [`Native::accepted`] reads).
    fn accept(&mut self, answer: &active::Answer, c: &V6, goal: &ipm::Goal) -> Option<Counters> {
        if !certify(&self.blocks, &self.metric, goal, c, answer) {
            if let Some(set) = self.active.as_mut() {
                set.forget();
            }
            return None;
        }
        self.take(answer);
        Some(Counters {
            iterations: u64::from(answer.steps),
            pivots: answer.pivots,
            ..Counters::default()
        })
    }

    /// Makes a certified answer of the active-set path the method's state (the next warm
    /// start's): its multipliers in the blocks, its `y`.
    fn take(&mut self, answer: &active::Answer) {
        let mut i = 0;
        each_block!(self.blocks, b => {
            b.set_z(&answer.z[i]);
            i += 1;
        });
        self.y = answer.y;
        self.warm_ready = true;
    }

    /// The answer of an optimal solve of the normalized problem (the blocks' multipliers and
    /// `y`), accepted only on its certificate checked on the original data. Its forces (`scale`
    /// times the multipliers) are balanced onto `w_ext` on the original contacts
    /// ([`sfc_core::Balance`]: an interior point stops with its residual small against the
    /// forces, and where they dwarf the wrench it is brought to round-off of the wrench too);
    /// `y` in the wrench's dual units is the evidence, and the lower bound it proves with its
    /// round-off bounded ([`sfc_core::exact_lower_bound`]) must lie within [`GAP_TOL`] of their
    /// `s` on either side. Forces that leave their cone a little at a contact of large slack
    /// could lower `s` below the optimum by the violation times the dual load, so they are first
    /// put back into their cones, and what violation remains is weighed at its dual load
    /// ([`Native::loads_and_violation`]). An answer that fails is refused, and the method's next
    /// way is tried.
    fn accepted(
        &mut self,
        w_ext: &Wrench,
        scale: f64,
        counters: Counters,
        path: Path,
    ) -> Option<Distribution> {
        let mut forces: Vec<ContactForce> = self
            .forces()
            .into_iter()
            .map(|f| f.map(|v| v * scale))
            .collect();
        self.balance.apply(w_ext, &mut forces);
        // Into the cones: a force that the balancing left short of its cone gets the normal
        // force it lacks, in place of a pull that a large dual load would turn into a visible
        // loss of `s`; the residual that leaves is balanced again, for a few rounds (what the
        // last moves out of the cones is weighed below).
        let mut added = 0.0;
        for _ in 0..PROJECTIONS {
            let mut lacked = 0.0;
            for (c, f) in self.contacts.iter().zip(&mut forces) {
                let lack = -c.model().cone_margin(f);
                if lack > 0.0 {
                    f[0] += lack;
                    lacked += lack;
                }
            }
            if lacked == 0.0 {
                break;
            }
            added += lacked;
            self.balance.apply(w_ext, &mut forces);
        }
        let s: f64 = forces.iter().map(|f| f[0]).sum();
        let dual = self.original_units(&self.y);
        let (worst, weight) = self.loads_and_violation(&forces, &dual);
        let upper = s + weight;
        // The bound as the solve sees it (a load above 1 by no more than its round-off counted
        // as 1), and the rigorous one (every load's round-off charged).
        let nominal = -w_ext.dot(&dual) / worst;
        let lower = sfc_core::exact_lower_bound(&self.contacts, w_ext, &dual);
        // Never below the rigorous bound; above the solve's own bound by at most GAP_TOL, and
        // by the normal force put back into the cones, itself at most PROJECTED_TOL of s.
        match lower {
            Some(lower)
                if upper.is_finite()
                    && s - lower >= -GAP_TOL * s
                    && added <= PROJECTED_TOL * s
                    && upper - nominal <= GAP_TOL * upper + added =>
            {
                self.bounds = Some((lower, s));
                self.path = Some(path);
                Some(Distribution {
                    s,
                    forces,
                    counters,
                    dual: Some(dual),
                })
            }
            _ => {
                self.warm_ready = false;
                if let Some(set) = self.active.as_mut() {
                    set.forget();
                }
                None
            }
        }
    }

    /// The largest load at `dual` less its round-off (at least 1), and how much below the optimum forces that
    /// balance the wrench may lie for leaving their cones: `sum_i v_i (1 - g_n,i)`, `v_i` the
    /// normal force contact `i` lacks for its cone (`-cone_margin`, where positive) and
    /// `1 - g_n,i >= 0` its normal slack at `u`, `dual` scaled into the exact polar set
    /// (`g = G_i^T u`). With `f_i = p_i - v_i e_n`, `p_i` in the cone, weak duality at a dual
    /// optimum `u*` gives `s(f) - s* = sum_i f_i^T (e_n - G_i^T u*) >= -sum_i v_i (1 -
    /// g_n,i(u*))`; the solve's `u` stands in for `u*`, whose objective it matches to
    /// [`GAP_TOL`]. A contact of large slack (a dual load of -8000 at an idle finger) turns a
    /// violation of round-off size into a visible loss.
    fn loads_and_violation(&self, forces: &[ContactForce], dual: &Wrench) -> (f64, f64) {
        let d: [f64; 6] = std::array::from_fn(|i| dual[i]);
        let worst = self
            .contacts
            .iter()
            .map(|c| {
                let (load, err) = sfc_core::load_with_roundoff(c, dual);
                load - err
            })
            .fold(1.0_f64, f64::max);
        let u = d.map(|v| v / worst);
        let weight = self
            .contacts
            .iter()
            .zip(forces)
            .map(|(c, f)| {
                let lack = -c.model().cone_margin(f);
                if lack > 0.0 {
                    lack * (1.0 - c.dual(&u)[0]).max(0.0)
                } else {
                    0.0
                }
            })
            .sum();
        (worst, weight)
    }

    /// The forces `z` of each contact, in its `{n, o, t}` frame, for the normalized problem.
    fn forces(&self) -> Vec<ContactForce> {
        let b = &self.blocks;
        self.layout
            .iter()
            .map(|l| match *l {
                Layout::Frictionless { lin } => [b.b1[lin].z()[0], 0.0, 0.0, 0.0],
                Layout::Point { soc, mu } => {
                    let z = b.b3[soc].z();
                    [z[0], mu * z[1], mu * z[2], 0.0]
                }
                Layout::SoftLinear {
                    soc,
                    spin,
                    mu,
                    mu_s,
                } => {
                    let z = b.b3[soc].z();
                    let y = b.b2[spin].z();
                    [(z[0] + y[0]), mu * z[1], mu * z[2], mu_s * y[1]]
                }
                Layout::SoftElliptic { soc, mu, mu_s } => {
                    let z = b.b4[soc].z();
                    [z[0], mu * z[1], mu * z[2], mu_s * z[3]]
                }
            })
            .collect()
    }
}

fn failed(detail: &str) -> DistributeError {
    DistributeError::Failed {
        method: "socp".to_string(),
        detail: detail.to_string(),
    }
}

impl Distributor for Native {
    fn name(&self) -> &str {
        "socp"
    }

    /// The cascade of the module's doc, each way's answer accepted only on its certificates: the
    /// active set (from the last optimum's, or the LP's); for many contacts the interior point
    /// on a working set; the interior point on every block, whose optimum, or the active set
    /// read off its iterate at a crossover gap, is accepted; failing those, the active set read
    /// off its last iterate; then the proof that no forces balance the wrench (the interior
    /// point's point at the limit, the circumscribed cones' ray, the bounded problem).
    fn distribute(&mut self, w_ext: &Wrench) -> Result<Distribution, DistributeError> {
        if w_ext.iter().any(|x| !x.is_finite()) {
            return Err(DistributeError::NonFiniteWrench);
        }
        self.bounds = None;
        self.path = None;
        let (c, scale, goal) = match self.normalized(w_ext) {
            Ok(Normalized::Problem { c, scale, goal }) => (c, scale, goal),
            Ok(Normalized::Zero) => {
                self.bounds = Some((0.0, 0.0));
                return Ok(Distribution {
                    s: 0.0,
                    forces: vec![[0.0; 4]; self.contacts.len()],
                    counters: Counters::default(),
                    dual: Some(Wrench::zeros()),
                });
            }
            Err(e) => return Err(e),
        };
        match self.by_active_set(&c, &goal) {
            Some(Ok(k)) => {
                if let Some(d) = self.accepted(w_ext, scale, k, Path::ActiveSet) {
                    return Ok(d);
                }
            }
            // A seed LP's ray: its point lies in the exact polar set, so with its objective at
            // the limit it proves the verdict (checked on the original data) at the cost of one
            // LP on the circumscribed cones.
            Some(Err(y)) => {
                let u = self.original_units(&y);
                if let Some(certificate) = sfc_core::exact_certificate(&self.contacts, w_ext, &[u])
                {
                    self.path = Some(Path::ActiveSet);
                    return Err(DistributeError::Infeasible { certificate });
                }
            }
            None => {}
        }
        match self.by_working_set(&c, &goal) {
            Some(Ok(k)) => {
                if let Some(d) = self.accepted(w_ext, scale, k, Path::WorkingSet) {
                    return Ok(d);
                }
            }
            Some(Err(y)) => return Err(self.infeasible(w_ext, &y, &c, &goal)),
            None => {}
        }
        let (end, iterations) = self.interior_point(&c, &goal);
        let mut counters = Counters {
            iterations: u64::from(iterations),
            ..Counters::default()
        };
        let failure = match end {
            Ok(End::Optimal) => match self.accepted(w_ext, scale, counters, Path::InteriorPoint) {
                Some(d) => return Ok(d),
                None => failed("the interior point's optimum fails its check on the data"),
            },
            Ok(End::Crossed(answer)) => {
                self.take(&answer);
                counters.iterations += u64::from(answer.steps);
                match self.accepted(w_ext, scale, counters, Path::ActiveSet) {
                    Some(d) => return Ok(d),
                    None => failed("the crossover's optimum fails its check on the data"),
                }
            }
            Ok(End::Infeasible(y)) => return Err(self.infeasible(w_ext, &y, &c, &goal)),
            Err(e) => e,
        };
        // No certified optimum: the active set read off the last iterate, or, for a wrench that
        // cannot be balanced whose iterate drifted out before the limit, the bounded problem.
        if let Some(mut k) = self.by_last_iterate(&c, &goal) {
            k.iterations += u64::from(iterations);
            if let Some(d) = self.accepted(w_ext, scale, k, Path::ActiveSet) {
                return Ok(d);
            }
        }
        if let Some(certificate) = self.prove(w_ext, None, &c, &goal) {
            return Err(DistributeError::Infeasible { certificate });
        }
        Err(failure)
    }
}

/// A wrench as the iteration sees it ([`Native::normalized`]).
enum Normalized {
    /// The zero wrench: no forces at all.
    Zero,
    /// The objective `c` (the iteration's coordinates, `|c| = 1`; the least `s` is `scale`
    /// times the normalized one) and what the solve aims at.
    Problem { c: V6, scale: f64, goal: ipm::Goal },
}

impl Native {
    /// The wrench's objective in the iteration's coordinates. The part of `-D w_ext` outside the
    /// rows' span no forces make: a certificate if it is large enough for one (`u` along it, far
    /// out, has loads of round-off size), else round-off of the wrench itself if it is within
    /// the equilibrium tolerance, else no answer ([`DistributeError::Unproven`]).
    fn normalized(&self, w_ext: &Wrench) -> Result<Normalized, DistributeError> {
        let dc: V6 = std::array::from_fn(|i| -w_ext[i] * self.scale[i]);
        let size = dot6(&dc, &dc).sqrt();
        if size == 0.0 {
            return Ok(Normalized::Zero);
        }
        let (ct, outside) = self.metric.objective(&dc);
        let out = dot6(&outside, &outside).sqrt();
        if out > 0.0 {
            let u = self.unscaled(&outside.map(|v| v * MAX_AMPLIFICATION * size / (out * out)));
            if let Some(certificate) = sfc_core::exact_certificate(&self.contacts, w_ext, &[u]) {
                return Err(DistributeError::Infeasible { certificate });
            }
            if out > FEAS_TOL * size {
                return Err(DistributeError::Unproven {
                    method: "socp".to_string(),
                });
            }
        }
        let scale = dot6(&ct, &ct).sqrt();
        if scale == 0.0 {
            return Err(failed("the wrench has no component the grasp can act on"));
        }
        Ok(Normalized::Problem {
            c: ct.map(|v| v / scale),
            scale,
            goal: ipm::Goal {
                limit: MAX_AMPLIFICATION * size / scale,
                wrench: size / scale,
            },
        })
    }
}
