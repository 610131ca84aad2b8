//! The 1-norm LP on HiGHS (feature `highs`; HiGHS is built from C++ source).

use crate::method::{Backend, Decision, L1lp, Query};
use crate::reduce::{ACCEPT_TOL, REFINE_TOL, Reduced};
use highs::{Col, HighsModelStatus, Model, RowProblem, Sense};
use sfc_core::{Counters, DistributeError, Grasp};

/// A column is on the optimal face when HiGHS prices it (its reduced cost, relative to the costs
/// 1) within one of these of zero, tried in order: HiGHS's dual feasibility tolerance is 1e-7.
const FACE_TOLS: [f64; 3] = [1e-9, 1e-7, 1e-5];

/// An answer whose residual stays above this after refinement, or with a reduced cost below
/// minus this, or whose `s` is uncertain by more than this fraction ([`Read::doubt`]), is solved
/// once more with HiGHS's tolerances at 1e-10.
const TIGHTEN_ABOVE: f64 = 1e-10;

/// A duality gap above this fraction of `s` asks for the tight re-solve.
const GAP_TOL: f64 = 1e-9;

/// An answer whose `s` stays uncertain by more than this fraction is refused.
const DOUBT_TOL: f64 = 1e-7;

/// `min 1^T lambda, W lambda = -w_ext, lambda >= 0` on HiGHS. The model is built once per grasp
/// as `U_r^T D W lambda - y = 0` with one column `y_i` per reduced row, fixed to the right-hand
/// side; a wrench changes only the bounds of the `y` columns, so HiGHS re-solves from its last
/// basis (its own warm start).
pub type Highs = L1lp<HighsModel>;

/// What [`Highs`] builds once per grasp: the HiGHS model, kept between wrenches.
pub struct HighsModel {
    model: Option<Model>,
    y: Vec<Col>,
    /// `|a_j|` in the reduced rows: HiGHS sees unit columns `a_j / |a_j|` with costs `1 / |a_j|`.
    norms: Vec<f64>,
}

impl std::fmt::Debug for HighsModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HighsModel")
            .field("columns", &self.norms.len())
            .finish()
    }
}

impl HighsModel {
    /// The HiGHS model of the reduced rows, and its `y` columns. Columns are normalized
    /// (`x_j = |a_j| lambda_j`): a grasp whose spin friction dwarfs its size has columns 1e5 times
    /// longer than others, and HiGHS's absolute tolerances then dropped a needed 1e-10 on a long
    /// column, missing the rows by 2e-5 (robustness soak, seed 1835).
    fn highs_model(reduced: &Reduced, norms: &[f64]) -> Result<(Model, Vec<Col>), DistributeError> {
        let mut pb = RowProblem::default();
        let lambda: Vec<Col> = norms
            .iter()
            .map(|n| pb.add_column(1.0 / n, 0.0..))
            .collect();
        let y: Vec<Col> = (0..reduced.rows.len())
            .map(|_| pb.add_column(0.0, 0.0..=0.0))
            .collect();
        for (row, yi) in reduced.rows.iter().zip(&y) {
            let mut factors: Vec<(Col, f64)> = lambda
                .iter()
                .copied()
                .zip(row.iter().zip(norms).map(|(a, n)| a / n))
                .collect();
            factors.push((*yi, -1.0));
            pb.add_row(0.0..=0.0, &factors);
        }
        let mut model = Model::try_new(pb)
            .map_err(|e| DistributeError::failed(HighsModel::NAME, format!("{e:?}")))?;
        model.make_quiet();
        model.set_sense(Sense::Minimise);
        Ok((model, y))
    }
}

impl HighsModel {
    fn solve_with(
        &self,
        mut model: Model,
        rhs: &[f64],
    ) -> Result<highs::SolvedModel, DistributeError> {
        for (yi, v) in self.y.iter().zip(rhs) {
            model.change_column_bounds(*yi, *v..=*v);
        }
        model
            .try_solve()
            .map_err(|e| DistributeError::failed(HighsModel::NAME, format!("{e:?}")))
    }
}

impl HighsModel {
    /// `lambda` (for the unit right-hand side `rhs`) from an optimal model, and its residual:
    /// HiGHS's vertex refined on its support (its tolerances are absolute, 1e-7), and if that
    /// does not balance the rows, lambda on the whole optimal face, the columns HiGHS prices at
    /// zero reduced cost (a degenerate vertex's support need not span the rows). The face is read
    /// with a tight tolerance first (a wide one lets in columns that are not optimal, and `s`
    /// grows), widened only while NNLS cannot balance the rows on it.
    ///
    /// Also returns the most negative reduced cost relative to the costs 1: the model's columns are
    /// normalized, so HiGHS's dual tolerance on a long column is loose by its length.
    fn read(&self, reduced: &Reduced, solved: &highs::SolvedModel, rhs: &[f64]) -> Read {
        let n = self.norms.len();
        let sol = solved.get_solution();
        let mut unit: Vec<f64> = sol.columns()[..n]
            .iter()
            .zip(&self.norms)
            .map(|(x, norm)| x / norm)
            .collect();
        let mut r = reduced.refine(rhs, &mut unit);
        let rc: Vec<f64> = sol.dual_columns()[..n]
            .iter()
            .zip(&self.norms)
            .map(|(d, norm)| d * norm)
            .collect();
        let least = rc.iter().copied().fold(0.0_f64, f64::min);
        if r > REFINE_TOL {
            for tol in FACE_TOLS {
                let face: Vec<usize> = (0..n).filter(|&j| rc[j].abs() <= tol).collect();
                let (on_face, r2) = reduced.on_face(rhs, &face);
                if r2 < r {
                    unit = on_face;
                    r = r2;
                }
                if r <= REFINE_TOL {
                    break;
                }
            }
        }
        // A residual r moves the optimum by up to |u| r: relative to s, the answer's doubt.
        let unorm = sol.dual_rows().iter().map(|x| x * x).sum::<f64>().sqrt();
        let s_unit: f64 = unit.iter().sum();
        let doubt = if r == 0.0 {
            0.0
        } else {
            unorm * r / s_unit.max(f64::MIN_POSITIVE)
        };
        let u_rhs: f64 = sol.dual_rows().iter().zip(rhs).map(|(a, b)| a * b).sum();
        let gap = (s_unit - u_rhs) / s_unit.max(f64::MIN_POSITIVE);
        Read {
            unit,
            residual: r,
            least,
            doubt,
            gap,
        }
    }
}

/// An answer read off a HiGHS model ([`Highs::read`]).
struct Read {
    /// `lambda` for the unit right-hand side.
    unit: Vec<f64>,
    /// `|W lambda - rhs|`.
    residual: f64,
    /// The most negative reduced cost (relative to the costs 1).
    least: f64,
    /// `|u| residual / s`: how far `s` may be from the optimum of the exact rows.
    doubt: f64,
    /// `(s - u^T rhs) / s`, the duality gap: lambda on columns whose reduced cost HiGHS's
    /// tolerance let pass as zero (robustness soak, seed 171557: 1.5e-6).
    gap: f64,
}

impl HighsModel {
    /// HiGHS could not decide: the distance of the wrench from the cone of `W` decides "cannot be
    /// balanced" by the rule every method shares ([`sfc_core::CONE_TOL`]; robustness soak, seeds
    /// 14072, 99077, 187817); otherwise HiGHS's own error.
    fn undecided(
        &self,
        reduced: &Reduced,
        rhs: &[f64],
        error: DistributeError,
    ) -> Result<Decision, DistributeError> {
        let all: Vec<usize> = (0..self.norms.len()).collect();
        if reduced.on_face(rhs, &all).1 > sfc_core::CONE_TOL {
            Ok(Decision::Unbalanced { past_limit: None })
        } else {
            Err(error)
        }
    }
}

impl Backend for HighsModel {
    const NAME: &'static str = "l1lp-highs";

    fn build(grasp: &Grasp, reduced: &Reduced) -> Result<Self, DistributeError> {
        let norms: Vec<f64> = (0..grasp.len())
            .map(|j| match reduced.column_norm(j) {
                n if n > 0.0 => n,
                _ => 1.0,
            })
            .collect();
        let (model, y) = Self::highs_model(reduced, &norms)?;
        Ok(HighsModel {
            norms,
            model: Some(model),
            y,
        })
    }

    fn decide(&mut self, q: Query<'_>) -> Result<Decision, DistributeError> {
        let (grasp, reduced, rhs) = (q.grasp, q.reduced, q.rhs);
        let model = match self.model.take() {
            Some(m) => m,
            None => Self::highs_model(reduced, &self.norms)?.0,
        };
        let conclusive = |r: &Result<highs::SolvedModel, DistributeError>| {
            matches!(r, Ok(m) if matches!(
                m.status(),
                HighsModelStatus::Optimal
                    | HighsModelStatus::Infeasible
                    | HighsModelStatus::UnboundedOrInfeasible
            ))
        };
        let mut solved = self.solve_with(model, &rhs.values);
        // HiGHS sometimes cannot conclude (status Unknown, or an error, on degenerate, nearly
        // infeasible models): then once more from a fresh model without the warm start, then
        // with presolve off, then with its interior-point solver.
        for attempt in 0..3 {
            if conclusive(&solved) {
                break;
            }
            let mut fresh = Self::highs_model(reduced, &self.norms)?.0;
            match attempt {
                1 => fresh.set_option("presolve", "off"),
                2 => fresh.set_option("solver", "ipm"),
                _ => {}
            }
            solved = self.solve_with(fresh, &rhs.values);
        }
        let solved = match solved {
            Ok(m) => m,
            Err(e) => return self.undecided(reduced, &rhs.values, e),
        };
        let status = solved.status();
        let counters = Counters {
            pivots: u64::try_from(solved.simplex_iteration_count()).unwrap_or(0),
            ..Counters::default()
        };
        let result = match status {
            HighsModelStatus::Optimal => {
                let mut best = self.read(reduced, &solved, &rhs.values);
                if best.residual > TIGHTEN_ABOVE
                    || best.least < -TIGHTEN_ABOVE
                    || best.doubt > TIGHTEN_ABOVE
                    || best.gap.abs() > GAP_TOL
                {
                    // The vertex is optimal only for rows perturbed by HiGHS's tolerance, and
                    // no face of it balances them: where `|u|` is large a residual of 1e-8 buys
                    // `s` 2e-6 below the optimum (robustness soak, seed 87033; 7e-11 bought
                    // 4e-5, below the exact cone's optimum: seed 128188). Once more with
                    // tolerances 1e-10.
                    let mut tight = Self::highs_model(reduced, &self.norms)?.0;
                    tight.set_option("primal_feasibility_tolerance", 1e-10);
                    tight.set_option("dual_feasibility_tolerance", 1e-10);
                    if let Ok(again) = self.solve_with(tight, &rhs.values)
                        && again.status() == HighsModelStatus::Optimal
                    {
                        let next = self.read(reduced, &again, &rhs.values);
                        if next.doubt <= best.doubt
                            && next.residual <= best.residual.max(REFINE_TOL)
                        {
                            best = next;
                        }
                    }
                }
                let (unit, r) = (best.unit, best.residual);
                let lambda: Vec<f64> = unit.iter().map(|l| l * rhs.norm).collect();
                // The amplification guard first: an answer 1e8 times the wrench is not one,
                // however accurate.
                if !reduced.believable(lambda.iter().sum::<f64>() / rhs.norm) {
                    Ok(Decision::Unbalanced {
                        past_limit: Some(lambda),
                    })
                } else if r > ACCEPT_TOL || best.doubt > DOUBT_TOL {
                    Err(DistributeError::failed(
                        HighsModel::NAME,
                        format!(
                            "inaccurate vertex (residual {r:e}, s uncertain by {:e})",
                            best.doubt
                        ),
                    ))
                } else {
                    Ok(Decision::balanced(grasp, &lambda, counters))
                }
            }
            HighsModelStatus::Infeasible | HighsModelStatus::UnboundedOrInfeasible => {
                Ok(Decision::Unbalanced { past_limit: None })
            }
            HighsModelStatus::ReachedIterationLimit | HighsModelStatus::ReachedTimeLimit => {
                Err(DistributeError::NotConverged {
                    method: Self::NAME.to_string(),
                    detail: format!("{status:?}"),
                })
            }
            other => self.undecided(
                reduced,
                &rhs.values,
                DistributeError::failed(HighsModel::NAME, format!("{other:?}")),
            ),
        };
        self.model = Some(Model::from(solved));
        result
    }
}
