//! `sfc solve`: the least-`s` forces for every wrench of a file, by a method chosen by name.
//!
//! [`Solver`] is the one path from a wrench to an answer: the command line prints its [`Point`]s as
//! JSON, the Python package copies them into numpy arrays, so both give the same answers and the
//! same errors.

use crate::input::{Failure, grasp, input, linearization};
use serde::Serialize;
use sfc_core::gradient::Gradient;
use sfc_core::{Contact, ContactForce, DistributeError, Distribution, Distributor, Wrench};
use sfc_polar::{Polar, Step4};
use sfc_scenarios::Scenario;
use sfc_socp::ExactProof;
use std::io::Write;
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
    /// Give each optimal point the gradient of `s` with respect to the scenario's fields
    /// ([`sfc_core::gradient`]).
    pub gradient: bool,
}

impl SolveSpec {
    /// The flags that can be refused before any file is read.
    pub fn check(&self) -> Result<(), Failure> {
        if self.bracket && self.method != Method::Polar {
            return Err(input(
                "--bracket: the certified gap comes from the polar method (use --method polar)",
            ));
        }
        if self.gradient
            && self.backend.as_deref() == Some("clarabel")
            && self.method == Method::Socp
        {
            return Err(input(
                "--gradient: the exact problem's gradient comes from the native backend (drop --backend clarabel)",
            ));
        }
        Ok(())
    }

    /// Every flag, refused before any grasp is seen: [`SolveSpec::check`], `J` and `K`, and the
    /// backend's name (`sfc batch solve`, the Python package).
    pub fn validate(&self) -> Result<(), Failure> {
        self.check()?;
        linearization(self.j, self.k)?;
        if let Some(b) = &self.backend {
            match self.method {
                Method::Polar => return Err(polar_has_no_backends(b)),
                Method::L1lp if !sfc_l1lp::BACKENDS.contains(&b.as_str()) => {
                    return Err(unknown_l1lp_backend(b, false));
                }
                Method::Socp if !sfc_socp::BACKENDS.contains(&b.as_str()) => {
                    return Err(unknown_socp_backend(b));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

/// The bracket of one point: `s_lower` from the circumscribed cones (`None` where they cannot
/// balance the wrench either) and the certified gap `s / s_lower - 1` (`None` where the wrench
/// is certified infeasible).
#[derive(Debug, Clone, PartialEq)]
pub struct Bracket {
    /// A lower bound on the exact least `s`.
    pub s_lower: Option<f64>,
    /// A bound on the relative excess over the exact optimum; infinite where the inscribed cones
    /// cannot balance what the circumscribed ones can.
    pub gap: Option<f64>,
    /// Why the circumscribed cones gave no verdict (their method unproven or failed): then
    /// neither `s_lower` nor `gap` is known.
    pub error: Option<String>,
}

/// What the method decided for one wrench: each point of `sfc solve` has one of four statuses,
/// and none stops the points after it.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// The least-`s` forces.
    Optimal(Distribution),
    /// The wrench cannot be balanced, with the point `u` of the polar set that proves it
    /// (docs/equations.md, "What infeasible promises").
    Infeasible {
        /// The certificate.
        certificate: Wrench,
    },
    /// The method can decide neither way: no forces, and no certificate that they do not exist.
    Unproven {
        /// What the method said.
        error: String,
    },
    /// The method failed numerically on this wrench (no convergence, a non-finite number).
    Failed {
        /// What the method said.
        error: String,
    },
}

impl Verdict {
    /// The word `sfc solve` prints: `optimal`, `infeasible`, `unproven` or `failed`.
    pub fn status(&self) -> &'static str {
        match self {
            Verdict::Optimal(_) => "optimal",
            Verdict::Infeasible { .. } => "infeasible",
            Verdict::Unproven { .. } => "unproven",
            Verdict::Failed { .. } => "failed",
        }
    }

    /// Whether the point is answered (optimal, or infeasible with its certificate).
    pub fn answered(&self) -> bool {
        matches!(self, Verdict::Optimal(_) | Verdict::Infeasible { .. })
    }

    /// The method's message for an unproven or failed point.
    pub fn error(&self) -> Option<&str> {
        match self {
            Verdict::Unproven { error } | Verdict::Failed { error } => Some(error),
            _ => None,
        }
    }

    /// The forces, for an optimal point.
    pub fn distribution(&self) -> Option<&Distribution> {
        match self {
            Verdict::Optimal(d) => Some(d),
            _ => None,
        }
    }

    /// A method's result as a verdict; an answer with a non-finite number fails (`method`
    /// names the method in the message).
    pub fn of(result: Result<Distribution, DistributeError>, method: &str) -> Verdict {
        match result {
            Ok(d) if d.s.is_finite() && d.forces.iter().flatten().all(|x| x.is_finite()) => {
                Verdict::Optimal(d)
            }
            Ok(_) => Verdict::Failed {
                error: format!("{method} returned a non-finite number"),
            },
            Err(DistributeError::Infeasible { certificate }) => Verdict::Infeasible { certificate },
            Err(e @ DistributeError::Unproven { .. }) => Verdict::Unproven {
                error: e.to_string(),
            },
            Err(e) => Verdict::Failed {
                error: e.to_string(),
            },
        }
    }
}

/// One wrench's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// What the method decided.
    pub verdict: Verdict,
    /// The method's own time for this wrench (ns), the bracket's second solve excluded.
    pub time_ns: f64,
    /// With [`SolveSpec::bracket`].
    pub bracket: Option<Bracket>,
    /// With [`SolveSpec::gradient`], for an optimal point: the gradient of `s`, and whether the
    /// optimum is degenerate (then it is one subgradient).
    pub gradient: Option<(Gradient, bool)>,
}

/// The points of a run that were not answered: how many of each status, and the first one
/// (its wrench's index and message), for the exit status and its line on stderr.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Unanswered {
    /// Points `unproven`.
    pub unproven: usize,
    /// Points `failed`.
    pub failed: usize,
    /// The first such point: its index and the method's message.
    pub first: Option<(usize, String)>,
}

impl Unanswered {
    /// Counts point `i` if it is not answered.
    pub fn record(&mut self, i: usize, v: &Verdict) {
        match v {
            Verdict::Unproven { .. } => self.unproven += 1,
            Verdict::Failed { .. } => self.failed += 1,
            _ => return,
        }
        if self.first.is_none() {
            self.first = v.error().map(|e| (i, e.to_string()));
        }
    }

    /// Points not answered.
    pub fn count(&self) -> usize {
        self.unproven + self.failed
    }

    /// Adds another run's counts (its first point kept only if this has none).
    pub fn merge(&mut self, other: Unanswered) {
        self.unproven += other.unproven;
        self.failed += other.failed;
        if self.first.is_none() {
            self.first = other.first;
        }
    }

    /// `N points not answered (U unproven, F failed)`.
    pub fn counts(&self) -> String {
        format!(
            "{} point{} not answered ({} unproven, {} failed)",
            self.count(),
            if self.count() == 1 { "" } else { "s" },
            self.unproven,
            self.failed
        )
    }

    /// The line on stderr, `None` if every point was answered.
    pub fn message(&self) -> Option<String> {
        let (i, error) = self.first.as_ref()?;
        Some(format!(
            "{}; the first: wrenches[{i}]: {error}",
            self.counts()
        ))
    }
}

/// A method built once for a grasp, asked for one wrench after another. `D` is the kind of method
/// object: `dyn Distributor` (the command line; every backend) or `dyn Distributor + Send`
/// ([`SendSolver`], which may move between threads: the Python package's pools).
pub struct Solver<D: ?Sized = dyn Distributor> {
    method: Box<D>,
    /// The circumscribed cones' polar method, for `s_lower`.
    outer: Option<Polar>,
    /// With [`SolveSpec::gradient`]: what the gradient needs besides the answer.
    gradient: Option<Gradients>,
}

/// What the gradient of a method's optimum needs: the contacts, and for the linearized cones
/// their grasp (whose tight columns decide degeneracy) and, for l1lp, whose backends give no
/// dual point, the polar method on the same cones (a maximizer of the same LP (24)).
struct Gradients {
    contacts: Vec<Contact>,
    grasp: Option<sfc_core::Grasp>,
    dual: Option<Polar>,
}

/// A load within this of 1, or a force within this of zero relative to `s`, makes an optimum
/// degenerate ([`sfc_core::gradient::degenerate_linearized`], `degenerate_exact`, and the polar
/// method's own verdict, [`Distribution::degenerate`]).
pub const GRADIENT_TIGHT: f64 = sfc_core::gradient::TIGHT;

impl Gradients {
    /// The gradient of the optimum `d` for `w`, and whether it is degenerate; `None` without a
    /// dual point.
    fn of(&mut self, w: &Wrench, d: &Distribution) -> Option<(Gradient, bool)> {
        let u = match self.dual.as_mut() {
            Some(polar) => polar.distribute(w).ok()?.dual?,
            None => d.dual?,
        };
        let grad = sfc_core::gradient::gradient(&self.contacts, &d.forces, &u);
        // The method's own verdict where it gives one (the polar method, from its vertex), else
        // the answer's.
        let degenerate = match (d.degenerate, &self.grasp) {
            (Some(flag), _) => flag,
            (None, Some(g)) => sfc_core::gradient::degenerate_linearized(g, w, &u, GRADIENT_TIGHT),
            (None, None) => {
                sfc_core::gradient::degenerate_exact(&self.contacts, &d.forces, &u, GRADIENT_TIGHT)
            }
        };
        Some((grad, degenerate))
    }
}

/// A [`Solver`] that may move between threads (every backend but HiGHS, whose model is a C
/// object).
pub type SendSolver = Solver<dyn Distributor + Send>;

/// The kind of method object a [`Solver`] holds. Every method is built as one that may move
/// between threads (`Box<dyn Distributor + Send>`, which converts into either kind); HiGHS's
/// l1lp model, a C object that may not, only where the kind can hold it.
pub trait MethodObject: Distributor {
    /// Whether the method object may move between threads.
    const MOVABLE: bool;
    /// HiGHS's l1lp method, where this kind can hold it and it is compiled in.
    fn highs(_g: sfc_core::Grasp) -> Option<Result<Box<Self>, DistributeError>> {
        None
    }
}

impl MethodObject for dyn Distributor {
    const MOVABLE: bool = false;
    fn highs(g: sfc_core::Grasp) -> Option<Result<Box<Self>, DistributeError>> {
        sfc_l1lp::backend("highs", g.clone())
            .map(|r| r.map(|b| Box::new(ExactProof::new(b, g)) as Box<Self>))
    }
}

impl MethodObject for dyn Distributor + Send {
    const MOVABLE: bool = true;
}

/// The l1lp backend `name` for `g`, with the exact problem's proof lent, as the kind `D`.
fn l1lp<D>(name: &str, g: sfc_core::Grasp) -> Option<Result<Box<D>, DistributeError>>
where
    D: MethodObject + ?Sized,
    Box<dyn Distributor + Send>: Into<Box<D>>,
{
    if name == "highs" {
        return D::highs(g);
    }
    sfc_l1lp::backend_send(name, g.clone()).map(|r| {
        r.map(|b| {
            let proved: Box<dyn Distributor + Send> = Box::new(ExactProof::new(b, g));
            proved.into()
        })
    })
}

/// `--backend` for the polar method.
fn polar_has_no_backends(b: &str) -> Failure {
    input(format!(
        "--backend: the polar method has no backends (got `{b}`)"
    ))
}

/// `--backend` naming no l1lp backend of this build, or HiGHS where the method object must be able
/// to move between threads (`movable`).
fn unknown_l1lp_backend(name: &str, movable: bool) -> Failure {
    let highs_built = sfc_l1lp::BACKENDS.contains(&"highs");
    let (offered, why) = match (name, highs_built && movable) {
        ("highs", true) => (
            "microlp, clarabel".to_string(),
            " (HiGHS's model cannot move between threads, so it is not offered here)",
        ),
        ("highs", false) => (
            sfc_l1lp::BACKENDS.join(", "),
            " (HiGHS is behind the cargo feature `highs`: rebuild with --features highs)",
        ),
        _ => (sfc_l1lp::BACKENDS.join(", "), ""),
    };
    input(format!(
        "--backend: `{name}` is not compiled in; available: {offered}{why}"
    ))
}

/// `--backend` naming no socp backend.
fn unknown_socp_backend(name: &str) -> Failure {
    input(format!(
        "--backend: `{name}` is not a backend of the socp method; available: {}",
        sfc_socp::BACKENDS.join(", ")
    ))
}

impl<D> Solver<D>
where
    D: MethodObject + ?Sized,
    Box<dyn Distributor + Send>: Into<Box<D>>,
{
    /// The method `spec` names for `contacts`; every refusal names the flag or field.
    pub fn new(contacts: &[Contact], spec: &SolveSpec) -> Result<Self, Failure> {
        spec.check()?;
        let lin = linearization(spec.j, spec.k)?;
        let g = grasp(contacts, lin)?;
        let method: Box<D> = match spec.method {
            Method::Polar => {
                if let Some(b) = &spec.backend {
                    return Err(polar_has_no_backends(b));
                }
                let step4 = if spec.paper_step4 {
                    Step4::Paper
                } else {
                    Step4::Corrected
                };
                let polar = Polar::new(g.clone()).step4(step4).warm_start(spec.warm);
                let proved: Box<dyn Distributor + Send> = Box::new(ExactProof::new(polar, g));
                proved.into()
            }
            Method::L1lp => {
                let name = spec.backend.as_deref().unwrap_or("microlp");
                match l1lp::<D>(name, g) {
                    Some(Ok(m)) => m,
                    Some(Err(e)) => return Err(Failure::Internal(format!("l1lp-{name}: {e}"))),
                    None => return Err(unknown_l1lp_backend(name, D::MOVABLE)),
                }
            }
            Method::Socp => {
                let name = spec.backend.as_deref().unwrap_or(sfc_socp::BACKENDS[0]);
                match sfc_socp::backend(name, contacts.to_vec(), spec.warm) {
                    Some(Ok(m)) => m.into(),
                    Some(Err(e)) => return Err(Failure::Internal(format!("socp-{name}: {e}"))),
                    None => return Err(unknown_socp_backend(name)),
                }
            }
        };
        let outer = if spec.bracket {
            Some(Polar::new(grasp(contacts, lin.circumscribed())?))
        } else {
            None
        };
        let gradient = spec.gradient.then(|| {
            let linearized = spec.method != Method::Socp;
            let g = grasp(contacts, lin).ok().filter(|_| linearized);
            Gradients {
                contacts: contacts.to_vec(),
                dual: g
                    .as_ref()
                    .filter(|_| spec.method == Method::L1lp)
                    .map(|g| Polar::new(g.clone())),
                grasp: g,
            }
        });
        Ok(Solver {
            method,
            outer,
            gradient,
        })
    }

    /// The method's name as reports print it (`polar`, `l1lp-microlp`, `socp-native`, ...).
    pub fn name(&self) -> &str {
        self.method.name()
    }

    /// The answer for the wrench `w`: forces, "cannot be balanced" with its certificate, or
    /// why neither (unproven, failed). Never an error: a point the method cannot answer does
    /// not stop the ones after it.
    pub fn point(&mut self, w: &Wrench) -> Point {
        let start = Instant::now();
        let result = self.method.distribute(w);
        let time_ns = start.elapsed().as_nanos() as f64;
        let verdict = Verdict::of(result, self.method.name());
        let upper = verdict.distribution().map(|d| d.s);
        let bracket = self.outer.as_mut().map(|outer| {
            let (s_lower, error) = match outer.distribute(w) {
                Ok(d) => (Some(d.s), None),
                Err(DistributeError::Infeasible { .. }) => (None, None),
                Err(e) => (None, Some(format!("circumscribed cones: {e}"))),
            };
            // s_lower <= s always (round-off could put them a hair apart the wrong way).
            let s_lower = match (s_lower, upper) {
                (Some(lo), Some(s)) => Some(lo.min(s)),
                (lo, _) => lo,
            };
            let gap = match (upper, s_lower) {
                (Some(s), Some(lo)) => Some(sfc_polar::gap(s, lo)),
                // Infinite (the inscribed cones cannot balance what the outer ones can),
                // certified infeasible, or not known: no number.
                _ => None,
            };
            Bracket {
                s_lower,
                gap,
                error,
            }
        });
        let gradient = match (self.gradient.as_mut(), verdict.distribution()) {
            (Some(g), Some(d)) => g.of(w, d),
            _ => None,
        };
        Point {
            verdict,
            time_ns,
            bracket,
            gradient,
        }
    }
}

/// What `sfc solve` writes: the whole document (`json`, the default), one object per point
/// (`jsonl`), a table (`csv`), or only the counts and timing (`--summary`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// `{"j", "k", "method", "points": [...]}`.
    Json,
    /// One JSON object per line: a point's fields plus `"i"` (and `"t"` where the file has times).
    Jsonl,
    /// A header row, then one row per point.
    Csv,
    /// The counts, the sum of `s` and the solver's time; nothing per point is kept.
    Summary,
}

/// A point as JSON: the fields `sfc solve` has always printed (in the alphabetical order of its
/// first versions), plus `i` in JSON Lines.
#[derive(Serialize)]
struct OptimalRecord<'a> {
    forces: &'a [ContactForce],
    #[serde(skip_serializing_if = "Option::is_none")]
    gap: Option<Option<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    grad: Option<GradRecord>,
    /// `"subgradient"` where the optimum is degenerate.
    #[serde(skip_serializing_if = "Option::is_none")]
    gradient: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    i: Option<usize>,
    iterations: u64,
    pivots: u64,
    s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    s_lower: Option<Option<f64>>,
    status: &'static str,
    step4_corrections: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    t: Option<f64>,
}

/// `"grad"`: the derivative of `s` with respect to each field of the scenario file.
#[derive(Serialize)]
struct GradRecord {
    mu: Vec<Option<f64>>,
    mu_s: Vec<Option<f64>>,
    normal: Vec<[f64; 3]>,
    position: Vec<[f64; 3]>,
    wrench: [f64; 6],
}

impl GradRecord {
    fn of(g: &Gradient) -> Self {
        GradRecord {
            mu: g.contacts.iter().map(|c| c.mu).collect(),
            mu_s: g.contacts.iter().map(|c| c.mu_s).collect(),
            normal: g.contacts.iter().map(|c| c.normal).collect(),
            position: g.contacts.iter().map(|c| c.position).collect(),
            wrench: g.wrench,
        }
    }
}

#[derive(Serialize)]
struct InfeasibleRecord {
    /// The point `u` of the polar set that proves it (docs/equations.md, "What infeasible
    /// promises").
    certificate: [f64; 6],
    forces: [ContactForce; 0],
    #[serde(skip_serializing_if = "Option::is_none")]
    gap: Option<Option<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    i: Option<usize>,
    s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    s_lower: Option<Option<f64>>,
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    t: Option<f64>,
}

/// A point the method could not answer: `unproven` or `failed`, with the method's message.
#[derive(Serialize)]
struct UnansweredRecord<'a> {
    error: &'a str,
    forces: [ContactForce; 0],
    #[serde(skip_serializing_if = "Option::is_none")]
    gap: Option<Option<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    i: Option<usize>,
    s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    s_lower: Option<Option<f64>>,
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    t: Option<f64>,
}

/// `sfc solve --summary`.
#[derive(Serialize)]
struct SummaryRecord<'a> {
    failed: usize,
    gap_max: Option<f64>,
    infeasible: usize,
    j: usize,
    k: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    line: Option<usize>,
    method: &'a str,
    optimal: usize,
    points: usize,
    s_sum: f64,
    time_median_ns: f64,
    time_total_ns: f64,
    unproven: usize,
}

fn written(e: std::io::Error) -> Failure {
    Failure::Internal(format!("stdout: {e}"))
}

fn json_to<W: Write>(out: &mut W, value: &impl Serialize) -> Result<(), Failure> {
    serde_json::to_writer(&mut *out, value).map_err(|e| Failure::Internal(format!("stdout: {e}")))
}

/// The bytes of output formatted before they are written.
const BLOCK: usize = 1 << 16;

/// Writes one point in JSON (the document's element, or a JSON Lines object with `i`).
fn point_json(
    out: &mut Vec<u8>,
    p: &Point,
    i: Option<usize>,
    t: Option<f64>,
) -> Result<(), Failure> {
    let gap = p.bracket.as_ref().map(|b| b.gap.filter(|v| v.is_finite()));
    let s_lower = p.bracket.as_ref().map(|b| b.s_lower);
    let status = p.verdict.status();
    match &p.verdict {
        Verdict::Optimal(d) => json_to(
            out,
            &OptimalRecord {
                forces: &d.forces,
                gap,
                grad: p.gradient.as_ref().map(|(g, _)| GradRecord::of(g)),
                gradient: p
                    .gradient
                    .as_ref()
                    .and_then(|(_, degenerate)| degenerate.then_some("subgradient")),
                i,
                iterations: d.counters.iterations,
                pivots: d.counters.pivots,
                s: d.s,
                s_lower,
                status,
                step4_corrections: d.counters.step4_corrections,
                t,
            },
        ),
        Verdict::Infeasible { certificate } => json_to(
            out,
            &InfeasibleRecord {
                certificate: (*certificate).into(),
                forces: [],
                gap,
                i,
                s: None,
                s_lower,
                status,
                t,
            },
        ),
        Verdict::Unproven { error } | Verdict::Failed { error } => json_to(
            out,
            &UnansweredRecord {
                error,
                forces: [],
                gap,
                i,
                s: None,
                s_lower,
                status,
                t,
            },
        ),
    }
}

/// A CSV number: the JSON text of the number (shortest round trip), empty for none.
fn csv_number(out: &mut Vec<u8>, x: Option<f64>) -> Result<(), Failure> {
    match x {
        Some(v) if v.is_finite() => json_to(out, &v),
        _ => Ok(()),
    }
}

/// A CSV text field, quoted (RFC 4180: a quote doubled), on one line.
fn csv_text(out: &mut Vec<u8>, text: &str) -> Result<(), Failure> {
    let one_line = text.replace(['\n', '\r'], " ");
    write!(out, "\"{}\"", one_line.replace('"', "\"\"")).map_err(written)
}

fn csv_header(out: &mut Vec<u8>, contacts: usize, bracket: bool) -> Result<(), Failure> {
    let mut h = String::from("i,t,status,s,pivots,iterations,step4_corrections");
    for c in 0..contacts {
        for q in ["n", "o", "t", "s"] {
            h.push_str(&format!(",f{c}_{q}"));
        }
    }
    if bracket {
        h.push_str(",s_lower,gap");
    }
    h.push_str(",error\n");
    out.write_all(h.as_bytes()).map_err(written)
}

fn point_csv(
    out: &mut Vec<u8>,
    p: &Point,
    i: usize,
    t: Option<f64>,
    contacts: usize,
) -> Result<(), Failure> {
    write!(out, "{i},").map_err(written)?;
    csv_number(out, t)?;
    match &p.verdict {
        Verdict::Optimal(d) => {
            out.write_all(b",optimal,").map_err(written)?;
            csv_number(out, Some(d.s))?;
            let c = d.counters;
            write!(
                out,
                ",{},{},{}",
                c.pivots, c.iterations, c.step4_corrections
            )
            .map_err(written)?;
            for f in &d.forces {
                for x in f {
                    out.write_all(b",").map_err(written)?;
                    csv_number(out, Some(*x))?;
                }
            }
        }
        other => {
            write!(out, ",{},,,,", other.status()).map_err(written)?;
            for _ in 0..contacts * 4 {
                out.write_all(b",").map_err(written)?;
            }
        }
    }
    if let Some(b) = &p.bracket {
        out.write_all(b",").map_err(written)?;
        csv_number(out, b.s_lower)?;
        out.write_all(b",").map_err(written)?;
        csv_number(out, b.gap)?;
    }
    out.write_all(b",").map_err(written)?;
    if let Some(e) = p.verdict.error() {
        csv_text(out, e)?;
    }
    out.write_all(b"\n").map_err(written)
}

/// Trajectories longer than this are formatted on a second thread while they are solved.
const PARALLEL_POINTS: usize = 4096;
/// Points handed to the formatting thread at a time.
const POINTS_BLOCK: usize = 512;

/// `sfc solve` on a loaded scenario, written to `out` as it solves: nothing per point is kept
/// beyond the solver's time (for the summary's median). `line` adds `"line"` to the document or
/// summary (`sfc batch solve`). Every point is written, whatever its status; what comes back is
/// the points that were not answered (for the exit status).
pub(crate) fn solve_scenario(
    s: &Scenario,
    spec: &SolveSpec,
    output: Output,
    line: Option<usize>,
    out: &mut dyn Write,
) -> Result<Unanswered, Failure> {
    let mut solver: Solver = Solver::new(&s.contacts, spec)?;
    let m = s.contacts.len();
    let time = |i: usize| s.times.as_ref().map(|t| t[i]);
    let mut head: Vec<u8> = Vec::new();
    let point = |buf: &mut Vec<u8>, i: usize, p: &Point| -> Result<(), Failure> {
        match output {
            Output::Json => {
                if i > 0 {
                    buf.push(b',');
                }
                point_json(buf, p, None, time(i))
            }
            Output::Jsonl => {
                point_json(buf, p, Some(i), time(i))?;
                buf.push(b'\n');
                Ok(())
            }
            Output::Csv => point_csv(buf, p, i, time(i), m),
            Output::Summary => Ok(()),
        }
    };
    match output {
        Output::Json => {
            // The keys in the order of the document's first versions: j, k, (line,) method, points.
            write!(head, "{{\"j\":{},\"k\":{},", spec.j, spec.k).map_err(written)?;
            if let Some(l) = line {
                write!(head, "\"line\":{l},").map_err(written)?;
            }
            head.extend_from_slice(b"\"method\":");
            json_to(&mut head, &solver.name())?;
            head.extend_from_slice(b",\"points\":[");
        }
        Output::Csv => csv_header(&mut head, m, spec.bracket)?,
        Output::Jsonl => {}
        Output::Summary => {
            return summarize(
                &mut solver,
                &mut s.wrenches.iter().copied(),
                spec,
                line,
                out,
            );
        }
    }
    out.write_all(&head).map_err(written)?;
    let unanswered = write_points(&mut solver, &s.wrenches, &point, out)?;
    if output == Output::Json {
        out.write_all(b"]}\n").map_err(written)?;
    }
    Ok(unanswered)
}

/// Solves `wrenches` one after another and writes each point as `point` formats it, in order. A
/// long trajectory's points are formatted on a second thread while the next ones are solved
/// (formatting a point's numbers costs about what solving it does); the written bytes are the
/// same. Only a failure to write stops it.
fn write_points(
    solver: &mut Solver,
    wrenches: &[Wrench],
    point: &(impl Fn(&mut Vec<u8>, usize, &Point) -> Result<(), Failure> + Sync),
    out: &mut dyn Write,
) -> Result<Unanswered, Failure> {
    let mut unanswered = Unanswered::default();
    let mut solve = |i: usize, w: &Wrench| {
        let p = solver.point(w);
        unanswered.record(i, &p.verdict);
        p
    };
    if wrenches.len() <= PARALLEL_POINTS {
        // Points are formatted into this buffer and handed to `out` in blocks: formatting
        // straight into a `dyn Write` costs a call per number.
        let mut buf: Vec<u8> = Vec::with_capacity(2 * BLOCK);
        for (i, w) in wrenches.iter().enumerate() {
            point(&mut buf, i, &solve(i, w))?;
            if buf.len() >= BLOCK {
                out.write_all(&buf).map_err(written)?;
                buf.clear();
            }
        }
        out.write_all(&buf).map_err(written)?;
        return Ok(unanswered);
    }
    // Blocks of solved points go to the formatting thread, their bytes come back to be written
    // here (`out` stays on this thread); at most `AHEAD` blocks are in flight.
    const AHEAD: usize = 4;
    std::thread::scope(|scope| {
        let (points, to_format) = std::sync::mpsc::channel::<Vec<(usize, Point)>>();
        let (formatted, to_write) = std::sync::mpsc::channel::<Result<Vec<u8>, Failure>>();
        scope.spawn(move || {
            for block in to_format {
                let mut buf = Vec::with_capacity(2 * BLOCK);
                let bytes = block
                    .iter()
                    .try_for_each(|(i, p)| point(&mut buf, *i, p))
                    .map(|()| buf);
                if formatted.send(bytes).is_err() {
                    return;
                }
            }
        });
        let mut in_flight = 0usize;
        let mut write = |bytes: Option<Result<Vec<u8>, Failure>>| -> Result<(), Failure> {
            let bytes = bytes.ok_or_else(|| {
                Failure::Internal("stdout: the formatting thread stopped".to_string())
            })??;
            out.write_all(&bytes).map_err(written)
        };
        let mut block = Vec::with_capacity(POINTS_BLOCK);
        for (i, w) in wrenches.iter().enumerate() {
            block.push((i, solve(i, w)));
            if block.len() == POINTS_BLOCK {
                let full = std::mem::replace(&mut block, Vec::with_capacity(POINTS_BLOCK));
                if points.send(full).is_err() {
                    break;
                }
                in_flight += 1;
                while let Ok(bytes) = to_write.try_recv() {
                    in_flight -= 1;
                    write(Some(bytes))?;
                }
                if in_flight > AHEAD {
                    in_flight -= 1;
                    write(to_write.recv().ok())?;
                }
            }
        }
        if !block.is_empty() && points.send(block).is_ok() {
            in_flight += 1;
        }
        drop(points);
        for _ in 0..in_flight {
            write(to_write.recv().ok())?;
        }
        Ok(())
    })?;
    Ok(unanswered)
}

/// `sfc solve --summary` on the wrenches as they come (read while they are solved: see
/// [`solve_streamed`]): the counts of each status, `s`'s sum and the solver's times, nothing per
/// point kept but its time (for the median).
fn summarize(
    solver: &mut Solver,
    wrenches: &mut dyn Iterator<Item = Wrench>,
    spec: &SolveSpec,
    line: Option<usize>,
    out: &mut dyn Write,
) -> Result<Unanswered, Failure> {
    let mut gap_max: Option<f64> = None;
    let mut times_ns = Vec::with_capacity(wrenches.size_hint().0);
    let (mut optimal, mut infeasible, mut s_sum) = (0usize, 0usize, 0.0);
    let mut unanswered = Unanswered::default();
    for (i, w) in wrenches.enumerate() {
        let p = solver.point(&w);
        times_ns.push(p.time_ns);
        match &p.verdict {
            Verdict::Optimal(d) => {
                optimal += 1;
                s_sum += d.s;
            }
            Verdict::Infeasible { .. } => infeasible += 1,
            other => unanswered.record(i, other),
        }
        if let Some(g) = p.bracket.and_then(|b| b.gap) {
            gap_max = Some(gap_max.map_or(g, |m: f64| m.max(g)));
        }
    }
    let time_total_ns = times_ns.iter().sum::<f64>();
    let median = if times_ns.is_empty() {
        0.0
    } else {
        let mid = times_ns.len() / 2;
        *times_ns.select_nth_unstable_by(mid, f64::total_cmp).1
    };
    let mut buf = Vec::new();
    json_to(
        &mut buf,
        &SummaryRecord {
            failed: unanswered.failed,
            gap_max: gap_max.filter(|g| g.is_finite()),
            infeasible,
            j: spec.j,
            k: spec.k,
            line,
            method: solver.name(),
            optimal,
            points: times_ns.len(),
            s_sum,
            time_median_ns: median,
            time_total_ns,
            unproven: unanswered.unproven,
        },
    )?;
    buf.push(b'\n');
    out.write_all(&buf).map_err(written)?;
    Ok(unanswered)
}

/// `sfc solve --summary` on the scenario file `file` (standard input for `-`): the wrenches are
/// read on a second thread while they are solved ([`Scenario::stream`]), which is safe because
/// the summary is written only at the end, once the whole file has been accepted. The other
/// formats write as they solve, so they read the whole file first: a bad wrench is then refused
/// before anything is written.
pub(crate) fn solve_streamed(
    file: &str,
    stdin: &mut dyn std::io::Read,
    spec: &SolveSpec,
    out: &mut dyn Write,
) -> Result<Unanswered, Failure> {
    let mut buf = Vec::new();
    let mut summary =
        |_: &str, contacts: &[Contact], wrenches: &mut dyn Iterator<Item = Wrench>| {
            buf.clear();
            let mut solver: Solver = Solver::new(contacts, spec)?;
            summarize(&mut solver, wrenches, spec, None, &mut buf)
        };
    let answer = if file == "-" {
        let text = crate::input::read(file, stdin)?;
        Scenario::stream(std::io::Cursor::new(text.as_bytes()), &mut summary)
    } else {
        let f = std::fs::File::open(file).map_err(|e| input(format!("{file}: {e}")))?;
        Scenario::stream(f, &mut summary)
    };
    let unanswered = answer.map_err(|e| input(format!("{file}: {e}")))??;
    out.write_all(&buf).map_err(written)?;
    Ok(unanswered)
}
