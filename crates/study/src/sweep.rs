//! The swept-(J, K) study: for every grid cell and method, accuracy against the exact SOCP on the
//! same wrenches, cost, and how often the paper's Step 4 needed the correction.

use crate::Progress;
use crate::config::Config;
use crate::methods::Method;
use crate::q1;
use crate::sets::Set;
use crate::stats;
use crate::timing::{Budget, measure};
use rayon::prelude::*;
use sfc_core::{
    Contact, DistributeError, Distribution, Distributor as _, Grasp, Linearization, Scheme,
    Tolerance, Wrench, verify,
};
use sfc_polar::Polar;
use sfc_scenarios::generate::ModelKind;
use sfc_socp::{ExactProof, Native};

/// Every returned answer is checked with [`verify`] at this relative tolerance: loose enough for
/// every backend's stated accuracy (clarabel's 1e-7), tight enough that a wrong answer is counted.
pub const VERIFY_TOL: f64 = 1e-6;

/// One cell of the `(J, K)` grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// The linearization.
    pub lin: Linearization,
    /// `mujoco-condim4` (`J = 4, K = 1`: MuJoCo's pyramidal cone), `graspit` (GraspIt!'s rings),
    /// or empty.
    pub label: &'static str,
}

/// The grid of one model: `J` over `config.j_values` with `K = 1` for the point and soft-linear
/// models, `J x K` for soft-elliptic plus GraspIt!'s rings.
pub fn cells(config: &Config, model: ModelKind) -> Vec<Cell> {
    let ks: &[usize] = match model {
        ModelKind::SoftElliptic => &config.k_values,
        _ => &[1],
    };
    let mut out = Vec::new();
    for &k in ks {
        for &j in &config.j_values {
            if let Ok(lin) = Linearization::new(j, k) {
                let label = if (j, k) == (4, 1) {
                    "mujoco-condim4"
                } else {
                    ""
                };
                out.push(Cell { lin, label });
            }
        }
    }
    if model == ModelKind::SoftElliptic {
        out.push(Cell {
            lin: Linearization::graspit(),
            label: "graspit",
        });
    }
    out
}

/// The exact least `s` of every wrench of a set (SOCP), `None` where the exact cones cannot
/// balance it or the SOCP failed (both counted).
#[derive(Debug, Clone)]
pub struct Exact {
    /// `s[instance][wrench]`.
    pub s: Vec<Vec<Option<f64>>>,
    /// Wrenches the exact cones cannot balance.
    pub infeasible: usize,
    /// Wrenches on which the SOCP failed (not infeasible, no answer).
    pub failures: usize,
    /// The exact cones' Q1 of every instance ([`q1::Reference::of`]).
    pub q1: Vec<q1::Reference>,
}

/// Solves every wrench of `set` with the SOCP and brackets every grasp's exact Q1, instances in
/// parallel.
pub fn exact(set: &Set) -> Exact {
    let per: Vec<(Vec<Option<f64>>, usize, usize, q1::Reference)> = set
        .instances
        .par_iter()
        .map(|inst| {
            let (mut inf, mut fail) = (0, 0);
            let mut out = vec![None; inst.wrenches.len()];
            let mut socp = Native::new(inst.contacts.clone());
            for (o, w) in out.iter_mut().zip(&inst.wrenches) {
                match socp.distribute_checked(&inst.contacts, w) {
                    Answer::Solved(d) => *o = Some(d.s),
                    Answer::Infeasible => inf += 1,
                    Answer::Unproven | Answer::Failed => fail += 1,
                }
            }
            (out, inf, fail, q1::Reference::of(&inst.contacts))
        })
        .collect();
    Exact {
        infeasible: per.iter().map(|p| p.1).sum(),
        failures: per.iter().map(|p| p.2).sum(),
        q1: per.iter().map(|p| p.3).collect(),
        s: per.into_iter().map(|p| p.0).collect(),
    }
}

/// What a set holds and what the exact cones made of it (a user's study reports it per file).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SetSummary {
    /// The set's name.
    pub scenario: String,
    /// Its model, or `mixed`.
    pub model: String,
    /// Grasps.
    pub grasps: usize,
    /// The fewest and the most contacts of a grasp.
    pub contacts: (usize, usize),
    /// Wrenches, over every grasp.
    pub wrenches: usize,
    /// Wrenches that are timed.
    pub timed: usize,
    /// Whether the set is one trajectory (a single grasp with times).
    pub trajectory: bool,
    /// Wrenches the exact cones cannot balance (certified).
    pub exact_infeasible: usize,
    /// Wrenches on which the exact solver gave no certified answer.
    pub exact_failures: usize,
    /// Grasps whose exact Q1 is bracketed (force closure with the exact cones).
    pub q1_bracketed: usize,
    /// Grasps the exact cones do not make force closure (Q1 = 0).
    pub q1_not_closure: usize,
    /// Grasps whose exact Q1 could not be computed.
    pub q1_failures: usize,
}

impl SetSummary {
    fn of(set: &Set, exact: &Exact) -> SetSummary {
        let sizes = set.instances.iter().map(|i| i.contacts.len());
        SetSummary {
            scenario: set.scenario.clone(),
            model: set.model_label.to_string(),
            grasps: set.instances.len(),
            contacts: (sizes.clone().min().unwrap_or(0), sizes.max().unwrap_or(0)),
            wrenches: set.instances.iter().map(|i| i.wrenches.len()).sum(),
            timed: set.timing.iter().map(Vec::len).sum(),
            trajectory: set.instances.len() == 1 && set.instances[0].times.is_some(),
            exact_infeasible: exact.infeasible,
            exact_failures: exact.failures,
            q1_bracketed: exact
                .q1
                .iter()
                .filter(|r| matches!(r, q1::Reference::Bracket { .. }))
                .count(),
            q1_not_closure: exact
                .q1
                .iter()
                .filter(|r| **r == q1::Reference::NotClosure)
                .count(),
            q1_failures: exact
                .q1
                .iter()
                .filter(|r| **r == q1::Reference::Failed)
                .count(),
        }
    }
}

/// The native exact solver against clarabel (at `1e-12`) on a sample of a set: the study's
/// reference checked by an independent conic solver.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CrossCheck {
    /// `flask` or `random`.
    pub scenario: String,
    /// The set's model.
    pub model: String,
    /// Wrenches both solved (optimal).
    pub compared: usize,
    /// Wrenches both found infeasible.
    pub infeasible: usize,
    /// The largest `|s_native - s_clarabel| / s_clarabel` over `compared`.
    pub max_rel: f64,
    /// Wrenches where the two disagree on the status, or one failed.
    pub mismatches: usize,
}

/// Every `CROSSCHECK_STRIDE`-th instance of a set is cross-checked with clarabel.
pub const CROSSCHECK_STRIDE: usize = 4;

/// The cross-check of every set (sample: every [`CROSSCHECK_STRIDE`]-th instance, every wrench).
pub fn crosscheck(sets: &[Set]) -> Vec<CrossCheck> {
    sets.iter()
        .map(|set| {
            let parts: Vec<(usize, usize, f64, usize)> = set
                .instances
                .par_iter()
                .step_by(CROSSCHECK_STRIDE)
                .map(|inst| {
                    let (mut n, mut inf, mut worst, mut bad) = (0, 0, 0.0_f64, 0);
                    let mut native = Native::new(inst.contacts.clone());
                    let Ok(mut clarabel) =
                        sfc_socp::Clarabel::with_tolerance(inst.contacts.clone(), 1e-12)
                    else {
                        return (0, 0, 0.0, inst.wrenches.len());
                    };
                    for w in &inst.wrenches {
                        let a = native.distribute_checked(&inst.contacts, w);
                        let b = clarabel.distribute_checked(&inst.contacts, w);
                        match (a, b) {
                            (Answer::Solved(a), Answer::Solved(b)) => {
                                n += 1;
                                if a.s != b.s {
                                    worst = worst
                                        .max((a.s - b.s).abs() / b.s.abs().max(f64::MIN_POSITIVE));
                                }
                            }
                            (Answer::Infeasible, Answer::Infeasible) => inf += 1,
                            _ => bad += 1,
                        }
                    }
                    (n, inf, worst, bad)
                })
                .collect();
            CrossCheck {
                scenario: set.scenario.clone(),
                model: set.model_label.to_string(),
                compared: parts.iter().map(|p| p.0).sum(),
                infeasible: parts.iter().map(|p| p.1).sum(),
                max_rel: parts.iter().map(|p| p.2).fold(0.0, f64::max),
                mismatches: parts.iter().map(|p| p.3).sum(),
            }
        })
        .collect()
}

/// One answer, judged.
enum Answer {
    Solved(Distribution),
    Infeasible,
    /// Neither forces nor a certificate ([`DistributeError::Unproven`]).
    Unproven,
    /// Another error, or an answer that fails [`verify`].
    Failed,
}

trait Checked {
    fn distribute_checked(&mut self, contacts: &[Contact], w: &Wrench) -> Answer;
}

impl<D: sfc_core::Distributor + ?Sized> Checked for D {
    fn distribute_checked(&mut self, contacts: &[Contact], w: &Wrench) -> Answer {
        judge(contacts, w, self.distribute(w))
    }
}

fn judge(contacts: &[Contact], w: &Wrench, r: Result<Distribution, DistributeError>) -> Answer {
    match r {
        Ok(d) if verify(contacts, w, &d, Tolerance::uniform(VERIFY_TOL)).is_ok() => {
            Answer::Solved(d)
        }
        Ok(_) => Answer::Failed,
        Err(DistributeError::Infeasible { .. }) => Answer::Infeasible,
        Err(DistributeError::Unproven { .. }) => Answer::Unproven,
        Err(_) => Answer::Failed,
    }
}

/// One row of `reports/sweep.csv`. Empty (`None`) where a column does not apply: no `J`, `K` or
/// excess for the SOCP (it is the reference), no excess where no wrench could be compared.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SweepRow {
    /// `flask` or `random`.
    pub scenario: String,
    /// `point`, `soft-linear` or `soft-elliptic`.
    pub model: String,
    /// `J` (for GraspIt!'s rings: its widest ring, 8).
    pub j: Option<usize>,
    /// `K` as the model uses it (1 for point and soft-linear; GraspIt!: 2).
    pub k: Option<usize>,
    /// `paper` or `graspit`.
    pub linearization: String,
    /// `mujoco-condim4`, `graspit` or empty.
    pub label: String,
    /// `l`, edges per contact.
    pub edges_per_contact: Option<usize>,
    /// `ml`: the median over the set's grasps (the flask: exactly `3 l`).
    pub primitive_wrenches: Option<usize>,
    /// `polar`, `polar-warm`, `l1lp-<backend>`, `socp`.
    pub method: String,
    /// Wrenches compared with the SOCP (all of the set for `polar`; the timed ones otherwise).
    pub accuracy_samples: usize,
    /// Relative excess `s / s_exact - 1`: median.
    pub excess_median: Option<f64>,
    /// 95th percentile.
    pub excess_p95: Option<f64>,
    /// Largest.
    pub excess_max: Option<f64>,
    /// Wrenches the exact cones balance and the linearized ones cannot (excess `+inf`, counted in
    /// the quantiles).
    pub infeasible: usize,
    /// Median time per solve (ns), in-process, single-threaded.
    pub time_median_ns: Option<f64>,
    /// Timing samples behind the median.
    pub timing_samples: usize,
    /// Median LP pivots or interior-point iterations per solve.
    pub iterations_median: Option<f64>,
    /// Solves in which the paper's Step 4 (eq. 20) gave a negative coefficient and the correction
    /// was needed (polar methods only).
    pub step4_corrections: u64,
    /// Solves behind `step4_corrections` and the accuracy columns.
    pub solves: usize,
    /// Answers that were errors other than infeasibility and "unproven", or failed [`verify`]
    /// at [`VERIFY_TOL`] (the status `failed`).
    pub failures: usize,
    /// Answers "unproven": neither forces nor a certificate that there are none, after the
    /// exact problem's proof was tried ([`sfc_socp::ExactProof`]).
    pub unproven: usize,
    /// The certified gap `s / s_lower - 1` (the polar method on the circumscribed cones
    /// gives `s_lower`, no SOCP needed), over the wrenches of the accuracy pass that the
    /// circumscribed cones balance: median (polar rows only).
    pub gap_median: Option<f64>,
    /// Largest (`inf` where the inscribed cones cannot balance a wrench the outer ones can).
    pub gap_max: Option<f64>,
    /// Wrenches where the bracket failed to hold the exact optimum, `s_lower <= s_exact <= s`,
    /// beyond [`VERIFY_TOL`] (relative): 0 is the law.
    pub bracket_violations: usize,
    /// Ferrari and Canny's Q1 of the linearized cones against the exact cones' of the same
    /// grasp, `1 - Q1_lin / Q1_exact` ([`q1`]): median over the set's grasps (polar rows only).
    pub q1_error_median: Option<f64>,
    /// 95th percentile.
    pub q1_error_p95: Option<f64>,
    /// Largest.
    pub q1_error_max: Option<f64>,
    /// Grasps behind the Q1 errors.
    pub q1_samples: usize,
    /// Grasps whose exact Q1 is known and whose linearized Q1 failed.
    pub q1_failures: usize,
    /// Median time of one linearized Q1 (ns), in-process, single-threaded, on the timed grasps.
    pub q1_time_median_ns: Option<f64>,
}

/// What the accuracy pass of one cell found (polar, every wrench of the set).
#[derive(Debug, Clone, Default)]
struct Tally {
    excess: Vec<f64>,
    gaps: Vec<f64>,
    bracket_violations: usize,
    infeasible: usize,
    iterations: Vec<f64>,
    step4: u64,
    solves: usize,
    failures: usize,
    unproven: usize,
    q1: q1::Errors,
}

impl Tally {
    fn add(&mut self, exact: Option<f64>, answer: Answer) {
        self.solves += 1;
        match answer {
            Answer::Solved(d) => {
                self.iterations
                    .push((d.counters.pivots + d.counters.iterations) as f64);
                if d.counters.step4_corrections > 0 {
                    self.step4 += 1;
                }
                if let Some(e) = exact.filter(|e| *e > 0.0) {
                    self.excess.push(d.s / e - 1.0);
                }
            }
            Answer::Infeasible => {
                if exact.is_some() {
                    self.infeasible += 1;
                    self.excess.push(f64::INFINITY);
                }
            }
            Answer::Unproven => self.unproven += 1,
            Answer::Failed => self.failures += 1,
        }
    }
}

fn row(set: &Set, cell: Option<&Cell>, method: Method, tally: &Tally) -> SweepRow {
    let model = set.model.with(1.0, 1.0).ok();
    let l = cell.zip(model).map(|(c, m)| c.lin.edges_per_contact(&m));
    // ml: each contact's own edges (a set that mixes models has contacts of several sizes).
    let mut ml: Vec<usize> = set
        .instances
        .iter()
        .map(|i| {
            cell.map_or(0, |c| {
                i.contacts
                    .iter()
                    .map(|k| c.lin.edges_per_contact(k.model()))
                    .sum()
            })
        })
        .collect();
    ml.sort_unstable();
    let (q1_median, q1_p95, q1_max) = tally.q1.summary();
    SweepRow {
        scenario: set.scenario.clone(),
        model: set.model_label.to_string(),
        j: cell.map(|c| c.lin.j()),
        k: cell.zip(model).map(|(c, m)| match c.lin.scheme() {
            Scheme::Paper => c.lin.k_for(&m),
            Scheme::GraspIt => c.lin.k(),
        }),
        linearization: match cell.map(|c| c.lin.scheme()) {
            Some(Scheme::Paper) => "paper",
            Some(Scheme::GraspIt) => "graspit",
            None => "",
        }
        .to_string(),
        label: cell.map_or("", |c| c.label).to_string(),
        edges_per_contact: l,
        primitive_wrenches: l.and(ml.get(ml.len() / 2).copied()),
        method: method.name(),
        accuracy_samples: tally.excess.len(),
        excess_median: cell.and(stats::median(&tally.excess)),
        excess_p95: cell.and(stats::quantile(&tally.excess, 0.95)),
        excess_max: cell.and(stats::max(&tally.excess)),
        infeasible: tally.infeasible,
        time_median_ns: None,
        timing_samples: 0,
        iterations_median: stats::median(&tally.iterations),
        step4_corrections: tally.step4,
        solves: tally.solves,
        failures: tally.failures,
        unproven: tally.unproven,
        gap_median: cell.and(stats::median(&tally.gaps)),
        gap_max: cell.and(stats::max(&tally.gaps)),
        bracket_violations: tally.bracket_violations,
        q1_error_median: cell.and(q1_median),
        q1_error_p95: cell.and(q1_p95),
        q1_error_max: cell.and(q1_max),
        q1_samples: tally.q1.values.len(),
        q1_failures: tally.q1.failures,
        q1_time_median_ns: None,
    }
}

/// The accuracy pass of one cell: the polar method (cold) on every wrench of the set.
fn accuracy(set: &Set, exact: &Exact, cell: &Cell) -> Tally {
    let mut tally = Tally::default();
    for ((inst, ex), reference) in set.instances.iter().zip(&exact.s).zip(&exact.q1) {
        tally.q1.add(&inst.contacts, cell.lin, reference);
        let Ok(grasp) = Grasp::new(inst.contacts.clone(), cell.lin) else {
            tally.failures += inst.wrenches.len();
            tally.solves += inst.wrenches.len();
            continue;
        };
        let mut polar = ExactProof::new(Polar::new(grasp.clone()).warm_start(false), grasp);
        let mut outer = Grasp::new(inst.contacts.clone(), cell.lin.circumscribed())
            .ok()
            .map(|g| Polar::new(g).warm_start(false));
        for (w, e) in inst.wrenches.iter().zip(ex) {
            let a = polar.distribute_checked(&inst.contacts, w);
            // The certificate: s_lower from the circumscribed cones.
            if let Some(outer) = outer.as_mut() {
                let upper = match &a {
                    Answer::Solved(d) => Some(d.s),
                    _ => None,
                };
                match (outer.distribute(w), upper) {
                    (Ok(lo), Some(s)) => {
                        tally.gaps.push(sfc_polar::gap(s, lo.s.min(s)));
                        if let Some(e) = e {
                            let slack = VERIFY_TOL * e.abs().max(s.abs());
                            if lo.s > e + slack || *e > s + slack {
                                tally.bracket_violations += 1;
                            }
                        }
                    }
                    (Ok(_), None) if matches!(a, Answer::Infeasible) => {
                        tally.gaps.push(f64::INFINITY)
                    }
                    // Certified infeasible: the exact cones must not balance it either.
                    (Err(sfc_core::DistributeError::Infeasible { .. }), _) if e.is_some() => {
                        tally.bracket_violations += 1;
                    }
                    _ => {}
                }
            }
            tally.add(*e, a);
        }
    }
    tally
}

/// Times `method` on the timed wrenches of `set` (one grasp after another, alone on the
/// machine); returns the tally of the first pass's answers and the samples.
fn timed(
    set: &Set,
    exact: &Exact,
    lin: Linearization,
    method: Method,
    budget: &Budget,
) -> (Tally, Vec<f64>) {
    let mut tally = Tally::default();
    let mut samples = Vec::new();
    for ((inst, ex), idx) in set.instances.iter().zip(&exact.s).zip(&set.timing) {
        if idx.is_empty() {
            continue;
        }
        let wrenches: Vec<Wrench> = idx.iter().map(|&i| inst.wrenches[i]).collect();
        let Ok(mut m) = method.build(&inst.contacts, lin) else {
            tally.failures += idx.len();
            tally.solves += idx.len();
            continue;
        };
        let got = measure(m.as_mut(), &wrenches, budget);
        for ((r, w), &i) in got.first.into_iter().zip(&wrenches).zip(idx) {
            tally.add(ex[i], judge(&inst.contacts, w, r));
        }
        samples.extend(got.samples_ns);
    }
    (tally, samples)
}

/// The linearized Q1's time per call on the timed grasps of `set` ([`q1::time`]).
fn q1_samples(set: &Set, lin: Linearization, config: &Config) -> Vec<f64> {
    set.instances
        .iter()
        .zip(&set.timing)
        .filter(|(_, idx)| !idx.is_empty())
        .flat_map(|(inst, _)| q1::time(&inst.contacts, lin, &config.budget))
        .collect()
}

/// The whole sweep: the SOCP reference of every set (parallel), the accuracy pass of every cell
/// (parallel over cells), then the timings (one at a time). Rows in the order sets, cells,
/// methods; with them, each set's summary and the Q1 stand-ins of the soft sets
/// ([`q1::standins`]).
pub fn run(
    config: &Config,
    sets: &[Set],
    methods: &[Method],
    progress: &dyn Progress,
) -> (Vec<SweepRow>, Vec<SetSummary>, Vec<q1::StandinRow>) {
    progress.stage("exact SOCP reference and exact Q1", sets.len() as u64);
    let exacts: Vec<Exact> = sets
        .iter()
        .map(|s| {
            let e = exact(s);
            progress.tick();
            e
        })
        .collect();
    let tasks: Vec<(usize, Cell)> = sets
        .iter()
        .enumerate()
        .flat_map(|(i, s)| cells(config, s.model).into_iter().map(move |c| (i, c)))
        .collect();
    progress.stage("accuracy sweep (parallel)", tasks.len() as u64);
    let tallies: Vec<Tally> = tasks
        .par_iter()
        .map(|(i, c)| {
            let t = accuracy(&sets[*i], &exacts[*i], c);
            progress.tick();
            t
        })
        .collect();
    let linearized: Vec<Method> = methods.iter().copied().filter(Method::linearized).collect();
    let exact_methods: Vec<Method> = methods
        .iter()
        .copied()
        .filter(|m| !m.linearized())
        .collect();
    progress.stage(
        "timing (single-threaded)",
        (tasks.len() * linearized.len() + exact_methods.len() * sets.len()) as u64,
    );
    let mut rows = Vec::new();
    for (si, set) in sets.iter().enumerate() {
        for ((i, cell), tally) in tasks.iter().zip(&tallies).filter(|((i, _), _)| *i == si) {
            let _ = i;
            for &method in &linearized {
                let (t, samples) = timed(set, &exacts[si], cell.lin, method, &config.budget);
                let mut r = if method == Method::PolarCold {
                    // Accuracy, iterations, Step 4 and Q1 from every wrench and grasp of the set.
                    let mut r = row(set, Some(cell), method, tally);
                    r.q1_time_median_ns = stats::median(&q1_samples(set, cell.lin, config));
                    r
                } else {
                    row(set, Some(cell), method, &t)
                };
                r.failures = r.failures.max(t.failures);
                r.unproven = r.unproven.max(t.unproven);
                if !method.counts_iterations() {
                    r.iterations_median = None;
                }
                r.time_median_ns = stats::median(&samples);
                r.timing_samples = samples.len();
                rows.push(r);
                progress.tick();
            }
        }
        for &method in &exact_methods {
            // Any linearization will do: the exact methods ignore it.
            let lin = Linearization::new(3, 1);
            if let Ok(lin) = lin {
                let (t, samples) = timed(set, &exacts[si], lin, method, &config.budget);
                let mut r = row(set, None, method, &t);
                r.accuracy_samples = 0;
                if method == Method::Socp("native") {
                    r.failures += exacts[si].failures;
                }
                r.time_median_ns = stats::median(&samples);
                r.timing_samples = samples.len();
                rows.push(r);
            }
            progress.tick();
        }
    }
    let summaries = sets
        .iter()
        .zip(&exacts)
        .map(|(s, e)| SetSummary::of(s, e))
        .collect();
    let references: Vec<Vec<q1::Reference>> = exacts.into_iter().map(|e| e.q1).collect();
    (rows, summaries, q1::standins(sets, &references))
}
