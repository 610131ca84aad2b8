//! The interior point's Newton system as the least-squares problem it is.
//!
//! Each iteration's system reduces to `H dx = r1 + B^T b` with `B = W^-1 A` (every block's rows
//! scaled by its Nesterov-Todd scaling, stacked) and `H = B^T B`: so `dx = dx_b + H^-1 r1`,
//! `dx_b` the least-squares solution of `B dx = b`. Forming `H` squares `B`'s condition
//! number. Near the optimum a tight block's scaling has eigenvalues `(w_0 + |w_1|)^(+-1)`, whose
//! ratio is the inverse of its slack's distance to the cone's boundary; where the optimum is
//! degenerate (a ring of two fingers whose forces' split is free to round-off, an edge of
//! optimal `u`), `H` then has eigenvalues below its round-off (`1e-16` of `1e8`), and its
//! Cholesky factor gives a step as long as that round-off allows, out of the cones. The
//! Householder factorization `B = Q R` works with `B` itself: `R` is `B`'s factor to round-off of
//! `B`, `dx_b = R^-1 Q^T b`, and only the equilibrium residual `r1` (small near the optimum)
//! passes through `H^-1 = R^-1 R^-T`.

use super::V6;

/// The Householder factorization `B = Q R` of the stacked rows' first `rank` columns (the
/// iteration's coordinates from `rank` on are outside the rows' span and held at zero).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Factor {
    /// `R`, upper triangular; rows and columns from `rank` on are the identity's.
    r: [[f64; 6]; 6],
    /// The reflections' `tau` (`H_j = I - tau_j v_j v_j^T`, `v_j` below the diagonal of the
    /// factored rows with an implicit 1 on it).
    tau: V6,
    rank: usize,
}

impl Factor {
    /// Factors `rows` in place (their part below the diagonal becomes the reflections' vectors).
    /// A diagonal entry of `R` below `relative_floor` of its column's length is round-off: it is raised
    /// to that, so that the step in that direction is finite (the rule is relative to each
    /// column, so it does not depend on how the variables are scaled). `None` if an entry is not
    /// finite.
    pub(crate) fn new(rows: &mut [V6], rank: usize, relative_floor: f64) -> Option<Self> {
        let mut r = [[0.0; 6]; 6];
        for (i, row) in r.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        let mut tau = [0.0; 6];
        for j in 0..rank.min(rows.len()) {
            let (top, rest) = rows[j..].split_at_mut(1);
            let head = top[0][j];
            let below: f64 = rest.iter().map(|x| x[j] * x[j]).sum();
            let norm = (head * head + below).sqrt();
            if !norm.is_finite() {
                return None;
            }
            if norm == 0.0 {
                // A column of zeros within the rows' rank: `A`'s columns there are not zero and
                // every scaling is positive definite, so this is not reached; `R` keeps the
                // identity's row, which keeps the step finite.
                continue;
            }
            let mut diag = head;
            if below > 0.0 {
                let beta = if head > 0.0 { -norm } else { norm };
                let v0 = head - beta;
                let inv = 1.0 / v0;
                for x in rest.iter_mut() {
                    x[j] *= inv;
                }
                tau[j] = (beta - head) / beta;
                // I - tau v v^T on the columns after j (those beyond the rank are zero in every
                // row): one pass for v^T x, one to update.
                // (Full-width loops, the columns up to j masked out: they vectorize.)
                let mut s = top[0];
                for x in rest.iter() {
                    let vj = x[j];
                    for c in 0..6 {
                        s[c] += vj * x[c];
                    }
                }
                for (c, v) in s.iter_mut().enumerate() {
                    *v = if c > j { tau[j] * *v } else { 0.0 };
                }
                for c in 0..6 {
                    top[0][c] -= s[c];
                }
                for x in rest.iter_mut() {
                    let vj = x[j];
                    for c in 0..6 {
                        x[c] -= s[c] * vj;
                    }
                }
                diag = beta;
            }
            let floor = relative_floor * norm;
            r[j][j] = if diag.abs() >= floor {
                diag
            } else {
                floor.copysign(diag)
            };
            r[j][j + 1..rank].copy_from_slice(&top[0][j + 1..rank]);
        }
        r.iter()
            .flatten()
            .all(|v| v.is_finite())
            .then_some(Factor { r, tau, rank })
    }

    /// `dx = H^-1 (r1 + B^T b)`, and its residual `B dx - b` in place of `b` (one entry per
    /// row), computed through `Q`: with `Q^T b = (c_1, c_2)`, `dx = R^-1 (c_1 + R^-T r1)` and
    /// `B dx - b = Q (R^-T r1, -c_2)`, accurate to round-off of `b` and `r1` where `B dx` and `b`
    /// are both far larger than their difference.
    pub(crate) fn solve(&self, rows: &[V6], r1: &V6, b: &mut [f64]) -> V6 {
        let n = rows.len().min(b.len());
        let k = self.rank.min(n);
        // Q^T b.
        for j in 0..k {
            self.reflect(j, rows, b);
        }
        let top = self.lower(r1);
        let mut c = [0.0; 6];
        for j in 0..k {
            c[j] = b[j] + top[j];
            b[j] = top[j];
        }
        for v in b[k..n].iter_mut() {
            *v = -*v;
        }
        // Q (R^-T r1, -c_2).
        for j in (0..k).rev() {
            self.reflect(j, rows, b);
        }
        self.upper(c)
    }

    /// `b <- (I - tau_j v_j v_j^T) b`.
    fn reflect(&self, j: usize, rows: &[V6], b: &mut [f64]) {
        let t = self.tau[j];
        if t == 0.0 {
            return;
        }
        let n = rows.len().min(b.len());
        let mut s = b[j];
        for (x, bi) in rows[j + 1..n].iter().zip(&b[j + 1..n]) {
            s += x[j] * bi;
        }
        s *= t;
        b[j] -= s;
        for (x, bi) in rows[j + 1..n].iter().zip(&mut b[j + 1..n]) {
            *bi -= s * x[j];
        }
    }

    /// `R^-T r` on the first `rank` entries.
    fn lower(&self, r: &V6) -> V6 {
        let mut y = [0.0; 6];
        for i in 0..self.rank {
            let mut v = r[i];
            for (k, yk) in y.iter().enumerate().take(i) {
                v -= self.r[k][i] * yk;
            }
            y[i] = v / self.r[i][i];
        }
        y
    }

    /// `R^-1 y` on the first `rank` entries.
    fn upper(&self, mut y: V6) -> V6 {
        for i in (0..self.rank).rev() {
            let mut v = y[i];
            for k in i + 1..self.rank {
                v -= self.r[i][k] * y[k];
            }
            y[i] = v / self.r[i][i];
        }
        for v in y[self.rank..].iter_mut() {
            *v = 0.0;
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<V6> {
        (0..9)
            .map(|i| {
                std::array::from_fn(|c| {
                    (((i * 5 + c * 7) % 11) as f64 - 4.5) * (1.0 + 0.1 * c as f64)
                })
            })
            .collect()
    }

    fn times(a: &[V6], x: &V6) -> Vec<f64> {
        a.iter()
            .map(|r| (0..6).map(|c| r[c] * x[c]).sum())
            .collect()
    }

    fn transpose_times(a: &[V6], v: &[f64]) -> V6 {
        let mut out = [0.0; 6];
        for (r, vi) in a.iter().zip(v) {
            for c in 0..6 {
                out[c] += r[c] * vi;
            }
        }
        out
    }

    #[test]
    fn the_step_solves_the_normal_equations_and_its_residual_is_returned() {
        let b0: Vec<f64> = (0..9).map(|i| (i as f64 * 0.7).sin()).collect();
        let r1 = [0.3, -0.1, 0.2, 0.05, -0.4, 0.1];
        let a0 = rows();
        let mut a = a0.clone();
        let f = Factor::new(&mut a, 6, 1e-14).expect("finite");
        let mut b = b0.clone();
        let x = f.solve(&a, &r1, &mut b);
        // B^T (B x - b) = r1, and the residual returned is B x - b.
        let res: Vec<f64> = times(&a0, &x).iter().zip(&b0).map(|(p, q)| p - q).collect();
        let g = transpose_times(&a0, &res);
        for c in 0..6 {
            assert!((g[c] - r1[c]).abs() < 1e-12, "{g:?}");
        }
        for (mine, direct) in b.iter().zip(&res) {
            assert!((mine - direct).abs() < 1e-12, "{b:?} {res:?}");
        }
    }

    #[test]
    fn columns_beyond_the_rank_get_no_step() {
        let mut a: Vec<V6> = rows()
            .into_iter()
            .map(|mut r| {
                r[4] = 0.0;
                r[5] = 0.0;
                r
            })
            .collect();
        let f = Factor::new(&mut a, 4, 1e-14).expect("finite");
        let mut b = vec![1.0; a.len()];
        let x = f.solve(&a, &[1.0; 6], &mut b);
        assert_eq!((x[4], x[5]), (0.0, 0.0));
        assert!(x[..4].iter().all(|v| v.is_finite() && *v != 0.0));
    }

    #[test]
    fn a_badly_scaled_system_is_solved_to_its_rows_accuracy() {
        // Columns whose scales differ by 1e8: the normal equations' matrix spans 1e16, the rows
        // only 1e8; and a consistent right-hand side, whose residual must come out as
        // round-off of b, not of the terms of B x.
        let a0: Vec<V6> = rows()
            .into_iter()
            .map(|r| std::array::from_fn(|c| r[c] * if c < 2 { 1e4 } else { 1e-4 }))
            .collect();
        let x_true: V6 = [1.0, -2.0, 3.0, 0.5, -1.5, 2.5];
        let b0 = times(&a0, &x_true);
        let mut a = a0.clone();
        let f = Factor::new(&mut a, 6, 1e-14).expect("finite");
        let mut b = b0.clone();
        let x = f.solve(&a, &[0.0; 6], &mut b);
        for c in 0..6 {
            assert!((x[c] - x_true[c]).abs() < 1e-6 * x_true[c].abs(), "{x:?}");
        }
        let size = b0.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(b.iter().all(|v| v.abs() < 1e-13 * size), "{b:?}");
    }
}
