//! The 1-norm LP on HiGHS (feature `highs`; HiGHS is built from C++ source).

use crate::reduce::Reduced;
use highs::{Col, HighsModelStatus, Model, RowProblem, Sense};
use sfc_core::{Counters, DistributeError, Distribution, Distributor, Grasp, Wrench};

/// `min 1^T lambda, W lambda = -w_ext, lambda >= 0` on HiGHS. The model is built once per grasp
/// as `U_r^T D W lambda - y = 0` with one column `y_i` per reduced row, fixed to the right-hand
/// side; a wrench changes only the bounds of the `y` columns, so HiGHS re-solves from its last
/// basis (its own warm start).
pub struct Highs {
    grasp: Grasp,
    reduced: Reduced,
    model: Option<Model>,
    y: Vec<Col>,
}

impl std::fmt::Debug for Highs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Highs")
            .field("columns", &self.grasp.len())
            .finish()
    }
}

fn failed(detail: impl Into<String>) -> DistributeError {
    DistributeError::Failed {
        method: "l1lp-highs".to_string(),
        detail: detail.into(),
    }
}

impl Highs {
    /// The method for `grasp`; builds the model once.
    pub fn new(grasp: Grasp) -> Result<Self, DistributeError> {
        let reduced = Reduced::new(&grasp);
        let (model, y) = Self::build(&reduced, grasp.len())?;
        Ok(Highs {
            grasp,
            reduced,
            model: Some(model),
            y,
        })
    }

    /// The HiGHS model of the reduced rows, and its `y` columns.
    fn build(reduced: &Reduced, n: usize) -> Result<(Model, Vec<Col>), DistributeError> {
        let mut pb = RowProblem::default();
        let lambda: Vec<Col> = (0..n).map(|_| pb.add_column(1.0, 0.0..)).collect();
        let y: Vec<Col> = (0..reduced.rows.len())
            .map(|_| pb.add_column(0.0, 0.0..=0.0))
            .collect();
        for (row, yi) in reduced.rows.iter().zip(&y) {
            let mut factors: Vec<(Col, f64)> =
                lambda.iter().copied().zip(row.iter().copied()).collect();
            factors.push((*yi, -1.0));
            pb.add_row(0.0..=0.0, &factors);
        }
        let mut model = Model::try_new(pb).map_err(|e| failed(format!("{e:?}")))?;
        model.make_quiet();
        model.set_sense(Sense::Minimise);
        Ok((model, y))
    }
}

impl Highs {
    fn solve_with(
        &self,
        mut model: Model,
        rhs: &[f64],
    ) -> Result<highs::SolvedModel, DistributeError> {
        for (yi, v) in self.y.iter().zip(rhs) {
            model.change_column_bounds(*yi, *v..=*v);
        }
        model.try_solve().map_err(|e| failed(format!("{e:?}")))
    }
}

impl Distributor for Highs {
    fn name(&self) -> &str {
        "l1lp-highs"
    }

    fn distribute(&mut self, w_ext: &Wrench) -> Result<Distribution, DistributeError> {
        if w_ext.iter().any(|x| !x.is_finite()) {
            return Err(DistributeError::NonFiniteWrench);
        }
        let rhs = self.reduced.rhs(w_ext).ok_or(DistributeError::Infeasible)?;
        let m = self.grasp.contacts().len();
        if rhs.norm == 0.0 || self.y.is_empty() {
            return Ok(Distribution {
                s: 0.0,
                forces: vec![[0.0; 4]; m],
                counters: Counters::default(),
            });
        }
        let model = match self.model.take() {
            Some(m) => m,
            None => Self::build(&self.reduced, self.grasp.len())?.0,
        };
        let mut solved = self.solve_with(model, &rhs.values)?;
        let mut status = solved.status();
        // HiGHS sometimes cannot conclude (status Unknown on degenerate, nearly infeasible
        // models): then once more from a fresh model without the warm start, then with presolve
        // off, then with its interior-point solver.
        for attempt in 0..3 {
            if matches!(
                status,
                HighsModelStatus::Optimal
                    | HighsModelStatus::Infeasible
                    | HighsModelStatus::UnboundedOrInfeasible
            ) {
                break;
            }
            let mut fresh = Self::build(&self.reduced, self.grasp.len())?.0;
            match attempt {
                1 => fresh.set_option("presolve", "off"),
                2 => fresh.set_option("solver", "ipm"),
                _ => {}
            }
            solved = self.solve_with(fresh, &rhs.values)?;
            status = solved.status();
        }
        let counters = Counters {
            pivots: u64::try_from(solved.simplex_iteration_count()).unwrap_or(0),
            ..Counters::default()
        };
        let result = match status {
            HighsModelStatus::Optimal => {
                let sol = solved.get_solution();
                let lambda: Vec<f64> = sol.columns()[..self.grasp.len()]
                    .iter()
                    .map(|l| l.max(0.0) * rhs.norm)
                    .collect();
                if self
                    .reduced
                    .believable(lambda.iter().sum::<f64>() / rhs.norm)
                {
                    let forces = self.grasp.forces_from_lambda(&lambda);
                    let s = forces.iter().map(|f| f[0]).sum();
                    Ok(Distribution {
                        s,
                        forces,
                        counters,
                    })
                } else {
                    Err(DistributeError::Infeasible)
                }
            }
            HighsModelStatus::Infeasible | HighsModelStatus::UnboundedOrInfeasible => {
                Err(DistributeError::Infeasible)
            }
            HighsModelStatus::ReachedIterationLimit | HighsModelStatus::ReachedTimeLimit => {
                Err(DistributeError::NotConverged {
                    method: "l1lp-highs".to_string(),
                    detail: format!("{status:?}"),
                })
            }
            other => Err(failed(format!("{other:?}"))),
        };
        self.model = Some(Model::from(solved));
        result
    }
}
