//! The dense kernels of the Newton step: Gaussian elimination with partial pivoting, and the
//! least-norm solution by the singular value decomposition where the system is singular.

use super::newton::MAX_UNKNOWNS;

/// The least-norm solution of the symmetric `m x = b` (leading `n x n` block) in the
/// least-squares sense, by its eigendecomposition `m = V diag(l) V^T`: `x = sum_i v_i (v_i^T b) /
/// l_i` over the eigenvalues with `|l_i|` above `threshold` (the pseudo-inverse, as the singular
/// value decomposition gives it: a symmetric matrix's singular values are its eigenvalues'
/// sizes). `None` if it is not finite.
pub(super) fn least_norm(
    m: &[[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS],
    b: &[f64; MAX_UNKNOWNS],
    n: usize,
    threshold: f64,
) -> Option<[f64; MAX_UNKNOWNS]> {
    let a = nalgebra::DMatrix::from_fn(n, n, |i, j| m[i][j]);
    let eigen = nalgebra::SymmetricEigen::try_new(a, f64::EPSILON, 0)?;
    let mut out = [0.0; MAX_UNKNOWNS];
    for (k, &l) in eigen.eigenvalues.iter().enumerate() {
        if l.is_nan() || l.abs() <= threshold {
            continue;
        }
        let v = eigen.eigenvectors.column(k);
        let c = (0..n).map(|i| v[i] * b[i]).sum::<f64>() / l;
        for (o, vi) in out.iter_mut().zip(v.iter()) {
            *o += c * vi;
        }
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// Solves `m x = b` for the leading `n x n` block by Gaussian elimination with partial pivoting;
/// `x` replaces `b`. Returns `false` on a pivot below `threshold` (the Newton system's
/// `pivot_tol` times the size of its entries: its largest constraint-gradient entry or diagonal
/// entry of the curvature).
pub(super) fn solve_in_place(
    m: &mut [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS],
    b: &mut [f64; MAX_UNKNOWNS],
    n: usize,
    threshold: f64,
) -> bool {
    // One copy of the elimination per size, each with its loop bounds known to the compiler.
    macro_rules! sized {
        ($($k:literal)*) => {
            match n {
                $($k => eliminate(m, b, $k, threshold),)*
                _ => eliminate(m, b, n, threshold),
            }
        };
    }
    sized!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18)
}

/// [`solve_in_place`]'s elimination and back substitution.
#[inline(always)]
fn eliminate(
    m: &mut [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS],
    b: &mut [f64; MAX_UNKNOWNS],
    n: usize,
    threshold: f64,
) -> bool {
    let mut inverse = [0.0; MAX_UNKNOWNS];
    for k in 0..n {
        let mut p = k;
        let mut best = m[k][k].abs();
        for r in k + 1..n {
            let v = m[r][k].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        if best.is_nan() || best <= threshold {
            return false;
        }
        if p != k {
            // Only the columns still to be eliminated (the rest is not read again).
            let (upper, lower) = m.split_at_mut(p);
            upper[k][k..n].swap_with_slice(&mut lower[0][k..n]);
            b.swap(p, k);
        }
        let inv = 1.0 / m[k][k];
        inverse[k] = inv;
        let (done, rest) = m.split_at_mut(k + 1);
        let pivot_row = &done[k][..n];
        let bk = b[k];
        for (row, br) in rest[..n - k - 1].iter_mut().zip(&mut b[k + 1..n]) {
            let f = row[k] * inv;
            if f != 0.0 {
                // The whole row, a loop of fixed length: the columns left of the pivot are
                // never read again, and a fixed length is what the compiler vectorizes.
                for (x, p) in row[..n].iter_mut().zip(pivot_row) {
                    *x -= f * p;
                }
                *br -= f * bk;
            }
        }
    }
    // Back substitution by columns, with the pivots' inverses: each unknown, once known, is
    // taken out of the rows above it (no serial chain of divisions and subtractions).
    for k in (0..n).rev() {
        let x = b[k] * inverse[k];
        b[k] = x;
        for (br, row) in b[..k].iter_mut().zip(m.iter()) {
            *br -= row[k] * x;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_singular_consistent_system_gets_its_least_norm_solution() {
        // Rank 2 in 3 unknowns: x_0 + x_1 = 2 (twice) and x_2 = 1; every (t, 2 - t, 1) solves
        // it, the least-norm one is (1, 1, 1).
        let mut m = [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS];
        m[0][..3].copy_from_slice(&[1.0, 1.0, 0.0]);
        m[1][..3].copy_from_slice(&[1.0, 1.0, 0.0]);
        m[2][..3].copy_from_slice(&[0.0, 0.0, 1.0]);
        let mut b = [0.0; MAX_UNKNOWNS];
        b[..3].copy_from_slice(&[2.0, 2.0, 1.0]);
        assert!(!solve_in_place(&mut m.clone(), &mut b.clone(), 3, 2e-12));
        let x = least_norm(&m, &b, 3, 2e-12).expect("finite");
        for (i, want) in [1.0, 1.0, 1.0].iter().enumerate() {
            assert!((x[i] - want).abs() < 1e-14, "{x:?}");
        }
    }

    /// The eigendecomposition's least-norm step is the singular value decomposition's on the
    /// Newton systems' shape `[H, G; G^T, 0]` with a repeated column of `G` (more tight blocks
    /// than the wrench needs) and a singular `H`, for any consistent right-hand side.
    #[test]
    fn least_norm_agrees_with_the_singular_value_decomposition() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..200 {
            let n = 10;
            let mut m = [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS];
            // H = r r^T + s s^T (rank 2), G = [g1 g2 g3 g1].
            let (r, s): ([f64; 6], [f64; 6]) = (
                std::array::from_fn(|_| next()),
                std::array::from_fn(|_| next()),
            );
            let g: [[f64; 6]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| next()));
            for i in 0..6 {
                for j in 0..6 {
                    m[i][j] = r[i] * r[j] + s[i] * s[j];
                }
                for k in 0..4 {
                    m[i][6 + k] = g[k % 3][i];
                    m[6 + k][i] = g[k % 3][i];
                }
            }
            // A consistent right-hand side: m times a random vector.
            let x0: [f64; 10] = std::array::from_fn(|_| next());
            let mut b = [0.0; MAX_UNKNOWNS];
            for i in 0..n {
                b[i] = (0..n).map(|j| m[i][j] * x0[j]).sum();
            }
            let x = least_norm(&m, &b, n, 1e-12).expect("finite");
            let a = nalgebra::DMatrix::from_fn(n, n, |i, j| m[i][j]);
            let rhs = nalgebra::DVector::from_fn(n, |i, _| b[i]);
            let want = a.svd(true, true).solve(&rhs, 1e-12).expect("solves");
            let size = want.amax().max(1.0);
            for i in 0..n {
                assert!(
                    (x[i] - want[i]).abs() <= 1e-10 * size,
                    "{i}: {} {}",
                    x[i],
                    want[i]
                );
            }
        }
    }

    #[test]
    fn elimination_solves_a_permuted_system() {
        let mut m = [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS];
        let rows = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, -1.0]];
        for (i, r) in rows.iter().enumerate() {
            m[i][..3].copy_from_slice(r);
        }
        let x = [1.0, -2.0, 0.5];
        let mut b = [0.0; MAX_UNKNOWNS];
        for i in 0..3 {
            b[i] = (0..3).map(|j| rows[i][j] * x[j]).sum();
        }
        assert!(solve_in_place(&mut m, &mut b, 3, 3e-12));
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
        let mut singular = [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS];
        singular[0][0] = 1.0;
        singular[1][0] = 2.0;
        assert!(!solve_in_place(
            &mut singular,
            &mut [1.0; MAX_UNKNOWNS],
            2,
            2e-12
        ));
    }
}
