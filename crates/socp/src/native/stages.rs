//! The ways of [`Native::decide`]'s cascade, each ending on a certified answer or handing on.

use super::active::Solved;
use super::ipm::{self, End, Problem};
use super::{Native, Path, Query, failed};
use sfc_core::{Counters, DistributeError, Distribution};

/// How the interior point on every block ended: decided, or failed after some iterations.
pub(super) enum Ended {
    Decided(Result<Distribution, DistributeError>),
    Failed(DistributeError, u32),
}

impl Native {
    /// The main path: the optimum from its active set (see `active.rs`), accepted through the
    /// certificates the interior-point method stops on and then on the original data; or a
    /// seed LP's ray, whose point lies in the exact polar set, so that with its objective at the
    /// limit it proves "cannot be balanced" (checked on the original data) at the cost of one
    /// LP on the circumscribed cones. `None` hands on.
    pub(super) fn by_active_set(
        &mut self,
        q: &Query,
    ) -> Option<Result<Distribution, DistributeError>> {
        let set = self.active.as_mut()?;
        let warm = self.active_start.warm(self.warm && set.has_last());
        let (solved, work) = set.solve(&q.p.c, warm, self.settings.ray_reach * q.p.goal.limit);
        // A warm start is charged with everything it cost, a failed guess from the last
        // optimum and the LPs after it included.
        self.active_start.record(warm, work);
        let answer = match solved? {
            Solved::Optimal(answer) => answer,
            Solved::Unbounded(y) => {
                set.seed_won();
                let u = self.original_units(&y);
                let certificate = sfc_core::exact_certificate(&self.contacts, &q.w_ext, &[u])?;
                self.path = Some(Path::ActiveSet);
                return Some(Err(DistributeError::Infeasible { certificate }));
            }
        };
        let counters = self.accept(&answer, &q.p)?;
        if answer.lp
            && let Some(set) = self.active.as_mut()
        {
            set.seed_won();
        }
        self.accepted(&q.w_ext, q.scale, counters, Path::ActiveSet)
            .map(Ok)
    }

    /// The interior point on a working set ([`Native::by_working_set`]): its optimum accepted on
    /// the original data, or its point at the limit proved. `None` hands on.
    pub(super) fn by_working_set_checked(
        &mut self,
        q: &Query,
    ) -> Option<Result<Distribution, DistributeError>> {
        match self.by_working_set(&q.p)? {
            Ok(k) => self
                .accepted(&q.w_ext, q.scale, k, Path::WorkingSet)
                .map(Ok),
            Err(y) => Some(Err(self.infeasible(&q.w_ext, &y, &q.p))),
        }
    }

    /// The interior point on every block: its optimum, or the active set read off an iterate at
    /// a crossover gap, accepted on the original data; its point at the limit proved or left
    /// [`DistributeError::Unproven`]. Otherwise its failure and iterations, for the next ways.
    pub(super) fn by_interior_point(&mut self, q: &Query) -> Ended {
        let (end, iterations) = self.interior_point(&q.p);
        let mut counters = Counters {
            iterations: u64::from(iterations),
            ..Counters::default()
        };
        let failure = match end {
            Ok(End::Optimal) => {
                match self.accepted(&q.w_ext, q.scale, counters, Path::InteriorPoint) {
                    Some(d) => return Ended::Decided(Ok(d)),
                    None => failed("the interior point's optimum fails its check on the data"),
                }
            }
            Ok(End::Crossed(answer)) => {
                self.take(&answer);
                counters.iterations += u64::from(answer.steps);
                match self.accepted(&q.w_ext, q.scale, counters, Path::ActiveSet) {
                    Some(d) => return Ended::Decided(Ok(d)),
                    None => failed("the crossover's optimum fails its check on the data"),
                }
            }
            Ok(End::Infeasible(y)) => {
                return Ended::Decided(Err(self.infeasible(&q.w_ext, &y, &q.p)));
            }
            Err(e) => e,
        };
        Ended::Failed(failure, iterations)
    }

    /// The interior point on every block: warm from the last optimum where that has been the
    /// cheaper start ([`sfc_core::StartChoice`]), retried cold if a warm start ends without a
    /// certificate (a start near the boundary of a degenerate grasp's cones can leave no room to
    /// converge). Returns how it ended and the iterations of the last run.
    fn interior_point(&mut self, p: &Problem) -> (Result<End, DistributeError>, u32) {
        let warm = self
            .start
            .warm(self.warm && self.warm_ready)
            .then_some(self.settings.warm_theta);
        self.warm_ready = false;
        let run = |me: &mut Self, warm: Option<f64>| {
            ipm::iterate(&mut me.blocks, &mut me.y, p, warm, me.active.as_mut())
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
    /// set read off its last iterate (see `ActiveSet::solve_from`), checked alike; its
    /// `iterations` are counted with it.
    pub(super) fn by_last_iterate(&mut self, q: &Query, iterations: u32) -> Option<Distribution> {
        let answer = ipm::cross(&self.blocks, &self.y, &q.p.c, self.active.as_mut()?)?;
        let mut k = self.accept(&answer, &q.p)?;
        k.iterations += u64::from(iterations);
        self.accepted(&q.w_ext, q.scale, k, Path::ActiveSet)
    }
}
