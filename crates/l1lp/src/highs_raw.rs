//! The 1-norm LP on HiGHS on the raw rows: the independent comparator of the soak.
//!
//! Every method of the project, and the other l1lp backends, reduce `W` to its row space by one
//! rule (`sfc_core::RowSpace`) and decide with it which wrenches can be balanced. This backend
//! shares none of that: the six rows `D W` as they are (moment rows over the grasp's
//! characteristic length `L`, no rotation, no rank decision), columns normalized (`x_j = |a_j|
//! lambda_j`, costs `1 / |a_j|`), the right-hand side of unit length (the problem is homogeneous
//! in the wrench: `s` and `lambda` are scaled back), HiGHS's primal and dual feasibility
//! tolerances at 1e-10, and
//! nothing after the solve but reading `lambda`. Its "cannot be balanced" is HiGHS's
//! infeasibility, or an optimum beyond the amplification limit (the one rule it shares, by
//! definition of the answer), proven as every verdict is: HiGHS's dual point `u = D y` (either
//! sign) as the hint of [`sfc_core::linearized_certificate`], or else
//! [`DistributeError::Unproven`]. Not a method for users (its answers are HiGHS's, unrefined), so it
//! is not in [`crate::BACKENDS`].

use highs::{HighsModelStatus, RowProblem, Sense};
use sfc_core::{
    Counters, DistributeError, Distribution, Distributor, Grasp, MAX_AMPLIFICATION, Wrench,
};

/// HiGHS's primal and dual feasibility tolerances.
pub const RAW_TOL: f64 = 1e-10;

/// `min 1^T lambda, D W lambda = -D w_ext, lambda >= 0` on HiGHS, the raw rows.
pub struct HighsRaw {
    grasp: Grasp,
    /// `D`: 1 on force rows, `1 / L` on moment rows.
    scale: [f64; 6],
}

impl std::fmt::Debug for HighsRaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HighsRaw")
            .field("columns", &self.grasp.len())
            .finish()
    }
}

impl HighsRaw {
    /// The comparator for `grasp`.
    pub fn new(grasp: Grasp) -> Self {
        let length = sfc_core::characteristic_length(grasp.contacts());
        let inv = if length.is_finite() && length > 0.0 {
            1.0 / length
        } else {
            1.0
        };
        HighsRaw {
            grasp,
            scale: [1.0, 1.0, 1.0, inv, inv, inv],
        }
    }
}

impl Distributor for HighsRaw {
    fn name(&self) -> &str {
        "l1lp-highs-raw"
    }

    fn distribute(&mut self, w_ext: &Wrench) -> Result<Distribution, DistributeError> {
        if w_ext.iter().any(|x| !x.is_finite()) {
            return Err(DistributeError::NonFiniteWrench);
        }
        let columns: Vec<[f64; 6]> = self
            .grasp
            .columns()
            .iter()
            .map(|w| std::array::from_fn(|r| w[r] * self.scale[r]))
            .collect();
        let norms: Vec<f64> = columns
            .iter()
            .map(|a| match a.iter().map(|v| v * v).sum::<f64>().sqrt() {
                n if n > 0.0 => n,
                _ => 1.0,
            })
            .collect();
        let rhs: [f64; 6] = std::array::from_fn(|r| -w_ext[r] * self.scale[r]);
        let size = rhs.iter().map(|v| v * v).sum::<f64>().sqrt();
        if size == 0.0 {
            return Ok(Distribution {
                s: 0.0,
                forces: vec![[0.0; 4]; self.grasp.contacts().len()],
                counters: Counters::default(),
                dual: None,
                degenerate: None,
            });
        }
        let mut pb = RowProblem::default();
        let x: Vec<highs::Col> = norms
            .iter()
            .map(|n| pb.add_column(1.0 / n, 0.0..))
            .collect();
        for r in 0..6 {
            let rhs = rhs[r] / size;
            let factors: Vec<(highs::Col, f64)> = x
                .iter()
                .zip(columns.iter().zip(&norms))
                .filter(|(_, (a, _))| a[r] != 0.0)
                .map(|(c, (a, n))| (*c, a[r] / n))
                .collect();
            pb.add_row(rhs..=rhs, &factors);
        }
        let mut model = highs::Model::try_new(pb)
            .map_err(|e| DistributeError::failed("l1lp-highs-raw", format!("{e:?}")))?;
        model.make_quiet();
        model.set_sense(Sense::Minimise);
        model.set_option("primal_feasibility_tolerance", RAW_TOL);
        model.set_option("dual_feasibility_tolerance", RAW_TOL);
        let solved = model
            .try_solve()
            .map_err(|e| DistributeError::failed("l1lp-highs-raw", format!("{e:?}")))?;
        let unbalanced = || {
            let y = solved.get_solution().dual_rows().to_vec();
            let u = Wrench::from_fn(|r, _| y.get(r).copied().unwrap_or(0.0) * self.scale[r]);
            match sfc_core::linearized_certificate(&self.grasp, w_ext, &[u, -u]) {
                Some(certificate) => DistributeError::Infeasible { certificate },
                None => DistributeError::Unproven {
                    method: "l1lp-highs-raw".to_string(),
                },
            }
        };
        match solved.status() {
            HighsModelStatus::Optimal => {
                let sol = solved.get_solution();
                let lambda: Vec<f64> = sol.columns()[..norms.len()]
                    .iter()
                    .zip(&norms)
                    .map(|(v, n)| v.max(0.0) / n * size)
                    .collect();
                let s: f64 = lambda.iter().sum();
                if s > MAX_AMPLIFICATION * sfc_core::wrench_size(self.grasp.contacts(), w_ext) {
                    return Err(unbalanced());
                }
                Ok(Distribution {
                    s,
                    forces: self.grasp.forces_from_lambda(&lambda),
                    counters: Counters::default(),
                    dual: None,
                    degenerate: None,
                })
            }
            HighsModelStatus::Infeasible | HighsModelStatus::UnboundedOrInfeasible => {
                Err(unbalanced())
            }
            other => Err(DistributeError::failed(
                "l1lp-highs-raw",
                format!("HiGHS status {other:?}"),
            )),
        }
    }
}
