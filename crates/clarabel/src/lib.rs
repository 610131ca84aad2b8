//! clarabel as the workspace's methods call it (the direct 1-norm LP's interior-point backend in
//! `sfc-l1lp` and the exact problem's reference in `sfc-socp`): a solver built once per grasp
//! whose right-hand side `b` each wrench replaces, and one function that maps clarabel's status
//! onto the core's verdicts.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolution, DefaultSolver, IPSolver,
    SolverStatus, SupportedConeT,
};
use sfc_core::{Counters, DistributeError};

/// Iterations before clarabel stops (`NotConverged`).
pub const MAX_ITER: u32 = 200;

/// clarabel's settings for a problem re-solved with new right-hand sides: quiet, presolve off
/// (clarabel then allows `b` to be replaced), gap (absolute and relative) and feasibility
/// tolerances `tol`, at most [`MAX_ITER`] iterations.
fn settings(tol: f64) -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .tol_gap_abs(tol)
        .tol_gap_rel(tol)
        .tol_feas(tol)
        .max_iter(MAX_ITER)
        .build()
        .unwrap_or_default()
}

/// How a solve ended, when it decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// Solved, or "almost" solved (clarabel's reduced-accuracy stop, gap and residuals within
    /// about 1e-5): the caller judges the answer (`sfc_core::verify`).
    Solved,
    /// Primal infeasible, or almost: the caller proves it before saying so.
    Infeasible,
}

/// clarabel's solver of one grasp's problem, built once (its symbolic factorization done) and
/// re-solved for each wrench's right-hand side, for the method named `method`.
pub struct Solver {
    inner: DefaultSolver<f64>,
    method: &'static str,
}

impl std::fmt::Debug for Solver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Solver")
            .field("method", &self.method)
            .finish()
    }
}

impl Solver {
    /// The solver of `min x^T P x / 2 + q^T x, A x + s = b, s in cones` at tolerance `tol`.
    pub fn new(
        (p, q): (&CscMatrix<f64>, &[f64]),
        (a, b): (&CscMatrix<f64>, &[f64]),
        cones: &[SupportedConeT<f64>],
        tol: f64,
        method: &'static str,
    ) -> Result<Self, DistributeError> {
        let inner = DefaultSolver::new(p, q, a, b, cones, settings(tol))
            .map_err(|e| DistributeError::failed(method, format!("{e:?}")))?;
        Ok(Solver { inner, method })
    }

    /// Replaces `b`, solves, and maps clarabel's status: [`Ended`] where it decided, with the
    /// iterations; an iteration or time limit is `NotConverged`; anything else (a numerical
    /// breakdown, dual infeasibility) is `Failed`. The answer is then [`Solver::solution`].
    // clarabel's `update_b` takes a sized vector (`Vec`, not a slice).
    #[allow(clippy::ptr_arg)]
    pub fn resolve(&mut self, b: &Vec<f64>) -> Result<(Ended, Counters), DistributeError> {
        let method = self.method;
        self.inner
            .update_b(b)
            .map_err(|e| DistributeError::failed(method, format!("{e:?}")))?;
        self.inner.solve();
        let sol = &self.inner.solution;
        let counters = Counters {
            iterations: u64::from(sol.iterations),
            ..Counters::default()
        };
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Ok((Ended::Solved, counters)),
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Ok((Ended::Infeasible, counters))
            }
            SolverStatus::MaxIterations | SolverStatus::MaxTime => {
                Err(DistributeError::NotConverged {
                    method: method.to_string(),
                    detail: format!("{:?}", sol.status),
                })
            }
            other => Err(DistributeError::failed(method, format!("{other:?}"))),
        }
    }

    /// The last solve's primal `x` and dual `z` (clarabel's solution).
    pub fn solution(&self) -> &DefaultSolution<f64> {
        &self.inner.solution
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clarabel::solver::{NonnegativeConeT, ZeroConeT};

    /// `min x_0 + x_1, x_0 - x_1 = b, x >= 0`: the answer is `|b|` on one of them.
    fn problem(b: f64) -> (Solver, Vec<f64>) {
        let a = CscMatrix::new(
            3,
            2,
            vec![0, 2, 4],
            vec![0, 1, 0, 2],
            vec![1.0, -1.0, -1.0, -1.0],
        );
        let p = CscMatrix::<f64>::zeros((2, 2));
        let rhs = vec![b, 0.0, 0.0];
        let cones = [ZeroConeT(1), NonnegativeConeT(2)];
        let solver =
            Solver::new((&p, &[1.0, 1.0]), (&a, &rhs), &cones, 1e-10, "test").expect("builds");
        (solver, rhs)
    }

    #[test]
    fn a_resolve_answers_each_right_hand_side() {
        let (mut solver, mut b) = problem(1.0);
        for want in [2.0, -3.0, 0.5] {
            b[0] = want;
            let (ended, counters) = solver.resolve(&b).expect("decides");
            assert_eq!(ended, Ended::Solved);
            assert!(counters.iterations > 0);
            let x = &solver.solution().x;
            assert!((x[0] + x[1] - f64::abs(want)).abs() < 1e-8, "{x:?}");
            assert!((x[0] - x[1] - want).abs() < 1e-8, "{x:?}");
        }
    }

    #[test]
    fn an_infeasible_problem_is_said_so() {
        // x_0 = -1 with x_0 >= 0: no x.
        let a = CscMatrix::new(2, 1, vec![0, 2], vec![0, 1], vec![1.0, -1.0]);
        let p = CscMatrix::<f64>::zeros((1, 1));
        let b = vec![-1.0, 0.0];
        let cones = [ZeroConeT(1), NonnegativeConeT(1)];
        let mut solver =
            Solver::new((&p, &[1.0]), (&a, &b), &cones, 1e-10, "test").expect("builds");
        let (ended, _) = solver.resolve(&b).expect("decides");
        assert_eq!(ended, Ended::Infeasible);
    }
}
