//! The certificates of an optimum: on the blocks' rows ([`certify`], the ones the interior
//! point stops on), then on the original data ([`Native::accepted`]), where an answer is never
//! returned below a rigorous lower bound.

use super::active::Answer;
use super::blocks::{Blocks, forces};
use super::cone::dot6;
use super::ipm::Problem;
use super::{Native, Path, V6};
use sfc_core::{ContactForce, Counters, Distribution, Wrench};

/// The certificates of an optimum for an answer of the active-set path, checked on the blocks'
/// rows: its forces balance `c` to `feas_tol` (they lie in the exact cones by construction),
/// and its `y`, scaled into the exact polar set by its largest load, bounds the optimum from
/// below within `gap_tol` of their `s`, on either side (forces whose `s` lies below the bound
/// do not quite balance `c`: a residual that `y` weighs makes up the difference).
/// [`Native::accepted`] then checks the answer on the original data.
pub(super) fn certify(blocks: &Blocks, p: &Problem, answer: &Answer) -> bool {
    let mut atz = [0.0; 6];
    let mut terms = 0.0;
    let mut worst = f64::NEG_INFINITY;
    let mut i = 0;
    each_block!(ref blocks, b => {
        b.add_forces(&answer.z[i], &mut atz, &mut terms);
        worst = worst.max(b.load(&answer.y));
        i += 1;
    });
    let (c, goal) = (&p.c, &p.goal);
    let upper: f64 = answer.z.iter().map(|z| z[0]).sum();
    let rx: V6 = std::array::from_fn(|k| atz[k] - c[k]);
    let r = p.metric.wrench(&rx);
    let feasible = dot6(&r, &r).sqrt() <= p.settings.feas_tol * (goal.wrench + terms);
    let lower = dot6(c, &answer.y) / worst.max(1.0);
    feasible
        && upper > 0.0
        && (upper - lower).abs() <= p.settings.gap_tol * upper
        && lower < goal.limit
}

impl Native {
    /// An answer of the active-set path, if it holds the certificates of an optimum
    /// ([`certify`]); its blocks' multipliers are then the method's state (the next warm
    /// start's, and what [`Native::accepted`] reads).
    pub(super) fn accept(&mut self, answer: &Answer, p: &Problem) -> Option<Counters> {
        if !certify(&self.blocks, p, answer) {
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
    pub(super) fn take(&mut self, answer: &Answer) {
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
    /// round-off bounded ([`sfc_core::exact_lower_bound`]) must lie within `gap_tol` of their
    /// `s` on either side. Forces that leave their cone a little at a contact of large slack
    /// could lower `s` below the optimum by the violation times the dual load, so they are first
    /// put back into their cones ([`Native::project_into_cones`]), and what violation remains is weighed
    /// at its dual load ([`Native::loads_and_violation`]). An answer that fails is refused, and
    /// the method's next way is tried.
    pub(super) fn accepted(
        &mut self,
        w_ext: &Wrench,
        scale: f64,
        counters: Counters,
        path: Path,
    ) -> Option<Distribution> {
        let mut forces: Vec<ContactForce> = forces(&self.layout, &self.blocks)
            .into_iter()
            .map(|f| f.map(|v| v * scale))
            .collect();
        self.balance.apply(w_ext, &mut forces);
        let added = self.project_into_cones(w_ext, &mut forces);
        let s: f64 = forces.iter().map(|f| f[0]).sum();
        let dual = self.original_units(&self.y);
        let (worst, weight) = self.loads_and_violation(&forces, &dual);
        let upper = s + weight;
        // The bound as the solve sees it (a load above 1 by no more than its round-off counted
        // as 1), and the rigorous one (every load's round-off charged).
        let nominal = -w_ext.dot(&dual) / worst;
        let lower = sfc_core::exact_lower_bound(&self.contacts, w_ext, &dual);
        // Never below the rigorous bound; above the solve's own bound by at most gap_tol, and
        // by the normal force put back into the cones, itself at most projected_tol of s.
        let gap = self.settings.gap_tol;
        match lower {
            Some(lower)
                if upper.is_finite()
                    && s - lower >= -gap * s
                    && added <= self.settings.projected_tol * s
                    && upper - nominal <= gap * upper + added =>
            {
                self.bounds = Some((lower, s));
                self.path = Some(path);
                Some(Distribution {
                    s,
                    forces,
                    counters,
                    dual: Some(dual),
                    degenerate: None,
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

    /// Puts balanced forces into their cones: a force that the balancing left short of its cone
    /// gets the normal force it lacks, in place of a pull that a large dual load would turn into
    /// a visible loss of `s`; the residual that leaves is balanced again, for `projections`
    /// rounds (what the last moves out of the cones is weighed by
    /// [`Native::loads_and_violation`]). Returns the normal force added.
    fn project_into_cones(&self, w_ext: &Wrench, forces: &mut [ContactForce]) -> f64 {
        let mut added = 0.0;
        for _ in 0..self.settings.projections {
            let mut lacked = 0.0;
            for (c, f) in self.contacts.iter().zip(forces.iter_mut()) {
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
            self.balance.apply(w_ext, forces);
        }
        added
    }

    /// The largest load at `dual` less its round-off (at least 1), and how much below the
    /// optimum forces that balance the wrench may lie for leaving their cones: `sum_i v_i (1 -
    /// g_n,i)`, `v_i` the normal force contact `i` lacks for its cone (`-cone_margin`, where
    /// positive) and `1 - g_n,i >= 0` its normal slack at `u`, `dual` scaled into the exact
    /// polar set (`g = G_i^T u`). With `f_i = p_i - v_i e_n`, `p_i` in the cone, weak duality at
    /// a dual optimum `u*` gives `s(f) - s* = sum_i f_i^T (e_n - G_i^T u*) >= -sum_i v_i (1 -
    /// g_n,i(u*))`; the solve's `u` stands in for `u*`, whose objective it matches to `gap_tol`.
    /// A contact of large slack (a dual load of -8000 at an idle finger) turns a violation of
    /// round-off size into a visible loss.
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
}
