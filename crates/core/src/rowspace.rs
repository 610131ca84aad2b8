//! The equality rows `W lambda = -w_ext` made well posed for a general solver, once per grasp.

use crate::Wrench;
use nalgebra::{Matrix6, SymmetricEigen, Vector6};

/// Eigenvalues of `W W^T` below this squared fraction of the largest are rank deficiency
/// (singular values of `W` below 1e-10 of the largest).
const RANK_TOL: f64 = 1e-10;
/// A wrench whose component outside the row space exceeds this fraction of its norm cannot be
/// balanced.
const RANGE_TOL: f64 = 1e-9;
/// An answer that needs `s` above this many times what the longest column needs for the wrench
/// exists only through round-off in nearly dependent columns; solvers report it as infeasible, as
/// the polar method's scale-relative pivot tolerance does.
pub const MAX_AMPLIFICATION: f64 = 1e8;

/// The row space of a grasp's equality constraints (the columns of `W`, or of `[G_1 ... G_m]`),
/// after scaling the moment rows by the grasp's characteristic length: an orthonormal basis `U_r`
/// (the identity when the rank is 6; else the eigenvectors of `W W^T` that carry it), so that a
/// general solver always sees `r <= 6` independent rows `U_r^T D W`.
#[derive(Debug, Clone)]
pub struct RowSpace {
    scale: [f64; 6],
    basis: Vec<[f64; 6]>,
    colmax: f64,
}

/// The right-hand side of one wrench in the reduced rows, normalized.
#[derive(Debug, Clone)]
pub struct ReducedRhs {
    /// `U_r^T D c / |D c|` with `c = -w_ext` (unit norm).
    pub values: Vec<f64>,
    /// `|D c|`: the solution of the normalized problem times this is the solution.
    pub norm: f64,
}

impl RowSpace {
    /// The row space of `columns` (N, N mm), moment rows divided by `length` (mm).
    pub fn new<'a>(columns: impl IntoIterator<Item = &'a [f64; 6]>, length: f64) -> Self {
        let inv = if length.is_finite() && length > 0.0 {
            1.0 / length
        } else {
            1.0
        };
        let scale = [1.0, 1.0, 1.0, inv, inv, inv];
        let mut gram = Matrix6::<f64>::zeros();
        let mut colmax = 0.0_f64;
        for w in columns {
            let v = Vector6::from_fn(|r, _| w[r] * scale[r]);
            gram += v * v.transpose();
            colmax = colmax.max(v.norm());
        }
        let eig = SymmetricEigen::new(gram);
        let lmax = eig.eigenvalues.max().max(0.0);
        let kept: Vec<usize> = (0..6)
            .filter(|&i| eig.eigenvalues[i] > RANK_TOL * RANK_TOL * lmax)
            .collect();
        // Full rank: the scaled rows themselves (a rotation would make them dense for nothing).
        let basis = if kept.len() == 6 {
            (0..6)
                .map(|i| std::array::from_fn(|r| if r == i { 1.0 } else { 0.0 }))
                .collect()
        } else {
            kept.iter()
                .map(|&i| std::array::from_fn(|r| eig.eigenvectors[(r, i)]))
                .collect()
        };
        RowSpace {
            scale,
            basis,
            colmax,
        }
    }

    /// `r`, the rank.
    pub fn rank(&self) -> usize {
        self.basis.len()
    }

    /// A column in the reduced rows: `U_r^T D w`.
    pub fn reduce(&self, w: &[f64; 6]) -> Vec<f64> {
        self.basis
            .iter()
            .map(|b| (0..6).map(|r| b[r] * w[r] * self.scale[r]).sum())
            .collect()
    }

    /// The reduced right-hand side for `w_ext`, or `None` if `-w_ext` has a component outside the
    /// row space (so it cannot be balanced); `norm == 0` for `w_ext = 0`.
    pub fn rhs(&self, w_ext: &Wrench) -> Option<ReducedRhs> {
        let c: [f64; 6] = std::array::from_fn(|r| -w_ext[r] * self.scale[r]);
        let cn = c.iter().map(|x| x * x).sum::<f64>().sqrt();
        if cn == 0.0 {
            return Some(ReducedRhs {
                values: vec![0.0; self.rank()],
                norm: 0.0,
            });
        }
        let values: Vec<f64> = self
            .basis
            .iter()
            .map(|b| (0..6).map(|r| b[r] * c[r]).sum::<f64>() / cn)
            .collect();
        // The component outside, as a residual (1 - |values|^2 would lose it to cancellation).
        let outside = (0..6)
            .map(|r| {
                let back: f64 = self.basis.iter().zip(&values).map(|(b, v)| b[r] * v).sum();
                (c[r] / cn - back).powi(2)
            })
            .sum::<f64>()
            .sqrt();
        (outside <= RANGE_TOL).then_some(ReducedRhs { values, norm: cn })
    }

    /// Whether an optimum `s_unit` of the normalized problem is believable (see
    /// [`MAX_AMPLIFICATION`]).
    pub fn believable(&self, s_unit: f64) -> bool {
        s_unit.is_finite() && s_unit * self.colmax <= MAX_AMPLIFICATION
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_deficient_columns_keep_their_span_only() {
        // Pure forces: rank 3; a moment cannot be balanced, a force can.
        let cols = [
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        ];
        let rs = RowSpace::new(cols.iter(), 10.0);
        assert_eq!(rs.rank(), 3);
        assert!(rs.rhs(&Wrench::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0)).is_none());
        let r = rs
            .rhs(&Wrench::new(3.0, 4.0, 0.0, 0.0, 0.0, 0.0))
            .expect("in the span");
        assert!((r.norm - 5.0).abs() < 1e-15);
    }

    #[test]
    fn full_rank_keeps_the_scaled_rows_and_loses_nothing_to_cancellation() {
        let cols: Vec<[f64; 6]> = (0..6)
            .map(|i| std::array::from_fn(|r| if r == i { 1.0 } else { 0.1 }))
            .collect();
        let rs = RowSpace::new(cols.iter(), 1.0);
        assert_eq!(rs.rank(), 6);
        let w = Wrench::new(0.3185, 0.0, -0.9328, 0.0, -0.2884, 1e-3);
        assert!(rs.rhs(&w).is_some());
        assert_eq!(rs.reduce(&cols[0]), cols[0].to_vec());
    }
}
