//! `sfc`: the command line (a contract: users' scripts rely on its flags and outputs). Every
//! subcommand prints JSON on stdout;
//! errors go to stderr as one line naming the field or flag, with exit status 2 for bad input and
//! 1 for an internal failure.
//!
//! The whole command line is [`run`]: arguments and standard input in, exit status and the two
//! output streams out, with no process-global state, so that the binary, the tests and the fuzz
//! target all go through the same code. docs/cli.md documents every subcommand.
//!
//! ```
//! let flask = sfc_cli::run(["sfc", "scenario", "flask", "--points", "3"], &mut std::io::empty());
//! assert_eq!(flask.code, 0);
//! let out = sfc_cli::run(
//!     ["sfc", "solve", "-", "--method", "polar", "--j", "10", "--k", "1", "--summary"],
//!     &mut flask.stdout.as_bytes(),
//! );
//! assert_eq!(out.code, 0);
//! assert!(out.stdout.contains("\"optimal\":3"));
//! // A bad flag: exit status 2 and one line naming it.
//! let bad = sfc_cli::run(["sfc", "solve", "-", "--method", "polar", "--j", "2"], &mut flask.stdout.as_bytes());
//! assert_eq!(bad.code, 2);
//! assert!(bad.stderr.starts_with("error: --j"));
//! ```

mod batch;
mod closure;
pub mod input;
mod inspect;
pub mod quality;
mod recommend;
mod scenario;
pub mod solve;
mod study;

pub use closure::closure_report;
pub use input::Failure;
pub use inspect::inspect_report;
pub use quality::{QualitySpec, quality_report};
pub use recommend::recommend_report;
pub use scenario::{FLASK_MODELS, MAX_FLASK_POINTS, flask_json};
pub use solve::{Method, Output, Point, SendSolver, SolveSpec, Solver, Unanswered, Verdict};

use clap::{Parser, Subcommand, ValueEnum};
use std::io::{Read, Write};
use std::path::PathBuf;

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
    /// Ferrari and Canny's Q1 (the largest ball of wrenches, moments over L, that total normal
    /// force 1 resists) and the friction margins: exact for the linearized cones, or with --exact
    /// bracketed for the exact ones.
    Quality {
        /// Scenario file (JSON), or `-` for standard input.
        file: String,
        #[command(flatten)]
        flags: QualityFlags,
    },
    /// The least-s contact forces for every wrench of the file.
    Solve {
        /// Scenario file (JSON), or `-` for standard input.
        file: String,
        #[command(flatten)]
        flags: SolveFlags,
        /// What to print: the whole document (json, the default), one JSON object per point
        /// (jsonl), or a table with one row per point (csv). Written as it solves.
        #[arg(long, value_enum)]
        format: Option<Format>,
    },
    /// Many grasps in one run: FILE (or `-`) holds one scenario object per line (JSON Lines).
    #[command(subcommand)]
    Batch(BatchCommand),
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
    /// The swept-(J, K) study on your own files: accuracy against the exact answer and cost of
    /// every cell, the recommended (J, K) per tolerance, charts and a README, written into DIR.
    Study {
        /// Scenario files, each one set (`.jsonl` or `.ndjson`: one scenario object per line,
        /// a grasp database as one set); `-` for standard input.
        #[arg(required = true)]
        files: Vec<String>,
        /// The folder to write (made if missing).
        #[arg(long)]
        out: PathBuf,
        /// The grid: quick (J = 3, 4, 8, 10; K = 1, 2; short timings) or full (J = 3..64,
        /// K = 1..8).
        #[arg(long, value_enum, default_value_t = GridArg::Full)]
        grid: GridArg,
        /// J values, replacing the grid's (a comma list: 4,8,16).
        #[arg(long, value_delimiter = ',', num_args = 0.., allow_negative_numbers = true)]
        j: Option<Vec<i64>>,
        /// K values, replacing the grid's (soft-elliptic contacts only; a comma list: 1,2).
        #[arg(long, value_delimiter = ',', num_args = 0.., allow_negative_numbers = true)]
        k: Option<Vec<i64>>,
        /// Methods to time, by their names in sweep.csv (polar, polar-warm, l1lp-microlp,
        /// l1lp-clarabel, socp, socp-clarabel, ...); polar and socp always run. Default: all.
        #[arg(long, value_delimiter = ',', num_args = 0..)]
        methods: Option<Vec<String>>,
        /// Wrenches timed per set, evenly spaced (default: the grid's, 61 full, 11 quick).
        #[arg(long = "timing-samples", allow_negative_numbers = true)]
        timing_samples: Option<i64>,
    },
    /// Scenario files of the paper's example.
    #[command(subcommand)]
    Scenario(ScenarioCommand),
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum GridArg {
    Quick,
    Full,
}

/// `sfc solve`'s flags, shared with `sfc batch solve`.
#[derive(clap::Args)]
struct SolveFlags {
    /// The method.
    #[arg(long, value_enum)]
    method: MethodArg,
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
    /// Give each optimal point `grad`: the derivative of s with respect to the wrench, each
    /// contact's position, normal (as the file writes it, the tangent held), mu and mu_s
    /// (docs/cli.md); a degenerate optimum's is one subgradient and says `"gradient":
    /// "subgradient"`.
    #[arg(long)]
    gradient: bool,
}

impl SolveFlags {
    fn spec(&self) -> SolveSpec {
        SolveSpec {
            method: match self.method {
                MethodArg::Polar => Method::Polar,
                MethodArg::L1lp => Method::L1lp,
                MethodArg::Socp => Method::Socp,
            },
            backend: self.backend.clone(),
            j: self.lin.j,
            k: self.lin.k,
            paper_step4: matches!(self.step4, Step4Arg::Paper),
            warm: true,
            bracket: self.bracket,
            gradient: self.gradient,
        }
    }
}

/// `sfc quality`'s flags, shared with `sfc batch quality`.
#[derive(clap::Args)]
struct QualityFlags {
    #[command(flatten)]
    lin: LinArgs,
    /// The exact cones instead of the linearization's: Q1 and the margins bracketed.
    #[arg(long)]
    exact: bool,
    /// With --exact: the bracket's relative width, q1_upper / q1_lower - 1.
    #[arg(long, default_value_t = quality::TOLERANCE, allow_negative_numbers = true)]
    tolerance: f64,
    /// L (mm) of the wrench norm |(f, m / L)| (default: the grasp's characteristic length).
    #[arg(long, allow_negative_numbers = true)]
    length: Option<f64>,
    /// Q1's derivative with respect to each contact's position, normal, mu and mu_s ("grad").
    #[arg(long)]
    gradient: bool,
}

impl QualityFlags {
    fn spec(&self) -> QualitySpec {
        QualitySpec {
            j: self.lin.j,
            k: self.lin.k,
            exact: self.exact,
            tolerance: self.tolerance,
            length: self.length,
            gradient: self.gradient,
        }
    }
}

#[derive(Subcommand)]
enum BatchCommand {
    /// `sfc solve` on every line: one output line per input line, in order, each the document of
    /// `sfc solve --format json` (or with --summary the summary) plus "line".
    Solve {
        /// JSON Lines file (one scenario object per line), or `-` for standard input.
        file: String,
        #[command(flatten)]
        flags: SolveFlags,
        /// Threads (default: all cores); grasps run in parallel, output stays in order.
        #[arg(long, allow_negative_numbers = true)]
        threads: Option<i64>,
    },
    /// `sfc quality` on every line, plus "line".
    Quality {
        /// JSON Lines file (one scenario object per line), or `-` for standard input.
        file: String,
        #[command(flatten)]
        flags: QualityFlags,
        /// Threads (default: all cores); grasps run in parallel, output stays in order.
        #[arg(long, allow_negative_numbers = true)]
        threads: Option<i64>,
    },
    /// `sfc closure` on every line, plus "line".
    Closure {
        /// JSON Lines file (one scenario object per line), or `-` for standard input.
        file: String,
        #[command(flatten)]
        lin: LinArgs,
        /// Threads (default: all cores); grasps run in parallel, output stays in order.
        #[arg(long, allow_negative_numbers = true)]
        threads: Option<i64>,
    },
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    Json,
    Jsonl,
    Csv,
}

#[derive(Subcommand)]
enum ScenarioCommand {
    /// The whirling flask of section 4: t from 0 to 3 s inclusive.
    Flask {
        /// Trajectory points (at least 1).
        #[arg(long, default_value_t = 301, value_parser = clap::value_parser!(u64).range(1..=MAX_FLASK_POINTS))]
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
enum MethodArg {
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

/// How a run that wrote all it had to ended: its exit status and, for a status other than 0,
/// the line for stderr (how many points or lines were not answered, naming the first).
pub(crate) struct Ended {
    code: u8,
    stderr: Option<String>,
}

impl Ended {
    /// Every point answered: 0; else 1 with the count and the first point.
    pub(crate) fn points(unanswered: &solve::Unanswered) -> Ended {
        match unanswered.message() {
            None => Ended::ok(),
            Some(m) => Ended {
                code: 1,
                stderr: Some(m),
            },
        }
    }

    pub(crate) fn ok() -> Ended {
        Ended {
            code: 0,
            stderr: None,
        }
    }

    pub(crate) fn with(code: u8, stderr: String) -> Ended {
        Ended {
            code,
            stderr: Some(stderr),
        }
    }
}

/// Runs the subcommand, writing its output to `out` (the streaming ones as they go). `Ok`: a
/// run that wrote all it had to, and its exit status (1 where a point was unproven or failed,
/// 2 for a batch with bad lines).
fn dispatch(
    cli: Cli,
    stdin: &mut dyn Read,
    out: &mut dyn Write,
    progress: bool,
) -> Result<Ended, Failure> {
    let text = match cli.command {
        Command::Inspect { file, lin } => inspect::inspect(&file, stdin, lin.j, lin.k)?.to_string(),
        Command::Closure { file, lin } => {
            let s = input::load(&file, stdin)?;
            closure_report(&s.contacts, lin.j, lin.k)?.to_string()
        }
        Command::Quality { file, flags } => {
            let spec = flags.spec();
            spec.validate()?;
            let s = input::load(&file, stdin)?;
            quality_report(&s.contacts, &spec)?.to_string()
        }
        Command::Solve {
            file,
            flags,
            format,
        } => {
            let output = match (flags.summary, format) {
                (true, None | Some(Format::Json)) => Output::Summary,
                (true, Some(_)) => {
                    return Err(input::input(
                        "--format: --summary prints one JSON object; give --summary or --format, not both",
                    ));
                }
                (false, None | Some(Format::Json)) => Output::Json,
                (false, Some(Format::Jsonl)) => Output::Jsonl,
                (false, Some(Format::Csv)) => Output::Csv,
            };
            if flags.gradient && matches!(output, Output::Csv | Output::Summary) {
                return Err(input::input(
                    "--gradient: the gradient is written in JSON (--format json or jsonl), not in csv or --summary",
                ));
            }
            let spec = flags.spec();
            spec.check()?;
            let unanswered = match output {
                Output::Summary => solve::solve_streamed(&file, stdin, &spec, out)?,
                _ => {
                    let s = input::load(&file, stdin)?;
                    solve::solve_scenario(&s, &spec, output, None, out)?
                }
            };
            return Ok(Ended::points(&unanswered));
        }
        Command::Batch(BatchCommand::Solve {
            file,
            flags,
            threads,
        }) => {
            let spec = flags.spec();
            let job = batch::Job::Solve {
                spec,
                summary: flags.summary,
            };
            return batch::batch(&file, stdin, batch::threads(threads)?, &job, out, progress);
        }
        Command::Batch(BatchCommand::Quality {
            file,
            flags,
            threads,
        }) => {
            let job = batch::Job::Quality(flags.spec());
            return batch::batch(&file, stdin, batch::threads(threads)?, &job, out, progress);
        }
        Command::Batch(BatchCommand::Closure { file, lin, threads }) => {
            let job = batch::Job::Closure { j: lin.j, k: lin.k };
            return batch::batch(&file, stdin, batch::threads(threads)?, &job, out, progress);
        }
        Command::Recommend {
            file,
            tolerance,
            exact,
            j_max,
            k_max,
            max_edges,
        } => {
            let limits = sfc_study::certify::Limits {
                j_max,
                k_max,
                max_edges,
            };
            recommend::check(tolerance, limits)?;
            let s = input::load(&file, stdin)?;
            let (report, note) =
                recommend::recommend(&file, &s.contacts, &s.wrenches, tolerance, exact, limits)?;
            out.write_all(report.to_string().as_bytes())
                .and_then(|()| out.write_all(b"\n"))
                .map_err(|e| Failure::Internal(format!("stdout: {e}")))?;
            return Ok(note.map_or_else(Ended::ok, |m| Ended::with(1, m)));
        }
        Command::Study {
            files,
            out,
            grid,
            j,
            k,
            methods,
            timing_samples,
        } => study::study(
            &study::Request {
                files,
                out,
                full: grid == GridArg::Full,
                j,
                k,
                methods,
                timing_samples,
            },
            stdin,
            progress,
        )?
        .to_string(),
        Command::Scenario(ScenarioCommand::Flask {
            points,
            model,
            mu,
            mu_s,
        }) => {
            let model = match model {
                FlaskModel::SoftLinear => "soft-linear",
                FlaskModel::SoftElliptic => "soft-elliptic",
            };
            flask_json(points, model, mu, mu_s)?
        }
    };
    out.write_all(text.as_bytes())
        .and_then(|()| out.write_all(b"\n"))
        .map_err(|e| Failure::Internal(format!("stdout: {e}")))?;
    Ok(Ended::ok())
}

/// What one invocation of `sfc` produced.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outcome {
    /// The exit status: 0 success, 2 bad input (a flag, the file, a line of a batch), 1 where a
    /// point was not answered (unproven or failed: the output is still complete) or on an
    /// internal failure.
    pub code: u8,
    /// What goes to standard output (JSON, newline-terminated), empty where a flag or the file
    /// was refused or on an internal failure.
    pub stdout: String,
    /// What goes to standard error: one line for any status but 0.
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
            stderr: "error: a subcommand is required: inspect, closure, quality, solve, recommend, batch, study or scenario (see `sfc --help`)\n".to_string(),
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

/// Runs `sfc` with `args` (the first is the program name) and `stdin` for `-`, collecting what it
/// writes. A refused flag or file, or an internal failure, leaves `stdout` empty (what a streaming
/// subcommand wrote before the failure is dropped); a run with unanswered points (exit status 1)
/// or a batch whose lines were refused (exit status 2) keeps every answer.
pub fn run<I, T>(args: I, stdin: &mut dyn Read) -> Outcome
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let mut buf = Vec::new();
    let (mut o, finished) = run_inner(args, stdin, &mut buf, false);
    if finished {
        o.stdout = String::from_utf8_lossy(&buf).into_owned();
    }
    o
}

/// Runs `sfc` writing its output to `stdout` as it goes (the binary passes a buffered standard
/// output): `sfc solve` and `sfc batch` stream, so a long trajectory or a grasp database needs no
/// memory per point. The returned [`Outcome`] carries the exit status and standard error (its
/// `stdout` holds only `--help` and `--version` text). An internal failure in the middle of a
/// stream leaves what was written before it, and exit status 1. `progress`: draw a progress line
/// on standard error (`sfc batch`; the binary asks for it when standard error is a terminal).
pub fn run_to<I, T>(
    args: I,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    progress: bool,
) -> Outcome
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    run_inner(args, stdin, stdout, progress).0
}

/// The outcome, and whether the subcommand wrote all its output (a batch whose bad lines got
/// their error records did; a refused flag or file did not).
fn run_inner<I, T>(
    args: I,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    progress: bool,
) -> (Outcome, bool)
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => return (clap_error(&e), false),
    };
    match dispatch(cli, stdin, stdout, progress) {
        Ok(ended) => (
            Outcome {
                code: ended.code,
                stdout: String::new(),
                stderr: ended
                    .stderr
                    .map(|m| format!("error: {}\n", one_line(&m)))
                    .unwrap_or_default(),
            },
            true,
        ),
        Err(Failure::Input(msg)) => (
            Outcome {
                code: 2,
                stdout: String::new(),
                stderr: format!("error: {}\n", one_line(&msg)),
            },
            false,
        ),
        Err(Failure::Internal(msg)) => (
            Outcome {
                code: 1,
                stdout: String::new(),
                stderr: format!("internal error: {}\n", one_line(&msg)),
            },
            false,
        ),
    }
}

/// Messages from parsers can carry newlines (serde's, a file name): the contract is one line.
fn one_line(msg: &str) -> String {
    msg.split_whitespace().collect::<Vec<_>>().join(" ")
}
