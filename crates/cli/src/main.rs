//! `sfc`: the command line of DESIGN.md (a contract). Every subcommand prints JSON on stdout;
//! errors go to stderr as one line naming the field or flag, with exit status 2 for bad input and
//! 1 for an internal failure.

use clap::{Parser, Subcommand, ValueEnum};
use serde_json::{Value, json};
use sfc_core::{Grasp, Linearization, Model};
use sfc_scenarios::{Scenario, flask};
use std::io::{Read, Write};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "sfc", version, about = "Soft finger contact: linearized force distribution")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args, Clone, Copy)]
struct LinArgs {
    /// Points per latitude ring (J >= 3).
    #[arg(long, default_value_t = 10)]
    j: usize,
    /// Rings from equator to pole (K >= 1); soft-elliptic contacts only, soft-linear uses K = 1.
    #[arg(long, default_value_t = 2)]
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
        #[arg(long, default_value_t = 0.2)]
        mu: f64,
        /// Spin friction (mm).
        #[arg(long = "mu-s", default_value_t = 0.4)]
        mu_s: f64,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum FlaskModel {
    SoftLinear,
    SoftElliptic,
}

/// A failure: exit status 2 for the user's input, 1 for ours.
enum Failure {
    Input(String),
    #[allow(dead_code)]
    Internal(String),
}

fn input(msg: impl Into<String>) -> Failure {
    Failure::Input(msg.into())
}

fn load(file: &str) -> Result<Scenario, Failure> {
    let text = if file == "-" {
        let mut s = String::new();
        std::io::stdin()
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
        let flag = if lin.j < 3 { "--j" } else { "--k" };
        input(format!("{flag}: {e}"))
    })
}

fn grasp(s: &Scenario, lin: Linearization) -> Result<Grasp, Failure> {
    Grasp::new(s.contacts.clone(), lin).map_err(|e| input(format!("contacts: {e}")))
}

fn inspect(file: &str, lin: LinArgs) -> Result<Value, Failure> {
    let s = load(file)?;
    let g = grasp(&s, linearization(lin)?)?;
    let contacts: Vec<Value> = g
        .contacts()
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let gm = c.grasp_matrix();
            let dim = c.model().dim();
            let rows: Vec<Vec<f64>> = (0..6).map(|r| (0..dim).map(|k| gm[(r, k)]).collect()).collect();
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

fn scenario_flask(points: u64, model: FlaskModel, mu: f64, mu_s: f64) -> Result<String, Failure> {
    let model = match model {
        FlaskModel::SoftLinear => Model::soft_linear(mu, mu_s),
        FlaskModel::SoftElliptic => Model::soft_elliptic(mu, mu_s),
    }
    .map_err(|e| {
        let flag = if e.to_string().contains("`mu_s`") { "--mu-s" } else { "--mu" };
        input(format!("{flag}: {e}"))
    })?;
    let points = usize::try_from(points).map_err(|_| input("--points: too large"))?;
    let s = flask::scenario(points, model).map_err(|e| input(e.to_string()))?;
    Ok(s.to_json())
}

fn run(cli: Cli) -> Result<String, Failure> {
    match cli.command {
        Command::Inspect { file, lin } => inspect(&file, lin).map(|v| v.to_string()),
        Command::Scenario(ScenarioCommand::Flask {
            points,
            model,
            mu,
            mu_s,
        }) => scenario_flask(points, model, mu, mu_s),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(out) => {
            let mut stdout = std::io::stdout().lock();
            if writeln!(stdout, "{out}").is_err() {
                return ExitCode::from(1);
            }
            ExitCode::SUCCESS
        }
        Err(Failure::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Internal(msg)) => {
            eprintln!("internal error: {msg}");
            ExitCode::from(1)
        }
    }
}
