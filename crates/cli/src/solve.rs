//! `sfc solve`: the least-`s` forces for every wrench of a file, by a method chosen by name.
//!
//! [`Solver`] is the one path from a wrench to an answer: the command line prints its [`Point`]s as
//! JSON, the Python package copies them into numpy arrays, so both give the same answers and the
//! same errors.

use crate::input::{Failure, grasp, input, linearization};
use sfc_core::{Contact, DistributeError, Distribution, Distributor, Wrench};
use sfc_polar::{Polar, Step4};
use std::time::Instant;

/// The method of force distribution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// The paper's polar LP (steps 1-5).
    Polar,
    /// The direct 1-norm LP on a general LP solver.
    L1lp,
    /// The exact second-order-cone program.
    Socp,
}

/// The methods' names, as `--method` takes them.
pub const METHODS: &[&str] = &["polar", "l1lp", "socp"];

impl Method {
    /// The method called `name` (one of [`METHODS`]).
    pub fn from_name(name: &str) -> Result<Method, Failure> {
        match name {
            "polar" => Ok(Method::Polar),
            "l1lp" => Ok(Method::L1lp),
            "socp" => Ok(Method::Socp),
            other => Err(input(format!(
                "--method: `{other}` is not a method; one of {}",
                METHODS.join(", ")
            ))),
        }
    }
}

/// Everything that picks the method object, as `sfc solve`'s flags give it.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct SolveSpec {
    /// The method.
    pub method: Method,
    /// The method's backend (`None`: its default).
    pub backend: Option<String>,
    /// Points per latitude ring.
    pub j: usize,
    /// Rings.
    pub k: usize,
    /// The polar method's Step 4: corrected or as the paper writes eq. (20).
    pub paper_step4: bool,
    /// Whether a method with a warm start (polar, the native SOCP) may use it.
    pub warm: bool,
    /// Also solve on the circumscribed cones for `s_lower` and the certified gap (polar only).
    pub bracket: bool,
}

impl SolveSpec {
    /// The flags that can be refused before any file is read.
    pub fn check(&self) -> Result<(), Failure> {
        if self.bracket && self.method != Method::Polar {
            return Err(input(
                "--bracket: the certified gap comes from the polar method (use --method polar)",
            ));
        }
        Ok(())
    }
}

/// The bracket of one point: `s_lower` from the circumscribed cones (`None` where they cannot
/// balance the wrench either) and the certified gap `s / s_lower - 1` (`None` where the wrench
/// is certified infeasible).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    /// A lower bound on the exact least `s`.
    pub s_lower: Option<f64>,
    /// A bound on the relative excess over the exact optimum; infinite where the inscribed cones
    /// cannot balance what the circumscribed ones can.
    pub gap: Option<f64>,
}

/// One wrench's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// The forces and `s`, or `None` where the wrench cannot be balanced.
    pub answer: Option<Distribution>,
    /// Where the wrench cannot be balanced: the point `u` of the polar set that proves it, if the
    /// method found one (README.md, "What infeasible promises").
    pub certificate: Option<Wrench>,
    /// The method's own time for this wrench (ns), the bracket's second solve excluded.
    pub time_ns: f64,
    /// With [`SolveSpec::bracket`].
    pub bracket: Option<Bracket>,
}

/// A method built once for a grasp, asked for one wrench after another.
pub struct Solver {
    method: Box<dyn Distributor + Send>,
    /// The circumscribed cones' polar method, for `s_lower`.
    outer: Option<Polar>,
}

impl Solver {
    /// The method `spec` names for `contacts`; every refusal names the flag or field.
    pub fn new(contacts: &[Contact], spec: &SolveSpec) -> Result<Solver, Failure> {
        spec.check()?;
        let lin = linearization(spec.j, spec.k)?;
        let g = grasp(contacts, lin)?;
        let method: Box<dyn Distributor + Send> = match spec.method {
            Method::Polar => {
                if let Some(b) = &spec.backend {
                    return Err(input(format!(
                        "--backend: the polar method has no backends (got `{b}`)"
                    )));
                }
                let step4 = if spec.paper_step4 {
                    Step4::Paper
                } else {
                    Step4::Corrected
                };
                Box::new(Polar::new(g).step4(step4).warm_start(spec.warm))
            }
            Method::L1lp => {
                let name = spec.backend.as_deref().unwrap_or("microlp");
                match sfc_l1lp::backend(name, g) {
                    Some(Ok(m)) => m,
                    Some(Err(e)) => return Err(Failure::Internal(format!("l1lp-{name}: {e}"))),
                    None => {
                        let known = if name == "highs" {
                            " (HiGHS is behind the cargo feature `highs`: rebuild with --features highs)"
                        } else {
                            ""
                        };
                        return Err(input(format!(
                            "--backend: `{name}` is not compiled in; available: {}{known}",
                            sfc_l1lp::BACKENDS.join(", ")
                        )));
                    }
                }
            }
            Method::Socp => {
                let name = spec.backend.as_deref().unwrap_or(sfc_socp::BACKENDS[0]);
                match sfc_socp::backend(name, contacts.to_vec(), spec.warm) {
                    Some(Ok(m)) => m,
                    Some(Err(e)) => return Err(Failure::Internal(format!("socp-{name}: {e}"))),
                    None => {
                        return Err(input(format!(
                            "--backend: `{name}` is not a backend of the socp method; available: {}",
                            sfc_socp::BACKENDS.join(", ")
                        )));
                    }
                }
            }
        };
        let outer = if spec.bracket {
            Some(Polar::new(grasp(contacts, lin.circumscribed())?))
        } else {
            None
        };
        Ok(Solver { method, outer })
    }

    /// The method's name as reports print it (`polar`, `l1lp-microlp`, `socp-native`, ...).
    pub fn name(&self) -> &str {
        self.method.name()
    }

    /// The answer for wrench `i`, `w`: forces, or "cannot be balanced" with its certificate. A
    /// method's failure (no convergence, a non-finite number) is an internal failure naming the
    /// wrench.
    pub fn point(&mut self, i: usize, w: &Wrench) -> Result<Point, Failure> {
        let start = Instant::now();
        let result = self.method.distribute(w);
        let time_ns = start.elapsed().as_nanos() as f64;
        let answer = match result {
            Ok(d) if d.s.is_finite() && d.forces.iter().flatten().all(|x| x.is_finite()) => Some(d),
            Ok(_) => {
                return Err(Failure::Internal(format!(
                    "wrenches[{i}]: {} returned a non-finite number",
                    self.method.name()
                )));
            }
            Err(DistributeError::Infeasible) => None,
            Err(e) => return Err(Failure::Internal(format!("wrenches[{i}]: {e}"))),
        };
        let certificate = match answer {
            None => self.method.certificate(),
            Some(_) => None,
        };
        let upper = answer.as_ref().map(|d| d.s);
        let bracket = match self.outer.as_mut() {
            None => None,
            Some(outer) => {
                let s_lower = match outer.distribute(w) {
                    Ok(d) => Some(d.s),
                    Err(DistributeError::Infeasible) => None,
                    Err(e) => {
                        return Err(Failure::Internal(format!("wrenches[{i}]: outer: {e}")));
                    }
                };
                // s_lower <= s always (round-off could put them a hair apart the wrong way).
                let s_lower = match (s_lower, upper) {
                    (Some(lo), Some(s)) => Some(lo.min(s)),
                    (lo, _) => lo,
                };
                let gap = match (upper, s_lower) {
                    (Some(s), Some(lo)) => Some(sfc_polar::gap(s, lo)),
                    // Infinite (the inscribed cones cannot balance what the outer ones can), or
                    // certified infeasible: no number.
                    _ => None,
                };
                Some(Bracket { s_lower, gap })
            }
        };
        Ok(Point {
            answer,
            certificate,
            time_ns,
            bracket,
        })
    }
}

/// `sfc solve`'s document for the scenario file `file`: every point, or with `summary` the counts,
/// the sum of `s` and the solver's time.
pub(crate) fn solve(
    file: &str,
    stdin: &mut dyn std::io::Read,
    spec: &SolveSpec,
    summary: bool,
) -> Result<serde_json::Value, Failure> {
    use serde_json::json;
    spec.check()?;
    let s = crate::input::load(file, stdin)?;
    let mut solver = Solver::new(&s.contacts, spec)?;
    let mut gap_max: Option<f64> = None;
    let mut points = Vec::with_capacity(if summary { 0 } else { s.wrenches.len() });
    let mut times_ns = Vec::with_capacity(s.wrenches.len());
    let (mut optimal, mut infeasible, mut s_sum) = (0usize, 0usize, 0.0);
    for (i, w) in s.wrenches.iter().enumerate() {
        let p = solver.point(i, w)?;
        times_ns.push(p.time_ns);
        match &p.answer {
            Some(d) => {
                optimal += 1;
                s_sum += d.s;
            }
            None => infeasible += 1,
        }
        if let Some(g) = p.bracket.and_then(|b| b.gap) {
            gap_max = Some(gap_max.map_or(g, |m: f64| m.max(g)));
        }
        // The summary keeps nothing per point.
        if summary {
            continue;
        }
        let mut point = match p.answer {
            Some(d) => json!({
                "status": "optimal",
                "s": d.s,
                "forces": d.forces,
                "pivots": d.counters.pivots,
                "iterations": d.counters.iterations,
                "step4_corrections": d.counters.step4_corrections,
            }),
            None => json!({
                "status": "infeasible",
                "s": null,
                "forces": [],
                "certificate": p.certificate.map(|u| u.iter().copied().collect::<Vec<f64>>()),
            }),
        };
        if let Some(obj) = point.as_object_mut() {
            if let Some(times) = &s.times {
                obj.insert("t".to_string(), json!(times[i]));
            }
            if let Some(b) = p.bracket {
                obj.insert("s_lower".to_string(), json!(b.s_lower));
                obj.insert("gap".to_string(), json!(b.gap.filter(|v| v.is_finite())));
            }
        }
        points.push(point);
    }
    if summary {
        let mut sorted = times_ns.clone();
        sorted.sort_by(f64::total_cmp);
        let median = if sorted.is_empty() {
            0.0
        } else {
            sorted[sorted.len() / 2]
        };
        return Ok(json!({
            "method": solver.name(),
            "j": spec.j,
            "k": spec.k,
            "points": s.wrenches.len(),
            "optimal": optimal,
            "infeasible": infeasible,
            "s_sum": s_sum,
            "time_total_ns": times_ns.iter().sum::<f64>(),
            "time_median_ns": median,
            "gap_max": gap_max.filter(|g| g.is_finite()),
        }));
    }
    Ok(json!({
        "method": solver.name(),
        "j": spec.j,
        "k": spec.k,
        "points": points,
    }))
}
