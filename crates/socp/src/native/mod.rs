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
//! two blocks `s = e - A u` in a second-order cone (`cone.rs`): soft-elliptic one 4-D block with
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
//! 1. **The active set** (`active.rs`): LP (24) on an inner polyhedral approximation of the exact
//!    polar set, solved by the polar method's LP, names the blocks that are tight at the
//!    optimum and gives a point near it; Newton's method on the optimality conditions of those
//!    blocks (a system of `6 + k` unknowns, `k` the tight blocks' multipliers) then converges
//!    quadratically to the exact optimum. Along a trajectory the last optimum's active set is
//!    the guess, and the LP is not solved at all. Its cost does not grow with `m` but for one
//!    pass over the blocks to check the answer, and the LP's.
//! 2. **The interior point** (`ipm.rs`, the fallback, when the active set's answer fails a
//!    certificate or the LP has no optimum): a primal-dual path-following method with
//!    Nesterov-Todd scaling and Mehrotra's predictor-corrector (as in ECOS and Clarabel), whose
//!    iterates keep `s = e - A u` exactly primal feasible from the start `u = 0`, `s = e`
//!    (perfectly centred, because the right-hand sides are `e`), and whose multipliers `z`
//!    converge to the forces; a wrench that cannot be balanced drives `c^T u` up to the
//!    amplification limit inside the polar set. Each iteration's Newton system is the
//!    least-squares problem `B dx = b` in six unknowns, `B = W^-1 A` the blocks' rows scaled by
//!    their Nesterov-Todd scaling (written in one pass over the blocks, `N` rows per block),
//!    solved by a Householder factorization of `B` (`lsq.rs`; never its normal equations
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
//!
//! # Files
//!
//! One concept each: `metric.rs` (the whitening of `u`-space), `blocks.rs` (the grasp's blocks
//! and where each force is read from), `block.rs` and `cone.rs` (one block and the second-order
//! cone's algebra), `seed.rs` (the seed LPs), `active.rs` (the active set's states and repairs),
//! `newton.rs` (its Newton step) and `dense.rs` (the dense kernels under it), `ipm.rs` (the
//! interior point) and `lsq.rs` (its least-squares system), `working.rs` (the working set),
//! `bounded.rs` (the bounded problem and the proof of infeasibility), `check.rs` (the
//! certificates), and `settings.rs` (every tolerance and limit, validated once).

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
mod blocks;
mod bounded;
mod check;
mod cone;
mod dense;
mod ipm;
mod lsq;
mod metric;
mod newton;
mod seed;
mod settings;
mod stages;
mod working;

use blocks::{Blocks, Layout};
use cone::dot6;
use ipm::{Goal, Problem};
use metric::Metric;
use sfc_core::{
    Contact, Counters, DistributeError, Distribution, Distributor, MAX_AMPLIFICATION, StartChoice,
    Wrench,
};

pub use settings::{Settings, SettingsError};

/// A 6-vector: a scaled wrench or a point of `u`-space.
pub(crate) type V6 = [f64; 6];

/// The relative duality gap at which a solve stops by default: `s - c^T u <= GAP_TOL * s`
/// ([`Settings::gap_tol`]).
pub const GAP_TOL: f64 = 1e-9;

/// The most normal force (relative to `s`) that putting an answer's forces back into their
/// cones may add by default ([`Settings::projected_tol`]): such an answer is never below the
/// optimum, and above it by at most `GAP_TOL` plus what was added.
pub const PROJECTED_TOL: f64 = 8.0 * GAP_TOL;

/// The equilibrium residual of the forces at which a solve may stop by default, relative to the
/// terms it sums: `|D (sum_i G_i f_i + w_ext)| <= FEAS_TOL (|D w_ext| + sum_blocks |D G
/// f_block|)`, moment rows over the grasp's characteristic length as in [`sfc_core::verify`]
/// ([`Settings::feas_tol`]).
pub const FEAS_TOL: f64 = 1e-9;

/// Iterations before a solve gives up by default (`NotConverged`); a well-posed solve needs 8
/// to 20 ([`Settings::max_iter`]).
pub const MAX_ITER: u32 = 100;

/// Singular values of the stacked block rows below this fraction of the largest are round-off
/// by default ([`Settings::rank_tol`]): the grasp cannot act in their directions (frictionless
/// fingers whose normals meet at the origin have moment rows of size 1e-16).
pub const RANK_TOL: f64 = 1e-14;

/// Contacts that agree to this by default (positions relative to the characteristic length,
/// frames and friction coefficients relative) are one contact twice ([`Settings::snap`]).
pub const SNAP: f64 = 1e-10;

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
/// it), as a [`Distributor`] (`socp` with `--backend native`).
#[derive(Debug, Clone)]
pub struct Native {
    contacts: Vec<Contact>,
    settings: Settings,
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

impl Native {
    /// The method for a grasp of `contacts` with the default [`Settings`]: the blocks and their
    /// rows, once. A contact that repeats an earlier one to [`SNAP`] gets that one's rows.
    pub fn new(contacts: Vec<Contact>) -> Self {
        Self::build(contacts, Settings::default())
    }

    /// The method with `settings`, checked once here ([`Settings::validate`]).
    pub fn with_settings(
        contacts: Vec<Contact>,
        settings: Settings,
    ) -> Result<Self, SettingsError> {
        settings.validate()?;
        Ok(Self::build(contacts, settings))
    }

    fn build(contacts: Vec<Contact>, settings: Settings) -> Self {
        let length = sfc_core::characteristic_length(&contacts);
        let inv = 1.0 / length;
        let scale = [1.0, 1.0, 1.0, inv, inv, inv];
        let (mut blocks, layout) = blocks::build(&contacts, &scale, length, settings.snap);
        let mut all = Vec::new();
        each_block!(blocks, b => all.extend_from_slice(b.rows()));
        let metric = Metric::new(&all, settings.rank_tol);
        each_block!(blocks, b => b.set_rows(b.rows().map(|row| metric.row(&row))));
        let mut rows = Vec::new();
        each_block!(blocks, b => rows.push(b.rows().to_vec()));
        Native {
            active: active::ActiveSet::new(&rows, settings),
            active_start: StartChoice::default(),
            path: None,
            metric,
            balance: sfc_core::Balance::new(&contacts),
            contacts,
            settings,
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
    /// trying the other way now and then ([`StartChoice`]).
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

    /// The settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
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

    /// A point `y` of the iteration in the wrench's dual units: `D x`, `x` the point of the
    /// scaled rows' `u`-space (the loads of `D x` on the original grasp are those of `y` on the
    /// iteration's rows).
    fn original_units(&self, y: &V6) -> Wrench {
        self.unscaled(&self.metric.point(y))
    }

    /// `D x` for a point `x` of the scaled rows' `u`-space.
    fn unscaled(&self, x: &V6) -> Wrench {
        Wrench::from_fn(|i, _| x[i] * self.scale[i])
    }

    /// The cascade of the module's doc, in this order, each way's answer accepted only on its
    /// certificates checked on the original data, and the first that decides ending it:
    ///
    /// 1. the active set, from the last optimum's or the seed LPs' guess (or a seed LP's ray,
    ///    the proof that no forces balance the wrench);
    /// 2. for many contacts, the interior point on a working set;
    /// 3. the interior point on every block: its optimum, its point at the amplification
    ///    limit, or the active set read off an iterate at a crossover gap;
    /// 4. the active set read off the interior point's last iterate;
    /// 5. the proof that no forces balance the wrench from the circumscribed cones' ray or the
    ///    bounded problem.
    ///
    /// A wrench that none of them decides gets the interior point's failure.
    fn decide(&mut self, q: &Query) -> Result<Distribution, DistributeError> {
        if let Some(end) = self.by_active_set(q) {
            return end;
        }
        if let Some(end) = self.by_working_set_checked(q) {
            return end;
        }
        let (failure, iterations) = match self.by_interior_point(q) {
            stages::Ended::Decided(end) => return end,
            stages::Ended::Failed(failure, iterations) => (failure, iterations),
        };
        if let Some(d) = self.by_last_iterate(q, iterations) {
            return Ok(d);
        }
        match self.prove(&q.w_ext, None, &q.p) {
            Some(certificate) => Err(DistributeError::Infeasible { certificate }),
            None => Err(failure),
        }
    }
}

fn failed(detail: &str) -> DistributeError {
    DistributeError::failed("socp", detail)
}

impl Distributor for Native {
    fn name(&self) -> &str {
        "socp"
    }

    /// The wrench normalized (the zero wrench and one outside the grasp's span are decided
    /// there), then the cascade of `Native::decide` (the module's doc gives its order).
    fn distribute(&mut self, w_ext: &Wrench) -> Result<Distribution, DistributeError> {
        if w_ext.iter().any(|x| !x.is_finite()) {
            return Err(DistributeError::NonFiniteWrench);
        }
        self.bounds = None;
        self.path = None;
        match self.normalized(w_ext)? {
            Some(q) => self.decide(&q),
            None => {
                self.bounds = Some((0.0, 0.0));
                Ok(Distribution {
                    s: 0.0,
                    forces: vec![[0.0; 4]; self.contacts.len()],
                    counters: Counters::default(),
                    dual: Some(Wrench::zeros()),
                    degenerate: None,
                })
            }
        }
    }
}

/// One wrench as the cascade sees it: the original wrench, the factor from the normalized
/// problem's `s` to the original's, and the normalized problem.
struct Query {
    w_ext: Wrench,
    scale: f64,
    p: Problem,
}

impl Native {
    /// The wrench's normalized problem (`None` for the zero wrench: no forces at all). The part
    /// of `-D w_ext` outside the rows' span no forces make: a certificate if it is large enough
    /// for one (`u` along it, far out, has loads of round-off size), else round-off of the
    /// wrench itself if it is within the equilibrium tolerance, else no answer
    /// ([`DistributeError::Unproven`]).
    fn normalized(&self, w_ext: &Wrench) -> Result<Option<Query>, DistributeError> {
        let dc: V6 = std::array::from_fn(|i| -w_ext[i] * self.scale[i]);
        let size = dot6(&dc, &dc).sqrt();
        if size == 0.0 {
            return Ok(None);
        }
        let (ct, outside) = self.metric.objective(&dc);
        let out = dot6(&outside, &outside).sqrt();
        if out > 0.0 {
            let u = self.unscaled(&outside.map(|v| v * MAX_AMPLIFICATION * size / (out * out)));
            if let Some(certificate) = sfc_core::exact_certificate(&self.contacts, w_ext, &[u]) {
                return Err(DistributeError::Infeasible { certificate });
            }
            if out > self.settings.feas_tol * size {
                return Err(DistributeError::Unproven {
                    method: "socp".to_string(),
                });
            }
        }
        let scale = dot6(&ct, &ct).sqrt();
        if scale == 0.0 {
            return Err(failed("the wrench has no component the grasp can act on"));
        }
        Ok(Some(Query {
            w_ext: *w_ext,
            scale,
            p: Problem {
                c: ct.map(|v| v / scale),
                goal: Goal {
                    limit: MAX_AMPLIFICATION * size / scale,
                    wrench: size / scale,
                },
                metric: self.metric.clone(),
                settings: self.settings,
            },
        }))
    }
}
