//! The equality rows `W lambda = -w_ext` made well posed for a general solver, once per grasp.

use crate::Wrench;

/// Singular values of the scaled `W` below this fraction of the largest are rank deficiency.
const RANK_TOL: f64 = 1e-10;
/// A wrench whose component outside the row space exceeds this fraction of its norm cannot be
/// balanced.
const RANGE_TOL: f64 = 1e-9;
/// An answer that needs `s` above this many times the wrench's size ([`crate::wrench_size`],
/// `|(f, m / L)|`) exists only through round-off in nearly dependent columns: every method calls
/// it "cannot be balanced", and proves it by a certificate ([`crate::certifies_infeasible`]: a
/// point of the polar set whose objective reaches this many times the wrench's size, which by
/// weak duality bounds every distribution's `s` from below).
pub const MAX_AMPLIFICATION: f64 = 1e8;

/// The row space of a grasp's equality constraints (the columns of `W`, or of `[G_1 ... G_m]`),
/// after scaling the moment rows by the grasp's characteristic length: an orthonormal basis `U_r`
/// (the identity when the rank is 6; else the eigenvectors of `W W^T` that carry it), so that a
/// general solver always sees `r <= 6` independent rows `U_r^T D W`.
#[derive(Debug, Clone)]
pub struct RowSpace {
    scale: [f64; 6],
    basis: Vec<[f64; 6]>,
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
        let scaled: Vec<f64> = columns
            .into_iter()
            .flat_map(|w| (0..6).map(move |r| w[r] * scale[r]))
            .collect();
        let n = scaled.len() / 6;
        // The SVD of D W itself, not the eigenvalues of D W W^T D: those are accurate only to
        // 1e-16 of the largest, so a direction with singular value 1e-9 of the largest (a
        // coincident grasp's spin moments, mu_s = 1e-3 mm at 4e3 mm) read as rank deficiency and
        // its wrenches as "cannot be balanced" (robustness soak, seed 3132).
        // Of the tall (D W)^T, whose right singular vectors are the left ones of D W: nalgebra's
        // U of the 6 x n matrix itself mixed a direction of singular value 1 with one of 1e-17
        // by 0.04 (six frictionless fingers on a sphere).
        let (sv, u) = if n == 0 {
            (
                nalgebra::DVector::zeros(6),
                nalgebra::DMatrix::identity(6, 6),
            )
        } else {
            let wt = nalgebra::DMatrix::from_row_slice(n, 6, &scaled);
            let svd = wt.svd(false, true);
            let u = match svd.v_t {
                Some(vt) => vt.transpose(),
                None => nalgebra::DMatrix::identity(6, svd.singular_values.len()),
            };
            (svd.singular_values, u)
        };
        let smax = sv.max().max(0.0);
        let kept: Vec<usize> = (0..sv.len())
            .filter(|&i| smax > 0.0 && sv[i] > RANK_TOL * smax)
            .collect();
        // Full rank: the scaled rows themselves (a rotation would make them dense for nothing).
        let basis = if kept.len() == 6 {
            (0..6)
                .map(|i| std::array::from_fn(|r| if r == i { 1.0 } else { 0.0 }))
                .collect()
        } else {
            kept.iter()
                .map(|&i| std::array::from_fn(|r| u[(r, i)]))
                .collect()
        };
        RowSpace { scale, basis }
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

    /// `w_ext` with its component outside the row space removed (the same rule as
    /// [`RowSpace::rhs`], for a method that works on all six rows): `None` if that component
    /// exceeds the tolerance, so the wrench cannot be balanced; `w_ext` itself at full rank.
    pub fn project(&self, w_ext: &Wrench) -> Option<Wrench> {
        if self.rank() == 6 {
            return Some(*w_ext);
        }
        let r = self.rhs(w_ext)?;
        let mut out = Wrench::zeros();
        for (b, v) in self.basis.iter().zip(&r.values) {
            for i in 0..6 {
                out[i] -= b[i] * v * r.norm / self.scale[i];
            }
        }
        Some(out)
    }

    /// A point of the reduced rows' `u`-space in the wrench's dual units: `u = D U_r y`, whose
    /// loads on any column `w` are `reduce(w) . y` (a solver's multipliers of the reduced
    /// equality rows, as a point of LP (24)'s `u`-space).
    pub fn lift(&self, y: &[f64]) -> Wrench {
        Wrench::from_fn(|i, _| {
            self.basis.iter().zip(y).map(|(b, v)| b[i] * v).sum::<f64>() * self.scale[i]
        })
    }

    /// The ray of a wrench's component outside the row space: `u = D v`, `v` the part of
    /// `D c` (`c = -w_ext`) orthogonal to the rows, so that every column's load `w^T u` is zero
    /// (round-off) and `-w_ext^T u = |v|^2`: scaled out, it certifies "cannot be balanced".
    pub fn outside_ray(&self, w_ext: &Wrench) -> Wrench {
        let c: [f64; 6] = std::array::from_fn(|r| -w_ext[r] * self.scale[r]);
        let along: Vec<f64> = self
            .basis
            .iter()
            .map(|b| (0..6).map(|r| b[r] * c[r]).sum())
            .collect();
        Wrench::from_fn(|r, _| {
            let back: f64 = self.basis.iter().zip(&along).map(|(b, v)| b[r] * v).sum();
            (c[r] - back) * self.scale[r]
        })
    }

    /// Whether an optimum `s_unit` of the normalized problem is believable (see
    /// [`MAX_AMPLIFICATION`]).
    pub fn believable(&self, s_unit: f64) -> bool {
        s_unit.is_finite() && s_unit <= MAX_AMPLIFICATION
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
    fn six_frictionless_fingers_on_a_sphere_have_rank_3_and_balance_forces() {
        // Moments p x n of round-off size only (p = -40 n): a square 6 x 6 W whose SVD's U, taken
        // from W itself, mixed a force direction with a round-off one by 0.04 and refused a pure
        // force (polar's against_lp, random case seed 120).
        let normals = [
            [
                0.5758877576911318,
                -0.38043686177280694,
                -0.7236166697540478,
            ],
            [0.6001077834920345, 0.5443286780337101, 0.5861543640222693],
            [
                0.9355111368931641,
                -0.16930426291917128,
                -0.31008866362099685,
            ],
            [
                0.12390311681315937,
                -0.8914858427945556,
                0.43577632994561055,
            ],
            [0.9202565792638299, 0.2985252798750175, 0.25300293594576534],
            [
                -0.11874800122666726,
                0.9892110744777748,
                0.08579255407783191,
            ],
        ];
        let cols: Vec<[f64; 6]> = normals
            .iter()
            .map(|n| {
                let p = n.map(|x| -40.0 * x);
                [
                    n[0],
                    n[1],
                    n[2],
                    p[1] * n[2] - p[2] * n[1],
                    p[2] * n[0] - p[0] * n[2],
                    p[0] * n[1] - p[1] * n[0],
                ]
            })
            .collect();
        let rs = RowSpace::new(cols.iter(), 40.0);
        assert_eq!(rs.rank(), 3);
        let w = Wrench::new(-1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let p = rs.project(&w).expect("a force is in the span");
        assert!((p - w).norm() < 1e-14, "{p:?}");
        assert!(
            rs.project(&Wrench::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0))
                .is_none()
        );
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
