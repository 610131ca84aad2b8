//! `cargo xtask`: workspace tasks.
//!
//! - `reproduce [--quick] [--out DIR]`: runs the study (`sfc-study`), writes every CSV, chart and
//!   `README.md` of reports/ (`sfc-report`), with a progress bar.
//! - `check-reports DIR`: checks that every file `reproduce` writes is there and parses (CI).
//! - `soak [--cases N] [--first S] [--backend B | --exact]`: seeded hard cases through polar and one l1lp
//!   backend (`highs-raw`, with the feature `highs`: HiGHS on the raw rows, sharing none of the
//!   project's reductions); reports every disagreement, fails if there is one.

mod check;

use clap::{Parser, Subcommand};
use sfc_report::progress::Bar;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser)]
#[command(name = "cargo xtask", about = "Workspace tasks of sfc")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Regenerates reports/: the (J, K) sweep, the scaling study, the flask forces, the charts and
    /// reports/README.md.
    Reproduce {
        /// A small grid for CI (well under a minute).
        #[arg(long)]
        quick: bool,
        /// Where to write (default: reports/ at the workspace root).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Checks that every file of a reports folder is there and parses.
    CheckReports {
        /// The folder.
        dir: PathBuf,
    },
    /// Seeded hard grasps and wrenches through polar and an l1lp backend; counts disagreements.
    Soak {
        /// Cases (grasps, each with 3 or 4 wrenches).
        #[arg(long, default_value_t = 100_000)]
        cases: u64,
        /// The first seed.
        #[arg(long, default_value_t = 0)]
        first: u64,
        /// The l1lp backend to compare with (`highs-raw` with the feature `highs`: the
        /// independent comparator, HiGHS on the raw rows).
        #[arg(long, default_value = "microlp")]
        backend: String,
        /// Compare the exact problem's two backends (native against clarabel) instead.
        #[arg(long)]
        exact: bool,
        /// Run the agreement suite (the flask cases, 1050 seeded random grasps, the rings)
        /// through polar and the backend instead of the hard cases.
        #[arg(long, conflicts_with = "exact")]
        suite: bool,
    },
}

fn workspace_root() -> PathBuf {
    // xtask/ is one level below the root.
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.task {
        Task::Reproduce { quick, out } => {
            let default = out.is_none();
            let dir = out.unwrap_or_else(|| workspace_root().join("reports"));
            match reproduce(quick, &dir, default) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("xtask reproduce: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Task::Soak {
            cases,
            first,
            backend,
            exact,
            suite,
        } => {
            let progress = Bar::new();
            let started = Instant::now();
            let r = if exact {
                sfc_study::soak::run_exact(first, cases, &progress)
            } else if suite {
                sfc_study::soak::run_suite(1050, &backend, &progress)
            } else {
                sfc_study::soak::run(first, cases, &backend, &progress)
            };
            progress.finish();
            if exact {
                println!(
                    "soak --exact: seeds {first}..{}: {} cases, {} wrenches through socp native and \
                     clarabel (tolerance 1e-12) in {:.0} s: {} optimal and equal (relative {:e}), of \
                     them {} where clarabel lies outside native's certified interval, {} infeasible \
                     for both, {} where clarabel is wrong or gives no answer and native's answer is \
                     certified (of them {} where clarabel's forces balance only up to a residual \
                     that native's certificate weighs at the limit), {} that neither backend \
                     answers (listed below as undecided), {} disagreements (of them {} optima of \
                     native below the rigorous lower bound of the two backends' dual points); {} \
                     optima of clarabel below that bound; {} infeasible answers without an \
                     accepted certificate",
                    first + cases,
                    r.cases,
                    r.wrenches,
                    started.elapsed().as_secs_f64(),
                    r.optimal,
                    sfc_study::soak::SOAK_TOL,
                    r.certified,
                    r.infeasible,
                    r.clarabel_wrong,
                    r.refuted,
                    r.undecided.len(),
                    r.disagreements.len(),
                    r.below,
                    r.clarabel_below,
                    r.uncertified
                );
            } else {
                let what = if suite {
                    "the agreement suite".to_string()
                } else {
                    format!("seeds {first}..{}", first + cases)
                };
                println!(
                    "soak: {what}: {} cases, {} wrenches through polar and l1lp-{backend} in {:.0} s: \
                 {} optimal and equal (relative {:e}, or {:e} kappa where ill-conditioned: {} wrenches, \
                 kappa up to {:.1e}), {} infeasible for both, {} that neither answers (listed below \
                 as undecided), {} disagreements ({} false infeasibles, \
                 {} false feasibles, {} values apart, taking {backend} as the judge); {} infeasible \
                 answers without an accepted certificate",
                    r.cases,
                    r.wrenches,
                    started.elapsed().as_secs_f64(),
                    r.optimal,
                    sfc_study::soak::SOAK_TOL,
                    sfc_study::soak::FEASIBILITY,
                    r.conditioned,
                    r.kappa_max,
                    r.infeasible,
                    r.undecided.len(),
                    r.disagreements.len(),
                    r.false_infeasible,
                    r.false_feasible,
                    r.apart,
                    r.uncertified
                );
            }
            for (method, c) in &r.status {
                println!(
                    "  {method}: {} optimal, {} infeasible, {} unproven, {} failed",
                    c.optimal, c.infeasible, c.unproven, c.failed
                );
            }
            for d in r.undecided.iter().take(50) {
                println!(
                    "  undecided: seed {} ({}) wrench {}: {}",
                    d.seed, d.case, d.wrench, d.detail
                );
            }
            for d in r.disagreements.iter().take(50) {
                println!(
                    "  seed {} ({}) wrench {}: {}",
                    d.seed, d.case, d.wrench, d.detail
                );
            }
            if r.disagreements.is_empty() {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Task::CheckReports { dir } => match check::check(&dir) {
            Ok(summary) => {
                println!("{summary}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("xtask check-reports: {e}");
                ExitCode::FAILURE
            }
        },
    }
}

/// The markers around README.md's headline table, which `reproduce` rewrites when it writes
/// the committed reports/.
const HEADLINE: (&str, &str) = ("<!-- headline:start -->", "<!-- headline:end -->");

fn update_headline(table: &str) -> Result<PathBuf, String> {
    let path = workspace_root().join("README.md");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (Some(a), Some(b)) = (text.find(HEADLINE.0), text.find(HEADLINE.1)) else {
        return Err(format!("{}: no headline markers", path.display()));
    };
    if b < a {
        return Err(format!("{}: headline markers out of order", path.display()));
    }
    let new = format!("{}{}\n{table}{}", &text[..a], HEADLINE.0, &text[b..]);
    std::fs::write(&path, new).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

fn reproduce(quick: bool, dir: &std::path::Path, committed: bool) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let config = if quick {
        sfc_study::Config::quick()
    } else {
        sfc_study::Config::full()
    };
    let progress = Bar::new();
    let study = sfc_study::run(&config, &progress);
    progress.finish();
    let elapsed = progress.elapsed();
    let features = if cfg!(feature = "highs") {
        " --features highs"
    } else {
        ""
    };
    let q = if quick { " --quick" } else { "" };
    let prov = sfc_report::Provenance {
        command: format!("cargo run --release -p xtask{features} -- reproduce{q}"),
        note: Some(format!(
            "(`cargo xtask reproduce{q}` is the same without HiGHS, which needs cmake and libclang-dev.)"
        )),
        revision: git_revision(),
        quick,
        elapsed,
    };
    let mut files = sfc_report::write_reports(&study, dir, &prov).map_err(|e| e.to_string())?;
    if committed && !quick {
        files.push(update_headline(&sfc_report::findings::headline(&study))?);
    }
    for f in &files {
        eprintln!("wrote {}", f.display());
    }
    eprintln!("study took {:.1} s", elapsed.as_secs_f64());
    Ok(())
}

/// The workspace's git revision, short.
fn git_revision() -> Option<String> {
    std::process::Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(workspace_root())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
}
