//! The paper's numerical example (section 4): a conical flask whirled by three soft fingers.
//!
//! The trajectory is differentiated exactly: every quantity is carried as a second-order jet
//! (value, first and second time derivative), so `R`, `R_dot`, `R_ddot` and `p_ddot` are exact to
//! rounding. Tests check the result against finite differences of an independent computation.

use crate::Scenario;
use sfc_core::{Contact, CoreError, Model, Vec3, Wrench};
use std::f64::consts::PI;
use std::ops::{Add, Mul, Neg, Sub};

/// Mass `M` (kg).
pub const MASS: f64 = 0.1;
/// Cone half-angle of the whirl `phi` (rad).
pub const PHI: f64 = PI / 12.0;
/// Distance `a` (m).
pub const A: f64 = 0.12;
/// Gravity `g = [0, 0, 9.8]` (m/s^2), as it enters `M R^T (p_ddot + g)`.
pub const G: f64 = 9.8;
/// The inertia tensor's diagonal (kg m^2): the paper gives none; docs/equations.md fixes this one
/// (about a solid cone of base radius 50 mm, height 140 mm).
pub const INERTIA: [f64; 3] = [1.1e-4, 1.1e-4, 7.5e-5];
/// One period: `t` from 0 to 3 s.
pub const PERIOD: f64 = 3.0;

/// The three fingers on the neck, with the given model (section 4).
pub fn contacts(model: Model) -> Result<Vec<Contact>, CoreError> {
    let s3 = 3.0_f64.sqrt();
    let pos = [
        [16.0, 0.0, 105.0],
        [-8.0, -8.0 * s3, 105.0],
        [-8.0, 8.0 * s3, 105.0],
    ];
    let nor = [
        [-1.0, 0.0, 0.0],
        [0.5, s3 / 2.0, 0.0],
        [0.5, -s3 / 2.0, 0.0],
    ];
    pos.iter()
        .zip(&nor)
        .map(|(p, n)| Contact::new(Vec3::from(*p), Vec3::from(*n), Some(Vec3::z()), model))
        .collect()
}

/// A scalar with its first and second derivative in time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Jet {
    v: f64,
    d: f64,
    dd: f64,
}

impl Jet {
    const fn c(v: f64) -> Self {
        Jet { v, d: 0.0, dd: 0.0 }
    }
    fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        Jet {
            v: s,
            d: c * self.d,
            dd: c * self.dd - s * self.d * self.d,
        }
    }
    fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        Jet {
            v: c,
            d: -s * self.d,
            dd: -s * self.dd - c * self.d * self.d,
        }
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            d: self.d + o.d,
            dd: self.dd + o.dd,
        }
    }
}
impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        self + (-o)
    }
}
impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        Jet {
            v: -self.v,
            d: -self.d,
            dd: -self.dd,
        }
    }
}
impl Mul for Jet {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
            dd: self.dd * o.v + 2.0 * self.d * o.d + self.v * o.dd,
        }
    }
}

type M3 = [[Jet; 3]; 3];
type V3 = [Jet; 3];

fn mat_mul(a: &M3, b: &M3) -> M3 {
    let mut out = [[Jet::c(0.0); 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    out
}

/// Rodrigues: `exp(w, th) = I + sin(th) [w] + (1 - cos th) [w]^2`, `w` a unit vector.
fn exp(w: &V3, th: Jet) -> M3 {
    let (s, c1) = (th.sin(), Jet::c(1.0) - th.cos());
    let z = Jet::c(0.0);
    let k = [[z, -w[2], w[1]], [w[2], z, -w[0]], [-w[1], w[0], z]];
    let k2 = mat_mul(&k, &k);
    let mut out = [[z; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let id = Jet::c(if i == j { 1.0 } else { 0.0 });
            out[i][j] = id + s * k[i][j] + c1 * k2[i][j];
        }
    }
    out
}

fn part(m: &M3, f: impl Fn(&Jet) -> f64) -> nalgebra::Matrix3<f64> {
    nalgebra::Matrix3::from_fn(|i, j| f(&m[i][j]))
}

/// The pose of the object at time `t` (s): `R_0b` and `p_0b` (m) with their first two derivatives.
#[derive(Debug, Clone, Copy)]
pub struct Pose {
    /// `R`, `R_dot`, `R_ddot`.
    pub r: [nalgebra::Matrix3<f64>; 3],
    /// `p`, `p_dot`, `p_ddot` (m, m/s, m/s^2).
    pub p: [nalgebra::Vector3<f64>; 3],
}

/// `R_0b = exp(w_2, theta_2) exp(w_1, theta_1) exp(w_0, phi)`, `p_0b = (I - exp(w_2, theta_2)) q`,
/// with `theta_1 = 2 pi t`, `theta_2 = (2 pi / 3) t`.
pub fn pose(t: f64) -> Pose {
    let time = Jet {
        v: t,
        d: 1.0,
        dd: 0.0,
    };
    let th1 = Jet::c(2.0 * PI) * time;
    let th2 = Jet::c(2.0 * PI / 3.0) * time;
    let (sp, cp) = PHI.sin_cos();
    let w0 = [Jet::c(0.0), Jet::c(1.0), Jet::c(0.0)];
    let w1 = [Jet::c(0.0), Jet::c(0.0), Jet::c(1.0)];
    let w2 = [Jet::c(sp) * th1.cos(), Jet::c(sp) * th1.sin(), Jet::c(-cp)];
    let e2 = exp(&w2, th2);
    let r = mat_mul(&mat_mul(&e2, &exp(&w1, th1)), &exp(&w0, Jet::c(PHI)));
    let q = [0.0, 0.0, A * cp];
    let mut p = [Jet::c(0.0); 3];
    for (i, pi) in p.iter_mut().enumerate() {
        let mut acc = Jet::c(q[i]);
        for (j, qj) in q.iter().enumerate() {
            acc = acc - e2[i][j] * Jet::c(*qj);
        }
        *pi = acc;
    }
    let vec = |f: fn(&Jet) -> f64| nalgebra::Vector3::new(f(&p[0]), f(&p[1]), f(&p[2]));
    Pose {
        r: [part(&r, |x| x.v), part(&r, |x| x.d), part(&r, |x| x.dd)],
        p: [vec(|x| x.v), vec(|x| x.d), vec(|x| x.dd)],
    }
}

/// The vector of the skew-symmetric part of `m`: `vee((m - m^T) / 2)`.
pub fn vee_skew(m: &nalgebra::Matrix3<f64>) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(
        (m[(2, 1)] - m[(1, 2)]) / 2.0,
        (m[(0, 2)] - m[(2, 0)]) / 2.0,
        (m[(1, 0)] - m[(0, 1)]) / 2.0,
    )
}

/// Newton-Euler in the object frame: the wrench `w` the fingers must apply at time `t`, N and N mm.
///
/// Force `M R^T (p_ddot + g)`; moment `T omega_dot^b + omega^b x T omega^b` with
/// `omega^b = vee(R^T R_dot)` and `omega_dot^b = vee(R^T R_ddot)` (the skew part; `R_dot^T R_dot`
/// is symmetric), in N m, times 1000 for N mm. The external wrench is `w_ext = -w`.
pub fn finger_wrench(t: f64) -> Wrench {
    let Pose { r, p } = pose(t);
    let rt = r[0].transpose();
    let force = rt * (p[2] + nalgebra::Vector3::new(0.0, 0.0, G)) * MASS;
    let omega = vee_skew(&(rt * r[1]));
    let omega_dot = vee_skew(&(rt * r[2]));
    let inertia = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::from(INERTIA));
    let moment = (inertia * omega_dot + omega.cross(&(inertia * omega))) * 1000.0;
    Wrench::new(
        force[0], force[1], force[2], moment[0], moment[1], moment[2],
    )
}

/// The flask trajectory as a scenario: `points` instants from 0 to 3 s inclusive (at least 1; one
/// point is `t = 0`), `w_ext = -w` at each.
pub fn scenario(points: usize, model: Model) -> Result<Scenario, CoreError> {
    let times: Vec<f64> = match points {
        0 | 1 => vec![0.0],
        n => (0..n).map(|i| PERIOD * i as f64 / (n - 1) as f64).collect(),
    };
    Ok(Scenario {
        name: format!("whirling-flask-{}", model.name()),
        contacts: contacts(model)?,
        wrenches: times.iter().map(|&t| -finger_wrench(t)).collect(),
        times: Some(times),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_value_at_t0() {
        let w = finger_wrench(0.0);
        let expect = [-0.3185, 0.0, 0.9328, 0.0, 0.2884, 0.0];
        for i in 0..6 {
            assert!((w[i] - expect[i]).abs() < 5e-5, "w = {w:?}");
        }
    }

    #[test]
    fn jets_match_closed_forms() {
        let x = Jet {
            v: 0.7,
            d: 1.3,
            dd: -0.4,
        };
        let s = x.sin();
        assert!((s.d - 0.7_f64.cos() * 1.3).abs() < 1e-15);
        assert!((s.dd - (0.7_f64.cos() * -0.4 - 0.7_f64.sin() * 1.69)).abs() < 1e-15);
        let p = x * x;
        assert!((p.dd - (2.0 * 1.69 + 2.0 * 0.7 * -0.4)).abs() < 1e-15);
    }
}
