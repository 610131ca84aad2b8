//! `sfc`: the command line (a contract: users' scripts rely on its flags and outputs). Every
//! subcommand prints JSON on stdout;
//! errors go to stderr as one line naming the field or flag, with exit status 2 for bad input and
//! 1 for an internal failure.
//!
//! The whole command line is [`run`]: arguments and standard input in, exit status and the two
//! output streams out, with no process-global state, so that the binary, the tests and the fuzz
//! target all go through the same code.

use clap::{Parser, Subcommand, ValueEnum};
use serde_json::{Value, json};
use sfc_core::{DistributeError, Distributor, Grasp, Linearization, Model};
use sfc_polar::{Polar, Step4, force_closure};
use sfc_scenarios::{Scenario, flask};
use std::io::Read;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "sfc",
    version,
    about = "Soft finger contact: linearized force distribution"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args, Clone, Copy)]
struct LinArgs {
    /// Points per latitude ring (J >= 3).
    #[arg(long, default_value_t = 10, allow_negative_numbers = true)]
    j: usize,
    /// Rings from equator to pole (K >= 1); soft-elliptic contacts only, soft-linear uses K = 1.
    #[arg(long, default_value_t = 2, allow_negative_numbers = true)]
    k: usize,
}

#[derive(Subcommand)]
enum Command {
    /// The linearized grasp: each contact's model, edges and grasp matrix, and W.
    Inspect {
        /// Scenario file (JSON), or `-` for standard input.
        file: String,
        #[command(flatten)]
        lin: LinArgs,
    },
    /// Whether the linearized grasp is force-closure (principle (ii)), with its margins.
    Closure {
        /// Scenario file (JSON), or `-` for standard input.
        file: String,
        #[command(flatten)]
        lin: LinArgs,
    },
    /// The least-s contact forces for every wrench of the file.
    Solve {
        /// Scenario file (JSON), or `-` for standard input.
        file: String,
        /// The method.
        #[arg(long, value_enum)]
        method: Method,
        /// The method's solver backend: for l1lp microlp (default), clarabel, highs (with the
        /// cargo feature `highs`); for socp native (default, the structure-exploiting interior
        /// point) or clarabel.
        #[arg(long)]
        backend: Option<String>,
        #[command(flatten)]
        lin: LinArgs,
        /// Step 4 of the polar method: corrected (default) or as the paper writes eq. (20).
        #[arg(long, value_enum, default_value_t = Step4Arg::Corrected)]
        step4: Step4Arg,
        /// Print counts, the sum of s and timing instead of every point.
        #[arg(long)]
        summary: bool,
        /// With the polar method: also solve on the circumscribed cones, and give each point
        /// `s_lower` (a lower bound on the exact least s) and `gap` (`s / s_lower - 1`, a bound on
        /// the relative excess over the exact optimum), no SOCP needed.
        #[arg(long)]
        bracket: bool,
    },
    /// The cheapest (J, K) whose certified gap (or, with --exact, true excess over the SOCP) is
    /// at most the tolerance on every wrench of the file. Cells are tried in order of primitive
    /// wrenches (ties by measured time), J <= 128, K <= 12, at most 1024 edges per contact.
    Recommend {
        /// Scenario file (JSON), or `-` for standard input.
        file: String,
        /// The largest relative gap accepted, e.g. 0.01 for 1%.
        #[arg(long, allow_negative_numbers = true)]
        tolerance: f64,
        /// Judge by the true excess over the exact SOCP instead of the certified gap.
        #[arg(long)]
        exact: bool,
        /// Largest J of the grid.
        #[arg(long = "j-max", default_value_t = 128, allow_negative_numbers = true)]
        j_max: usize,
        /// Largest K of the grid (soft-elliptic contacts only).
        #[arg(long = "k-max", default_value_t = 12, allow_negative_numbers = true)]
        k_max: usize,
        /// Most edges of one contact in a cell of the grid.
        #[arg(
            long = "max-edges",
            default_value_t = 1024,
            allow_negative_numbers = true
        )]
        max_edges: usize,
    },
    /// Scenario files of the paper's example.
    #[command(subcommand)]
    Scenario(ScenarioCommand),
}

#[derive(Subcommand)]
enum ScenarioCommand {
    /// The whirling flask of section 4: t from 0 to 3 s inclusive.
    Flask {
        /// Trajectory points (at least 1).
        #[arg(long, default_value_t = 301, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
        points: u64,
        /// The fingers' model.
        #[arg(long, value_enum, default_value_t = FlaskModel::SoftLinear)]
        model: FlaskModel,
        /// Coulomb friction.
        #[arg(long, default_value_t = 0.2, allow_negative_numbers = true)]
        mu: f64,
        /// Spin friction (mm).
        #[arg(long = "mu-s", default_value_t = 0.4, allow_negative_numbers = true)]
        mu_s: f64,
    },
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Method {
    /// The paper's polar LP (steps 1-5).
    Polar,
    /// The direct 1-norm LP on a general LP solver.
    L1lp,
    /// The exact second-order-cone program.
    Socp,
}

#[derive(Clone, Copy, ValueEnum)]
enum Step4Arg {
    Corrected,
    Paper,
}

#[derive(Clone, Copy, ValueEnum)]
enum FlaskModel {
    SoftLinear,
    SoftElliptic,
}

/// A failure: exit status 2 for the user's input, 1 for ours.
enum Failure {
    Input(String),
    Internal(String),
}

fn input(msg: impl Into<String>) -> Failure {
    Failure::Input(msg.into())
}

fn load(file: &str, stdin: &mut dyn Read) -> Result<Scenario, Failure> {
    let text = if file == "-" {
        let mut s = String::new();
        stdin
            .read_to_string(&mut s)
            .map_err(|e| input(format!("<stdin>: {e}")))?;
        s
    } else {
        std::fs::read_to_string(file).map_err(|e| input(format!("{file}: {e}")))?
    };
    Scenario::from_json(&text).map_err(|e| input(format!("{file}: {e}")))
}

fn linearization(lin: LinArgs) -> Result<Linearization, Failure> {
    Linearization::new(lin.j, lin.k).map_err(|e| {
        let flag = match e {
            sfc_core::CoreError::InvalidJ(_) => "--j",
            sfc_core::CoreError::InvalidK(_) => "--k",
            _ => "--j, --k",
        };
        input(format!("{flag}: {e}"))
    })
}

fn grasp(s: &Scenario, lin: Linearization) -> Result<Grasp, Failure> {
    Grasp::new(s.contacts.clone(), lin).map_err(|e| input(format!("contacts: {e}")))
}

fn inspect(file: &str, stdin: &mut dyn Read, lin: LinArgs) -> Result<Value, Failure> {
    let s = load(file, stdin)?;
    let g = grasp(&s, linearization(lin)?)?;
    let contacts: Vec<Value> = g
        .contacts()
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let gm = c.grasp_matrix();
            let dim = c.model().dim();
            let rows: Vec<Vec<f64>> = (0..6)
                .map(|r| (0..dim).map(|k| gm[(r, k)]).collect())
                .collect();
            json!({
                "model": c.model().name(),
                "mu": c.model().mu(),
                "mu_s": c.model().mu_s(),
                "position": c.position().as_slice(),
                "normal": c.normal().as_slice(),
                "o": c.o().as_slice(),
                "t": c.t().as_slice(),
                "edges": g.columns_of(i).len(),
                "grasp_matrix": rows,
            })
        })
        .collect();
    Ok(json!({
        "name": s.name,
        "j": g.linearization().j(),
        "k": g.linearization().k(),
        "contacts": contacts,
        "primitive_wrenches": g.len(),
        "W": g.columns(),
    }))
}

fn closure(file: &str, stdin: &mut dyn Read, lin: LinArgs) -> Result<Value, Failure> {
    let s = load(file, stdin)?;
    let g = grasp(&s, linearization(lin)?)?;
    let c = force_closure(&g).map_err(|e| Failure::Internal(format!("closure test: {e}")))?;
    let directions: Vec<Value> = c
        .directions
        .iter()
        .map(|(z, p)| json!({ "wrench": z, "s": p }))
        .collect();
    Ok(json!({
        "force_closure": c.force_closure,
        "primitive_wrenches": c.primitive_wrenches,
        "j": lin.j,
        "k": lin.k,
        "force_margin": c.force_margin,
        "moment_margin": c.moment_margin,
        "directions": directions,
    }))
}

struct SolveArgs {
    method: Method,
    backend: Option<String>,
    lin: LinArgs,
    step4: Step4Arg,
    summary: bool,
    bracket: bool,
}

fn method_for(g: Grasp, a: &SolveArgs) -> Result<Box<dyn Distributor>, Failure> {
    match a.method {
        Method::Polar => {
            if let Some(b) = &a.backend {
                return Err(input(format!(
                    "--backend: the polar method has no backends (got `{b}`)"
                )));
            }
            let step4 = match a.step4 {
                Step4Arg::Corrected => Step4::Corrected,
                Step4Arg::Paper => Step4::Paper,
            };
            Ok(Box::new(Polar::new(g).step4(step4)))
        }
        Method::L1lp => {
            let name = a.backend.as_deref().unwrap_or("microlp");
            match sfc_l1lp::backend(name, g) {
                Some(Ok(m)) => Ok(m),
                Some(Err(e)) => Err(Failure::Internal(format!("l1lp-{name}: {e}"))),
                None => {
                    let known = if name == "highs" {
                        " (HiGHS is behind the cargo feature `highs`: rebuild with --features highs)"
                    } else {
                        ""
                    };
                    Err(input(format!(
                        "--backend: `{name}` is not compiled in; available: {}{known}",
                        sfc_l1lp::BACKENDS.join(", ")
                    )))
                }
            }
        }
        Method::Socp => {
            let name = a.backend.as_deref().unwrap_or(sfc_socp::BACKENDS[0]);
            match sfc_socp::backend(name, g.contacts().to_vec()) {
                Some(Ok(m)) => Ok(m),
                Some(Err(e)) => Err(Failure::Internal(format!("socp-{name}: {e}"))),
                None => Err(input(format!(
                    "--backend: `{name}` is not a backend of the socp method; available: {}",
                    sfc_socp::BACKENDS.join(", ")
                ))),
            }
        }
    }
}

fn solve(file: &str, stdin: &mut dyn Read, a: SolveArgs) -> Result<Value, Failure> {
    if a.bracket && a.method != Method::Polar {
        return Err(input(
            "--bracket: the certified gap comes from the polar method (use --method polar)",
        ));
    }
    let s = load(file, stdin)?;
    let lin = linearization(a.lin)?;
    let g = grasp(&s, lin)?;
    let mut method = method_for(g, &a)?;
    // The circumscribed cones' polar method, for s_lower.
    let mut outer = if a.bracket {
        Some(Polar::new(grasp(&s, lin.circumscribed())?))
    } else {
        None
    };
    let mut gap_max: Option<f64> = None;
    let mut points = Vec::with_capacity(s.wrenches.len());
    let mut times_ns = Vec::with_capacity(s.wrenches.len());
    let (mut optimal, mut infeasible, mut s_sum) = (0usize, 0usize, 0.0);
    for (i, w) in s.wrenches.iter().enumerate() {
        let start = Instant::now();
        let result = method.distribute(w);
        times_ns.push(start.elapsed().as_nanos() as f64);
        // The answer, judged: forces and s, or None where the wrench cannot be balanced.
        let answer = match result {
            Ok(d) if d.s.is_finite() && d.forces.iter().flatten().all(|x| x.is_finite()) => {
                optimal += 1;
                s_sum += d.s;
                Some(d)
            }
            Ok(_) => {
                return Err(Failure::Internal(format!(
                    "wrenches[{i}]: {} returned a non-finite number",
                    method.name()
                )));
            }
            Err(DistributeError::Infeasible) => {
                infeasible += 1;
                None
            }
            Err(e) => return Err(Failure::Internal(format!("wrenches[{i}]: {e}"))),
        };
        let upper = answer.as_ref().map(|d| d.s);
        // The bracket: s_lower from the circumscribed cones, and the certified gap.
        let bracket = match outer.as_mut() {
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
                if let Some(g) = gap {
                    gap_max = Some(gap_max.map_or(g, |m: f64| m.max(g)));
                }
                Some((s_lower, gap.filter(|v| v.is_finite())))
            }
        };
        // The summary keeps nothing per point.
        if a.summary {
            continue;
        }
        let mut point = match answer {
            Some(d) => json!({
                "status": "optimal",
                "s": d.s,
                "forces": d.forces,
                "pivots": d.counters.pivots,
                "iterations": d.counters.iterations,
                "step4_corrections": d.counters.step4_corrections,
            }),
            // "Cannot be balanced", with the point u of the polar set that proves it (null where
            // the method found none: README.md, "What infeasible promises").
            None => json!({
                "status": "infeasible",
                "s": null,
                "forces": [],
                "certificate": method.certificate().map(|u| u.iter().copied().collect::<Vec<f64>>()),
            }),
        };
        if let Some(obj) = point.as_object_mut() {
            if let Some(times) = &s.times {
                obj.insert("t".to_string(), json!(times[i]));
            }
            if let Some((s_lower, gap)) = bracket {
                obj.insert("s_lower".to_string(), json!(s_lower));
                obj.insert("gap".to_string(), json!(gap));
            }
        }
        points.push(point);
    }
    if a.summary {
        let mut sorted = times_ns.clone();
        sorted.sort_by(f64::total_cmp);
        let median = if sorted.is_empty() {
            0.0
        } else {
            sorted[sorted.len() / 2]
        };
        return Ok(json!({
            "method": method.name(),
            "j": a.lin.j,
            "k": a.lin.k,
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
        "method": method.name(),
        "j": a.lin.j,
        "k": a.lin.k,
        "points": points,
    }))
}

struct RecommendArgs {
    tolerance: f64,
    exact: bool,
    limits: sfc_study::certify::Limits,
}

fn recommend(file: &str, stdin: &mut dyn Read, a: RecommendArgs) -> Result<Value, Failure> {
    if !(a.tolerance.is_finite() && a.tolerance > 0.0) {
        return Err(input(format!(
            "--tolerance: must be a positive number (a relative gap, e.g. 0.01), got {}",
            a.tolerance
        )));
    }
    if a.limits.j_max < 3 {
        return Err(input(format!(
            "--j-max: must be at least 3, got {}",
            a.limits.j_max
        )));
    }
    if a.limits.k_max < 1 {
        return Err(input("--k-max: must be at least 1, got 0"));
    }
    let s = load(file, stdin)?;
    if s.wrenches.is_empty() {
        return Err(input(format!(
            "{file}: wrenches: empty, nothing to certify"
        )));
    }
    let r = sfc_study::certify::recommend(&s.contacts, &s.wrenches, a.tolerance, a.exact, a.limits)
        .map_err(|e| match e {
            sfc_study::certify::CertifyError::Solve(m) => Failure::Internal(m),
            other => input(format!("--tolerance: {other}")),
        })?;
    let c = &r.cell;
    let mut out = json!({
        "j": c.lin.j(),
        "k": c.lin.k(),
        "edges_per_contact": c.edges_per_contact,
        "primitive_wrenches": c.primitive_wrenches,
        "gap_max": Some(c.gap_max).filter(|g| g.is_finite()),
        "time_median_ns": c.time_median_ns,
        "cells_tried": r.cells_tried,
        "tolerance": a.tolerance,
        "judged_by": if a.exact { "excess" } else { "gap" },
    });
    if let (true, Some(obj)) = (a.exact, out.as_object_mut()) {
        obj.insert(
            "excess_max".to_string(),
            json!(c.excess_max.filter(|e| e.is_finite())),
        );
    }
    Ok(out)
}

fn scenario_flask(points: u64, model: FlaskModel, mu: f64, mu_s: f64) -> Result<String, Failure> {
    let model = match model {
        FlaskModel::SoftLinear => Model::soft_linear(mu, mu_s),
        FlaskModel::SoftElliptic => Model::soft_elliptic(mu, mu_s),
    }
    .map_err(|e| {
        let flag = if e.to_string().contains("`mu_s`") {
            "--mu-s"
        } else {
            "--mu"
        };
        input(format!("{flag}: {e}"))
    })?;
    let points = usize::try_from(points).map_err(|_| input("--points: too large"))?;
    let s = flask::scenario(points, model).map_err(|e| input(e.to_string()))?;
    Ok(s.to_json())
}

fn dispatch(cli: Cli, stdin: &mut dyn Read) -> Result<String, Failure> {
    match cli.command {
        Command::Inspect { file, lin } => inspect(&file, stdin, lin).map(|v| v.to_string()),
        Command::Closure { file, lin } => closure(&file, stdin, lin).map(|v| v.to_string()),
        Command::Solve {
            file,
            method,
            backend,
            lin,
            step4,
            summary,
            bracket,
        } => solve(
            &file,
            stdin,
            SolveArgs {
                method,
                backend,
                lin,
                step4,
                summary,
                bracket,
            },
        )
        .map(|v| v.to_string()),
        Command::Recommend {
            file,
            tolerance,
            exact,
            j_max,
            k_max,
            max_edges,
        } => recommend(
            &file,
            stdin,
            RecommendArgs {
                tolerance,
                exact,
                limits: sfc_study::certify::Limits {
                    j_max,
                    k_max,
                    max_edges,
                },
            },
        )
        .map(|v| v.to_string()),
        Command::Scenario(ScenarioCommand::Flask {
            points,
            model,
            mu,
            mu_s,
        }) => scenario_flask(points, model, mu, mu_s),
    }
}

/// What one invocation of `sfc` produced.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outcome {
    /// The exit status: 0 success, 2 bad input (a flag or the file), 1 internal failure.
    pub code: u8,
    /// What goes to standard output (JSON, newline-terminated), empty on failure.
    pub stdout: String,
    /// What goes to standard error: one line on failure.
    pub stderr: String,
}

/// clap's errors span several lines (usage, tips); the contract is one line naming the flag.
/// The first line is clap's own message (`error: unexpected argument '--jj' found`); a hint to
/// `--help` replaces the rest.
fn clap_error(e: &clap::Error) -> Outcome {
    let rendered = e.render().to_string();
    if !e.use_stderr() {
        // --help and --version: their text, on stdout, success.
        return Outcome {
            code: 0,
            stdout: rendered,
            stderr: String::new(),
        };
    }
    if e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        return Outcome {
            code: 2,
            stdout: String::new(),
            stderr: "error: a subcommand is required: inspect, closure, solve, recommend or scenario (see `sfc --help`)\n".to_string(),
        };
    }
    // The message is the first paragraph (a missing argument's name is on the lines after the
    // first); usage and tips follow a blank line.
    let first = rendered
        .lines()
        .skip_while(|l| l.trim().is_empty())
        .take_while(|l| !l.trim().is_empty())
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(" ");
    let first = if first.is_empty() {
        "error: invalid arguments".to_string()
    } else {
        first
    };
    let first = if first.starts_with("error:") {
        first
    } else {
        format!("error: {first}")
    };
    Outcome {
        code: 2,
        stdout: String::new(),
        stderr: format!("{first} (see `sfc --help`)\n"),
    }
}

/// Runs `sfc` with `args` (the first is the program name) and `stdin` for `-`.
pub fn run<I, T>(args: I, stdin: &mut dyn Read) -> Outcome
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => return clap_error(&e),
    };
    match dispatch(cli, stdin) {
        Ok(out) => Outcome {
            code: 0,
            stdout: format!("{out}\n"),
            stderr: String::new(),
        },
        Err(Failure::Input(msg)) => Outcome {
            code: 2,
            stdout: String::new(),
            stderr: format!("error: {}\n", one_line(&msg)),
        },
        Err(Failure::Internal(msg)) => Outcome {
            code: 1,
            stdout: String::new(),
            stderr: format!("internal error: {}\n", one_line(&msg)),
        },
    }
}

/// Messages from parsers can carry newlines (serde's, a file name): the contract is one line.
fn one_line(msg: &str) -> String {
    msg.split_whitespace().collect::<Vec<_>>().join(" ")
}
