//! Shared helpers of the polar method's integration tests: the independent reference LP.

use microlp::{ComparisonOp, OptimizationDirection, Problem};
use nalgebra::{DMatrix, DVector};
use sfc_core::{Grasp, Wrench};

/// The 1-norm LP `min 1^T lambda, W lambda = -w_ext, lambda >= 0` on microlp (an independent
/// simplex implementation): `Some(s)` or `None` if infeasible.
///
/// Preprocessing that changes nothing but conditioning: the wrench is scaled to unit norm (and
/// `s` back, as the LP is homogeneous); moment rows are divided by the largest coordinate of a
/// contact position; the equalities are rotated onto the row space of `W` (its
/// SVD, singular values below 1e-10 of the largest dropped), so microlp always sees independent
/// rows; a wrench with a component outside that space (above 1e-9 of its norm) is infeasible.
///
/// A "solution" whose `s` exceeds `1e8` times what the longest column needs for a wrench of this
/// size is reported as infeasible: it exists only through round-off in nearly dependent columns
/// (balancing the wrench with forces 1e8 times larger), which the polar method's scale-relative
/// pivot tolerance rightly refuses.
///
/// If microlp's simplex on this LP reports an internal failure (it does on some degenerate
/// grasps), its dual, LP (24) in 6 free variables, is handed to microlp instead (the optimal
/// values are equal by LP duality), and if that fails too, the 1-norm LP with its columns in
/// reverse order; last, clarabel's interior-point method on the 1-norm LP.
pub fn reference_s(grasp: &Grasp, w_ext: &Wrench) -> Result<Option<f64>, String> {
    let cols = grasp.columns();
    let rmax = grasp
        .contacts()
        .iter()
        .map(|c| c.position().amax())
        .fold(0.0_f64, f64::max);
    let l = if rmax > 0.0 { rmax } else { 1.0 };
    let sc = |r: usize| if r < 3 { 1.0 } else { 1.0 / l };
    let w = DMatrix::from_fn(6, cols.len(), |r, j| cols[j][r] * sc(r));
    let c = DVector::from_fn(6, |r, _| -w_ext[r] * sc(r));
    let cn = c.norm();
    if cn == 0.0 {
        return Ok(Some(0.0));
    }
    let c = c / cn;
    let svd = w.clone().svd(true, false);
    let u = svd.u.as_ref().expect("requested U");
    let smax = svd.singular_values.max();
    let keep: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > 1e-10 * smax)
        .collect();
    let basis = DMatrix::from_fn(6, keep.len(), |r, k| u[(r, keep[k])]);
    let rows = basis.transpose() * &w;
    let rhs = basis.transpose() * &c;
    let outside = (&c - &basis * &rhs).norm();
    if outside > 1e-9 * c.norm() {
        return Ok(None);
    }
    let accept = |s: f64| (s <= 1e8).then_some(s * cn);
    let forward: Vec<usize> = (0..cols.len()).collect();
    match one_norm(&rows, &rhs, &forward) {
        Ok(s) => Ok(s.and_then(accept)),
        Err(_) => match polar_form(&w, &c) {
            Ok(s) => Ok(s.and_then(accept)),
            // A third path: the 1-norm LP with the columns in reverse order pivots differently.
            Err(_) => {
                let reverse: Vec<usize> = forward.into_iter().rev().collect();
                match one_norm(&rows, &rhs, &reverse) {
                    Ok(s) => Ok(s.and_then(accept)),
                    // Last, an interior-point method (clarabel), which has no pivoting to fail.
                    Err(e) => match interior_point(&rows, &rhs) {
                        Ok(s) => Ok(s.and_then(accept)),
                        Err(f) => Err(format!("every reference formulation failed: {e}; {f}")),
                    },
                }
            }
        },
    }
}

/// The 1-norm LP on rows already rotated onto the row space, variables added in `order`.
fn one_norm(
    rows: &DMatrix<f64>,
    rhs: &DVector<f64>,
    order: &[usize],
) -> Result<Option<f64>, microlp::Error> {
    let mut p = Problem::new(OptimizationDirection::Minimize);
    let mut vars = vec![None; order.len()];
    for &j in order {
        vars[j] = Some(p.add_var(1.0, (0.0, f64::INFINITY)));
    }
    for r in 0..rows.nrows() {
        let rowmax = rows.row(r).amax();
        let expr: Vec<_> = order
            .iter()
            .filter(|&&j| rows[(r, j)].abs() > 1e-13 * rowmax)
            .filter_map(|&j| vars[j].map(|v| (v, rows[(r, j)])))
            .collect();
        p.add_constraint(expr.as_slice(), ComparisonOp::Eq, rhs[r]);
    }
    match p.solve() {
        Ok(outcome) => match outcome.solution() {
            Some(sol) => Ok(Some(sol.objective())),
            None => panic!("reference LP interrupted: {outcome:?}"),
        },
        Err(microlp::Error::Infeasible) => Ok(None),
        Err(e) => Err(e),
    }
}

/// LP (24) on microlp: maximize `c^T u` subject to `w_j^T u <= 1`, `u` free; `None` if unbounded.
fn polar_form(w: &DMatrix<f64>, c: &DVector<f64>) -> Result<Option<f64>, microlp::Error> {
    let mut p = Problem::new(OptimizationDirection::Maximize);
    let u: Vec<_> = (0..6)
        .map(|r| p.add_var(c[r], (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    for j in 0..w.ncols() {
        let colmax = w.column(j).amax();
        let expr: Vec<_> = (0..6)
            .filter(|&r| w[(r, j)].abs() > 1e-13 * colmax)
            .map(|r| (u[r], w[(r, j)]))
            .collect();
        p.add_constraint(expr.as_slice(), ComparisonOp::Le, 1.0);
    }
    match p.solve() {
        Ok(outcome) => match outcome.solution() {
            Some(sol) => Ok(Some(sol.objective())),
            None => panic!("reference LP (24) interrupted: {outcome:?}"),
        },
        Err(microlp::Error::Unbounded) => Ok(None),
        Err(e) => Err(e),
    }
}

/// The 1-norm LP on clarabel (interior point), tolerances 1e-11.
fn interior_point(rows: &DMatrix<f64>, rhs: &DVector<f64>) -> Result<Option<f64>, String> {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
    };
    let (r, n) = (rows.nrows(), rows.ncols());
    let mut dense = vec![vec![0.0; n]; r + n];
    for i in 0..r {
        for j in 0..n {
            dense[i][j] = rows[(i, j)];
        }
    }
    for j in 0..n {
        dense[r + j][j] = -1.0;
    }
    let a = CscMatrix::from(&dense);
    let p = CscMatrix::<f64>::zeros((n, n));
    let q = vec![1.0; n];
    let mut b: Vec<f64> = rhs.iter().copied().collect();
    b.extend(std::iter::repeat_n(0.0, n));
    let cones = [ZeroConeT(r), NonnegativeConeT(n)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-11)
        .tol_gap_rel(1e-11)
        .tol_feas(1e-11)
        .build()
        .map_err(|e| format!("{e:?}"))?;
    let mut solver =
        DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|e| format!("{e:?}"))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved => Ok(Some(solver.solution.obj_val)),
        SolverStatus::PrimalInfeasible => Ok(None),
        other => Err(format!("clarabel: {other:?}")),
    }
}
