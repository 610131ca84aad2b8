//! `sfc`: the command line (a contract: users' scripts rely on its flags and outputs). Every
//! subcommand prints JSON on stdout;
//! errors go to stderr as one line naming the field or flag, with exit status 2 for bad input and
//! 1 for an internal failure.
//!
//! The whole command line is [`run`]: arguments and standard input in, exit status and the two
//! output streams out, with no process-global state, so that the binary, the tests and the fuzz
//! target all go through the same code.

mod closure;
pub mod input;
mod inspect;
mod recommend;
mod scenario;
pub mod solve;

pub use closure::closure_report;
pub use input::Failure;
pub use recommend::recommend_report;
pub use scenario::{FLASK_MODELS, MAX_FLASK_POINTS, flask_json};
pub use solve::{Method, Point, SolveSpec, Solver};

use clap::{Parser, Subcommand, ValueEnum};
use std::io::Read;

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

fn dispatch(cli: Cli, stdin: &mut dyn Read) -> Result<String, Failure> {
    match cli.command {
        Command::Inspect { file, lin } => {
            inspect::inspect(&file, stdin, lin.j, lin.k).map(|v| v.to_string())
        }
        Command::Closure { file, lin } => {
            let s = input::load(&file, stdin)?;
            closure_report(&s.contacts, lin.j, lin.k).map(|v| v.to_string())
        }
        Command::Solve {
            file,
            method,
            backend,
            lin,
            step4,
            summary,
            bracket,
        } => {
            let spec = SolveSpec {
                method: match method {
                    MethodArg::Polar => Method::Polar,
                    MethodArg::L1lp => Method::L1lp,
                    MethodArg::Socp => Method::Socp,
                },
                backend,
                j: lin.j,
                k: lin.k,
                paper_step4: matches!(step4, Step4Arg::Paper),
                warm: true,
                bracket,
            };
            solve::solve(&file, stdin, &spec, summary).map(|v| v.to_string())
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
            recommend_report(&file, &s.contacts, &s.wrenches, tolerance, exact, limits)
                .map(|v| v.to_string())
        }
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
            flask_json(points, model, mu, mu_s)
        }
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
