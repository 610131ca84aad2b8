//! The 1-norm LP on clarabel's interior-point method.

use crate::method::{Backend, Decision, L1lp, Query};
use crate::reduce::{ACCEPT_TOL, Reduced};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{NonnegativeConeT, ZeroConeT};
use sfc_clarabel::Solver;
use sfc_core::{DistributeError, Grasp};

/// The tolerances handed to clarabel (gap, absolute and relative, and feasibility).
pub const CLARABEL_TOL: f64 = 1e-10;

/// The relative accuracy of `s` this backend promises (and its tests check): an interior point
/// stops near, not at, the optimal vertex.
pub const CLARABEL_ACCURACY: f64 = 1e-7;

/// `min 1^T lambda, W lambda = -w_ext, lambda >= 0` on clarabel, as `A x + z = b` with
/// `A = [U_r^T D W; -I]`, `b = [rhs; 0]` and the cones `{0}^r x R_+^n`. The solver (its symbolic
/// factorization included) is built once per grasp; each wrench only replaces `b` (presolve is
/// off so that clarabel allows it).
pub type Clarabel = L1lp<ClarabelModel>;

/// What [`Clarabel`] builds once per grasp: clarabel's solver, its symbolic factorization done.
#[derive(Debug)]
pub struct ClarabelModel {
    solver: Option<Solver>,
    b: Vec<f64>,
}

impl Backend for ClarabelModel {
    const NAME: &'static str = "l1lp-clarabel";

    fn build(grasp: &Grasp, reduced: &Reduced) -> Result<Self, DistributeError> {
        let (r, n) = (reduced.rows.len(), grasp.len());
        // A in compressed columns: column j holds the reduced rows, then -1 in row r + j.
        let mut colptr = Vec::with_capacity(n + 1);
        let mut rowval = Vec::with_capacity(n * (r + 1));
        let mut nzval = Vec::with_capacity(n * (r + 1));
        colptr.push(0);
        for j in 0..n {
            for (i, row) in reduced.rows.iter().enumerate() {
                rowval.push(i);
                nzval.push(row[j]);
            }
            rowval.push(r + j);
            nzval.push(-1.0);
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(r + n, n, colptr, rowval, nzval);
        let p = CscMatrix::<f64>::zeros((n, n));
        let q = vec![1.0; n];
        let b = vec![0.0; r + n];
        let solver = if r > 0 {
            let cones = [ZeroConeT(r), NonnegativeConeT(n)];
            Some(Solver::new(
                (&p, &q),
                (&a, &b),
                &cones,
                CLARABEL_TOL,
                Self::NAME,
            )?)
        } else {
            None
        };
        Ok(ClarabelModel { solver, b })
    }

    fn decide(&mut self, q: Query<'_>) -> Result<Decision, DistributeError> {
        let (grasp, reduced, rhs) = (q.grasp, q.reduced, q.rhs);
        let Some(solver) = self.solver.as_mut() else {
            return Err(DistributeError::failed(
                ClarabelModel::NAME,
                "no equality rows to solve",
            ));
        };
        self.b[..rhs.values.len()].copy_from_slice(&rhs.values);
        let (ended, counters) = solver.resolve(&self.b)?;
        if ended == sfc_clarabel::Ended::Infeasible {
            return Ok(Decision::Unbalanced { past_limit: None });
        }
        let sol = solver.solution();
        // An interior point stops near the optimal vertex, not at it (by its gap tolerance, and
        // much further where the forces dwarf the wrench): crossed over to the vertex where the
        // basis it points at is proven optimal.
        // Where the crossover finds no proven basis, the interior point's answer stands, its
        // rows solved to round-off on its own support (it stops with a residual small against
        // its iterate, which is large where the forces dwarf the wrench).
        let x = match reduced.crossover(&rhs.values, &sol.x) {
            Some(x) => x,
            None => {
                let mut x = sol.x.clone();
                let r = reduced.refine(&rhs.values, &mut x);
                if r > ACCEPT_TOL {
                    return Err(DistributeError::failed(
                        ClarabelModel::NAME,
                        format!("the equilibrium rows hold to {r:e} of the wrench only"),
                    ));
                }
                x
            }
        };
        let lambda: Vec<f64> = x.iter().map(|l| l.max(0.0) * rhs.norm).collect();
        if !reduced.believable(lambda.iter().sum::<f64>() / rhs.norm) {
            return Ok(Decision::Unbalanced {
                past_limit: Some(lambda),
            });
        }
        Ok(Decision::balanced(grasp, &lambda, counters))
    }
}
