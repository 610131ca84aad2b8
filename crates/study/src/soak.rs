//! The seeded soak of issue 7: many hard cases ([`sfc_scenarios::hard`]) through the polar method
//! and one l1lp backend, counting every disagreement (status or `s`) and every answer that fails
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
    /// Everything else.
    pub disagreements: Vec<Disagreement>,
}

fn judge(
    g: &Grasp,
    w: &sfc_core::Wrench,
    r: &Result<Distribution, DistributeError>,
) -> Result<Option<f64>, String> {
    match r {
        Ok(d) => verify(g.contacts(), w, d, Tolerance::uniform(SOAK_TOL))
            .map(|_| Some(d.s))
            .map_err(|e| format!("answer fails verify: {e}")),
        Err(DistributeError::Infeasible) => Ok(None),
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
    out: Vec<Disagreement>,
}

impl Part {
    fn merge(&mut self, p: Part) {
        self.n += p.n;
        self.opt += p.opt;
        self.inf += p.inf;
        self.conditioned += p.conditioned;
        self.kappa_max = self.kappa_max.max(p.kappa_max);
        self.out.extend(p.out);
    }
}

fn one(seed: u64, backend: &str) -> Part {
    let mut out = Vec::new();
    let (mut n, mut opt, mut inf, mut conditioned, mut kappa_max) = (0, 0, 0, 0, 0.0_f64);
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
    let mut lp: Box<dyn Distributor> = match sfc_l1lp::backend(backend, g.clone()) {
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
        let p = judge(&g, w, &polar.distribute(w));
        let kappa = polar.condition();
        let l = judge(&g, w, &lp.distribute(w));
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
                    push(
                        i,
                        format!("s differs: polar {a:e}, {backend} {b:e} (kappa {kappa:e})"),
                    );
                }
            }
            (Ok(None), Ok(None)) => inf += 1,
            (p, l) => push(i, format!("polar {p:?}, {backend} {l:?}")),
        }
    }
    Part {
        n,
        opt,
        inf,
        conditioned,
        kappa_max,
        out,
    }
}

/// Runs seeds `first..first + cases` through polar and `backend`.
pub fn run(first: u64, cases: u64, backend: &str, progress: &dyn Progress) -> SoakReport {
    progress.stage(&format!("soak: polar against l1lp-{backend}"), cases);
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
                acc.merge(one(seed, backend));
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
    report.disagreements = all.out;
    report.disagreements.sort_by_key(|d| (d.seed, d.wrench));
    report
}
