//! Q1 of a linearized grasp: the distance from the origin to the boundary of the wrench space
//! `conv({0} u {w_ij})` (eq. 16), its nearest facet found exactly by [`crate::epa`].

use crate::epa::{Depth, Support, depth};
use crate::hull::V6;
use crate::{QualityError, Work, length_of};
use sfc_core::{Grasp, Wrench};

/// Ferrari and Canny's Q1 of a grasp, with what proves it.
#[derive(Debug, Clone, PartialEq)]
pub struct Q1 {
    /// The radius of the largest ball about the origin inside the wrench space of total normal
    /// force 1, in the norm `|(f, m / L)|` (N per N); 0 for a grasp that is not force closure.
    pub q1: f64,
    /// `L` (mm).
    pub length: f64,
    /// The unit external wrench (`|(f, m / L)| = 1`) that costs the most normal force to
    /// balance: its least `s` is `1 / q1`. Where the grasp is not force closure, a unit wrench
    /// that no forces balance.
    pub worst_wrench: Wrench,
    /// Whether the grasp is force closure (principle (ii)).
    pub force_closure: bool,
    /// The farthest vertex `u` of the polar set (22), in the wrench's dual units (1/N, 1/(N mm)):
    /// every primitive wrench has `w_ij^T u <= 1`, and `|(u_f, L u_m)| = 1 / q1`; it is the
    /// normal of the wrench space's nearest facet. `None` where the grasp is not force closure.
    pub vertex: Option<Wrench>,
    /// Whether another direction is as near ([`crate::Depth::Interior`]'s `tied`): the worst
    /// wrench is not unique, and Q1 has no derivative, only one-sided ones.
    pub tied: bool,
    /// What the search cost.
    pub work: Work,
}

/// The support function of a linearized wrench space in the scaled rows: the origin and the
/// primitive wrenches `D w_ij`, structure of arrays.
pub(crate) struct Columns {
    rows: [Vec<f64>; 6],
}

impl Columns {
    pub(crate) fn new(grasp: &Grasp, length: f64) -> Columns {
        let d = scale(length);
        Columns {
            rows: std::array::from_fn(|r| grasp.columns().iter().map(|w| w[r] * d[r]).collect()),
        }
    }
}

impl Support for Columns {
    fn support(&mut self, z: &V6) -> (f64, V6) {
        let [r0, r1, r2, r3, r4, r5] = &self.rows;
        let (mut best, mut at) = (0.0, usize::MAX);
        for j in 0..r0.len() {
            let v = r0[j] * z[0]
                + r1[j] * z[1]
                + r2[j] * z[2]
                + r3[j] * z[3]
                + r4[j] * z[4]
                + r5[j] * z[5];
            if v > best {
                (best, at) = (v, j);
            }
        }
        let point = if at == usize::MAX {
            [0.0; 6]
        } else {
            std::array::from_fn(|r| self.rows[r][at])
        };
        (best, point)
    }
}

/// `D`: 1 on force rows, `1 / L` on moment rows.
pub(crate) fn scale(length: f64) -> V6 {
    std::array::from_fn(|i| if i < 3 { 1.0 } else { 1.0 / length })
}

/// A unit direction of the scaled wrench space as an external wrench in N and N mm: `D^-1 z`.
pub(crate) fn wrench_of(z: &V6, length: f64) -> Wrench {
    Wrench::from_fn(|i, _| if i < 3 { z[i] } else { z[i] * length })
}

/// A point of the scaled dual space in the wrench's dual units: `D y` (`w^T u = (D w)^T y`).
pub(crate) fn dual_of(y: &V6, length: f64) -> Wrench {
    Wrench::from_fn(|i, _| if i < 3 { y[i] } else { y[i] / length })
}

/// The points of the expanding polytope at most (a polytope of `n` points has at most as many
/// hull vertices; the bound only stops a runaway).
const MAX_POINTS: usize = 1 << 20;

/// The expansion stops when its bounds agree to this (relative): the nearest facet's plane
/// supports the wrench space to round-off.
const EXACT: f64 = 1e-12;

/// Q1 of `grasp` (its linearization's cones), moments over `length` (default: the grasp's
/// characteristic length).
pub fn linearized(grasp: &Grasp, length: Option<f64>) -> Result<Q1, QualityError> {
    let length = length_of(grasp.contacts(), length)?;
    let mut support = Columns::new(grasp, length);
    Ok(match depth(&mut support, EXACT, MAX_POINTS)? {
        Depth::Interior {
            lower,
            normal,
            points,
            facets,
            queries,
            tied,
            ..
        } => Q1 {
            q1: lower,
            length,
            worst_wrench: -wrench_of(&normal, length),
            force_closure: true,
            vertex: Some(dual_of(&normal.map(|v| v / lower), length)),
            tied,
            work: Work {
                points,
                facets,
                queries,
                solves: 0,
            },
        },
        Depth::Boundary { direction, queries } => Q1 {
            q1: 0.0,
            length,
            worst_wrench: -wrench_of(&direction, length),
            force_closure: false,
            vertex: None,
            tied: false,
            work: Work {
                queries,
                ..Work::default()
            },
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::dot;

    #[test]
    fn the_support_function_is_the_largest_column_or_the_origin() {
        let g = crate::testing::flask(10, 1);
        let mut c = Columns::new(&g, 100.0);
        let z = [0.3, -0.2, 0.9, 0.1, 0.0, -0.4];
        let (h, w) = c.support(&z);
        let d = scale(100.0);
        let best = g
            .columns()
            .iter()
            .map(|col| (0..6).map(|i| col[i] * d[i] * z[i]).sum::<f64>())
            .fold(0.0, f64::max);
        assert_eq!(h, best);
        assert!((dot(&z, &w) - h).abs() < 1e-15);
    }
}
