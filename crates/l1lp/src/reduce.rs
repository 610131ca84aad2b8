//! Per-grasp preprocessing shared by the backends: row scaling and the row space of `W`.

use nalgebra::{Matrix6, SymmetricEigen, Vector6};
use sfc_core::{Grasp, Wrench};

/// Singular values of the scaled `W` below this fraction of the largest are rank deficiency.
const RANK_TOL: f64 = 1e-10;
/// A wrench whose component outside the row space of `W` exceeds this fraction of its norm
/// cannot be balanced.
const RANGE_TOL: f64 = 1e-9;
/// An answer that needs `s` above this many times what the longest column needs for the wrench
/// exists only through round-off in nearly dependent columns; it is reported as infeasible, as
/// the polar method's scale-relative pivot tolerance reports it.
pub const MAX_AMPLIFICATION: f64 = 1e8;

/// The equality constraints `W lambda = -w_ext` of one grasp, made well posed for a general LP
/// solver once per grasp: moment rows divided by the grasp's characteristic length (the same in
/// any unit of length), then rotated onto the row space of `W` (an orthonormal basis `U_r` from
/// the eigenvectors of `W W^T`) when `W` has rank below 6, so that a solver always sees `r <= 6`
/// independent rows.
#[derive(Debug, Clone)]
pub struct Reduced {
    scale: [f64; 6],
    /// `U_r^T` as `r` rows of 6.
    basis: Vec<[f64; 6]>,
    /// `U_r^T D W`, row-major: `rows[i][j]`.
    pub rows: Vec<Vec<f64>>,
    /// The largest column norm of `D W`.
    pub colmax: f64,
}

/// The right-hand side of one wrench in the reduced rows.
#[derive(Debug, Clone)]
pub struct Rhs {
    /// `U_r^T D c / |D c|` (unit norm).
    pub values: Vec<f64>,
    /// `|D c|`: multiply the solution by it.
    pub norm: f64,
}

impl Reduced {
    /// The reduced constraints of `grasp`.
    pub fn new(grasp: &Grasp) -> Self {
        let inv = 1.0 / sfc_core::characteristic_length(grasp.contacts());
        let scale = [1.0, 1.0, 1.0, inv, inv, inv];
        let cols = grasp.columns();
        let mut gram = Matrix6::<f64>::zeros();
        let mut colmax = 0.0_f64;
        for w in cols {
            let v = Vector6::from_fn(|r, _| w[r] * scale[r]);
            gram += v * v.transpose();
            colmax = colmax.max(v.norm());
        }
        let eig = SymmetricEigen::new(gram);
        let lmax = eig.eigenvalues.max().max(0.0);
        let kept: Vec<usize> = (0..6)
            .filter(|&i| eig.eigenvalues[i] > RANK_TOL * RANK_TOL * lmax)
            .collect();
        // Full rank: keep the scaled rows themselves (a rotation would make them dense and
        // mix forces with moments for nothing).
        let basis: Vec<[f64; 6]> = if kept.len() == 6 {
            (0..6)
                .map(|i| std::array::from_fn(|r| if r == i { 1.0 } else { 0.0 }))
                .collect()
        } else {
            kept.iter()
                .map(|&i| std::array::from_fn(|r| eig.eigenvectors[(r, i)]))
                .collect()
        };
        let rows = basis
            .iter()
            .map(|b| {
                cols.iter()
                    .map(|w| (0..6).map(|r| b[r] * w[r] * scale[r]).sum())
                    .collect()
            })
            .collect();
        Reduced {
            scale,
            basis,
            rows,
            colmax,
        }
    }

    /// The reduced right-hand side for `w_ext`, or `None` if `-w_ext` has a component outside
    /// the row space of `W` (so it cannot be balanced). `Some` with `norm == 0` for `w_ext = 0`.
    pub fn rhs(&self, w_ext: &Wrench) -> Option<Rhs> {
        let c: [f64; 6] = std::array::from_fn(|r| -w_ext[r] * self.scale[r]);
        let cn = c.iter().map(|x| x * x).sum::<f64>().sqrt();
        if cn == 0.0 {
            return Some(Rhs {
                values: vec![0.0; self.basis.len()],
                norm: 0.0,
            });
        }
        let values: Vec<f64> = self
            .basis
            .iter()
            .map(|b| (0..6).map(|r| b[r] * c[r]).sum::<f64>() / cn)
            .collect();
        // The component outside the row space, computed as a residual (1 - |values|^2 would
        // lose it to cancellation).
        let outside = (0..6)
            .map(|r| {
                let back: f64 = self.basis.iter().zip(&values).map(|(b, v)| b[r] * v).sum();
                (c[r] / cn - back).powi(2)
            })
            .sum::<f64>()
            .sqrt();
        (outside <= RANGE_TOL).then_some(Rhs { values, norm: cn })
    }

    /// Whether a solution with unit-norm right-hand side and `s_unit = sum lambda` is believable.
    pub fn believable(&self, s_unit: f64) -> bool {
        s_unit.is_finite() && s_unit * self.colmax <= MAX_AMPLIFICATION
    }
}
