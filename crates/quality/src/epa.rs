//! The distance from the origin to the boundary of a convex set `Q` known by its support
//! function, by an expanding polytope (as in the expanding polytope algorithm of collision
//! detection, here in six dimensions).
//!
//! `T`, the hull of points of `Q` (support points), grows from the inside towards the part of
//! `Q`'s boundary nearest the origin. Its facet nearest the origin, at distance `d`, bounds the
//! answer from below (`T` lies inside `Q` and holds the origin, so every ray from the origin
//! leaves `T` before `Q`, and no nearer than `d`). The support value `h(n) = max_{w in Q} n^T w`
//! in that facet's unit normal bounds it from above (the hyperplane `n^T w = h(n)` supports `Q`
//! at distance `h(n)`). Where `h(n)` exceeds `d`, the support point is beyond the facet and
//! joins `T`; where it does not, the facet lies on `Q`'s boundary and the two bounds meet. For a
//! polytope (a linearized grasp's wrench space) this ends exactly, after at most as many points as
//! the polytope has; for a curved set (the exact cones') it ends when the bounds are as close as
//! asked.
//!
//! Only the facets near the origin are ever refined: far from the nearest facet, `T` keeps its
//! first coarse facets. On a curved set a new least support value is lowered further by
//! [`ascend`], through the polar set's farthest points ([`Support::polar_support`]), so that the
//! upper bound is all but exact early and the expansion stops once the lower one is close.

use crate::hull::{Arena, Hull, HullError, V6, dot, norm};
use std::cell::RefCell;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

thread_local! {
    /// The last hull's memory on this thread, for the next.
    static ARENA: RefCell<Arena> = RefCell::new(Arena::default());
}

/// Runs `f` on a hull's memory kept between calls on this thread; `f` hands it back.
fn in_arena<R>(f: impl FnOnce(Arena) -> (Arena, R)) -> R {
    let arena = ARENA.with(|a| a.take());
    let (arena, r) = f(arena);
    ARENA.with(|a| *a.borrow_mut() = arena);
    r
}

/// What the expansion needs of `Q`: its support function.
pub trait Support {
    /// `(h(z), w)`: `h(z) = max_{w in Q} z^T w` and a point `w` of `Q` attaining it. `Q` holds
    /// the origin (the wrench space of total normal force at most 1 includes no force at all),
    /// so `h >= 0`.
    fn support(&mut self, z: &V6) -> (f64, V6);

    /// The point `y` of `Q`'s polar set `{y : h(y) <= 1}` that maximizes `z^T y` (for a grasp's
    /// wrench space: the optimal dual point of the least normal force that applies the wrench
    /// `z`, LP (24) or its exact cones' form), if this set can give one. It only steers the
    /// upper bound of a curved set: `|y| >= z^T y >= 1 / h(z)` for unit `z`, so the support
    /// value along `y` is at most `h(z)`, and [`depth`] repeats this from each new least
    /// support value. The bound itself is always a support value.
    fn polar_support(&mut self, _z: &V6) -> Option<V6> {
        None
    }
}

/// How far the origin is from `Q`'s boundary.
#[derive(Debug, Clone, PartialEq)]
pub enum Depth {
    /// The origin is interior: the distance lies in `[lower, upper]`.
    Interior {
        /// The nearest facet's distance.
        lower: f64,
        /// The least support value seen (in a facet's normal, or, on a curved set, in a direction
        /// that [`Support::polar_support`] leads to from one).
        upper: f64,
        /// The unit direction whose support value is `upper`.
        normal: V6,
        /// Points of `T` (hull vertices) and facets made.
        points: usize,
        /// Facets made.
        facets: usize,
        /// Support queries.
        queries: usize,
        /// Farthest points of the polar set asked for ([`Support::polar_support`]).
        polar_solves: usize,
        /// Where `tolerance` is at most `TIE` (a polytope, solved exactly): whether another facet
        /// of `T`, with a normal of its own, lies within `TIE` of the nearest and its plane
        /// supports `Q` as closely, so that the nearest direction is not unique (a symmetric
        /// grasp). Always `false` for a looser tolerance.
        tied: bool,
    },
    /// The origin is on the boundary (or `Q` is flat): no wrench of `Q` has a positive component
    /// along `direction` (unit).
    Boundary {
        /// The direction.
        direction: V6,
        /// Support queries.
        queries: usize,
    },
}

/// Why the expansion stopped without an answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EpaError {
    /// The hull could not grow.
    #[error("the expanding polytope: {0}")]
    Hull(#[from] HullError),
    /// More points than allowed, the bounds still apart.
    #[error(
        "the expanding polytope reached {points} points with its bounds {lower:e} and {upper:e} still apart"
    )]
    Limit {
        /// Points in `T`.
        points: usize,
        /// The lower bound reached.
        lower: f64,
        /// The upper bound reached.
        upper: f64,
    },
}

/// A facet in the queue, nearest first.
struct Near(f64, u32);
impl PartialEq for Near {
    fn eq(&self, o: &Self) -> bool {
        self.0.total_cmp(&o.0).is_eq()
    }
}
impl Eq for Near {}
impl PartialOrd for Near {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Near {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0)
    }
}

/// A facet's distance counts as zero (the origin on its plane) below this, relative to the
/// largest support value seen.
const ON_PLANE: f64 = 1e-12;

fn axis(i: usize, s: f64) -> V6 {
    std::array::from_fn(|r| if r == i { s } else { 0.0 })
}

/// The first polytope: points of `Q` whose hull holds the origin strictly inside, or the
/// direction that shows the origin on `Q`'s boundary (with the hull, if one was made, for its
/// memory).
enum Start {
    Inside(Hull),
    Boundary(V6, Option<Hull>),
}

/// Support queries counted.
struct Asker<'a> {
    q: &'a mut dyn Support,
    queries: usize,
}

impl Asker<'_> {
    fn ask(&mut self, z: &V6) -> (f64, V6) {
        self.queries += 1;
        self.q.support(z)
    }
}

/// Grows the first polytope in the memory of `arena` (taken when the hull is made): the support
/// points along the twelve axis directions and the origin, seven affinely independent ones as a
/// simplex, then facets through or beyond the origin pushed out by the support point along their
/// normal.
fn start(
    q: &mut Asker<'_>,
    max_points: usize,
    arena: &mut Option<Arena>,
) -> Result<Start, EpaError> {
    let mut pool: Vec<V6> = vec![[0.0; 6]];
    let mut scale = 0.0_f64;
    for i in 0..6 {
        for s in [1.0, -1.0] {
            let (h, w) = q.ask(&axis(i, s));
            scale = scale.max(h);
            pool.push(w);
        }
    }
    // Seven affinely independent points: greedily the farthest from the span of those chosen
    // (the origin is the first), asking for more along its normal where the pool is flat.
    let mut chosen: Vec<V6> = vec![[0.0; 6]];
    let mut basis: Vec<V6> = Vec::new();
    let residual = |basis: &[V6], p: &V6| {
        let mut r = *p;
        for _ in 0..2 {
            for b in basis {
                let c = dot(b, &r);
                for i in 0..6 {
                    r[i] -= c * b[i];
                }
            }
        }
        r
    };
    while chosen.len() < 7 {
        let best = pool
            .iter()
            .map(|p| (residual(&basis, p), *p))
            .max_by(|a, b| norm(&a.0).total_cmp(&norm(&b.0)));
        match best {
            Some((r, p)) if norm(&r) > 1e-9 * scale.max(f64::MIN_POSITIVE) => {
                let n = norm(&r);
                basis.push(r.map(|v| v / n));
                chosen.push(p);
            }
            _ => {
                // The pool is flat: along a unit direction orthogonal to its span, Q reaches
                // beyond on both sides, or the origin is on its boundary.
                let Some(o) = (0..6)
                    .map(|i| residual(&basis, &axis(i, 1.0)))
                    .find(|r| norm(r) > 1e-6)
                    .map(|r| r.map(|v| v / norm(&r)))
                else {
                    return Err(EpaError::Hull(HullError::Degenerate));
                };
                for s in [1.0, -1.0] {
                    let z = o.map(|v| s * v);
                    let (h, w) = q.ask(&z);
                    if h <= 1e-9 * scale.max(f64::MIN_POSITIVE) {
                        return Ok(Start::Boundary(z, None));
                    }
                    pool.push(w);
                }
            }
        }
    }
    let mut hull = match Hull::simplex_in(
        arena.take().unwrap_or_default(),
        std::array::from_fn(|k| chosen[k]),
    ) {
        Ok(h) => h,
        Err(back) => {
            let (back, e) = *back;
            *arena = Some(back);
            return Err(e.into());
        }
    };
    for p in &pool {
        hull.offer(*p)?;
    }
    // Until the origin is strictly inside: a facet whose plane passes through it (or beyond) is
    // pushed out by the support point along its normal, or shows that Q is no wider there.
    loop {
        let touching = hull
            .alive()
            .find(|&f| hull.facets[f as usize].d <= ON_PLANE * scale);
        let Some(f) = touching else {
            return Ok(Start::Inside(hull));
        };
        let n = hull.facets[f as usize].n;
        let (h, w) = q.ask(&n);
        scale = scale.max(h);
        if h <= hull.facets[f as usize].d + ON_PLANE * scale || !hull.sees(f, &w) {
            return Ok(Start::Boundary(n, Some(hull)));
        }
        hull.insert(w, f)?;
        if hull.points.len() > max_points {
            return Err(EpaError::Limit {
                points: hull.points.len(),
                lower: 0.0,
                upper: h,
            });
        }
    }
}

/// Whether the origin is interior to `Q` (force closure, for a grasp's wrench space): the first
/// polytope holds it strictly inside, or a facet through it shows `Q` no wider there.
pub fn contains_origin(q: &mut dyn Support, max_points: usize) -> Result<bool, EpaError> {
    in_arena(|arena| {
        let mut slot = Some(arena);
        let mut asker = Asker { q, queries: 0 };
        let result = start(&mut asker, max_points, &mut slot).map(|s| match s {
            Start::Inside(h) => {
                slot = Some(h.into_arena());
                true
            }
            Start::Boundary(_, h) => {
                if let Some(h) = h {
                    slot = Some(h.into_arena());
                }
                false
            }
        });
        (slot.unwrap_or_default(), result)
    })
}

/// The distance from the origin to the boundary of `Q`, to `tolerance` (relative: `upper <=
/// lower (1 + tolerance)`), with at most `max_points` points in the expanding polytope.
pub fn depth(q: &mut dyn Support, tolerance: f64, max_points: usize) -> Result<Depth, EpaError> {
    in_arena(|arena| {
        let mut slot = Some(arena);
        let mut asker = Asker { q, queries: 0 };
        let result = match start(&mut asker, max_points, &mut slot) {
            Err(e) => Err(e),
            Ok(Start::Boundary(direction, hull)) => {
                if let Some(h) = hull {
                    slot = Some(h.into_arena());
                }
                Ok(Depth::Boundary {
                    direction,
                    queries: asker.queries,
                })
            }
            Ok(Start::Inside(mut hull)) => {
                let r = expand(&mut hull, &mut asker, tolerance, max_points);
                slot = Some(hull.into_arena());
                r
            }
        };
        (slot.unwrap_or_default(), result)
    })
}

/// Facets within this (relative) of the nearest, whose planes support `Q` as closely, tie with
/// it: the round-off of a facet's distance is far below it.
const TIE: f64 = 1e-9;

/// Two unit normals closer than this are one direction (coplanar facets of a face that is not
/// a simplex are kept apart).
const SAME_NORMAL: f64 = 1e-7;

/// At most this many facets are examined for a tie.
const TIE_CHECKS: usize = 64;

/// Whether a facet after the nearest (at `d`, normal `n`) in `queue`, within `tie` of `d`, has a
/// normal of its own and a plane that supports `Q` within `tie` of `d`. Every direction in which
/// `Q`'s boundary is as near as `d` is the normal of such a facet of `T`: `T` lies in `Q` and
/// its every facet is at least `d` away, so where `h_Q` is `d`, `h_T` is too, and the facet
/// through that nearest point of `T` has it as its foot.
fn tied(
    hull: &Hull,
    queue: &mut BinaryHeap<Near>,
    asker: &mut Asker<'_>,
    d: f64,
    n: &V6,
    tie: f64,
) -> bool {
    let mut checked = 0;
    while let Some(&Near(d2, f)) = queue.peek() {
        if d2 > d * (1.0 + tie) || checked == TIE_CHECKS {
            return false;
        }
        queue.pop();
        let facet = &hull.facets[f as usize];
        let apart = (0..6)
            .map(|i| (facet.n[i] - n[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        if !facet.alive || apart <= SAME_NORMAL {
            continue;
        }
        checked += 1;
        let (h, _) = asker.ask(&facet.n);
        if h <= d * (1.0 + tie) {
            return true;
        }
    }
    false
}

/// Steps of [`ascend`] from each new least support value, at most.
const ASCENT_STEPS: usize = 8;

/// [`ascend`] stops once a step lowers the support value by less than this times the
/// bracket's tolerance (relative): the bound is then far closer to its limit than the bracket
/// needs.
const ASCENT_GAIN: f64 = 1e-3;

/// A smaller support value than `h(n)`, by the polar set's farthest points: `y`, the point of
/// `Q`'s polar set `P = {y : h(y) <= 1}` farthest along `n` ([`Support::polar_support`]), is at
/// least as far from the origin as `n / h(n)` (`|y| >= n^T y >= 1 / h(n)`), so the support
/// value in `y`'s direction, at most `1 / |y|`, is at most `h(n)`. From that direction again,
/// `|y|` grows to a local maximum of the distance over `P`, whose reciprocal is a local minimum
/// of the support value over unit directions. Each direction's support value is asked of `Q`
/// itself, so the bound stands on `Q`'s support function whatever the accuracy of `y`. Returns
/// the least support value found with its unit direction, and the polar support points asked
/// for.
fn ascend(asker: &mut Asker<'_>, (h, n): (f64, V6), tolerance: f64) -> ((f64, V6), usize) {
    let mut best = (h, n);
    let mut solves = 0;
    for _ in 0..ASCENT_STEPS {
        solves += 1;
        let Some(y) = asker.q.polar_support(&best.1) else {
            break;
        };
        let len = norm(&y);
        if !(len > 0.0 && len.is_finite()) {
            break;
        }
        let m = y.map(|v| v / len);
        let (hm, _) = asker.ask(&m);
        if hm.is_nan() || hm >= best.0 {
            break;
        }
        let gain = 1.0 - hm / best.0;
        best = (hm, m);
        if gain < ASCENT_GAIN * tolerance {
            break;
        }
    }
    (best, solves)
}

/// The expansion: the nearest facet, refined until its plane supports `Q`.
fn expand(
    hull: &mut Hull,
    asker: &mut Asker<'_>,
    tolerance: f64,
    max_points: usize,
) -> Result<Depth, EpaError> {
    let mut queue: BinaryHeap<Near> = hull
        .alive()
        .map(|f| Near(hull.facets[f as usize].d, f))
        .collect();
    let mut upper = (f64::INFINITY, [0.0; 6]);
    let mut stuck: Option<f64> = None;
    let mut polar_solves = 0;
    while let Some(Near(d, f)) = queue.pop() {
        if !hull.facets[f as usize].alive {
            continue;
        }
        let n = hull.facets[f as usize].n;
        let (h, w) = asker.ask(&n);
        if h < upper.0 {
            upper = (h, n);
            // On a curved set the facets' normals only approach the nearest direction; the
            // support value falls further through the polar set's farthest points (a polytope's
            // facets end on its nearest one exactly, and need no such step).
            if tolerance > TIE {
                let solves;
                (upper, solves) = ascend(asker, upper, tolerance);
                polar_solves += solves;
            }
        }
        if upper.0 <= d * (1.0 + tolerance) || !hull.sees(f, &w) {
            // The nearest facet's plane supports Q (to the tolerance, or to round-off: the
            // support point does not see it).
            // Only a polytope's nearest facet is a face of `Q` whose ties mean anything; on a
            // curved set every facet near the nearest supports it about as closely.
            let tied = tolerance <= TIE && tied(hull, &mut queue, asker, d, &n, TIE);
            return Ok(Depth::Interior {
                lower: d,
                upper: upper.0.max(d),
                normal: if upper.0 >= d { upper.1 } else { n },
                points: hull.points.len(),
                facets: hull.facets.len(),
                queries: asker.queries,
                polar_solves,
                tied,
            });
        }
        if hull.points.len() >= max_points {
            return Err(EpaError::Limit {
                points: hull.points.len(),
                lower: d,
                upper: upper.0,
            });
        }
        match hull.insert(w, f) {
            Ok(new) => {
                // A facet beyond the least support value cannot be the nearest (`T` lies in
                // `Q`, so the nearest facet is no farther than `Q`'s boundary).
                for nf in new {
                    let d = hull.facets[nf as usize].d;
                    if d <= upper.0 {
                        queue.push(Near(d, nf));
                    }
                }
            }
            // The support point cannot join the hull (round-off decides which facets it sees
            // inconsistently): the facet stays as it is, its distance a bound the answer cannot
            // pass.
            Err(e) => {
                stuck = Some(stuck.map_or(d, |s: f64| s.min(d)));
                if stuck.is_some_and(|s| upper.0 > s * (1.0 + tolerance)) {
                    return Err(EpaError::Hull(e));
                }
            }
        }
    }
    Err(EpaError::Hull(HullError::Topology))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ellipsoid `sum_i (w_i / a_i)^2 <= 1`: support `h(z) = |a z|` at `w = a^2 z / h`, its
    /// distance from the origin to the boundary the least semi-axis.
    struct Ellipsoid([f64; 6]);

    impl Support for Ellipsoid {
        fn support(&mut self, z: &V6) -> (f64, V6) {
            let a = self.0;
            let h = (0..6).map(|i| (a[i] * z[i]).powi(2)).sum::<f64>().sqrt();
            (h, std::array::from_fn(|i| a[i] * a[i] * z[i] / h))
        }

        /// The polar set `{y : |a y| <= 1}` is farthest along `z` at `y = (z / a^2) / |z / a|`.
        fn polar_support(&mut self, z: &V6) -> Option<V6> {
            let a = self.0;
            let len = (0..6).map(|i| (z[i] / a[i]).powi(2)).sum::<f64>().sqrt();
            Some(std::array::from_fn(|i| z[i] / (a[i] * a[i]) / len))
        }
    }

    const AXES: [f64; 6] = [3.0, 2.5, 1.2, 4.0, 1.7, 2.0];

    #[test]
    fn the_bracket_holds_the_least_semi_axis() {
        for tolerance in [1e-2, 1e-3, 1e-4] {
            let Depth::Interior { lower, upper, .. } =
                depth(&mut Ellipsoid(AXES), tolerance, 100_000).expect("brackets")
            else {
                panic!("the origin is interior");
            };
            assert!(lower <= 1.2 * (1.0 + 1e-12) && 1.2 <= upper * (1.0 + 1e-12));
            assert!(upper <= lower * (1.0 + tolerance), "{lower} {upper}");
        }
    }

    /// The ascent through the polar set's farthest points lowers the support value towards the
    /// least semi-axis, never past it, and the value it returns is the support value in the
    /// direction it returns.
    #[test]
    fn the_ascent_lowers_the_support_value_and_keeps_it_a_bound() {
        let mut q = Ellipsoid(AXES);
        for tilt in [0.05, 0.2, 0.6] {
            // The least axis turned by `tilt` towards the second least.
            let mut n = [0.0; 6];
            (n[2], n[4]) = (f64::cos(tilt), f64::sin(tilt));
            let (h0, _) = q.support(&n);
            let mut asker = Asker {
                q: &mut q,
                queries: 0,
            };
            let ((h, d), solves) = ascend(&mut asker, (h0, n), 1e-3);
            assert!((1..=ASCENT_STEPS).contains(&solves));
            assert!(
                h < h0 && h >= 1.2 * (1.0 - 1e-12),
                "tilt {tilt}: {h0} -> {h}"
            );
            // The power iteration on diag(1 / a^2) converges to the least axis.
            assert!(h <= 1.2 * (1.0 + 1e-3), "tilt {tilt}: {h}");
            assert!((norm(&d) - 1.0).abs() < 1e-12);
            let (hd, _) = q.support(&d);
            assert!((hd - h).abs() <= 1e-12 * h, "{hd} {h}");
        }
    }

    /// Without polar support points the ascent leaves the bound as it is.
    #[test]
    fn the_ascent_without_polar_points_keeps_the_bound() {
        struct Plain(Ellipsoid);
        impl Support for Plain {
            fn support(&mut self, z: &V6) -> (f64, V6) {
                self.0.support(z)
            }
        }
        let mut q = Plain(Ellipsoid(AXES));
        let n = [0.6, 0.0, 0.8, 0.0, 0.0, 0.0];
        let (h0, _) = q.support(&n);
        let mut asker = Asker {
            q: &mut q,
            queries: 0,
        };
        let ((h, d), _) = ascend(&mut asker, (h0, n), 1e-3);
        assert_eq!((h, d), (h0, n));
    }
}
