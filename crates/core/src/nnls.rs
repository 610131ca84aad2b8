//! Nonnegative least squares (Lawson and Hanson's active-set method), for reading `lambda` off a
//! face of `Q` (Step 4, eq. 20 with `lambda >= 0` kept) whatever method found the face.
//!
//! On a face `H = {w : u^T w = 1}` every nonnegative combination `W_F lambda = c` has
//! `1^T lambda = u^T c`, the optimum: so `lambda` on the face needs no objective, only
//! `min |W_F lambda - c|, lambda >= 0`, which is this problem.

use nalgebra::{DMatrix, DVector};

/// A wrench whose distance from the cone of the primitive wrenches, relative to its norm (in
/// the rows scaled by the characteristic length), exceeds this cannot be balanced: the rule for
/// a method that cannot decide otherwise, the same as [`crate::RowSpace`]'s for the row space.
pub const CONE_TOL: f64 = 1e-9;

/// The answer of [`nnls`].
#[derive(Debug, Clone, PartialEq)]
pub struct Nnls {
    /// `lambda >= 0`, one entry per column.
    pub x: Vec<f64>,
    /// `|A x - b| / |b|` (0 for `b = 0`).
    pub residual: f64,
}

/// `min |A x - b|_2` subject to `x >= 0`, for `A` given by its `columns` (each of length
/// `b.len()`). Columns are normalized first (a positive scaling of a column does not change the
/// set of solutions, and columns over many decades are the case this exists for). Stops when no
/// column improves the residual by more than round-off (`1e-15` of the scaled problem) or after
/// `3 * columns + 10` steps.
pub fn nnls(columns: &[Vec<f64>], b: &[f64]) -> Nnls {
    let m = b.len();
    let n = columns.len();
    let bnorm = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    if bnorm == 0.0 || n == 0 {
        return Nnls {
            x: vec![0.0; n],
            residual: if bnorm == 0.0 { 0.0 } else { 1.0 },
        };
    }
    let norms: Vec<f64> = columns
        .iter()
        .map(|c| c.iter().map(|x| x * x).sum::<f64>().sqrt())
        .collect();
    let a = DMatrix::from_fn(m, n, |i, j| {
        if norms[j] > 0.0 {
            columns[j][i] / norms[j]
        } else {
            0.0
        }
    });
    let bv = DVector::from_column_slice(b) / bnorm;
    let mut x = DVector::<f64>::zeros(n);
    let mut passive = vec![false; n];
    // Gradients of round-off size only (|b| = 1, unit columns): a residual of 1e-7 in a
    // direction the columns reach at a cosine of 3e-6 has gradients of 3e-13, and must not stop
    // the method (robustness soak, seed 260234).
    let tol = 1e-15 * (n as f64).sqrt();
    let solve_passive = |passive: &[bool]| -> Option<DVector<f64>> {
        let idx: Vec<usize> = (0..n).filter(|&j| passive[j]).collect();
        if idx.is_empty() {
            // Every column released: the least squares over none is x = 0 (nalgebra has no SVD
            // of an empty matrix).
            return Some(DVector::zeros(n));
        }
        let ap = DMatrix::from_fn(m, idx.len(), |i, k| a[(i, idx[k])]);
        let zp = ap.svd(true, true).solve(&bv, 1e-14).ok()?;
        let mut z = DVector::zeros(n);
        for (k, &j) in idx.iter().enumerate() {
            z[j] = zp[k];
        }
        Some(z)
    };
    for _ in 0..3 * n + 10 {
        let grad = a.transpose() * (&bv - &a * &x);
        let Some((j, g)) = (0..n)
            .filter(|&j| !passive[j] && norms[j] > 0.0)
            .map(|j| (j, grad[j]))
            .max_by(|p, q| p.1.total_cmp(&q.1))
        else {
            break;
        };
        if g <= tol {
            break;
        }
        passive[j] = true;
        let mut inner = 0;
        loop {
            inner += 1;
            let Some(z) = solve_passive(&passive) else {
                passive[j] = false;
                break;
            };
            if (0..n).all(|i| !passive[i] || z[i] > 0.0) || inner > n + 1 {
                x = z.map(|v| v.max(0.0));
                break;
            }
            // Step back to the boundary and release the columns that reach zero.
            let alpha = (0..n)
                .filter(|&i| passive[i] && z[i] <= 0.0)
                .map(|i| x[i] / (x[i] - z[i]))
                .fold(f64::INFINITY, f64::min);
            x += (z - &x) * alpha;
            for i in 0..n {
                if passive[i] && x[i] <= 1e-15 {
                    passive[i] = false;
                    x[i] = 0.0;
                }
            }
        }
    }
    let residual = (&a * &x - &bv).norm();
    Nnls {
        x: (0..n)
            .map(|j| {
                if norms[j] > 0.0 {
                    x[j] * bnorm / norms[j]
                } else {
                    0.0
                }
            })
            .collect(),
        residual,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exact_nonnegative_combination_is_found_over_decades() {
        // b = 2 a0 + 3e-6 a2 with a2 a million times shorter; a1 would need a negative weight.
        let cols = vec![
            vec![1.0, 0.0, 0.0],
            vec![-1.0, 1.0, 0.0],
            vec![0.0, 1e-6, 1e-6],
        ];
        let b = [2.0, 3e-12, 3e-12];
        let r = nnls(&cols, &b);
        assert!(r.residual < 1e-14, "{r:?}");
        assert!((r.x[0] - 2.0).abs() < 1e-12 && r.x[1] == 0.0);
        assert!((r.x[2] - 3e-6).abs() < 1e-18, "{r:?}");
    }

    #[test]
    fn outside_the_cone_the_residual_is_the_distance() {
        // The cone of e_x and e_y; b = (1, 1, 1) is at distance 1 (of |b| = sqrt 3).
        let cols = vec![vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]];
        let r = nnls(&cols, &[1.0, 1.0, 1.0]);
        assert!((r.residual - 1.0 / 3f64.sqrt()).abs() < 1e-14);
        // And a direction the cone does not contain at all gives x = 0.
        let r = nnls(&cols, &[-1.0, -1.0, 0.0]);
        assert_eq!(r.x, vec![0.0, 0.0]);
        assert!((r.residual - 1.0).abs() < 1e-15);
    }
}
