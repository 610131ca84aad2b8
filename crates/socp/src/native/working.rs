//! The interior point on a working set of blocks, for grasps of many contacts: few contacts are
//! tight at an optimum, so the set stays small.

use super::active::Answer;
use super::cone::dot6;
use super::ipm::{self, End, Problem};
use super::{Native, V6};
use sfc_core::Counters;

impl Native {
    /// The interior point on a working set of blocks (for grasps of `working_min` blocks or
    /// more): the most loaded blocks at the coarse LP's optimum, grown by the most loaded
    /// blocks outside it until the working set's optimum loads none of them above 1. Its
    /// optimum is then the whole problem's (the other blocks' multipliers are zero), and is
    /// accepted on the same certificates; a working set whose polar set reaches the
    /// amplification limit inside the whole polar set certifies "cannot be balanced" (returned
    /// as `Err(y)`). `None` if it ends otherwise (the whole interior point then runs).
    pub(super) fn by_working_set(&mut self, p: &Problem) -> Option<Result<Counters, V6>> {
        let m = self.blocks.len();
        let s = self.settings;
        if m < s.working_min {
            return None;
        }
        let y0 = self.active.as_mut()?.lp_point(&p.c)?;
        let loads = self.blocks.loads(&y0);
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&a, &b| loads[b].total_cmp(&loads[a]));
        let mut keep = vec![false; m];
        for &b in order.iter().take(s.working_start) {
            keep[b] = true;
        }
        let mut iterations = 0;
        let mut size = s.working_start.min(m);
        while size < m {
            let mut sub = self.blocks.subset(&keep);
            let mut y = [0.0; 6];
            let (end, it) = ipm::iterate(&mut sub, &mut y, p, None, None);
            iterations += it;
            let (point, optimal) = match end {
                Ok(End::Optimal) => (y, true),
                Ok(End::Infeasible(u)) => (u, false),
                _ => return None,
            };
            let loads = self.blocks.loads(&point);
            let mut over: Vec<usize> = (0..m)
                .filter(|&b| !keep[b] && loads[b] > 1.0 + s.working_tol)
                .collect();
            if over.is_empty() {
                if !optimal {
                    // Scaled into the whole polar set, it must still reach the limit.
                    let worst = loads.iter().copied().fold(1.0_f64, f64::max);
                    let u = point.map(|v| v / worst);
                    return (dot6(&p.c, &u) >= p.goal.limit).then_some(Err(u));
                }
                let answer = whole(point, &sub.multipliers(), &keep)?;
                let mut counters = self.accept(&answer, p)?;
                counters.iterations = u64::from(iterations);
                return Some(Ok(counters));
            }
            over.sort_by(|&a, &b| loads[b].total_cmp(&loads[a]));
            for &b in over.iter().take(s.working_grow.max(size / 2)) {
                keep[b] = true;
                size += 1;
            }
        }
        None
    }
}

/// The working set's optimum `y` as an answer of the whole problem: the kept blocks'
/// multipliers `zs` in place, zero elsewhere.
fn whole(y: V6, zs: &[[f64; 4]], keep: &[bool]) -> Option<Answer> {
    let mut z = vec![[0.0; 4]; keep.len()];
    let mut next = zs.iter();
    for (b, zb) in z.iter_mut().enumerate() {
        if keep[b] {
            *zb = *next.next()?;
        }
    }
    Some(Answer {
        y,
        z,
        steps: 0,
        pivots: 0,
        lp: true,
    })
}
