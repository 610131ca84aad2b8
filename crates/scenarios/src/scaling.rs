//! The scaling family behind the paper's O(ml) claim: soft-elliptic contacts on a sphere, `ml`
//! from 36 to about 10^5, varying `m` at fixed `l` and `l` at fixed `m`. Shared by the criterion
//! benches and the study, so both time the same grasps.

use crate::generate::{self, GraspSpec, ModelKind, Shape};
use sfc_core::{Contact, CoreError, Linearization, Wrench};
use std::f64::consts::PI;

/// One member of the scaling family.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScalingCase {
    /// Contacts.
    pub m: usize,
    /// Points per ring.
    pub j: usize,
    /// Rings (soft-elliptic contacts).
    pub k: usize,
}

impl ScalingCase {
    /// Edges per contact, eq. (10): `l = 2JK - J + 2`.
    pub fn l(&self) -> usize {
        2 * self.j * self.k - self.j + 2
    }
    /// `ml`, the number of primitive wrenches.
    pub fn ml(&self) -> usize {
        self.m * self.l()
    }
    /// A label `m..-l..-ml..`.
    pub fn label(&self) -> String {
        format!("m{}-l{}-ml{}", self.m, self.l(), self.ml())
    }
    /// The case's `{J, K}`.
    pub fn linearization(&self) -> Result<Linearization, CoreError> {
        Linearization::new(self.j, self.k)
    }
}

/// The benches' nine cases.
pub const BENCH: [ScalingCase; 9] = [
    ScalingCase { m: 3, j: 10, k: 1 },
    ScalingCase { m: 8, j: 10, k: 1 },
    ScalingCase { m: 32, j: 10, k: 1 },
    ScalingCase { m: 8, j: 16, k: 4 },
    ScalingCase { m: 8, j: 32, k: 8 },
    ScalingCase { m: 8, j: 64, k: 16 },
    ScalingCase { m: 64, j: 16, k: 4 },
    ScalingCase {
        m: 50,
        j: 105,
        k: 10,
    },
    ScalingCase {
        m: 64,
        j: 64,
        k: 12,
    },
];

/// `m` varies at fixed `l = 12` (`J = 10, K = 1`): `ml` from 36 to 100 800.
pub fn m_series() -> Vec<ScalingCase> {
    [3, 6, 12, 24, 48, 96, 192, 384, 768, 1536, 3072, 6144, 8400]
        .into_iter()
        .map(|m| ScalingCase { m, j: 10, k: 1 })
        .collect()
}

/// `l` varies at fixed `m = 8`: `l` from 12 to 12 546, `ml` from 96 to 100 368.
pub fn l_series() -> Vec<ScalingCase> {
    [
        (10, 1),
        (16, 1),
        (16, 2),
        (32, 2),
        (32, 4),
        (64, 4),
        (64, 8),
        (128, 8),
        (128, 16),
        (256, 16),
        (256, 25),
    ]
    .into_iter()
    .map(|(j, k)| ScalingCase { m: 8, j, k })
    .collect()
}

/// The case's contacts: seeded by `ml`; soft-elliptic on a sphere of radius 40 mm, `mu` in
/// 0.3..1, `mu_s` in 1..5 mm.
pub fn contacts(case: ScalingCase) -> Result<Vec<Contact>, CoreError> {
    spec(case).sample(&mut generate::rng(case.ml() as u64))
}

/// The contacts (as [`contacts`]) and then `n` random wrenches (forces up to 1 N, moments up to
/// 20 N mm) from the same generator: the benches' inputs.
pub fn random_wrenches(
    case: ScalingCase,
    n: usize,
) -> Result<(Vec<Contact>, Vec<Wrench>), CoreError> {
    let mut rng = generate::rng(case.ml() as u64);
    let contacts = spec(case).sample(&mut rng)?;
    Ok((contacts, generate::wrenches(&mut rng, n, 1.0, 20.0)))
}

/// `n` wrenches on a closed smooth path (an ellipse in wrench space, forces up to about 1 N and
/// moments up to about 20 N mm, seeded by `ml`), so that consecutive wrenches are close, as on a
/// trajectory, and the last leads back to the first: what a warm start is for.
pub fn path(case: ScalingCase, n: usize) -> Vec<Wrench> {
    let mut rng = generate::rng(case.ml() as u64 ^ 0x5eed);
    let mut axis = || {
        let f = generate::unit_vector(&mut rng) * 0.7;
        let m = generate::unit_vector(&mut rng) * 14.0;
        Wrench::new(f[0], f[1], f[2], m[0], m[1], m[2])
    };
    let (a, b) = (axis(), axis());
    (0..n)
        .map(|i| {
            let th = 2.0 * PI * i as f64 / n.max(1) as f64;
            a * th.cos() + b * th.sin()
        })
        .collect()
}

fn spec(case: ScalingCase) -> GraspSpec {
    GraspSpec {
        mu: (0.3, 1.0),
        mu_s: (1.0, 5.0),
        ..GraspSpec::new(
            Shape::Sphere { radius: 40.0 },
            case.m,
            ModelKind::SoftElliptic,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_span_36_to_a_hundred_thousand() {
        let m = m_series();
        let l = l_series();
        assert_eq!(m[0].ml(), 36);
        assert!(m.iter().all(|c| c.l() == 12));
        assert!(l.iter().all(|c| c.m == 8));
        assert!(m.last().is_some_and(|c| c.ml() >= 100_000));
        assert!(l.last().is_some_and(|c| c.ml() >= 100_000));
        for c in m.iter().chain(&l).chain(&BENCH) {
            let lin = c.linearization().expect("valid");
            assert_eq!(
                lin.edges_per_contact(&sfc_core::Model::SoftElliptic { mu: 1.0, mu_s: 1.0 }),
                c.l()
            );
        }
    }

    #[test]
    fn path_is_closed_and_smooth() {
        let c = BENCH[0];
        let p = path(c, 64);
        let step = (p[1] - p[0]).norm();
        let close = (p[0] - p[63]).norm();
        // The way back from the last to the first is one step like the others.
        assert!(close < 1.5 * step && step < 1.5 * close, "{close} {step}");
        assert!(step < 0.2 * p[0].norm());
    }
}
