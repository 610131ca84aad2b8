//! The seeded soak: many hard cases ([`sfc_scenarios::hard`]) through the polar method and one
//! l1lp backend ([`run`]), each lent the exact problem's proof ([`sfc_socp::ExactProof`]) as the
//! command line lends it, with the exact solver on the same wrenches for its own counts; or
//! through the exact problem's two backends, native and clarabel ([`run_exact`]). Every
//! disagreement (status or `s`) and every answer that fails `verify` is listed, and every
//! method's statuses are counted. Cases run in parallel; each case depends only on its seed.

use crate::Progress;
use rayon::prelude::*;
use sfc_core::{
    Contact, DistributeError, Distribution, Distributor, Grasp, Linearization, Tolerance, Wrench,
};
use sfc_polar::Polar;
use sfc_scenarios::hard::{self, Family};
use sfc_socp::ExactProof;
use std::collections::BTreeMap;

/// Relative agreement demanded of the two optima, and the `verify` tolerance (the general
/// solvers' stated accuracy is 1e-7).
pub const SOAK_TOL: f64 = 1e-6;

/// The general solvers' feasibility tolerance on the unit right-hand side (HiGHS at its
/// tightest, and `sfc_l1lp`'s refinement target): where the optimum is ill-conditioned
/// (`Polar::condition` = `kappa`), optima may differ by `kappa` times this and both be right, so
/// two optima agree within `SOAK_TOL + kappa * FEASIBILITY` (relative). How many comparisons
/// needed the second term is reported.
pub const FEASIBILITY: f64 = 1e-10;

/// One case where the two methods did not agree, or an answer was wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Disagreement {
    /// The case's seed (`sfc_scenarios::hard::case(seed)` rebuilds it), or its index in the
    /// agreement suite ([`run_suite`]).
    pub seed: u64,
    /// Which wrench of the case.
    pub wrench: usize,
    /// The case: its family (`Duplicated`, ...) or the suite's label.
    pub case: String,
    /// What went wrong.
    pub detail: String,
}

/// How one method answered the soak's wrenches: the status of every point, as `sfc solve`
/// prints it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StatusCounts {
    /// Forces that pass `verify`.
    pub optimal: u64,
    /// "Cannot be balanced", with a certificate the core accepts.
    pub infeasible: u64,
    /// Neither forces nor a certificate.
    pub unproven: u64,
    /// A numerical failure, or forces that fail `verify`.
    pub failed: u64,
}

impl StatusCounts {
    fn add(&mut self, o: StatusCounts) {
        self.optimal += o.optimal;
        self.infeasible += o.infeasible;
        self.unproven += o.unproven;
        self.failed += o.failed;
    }
}

/// What the soak found: the comparisons of the two methods, wrench by wrench, and each method's
/// statuses. Built one case at a time, the parts of parallel runs merged.
#[derive(Debug, Clone, Default)]
pub struct SoakReport {
    /// Cases (grasps) run.
    pub cases: u64,
    /// Wrenches solved by both methods.
    pub wrenches: u64,
    /// Wrenches both found optimal with the same `s`.
    pub optimal: u64,
    /// Wrenches both found infeasible.
    pub infeasible: u64,
    /// Of `optimal`: those that agree only within the conditioning term
    /// (`kappa * FEASIBILITY`, [`FEASIBILITY`]), not within `SOAK_TOL` alone.
    pub conditioned: u64,
    /// The largest `kappa` among the optimal wrenches.
    pub kappa_max: f64,
    /// In the exact soak: wrenches where the two optima differ by more than `SOAK_TOL` but
    /// clarabel's `s` lies outside the native solver's certified interval (so clarabel is the one
    /// off: its forces do not quite balance, or it stopped short of the optimum).
    pub certified: u64,
    /// In the exact soak: wrenches where clarabel gives no answer, a wrong status or an answer
    /// that fails `verify`, and the native solver's answer is certified (forces that pass
    /// `verify` with a dual bound within `GAP_TOL`, or an infeasibility certificate that
    /// `sfc_core` accepts, against which clarabel's `s` is at or above the amplification limit).
    pub clarabel_wrong: u64,
    /// In the exact soak: wrenches native finds infeasible (certificate accepted) that clarabel
    /// balances below the amplification limit, where clarabel's forces leave an equilibrium
    /// residual `r` (within `verify`'s tolerance) that the certificate `u` weighs at the limit:
    /// since `-w^T u = sum_i f_i^T (G_i^T u) - r^T u <= s - r^T u` for forces in the cones, `-r^T u`
    /// makes up what `s` lacks, so clarabel's forces balance the wrench only up to a residual
    /// whose closing needs forces at the limit. Counted in `clarabel_wrong` too.
    pub refuted: u64,
    /// Answers "cannot be balanced" whose certificate the core refuses
    /// ([`sfc_core::certifies_infeasible_linearized`], or [`sfc_core::certifies_infeasible`] for
    /// the exact cones), summed over both methods: 0 is the law.
    pub uncertified: u64,
    /// Of the disagreements, polar against the l1lp backend taken as the judge: wrenches polar
    /// calls infeasible and the backend balances ("false infeasibles"), wrenches polar balances
    /// and the backend calls infeasible ("false feasibles"), and optima whose `s` differ beyond
    /// the tolerance ("values apart"). With `highs-raw` (`sfc_l1lp::HighsRaw`, feature
    /// `highs`) the judge shares nothing with the project's reductions.
    pub false_infeasible: u64,
    /// See `false_infeasible`.
    pub false_feasible: u64,
    /// See `false_infeasible`.
    pub apart: u64,
    /// In the exact soak: native's optima more than `GAP_TOL` below the best rigorous lower bound
    /// that the two backends' dual points prove (each with its round-off bounded,
    /// [`sfc_core::exact_lower_bound`]); each is a disagreement too.
    pub below: u64,
    /// In the exact soak: clarabel's optima below that bound (counted in `clarabel_wrong` where
    /// native's answer is certified).
    pub clarabel_below: u64,
    /// Every method's statuses, by its name (in the linear soak also the exact solver's on the
    /// same wrenches, `socp`, for comparison).
    pub status: BTreeMap<String, StatusCounts>,
    /// Wrenches that neither method answers (each gives an error: no verified optimum and no
    /// accepted certificate), with both errors. Not disagreements: neither says anything the
    /// other contradicts; listed so that they are seen.
    pub undecided: Vec<Disagreement>,
    /// Everything else.
    pub disagreements: Vec<Disagreement>,
}

/// One wrench's comparison of the two methods.
enum Comparison {
    /// Both optimal with the same `s`; `conditioned` if only within the conditioning term.
    Equal { conditioned: bool, kappa: f64 },
    /// Both infeasible.
    BothInfeasible,
    /// The exact soak: the optima differ, and clarabel's lies outside native's interval.
    Certified,
    /// The exact soak: clarabel wrong or without an answer, native certified (`refuted`: by
    /// the residual its certificate weighs).
    ClarabelWrong { refuted: bool },
    /// Neither method answers.
    Undecided(String),
    /// The methods contradict each other (or an answer is wrong).
    Disagree(Kind, String),
}

/// What kind of disagreement, polar against the l1lp backend (or, in the exact soak, native's
/// optimum below the rigorous lower bound).
enum Kind {
    FalseInfeasible,
    FalseFeasible,
    Apart,
    Below,
    Other,
}

/// A method's answer as the soak judges it.
#[derive(Debug, Clone, PartialEq)]
enum Judged {
    /// Forces that pass `verify`: their `s`.
    Optimal(f64),
    /// "Cannot be balanced", with its certificate.
    Infeasible(Wrench),
    /// Neither: why (unproven, a failure, or forces that fail `verify`).
    Error(String),
}

impl Judged {
    fn of(contacts: &[Contact], w: &Wrench, r: &Result<Distribution, DistributeError>) -> Judged {
        match r {
            Ok(d) => match sfc_core::verify(contacts, w, d, Tolerance::uniform(SOAK_TOL)) {
                Ok(_) => Judged::Optimal(d.s),
                Err(e) => Judged::Error(format!("answer fails verify: {e}")),
            },
            Err(DistributeError::Infeasible { certificate }) => Judged::Infeasible(*certificate),
            Err(e) => Judged::Error(format!("error: {e}")),
        }
    }
}

/// The status `sfc solve` would print for `r` (an answer failing `verify` is `failed`).
fn status(
    contacts: &[Contact],
    w: &Wrench,
    r: &Result<Distribution, DistributeError>,
) -> StatusCounts {
    let mut c = StatusCounts::default();
    match (r, Judged::of(contacts, w, r)) {
        (_, Judged::Optimal(_)) => c.optimal = 1,
        (_, Judged::Infeasible(_)) => c.infeasible = 1,
        (Err(DistributeError::Unproven { .. }), _) => c.unproven = 1,
        _ => c.failed = 1,
    }
    c
}

impl SoakReport {
    /// Adds one wrench's comparison (of case `seed`, described by `case`, wrench `wrench`).
    fn record(&mut self, seed: u64, case: &str, wrench: usize, c: Comparison) {
        self.wrenches += 1;
        let entry = |detail: String| Disagreement {
            seed,
            wrench,
            case: case.to_string(),
            detail,
        };
        match c {
            Comparison::Equal { conditioned, kappa } => {
                self.optimal += 1;
                self.conditioned += u64::from(conditioned);
                self.kappa_max = self.kappa_max.max(kappa);
            }
            Comparison::BothInfeasible => self.infeasible += 1,
            Comparison::Certified => {
                self.optimal += 1;
                self.certified += 1;
            }
            Comparison::ClarabelWrong { refuted } => {
                self.clarabel_wrong += 1;
                self.refuted += u64::from(refuted);
            }
            Comparison::Undecided(detail) => self.undecided.push(entry(detail)),
            Comparison::Disagree(kind, detail) => {
                match kind {
                    Kind::FalseInfeasible => self.false_infeasible += 1,
                    Kind::FalseFeasible => self.false_feasible += 1,
                    Kind::Apart => self.apart += 1,
                    Kind::Below | Kind::Other => {}
                }
                self.disagreements.push(entry(detail));
            }
        }
    }

    /// Adds a method's status on one wrench.
    fn count(&mut self, method: &str, c: StatusCounts) {
        self.status.entry(method.to_string()).or_default().add(c);
    }

    /// A case that could not be run at all (it is a disagreement: the soak could not compare).
    fn not_run(&mut self, seed: u64, case: &str, detail: String) {
        self.disagreements.push(Disagreement {
            seed,
            wrench: 0,
            case: case.to_string(),
            detail,
        });
    }

    /// Adds another part's findings.
    fn merge(&mut self, p: SoakReport) {
        self.cases += p.cases;
        self.wrenches += p.wrenches;
        self.optimal += p.optimal;
        self.infeasible += p.infeasible;
        self.conditioned += p.conditioned;
        self.kappa_max = self.kappa_max.max(p.kappa_max);
        self.certified += p.certified;
        self.clarabel_wrong += p.clarabel_wrong;
        self.refuted += p.refuted;
        self.uncertified += p.uncertified;
        self.false_infeasible += p.false_infeasible;
        self.false_feasible += p.false_feasible;
        self.apart += p.apart;
        self.below += p.below;
        self.clarabel_below += p.clarabel_below;
        for (name, c) in p.status {
            self.status.entry(name).or_default().add(c);
        }
        self.undecided.extend(p.undecided);
        self.disagreements.extend(p.disagreements);
    }

    /// The statuses of `method` (zero if it never ran).
    pub fn status_of(&self, method: &str) -> StatusCounts {
        self.status.get(method).copied().unwrap_or_default()
    }
}

/// The best lower bound on the exact least `s` that the two answers' evidence proves, each dual
/// point's bound with its round-off bounded ([`sfc_core::exact_lower_bound`]).
fn rigorous_lower(
    contacts: &[Contact],
    w: &Wrench,
    answers: [&Result<Distribution, DistributeError>; 2],
) -> Option<f64> {
    answers
        .into_iter()
        .filter_map(|r| r.as_ref().ok()?.dual.as_ref())
        .filter_map(|u| sfc_core::exact_lower_bound(contacts, w, u))
        .reduce(f64::max)
}

/// Whether an optimum `s` lies more than [`GAP_TOL`](sfc_socp::GAP_TOL) below the bound `lower`.
fn below(s: f64, lower: Option<f64>) -> bool {
    lower.is_some_and(|l| s < l - sfc_socp::GAP_TOL * s.abs().max(l))
}

/// Native against clarabel on one wrench: `n` and `c` their answers. Every optimum of either is
/// held to the best rigorous lower bound the two answers' dual points prove ([`rigorous_lower`]):
/// native's below it by more than `GAP_TOL` is a disagreement, clarabel's is clarabel wrong.
fn compare_exact(
    contacts: &[Contact],
    w: &Wrench,
    n: &Result<Distribution, DistributeError>,
    c: &Result<Distribution, DistributeError>,
) -> Comparison {
    let (jn, jc) = (Judged::of(contacts, w, n), Judged::of(contacts, w, c));
    let lower = rigorous_lower(contacts, w, [n, c]);
    // Native's own certified interval: the bound its dual point proves, and its s (not below
    // that bound).
    let native_interval = n.as_ref().ok().and_then(|d| {
        let l = sfc_core::exact_lower_bound(contacts, w, d.dual.as_ref()?)?;
        (!below(d.s, Some(l))).then_some((l, d.s))
    });
    if let Judged::Optimal(a) = jn
        && below(a, lower)
    {
        return Comparison::Disagree(
            Kind::Below,
            format!(
                "native s {a:e} below the rigorous lower bound {:e}",
                lower.unwrap_or(f64::NAN)
            ),
        );
    }
    match (&jn, &jc) {
        (Judged::Optimal(_), Judged::Optimal(b)) if below(*b, lower) => {
            Comparison::ClarabelWrong { refuted: false }
        }
        (Judged::Optimal(a), Judged::Optimal(b)) => {
            if (a - b).abs() <= SOAK_TOL * a.abs().max(b.abs()) {
                Comparison::Equal {
                    conditioned: false,
                    kappa: 1.0,
                }
            } else if native_interval.is_some_and(|(lo, up)| *b < lo || *b > up) {
                Comparison::Certified
            } else {
                Comparison::Disagree(
                    Kind::Apart,
                    format!("s differs: native {a:e}, clarabel {b:e}"),
                )
            }
        }
        (Judged::Infeasible(_), Judged::Infeasible(_)) => Comparison::BothInfeasible,
        // Clarabel off, native certified: an optimum (verified, with its dual bound), or
        // "cannot be balanced" by a certificate the core accepts, with clarabel's forces at or
        // beyond the amplification limit that certificate proves.
        (Judged::Optimal(_), _) if native_interval.is_some() => {
            Comparison::ClarabelWrong { refuted: false }
        }
        (Judged::Infeasible(u), other)
            if !matches!(other, Judged::Infeasible(_))
                && sfc_core::certifies_infeasible(contacts, w, u).is_ok() =>
        {
            let limit = sfc_core::MAX_AMPLIFICATION * sfc_core::wrench_size(contacts, w);
            match (other, c) {
                (Judged::Optimal(s), Ok(d)) if *s < limit * (1.0 - SOAK_TOL) => {
                    if weighs_residual_at_limit(contacts, w, d, u) {
                        Comparison::ClarabelWrong { refuted: true }
                    } else {
                        Comparison::Disagree(
                            Kind::Other,
                            format!("native infeasible, clarabel {s:e} below the limit {limit:e}"),
                        )
                    }
                }
                _ => Comparison::ClarabelWrong { refuted: false },
            }
        }
        (Judged::Error(a), Judged::Error(b)) => {
            Comparison::Undecided(format!("native {a}; clarabel {b}"))
        }
        (a, b) => Comparison::Disagree(Kind::Other, format!("native {a:?}, clarabel {b:?}")),
    }
}

/// Polar against the l1lp backend (`backend` its name) on one wrench, `kappa` polar's condition
/// number of its optimum.
fn compare_linearized(
    contacts: &[Contact],
    w: &Wrench,
    p: &Result<Distribution, DistributeError>,
    l: &Result<Distribution, DistributeError>,
    kappa: f64,
    backend: &str,
) -> Comparison {
    match (Judged::of(contacts, w, p), Judged::of(contacts, w, l)) {
        (Judged::Optimal(a), Judged::Optimal(b)) => {
            let scale = a.abs().max(b.abs());
            if (a - b).abs() <= SOAK_TOL * scale || a == b {
                Comparison::Equal {
                    conditioned: false,
                    kappa,
                }
            } else if (a - b).abs() <= (SOAK_TOL + kappa * FEASIBILITY) * scale {
                Comparison::Equal {
                    conditioned: true,
                    kappa,
                }
            } else {
                Comparison::Disagree(
                    Kind::Apart,
                    format!("s differs: polar {a:e}, {backend} {b:e} (kappa {kappa:e})"),
                )
            }
        }
        (Judged::Infeasible(_), Judged::Infeasible(_)) => Comparison::BothInfeasible,
        (Judged::Error(a), Judged::Error(b)) => {
            Comparison::Undecided(format!("polar {a}; {backend} {b}"))
        }
        (a, b) => {
            let kind = match (&a, &b) {
                (Judged::Infeasible(_), Judged::Optimal(_)) => Kind::FalseInfeasible,
                (Judged::Optimal(_), Judged::Infeasible(_)) => Kind::FalseFeasible,
                _ => Kind::Other,
            };
            Comparison::Disagree(kind, format!("polar {a:?}, {backend} {b:?}"))
        }
    }
}

/// One hard case through the native exact solver and clarabel (at `1e-12`).
fn one_exact(seed: u64) -> SoakReport {
    let mut report = SoakReport {
        cases: 1,
        ..SoakReport::default()
    };
    let case = match hard::case(seed) {
        Ok(c) => c,
        Err(e) => {
            report.not_run(
                seed,
                &format!("{:?}", family_of(seed)),
                format!("case not built: {e}"),
            );
            return report;
        }
    };
    let contacts = &case.contacts;
    let label = format!("{:?}", case.family);
    let mut native = sfc_socp::Native::new(contacts.clone());
    let mut clarabel = match sfc_socp::Clarabel::with_tolerance(contacts.clone(), 1e-12) {
        Ok(c) => c,
        Err(e) => {
            report.not_run(seed, &label, format!("clarabel not built: {e}"));
            return report;
        }
    };
    for (i, w) in case.wrenches.iter().enumerate() {
        let n = native.distribute(w);
        let c = clarabel.distribute(w);
        report.uncertified += u64::from(refused(&n, |u| {
            sfc_core::certifies_infeasible(contacts, w, u).is_err()
        }));
        report.uncertified += u64::from(refused(&c, |u| {
            sfc_core::certifies_infeasible(contacts, w, u).is_err()
        }));
        report.count("socp", status(contacts, w, &n));
        report.count("socp-clarabel", status(contacts, w, &c));
        report.below +=
            u64::from(matches!(&n, Ok(d) if below(d.s, rigorous_lower(contacts, w, [&n, &c]))));
        report.clarabel_below +=
            u64::from(matches!(&c, Ok(d) if below(d.s, rigorous_lower(contacts, w, [&n, &c]))));
        let comparison = compare_exact(contacts, w, &n, &c);
        report.record(seed, &label, i, comparison);
    }
    report
}

/// The family of `seed`, as [`hard::case`] chooses it.
fn family_of(seed: u64) -> Family {
    Family::ALL[(seed % Family::ALL.len() as u64) as usize]
}

/// Whether `r` says "cannot be balanced" with a certificate that `refuses` (the core's check).
fn refused(r: &Result<Distribution, DistributeError>, refuses: impl Fn(&Wrench) -> bool) -> bool {
    matches!(r, Err(DistributeError::Infeasible { certificate }) if refuses(certificate))
}

/// Whether the certificate `u` (accepted: `-w^T u` at the amplification limit) refutes the
/// distribution `d` that balances `w` only to `verify`'s tolerance: its residual
/// `r = sum_i G_i f_i + w` carries, weighed by `u`, what `d`'s `s` lacks of `-w^T u`
/// (`-r^T u >= -w^T u - s`, to a relative `SOAK_TOL` of `-w^T u`), the forces' own pairing with
/// `u` staying within `s` (`sum_i f_i^T (G_i^T u) <= s`, as the cones promise).
fn weighs_residual_at_limit(
    contacts: &[Contact],
    w: &Wrench,
    d: &Distribution,
    u: &Wrench,
) -> bool {
    let uv: [f64; 6] = std::array::from_fn(|i| u[i]);
    let mut r = [0.0; 6];
    let mut paired = 0.0;
    for (c, f) in contacts.iter().zip(&d.forces) {
        let wf = c.wrench(f);
        for (ri, x) in r.iter_mut().zip(&wf) {
            *ri += x;
        }
        let g = c.dual(&uv);
        paired += f.iter().zip(&g).map(|(a, b)| a * b).sum::<f64>();
    }
    let objective = -w.dot(u);
    let weighed = -(0..6).map(|i| (r[i] + w[i]) * u[i]).sum::<f64>();
    let slack = SOAK_TOL * objective.abs();
    paired <= d.s + slack && weighed >= objective - d.s - slack
}

/// The l1lp method on `backend` (or the raw HiGHS comparator), lent the exact problem's proof.
fn linearized_backend(backend: &str, g: &Grasp) -> Result<Box<dyn Distributor>, String> {
    let built = match backend {
        #[cfg(feature = "highs")]
        "highs-raw" => Some(Ok(
            Box::new(sfc_l1lp::HighsRaw::new(g.clone())) as Box<dyn Distributor>
        )),
        _ => sfc_l1lp::backend(backend, g.clone()),
    };
    match built {
        Some(Ok(b)) => Ok(Box::new(ExactProof::new(b, g.clone()))),
        Some(Err(e)) => Err(format!("{backend} not built: {e}")),
        None => Err(format!("{backend} is not compiled in")),
    }
}

/// One hard case through polar and the l1lp `backend` (both lent the exact problem's proof), and
/// the exact solver for its statuses on the same wrenches.
fn one(seed: u64, backend: &str) -> SoakReport {
    match hard::case(seed) {
        Ok(case) => linearized_case(
            seed,
            &format!("{:?}", case.family),
            &case.contacts,
            case.lin,
            &case.wrenches,
            backend,
        ),
        Err(e) => {
            let mut report = SoakReport {
                cases: 1,
                ..SoakReport::default()
            };
            report.not_run(
                seed,
                &format!("{:?}", family_of(seed)),
                format!("case not built: {e}"),
            );
            report
        }
    }
}

/// One grasp (`seed`, described by `label`) through polar and the l1lp `backend`, each lent the
/// exact problem's proof, with the exact solver's statuses on the same wrenches.
fn linearized_case(
    seed: u64,
    label: &str,
    contacts: &[Contact],
    lin: Linearization,
    wrenches: &[Wrench],
    backend: &str,
) -> SoakReport {
    let mut report = SoakReport {
        cases: 1,
        ..SoakReport::default()
    };
    let g = match Grasp::new(contacts.to_vec(), lin) {
        Ok(g) => g,
        Err(e) => {
            report.not_run(seed, label, format!("grasp not built: {e}"));
            return report;
        }
    };
    let mut lp = match linearized_backend(backend, &g) {
        Ok(lp) => lp,
        Err(e) => {
            report.not_run(seed, label, e);
            return report;
        }
    };
    let mut polar = ExactProof::new(Polar::new(g.clone()), g.clone());
    let mut exact = sfc_socp::Native::new(contacts.to_vec());
    for (i, w) in wrenches.iter().enumerate() {
        let rp = polar.distribute(w);
        let kappa = polar.method().condition();
        let rl = lp.distribute(w);
        for r in [&rp, &rl] {
            report.uncertified += u64::from(refused(r, |u| {
                sfc_core::certifies_infeasible_linearized(&g, w, u).is_err()
            }));
        }
        report.count("polar", status(contacts, w, &rp));
        report.count(lp.name(), status(contacts, w, &rl));
        report.count("socp", status(contacts, w, &exact.distribute(w)));
        let comparison = compare_linearized(contacts, w, &rp, &rl, kappa, backend);
        report.record(seed, label, i, comparison);
    }
    report
}

/// The agreement suite (`sfc_scenarios::suite`: the flask in both soft models, `random`
/// seeded random grasps, the rings) through polar and `backend`, as [`run`] runs the hard
/// cases; a case's `seed` is its index in the suite.
pub fn run_suite(random: u64, backend: &str, progress: &dyn Progress) -> SoakReport {
    let mut cases = sfc_scenarios::suite::flask_cases();
    cases.extend(sfc_scenarios::suite::random_cases(random));
    cases.extend(sfc_scenarios::suite::ring_cases());
    progress.stage(
        &format!("soak: the agreement suite through polar and l1lp-{backend}"),
        cases.len() as u64,
    );
    let parts: Vec<SoakReport> = cases
        .par_iter()
        .enumerate()
        .map(|(i, c)| {
            let part = match Linearization::new(c.j, c.k) {
                Ok(lin) => {
                    linearized_case(i as u64, &c.label, &c.contacts, lin, &c.wrenches, backend)
                }
                Err(e) => {
                    let mut r = SoakReport::default();
                    r.not_run(i as u64, &c.label, format!("linearization: {e}"));
                    r
                }
            };
            progress.tick();
            part
        })
        .collect();
    let mut report = SoakReport::default();
    for p in parts {
        report.merge(p);
    }
    report
}

/// Runs seeds `first..first + cases` through polar and `backend`.
pub fn run(first: u64, cases: u64, backend: &str, progress: &dyn Progress) -> SoakReport {
    progress.stage(&format!("soak: polar against l1lp-{backend}"), cases);
    run_with(first, cases, progress, &|seed| one(seed, backend))
}

/// Runs seeds `first..first + cases` through the exact problem's native backend and clarabel.
pub fn run_exact(first: u64, cases: u64, progress: &dyn Progress) -> SoakReport {
    progress.stage("soak: socp native against clarabel", cases);
    run_with(first, cases, progress, &one_exact)
}

fn run_with(
    first: u64,
    cases: u64,
    progress: &dyn Progress,
    one: &(dyn Fn(u64) -> SoakReport + Sync),
) -> SoakReport {
    let chunk = 256u64;
    let starts: Vec<u64> = (0..cases.div_ceil(chunk))
        .map(|c| first + c * chunk)
        .collect();
    let parts: Vec<SoakReport> = starts
        .par_iter()
        .map(|&s| {
            let end = (s + chunk).min(first + cases);
            let mut acc = SoakReport::default();
            for seed in s..end {
                acc.merge(one(seed));
                progress.tick();
            }
            acc
        })
        .collect();
    let mut report = SoakReport::default();
    for p in parts {
        report.merge(p);
    }
    report.undecided.sort_by_key(|d| (d.seed, d.wrench));
    report.disagreements.sort_by_key(|d| (d.seed, d.wrench));
    report
}
