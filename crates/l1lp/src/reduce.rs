//! Per-grasp preprocessing shared by the backends: the reduced rows of `W`.

use sfc_core::{Grasp, ReducedRhs, RowSpace, Wrench};

/// A backend's answer is refined until the equality rows hold to this (relative to the
/// right-hand side, which is unit norm) ...
pub const REFINE_TOL: f64 = 1e-12;
/// ... and refused if they cannot be brought within this.
pub const ACCEPT_TOL: f64 = 1e-7;
/// A basis is optimal when no column's reduced cost `1 - a_j^T y` is below `-DUAL_TOL`: then
/// `y / (1 + DUAL_TOL)` is dual feasible, so `s` is within this (relative) of the least. Not
/// tighter: on a grasp whose forces reach 1e7 times the wrench the basis has a condition number
/// near 1e8, and `y` is computed to about that many parts in 1e16.
pub const DUAL_TOL: f64 = 1e-7;
/// Cuts of an interior point's columns tried as the optimal face by [`Reduced::crossover`].
const FACE_TRIES: usize = 4;

/// The equality constraints `W lambda = -w_ext` of one grasp in the reduced rows of
/// [`RowSpace`] (moment rows scaled by the characteristic length, rotated onto the row space
/// when `W` has rank below 6), built once per grasp.
#[derive(Debug, Clone)]
pub struct Reduced {
    space: RowSpace,
    /// `U_r^T D W`, row-major: `rows[i][j]`.
    pub rows: Vec<Vec<f64>>,
    /// `|a_j|`, the norm of each column in the reduced rows.
    norms: Vec<f64>,
}

impl Reduced {
    /// The reduced constraints of `grasp`.
    pub fn new(grasp: &Grasp) -> Self {
        let space = RowSpace::new(
            grasp.columns(),
            sfc_core::characteristic_length(grasp.contacts()),
        );
        let reduced: Vec<Vec<f64>> = grasp.columns().iter().map(|w| space.reduce(w)).collect();
        let rows = (0..space.rank())
            .map(|i| reduced.iter().map(|col| col[i]).collect())
            .collect();
        let norms = reduced
            .iter()
            .map(|col| {
                col[..space.rank()]
                    .iter()
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt()
            })
            .collect();
        Reduced { space, rows, norms }
    }

    /// The row space of `W`.
    pub fn space(&self) -> &RowSpace {
        &self.space
    }

    /// See [`RowSpace::rhs`].
    pub fn rhs(&self, w_ext: &Wrench) -> Option<ReducedRhs> {
        self.space.rhs(w_ext)
    }

    /// See [`RowSpace::believable`].
    pub fn believable(&self, s_unit: f64) -> bool {
        self.space.believable(s_unit)
    }

    /// The residual `rows lambda - rhs` (rhs has unit norm).
    fn residual(&self, rhs: &[f64], lambda: &[f64]) -> Vec<f64> {
        self.rows
            .iter()
            .zip(rhs)
            .map(|(row, b)| row.iter().zip(lambda).map(|(a, l)| a * l).sum::<f64>() - b)
            .collect()
    }

    /// Iterative refinement on the support of `lambda` (any backend's vertex): slightly negative
    /// values (within the solver's tolerance) are clamped to zero first, then at most three
    /// least-squares steps on the columns with `lambda_j > 0` (negative results clamped again)
    /// solve the equality rows to round-off without moving to another vertex, so `s` changes by
    /// the residual's order only. Returns the final residual (relative to the unit `rhs`).
    pub fn refine(&self, rhs: &[f64], lambda: &mut [f64]) -> f64 {
        let norm = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>().sqrt();
        for l in lambda.iter_mut() {
            *l = l.max(0.0);
        }
        let mut r = self.residual(rhs, lambda);
        for _ in 0..3 {
            if norm(&r) <= REFINE_TOL {
                break;
            }
            let support: Vec<usize> = (0..lambda.len()).filter(|&j| lambda[j] > 0.0).collect();
            if support.is_empty() {
                break;
            }
            let k = self.rows.len();
            let a = nalgebra::DMatrix::from_fn(k, support.len(), |i, c| self.rows[i][support[c]]);
            let b = nalgebra::DVector::from_iterator(k, r.iter().map(|x| -x));
            let Ok(delta) = a.svd(true, true).solve(&b, 1e-14) else {
                break;
            };
            for (c, &j) in support.iter().enumerate() {
                lambda[j] = (lambda[j] + delta[c]).max(0.0);
            }
            r = self.residual(rhs, lambda);
        }
        norm(&r)
    }

    /// An interior point's answer `x` (for the unit `rhs`) crossed over to the optimal vertex, as
    /// interior-point LP solvers do. The columns an interior point leaves far from zero hold the
    /// optimal face: ranked by the share of `rhs` each carries (`x_j |a_j|`), they are cut at the
    /// largest drop between neighbours (of the [`FACE_TRIES`] largest, the first whose columns
    /// hold `rhs`), and a feasible vertex is read off them
    /// ([`Reduced::on_face`]); from it, primal simplex steps (the column of least reduced cost in,
    /// the ratio test's column out) reach a basis whose every reduced cost `1 - a_j^T y`
    /// (`B^T y = 1`) is above `-DUAL_TOL`. Returned only then, with the rows solved to
    /// [`ACCEPT_TOL`]: `s` is within `DUAL_TOL` (relative) of the least. `None` otherwise (no
    /// feasible start, a singular basis, the step limit): the interior point's answer stands.
    pub fn crossover(&self, rhs: &[f64], x: &[f64]) -> Option<Vec<f64>> {
        let (r, n) = (self.rows.len(), x.len());
        if r == 0 || n < r {
            return None;
        }
        let weight: Vec<f64> = (0..n)
            .map(|j| x[j].max(0.0) * self.column_norm(j))
            .collect();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_unstable_by(|&a, &b| weight[b].total_cmp(&weight[a]));
        let drop = |k: usize| weight[order[k - 1]] / weight[order[k]].max(f64::MIN_POSITIVE);
        let mut cuts: Vec<usize> = (1..n).collect();
        cuts.sort_unstable_by(|&a, &b| drop(b).total_cmp(&drop(a)));
        // The largest drops first: the first face that holds `rhs` is the start.
        let start = cuts.iter().take(FACE_TRIES).find_map(|&cut| {
            let (start, residual) = self.on_face(rhs, &order[..cut]);
            (residual <= ACCEPT_TOL).then_some(start)
        })?;
        // The start's support, completed to a basis by the heaviest columns that keep it
        // nonsingular (at zero: a degenerate vertex).
        let column =
            |j: usize| nalgebra::DVector::from_iterator(r, self.rows.iter().map(|row| row[j]));
        let independent = |cols: &[usize]| {
            let m = nalgebra::DMatrix::from_fn(r, cols.len(), |i, c| {
                self.rows[i][cols[c]] / self.column_norm(cols[c]).max(f64::MIN_POSITIVE)
            });
            m.rank(1e-10) == cols.len()
        };
        let mut basis: Vec<usize> = (0..n).filter(|&j| start[j] > 0.0).collect();
        if basis.len() > r || !independent(&basis) {
            return None;
        }
        for &j in &order {
            if basis.len() == r {
                break;
            }
            if !basis.contains(&j) {
                basis.push(j);
                if !independent(&basis) {
                    basis.pop();
                }
            }
        }
        if basis.len() < r {
            return None;
        }
        let b_rhs = nalgebra::DVector::from_column_slice(rhs);
        for _ in 0..2 * n + 10 {
            let b = nalgebra::DMatrix::from_fn(r, r, |i, c| self.rows[i][basis[c]]);
            let lu = b.clone().lu();
            let lambda_b = lu.solve(&b_rhs)?;
            let y = b
                .transpose()
                .lu()
                .solve(&nalgebra::DVector::from_element(r, 1.0))?;
            let reduced_cost = |j: usize| 1.0 - column(j).dot(&y);
            let entering = (0..n)
                .filter(|j| !basis.contains(j))
                .map(|j| (j, reduced_cost(j)))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match entering {
                Some((q, rc)) if rc < -DUAL_TOL => {
                    let d = lu.solve(&column(q))?;
                    let scale = d.amax();
                    let leaving = (0..r).filter(|&i| d[i] > 1e-12 * scale).min_by(|&a, &b| {
                        (lambda_b[a].max(0.0) / d[a]).total_cmp(&(lambda_b[b].max(0.0) / d[b]))
                    })?;
                    basis[leaving] = q;
                }
                _ => {
                    let mut lambda = vec![0.0; n];
                    for (&j, &v) in basis.iter().zip(lambda_b.iter()) {
                        lambda[j] = v.max(0.0);
                    }
                    return (self.refine(rhs, &mut lambda) <= ACCEPT_TOL).then_some(lambda);
                }
            }
        }
        None
    }

    /// `lambda` read off a face: nonnegative least squares on the columns `face` (those whose
    /// reduced cost a backend reports as zero), every other column zero. On the optimal face any
    /// nonnegative solution is optimal (`sfc_core::nnls`). Returns `lambda` and the residual
    /// (relative to the unit `rhs`).
    pub fn on_face(&self, rhs: &[f64], face: &[usize]) -> (Vec<f64>, f64) {
        let cols: Vec<Vec<f64>> = face
            .iter()
            .map(|&j| self.rows.iter().map(|row| row[j]).collect())
            .collect();
        let sol = sfc_core::nnls(&cols, rhs);
        let mut lambda = vec![0.0; self.rows.first().map_or(0, Vec::len)];
        for (&j, x) in face.iter().zip(sol.x) {
            lambda[j] = x;
        }
        let r = self.residual(rhs, &lambda);
        let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        (lambda, norm)
    }

    /// `|a_j|`, the norm of column `j` in the reduced rows.
    pub fn column_norm(&self, j: usize) -> f64 {
        self.norms[j]
    }
}
