//! The metric of `u`-space in which the native solver iterates: the stacked block rows
//! whitened by their singular value decomposition.

use super::V6;
use super::cone::dot6;

/// The metric of `u`-space in which the iteration works: from the singular value decomposition
/// `A = U Sigma V^T` of the stacked block rows (scaled), the coordinates
/// `y_k = sigma_k v_k^T u` for the kept singular values, so that the rows become `A V Sigma^-1`,
/// whose columns are orthonormal: `sum A^T A = I`. Grasps whose rows span decades (coincident
/// contacts, spin friction of 1e-3 mm on a grasp of 1e4 mm) then pose a well-scaled problem, and
/// `u` of size `1e5` (forces `1e5` times the wrench) costs no digits in `A u`. Coordinates from
/// `rank` on are the directions no row sees; they are held at zero.
#[derive(Debug, Clone)]
pub(super) struct Metric {
    pub(super) rank: usize,
    /// `v_k`: kept first (largest `sigma` first), then the dropped directions.
    v: [V6; 6],
    /// `sigma_k` for the kept directions.
    sigma: V6,
}

impl Metric {
    /// The metric of the stacked rows `rows`, singular values below `rank_tol` of the largest
    /// dropped.
    pub(super) fn new(rows: &[V6], rank_tol: f64) -> Self {
        let identity = Metric {
            rank: 6,
            v: std::array::from_fn(|k| std::array::from_fn(|c| if c == k { 1.0 } else { 0.0 })),
            sigma: [1.0; 6],
        };
        if rows.is_empty() {
            return identity;
        }
        // At least 6 rows (zero rows change nothing): nalgebra's right singular vectors of a
        // wide matrix are not orthogonal to its rows to round-off (one soft finger, 4 rows).
        let n = rows.len().max(6);
        let m = nalgebra::DMatrix::from_fn(n, 6, |i, j| rows.get(i).map_or(0.0, |r| r[j]));
        let svd = m.svd(false, true);
        let Some(vt) = svd.v_t else {
            return identity;
        };
        let sv = &svd.singular_values;
        let smax = sv.iter().copied().fold(0.0_f64, f64::max);
        if smax.is_nan() || smax <= 0.0 || smax.is_infinite() {
            return identity;
        }
        let mut order: Vec<usize> = (0..sv.len()).collect();
        order.sort_by(|&a, &b| sv[b].total_cmp(&sv[a]));
        let rank = order.iter().filter(|&&i| sv[i] > rank_tol * smax).count();
        // The kept directions, then an orthonormal completion (the singular vectors of the
        // dropped values, and more if the rows were fewer than 6).
        let mut v: Vec<V6> = order
            .iter()
            .map(|&i| std::array::from_fn(|c| vt[(i, c)]))
            .collect();
        v.truncate(rank);
        for e in 0..6 {
            if v.len() == 6 {
                break;
            }
            let mut w: V6 = std::array::from_fn(|c| if c == e { 1.0 } else { 0.0 });
            for _ in 0..2 {
                for b in &v {
                    let p = dot6(b, &w);
                    for c in 0..6 {
                        w[c] -= p * b[c];
                    }
                }
            }
            let n = dot6(&w, &w).sqrt();
            if n > 1e-6 {
                v.push(w.map(|x| x / n));
            }
        }
        let mut out = identity;
        out.rank = rank;
        for (k, b) in v.iter().enumerate().take(6) {
            out.v[k] = *b;
        }
        for k in 0..rank {
            out.sigma[k] = sv[order[k]];
        }
        out
    }

    /// A row in the iteration's coordinates: `(v_k^T a / sigma_k)_k`, zero beyond the rank.
    pub(super) fn row(&self, a: &V6) -> V6 {
        std::array::from_fn(|k| {
            if k < self.rank {
                dot6(&self.v[k], a) / self.sigma[k]
            } else {
                0.0
            }
        })
    }

    /// The objective `c` in the iteration's coordinates, and its part outside the rows' span
    /// (in the original coordinates).
    pub(super) fn objective(&self, c: &V6) -> (V6, V6) {
        let y = self.row(c);
        let mut outside = [0.0; 6];
        for k in self.rank..6 {
            let p = dot6(&self.v[k], c);
            for i in 0..6 {
                outside[i] += p * self.v[k][i];
            }
        }
        (y, outside)
    }

    /// A point `y` of the iteration back in `u`-space (scaled rows): `sum v_k y_k / sigma_k`.
    pub(super) fn point(&self, y: &V6) -> V6 {
        let mut x = [0.0; 6];
        for k in 0..self.rank {
            for i in 0..6 {
                x[i] += self.v[k][i] * y[k] / self.sigma[k];
            }
        }
        x
    }

    /// A residual of the iteration's first row back in wrench space (scaled rows):
    /// `sum v_k sigma_k r_k`.
    pub(super) fn wrench(&self, r: &V6) -> V6 {
        let mut x = [0.0; 6];
        for k in 0..self.rank {
            for i in 0..6 {
                x[i] += self.v[k][i] * r[k] * self.sigma[k];
            }
        }
        x
    }
}
