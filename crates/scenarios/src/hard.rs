//! Hard grasps for the robustness laws and the soak: every friction model mixed, friction over
//! decades (`mu` 1e-3..10, `mu_s` 1e-3..1e3 mm), positions from 1e-3 to 1e4 mm, wrenches from
//! 1e-9 to 1e6, and the degenerate families that break naive solvers: coplanar, coincident and
//! duplicated contacts, and exactly symmetric rings. One seed gives one case on every machine.

use crate::generate::{self, ModelKind, Shape, unit_vector};
use rand::Rng;
use sfc_core::{Contact, CoreError, Linearization, Model, Vec3, Wrench};

/// The family a hard case comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Random points on a sphere, inward normals.
    Random,
    /// All contacts in the plane `z = 0`, random normals.
    Coplanar,
    /// All contacts at one point, different normals.
    Coincident,
    /// A random grasp with one contact repeated exactly.
    Duplicated,
    /// `m` fingers equally spaced on a circle, exactly symmetric.
    Ring,
}

impl Family {
    /// Every family, in the order seeds cycle through them.
    pub const ALL: [Family; 5] = [
        Family::Random,
        Family::Coplanar,
        Family::Coincident,
        Family::Duplicated,
        Family::Ring,
    ];
}

/// One hard case: a grasp, its linearization and wrenches to solve.
#[derive(Debug, Clone)]
pub struct HardCase {
    /// The family.
    pub family: Family,
    /// The contacts.
    pub contacts: Vec<Contact>,
    /// `{J, K}`, `J` in 3..=12, `K` in 1..=3.
    pub lin: Linearization,
    /// The external wrenches: random directions with magnitudes from 1e-9 to 1e6, an axis-aligned
    /// one, and sometimes zero.
    pub wrenches: Vec<Wrench>,
    /// The size of the grasp (mm): contact positions are at most about this far from the origin.
    pub size: f64,
}

fn log_uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    rng.random_range(lo.ln()..hi.ln()).exp()
}

fn model(rng: &mut impl Rng) -> Result<Model, CoreError> {
    let kind = ModelKind::ALL[rng.random_range(0..ModelKind::ALL.len())];
    kind.with(log_uniform(rng, 1e-3, 10.0), log_uniform(rng, 1e-3, 1e3))
}

/// The case of `seed` (the family cycles with the seed).
pub fn case(seed: u64) -> Result<HardCase, CoreError> {
    let mut rng = generate::rng(seed ^ 0x6861_7264);
    let family = Family::ALL[(seed % Family::ALL.len() as u64) as usize];
    let size = log_uniform(&mut rng, 1e-3, 1e4);
    let m = rng.random_range(1..=10usize);
    let mut contacts = Vec::with_capacity(m + 1);
    match family {
        Family::Random | Family::Duplicated => {
            for _ in 0..m {
                let (p, n) = Shape::Sphere { radius: size }.sample(&mut rng);
                let t = unit_vector(&mut rng);
                contacts.push(Contact::new(p, n, Some(t), model(&mut rng)?)?);
            }
            if family == Family::Duplicated {
                contacts.push(contacts[0].clone());
            }
        }
        Family::Coplanar => {
            for _ in 0..m {
                let r = size * rng.random_range(0.0..1.0f64).sqrt();
                let a = rng.random_range(0.0..std::f64::consts::TAU);
                let p = Vec3::new(r * a.cos(), r * a.sin(), 0.0);
                contacts.push(Contact::new(
                    p,
                    unit_vector(&mut rng),
                    None,
                    model(&mut rng)?,
                )?);
            }
        }
        Family::Coincident => {
            let p = unit_vector(&mut rng) * size;
            for _ in 0..m {
                contacts.push(Contact::new(
                    p,
                    unit_vector(&mut rng),
                    None,
                    model(&mut rng)?,
                )?);
            }
        }
        Family::Ring => {
            let m = m.max(2);
            let height = size * rng.random_range(-1.0..1.0);
            contacts = generate::ring(m, size, height, model(&mut rng)?)?;
        }
    }
    let lin = Linearization::new(rng.random_range(3..=12), rng.random_range(1..=3))?;
    let mut wrenches = Vec::with_capacity(4);
    for _ in 0..2 {
        let f = unit_vector(&mut rng) * log_uniform(&mut rng, 1e-9, 1e6);
        // Moments on the grasp's own scale, so that neither part is negligible.
        let mm = unit_vector(&mut rng) * log_uniform(&mut rng, 1e-9, 1e6) * size;
        wrenches.push(Wrench::new(f[0], f[1], f[2], mm[0], mm[1], mm[2]));
    }
    let mut axis = Wrench::zeros();
    let i = rng.random_range(0..6);
    axis[i] = if rng.random::<bool>() { 1.0 } else { -1.0 } * if i < 3 { 1.0 } else { size };
    wrenches.push(axis * log_uniform(&mut rng, 1e-9, 1e6));
    if rng.random_range(0..4) == 0 {
        wrenches.push(Wrench::zeros());
    }
    Ok(HardCase {
        family,
        contacts,
        lin,
        wrenches,
        size,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_family_appears_and_cases_are_deterministic() {
        for seed in 0..50 {
            let a = case(seed).expect("valid");
            let b = case(seed).expect("valid");
            assert_eq!(a.contacts, b.contacts);
            assert_eq!(a.wrenches, b.wrenches);
            assert_eq!(a.family, Family::ALL[(seed % 5) as usize]);
            if a.family == Family::Coincident {
                assert!(
                    a.contacts
                        .iter()
                        .all(|c| c.position() == a.contacts[0].position())
                );
            }
        }
    }
}
