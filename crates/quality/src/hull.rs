//! A convex hull in six dimensions, grown one point at a time (beneath-beyond), with simplicial
//! facets: what the expanding polytope of [`crate::epa`] is made of.
//!
//! Every facet holds six vertices, its outward unit normal `n` and offset `d` (`n^T x = d` on it,
//! `n^T x <= d` on the hull), and its six neighbours, `nbr[k]` across the ridge opposite vertex
//! `v[k]`. A point is added where it sees a facet: the facets it sees (`n^T p > d` beyond a
//! round-off tolerance) are found from that one through their neighbours, and each ridge between
//! a seen and an unseen facet becomes a new facet with the point. Coplanar facets are kept apart,
//! never merged: the surface stays a closed triangulation of points of the set, whatever their
//! degeneracy.

/// A 6-vector: a point or a direction of the scaled wrench space.
pub type V6 = [f64; 6];

pub(crate) fn dot(a: &V6, b: &V6) -> f64 {
    (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]) + (a[4] * b[4] + a[5] * b[5])
}

pub(crate) fn norm(a: &V6) -> f64 {
    dot(a, a).sqrt()
}

fn sub(a: &V6, b: &V6) -> V6 {
    std::array::from_fn(|i| a[i] - b[i])
}

/// A point sees a facet when `n^T p - d` exceeds this, relative to the hull's scale.
pub const SEE_TOL: f64 = 1e-12;

/// A plane turned about a ridge is kept if its six points are this close to it (relative to the
/// hull's scale), else it is computed from them.
const RESIDUAL: f64 = 1e-13;

/// Six points whose differences have a pivot below this, relative to their largest entry, span
/// no hyperplane: the facet is degenerate.
const DEGENERATE: f64 = 1e-13;

/// Why the hull could not grow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum HullError {
    /// A new facet's six points are affinely dependent to round-off.
    #[error("a facet's points are affinely dependent to round-off")]
    Degenerate,
    /// The facets a point sees do not form a disk (round-off decided visibility inconsistently).
    #[error("the facets a point sees do not bound a disk")]
    Topology,
}

/// One facet.
#[derive(Debug, Clone)]
pub struct Facet {
    /// Its vertices (indices into the hull's points).
    pub v: [u32; 6],
    /// `nbr[k]`: the facet across the ridge opposite `v[k]`.
    pub nbr: [u32; 6],
    /// `back[k]`: the slot of `nbr[k]` that points back here (`nbr[k].nbr[back[k]]` is this
    /// facet).
    back: [u8; 6],
    /// The outward unit normal.
    pub n: V6,
    /// The offset: `n^T x = d` on the facet.
    pub d: f64,
    /// Removed by a later point.
    pub alive: bool,
    /// What the last insertion to reach it found of it.
    mark: Mark,
    /// While a point is inserted: `made[k]`, the new facet on the ridge opposite `v[k]`.
    made: [u32; 6],
}

/// What the last insertion to reach a facet found of it.
#[derive(Debug, Clone, Copy, Default)]
struct Mark {
    /// The insertion (its epoch).
    epoch: u32,
    /// Whether the point saw it.
    seen: bool,
    /// Its neighbours seen, while it is unseen (horizon ridges that point at it).
    seen_around: u8,
    /// How far the point was beyond its plane, `n^T p - d`.
    excess: f64,
}

/// The hull.
#[derive(Debug, Clone)]
pub struct Hull {
    /// Every point inserted (vertices, and points that were inside when offered).
    pub points: Vec<V6>,
    /// Every facet made (dead ones kept, `alive` false).
    pub facets: Vec<Facet>,
    /// A point strictly inside (the first simplex's centroid): orients every normal.
    interior: V6,
    /// The largest norm of a point: the scale of the visibility tolerance.
    scale: f64,
    /// Facets alive.
    alive_count: usize,
    epoch: u32,
    /// Buffers of [`Hull::insert`], kept between insertions.
    visible: Vec<u32>,
    horizon: Vec<(u32, usize)>,
    repointed: Vec<(u32, usize, u32)>,
}

/// The slot of vertex `x` in `v`, found without branches.
fn slot_of(v: &[u32; 6], x: u32) -> Option<usize> {
    let mut at = 6;
    for (q, &y) in v.iter().enumerate().rev() {
        if y == x {
            at = q;
        }
    }
    (at < 6).then_some(at)
}

/// The unit normal and offset of the hyperplane through six points, oriented away from
/// `interior`; `None` if they are affinely dependent to round-off.
fn plane(p: &[V6; 6], interior: &V6) -> Option<(V6, f64)> {
    // Rows p_k - p_0 (k = 1..5); elimination with full pivoting leaves one free column.
    let mut a: [[f64; 6]; 5] = std::array::from_fn(|r| sub(&p[r + 1], &p[0]));
    let scale = a.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
    if !(scale > 0.0 && scale.is_finite()) {
        return None;
    }
    let mut cols: [usize; 6] = std::array::from_fn(|i| i);
    for r in 0..5 {
        // The largest entry of the remaining block.
        let (mut pr, mut pc, mut best) = (r, r, 0.0);
        for (i, row) in a.iter().enumerate().skip(r) {
            for (j, &x) in row.iter().enumerate().skip(r) {
                if x.abs() > best {
                    (pr, pc, best) = (i, j, x.abs());
                }
            }
        }
        if best <= DEGENERATE * scale {
            return None;
        }
        a.swap(r, pr);
        for row in a.iter_mut() {
            row.swap(r, pc);
        }
        cols.swap(r, pc);
        for i in r + 1..5 {
            let f = a[i][r] / a[r][r];
            for j in r..6 {
                a[i][j] -= f * a[r][j];
            }
        }
    }
    // The free column (position 5) set to 1; back substitution for the pivoted ones.
    let mut x = [0.0; 6];
    x[5] = 1.0;
    for r in (0..5).rev() {
        let s: f64 = (r + 1..6).map(|j| a[r][j] * x[j]).sum();
        x[r] = -s / a[r][r];
    }
    let mut n = [0.0; 6];
    for (k, &c) in cols.iter().enumerate() {
        n[c] = x[k];
    }
    let len = norm(&n);
    let mut n = n.map(|v| v / len);
    let mut d = p.iter().map(|q| dot(&n, q)).sum::<f64>() / 6.0;
    if dot(&n, interior) > d {
        n = n.map(|v| -v);
        d = -d;
    }
    Some((n, d))
}

/// The memory of a hull, kept between hulls (a hull of a few thousand facets touches a few
/// hundred kilobytes, and fresh pages cost more to touch than the work done in them).
#[derive(Debug, Default)]
pub struct Arena {
    points: Vec<V6>,
    facets: Vec<Facet>,
    visible: Vec<u32>,
    horizon: Vec<(u32, usize)>,
    repointed: Vec<(u32, usize, u32)>,
}

impl Hull {
    /// The simplex of seven affinely independent points.
    #[cfg(test)]
    pub fn simplex(points: [V6; 7]) -> Result<Hull, HullError> {
        Hull::simplex_in(Arena::default(), points).map_err(|b| b.1)
    }

    /// The hull's memory, for the next one.
    pub fn into_arena(self) -> Arena {
        Arena {
            points: self.points,
            facets: self.facets,
            visible: self.visible,
            horizon: self.horizon,
            repointed: self.repointed,
        }
    }

    /// [`Hull::simplex`] in the memory of an earlier hull (handed back on an error).
    pub fn simplex_in(mut arena: Arena, points: [V6; 7]) -> Result<Hull, Box<(Arena, HullError)>> {
        arena.points.clear();
        arena.facets.clear();
        let interior: V6 = std::array::from_fn(|i| points.iter().map(|p| p[i]).sum::<f64>() / 7.0);
        let mut facets = std::mem::take(&mut arena.facets);
        for omit in 0..7u32 {
            let v: Vec<u32> = (0..7u32).filter(|&i| i != omit).collect();
            let v: [u32; 6] = std::array::from_fn(|k| v[k]);
            // Across the ridge opposite v[k] (the ridge omitting `omit` and v[k]) lies the facet
            // that omits v[k].
            let nbr: [u32; 6] = v;
            // In the facet omitting g, `omit` sits one slot lower past g.
            let back: [u8; 6] = v.map(|g| (omit - u32::from(omit > g)) as u8);
            let Some((n, d)) = plane(&v.map(|i| points[i as usize]), &interior) else {
                arena.facets = facets;
                return Err(Box::new((arena, HullError::Degenerate)));
            };
            facets.push(Facet {
                v,
                nbr,
                back,
                n,
                d,
                alive: true,
                mark: Mark::default(),
                made: [u32::MAX; 6],
            });
        }
        arena.points.extend_from_slice(&points);
        Ok(Hull {
            alive_count: 7,
            scale: points.iter().map(norm).fold(0.0, f64::max),
            points: arena.points,
            facets,
            interior,
            epoch: 0,
            visible: arena.visible,
            horizon: arena.horizon,
            repointed: arena.repointed,
        })
    }

    /// Whether `p` sees facet `f`: `n^T p - d` beyond [`SEE_TOL`] of the hull's scale (its
    /// points' largest norm) and of `p`'s.
    pub fn sees(&self, f: u32, p: &V6) -> bool {
        let f = &self.facets[f as usize];
        dot(&f.n, p) - f.d > SEE_TOL * (norm(p) + self.scale)
    }

    /// Whether facet `f` was seen by the insertion of this `epoch`.
    fn is_seen(&self, f: u32, epoch: u32) -> bool {
        let s = self.facets[f as usize].mark;
        s.epoch == epoch && s.seen
    }

    /// The alive facets.
    pub fn alive(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.facets.len() as u32).filter(|&f| self.facets[f as usize].alive)
    }

    /// Adds `p`, which sees facet `start`; returns the new facets. On an error the hull is as
    /// it was.
    pub fn insert(&mut self, p: V6, start: u32) -> Result<std::ops::Range<u32>, HullError> {
        let (points, facets, scale) = (self.points.len(), self.facets.len(), self.scale);
        let mut repointed = std::mem::take(&mut self.repointed);
        repointed.clear();
        let result = self.grow(p, start, &mut repointed);
        if result.is_err() {
            for &(g, slot, was) in repointed.iter().rev() {
                self.facets[g as usize].nbr[slot] = was;
            }
            self.points.truncate(points);
            self.facets.truncate(facets);
            self.scale = scale;
        }
        self.repointed = repointed;
        result
    }

    /// [`Hull::insert`]'s work; `repointed` records every neighbour pointer of an old facet it
    /// changes (facet, slot, old value), for the rollback.
    fn grow(
        &mut self,
        p: V6,
        start: u32,
        repointed: &mut Vec<(u32, usize, u32)>,
    ) -> Result<std::ops::Range<u32>, HullError> {
        self.epoch += 1;
        let epoch = self.epoch;
        let ip = self.points.len() as u32;
        self.points.push(p);
        self.scale = self.scale.max(norm(&p));
        let mut visible = std::mem::take(&mut self.visible);
        let mut horizon = std::mem::take(&mut self.horizon);
        visible.clear();
        horizon.clear();
        visible.push(start);
        let fs = &mut self.facets[start as usize];
        fs.mark = Mark {
            epoch,
            seen: true,
            seen_around: 0,
            excess: dot(&fs.n, &p) - fs.d,
        };
        let threshold = SEE_TOL * (norm(&p) + self.scale);
        let mut i = 0;
        while i < visible.len() {
            let f = visible[i];
            i += 1;
            for k in 0..6 {
                let g = self.facets[f as usize].nbr[k];
                let fg = &mut self.facets[g as usize];
                if fg.mark.epoch != epoch {
                    let excess = dot(&fg.n, &p) - fg.d;
                    fg.mark = Mark {
                        epoch,
                        seen: excess > threshold,
                        seen_around: 0,
                        excess,
                    };
                    if fg.mark.seen {
                        visible.push(g);
                        continue;
                    }
                }
                let mark = &mut fg.mark;
                if !mark.seen {
                    mark.seen_around += 1;
                    horizon.push((f, k));
                }
            }
        }
        // A facet unseen but with every neighbour seen, while other facets are unseen too, would
        // leave a hole in the seen region (round-off, near coplanar: the unseen facets of a
        // convex hull are one disk): it is seen too, and the horizon taken again.
        let others_unseen = self.alive_count > visible.len() + 1;
        let before = visible.len();
        if others_unseen {
            for &(f, k) in &horizon {
                let g = self.facets[f as usize].nbr[k];
                let mark = &mut self.facets[g as usize].mark;
                if !mark.seen && mark.seen_around == 6 {
                    mark.seen = true;
                    visible.push(g);
                }
            }
        }
        if visible.len() > before {
            // A hole's neighbours are all seen, so it adds no horizon ridge of its own.
            horizon.retain(|&(f, k)| !self.is_seen(self.facets[f as usize].nbr[k], epoch));
        }
        // One new facet per horizon ridge: the ridge and p, p where the old facet had the
        // vertex the ridge omits, so the neighbour across from p is the unseen facet.
        let first = self.facets.len() as u32;
        let tol = RESIDUAL * self.scale;
        self.facets.reserve(horizon.len());
        for &(f, k) in &horizon {
            let old = &self.facets[f as usize];
            let g = old.nbr[k];
            let mut v = old.v;
            v[k] = ip;
            let nf = self.facets.len() as u32;
            // The plane through the ridge and p is the seen and the unseen facet's planes turned
            // about the ridge: `n = -e_g n_f + e_f n_g` (`e` how far p is beyond each; both
            // weights are nonnegative, so it points outwards). Computed from the six points where
            // that loses digits.
            let (nf_, ng) = (&old.n, &self.facets[g as usize].n);
            let (ef, eg) = (old.mark.excess, self.facets[g as usize].mark.excess);
            let mut n: V6 = std::array::from_fn(|r| -eg * nf_[r] + ef * ng[r]);
            let len = norm(&n);
            let mut plane_of = None;
            if len > 0.0 && len.is_finite() {
                n = n.map(|x| x / len);
                let d = (-eg * old.d + ef * self.facets[g as usize].d) / len;
                // p is on it by construction; two of the ridge's points show whether the old
                // planes' round-off grew in the turn.
                let off = [(k + 1) % 6, (k + 4) % 6]
                    .iter()
                    .map(|&s| (dot(&n, &self.points[v[s] as usize]) - d).abs())
                    .fold(0.0, f64::max);
                if off <= tol {
                    plane_of = Some((n, d));
                }
            }
            let (n, d) = match plane_of {
                Some(nd) => nd,
                None => plane(&v.map(|i| self.points[i as usize]), &self.interior)
                    .ok_or(HullError::Degenerate)?,
            };
            let mut nbr = [u32::MAX; 6];
            nbr[k] = g;
            let back_slot = old.back[k];
            let mut back = [u8::MAX; 6];
            back[k] = back_slot;
            self.facets.push(Facet {
                v,
                nbr,
                back,
                n,
                d,
                alive: true,
                mark: Mark::default(),
                made: [u32::MAX; 6],
            });
            self.facets[f as usize].made[k] = nf;
            // g's slot back keeps its value: the new facet puts g in slot k, as f did.
            let back = usize::from(back_slot);
            repointed.push((g, back, f));
            self.facets[g as usize].nbr[back] = nf;
        }
        // The new facets' ridges through p: the one of horizon ridge (f, k) that omits vertex
        // v[s] is shared with the horizon ridge met by turning about their common 3-face
        // `f.v - {v[k], v[s]}` through seen facets.
        let mut result = Ok(first..self.facets.len() as u32);
        'link: for &(f, k) in &horizon {
            let nf = self.facets[f as usize].made[k];
            for s in (0..6).filter(|&s| s != k) {
                if self.facets[nf as usize].nbr[s] != u32::MAX {
                    continue;
                }
                // Turn about the 3-face: from (facet, the slot of the ridge's omitted vertex,
                // the slot of the vertex being crossed), across the crossed ridge.
                let (mut at, mut keep, mut cross) = (f, k, s);
                let mut steps = 0;
                let partner: (u32, usize) = loop {
                    steps += 1;
                    if steps > 4 * self.facets.len() {
                        result = Err(HullError::Topology);
                        break 'link;
                    }
                    let next = self.facets[at as usize].nbr[cross];
                    if !self.is_seen(next, epoch) {
                        // (at, cross) is a horizon ridge holding the 3-face.
                        break (at, cross);
                    }
                    // In `next`, the vertex kept (v[keep] of `at`) is the one to cross next, and
                    // the vertex of `next` not in `at` is the new "kept" one.
                    let kept_vertex = self.facets[at as usize].v[keep];
                    let o = usize::from(self.facets[at as usize].back[cross]);
                    let Some(c) = slot_of(&self.facets[next as usize].v, kept_vertex) else {
                        result = Err(HullError::Topology);
                        break 'link;
                    };
                    (at, keep, cross) = (next, o, c);
                };
                // The partner's new facet is the partner with p in the crossed slot; the ridge it
                // shares with nf omits the vertex in the partner's kept slot (the walk keeps the
                // 3-face as the partner's vertices but those two slots).
                let (pf, pk) = partner;
                let other = self.facets[pf as usize].made[pk];
                if other == u32::MAX || other == nf {
                    result = Err(HullError::Topology);
                    break 'link;
                }
                let slot = keep;
                self.facets[nf as usize].nbr[s] = other;
                self.facets[nf as usize].back[s] = slot as u8;
                self.facets[other as usize].nbr[slot] = nf;
                self.facets[other as usize].back[slot] = s as u8;
            }
        }
        if result.is_ok() {
            for &f in &visible {
                self.facets[f as usize].alive = false;
            }
            self.alive_count = self.alive_count + horizon.len() - visible.len();
        }
        self.visible = visible;
        self.horizon = horizon;
        result
    }

    /// Adds `p` if it lies outside (seeing some alive facet, found by a scan): the new facets,
    /// or `None` if it is inside.
    pub fn offer(&mut self, p: V6) -> Result<Option<std::ops::Range<u32>>, HullError> {
        let seen = self.alive().find(|&f| self.sees(f, &p));
        match seen {
            Some(f) => self.insert(p, f).map(Some),
            None => Ok(None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn e(i: usize, s: f64) -> V6 {
        std::array::from_fn(|r| if r == i { s } else { 0.0 })
    }

    /// The cross-polytope `conv(+-e_i)`: 64 facets, each at distance `1 / sqrt 6`.
    #[test]
    fn the_cross_polytope_has_64_facets_at_one_over_root_six() {
        let mut first: Vec<V6> = (0..6).map(|i| e(i, 1.0)).collect();
        first.push([-1.0; 6].map(|v| v / 12.0));
        let mut h = Hull::simplex(std::array::from_fn(|k| first[k])).expect("a simplex");
        for i in 0..6 {
            h.offer(e(i, -1.0)).expect("grows");
        }
        // The simplex's seventh point is inside the cross-polytope: its facets are all gone.
        let facets: Vec<&Facet> = h.alive().map(|f| &h.facets[f as usize]).collect();
        assert_eq!(facets.len(), 64);
        for f in &facets {
            assert!(!f.v.contains(&6));
            assert!((f.d - 1.0 / 6f64.sqrt()).abs() < 1e-12, "{}", f.d);
            // Closed: every neighbour is alive.
            assert!(f.nbr.iter().all(|&g| h.facets[g as usize].alive));
        }
    }
}
