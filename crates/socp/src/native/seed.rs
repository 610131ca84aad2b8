//! The start of the active-set path: LP (24) on an inner polyhedral approximation of the exact
//! polar set (each block's tail circle or sphere replaced by a polygon or polyhedron around
//! it), solved by the polar method's LP; its optimum names the tight blocks and gives a point
//! near the exact optimum.

use super::V6;
use super::active::{Face, Guess, State};
use super::cone::dot6;
use sfc_polar::lp::{Outcome, PolarLp, Settings as LpSettings};

/// The LP of one inner approximation, and where its columns come from.
#[derive(Debug, Clone)]
pub(super) struct Seed {
    pub(super) lp: PolarLp,
    /// For each LP column, its block and tail direction.
    columns: Vec<(usize, [f64; 3])>,
}

/// How finely a seed's polygons and polyhedra follow the cones' sections.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Level {
    /// 8 directions around a circle (inradius 0.92), 14 on a sphere (0.81).
    Coarse,
    /// 16 around a circle (0.98), 26 on a sphere (0.89).
    Fine,
}

/// The tail directions of a block of dimension `n` at a level.
fn directions(n: usize, level: Level) -> Vec<[f64; 3]> {
    match n {
        1 => vec![[0.0; 3]],
        2 => vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]],
        3 => {
            let j = circle(level);
            (0..j)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / j as f64;
                    [a.cos(), a.sin(), 0.0]
                })
                .collect()
        }
        _ => {
            // The octahedron's and the cube's vertices on the unit sphere, and at the fine
            // level the cube's edge midpoints.
            let mut out = Vec::with_capacity(26);
            for k in 0..3 {
                for s in [1.0, -1.0] {
                    let mut d = [0.0; 3];
                    d[k] = s;
                    out.push(d);
                }
            }
            let r = 1.0 / 3f64.sqrt();
            for i in 0..8 {
                out.push(std::array::from_fn(
                    |k| {
                        if (i >> k) & 1 == 0 { r } else { -r }
                    },
                ));
            }
            if level == Level::Fine {
                let h = std::f64::consts::FRAC_1_SQRT_2;
                for k in 0..3 {
                    for (a, b) in [(h, h), (h, -h), (-h, h), (-h, -h)] {
                        let mut d = [0.0; 3];
                        d[(k + 1) % 3] = a;
                        d[(k + 2) % 3] = b;
                        out.push(d);
                    }
                }
            }
            out
        }
    }
}

/// Directions around a circle at a level.
fn circle(level: Level) -> usize {
    match level {
        Level::Coarse => 8,
        Level::Fine => 16,
    }
}

/// `min_{|x| = 1} max_d d^T x` over the tail directions of a block of dimension `n`: the
/// directions divided by it span a polygon (polyhedron) around the unit circle (sphere), so
/// that `max_d d^T x / inradius >= |x|` for every `x`.
fn inradius(n: usize, level: Level) -> f64 {
    match (n, level) {
        (0..=2, _) => 1.0,
        (3, _) => (std::f64::consts::PI / circle(level) as f64).cos(),
        // Between an octahedron's vertex and a cube's, on their common great circle: x_1 = x_2
        // (sqrt 3 - 1), where x_1 = (x_1 + x_2) / sqrt 3.
        (_, Level::Coarse) => 1.0 / (5.0 - 2.0 * 3f64.sqrt()).sqrt(),
        // Where an octahedron's vertex, a cube's and an edge midpoint tie: x_3 = (x_1 + x_2 +
        // x_3) / sqrt 3 = (x_2 + x_3) / sqrt 2, so x_2 = (sqrt 2 - 1) x_3, x_1 = (sqrt 3 -
        // sqrt 2) x_3.
        (_, Level::Fine) => {
            let (a, b) = (3f64.sqrt() - 2f64.sqrt(), 2f64.sqrt() - 1.0);
            1.0 / (1.0 + a * a + b * b).sqrt()
        }
    }
}

impl Seed {
    /// The LP of the inner approximation at `level` for the blocks `faces`, with its start
    /// vertices if `starts`.
    pub(super) fn new(faces: &[Face], level: Level, starts: bool) -> Option<Self> {
        let mut lp_columns = Vec::new();
        let mut columns = Vec::new();
        for (b, f) in faces.iter().enumerate() {
            let widen = 1.0 / inradius(f.n, level);
            for d in directions(f.n, level) {
                let col: V6 = std::array::from_fn(|c| {
                    f.a[0][c] + (1..f.n).map(|k| widen * d[k - 1] * f.a[k][c]).sum::<f64>()
                });
                lp_columns.push(col);
                columns.push((b, d));
            }
        }
        let mut lp = PolarLp::new(&lp_columns, 1.0, LpSettings::default()).ok()?;
        if starts && lp.prepare_starts().is_err() {
            lp.reset();
        }
        Some(Seed { lp, columns })
    }

    /// What the LP says for `c` (cold: from the LP's start vertices): the guess read off its
    /// optimum, or where it is unbounded, the point of its ray whose objective is `reach`.
    pub(super) fn guess(&mut self, faces: &[Face], c: &V6, reach: f64) -> Seeded {
        self.lp.reset();
        match self.lp.solve(c) {
            Ok(Outcome::Optimal) => {}
            Ok(Outcome::Unbounded) => return self.ray_point(c, reach),
            Err(_) => return Seeded::Nothing,
        }
        let m = faces.len();
        let mut count = vec![0usize; m];
        let mut z = vec![[0.0; 4]; m];
        let mut flat = vec![0.0; m];
        for (j, mu) in self.lp.active() {
            let (b, d) = self.columns[j];
            count[b] += 1;
            z[b][0] += mu;
            for k in 1..faces[b].n {
                z[b][k] += mu * d[k - 1];
            }
            flat[b] = d[0];
        }
        let states = (0..m)
            .map(|b| {
                let n = faces[b].n;
                match count[b] {
                    0 => State::Inactive,
                    k if k >= n && n > 1 => State::Apex,
                    _ if n <= 2 => State::Flat(flat[b]),
                    _ => State::Curved,
                }
            })
            .collect();
        let guess = Guess {
            states,
            y: *self.lp.u(),
            z,
        };
        Seeded::Guess(guess, self.lp.pivots())
    }

    /// The point `u + t d` of the LP's ray (its walk's point `u` and direction `d`, in the LP's
    /// scaled coordinates, taken back to `y`) at which the objective reaches `reach`.
    fn ray_point(&self, c: &V6, reach: f64) -> Seeded {
        let Some(d) = self.lp.ray() else {
            return Seeded::Nothing;
        };
        let (u, scale) = (self.lp.u(), self.lp.scale());
        let at = |v: &V6| -> V6 { std::array::from_fn(|i| scale[i] * v[i]) };
        let (u, d) = (at(u), at(d));
        let (cu, cd) = (dot6(c, &u), dot6(c, &d));
        if cd.is_nan() || cd <= 0.0 || !cu.is_finite() {
            return Seeded::Nothing;
        }
        let t = ((reach - cu) / cd).max(0.0);
        Seeded::Ray(std::array::from_fn(|i| u[i] + t * d[i]))
    }
}

/// What a seed LP gives for an objective.
pub(super) enum Seeded {
    /// The guess of the active set read off its optimum, and its pivots.
    Guess(Guess, u64),
    /// It is unbounded: a point of its polyhedron (so of the exact polar set, which contains
    /// it) whose objective reaches the amplification limit.
    Ray(V6),
    /// Nothing to go on.
    Nothing,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_widened_directions_cover_the_sphere() {
        // max_d d^T x >= inradius |x| for every x, with equality somewhere (sampled).
        for (n, level) in [3, 4]
            .into_iter()
            .flat_map(|n| [(n, Level::Coarse), (n, Level::Fine)])
        {
            let r = inradius(n, level);
            let dirs = directions(n, level);
            let mut least = f64::INFINITY;
            let k = 400;
            for i in 0..=k {
                for j in 0..k {
                    let (th, ph) = (
                        std::f64::consts::PI * i as f64 / k as f64,
                        std::f64::consts::TAU * j as f64 / k as f64,
                    );
                    let x = if n == 3 {
                        [ph.cos(), ph.sin(), 0.0]
                    } else {
                        [th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()]
                    };
                    let best = dirs
                        .iter()
                        .map(|d| d[0] * x[0] + d[1] * x[1] + d[2] * x[2])
                        .fold(f64::NEG_INFINITY, f64::max);
                    least = least.min(best);
                }
            }
            assert!(least >= r - 1e-12, "n = {n}: {least} < {r}");
            assert!(least <= r + 5e-3, "n = {n}: {least} far above {r}");
        }
    }

    #[test]
    fn directions_are_unit_tails() {
        for n in 1..=4 {
            for d in directions(n, Level::Fine) {
                let len: f64 = d.iter().map(|v| v * v).sum::<f64>().sqrt();
                assert!((len - if n == 1 { 0.0 } else { 1.0 }).abs() < 1e-15);
            }
        }
    }
}
