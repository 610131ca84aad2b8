//! One cone block of the exact polar set, and the operations of the interior-point method on it.
//!
//! Every contact's polar constraint `g_n + h_i(g) <= 1`, `g = G_i^T u`, is written as one or more
//! blocks `s = b - A u` in a second-order cone `Q^N = {s : s_0 >= |(s_1, .., s_{N-1})|}` with
//! `b = e = (1, 0, .., 0)`, the cone's identity. `N = 1` is the half-line `s_0 >= 0`, so the same
//! code serves the linear rows (frictionless contacts, the soft-linear spin rows) and the cones.
//! The cone is self-dual: the multipliers `z` of a block lie in `Q^N` too, and they are the
//! contact's force in the block's coordinates.
//!
//! The operations are those of a primal-dual method with Nesterov-Todd scaling (Vandenberghe,
//! "The CVXOPT linear and quadratic cone program solvers", 2010; Domahidi, Chu and Boyd, "ECOS:
//! an SOCP solver for embedded systems", 2013): the scaling `W`, a scaled hyperbolic reflection
//! (`J = diag(1, -1, .., -1)`), which maps `z` and `s` to the same point `lambda = W z = W^-1 s`;
//! the Jordan product `x o y = (x^T y, x_0 y_1 + y_0 x_1)`
//! and its inverse; and the largest step that keeps a point in the cone.

use crate::native::V6;

/// `a . b` over `N` numbers.
#[inline(always)]
pub(crate) fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut acc = 0.0;
    for k in 0..N {
        acc += a[k] * b[k];
    }
    acc
}

#[inline(always)]
pub(crate) fn dot6(a: &V6, b: &V6) -> f64 {
    (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]) + (a[4] * b[4] + a[5] * b[5])
}

/// `|(x_1, .., x_{N-1})|`.
#[inline(always)]
pub(crate) fn tail<const N: usize>(x: &[f64; N]) -> f64 {
    tail_norm(x)
}

#[inline(always)]
fn tail_norm<const N: usize>(x: &[f64; N]) -> f64 {
    let mut acc = 0.0;
    for k in 1..N {
        acc += x[k] * x[k];
    }
    acc.sqrt()
}

/// A unit vector of the tail (`w_hat` where `w_1 = 0`, so that every tail direction is an
/// eigenvector).
#[inline(always)]
fn unit_tail<const N: usize>() -> [f64; N] {
    let mut out = [0.0; N];
    if N > 1 {
        out[1] = 1.0;
    }
    out
}

/// `x^T J x = x_0^2 - |x_1|^2`, without the cancellation of the plain difference.
#[inline(always)]
fn det<const N: usize>(x: &[f64; N]) -> f64 {
    let t = tail_norm(x);
    (x[0] - t) * (x[0] + t)
}

/// The Nesterov-Todd scaling of one block at `(s, z)`, both in the interior of `Q^N`:
/// `W = beta [w_0, w_1^T; w_1, I + w_1 w_1^T / (1 + w_0)]`, a hyperbolic reflection scaled,
/// symmetric, with `W z = W^-1 s` (ECOS's form; `w^T J w = 1`). It keeps what the passes reuse:
/// reciprocals, and the determinants of `s`, `z` and `lambda` (`det lambda = sqrt(det s det z)`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scaling<const N: usize> {
    beta: f64,
    inv_beta: f64,
    /// `w`, with `w^T J w = 1`.
    w: [f64; N],
    /// `1 / (1 + w_0)`.
    inv_1w: f64,
    /// `w_1 / |w_1|` and `w_0 + |w_1|` (see [`Scaling::spectrum`]).
    hat: [f64; N],
    wr: f64,
    /// `lambda = W z = W^-1 s`.
    pub(crate) lambda: [f64; N],
    inv_lambda0: f64,
    inv_det_lambda: f64,
    /// `det s`, `det z` (`x^T J x`).
    pub(crate) det_s: f64,
    pub(crate) det_z: f64,
}

impl<const N: usize> Scaling<N> {
    /// The identity scaling (at `s = z = e`).
    pub(crate) fn identity() -> Self {
        let mut e = [0.0; N];
        e[0] = 1.0;
        Scaling {
            beta: 1.0,
            inv_beta: 1.0,
            w: e,
            inv_1w: 0.5,
            hat: unit_tail(),
            wr: 1.0,
            lambda: e,
            inv_lambda0: 1.0,
            inv_det_lambda: 1.0,
            det_s: 1.0,
            det_z: 1.0,
        }
    }

    /// The scaling at `(s, z)`, or `None` if either has left the interior (round-off at the
    /// boundary).
    #[inline(always)]
    pub(crate) fn new(s: &[f64; N], z: &[f64; N]) -> Option<Self> {
        let (ds, dz) = (det(s), det(z));
        let interior = ds > 0.0 && dz > 0.0 && s[0] > 0.0 && z[0] > 0.0;
        if !interior {
            return None;
        }
        let (ns, nz) = (ds.sqrt(), dz.sqrt());
        let inv = 1.0 / (ns * nz);
        let (ins, inz) = (nz * inv, ns * inv);
        let mut sb = *s;
        let mut zb = *z;
        for k in 0..N {
            sb[k] *= ins;
            zb[k] *= inz;
        }
        let h = 0.5 / ((1.0 + dot(&sb, &zb)) * 0.5).sqrt();
        let mut w = [0.0; N];
        w[0] = (sb[0] + zb[0]) * h;
        for k in 1..N {
            w[k] = (sb[k] - zb[k]) * h;
        }
        let beta = (ns * inz).sqrt();
        let mut sc = Scaling {
            beta,
            inv_beta: 1.0 / beta,
            w,
            inv_1w: 1.0 / (1.0 + w[0]),
            hat: [0.0; N],
            wr: 0.0,
            lambda: [0.0; N],
            inv_lambda0: 0.0,
            inv_det_lambda: inv,
            det_s: ds,
            det_z: dz,
        };
        let r = tail_norm(&w);
        sc.hat = if r > 0.0 {
            let ir = 1.0 / r;
            let mut hat = w;
            hat[0] = 0.0;
            for v in hat[1..].iter_mut() {
                *v *= ir;
            }
            hat
        } else {
            unit_tail()
        };
        sc.wr = w[0] + r;
        sc.lambda = sc.w(z);
        sc.inv_lambda0 = 1.0 / sc.lambda[0];
        Some(sc)
    }

    /// `W x`.
    #[inline(always)]
    pub(crate) fn w(&self, x: &[f64; N]) -> [f64; N] {
        let w = &self.w;
        let mut tail = 0.0;
        for k in 1..N {
            tail += w[k] * x[k];
        }
        let t = x[0] + tail * self.inv_1w;
        let mut out = [0.0; N];
        out[0] = self.beta * (w[0] * x[0] + tail);
        for k in 1..N {
            out[k] = self.beta * (x[k] + t * w[k]);
        }
        out
    }

    /// `W^-1 x = beta^-1 [w_0, -w_1^T; -w_1, I + w_1 w_1^T / (1 + w_0)] x`.
    #[inline(always)]
    pub(crate) fn w_inv(&self, x: &[f64; N]) -> [f64; N] {
        let w = &self.w;
        let mut tail = 0.0;
        for k in 1..N {
            tail += w[k] * x[k];
        }
        let t = -x[0] + tail * self.inv_1w;
        let ib = self.inv_beta;
        let mut out = [0.0; N];
        out[0] = ib * (w[0] * x[0] - tail);
        for k in 1..N {
            out[k] = ib * (x[k] + t * w[k]);
        }
        out
    }

    /// `V x = W^2 x = beta^2 (2 w (w^T x) - J x)`.
    #[cfg(test)]
    pub(crate) fn v(&self, x: &[f64; N]) -> [f64; N] {
        let t = 2.0 * dot(&self.w, x);
        let b2 = self.beta * self.beta;
        let mut out = [0.0; N];
        out[0] = b2 * (t * self.w[0] - x[0]);
        for k in 1..N {
            out[k] = b2 * (t * self.w[k] + x[k]);
        }
        out
    }

    /// The spectrum of `W^-1` (and of `V^-1 = W^-2`, its square), for `N >= 2`: with `r = |w_1|`
    /// and `w_hat = w_1 / r`, the eigenvalues of `W^-1` are `beta^-1 (w_0 + r)` along
    /// `(1, -w_hat)`, `beta^-1 (w_0 - r) = beta^-1 / (w_0 + r)` along `(1, w_hat)` (`w^T J w = 1`),
    /// and `beta^-1` on the rest of the tail. Returns `(w_hat, w_0 + r)`.
    #[inline(always)]
    pub(crate) fn spectrum(&self) -> ([f64; N], f64) {
        (self.hat, self.wr)
    }

    /// `beta^-1`.
    #[inline(always)]
    pub(crate) fn inv_beta(&self) -> f64 {
        self.inv_beta
    }

    /// `lambda \ r`: the `v` with `lambda o v = r`.
    #[inline(always)]
    pub(crate) fn lambda_div(&self, r: &[f64; N]) -> [f64; N] {
        let l = &self.lambda;
        let mut tail = 0.0;
        for k in 1..N {
            tail += l[k] * r[k];
        }
        let v0 = (l[0] * r[0] - tail) * self.inv_det_lambda;
        let mut out = [0.0; N];
        out[0] = v0;
        for k in 1..N {
            out[k] = (r[k] - v0 * l[k]) * self.inv_lambda0;
        }
        out
    }
}

/// The Jordan product `x o y = (x^T y, x_0 y_1 + y_0 x_1)`.
#[inline(always)]
pub(crate) fn jordan<const N: usize>(x: &[f64; N], y: &[f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    out[0] = dot(x, y);
    for k in 1..N {
        out[k] = x[0] * y[k] + y[0] * x[k];
    }
    out
}

/// `lambda \ r`: the `w` with `lambda o w = r`, for `lambda` in the interior of the cone.
#[cfg(test)]
fn jordan_div<const N: usize>(lambda: &[f64; N], r: &[f64; N]) -> [f64; N] {
    let mut tail = 0.0;
    for k in 1..N {
        tail += lambda[k] * r[k];
    }
    let w0 = (lambda[0] * r[0] - tail) / det(lambda);
    let mut out = [0.0; N];
    out[0] = w0;
    for k in 1..N {
        out[k] = (r[k] - w0 * lambda[k]) / lambda[0];
    }
    out
}

/// The largest `alpha >= 0` with `x + alpha d` in the cone, for `x` in its interior with
/// `det x = x^T J x` given (`f64::INFINITY` if `d` points into the cone).
#[inline(always)]
pub(crate) fn max_step<const N: usize>(x: &[f64; N], det_x: f64, d: &[f64; N]) -> f64 {
    let dt = tail_norm(d);
    if d[0] >= dt {
        return f64::INFINITY;
    }
    // (x_0 + a d_0)^2 - |x_1 + a d_1|^2 = qa a^2 + qb a + qc, qc > 0; the first positive root.
    let qa = (d[0] - dt) * (d[0] + dt);
    let mut cross = x[0] * d[0];
    for k in 1..N {
        cross -= x[k] * d[k];
    }
    let qb = 2.0 * cross;
    let qc = det_x.max(0.0);
    let disc = (qb * qb - 4.0 * qa * qc).max(0.0);
    // The stable form of the smaller positive root: with qa < 0 there is one positive root, with
    // qa >= 0 (d in -Q, so d_0 < 0 and qb < 0) the first of two.
    let denom = -qb + disc.sqrt();
    let root = if denom > 0.0 {
        2.0 * qc / denom
    } else {
        f64::INFINITY
    };
    // The linear part: x_0 + a d_0 must stay positive too (where the root above is not defined:
    // N = 1, or the apex).
    if d[0] < 0.0 {
        root.min(-x[0] / d[0])
    } else {
        root
    }
}

/// Unit tail vectors that complete the unit tail vector `hat` (entries `1..N`) to an orthonormal
/// basis of the tail: for `N = 3` the one perpendicular vector, for `N = 4` two (the branchless
/// basis of Duff et al., "Building an orthonormal basis, revisited", JCGT 2017). Unused entries
/// are zero.
#[inline(always)]
pub(crate) fn complement<const N: usize>(hat: &[f64; N]) -> [[f64; N]; 2] {
    let mut out = [[0.0; N]; 2];
    match N {
        3 => {
            out[0][1] = -hat[2];
            out[0][2] = hat[1];
        }
        4 => {
            let (x, y, z) = (hat[1], hat[2], hat[3]);
            let sign = 1.0_f64.copysign(z);
            let a = -1.0 / (sign + z);
            let b = x * y * a;
            (out[0][1], out[0][2], out[0][3]) = (1.0 + sign * x * x * a, sign * b, -sign * x);
            (out[1][1], out[1][2], out[1][3]) = (b, sign + y * y * a, -y);
        }
        _ => {}
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close<const N: usize>(a: &[f64; N], b: &[f64; N], tol: f64) -> bool {
        a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
    }

    #[test]
    fn nt_scaling_maps_z_and_s_to_the_same_point() {
        let s = [2.0, 0.3, -1.1, 0.5];
        let z = [1.5, -0.7, 0.2, 0.9];
        let sc = Scaling::new(&s, &z).expect("interior");
        let wz = sc.w(&z);
        let winv_s = sc.w_inv(&s);
        assert!(close(&wz, &winv_s, 1e-14), "{wz:?} {winv_s:?}");
        let back = sc.w(&sc.w_inv(&[0.3, 1.0, -2.0, 0.1]));
        assert!(close(&back, &[0.3, 1.0, -2.0, 0.1], 1e-14));
        // V and V^-1 are W^2 and W^-2.
        let x = [0.3, 1.0, -2.0, 0.1];
        assert!(close(&sc.v(&x), &sc.w(&sc.w(&x)), 1e-13));
        // lambda's determinant and the division by it.
        let l = sc.lambda;
        assert!((det(&l) - (det(&s) * det(&z)).sqrt()).abs() < 1e-12);
        let r = [0.4, -0.2, 1.0, 0.3];
        assert!(close(&jordan(&l, &sc.lambda_div(&r)), &r, 1e-13));
        // The half-line: W = sqrt(s / z).
        let sc1 = Scaling::new(&[4.0], &[1.0]).expect("interior");
        assert!((sc1.w(&[1.0])[0] - 2.0).abs() < 1e-15);
        assert!((sc1.lambda[0] - 2.0).abs() < 1e-15);
    }

    #[test]
    fn jordan_division_inverts_the_product() {
        let l = [3.0, 1.0, -0.5];
        let w = [0.2, -1.0, 4.0];
        let r = jordan(&l, &w);
        assert!(close(&jordan_div(&l, &r), &w, 1e-14));
        assert!((jordan_div(&[2.0], &[6.0])[0] - 3.0).abs() < 1e-15);
    }

    #[test]
    fn max_step_lands_on_the_boundary() {
        let x = [2.0, 0.5, -0.3, 0.1];
        for d in [
            [-1.0, 0.2, 0.4, 0.0],
            [0.0, 3.0, 0.0, 0.0],
            [-0.5, -3.0, 1.0, 2.0],
        ] {
            let a = max_step(&x, det(&x), &d);
            let y: [f64; 4] = std::array::from_fn(|k| x[k] + a * d[k]);
            assert!(det(&y).abs() < 1e-12 && y[0] >= -1e-15, "{d:?} {a} {y:?}");
        }
        assert_eq!(max_step(&x, det(&x), &[1.0, 0.5, 0.0, 0.0]), f64::INFINITY);
        assert!((max_step(&[2.0], 4.0, &[-4.0]) - 0.5).abs() < 1e-15);
        assert_eq!(max_step(&[2.0], 4.0, &[1.0]), f64::INFINITY);
    }

    #[test]
    fn the_complement_completes_an_orthonormal_basis_of_the_tail() {
        let dirs: [[f64; 3]; 5] = [
            [0.6, -0.64, 0.48],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [1e-9, -2e-9, -1.0],
            [-0.8, 0.0, 0.6],
        ];
        for d in dirs {
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let hat = [0.0, d[0] / n, d[1] / n, d[2] / n];
            let p = complement(&hat);
            let basis = [hat, p[0], p[1]];
            for i in 0..3 {
                for j in 0..3 {
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!(
                        (dot(&basis[i], &basis[j]) - want).abs() < 1e-14,
                        "{d:?} {p:?}"
                    );
                }
            }
        }
        let p = complement(&[0.0, 0.6, -0.8]);
        assert!(p[0][0] == 0.0 && (p[0][1] * 0.6 - p[0][2] * 0.8).abs() < 1e-16);
        assert!((dot(&p[0], &p[0]) - 1.0).abs() < 1e-15);
    }
}
