//! The 1-norm LP on microlp, a pure-Rust simplex.

use crate::method::{Backend, Decision, L1lp, Query};
use crate::reduce::{ACCEPT_TOL, Reduced};
use microlp::{ComparisonOp, OptimizationDirection, Problem};
use sfc_core::{Counters, DistributeError, Grasp};

/// Round-off entries of the reduced rows (below this fraction of the row's largest) are left out
/// of the model: they only upset microlp's scaling.
const DROP: f64 = 1e-13;

/// `min 1^T lambda, W lambda = -w_ext, lambda >= 0` on microlp. The reduced rows and their sparse
/// form are built once per grasp; each wrench builds only the microlp model (microlp cannot change
/// a right-hand side in place). When microlp's simplex fails on a degenerate model, its dual LP
/// (24) decides infeasibility and a second ordering of the columns is tried; both are counted as
/// part of this backend's time.
pub type MicroLp = L1lp<MicroLpModel>;

/// What [`MicroLp`] builds once per grasp: the sparse rows handed to microlp.
#[derive(Debug, Clone)]
pub struct MicroLpModel {
    /// Per reduced row: the `(column, coefficient)` pairs kept.
    sparse_rows: Vec<Vec<(usize, f64)>>,
    /// The columns given to microlp: one of each set of identical columns (a duplicated contact
    /// repeats all its columns, which only makes the simplex degenerate). The others get
    /// `lambda = 0`, which loses nothing: twins are interchangeable.
    unique: Vec<usize>,
}

impl MicroLpModel {
    /// The 1-norm LP on `n` columns with unit-norm right-hand side `rhs`, variables added in
    /// `order`: `Ok(Some(lambda))`, `Ok(None)` if microlp was interrupted, or microlp's error.
    fn one_norm(
        &self,
        n: usize,
        rhs: &[f64],
        order: &[usize],
    ) -> Result<Option<Vec<f64>>, microlp::Error> {
        let mut p = Problem::new(OptimizationDirection::Minimize);
        let mut vars = vec![None; n];
        for &j in order {
            vars[j] = Some(p.add_var(1.0, (0.0, f64::INFINITY)));
        }
        for (row, b) in self.sparse_rows.iter().zip(rhs) {
            let expr: Vec<_> = row
                .iter()
                .filter_map(|&(j, x)| vars[j].map(|v| (v, x)))
                .collect();
            p.add_constraint(expr.as_slice(), ComparisonOp::Eq, *b);
        }
        let outcome = p.solve()?;
        Ok(outcome.solution().map(|sol| {
            vars.iter()
                .map(|v| v.map(|v| sol.var_value(v)).unwrap_or(0.0))
                .collect()
        }))
    }

    /// LP (24) in the reduced rows: maximize `rhs^T u` subject to `w_j^T u <= 1`; its optimum
    /// (the least `s` for the unit right-hand side), or `None` if unbounded.
    fn polar_form(&self, reduced: &Reduced, rhs: &[f64]) -> Result<Option<f64>, DistributeError> {
        let mut p = Problem::new(OptimizationDirection::Maximize);
        let u: Vec<_> = rhs
            .iter()
            .map(|b| p.add_var(*b, (f64::NEG_INFINITY, f64::INFINITY)))
            .collect();
        for &j in &self.unique {
            let col: Vec<_> = reduced
                .rows
                .iter()
                .zip(&u)
                .map(|(row, v)| (*v, row[j]))
                .collect();
            let cmax = col.iter().fold(0.0_f64, |m, x| m.max(x.1.abs()));
            let expr: Vec<_> = col
                .into_iter()
                .filter(|x| x.1.abs() > DROP * cmax)
                .collect();
            p.add_constraint(expr.as_slice(), ComparisonOp::Le, 1.0);
        }
        match p.solve() {
            Ok(outcome) => Ok(Some(
                outcome
                    .solution()
                    .map(|s| s.objective())
                    .unwrap_or(f64::INFINITY),
            )),
            Err(microlp::Error::Unbounded) => Ok(None),
            Err(e) => Err(DistributeError::failed(
                MicroLpModel::NAME,
                format!("LP (24): {e}"),
            )),
        }
    }
}

impl Backend for MicroLpModel {
    const NAME: &'static str = "l1lp-microlp";

    fn build(grasp: &Grasp, reduced: &Reduced) -> Result<Self, DistributeError> {
        let sparse_rows = reduced
            .rows
            .iter()
            .map(|row| {
                let rmax = row.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                row.iter()
                    .enumerate()
                    .filter(|(_, x)| x.abs() > DROP * rmax)
                    .map(|(j, x)| (j, *x))
                    .collect()
            })
            .collect();
        let mut seen = std::collections::HashSet::new();
        let unique = (0..grasp.len())
            .filter(|&j| {
                let key: Vec<u64> = reduced.rows.iter().map(|r| r[j].to_bits()).collect();
                seen.insert(key)
            })
            .collect();
        Ok(MicroLpModel {
            sparse_rows,
            unique,
        })
    }

    fn decide(&mut self, q: Query<'_>) -> Result<Decision, DistributeError> {
        let (grasp, reduced, rhs) = (q.grasp, q.reduced, q.rhs);
        // microlp's simplex fails on some degenerate models. Then the columns in reverse order
        // (which pivot differently), then its dual, LP (24) in six free variables, which decides
        // infeasibility (unbounded) when the 1-norm LP cannot.
        let forward: Vec<usize> = self.unique.clone();
        let reverse: Vec<usize> = self.unique.iter().rev().copied().collect();
        let unbalanced = Ok(Decision::Unbalanced { past_limit: None });
        let mut errors = Vec::new();
        let mut lambda = None;
        for order in [&forward, &reverse] {
            match self.one_norm(grasp.len(), &rhs.values, order) {
                Ok(Some(mut l)) => {
                    // microlp's tolerances are absolute; on columns that span many decades its
                    // vertex can miss the rows by 1e-5 (found by the robustness proptest, seed
                    // 775055338). Refine on the support; refuse what stays inaccurate.
                    let r = reduced.refine(&rhs.values, &mut l);
                    if r <= ACCEPT_TOL {
                        lambda = Some(Some(l));
                        break;
                    }
                    errors.push(format!("inaccurate vertex (residual {r:e})"));
                }
                Ok(None) => {
                    lambda = Some(None);
                    break;
                }
                Err(microlp::Error::Infeasible) => return unbalanced,
                Err(e) => errors.push(e.to_string()),
            }
        }
        let Some(lambda) = lambda else {
            return match self.polar_form(reduced, &rhs.values) {
                Ok(Some(s_unit)) if reduced.believable(s_unit) => Err(DistributeError::failed(
                    MicroLpModel::NAME,
                    format!("feasible, but no lambda: {}", errors.join("; ")),
                )),
                Ok(_) => unbalanced,
                Err(e) => Err(DistributeError::failed(
                    MicroLpModel::NAME,
                    format!("{}; {e}", errors.join("; ")),
                )),
            };
        };
        let Some(lambda) = lambda else {
            return Err(DistributeError::NotConverged {
                method: Self::NAME.to_string(),
                detail: "interrupted".to_string(),
            });
        };
        let s_unit: f64 = lambda.iter().sum();
        if !reduced.believable(s_unit) {
            return Ok(Decision::Unbalanced {
                past_limit: Some(lambda),
            });
        }
        let lambda: Vec<f64> = lambda.iter().map(|l| l.max(0.0) * rhs.norm).collect();
        Ok(Decision::balanced(grasp, &lambda, Counters::default()))
    }
}
