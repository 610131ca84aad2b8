//! The proof that no forces balance a wrench: the interior point's point at the limit, the
//! circumscribed cones' ray, and the bounded problem.
//!
//! Where the polar set is unbounded along directions `d` that the objective does not see
//! (`c^T d <= 0`) and every load decreases on, the barrier grows without bound along them: the
//! interior point's iterate drifts out along them, until round-off at the cones' boundary stops
//! it, or until it reaches the limit at a point `1e5` times longer than the objective needs,
//! whose loads near 1 are computed from terms so large that their round-off exceeds the slack.
//! In a box the barrier is bounded and the iterate stays as short as the box.

use super::block::Block;
use super::blocks::Blocks;
use super::cone::dot6;
use super::ipm::{self, End, Problem};
use super::{Native, V6};
use sfc_core::{DistributeError, MAX_AMPLIFICATION, Wrench};

impl Native {
    /// "Cannot be balanced" on the evidence of `y`, a point of the polar set (in the iteration's
    /// coordinates) whose objective reaches the amplification limit, if [`Native::prove`]
    /// proves it; otherwise the decision is not proven: [`DistributeError::Unproven`].
    pub(super) fn infeasible(&self, w_ext: &Wrench, y: &V6, p: &Problem) -> DistributeError {
        match self.prove(w_ext, Some(y), p) {
            Some(certificate) => DistributeError::Infeasible { certificate },
            None => DistributeError::Unproven {
                method: "socp".to_string(),
            },
        }
    }

    /// The certificate of "cannot be balanced", if one that the core accepts is found
    /// ([`sfc_core::exact_certificate`]): first `y` if given (the interior point's point at the
    /// limit), back in the original units (`u = D x` has the loads of `y`, and `-w_ext^T u =
    /// scale c^T y`) and scaled onto the exact polar set, else (given or not) the core's own
    /// evidence, the ray of the circumscribed cones; then the point of the bounded problem
    /// ([`Native::bounded_point`]) in boxes grown by what each one's optimum lacks of the limit
    /// (by `box_margin` after a box whose solve ends on neither), until the objective stops
    /// growing with the box (the polar set is bounded in the objective's direction: the wrench
    /// can be balanced).
    pub(super) fn prove(&self, w_ext: &Wrench, y: Option<&V6>, p: &Problem) -> Option<Wrench> {
        let hint = y.map(|y| self.original_units(y));
        if let Some(u) = sfc_core::exact_certificate(&self.contacts, w_ext, hint.as_slice()) {
            return Some(u);
        }
        let s = &self.settings;
        let (mut size, mut last) = (s.box_start, 0.0);
        for _ in 0..s.box_tries {
            match self.bounded_point(p, size) {
                Some(Ok(y)) => {
                    let u = self.original_units(&y);
                    return sfc_core::exact_certificate(&self.contacts, w_ext, &[u]);
                }
                // Along a ray the objective grows with the box: the next box is as much larger
                // as the limit asks, and more, so that the point found is well inside the
                // polar set rather than on its boundary.
                Some(Err(q)) if q.is_finite() && q > s.box_growth * last => {
                    size *= (s.box_margin * s.box_reach / q).max(4.0);
                    last = q;
                }
                // A box whose solve ends on neither (its iterate rounding onto the boundary of
                // a box too small for the polar set's far part) is followed by a larger one.
                None => size *= s.box_margin,
                _ => break,
            }
        }
        None
    }

    /// The blocks of the bounded problem: the polar set cut by the box `|x_i| <= size *
    /// MAX_AMPLIFICATION` (`x` the point in the scaled rows' `u`-space; a point whose objective
    /// reaches the limit has length at least `MAX_AMPLIFICATION` there), as twelve half-lines
    /// after the grasp's blocks, the cones' friction and spin rows scaled by `1 + widen`.
    fn bounded_blocks(&self, size: f64) -> Blocks {
        let mut blocks = self.blocks.clone();
        let widen = self.settings.widen;
        each_block!(blocks, b => {
            let mut rows = *b.rows();
            for row in rows.iter_mut().skip(1) {
                *row = row.map(|v| v * (1.0 + widen));
            }
            b.set_rows(rows);
        });
        let bound = size * MAX_AMPLIFICATION;
        for i in 0..6 {
            let unit: V6 = std::array::from_fn(|k| if k == i { 1.0 } else { 0.0 });
            let row = self.metric.row(&unit);
            if dot6(&row, &row) > 0.0 {
                for sign in [1.0, -1.0] {
                    blocks.b1.push(Block::new([row.map(|v| sign * v / bound)]));
                }
            }
        }
        blocks
    }

    /// A point of the bounded problem's polar set ([`Native::bounded_blocks`], the box of
    /// `size`) whose objective reaches `box_reach` times the amplification limit (`Ok`); or, if
    /// the box holds none, how far its optimum got, as a fraction of the limit (`Err`); `None`
    /// if the solve ended without either. The widened cones' polar set lies inside the exact one
    /// with a margin of `widen h(g)` at every contact, so a contact whose load is near 1 at such
    /// a point is not near it in the exact cones unless its `g` is small, which keeps its
    /// round-off small too.
    fn bounded_point(&self, p: &Problem, size: f64) -> Option<Result<V6, f64>> {
        let mut blocks = self.bounded_blocks(size);
        let reach = Problem {
            goal: ipm::Goal {
                limit: self.settings.box_reach * p.goal.limit,
                wrench: p.goal.wrench,
            },
            ..p.clone()
        };
        let mut y = [0.0; 6];
        match ipm::iterate(&mut blocks, &mut y, &reach, None, None).0 {
            Ok(End::Infeasible(y)) => Some(Ok(y)),
            Ok(End::Optimal) => Some(Err(dot6(&p.c, &y) / p.goal.limit)),
            _ => None,
        }
    }
}
