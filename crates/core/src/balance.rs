//! Iterative refinement of equilibrium: the forces of an approximate answer (an interior point's,
//! which stops when its residual is small against the forces, not against the wrench) corrected
//! onto `sum_i G_i f_i = -w_ext` (eq. 2-4).

use crate::{Contact, ContactForce, Model, Wrench, characteristic_length};
use nalgebra::{Matrix6, Vector6};

/// Refinement steps at most (each one least-squares correction).
const STEPS: usize = 2;

/// Forces whose residual is below this, relative to the wrench's and the contact wrenches' sizes,
/// are left as they are (round-off: a simplex or Newton answer), at the cost of one pass.
const SETTLED: f64 = 1e-13;

/// The least correction that brings the forces of an answer onto equilibrium, for one grasp
/// (built once: the scaled columns and the pseudo-inverse of their Gram matrix).
///
/// The forces move by `delta = -J^T (J J^T)^+ r` in the rows scaled as [`crate::verify`] scales
/// them (moments over the characteristic length), `J` the scaled grasp matrix restricted to the
/// components each contact's model has (a frictionless contact's normal force only, a point
/// contact's three), each component counted in units of what its cone allows per newton of
/// normal force (`mu` tangentially, `mu_s` for the spin moment), so that the correction goes
/// where the cones have room. The correction is as small as the residual ([`crate::verify`]
/// weighs the cones after it).
#[derive(Debug, Clone)]
pub struct Balance {
    contacts: Vec<Contact>,
    length: f64,
    /// Per contact: (component, its unit, its scaled column).
    columns: Vec<Vec<(usize, f64, Vector6<f64>)>>,
    gram: nalgebra::SVD<f64, nalgebra::U6, nalgebra::U6>,
}

impl Balance {
    /// The correction for the grasp of `contacts`.
    pub fn new(contacts: &[Contact]) -> Self {
        let length = characteristic_length(contacts);
        let columns: Vec<Vec<(usize, f64, Vector6<f64>)>> = contacts
            .iter()
            .map(|c| {
                let (count, room) = match *c.model() {
                    Model::Frictionless => (1, [1.0, 0.0, 0.0, 0.0]),
                    Model::Point { mu } => (3, [1.0, mu, mu, 0.0]),
                    Model::SoftLinear { mu, mu_s } | Model::SoftElliptic { mu, mu_s } => {
                        (4, [1.0, mu, mu, mu_s])
                    }
                };
                room[..count]
                    .iter()
                    .enumerate()
                    .map(|(k, &unit)| {
                        let mut e = [0.0; 4];
                        e[k] = unit;
                        (k, unit, scaled(c.wrench(&e), length))
                    })
                    .collect()
            })
            .collect();
        let mut gram = Matrix6::<f64>::zeros();
        for (_, _, col) in columns.iter().flatten() {
            gram += col * col.transpose();
        }
        Balance {
            contacts: contacts.to_vec(),
            length,
            columns,
            gram: gram.svd(true, true),
        }
    }

    /// The scaled residual `sum_i G_i f_i + w_ext`.
    fn residual(&self, w_ext: &Wrench, forces: &[ContactForce]) -> Vector6<f64> {
        let mut r = scaled((*w_ext).into(), self.length);
        for (c, f) in self.contacts.iter().zip(forces) {
            r += scaled(c.wrench(f), self.length);
        }
        r
    }

    /// `forces` for `w_ext` corrected onto equilibrium (at most two steps, each kept only if it
    /// shrinks the residual). Forces already at round-off (a residual below 1e-13 of the wrench's
    /// and the contact wrenches' sizes) are left as they are, at the cost of one pass. Returns the
    /// residual before and after, in scaled units (N).
    pub fn apply(&self, w_ext: &Wrench, forces: &mut [ContactForce]) -> (f64, f64) {
        let size = |v: &Vector6<f64>| v.fixed_rows::<3>(0).norm() + v.fixed_rows::<3>(3).norm();
        let mut r = self.residual(w_ext, forces);
        let before = r.norm();
        let sizes = size(&scaled((*w_ext).into(), self.length))
            + self
                .contacts
                .iter()
                .zip(forces.iter())
                .map(|(c, f)| size(&scaled(c.wrench(f), self.length)))
                .sum::<f64>();
        if before <= SETTLED * sizes {
            return (before, before);
        }
        // A contact that carries no force sits at its cone's apex, where any correction but a
        // push along its normal leaves the cone: it is left at zero, and the correction goes to
        // the contacts that carry the answer.
        let idle: Vec<bool> = forces.iter().map(|f| f.iter().all(|x| *x == 0.0)).collect();
        let restrict = idle.iter().any(|&i| i) && !idle.iter().all(|&i| i);
        let support;
        let gram = if restrict {
            let mut g = Matrix6::<f64>::zeros();
            for (cols, _) in self.columns.iter().zip(&idle).filter(|(_, i)| !**i) {
                for (_, _, col) in cols {
                    g += col * col.transpose();
                }
            }
            support = g.svd(true, true);
            &support
        } else {
            &self.gram
        };
        let cut = 1e-12 * gram.singular_values.max();
        let mut moved = forces.to_vec();
        for _ in 0..STEPS {
            let Ok(y) = gram.solve(&r, cut) else {
                break;
            };
            moved.copy_from_slice(forces);
            for ((f, cols), &i) in moved.iter_mut().zip(&self.columns).zip(&idle) {
                if restrict && i {
                    continue;
                }
                for (k, unit, col) in cols {
                    f[*k] -= unit * col.dot(&y);
                }
            }
            let next = self.residual(w_ext, &moved);
            if next.norm() >= r.norm() {
                break;
            }
            forces.copy_from_slice(&moved);
            r = next;
        }
        (before, r.norm())
    }
}

/// A wrench in the rows [`crate::verify`] weighs: moments over the characteristic length.
fn scaled(w: [f64; 6], length: f64) -> Vector6<f64> {
    Vector6::new(
        w[0],
        w[1],
        w[2],
        w[3] / length,
        w[4] / length,
        w[5] / length,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_perturbed_answer_is_brought_back_to_equilibrium() {
        let mu = Model::SoftLinear { mu: 0.5, mu_s: 2.0 };
        let contacts = crate::testing::opposed(mu);
        // Two opposed soft fingers: forces that balance the wrench they make, then perturbed.
        let exact = [[5.0, 0.0, 0.5, 0.0], [5.0, 0.0, 0.5, 0.0]];
        let mut f = exact;
        let at = |f: &[ContactForce]| {
            let mut t = [0.0; 6];
            for (c, f) in contacts.iter().zip(f) {
                for (t, x) in t.iter_mut().zip(c.wrench(f)) {
                    *t += x;
                }
            }
            t
        };
        let total = at(&exact);
        let w_here = Wrench::new(
            -total[0], -total[1], -total[2], -total[3], -total[4], -total[5],
        );
        f[0][1] += 1e-6;
        f[1][3] -= 3e-6;
        let (before, after) = Balance::new(&contacts).apply(&w_here, &mut f);
        assert!(before > 1e-7, "{before}");
        assert!(after < 1e-14 * 10.0, "{after}");
        for (a, b) in f.iter().flatten().zip(exact.iter().flatten()) {
            assert!((a - b).abs() < 1e-5, "{f:?}");
        }
        // A frictionless contact keeps only its normal force.
        let plain = crate::testing::opposed(Model::Frictionless);
        let mut g = [[1.0 + 1e-6, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]];
        let (_, after) = Balance::new(&plain).apply(&Wrench::zeros(), &mut g);
        assert!(after < 1e-14, "{after}");
        assert!(g.iter().all(|f| f[1..] == [0.0; 3]), "{g:?}");
    }

    #[test]
    fn a_contact_that_carries_no_force_is_left_at_zero() {
        // Two opposed soft fingers carry the answer; a third, idle, would be pushed out of its
        // cone by any correction but one along its normal.
        let model = Model::SoftLinear { mu: 0.5, mu_s: 2.0 };
        let mut contacts = crate::testing::opposed(model).to_vec();
        contacts.push(
            Contact::new(
                crate::Vec3::new(0.0, 10.0, 0.0),
                crate::Vec3::new(0.0, -1.0, 0.0),
                None,
                model,
            )
            .expect("valid"),
        );
        let exact = [[5.0, 0.0, 0.5, 0.0], [5.0, 0.0, 0.5, 0.0], [0.0; 4]];
        let mut total = [0.0; 6];
        for (c, f) in contacts.iter().zip(&exact) {
            for (t, x) in total.iter_mut().zip(c.wrench(f)) {
                *t += x;
            }
        }
        let w = Wrench::new(
            -total[0], -total[1], -total[2], -total[3], -total[4], -total[5],
        );
        let mut f = exact;
        f[0][1] += 1e-6;
        let (before, after) = Balance::new(&contacts).apply(&w, &mut f);
        assert!(before > 1e-7 && after < 1e-13, "{before} {after}");
        assert_eq!(f[2], [0.0; 4]);
    }
}
