//! One block `s = e - A u` in `Q^N` and what an iteration does to it, in three passes.
//!
//! The Newton system (see `ipm.rs`) is solved as the least-squares problem `B dx = b` in six
//! unknowns (`lsq.rs`), `B = W^-1 A` every block's rows scaled by its Nesterov-Todd scaling: so
//! the first pass writes each block's rows of `B`, and the parts of `b` it knows, into [`Rows`];
//! the rest comes back from the solve: a block's `dz` is `W^-1` of its part of the residual
//! `B dx - b`, and `ds = -A dx - r` for the primal row's right-hand side `r`. The rows, `b` and
//! the residual are written in an orthonormal eigenbasis of `W` ([`Scaling::spectrum`]), where
//! each entry is computed to its own relative accuracy: `N` rows per block.

use super::V6;
use super::cone::{Scaling, complement, dot, jordan, max_step, tail};
use std::f64::consts::FRAC_1_SQRT_2;

/// The identity `e = (1, 0, .., 0)` of `Q^N`.
pub(crate) const fn unit<const N: usize>() -> [f64; N] {
    let mut e = [0.0; N];
    e[0] = 1.0;
    e
}

/// `acc += A^T y` for a block's `N` rows `A`.
#[inline(always)]
fn add_transpose<const N: usize>(rows: &[V6; N], y: &[f64; N], acc: &mut V6) {
    for k in 0..N {
        for c in 0..6 {
            acc[c] += rows[k][c] * y[k];
        }
    }
}

#[inline(always)]
fn times<const N: usize>(rows: &[V6; N], x: &V6) -> [f64; N] {
    std::array::from_fn(|k| {
        let r = &rows[k];
        (r[0] * x[0] + r[1] * x[1]) + (r[2] * x[2] + r[3] * x[3]) + (r[4] * x[4] + r[5] * x[5])
    })
}

/// The rows of the Newton system's least-squares form, every block's in turn, and the parts of
/// its right-hand sides, in the same order: the scaled point `lambda`, `W^-1 r_z`, `lambda \ e`
/// (the first pass) and Mehrotra's second-order term (the predictor's pass).
#[derive(Debug, Clone, Default)]
pub(crate) struct Rows {
    pub(crate) a: Vec<V6>,
    pub(crate) lambda: Vec<f64>,
    pub(crate) wrz: Vec<f64>,
    pub(crate) ql: Vec<f64>,
    pub(crate) pc: Vec<f64>,
}

impl Rows {
    /// Empties every part (the first pass writes them afresh).
    pub(crate) fn clear(&mut self) {
        self.a.clear();
        self.lambda.clear();
        self.wrz.clear();
        self.ql.clear();
        self.pc.clear();
    }
}

/// What the first pass gathers besides the rows: residuals and sums.
#[derive(Debug, Clone, Copy)]
pub(crate) struct First {
    /// `A^T z` (the forces' wrench, scaled rows).
    pub(crate) atz: V6,
    /// `sum_blocks rho_b z_b0`, `rho_b` the length of the block's normal row in the original
    /// (scaled) coordinates: the size of the forces' wrench terms, what the equilibrium
    /// residual is measured against (as [`sfc_core::verify`] does).
    pub(crate) terms: f64,
    /// `e^T z` (the normal forces' sum).
    pub(crate) ez: f64,
    /// `s^T z`.
    pub(crate) sz: f64,
    /// Whether every block's scaling exists (both points interior).
    pub(crate) interior: bool,
}

impl Default for First {
    fn default() -> Self {
        First {
            atz: [0.0; 6],
            terms: 0.0,
            ez: 0.0,
            sz: 0.0,
            interior: true,
        }
    }
}

/// What the predictor's pass gathers: its step, `mu` after it, and the second-order term.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Second {
    pub(crate) alpha: f64,
    /// `sum s^T dz + ds^T z` and `sum ds^T dz`: `mu` after a step `a` along the predictor is
    /// `(s^T z + a lin + a^2 quad) / nu`.
    pub(crate) lin: f64,
    pub(crate) quad: f64,
}

impl Default for Second {
    fn default() -> Self {
        Second {
            alpha: f64::INFINITY,
            lin: 0.0,
            quad: 0.0,
        }
    }
}

/// What the corrector's pass gathers: its step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Third {
    pub(crate) alpha: f64,
}

impl Default for Third {
    fn default() -> Self {
        Third {
            alpha: f64::INFINITY,
        }
    }
}

/// The corrector's coefficients: its primal row is `A dx + ds = -eta r_z`, its complementarity
/// row `lambda o (W dz + W^-1 ds) = -d_s`, `lambda \ d_s = lambda + pc - sigma mu (lambda \ e)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Corrector {
    pub(crate) eta: f64,
    pub(crate) sigma_mu: f64,
}

/// Everything the method keeps of one block `s = e - A u` in `Q^N`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Block<const N: usize> {
    /// The block's rows (scaled, in the iteration's coordinates: see `Metric`).
    a: [V6; N],
    /// The length of the normal row before the change of coordinates.
    rho: f64,
    s: [f64; N],
    z: [f64; N],
    sc: Scaling<N>,
    /// The unit tail vectors orthogonal to the scaling's `w_hat` (`N - 2` of them).
    perp: [[f64; N]; 2],
    /// `r_z = A x + s - e` (zero but for round-off: `x` is kept primal feasible).
    rz: [f64; N],
    /// `lambda \ e`.
    ql: [f64; N],
    /// `lambda \ ((W^-1 ds_a) o (W dz_a))`.
    pc: [f64; N],
    dz: [f64; N],
    ds: [f64; N],
}

impl<const N: usize> Block<N> {
    pub(crate) fn new(a: [V6; N]) -> Self {
        Block {
            a,
            rho: a[0].iter().map(|v| v * v).sum::<f64>().sqrt(),
            s: unit(),
            z: unit(),
            sc: Scaling::identity(),
            perp: [[0.0; N]; 2],
            rz: [0.0; N],
            ql: [0.0; N],
            pc: [0.0; N],
            dz: [0.0; N],
            ds: [0.0; N],
        }
    }

    /// The block's rows (scaled, rotated).
    pub(crate) fn rows(&self) -> &[V6; N] {
        &self.a
    }

    /// Replaces the rows (after a change of coordinates of `u`-space).
    pub(crate) fn set_rows(&mut self, a: [V6; N]) {
        self.a = a;
    }

    /// The start's first half: `s = e`, `z = A c`, the least-norm forces balancing `c` (the
    /// columns of `A` are orthonormal); returns the size `|z_0| + |z_1|` of that `z`.
    pub(crate) fn start(&mut self, v: &V6) -> f64 {
        self.s = unit();
        self.z = times(&self.a, v);
        self.dz = [0.0; N];
        self.ds = [0.0; N];
        self.z[0].abs() + tail(&self.z)
    }

    /// A warm start from the last solve's point, pulled back into the interior: `y = theta y_last`
    /// (so `s = e - A y` is `1 - theta` inside every block at least), `z = theta z_last +
    /// (1 - theta) zeta e`. Returns `z_0`.
    pub(crate) fn warm(&mut self, y: &V6, theta: f64, zeta: f64) -> f64 {
        let ay = times(&self.a, y);
        for k in 0..N {
            self.s[k] = -ay[k];
            self.z[k] *= theta;
        }
        self.s[0] += 1.0;
        self.z[0] += (1.0 - theta) * zeta;
        self.dz = [0.0; N];
        self.ds = [0.0; N];
        self.z[0]
    }

    /// The start's second half: `z = zeta e`.
    pub(crate) fn centre(&mut self, zeta: f64) {
        self.z = unit();
        self.z[0] = zeta;
    }

    /// `x_0 + |x_1|` of `A x`: the block's load `g_n + h(g)` at `x`.
    pub(crate) fn load(&self, x: &V6) -> f64 {
        let ax = times(&self.a, x);
        ax[0] + tail(&ax)
    }

    /// Writes the block's rows of `B = W^-1 A` in an orthonormal eigenbasis of `W`
    /// ([`Scaling::spectrum`]): with `t = A_t^T w_hat`, `beta^-1 (w_0 + r) (a_0 - t) / sqrt 2` and
    /// `beta^-1 (w_0 + r)^-1 (a_0 + t) / sqrt 2`, then (`N >= 3`) `beta^-1 A_t^T p` for the unit
    /// tail vectors `p` orthogonal to `w_hat` ([`complement`]). Their Gram matrix is the block's
    /// share of `A^T V^-1 A`, each row computed to its own relative accuracy (`W`'s eigenvalues
    /// span the inverse of the slack's distance to the boundary).
    #[inline(always)]
    fn push_rows(&self, out: &mut Vec<V6>) {
        let ib = self.sc.inv_beta();
        let a0 = &self.a[0];
        if N == 1 {
            out.push(a0.map(|v| ib * v));
            return;
        }
        let (hat, sq) = self.sc.spectrum();
        let mut t = [0.0; 6];
        add_transpose(&self.a, &hat, &mut t);
        let (lp, lm) = (ib * sq * FRAC_1_SQRT_2, ib / sq * FRAC_1_SQRT_2);
        out.push(std::array::from_fn(|c| lp * (a0[c] - t[c])));
        out.push(std::array::from_fn(|c| lm * (a0[c] + t[c])));
        for p in self.perp.iter().take(N.saturating_sub(2)) {
            let mut row = [0.0; 6];
            add_transpose(&self.a, p, &mut row);
            out.push(row.map(|v| ib * v));
        }
    }

    /// Writes `v` in the eigenbasis of [`Block::push_rows`]: `B^T` of it is `A^T W^-1 v`.
    #[inline(always)]
    fn push_spectral(&self, v: &[f64; N], out: &mut Vec<f64>) {
        if N == 1 {
            out.push(v[0]);
            return;
        }
        let (hat, _) = self.sc.spectrum();
        let ht = dot(&hat, v);
        out.push((v[0] - ht) * FRAC_1_SQRT_2);
        out.push((v[0] + ht) * FRAC_1_SQRT_2);
        for p in self.perp.iter().take(N.saturating_sub(2)) {
            out.push(dot(p, v));
        }
    }

    /// The step of the last iteration (`alpha` along the stored direction), then the first pass
    /// at the new point `x`: residuals, the scaling, the block's rows of the Newton system and
    /// the parts of its right-hand sides.
    #[inline(never)]
    pub(crate) fn first(&mut self, alpha: f64, x: &V6, acc: &mut First, rows: &mut Rows) {
        for k in 0..N {
            self.s[k] += alpha * self.ds[k];
            self.z[k] += alpha * self.dz[k];
        }
        let ax = times(&self.a, x);
        for k in 0..N {
            self.rz[k] = ax[k] + self.s[k];
        }
        self.rz[0] -= 1.0;
        let mut atz = [0.0; 6];
        add_transpose(&self.a, &self.z, &mut atz);
        for c in 0..6 {
            acc.atz[c] += atz[c];
        }
        acc.terms += self.rho * self.z[0];
        acc.ez += self.z[0];
        acc.sz += dot(&self.s, &self.z);
        let Some(sc) = Scaling::new(&self.s, &self.z) else {
            acc.interior = false;
            return;
        };
        self.sc = sc;
        if N >= 3 {
            self.perp = complement(&sc.spectrum().0);
        }
        self.push_rows(&mut rows.a);
        self.push_spectral(&sc.lambda, &mut rows.lambda);
        self.push_spectral(&sc.w_inv(&self.rz), &mut rows.wrz);
        self.ql = sc.lambda_div(&unit());
        self.push_spectral(&self.ql, &mut rows.ql);
    }

    /// The number of rows the block writes ([`Block::push_rows`]).
    pub(crate) const fn rows_count(&self) -> usize {
        N
    }

    /// `W^-1` of the vector whose coordinates in the eigenbasis of [`Block::push_rows`] are `e`
    /// (the block's entries of a least-squares residual `B dx - b`): `beta^-1 ((w_0 + r) q_+ e_+ +
    /// (w_0 + r)^-1 q_- e_- + sum_p p e_p)`, `q_+- = (1, -+ w_hat) / sqrt 2`.
    #[inline(always)]
    fn force_step(&self, e: &[f64]) -> [f64; N] {
        let ib = self.sc.inv_beta();
        let mut out = [0.0; N];
        if N == 1 {
            out[0] = ib * e[0];
            return out;
        }
        let (hat, sq) = self.sc.spectrum();
        let (p, m) = (
            ib * sq * e[0] * FRAC_1_SQRT_2,
            ib / sq * e[1] * FRAC_1_SQRT_2,
        );
        out[0] = p + m;
        for k in 1..N {
            out[k] = (m - p) * hat[k];
        }
        for (perp, ej) in self.perp.iter().zip(&e[2..]) {
            for k in 1..N {
                out[k] += ib * ej * perp[k];
            }
        }
        out
    }

    /// The predictor (affine) direction: `ds = -A dx - r_z` (the primal row) and `dz = W^-1 e`,
    /// `e = B dx - b` the block's part of the least-squares residual (`dz = V^-1 (A dx + r_z) -
    /// z`, without forming the terms of size `|W^-1|^2 |A dx|` that cancel); its step, `mu`
    /// after it, and Mehrotra's second-order term.
    #[inline(never)]
    pub(crate) fn second(&mut self, dx: &V6, e: &[f64], acc: &mut Second, pc: &mut Vec<f64>) {
        let adx = times(&self.a, dx);
        let dz = self.force_step(e);
        let mut ds = [0.0; N];
        for k in 0..N {
            ds[k] = -(adx[k] + self.rz[k]);
        }
        acc.alpha = acc
            .alpha
            .min(max_step(&self.s, self.sc.det_s, &ds))
            .min(max_step(&self.z, self.sc.det_z, &dz));
        acc.lin += dot(&self.s, &dz) + dot(&ds, &self.z);
        acc.quad += dot(&ds, &dz);
        let corr = jordan(&self.sc.w_inv(&ds), &self.sc.w(&dz));
        self.pc = self.sc.lambda_div(&corr);
        self.push_spectral(&self.pc, pc);
    }

    /// The corrector (combined) direction: `ds = -A dx - eta r_z` and `dz = W^-1 e` (`= V^-1 (A
    /// dx + eta r_z) - z - W^-1 q`, `q = pc - sigma mu (lambda \ e)`); its step.
    #[inline(never)]
    pub(crate) fn third(&mut self, dx: &V6, e: &[f64], k: &Corrector, acc: &mut Third) {
        let adx = times(&self.a, dx);
        self.dz = self.force_step(e);
        for i in 0..N {
            self.ds[i] = -(adx[i] + k.eta * self.rz[i]);
        }
        acc.alpha = acc
            .alpha
            .min(max_step(&self.s, self.sc.det_s, &self.ds))
            .min(max_step(&self.z, self.sc.det_z, &self.dz));
    }

    /// The block's current multipliers: its force in block coordinates.
    pub(crate) fn z(&self) -> &[f64; N] {
        &self.z
    }

    /// The block's current slack `s = e - A u`.
    pub(crate) fn s(&self) -> &[f64; N] {
        &self.s
    }

    /// Sets the multipliers (the first `N` of `z`) to an answer found another way.
    pub(crate) fn set_z(&mut self, z: &[f64]) {
        self.z.copy_from_slice(&z[..N]);
    }

    /// Adds the block's share of a force `z` (its first `N` entries) to the checks of an
    /// answer: `A^T z` to `atz`, `rho z_0` to `terms`.
    pub(crate) fn add_forces(&self, z: &[f64], atz: &mut V6, terms: &mut f64) {
        let mut zb = [0.0; N];
        zb.copy_from_slice(&z[..N]);
        add_transpose(&self.a, &zb, atz);
        *terms += self.rho * zb[0];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A block near the cone's boundary (the slack `1e-10` from it), where `W`'s eigenvalues
    /// span 1e10, and the interior of the cone at once.
    fn blocks() -> Vec<Block<4>> {
        let a: [V6; 4] = std::array::from_fn(|k| {
            std::array::from_fn(|c| ((k * 7 + c * 3) % 5) as f64 - 1.7 + 0.1 * k as f64)
        });
        let mut inner = Block::new(a);
        inner.s = [2.0, 0.3, -1.1, 0.5];
        inner.z = [1.5, -0.7, 0.2, 0.9];
        let mut edge = Block::new(a);
        let t = [0.6, -0.64, 0.48];
        let norm: f64 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
        edge.s = [norm.sqrt() + 1e-10, t[0], t[1], t[2]];
        edge.z = [1.0, -0.6 + 1e-3, 0.64, -0.48];
        vec![inner, edge]
    }

    #[test]
    fn the_rows_gram_is_the_blocks_operator_and_the_spectral_coordinates_its_right_hand_side() {
        for mut b in blocks() {
            let mut f = First::default();
            let mut rows = Rows::default();
            b.first(0.0, &[0.0; 6], &mut f, &mut rows);
            assert!(f.interior);
            assert_eq!(rows.a.len(), 4);
            let x = [0.3, -1.0, 0.5, 2.0, -0.2, 0.7];
            // B^T B x against A^T V^-1 A x.
            let mut op = [0.0; 6];
            add_transpose(&b.a, &b.sc.w_inv(&b.sc.w_inv(&times(&b.a, &x))), &mut op);
            let mut gram = [0.0; 6];
            for row in &rows.a {
                let bx: f64 = (0..6).map(|c| row[c] * x[c]).sum();
                for c in 0..6 {
                    gram[c] += row[c] * bx;
                }
            }
            let size = op.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for c in 0..6 {
                assert!((gram[c] - op[c]).abs() < 1e-12 * size, "{gram:?} {op:?}");
            }
            // B^T (spectral v) against A^T W^-1 v.
            let v = [0.4, -0.2, 1.0, 0.3];
            let mut sv = Vec::new();
            b.push_spectral(&v, &mut sv);
            let mut bt = [0.0; 6];
            for (row, s) in rows.a.iter().zip(&sv) {
                for c in 0..6 {
                    bt[c] += row[c] * s;
                }
            }
            let mut want = [0.0; 6];
            add_transpose(&b.a, &b.sc.w_inv(&v), &mut want);
            let size = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for c in 0..6 {
                assert!((bt[c] - want[c]).abs() < 1e-12 * size, "{bt:?} {want:?}");
            }
        }
    }
}
