//! The seeded soak: many hard cases ([`sfc_scenarios::hard`]) through the polar method and one
//! l1lp backend ([`run`]), or through the exact problem's two backends, native and clarabel
//! ([`run_exact`]), counting every disagreement (status or `s`) and every answer that fails
//! `verify`. Cases run in parallel; each case depends only on its seed.

use crate::Progress;
use rayon::prelude::*;
use sfc_core::{DistributeError, Distribution, Distributor, Grasp, Tolerance, verify};
use sfc_polar::Polar;
use sfc_scenarios::hard::{self, Family};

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
    /// The case's seed (`sfc_scenarios::hard::case(seed)` rebuilds it).
    pub seed: u64,
    /// Which wrench of the case.
    pub wrench: usize,
    /// The family.
    pub family: Family,
    /// What went wrong.
    pub detail: String,
}

/// What the soak found.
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
    /// Answers "cannot be balanced" that came without a certificate `sfc_core` accepts
    /// ([`sfc_core::certifies_infeasible_linearized`], or [`sfc_core::certifies_infeasible`] for
    /// the exact cones), summed over both methods.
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
    /// Wrenches that neither method answers (each gives an error: no verified optimum and no
    /// accepted certificate), with both errors. Not disagreements: neither says anything the
    /// other contradicts; listed so that they are seen.
    pub undecided: Vec<Disagreement>,
    /// Everything else.
    pub disagreements: Vec<Disagreement>,
}

/// An answer as the soak counts it: `Some(s)` for forces that pass `verify`, `None` for
/// "cannot be balanced" (counted in `uncertified` unless `proven`: a certificate that
/// `sfc_core` accepts came with it), else why not.
fn judge(
    contacts: &[sfc_core::Contact],
    w: &sfc_core::Wrench,
    r: &Result<Distribution, DistributeError>,
    proven: bool,
    uncertified: &mut u64,
) -> Result<Option<f64>, String> {
    match r {
        Ok(d) => verify(contacts, w, d, Tolerance::uniform(SOAK_TOL))
            .map(|_| Some(d.s))
            .map_err(|e| format!("answer fails verify: {e}")),
        Err(DistributeError::Infeasible) => {
            if !proven {
                *uncertified += 1;
            }
            Ok(None)
        }
        Err(e) => Err(format!("error: {e}")),
    }
}

/// What one case contributes to the report.
#[derive(Default)]
struct Part {
    n: u64,
    opt: u64,
    inf: u64,
    conditioned: u64,
    kappa_max: f64,
    certified: u64,
    clarabel_wrong: u64,
    refuted: u64,
    undecided: Vec<Disagreement>,
    uncertified: u64,
    false_infeasible: u64,
    false_feasible: u64,
    apart: u64,
    out: Vec<Disagreement>,
}

impl Part {
    fn merge(&mut self, p: Part) {
        self.n += p.n;
        self.opt += p.opt;
        self.inf += p.inf;
        self.conditioned += p.conditioned;
        self.kappa_max = self.kappa_max.max(p.kappa_max);
        self.certified += p.certified;
        self.clarabel_wrong += p.clarabel_wrong;
        self.refuted += p.refuted;
        self.undecided.extend(p.undecided);
        self.uncertified += p.uncertified;
        self.false_infeasible += p.false_infeasible;
        self.false_feasible += p.false_feasible;
        self.apart += p.apart;
        self.out.extend(p.out);
    }
}

/// The case of `seed`, or the part that says why there is none.
fn case_of(seed: u64) -> Result<hard::HardCase, Box<Part>> {
    hard::case(seed).map_err(|e| {
        Box::new(Part {
            out: vec![Disagreement {
                seed,
                wrench: 0,
                family: Family::ALL[(seed % 5) as usize],
                detail: format!("case not built: {e}"),
            }],
            ..Part::default()
        })
    })
}

/// One hard case through the native exact solver and clarabel (at `1e-12`).
fn one_exact(seed: u64) -> Part {
    let case = match case_of(seed) {
        Ok(c) => c,
        Err(p) => return *p,
    };
    let mut part = Part::default();
    let mut native = sfc_socp::Native::new(case.contacts.clone());
    let mut clarabel = match sfc_socp::Clarabel::with_tolerance(case.contacts.clone(), 1e-12) {
        Ok(c) => c,
        Err(e) => {
            part.out.push(Disagreement {
                seed,
                wrench: 0,
                family: case.family,
                detail: format!("clarabel not built: {e}"),
            });
            return part;
        }
    };
    for (i, w) in case.wrenches.iter().enumerate() {
        part.n += 1;
        let n = native.distribute(w);
        let c = clarabel.distribute(w);
        let mut push = |detail: String| {
            part.out.push(Disagreement {
                seed,
                wrench: i,
                family: case.family,
                detail,
            })
        };
        let exact = |u: Option<sfc_core::Wrench>| {
            u.is_some_and(|u| sfc_core::certifies_infeasible(&case.contacts, w, &u).is_ok())
        };
        let (pn, pc) = (exact(native.certificate()), exact(clarabel.certificate()));
        let (jn, jc) = (
            judge(&case.contacts, w, &n, pn, &mut part.uncertified),
            judge(&case.contacts, w, &c, pc, &mut part.uncertified),
        );
        match (jn, jc) {
            (Ok(Some(a)), Ok(Some(b))) => {
                if (a - b).abs() <= SOAK_TOL * a.abs().max(b.abs()) {
                    part.opt += 1;
                } else if native
                    .bounds()
                    .is_some_and(|(lower, upper)| b < lower || b > upper)
                {
                    part.opt += 1;
                    part.certified += 1;
                } else {
                    push(format!("s differs: native {a:e}, clarabel {b:e}"));
                }
            }
            (Ok(None), Ok(None)) => part.inf += 1,
            // Clarabel off, native certified: an optimum (verified, with its dual bound), or
            // "cannot be balanced" by a certificate the core accepts, with clarabel's forces at
            // or beyond the amplification limit that certificate proves.
            (Ok(Some(_)), _) if native.bounds().is_some() => part.clarabel_wrong += 1,
            (Ok(None), b)
                if native.certificate().is_some_and(|u| {
                    sfc_core::certifies_infeasible(&case.contacts, w, &u).is_ok()
                }) && matches!(b, Err(_) | Ok(Some(_))) =>
            {
                let limit = sfc_core::MAX_AMPLIFICATION * sfc_core::wrench_size(&case.contacts, w);
                match (b, &c, native.certificate()) {
                    (Ok(Some(s)), Ok(d), Some(u)) if s < limit * (1.0 - SOAK_TOL) => {
                        if weighs_residual_at_limit(&case.contacts, w, d, &u) {
                            part.refuted += 1;
                            part.clarabel_wrong += 1;
                        } else {
                            push(format!(
                                "native infeasible, clarabel {s:e} below the limit {limit:e}"
                            ));
                        }
                    }
                    _ => part.clarabel_wrong += 1,
                }
            }
            (Err(a), Err(b)) => part.undecided.push(Disagreement {
                seed,
                wrench: i,
                family: case.family,
                detail: format!("native {a}; clarabel {b}"),
            }),
            (a, b) => push(format!("native {a:?}, clarabel {b:?}")),
        }
    }
    part
}

/// Whether the certificate `u` (accepted: `-w^T u` at the amplification limit) refutes the
/// distribution `d` that balances `w` only to `verify`'s tolerance: its residual
/// `r = sum_i G_i f_i + w` carries, weighed by `u`, what `d`'s `s` lacks of `-w^T u`
/// (`-r^T u >= -w^T u - s`, to a relative `SOAK_TOL` of `-w^T u`), the forces' own pairing with
/// `u` staying within `s` (`sum_i f_i^T (G_i^T u) <= s`, as the cones promise).
fn weighs_residual_at_limit(
    contacts: &[sfc_core::Contact],
    w: &sfc_core::Wrench,
    d: &Distribution,
    u: &sfc_core::Wrench,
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

fn one(seed: u64, backend: &str) -> Part {
    let mut out = Vec::new();
    let (mut n, mut opt, mut inf, mut conditioned, mut kappa_max) = (0, 0, 0, 0, 0.0_f64);
    let mut uncertified = 0;
    let case = match hard::case(seed) {
        Ok(c) => c,
        Err(e) => {
            out.push(Disagreement {
                seed,
                wrench: 0,
                family: Family::ALL[(seed % 5) as usize],
                detail: format!("case not built: {e}"),
            });
            return Part {
                out,
                ..Part::default()
            };
        }
    };
    let mut push = |wrench: usize, detail: String| {
        out.push(Disagreement {
            seed,
            wrench,
            family: case.family,
            detail,
        })
    };
    let g = match Grasp::new(case.contacts.clone(), case.lin) {
        Ok(g) => g,
        Err(e) => {
            push(0, format!("grasp not built: {e}"));
            return Part {
                out,
                ..Part::default()
            };
        }
    };
    let mut polar = Polar::new(g.clone());
    let (mut false_infeasible, mut false_feasible, mut apart) = (0, 0, 0);
    let mut undecided = Vec::new();
    let built = match backend {
        #[cfg(feature = "highs")]
        "highs-raw" => Some(Ok(
            Box::new(sfc_l1lp::HighsRaw::new(g.clone())) as Box<dyn Distributor>
        )),
        _ => sfc_l1lp::backend(backend, g.clone()),
    };
    let mut lp: Box<dyn Distributor> = match built {
        Some(Ok(b)) => b,
        Some(Err(e)) => {
            push(0, format!("{backend} not built: {e}"));
            return Part {
                out,
                ..Part::default()
            };
        }
        None => {
            push(0, format!("{backend} is not compiled in"));
            return Part {
                out,
                ..Part::default()
            };
        }
    };
    for (i, w) in case.wrenches.iter().enumerate() {
        n += 1;
        let linearized = |u: Option<sfc_core::Wrench>| {
            u.is_some_and(|u| sfc_core::certifies_infeasible_linearized(&g, w, &u).is_ok())
        };
        let rp = polar.distribute(w);
        let p = judge(
            g.contacts(),
            w,
            &rp,
            linearized(polar.certificate()),
            &mut uncertified,
        );
        let kappa = polar.condition();
        let rl = lp.distribute(w);
        let l = judge(
            g.contacts(),
            w,
            &rl,
            linearized(lp.certificate()),
            &mut uncertified,
        );
        match (p, l) {
            (Ok(Some(a)), Ok(Some(b))) => {
                let scale = a.abs().max(b.abs());
                kappa_max = kappa_max.max(kappa);
                if (a - b).abs() <= SOAK_TOL * scale || a == b {
                    opt += 1;
                } else if (a - b).abs() <= (SOAK_TOL + kappa * FEASIBILITY) * scale {
                    opt += 1;
                    conditioned += 1;
                } else {
                    apart += 1;
                    push(
                        i,
                        format!("s differs: polar {a:e}, {backend} {b:e} (kappa {kappa:e})"),
                    );
                }
            }
            (Ok(None), Ok(None)) => inf += 1,
            (Err(a), Err(b)) => undecided.push(Disagreement {
                seed,
                wrench: i,
                family: case.family,
                detail: format!("polar {a}; {backend} {b}"),
            }),
            (p, l) => {
                match (&p, &l) {
                    (Ok(None), Ok(Some(_))) => false_infeasible += 1,
                    (Ok(Some(_)), Ok(None)) => false_feasible += 1,
                    _ => {}
                }
                push(i, format!("polar {p:?}, {backend} {l:?}"))
            }
        }
    }
    Part {
        n,
        opt,
        inf,
        conditioned,
        kappa_max,
        certified: 0,
        clarabel_wrong: 0,
        refuted: 0,
        undecided,
        uncertified,
        false_infeasible,
        false_feasible,
        apart,
        out,
    }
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
    one: &(dyn Fn(u64) -> Part + Sync),
) -> SoakReport {
    let chunk = 256u64;
    let starts: Vec<u64> = (0..cases.div_ceil(chunk))
        .map(|c| first + c * chunk)
        .collect();
    let parts: Vec<Part> = starts
        .par_iter()
        .map(|&s| {
            let end = (s + chunk).min(first + cases);
            let mut acc = Part::default();
            for seed in s..end {
                acc.merge(one(seed));
                progress.tick();
            }
            acc
        })
        .collect();
    let mut report = SoakReport {
        cases,
        ..SoakReport::default()
    };
    let mut all = Part::default();
    for p in parts {
        all.merge(p);
    }
    report.wrenches = all.n;
    report.optimal = all.opt;
    report.infeasible = all.inf;
    report.conditioned = all.conditioned;
    report.kappa_max = all.kappa_max;
    report.certified = all.certified;
    report.clarabel_wrong = all.clarabel_wrong;
    report.refuted = all.refuted;
    report.undecided = all.undecided;
    report.undecided.sort_by_key(|d| (d.seed, d.wrench));
    report.uncertified = all.uncertified;
    report.false_infeasible = all.false_infeasible;
    report.false_feasible = all.false_feasible;
    report.apart = all.apart;
    report.disagreements = all.out;
    report.disagreements.sort_by_key(|d| (d.seed, d.wrench));
    report
}
