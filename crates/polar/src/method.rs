//! The paper's algorithm (section 3.3), steps 1-5, as a [`Distributor`].

use crate::lp::{LpError, Outcome, PolarLp, Settings, SettingsError, V6};

use sfc_core::{Counters, DistributeError, Distribution, Distributor, Grasp, StartChoice, Wrench};

/// What Step 4 does when more than the active set lies on `H`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Step4 {
    /// Eq. (20) `lambda_1 = -W_1^+ w_ext`; if that has a negative coefficient (possible when the
    /// face of `Q` on `H` is not a simplex, docs/equations.md), take the LP's optimal basis instead and
    /// count a correction. Always returns forces in the cones.
    #[default]
    Corrected,
    /// Eq. (20) as the paper writes it, even when a coefficient is negative (the forces then
    /// leave the cones). Corrections that would have been needed are still counted. For the
    /// study of how often the paper's Step 4 fails.
    Paper,
}

/// How Step 2 ended, after its fallback ([`Polar::vertex`]).
enum Vertex {
    /// A vertex of `Q*` to read the forces off; `inside` if the walk's own vertex was (no repair
    /// was needed, so a later one may still help).
    Optimal { inside: bool },
    /// The wrench cannot be balanced.
    Infeasible,
}

/// The polar-LP method: LP (24) on the primitive wrenches, then `lambda` read off the face of
/// `Q` that the optimum `u_b` supports (steps 3-5).
#[derive(Debug, Clone)]
pub struct Polar {
    grasp: Grasp,
    lp: PolarLp,
    step4: Step4,
    warm: bool,
    name: String,
    /// Step 4's coefficients `(column, lambda)` of the last solve.
    lambda: Vec<(usize, f64)>,
    /// Per-contact sums of the residual check (reused).
    sums: Vec<(usize, V6)>,
    /// The row space of `W` when its rank is below 6 (the general solvers' rule, shared): a
    /// wrench with a component outside it cannot be balanced, and the rest is projected onto it.
    space: Option<sfc_core::RowSpace>,
    /// `|u_b| |c| / s` of the last optimal solve (scaled rows), see [`Polar::condition`].
    condition: f64,
    /// On a large grasp, warm or cold by the columns each has visited (see
    /// [`Polar::warm_start`]).
    start: StartChoice,
}

impl Polar {
    /// Step 1 is the [`Grasp`] (linearization and primitive wrenches, eq. 10 and 14); this builds
    /// the LP once, with default settings, Step 4 corrected and warm start on.
    pub fn new(grasp: Grasp) -> Self {
        // The default settings are valid by construction.
        match Self::with_settings(grasp.clone(), Settings::default()) {
            Ok(p) => p,
            Err(_) => unreachable!("default settings are valid"),
        }
    }

    /// The method with explicit solver settings, validated here.
    pub fn with_settings(grasp: Grasp, settings: Settings) -> Result<Self, SettingsError> {
        let mut lp = PolarLp::new(
            grasp.columns(),
            sfc_core::characteristic_length(grasp.contacts()),
            settings,
        )?;
        // Grasp-only work: the start vertices of cold solves. A failure here only means cold
        // solves run phase 1 from u = 0.
        if lp.prepare_starts().is_err() {
            lp.reset();
        }
        let space = sfc_core::RowSpace::new(
            grasp.columns(),
            sfc_core::characteristic_length(grasp.contacts()),
        );
        Ok(Polar {
            space: (space.rank() < 6).then_some(space),
            condition: 1.0,
            start: StartChoice::default(),
            grasp,
            lp,
            step4: Step4::Corrected,
            warm: true,
            name: "polar".to_string(),
            lambda: Vec::with_capacity(6),
            sums: Vec::with_capacity(6),
        })
    }

    /// Chooses Step 4's behaviour.
    pub fn step4(mut self, step4: Step4) -> Self {
        self.step4 = step4;
        if step4 == Step4::Paper {
            self.name = "polar-paper-step4".to_string();
        }
        self
    }

    /// Turns the warm start on (default) or off: off, every solve starts at `u = 0` and runs
    /// phase 1, as the paper's algorithm does for every point. On, a small grasp (below
    /// [`crate::lp::PRIMAL_COLD_MIN`] primitive wrenches) always continues the walk from the last
    /// vertex; a large one runs the primal simplex from the last optimum's basis (a walk's ratio
    /// test over every column per pivot would cost more than its pricing of one segment). A warm
    /// start far from the last optimum can still cost more than a cold one, so on a large grasp
    /// the method keeps the mean columns visited by warm and by cold solves and starts warm only
    /// while warm is the cheaper ([`StartChoice`]; the other way is tried now and then).
    pub fn warm_start(mut self, warm: bool) -> Self {
        self.warm = warm;
        self
    }

    /// Drops the grasp's start vertices, so that cold solves run phase 1 from `u = 0` (for
    /// measuring what the start vertices buy).
    pub fn without_starts(mut self) -> Self {
        self.lp.clear_starts();
        self
    }

    /// The relative condition number of the last optimum `s` with respect to the wrench:
    /// `kappa = |u_b| |c| / s` (rows scaled, `c = -w_ext`, `s = u_b^T c`). A perturbation `delta`
    /// of the wrench (relative) moves `s` by up to `kappa delta` (relative): two correct
    /// solvers whose feasibility tolerances differ by `delta` may differ that much. At least 1.
    pub fn condition(&self) -> f64 {
        self.condition
    }

    /// The grasp.
    pub fn grasp(&self) -> &Grasp {
        &self.grasp
    }

    /// The LP, for tests and the force-closure test.
    pub fn lp_mut(&mut self) -> &mut PolarLp {
        &mut self.lp
    }

    /// Step 4 on the face found by Step 3: `(column, lambda)` pairs and whether eq. (20) gave a
    /// negative coefficient.
    /// The coefficients are written to `self.lambda` (reused, so a solve does not allocate for
    /// them).
    fn step4_lambda(&mut self, c: &V6) -> bool {
        let k = self.lp.active_len();
        let mut active = [(0usize, 0.0f64); 6];
        for (slot, a) in active.iter_mut().zip(self.lp.active()) {
            *slot = a;
        }
        let active = &active[..k];
        self.lambda.clear();
        // Every active column is on H; if nothing else is, W_1 = W_A has independent columns and
        // eq. (20) is the unique solution, which the LP's multipliers already are.
        if self.lp.face().len() == k {
            self.lambda.extend_from_slice(active);
            return false;
        }
        let face = self.lp.face().to_vec();
        // Eq. (20) in the scaled rows (the solution set of W_1 lambda = c, hence its least-norm
        // point, does not change under row scaling): lambda_1 = W_1^+ c, by an SVD of W_1 itself.
        // (Through the Gram matrix W_1 W_1^T the condition number is squared, and grasps whose
        // spin friction dwarfs their size lost the force rows: robustness soak, seed 179.)
        let w1 = nalgebra::DMatrix::from_fn(6, face.len(), |i, k| self.lp.column(face[k])[i]);
        let svd = w1.svd(true, true);
        let smax = svd.singular_values.max();
        let b = nalgebra::DVector::from_column_slice(c);
        let sol = svd
            .solve(&b, 1e-14 * smax)
            .unwrap_or_else(|_| nalgebra::DVector::zeros(face.len()));
        let pinv: Vec<(usize, f64)> = face.iter().zip(sol.iter()).map(|(&j, &l)| (j, l)).collect();
        let total: f64 = pinv.iter().map(|(_, l)| l.abs()).sum();
        let negative = pinv.iter().any(|(_, l)| *l < -1e-9 * total);
        match (negative, self.step4) {
            (false, _) => self
                .lambda
                .extend(pinv.into_iter().map(|(j, l)| (j, l.max(0.0)))),
            (true, Step4::Paper) => self.lambda.extend(pinv),
            (true, Step4::Corrected) => self.lambda.extend_from_slice(active),
        }
        negative
    }
}

/// Step 4's coefficients are refined when the equality rows miss `c` by more than this
/// (relative to `|c|` plus the size of the terms): the product-form `B^-1` loses accuracy when
/// `W_1` is ill-conditioned (coincident contacts, friction over many decades: found by the
/// robustness proptest, seed 295061857, `s` off by 7e-7).
const REFINE_TOL: f64 = 1e-13;

/// A vertex that leaves `Q*` by at most this (relative to the right-hand sides 1) is accepted
/// when the primal simplex cannot repair it: its `s` is then within this fraction of the optimum.
const GAP_TOL: f64 = 1e-7;

/// ... and to this relative to `|c|` alone (looser: where forces dwarf the wrench, round-off of
/// the terms is this large; a solve that meets both costs no refinement step).
const PLAIN_TOL: f64 = 1e-11;

/// After refinement the rows must hold to this (same measure), or the answer is not returned:
/// a `Failed` status, never forces that do not balance the wrench.
const RESIDUAL_TOL: f64 = 1e-7;

/// The residual vector; the larger of `|c - sum_j lambda_j w_j|_1 / (|c|_1 + sum_i |sum_{j of
/// contact i} lambda_j w_j|_1)` and `|c - sum_j lambda_j w_j|_1 / (|c|_1 + 1e-5 sum_j lambda_j
/// |w_j|_1)` (what the residual check demands); and the first alone (what refinement aims at): the terms are summed per contact, as `verify` weighs them, so that edges of
/// one contact that cancel (a friction coefficient of 6e8: found by the fuzzer) do not make the
/// residual look small. `sums` is a reused buffer.
fn residual(
    c: &V6,
    lambda: &[(usize, f64)],
    lp: &PolarLp,
    grasp: &Grasp,
    sums: &mut Vec<(usize, V6)>,
) -> (V6, f64, f64) {
    let mut r = *c;
    sums.clear();
    for &(j, l) in lambda {
        let col = lp.column(j);
        let (contact, _) = grasp.edge_of(j);
        let slot = match sums.iter().position(|(i, _)| *i == contact) {
            Some(p) => p,
            None => {
                sums.push((contact, [0.0; 6]));
                sums.len() - 1
            }
        };
        for i in 0..6 {
            r[i] -= l * col[i];
            sums[slot].1[i] += l * col[i];
        }
    }
    let cabs = c.iter().map(|x| x.abs()).sum::<f64>();
    let size = cabs
        + sums
            .iter()
            .map(|(_, w)| w.iter().map(|x| x.abs()).sum::<f64>())
            .sum::<f64>();
    let terms: f64 = lambda
        .iter()
        .map(|&(j, l)| l.abs() * lp.column(j).iter().map(|x| x.abs()).sum::<f64>())
        .sum();
    let rabs = r.iter().map(|x| x.abs()).sum::<f64>();
    // Relative to the per-contact terms, and to |c| with only the round-off of the edge terms
    // allowed beside it (1e-12 of them at RESIDUAL_TOL): where the terms are 1e3 times the
    // wrench, the first alone let a wrong face's forces miss the wrench by 6e-6 of its size
    // (robustness soak, seeds 249849, 179719).
    let strict = cabs + 1e-5 * terms;
    let contact = rabs / size.max(f64::MIN_POSITIVE);
    (
        r,
        contact.max(rabs / strict.max(f64::MIN_POSITIVE)),
        contact,
    )
}

impl Polar {
    /// Iterative refinement of `self.lambda` on its support: least-squares corrections from a
    /// fresh SVD of the support's columns (at most two), negative results clamped to zero; kept
    /// only if the residual falls. Cheap when not needed: one residual, six dot products.
    /// Returns the final relative residual.
    fn refine(&mut self, c: &V6) -> f64 {
        let (mut r, mut rel, mut contact) =
            residual(c, &self.lambda, &self.lp, &self.grasp, &mut self.sums);
        let cabs = c
            .iter()
            .map(|x| x.abs())
            .sum::<f64>()
            .max(f64::MIN_POSITIVE);
        let plain = |r: &V6| r.iter().map(|x| x.abs()).sum::<f64>() / cabs;
        for _ in 0..3 {
            // Both measures: relative to the terms (what the residual check demands) and to
            // |c| alone, for where the terms are 1e5 times the wrench (coincident contacts) and a
            // residual small beside them still moves s by 1e-6 (robustness soak, seed 171557).
            if (contact <= REFINE_TOL && plain(&r) <= PLAIN_TOL) || self.lambda.is_empty() {
                break;
            }
            let cols: Vec<usize> = self.lambda.iter().map(|&(j, _)| j).collect();
            let a = nalgebra::DMatrix::from_fn(6, cols.len(), |i, k| self.lp.column(cols[k])[i]);
            let b = nalgebra::DVector::from_column_slice(&r);
            let Ok(delta) = a.svd(true, true).solve(&b, 1e-15) else {
                break;
            };
            let trial: Vec<(usize, f64)> = self
                .lambda
                .iter()
                .zip(delta.iter())
                .map(|(&(j, l), d)| (j, (l + d).max(0.0)))
                .collect();
            let (r2, rel2, contact2) = residual(c, &trial, &self.lp, &self.grasp, &mut self.sums);
            if plain(&r2) >= plain(&r) {
                break;
            }
            self.lambda = trial;
            r = r2;
            rel = rel2;
            contact = contact2;
        }
        rel
    }

    /// Step 4 on the whole face when eq. (20) and its refinement do not balance the wrench (a
    /// degenerate vertex whose basis misses a direction the face has: symmetric rings,
    /// duplicated contacts, columns over many decades; robustness soak, seed 2769): nonnegative
    /// least squares on `W_1` ([`sfc_core::nnls`]). Any nonnegative solution on the face is
    /// optimal (`1^T lambda = u_b^T c`). Kept if its residual is smaller; returns the residual.
    fn on_face(&mut self, c: &V6) -> f64 {
        let face = self.lp.face().to_vec();
        let trial = self.nnls_on(&face, c);
        let (_, before, _) = residual(c, &self.lambda, &self.lp, &self.grasp, &mut self.sums);
        let (_, after, _) = residual(c, &trial, &self.lp, &self.grasp, &mut self.sums);
        if after < before {
            self.lambda = trial;
            after
        } else {
            before
        }
    }

    /// Whether `c` (unscaled) lies within [`sfc_core::CONE_TOL`] of the cone of the primitive
    /// wrenches, by nonnegative least squares on all of them, with forces within
    /// [`sfc_core::MAX_AMPLIFICATION`]: the last word when both simplex methods are undecided
    /// (rare: it costs a pass of NNLS over `W`).
    fn within_cone(&mut self, c: &V6) -> bool {
        let scaled: V6 = std::array::from_fn(|i| c[i] * self.lp.scale()[i]);
        let cols: Vec<Vec<f64>> = (0..self.lp.len())
            .map(|j| self.lp.column(j).to_vec())
            .collect();
        let sol = sfc_core::nnls(&cols, &scaled);
        // Balanced only within the shared amplification guard, like every answer (NNLS's
        // lambda costs at least the optimum, so past the limit so is the optimum).
        let cnorm = scaled.iter().map(|x| x * x).sum::<f64>().sqrt();
        let s_unit = sol.x.iter().sum::<f64>() / cnorm.max(f64::MIN_POSITIVE);
        sol.residual <= sfc_core::CONE_TOL && s_unit <= sfc_core::MAX_AMPLIFICATION
    }

    /// See the call in `distribute`: lambda on the tight face if the face pass's lambda costs
    /// more than `u_b^T c` and the tight face balances the wrench as well.
    fn tighten(&mut self, c: &V6) {
        let s: f64 = self.lambda.iter().map(|(_, l)| l).sum();
        let u = *self.lp.u();
        let cu: f64 = c.iter().zip(&u).map(|(a, b)| a * b).sum();
        if s - cu <= 1e-8 * s.abs() {
            return;
        }
        let tight = self.lp.settings_face_tol().max(self.lp.round_off());
        let face: Vec<usize> = self
            .lp
            .face()
            .to_vec()
            .into_iter()
            .filter(|&j| self.lp.slack(j) <= tight)
            .collect();
        let trial = self.nnls_on(&face, c);
        let (_, rel, _) = residual(c, &trial, &self.lp, &self.grasp, &mut self.sums);
        let s2: f64 = trial.iter().map(|(_, l)| l).sum();
        if rel <= RESIDUAL_TOL && s2 < s {
            self.lambda = trial;
        }
    }

    /// `lambda >= 0` on the columns `face` by nonnegative least squares ([`sfc_core::nnls`]),
    /// as `(column, lambda)` pairs with `lambda > 0`.
    fn nnls_on(&self, face: &[usize], c: &V6) -> Vec<(usize, f64)> {
        let cols: Vec<Vec<f64>> = face.iter().map(|&j| self.lp.column(j).to_vec()).collect();
        let sol = sfc_core::nnls(&cols, c);
        face.iter()
            .zip(sol.x)
            .filter(|(_, l)| *l > 0.0)
            .map(|(&j, l)| (j, l))
            .collect()
    }

    /// Step 2's vertex, judged on Step 3's pass: `u_b` must lie in `Q*` (22). A walk that ends
    /// outside it, or reports "unbounded", may have passed a constraint whose pivot was below its
    /// tolerance (columns over many decades), and the fallback decides, in this order:
    ///
    /// 1. the primal simplex, which prices every constraint: it repairs the vertex, or its phase
    ///    1 cannot carry the wrench, and the wrench cannot be balanced (a walk that ended just
    ///    outside `Q*`: robustness soak, seed 66872);
    /// 2. undecided, the wrench's distance from the cone of `W` decides whether it can be
    ///    balanced at all (seed 66872: the primal simplex's basis lost its digits; seed 260234:
    ///    a warm walk's "unbounded" was wrong);
    /// 3. balanceable but the primal simplex cannot say how cheaply: the walk's vertex again,
    ///    from a cold start, accepted if it leaves `Q*` by at most `GAP_TOL` (then
    ///    `u / (1 + violation)` is feasible for (24), so `s` is within `GAP_TOL` of the optimum:
    ///    seed 87375, 2.8e-9); otherwise `Failed`.
    fn vertex(&mut self, outcome: Outcome, c: &V6) -> Result<Vertex, DistributeError> {
        if outcome == Outcome::Optimal && self.lp.violation() <= self.lp.violation_tolerance() {
            return Ok(Vertex::Optimal { inside: true });
        }
        let repaired = self
            .lp
            .repair(c)
            .map_err(|e| self.failed(format!("primal simplex: {e}")))?;
        match repaired {
            Some(Outcome::Optimal) => Ok(Vertex::Optimal { inside: false }),
            Some(Outcome::Unbounded) => Ok(Vertex::Infeasible),
            None if !self.within_cone(c) => Ok(Vertex::Infeasible),
            None => {
                self.lp.reset();
                let again = self.lp.solve(c).ok();
                let by = self.lp.violation();
                if again != Some(Outcome::Optimal) || by > GAP_TOL {
                    return Err(self.failed(format!(
                        "the optimal vertex leaves Q* by {by:e} and the primal simplex could not repair it"
                    )));
                }
                Ok(Vertex::Optimal { inside: false })
            }
        }
    }

    /// Steps 3-4 on the vertex: `W_1` on `H`, `lambda_1` from eq. (20) (corrected if negative),
    /// then, while the wrench is not balanced to `RESIDUAL_TOL`, in this order: refinement on
    /// the active columns; NNLS on the whole face; and if the face itself is wrong (a warm
    /// walk's vertex whose multipliers lost their digits, `inside` and not yet repaired), once
    /// more from the primal simplex's vertex. Returns whether eq. (20) needed the correction;
    /// `pivots` gains the primal simplex's.
    fn face_lambda(
        &mut self,
        scaled: &V6,
        c: &V6,
        inside: bool,
        pivots: &mut u64,
    ) -> Result<bool, DistributeError> {
        let mut corrected = self.step4_lambda(scaled);
        if self.step4 == Step4::Paper && corrected {
            return Ok(corrected);
        }
        let mut rel = self.refine(scaled);
        if rel > RESIDUAL_TOL {
            rel = rel.min(self.on_face(scaled));
        }
        if rel > RESIDUAL_TOL && inside {
            let repaired = self
                .lp
                .repair(c)
                .map_err(|e| self.failed(format!("primal simplex: {e}")))?;
            if repaired == Some(Outcome::Optimal) {
                *pivots += self.lp.pivots();
                corrected = self.step4_lambda(scaled);
                rel = self.refine(scaled);
                if rel > RESIDUAL_TOL {
                    rel = rel.min(self.on_face(scaled));
                }
            }
        }
        if rel > RESIDUAL_TOL {
            return Err(self.failed(format!(
                "Step 4 balances the wrench only to {rel:e} (relative)"
            )));
        }
        Ok(corrected)
    }

    /// "Cannot be balanced", with the certificate that proves it where one is found
    /// ([`sfc_core::linearized_certificate`]: the walk's vertex `u_b` when the optimum is past
    /// the amplification limit, the ray of the wrench's component outside the row space of a
    /// rank-deficient `W`, else the ray of the wrench's least distance from the cone of `W`).
    /// Where none holds (on some degenerate grasps the rays are too short for their round-off)
    /// the verdict is not proven: [`DistributeError::Unproven`].
    fn infeasible(&self, w_ext: &Wrench) -> DistributeError {
        let scale = self.lp.scale();
        let u = self.lp.u();
        let mut hints = vec![Wrench::from_fn(|i, _| u[i] * scale[i])];
        hints.extend(self.space.as_ref().map(|s| s.outside_ray(w_ext)));
        match sfc_core::linearized_certificate(&self.grasp, w_ext, &hints) {
            Some(certificate) => DistributeError::Infeasible { certificate },
            None => DistributeError::Unproven {
                method: self.name.clone(),
            },
        }
    }

    /// Whether the optimum just found is degenerate ([`Distribution::degenerate`]): it is unique
    /// and strictly complementary exactly when six columns are within
    /// [`sfc_core::gradient::TIGHT`] of the plane `w^T u_b = 1` (then they are the vertex's basis,
    /// independent, and the only columns the forces can use) and each carries a force above
    /// `TIGHT` of the largest. A rank-deficient `W` has no vertex: always degenerate.
    fn degenerate(&mut self) -> bool {
        let top = self.lambda.iter().map(|&(_, l)| l).fold(0.0, f64::max);
        self.space.is_some()
            || self.lp.near_face() != 6
            || self.lambda.len() != 6
            || self
                .lambda
                .iter()
                .any(|&(_, l)| l.is_nan() || l <= sfc_core::gradient::TIGHT * top)
    }

    fn failed(&self, detail: String) -> DistributeError {
        DistributeError::Failed {
            method: self.name.clone(),
            detail,
        }
    }
}

impl Distributor for Polar {
    fn name(&self) -> &str {
        &self.name
    }

    fn distribute(&mut self, w_ext: &Wrench) -> Result<Distribution, DistributeError> {
        if w_ext.iter().any(|x| !x.is_finite()) {
            return Err(DistributeError::NonFiniteWrench);
        }
        let large = self.lp.len() >= crate::lp::PRIMAL_COLD_MIN;
        let warm = self.warm && (!large || self.start.warm(self.lp.active_len() == 6));
        if !warm {
            self.lp.reset();
        }
        let original = *w_ext;
        // A rank-deficient W: the component of w_ext outside its row space decides "cannot be
        // balanced" by the same tolerance as every other method (sfc_core::RowSpace), not by
        // whether the walk's round-off finds an unbounded direction; the rest is what (24) sees.
        let projected;
        let w_ext = match &self.space {
            None => w_ext,
            Some(space) => {
                projected = match space.project(w_ext) {
                    Some(p) => p,
                    None => {
                        return Err(self.infeasible(w_ext));
                    }
                };
                &projected
            }
        };
        // Step 2: LP (24), maximize -w_ext^T u subject to w_ij^T u <= 1.
        let c: V6 = std::array::from_fn(|i| -w_ext[i]);
        let outcome = self.lp.solve(&c).map_err(|e| match e {
            LpError::PivotLimit(_) => DistributeError::NotConverged {
                method: self.name.clone(),
                detail: e.to_string(),
            },
            LpError::Dependent => self.failed(e.to_string()),
        })?;
        if large && self.warm {
            self.start.record(warm, self.lp.work() as f64);
        }
        // Step 3's check of the vertex (with its fallback), then Steps 3-4 on it.
        let inside = match self.vertex(outcome, &c)? {
            Vertex::Optimal { inside } => inside,
            Vertex::Infeasible => return Err(self.infeasible(&original)),
        };
        let mut pivots = self.lp.pivots();
        let scaled: V6 = std::array::from_fn(|i| c[i] * self.lp.scale()[i]);
        let corrected = self.face_lambda(&scaled, &c, inside, &mut pivots)?;
        // Where |u_b| is large the face tolerance is loose (1e-13 |w| |u_b|), and lambda may use
        // columns that are not quite on H: then s = 1^T lambda exceeds u_b^T c by their slack.
        // Once more on the columns within round-off of H (robustness soak, seed 171557: 1.5e-6).
        self.tighten(&scaled);
        // The same amplification guard as the general solvers (sfc_core::RowSpace::believable):
        // forces 1e8 times the wrench are round-off of nearly dependent columns, not an answer.
        let cnorm = scaled.iter().map(|x| x * x).sum::<f64>().sqrt();
        let s_scaled: f64 = self.lambda.iter().map(|(_, l)| l).sum();
        if cnorm > 0.0 && s_scaled / cnorm > sfc_core::MAX_AMPLIFICATION {
            return Err(self.infeasible(&original));
        }
        let unorm = self.lp.u().iter().map(|x| x * x).sum::<f64>().sqrt();
        self.condition = if s_scaled > 0.0 {
            unorm * cnorm / s_scaled
        } else {
            1.0
        };
        // Step 5: forces by eq. (11); s by eq. (17). The dual point is the LP's `u_b` in the
        // wrench's dual units.
        let forces = self.grasp.forces_from_sparse(self.lambda.iter().copied());
        let s = forces.iter().map(|f| f[0]).sum();
        let degenerate = self.degenerate();
        let (u, scale) = (self.lp.u(), self.lp.scale());
        Ok(Distribution {
            s,
            forces,
            counters: Counters {
                pivots,
                iterations: 0,
                step4_corrections: u64::from(corrected),
            },
            dual: Some(Wrench::from_fn(|i, _| scale[i] * u[i])),
            degenerate: Some(degenerate),
        })
    }
}
