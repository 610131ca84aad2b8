//! One block `s = e - A u` in `Q^N` and what an iteration does to it, in three passes.
//!
//! The Newton system (see `ipm.rs`) is solved through its 6 x 6 Schur complement
//! `H = sum A^T V^-1 A`, `V = W^2`, so every block-sized quantity is either gathered into a
//! 6-vector during a pass or computed from `dx` after the 6 x 6 solve: a block's
//! `dz = V^-1 (A dx - r)` for the second row's right-hand side `r`, and the Schur right-hand side
//! `A^T V^-1 r` is summed in the pass that knows `r`. With the scaling's
//! `V^-1 = beta^-2 (2 (J w)(J w)^T - J)`, a block's share of `H` is
//! `beta^-2 (2 p p^T - A^T J A)`, `p = A^T J w`, and `A^T J A` is fixed per grasp.

use super::V6;
use super::cone::{Scaling, dot, jordan, max_step, tail};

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

/// The packed lower triangle of a symmetric 6 x 6 matrix, row by row.
pub(crate) type Packed = [f64; 21];

/// `(i, j)` of packed entry `k` (`j <= i`).
pub(crate) const PACKED: [(usize, usize); 21] = {
    let mut out = [(0, 0); 21];
    let (mut i, mut k) = (0, 0);
    while i < 6 {
        let mut j = 0;
        while j <= i {
            out[k] = (i, j);
            k += 1;
            j += 1;
        }
        i += 1;
    }
    out
};

/// `A_t^T A_t` of the tail rows `a_1 .. a_{N-1}`, packed.
fn tail_gram<const N: usize>(a: &[V6; N]) -> Packed {
    let mut out = [0.0; 21];
    for (k, &(i, j)) in PACKED.iter().enumerate() {
        for row in &a[1..] {
            out[k] += row[i] * row[j];
        }
    }
    out
}

/// What the first pass gathers: residuals, the Newton matrix, and the right-hand sides.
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
    /// `H = sum A^T V^-1 A`, packed.
    pub(crate) h: Packed,
    /// `sum A^T V^-1 r_z` and `sum A^T W^-1 (lambda \ e)`: the predictor's and the corrector's
    /// Schur right-hand sides are combinations of these, of `A^T z` (`= A^T V^-1 s`) and of
    /// [`Second::pc`].
    pub(crate) rz: V6,
    pub(crate) ql: V6,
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
            h: [0.0; 21],
            rz: [0.0; 6],
            ql: [0.0; 6],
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
    /// `sum A^T W^-1 pc`, `pc = lambda \ ((W^-1 ds_a) o (W dz_a))`.
    pub(crate) pc: V6,
}

impl Default for Second {
    fn default() -> Self {
        Second {
            alpha: f64::INFINITY,
            lin: 0.0,
            quad: 0.0,
            pc: [0.0; 6],
        }
    }
}

/// What the corrector's pass gathers: its step and `A^T dz` (the first row's residual).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Third {
    pub(crate) alpha: f64,
    pub(crate) atdz: V6,
    /// `sum_blocks |A_b^T dz_b|_1`.
    pub(crate) atdz_terms: f64,
}

impl Default for Third {
    fn default() -> Self {
        Third {
            alpha: f64::INFINITY,
            atdz: [0.0; 6],
            atdz_terms: 0.0,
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
    /// `A_t^T A_t` of the tail rows, packed.
    tail_gram: Packed,
    /// The length of the normal row before the change of coordinates.
    rho: f64,
    s: [f64; N],
    z: [f64; N],
    sc: Scaling<N>,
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
            tail_gram: tail_gram(&a),
            rho: a[0].iter().map(|v| v * v).sum::<f64>().sqrt(),
            s: unit(),
            z: unit(),
            sc: Scaling::identity(),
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
        self.tail_gram = tail_gram(&a);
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

    /// `h += A^T V^-1 A` in the spectral form of `V^-1` ([`Scaling::spectrum`]): with
    /// `t = A_t^T w_hat` and `q_+- = (a_0 -+ t) / sqrt 2`,
    /// `beta^-2 ((w_0 + r)^2 q_+ q_+^T + (w_0 + r)^-2 q_- q_-^T + A_t^T A_t - t t^T)`, a sum of
    /// positive semidefinite terms each computed to its own relative accuracy. (The shorter
    /// `beta^-2 (2 p p^T - A^T J A)` cancels its large terms, and near the optimum the sum came
    /// out indefinite: a ring of four fingers with `mu = 1e-3`, hard case 269.)
    #[inline(always)]
    fn add_hessian(&self, h: &mut Packed) {
        let ib2 = self.sc.inv_beta2();
        let a0 = &self.a[0];
        if N == 1 {
            let v: V6 = std::array::from_fn(|c| ib2 * a0[c]);
            let mut k = 0;
            for i in 0..6 {
                for j in 0..=i {
                    h[k + j] += v[i] * a0[j];
                }
                k += i + 1;
            }
            return;
        }
        let (hat, big) = self.sc.spectrum();
        let mut t = [0.0; 6];
        add_transpose(&self.a, &hat, &mut t);
        let f = std::f64::consts::FRAC_1_SQRT_2;
        let qp: V6 = std::array::from_fn(|c| (a0[c] - t[c]) * f);
        let qm: V6 = std::array::from_fn(|c| (a0[c] + t[c]) * f);
        let (lp, lm) = (ib2 * big, ib2 / big);
        let sp: V6 = std::array::from_fn(|c| lp * qp[c]);
        let sm: V6 = std::array::from_fn(|c| lm * qm[c]);
        let st: V6 = std::array::from_fn(|c| ib2 * t[c]);
        let mut k = 0;
        for i in 0..6 {
            for j in 0..=i {
                h[k + j] +=
                    sp[i] * qp[j] + sm[i] * qm[j] + (ib2 * self.tail_gram[k + j] - st[i] * t[j]);
            }
            k += i + 1;
        }
    }

    /// `acc += A^T V^-1 r = beta^-2 (2 p (J w)^T r - A^T J r)`, `p = A^T J w`.
    #[inline(always)]
    fn add_schur_rhs(&self, p: &V6, r: &[f64; N], acc: &mut V6) {
        let ib2 = self.sc.inv_beta2();
        let t = 2.0 * self.sc.jw_dot(r);
        let mut jr = *r;
        for v in jr[1..].iter_mut() {
            *v = -*v;
        }
        let mut ajr = [0.0; 6];
        add_transpose(&self.a, &jr, &mut ajr);
        for c in 0..6 {
            acc[c] += ib2 * (t * p[c] - ajr[c]);
        }
    }

    /// The step of the last iteration (`alpha` along the stored direction), then the first pass
    /// at the new point `x`: residuals, the scaling, the block's share of `H` and of the
    /// right-hand sides.
    #[inline(never)]
    pub(crate) fn first(&mut self, alpha: f64, x: &V6, acc: &mut First) {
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
        self.add_hessian(&mut acc.h);
        let mut p = [0.0; 6];
        add_transpose(&self.a, &sc.jw(), &mut p);
        self.add_schur_rhs(&p, &self.rz, &mut acc.rz);
        self.ql = sc.lambda_div(&unit());
        add_transpose(&self.a, &sc.w_inv(&self.ql), &mut acc.ql);
    }

    /// The predictor (affine) direction from `dx`: `ds = -A dx - r_z` (the primal row) and
    /// `dz = V^-1 (A dx + r_z) - z` (`V^-1 s = z` exactly, so that no large cancelling term is
    /// formed); its step, `mu` after it, and Mehrotra's second-order term.
    #[inline(never)]
    pub(crate) fn second(&mut self, dx: &V6, acc: &mut Second) {
        let adx = times(&self.a, dx);
        let mut r = [0.0; N];
        for k in 0..N {
            r[k] = adx[k] + self.rz[k];
        }
        let vr = self.sc.v_inv(&r);
        let mut dz = [0.0; N];
        let mut ds = [0.0; N];
        for k in 0..N {
            dz[k] = vr[k] - self.z[k];
            ds[k] = -r[k];
        }
        acc.alpha = acc
            .alpha
            .min(max_step(&self.s, self.sc.det_s, &ds))
            .min(max_step(&self.z, self.sc.det_z, &dz));
        acc.lin += dot(&self.s, &dz) + dot(&ds, &self.z);
        acc.quad += dot(&ds, &dz);
        let corr = jordan(&self.sc.w_inv(&ds), &self.sc.w(&dz));
        self.pc = self.sc.lambda_div(&corr);
        add_transpose(&self.a, &self.sc.w_inv(&self.pc), &mut acc.pc);
    }

    /// The corrector (combined) direction from `dx`, with `q = pc - sigma mu (lambda \ e)`:
    /// `ds = -A dx - eta r_z` and `dz = V^-1 (A dx + eta r_z) - z - W^-1 q`; its step and `A^T dz`.
    #[inline(never)]
    pub(crate) fn third(&mut self, dx: &V6, k: &Corrector, acc: &mut Third) {
        let adx = times(&self.a, dx);
        let mut r = [0.0; N];
        let mut q = [0.0; N];
        for i in 0..N {
            r[i] = adx[i] + k.eta * self.rz[i];
            q[i] = self.pc[i] - k.sigma_mu * self.ql[i];
        }
        let vr = self.sc.v_inv(&r);
        let wq = self.sc.w_inv(&q);
        for i in 0..N {
            self.dz[i] = vr[i] - self.z[i] - wq[i];
            self.ds[i] = -r[i];
        }
        acc.alpha = acc
            .alpha
            .min(max_step(&self.s, self.sc.det_s, &self.ds))
            .min(max_step(&self.z, self.sc.det_z, &self.dz));
        let mut atdz = [0.0; 6];
        add_transpose(&self.a, &self.dz, &mut atdz);
        for c in 0..6 {
            acc.atdz[c] += atdz[c];
            acc.atdz_terms += atdz[c].abs();
        }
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

    #[test]
    fn schur_complement_is_the_blocks_operator() {
        let a: [V6; 4] = std::array::from_fn(|k| {
            std::array::from_fn(|c| ((k * 7 + c * 3) % 5) as f64 - 1.7 + 0.1 * k as f64)
        });
        let mut b = Block::new(a);
        b.s = [2.0, 0.3, -1.1, 0.5];
        b.z = [1.5, -0.7, 0.2, 0.9];
        let mut f = First::default();
        b.first(0.0, &[0.0; 6], &mut f);
        let mut h = [[0.0; 6]; 6];
        for (k, &(i, j)) in PACKED.iter().enumerate() {
            h[i][j] = f.h[k];
            h[j][i] = f.h[k];
        }
        let x = [0.3, -1.0, 0.5, 2.0, -0.2, 0.7];
        let mut op = [0.0; 6];
        add_transpose(&b.a, &b.sc.v_inv(&times(&b.a, &x)), &mut op);
        for i in 0..6 {
            let hx: f64 = (0..6).map(|j| h[i][j] * x[j]).sum();
            assert!(
                (hx - op[i]).abs() < 1e-12 * (1.0 + hx.abs()),
                "{hx} {}",
                op[i]
            );
        }
    }
}
