//! `sfc study FILE... --out DIR`: the swept-`(J, K)` study of `sfc-study` on the user's own
//! files, written by `sfc-report` (the same code as `cargo xtask reproduce` on the built-in
//! sets). Each file is one set: a scenario, or (`.jsonl`, `.ndjson`) a JSON Lines file of many
//! grasps. Every file and flag is checked before any work; a refusal names the file and field,
//! or the flag.

use crate::input::{Failure, input};
use serde_json::{Value, json};
use sfc_core::Linearization;
use sfc_report::Provenance;
use sfc_report::progress::Bar;
use sfc_study::sets::{Instance, Set};
use sfc_study::{Config, Method};
use std::io::Read;
use std::path::{Path, PathBuf};

/// What `sfc study` was asked for (the flags, unchecked).
pub(crate) struct Request {
    pub files: Vec<String>,
    pub out: PathBuf,
    pub full: bool,
    pub j: Option<Vec<i64>>,
    pub k: Option<Vec<i64>>,
    pub methods: Option<Vec<String>>,
    pub timing_samples: Option<i64>,
}

/// Whether `file` is read as JSON Lines (one grasp per line).
fn is_lines(file: &str) -> bool {
    let lower = file.to_ascii_lowercase();
    lower.ends_with(".jsonl") || lower.ends_with(".ndjson")
}

/// A set's name: the file's stem, in the characters a CSV field and a file name take as they
/// are (letters, digits, `.`, `_`, `-`; anything else becomes `-`).
fn set_name(file: &str) -> String {
    if file == "-" {
        return "stdin".to_string();
    }
    let stem = Path::new(file)
        .file_stem()
        .map_or_else(|| file.to_string(), |s| s.to_string_lossy().into_owned());
    let clean: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '-'
            }
        })
        .collect();
    if clean.is_empty() {
        "set".to_string()
    } else {
        clean
    }
}

/// The grasps of one file, each validated; a refusal names the file, the line (JSON Lines) and
/// the field.
fn instances(file: &str, text: &str) -> Result<Vec<Instance>, Failure> {
    let scenarios = if is_lines(file) {
        let mut out = Vec::new();
        for (i, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            out.push(
                sfc_scenarios::Scenario::from_json(line)
                    .map_err(|e| input(format!("{file}: line {}: {e}", i + 1)))?,
            );
        }
        if out.is_empty() {
            return Err(input(format!(
                "{file}: no scenario (a JSON Lines file holds one scenario object per line)"
            )));
        }
        out
    } else {
        vec![crate::input::parse(file, text)?]
    };
    Ok(scenarios
        .into_iter()
        .map(|s| Instance {
            contacts: s.contacts,
            wrenches: s.wrenches,
            times: s.times,
        })
        .collect())
}

/// A comma list of `J` or `K` values, each a valid linearization parameter.
fn grid(flag: &str, values: &[i64], least: i64) -> Result<Vec<usize>, Failure> {
    if values.is_empty() {
        return Err(input(format!(
            "{flag}: empty: the grid needs at least one value (a comma list, e.g. {flag} 4,8,16)"
        )));
    }
    let mut out = Vec::new();
    for &v in values {
        let u = usize::try_from(v)
            .ok()
            .filter(|_| v >= least)
            .ok_or_else(|| {
                input(format!(
                    "{flag}: every value must be at least {least}, got {v}"
                ))
            })?;
        let ok = if flag == "--j" {
            Linearization::new(u, 1)
        } else {
            Linearization::new(3, u)
        };
        ok.map_err(|e| input(format!("{flag}: {e}")))?;
        if !out.contains(&u) {
            out.push(u);
        }
    }
    out.sort_unstable();
    Ok(out)
}

/// The methods to time, by their report names; the polar method (cold) and the native exact
/// solver are always run.
fn methods(names: &[String]) -> Result<Vec<Method>, Failure> {
    let known: Vec<String> = Method::all().iter().map(Method::name).collect();
    if names.is_empty() {
        return Err(input(format!(
            "--methods: empty: name at least one of {}",
            known.join(", ")
        )));
    }
    names
        .iter()
        .map(|n| {
            Method::named(n.trim()).ok_or_else(|| {
                input(format!(
                    "--methods: unknown method {n:?}; this build has {}",
                    known.join(", ")
                ))
            })
        })
        .collect()
}

/// Refuses an `--out` that cannot be written, before any work: the folder is made and a file
/// is written into it and removed.
fn writable(out: &Path) -> Result<(), Failure> {
    let refuse = |e: std::io::Error| input(format!("--out: {}: {e}", out.display()));
    std::fs::create_dir_all(out).map_err(refuse)?;
    let probe = out.join(".sfc-study-probe");
    std::fs::write(&probe, b"").map_err(refuse)?;
    std::fs::remove_file(&probe).map_err(refuse)
}

/// The command line that reproduces this study.
fn command(req: &Request) -> String {
    let mut parts = vec!["sfc study".to_string()];
    parts.extend(req.files.iter().cloned());
    parts.push(format!("--out {}", req.out.display()));
    parts.push(format!(
        "--grid {}",
        if req.full { "full" } else { "quick" }
    ));
    let list = |v: &[i64]| v.iter().map(i64::to_string).collect::<Vec<_>>().join(",");
    if let Some(j) = &req.j {
        parts.push(format!("--j {}", list(j)));
    }
    if let Some(k) = &req.k {
        parts.push(format!("--k {}", list(k)));
    }
    if let Some(m) = &req.methods {
        parts.push(format!("--methods {}", m.join(",")));
    }
    if let Some(n) = req.timing_samples {
        parts.push(format!("--timing-samples {n}"));
    }
    parts.join(" ")
}

/// Runs the study of `req`: every flag and file checked first, then the study, then the
/// folder. Returns what stdout prints: the folder, the files written and each set's
/// recommendations.
pub(crate) fn study(req: &Request, stdin: &mut dyn Read, progress: bool) -> Result<Value, Failure> {
    let mut config = if req.full {
        Config::full()
    } else {
        Config::quick()
    };
    if let Some(j) = &req.j {
        config.j_values = grid("--j", j, 3)?;
    }
    if let Some(k) = &req.k {
        config.k_values = grid("--k", k, 1)?;
    }
    let methods = match &req.methods {
        Some(names) => methods(names)?,
        None => Method::all(),
    };
    let timed = match req.timing_samples {
        None => config.timing_flask_points,
        Some(n) if n >= 1 => usize::try_from(n)
            .map_err(|_| input(format!("--timing-samples: too large, got {n}")))?,
        Some(n) => {
            return Err(input(format!(
                "--timing-samples: must be at least 1, got {n}"
            )));
        }
    };
    if req.files.is_empty() {
        return Err(input("FILE: give at least one scenario file"));
    }
    if req.files.iter().filter(|f| *f == "-").count() > 1 {
        return Err(input("FILE: standard input (-) can be read only once"));
    }
    let mut sets: Vec<Set> = Vec::new();
    for file in &req.files {
        let text = crate::input::read(file, stdin)?;
        let insts = instances(file, &text)?;
        let mut name = set_name(file);
        let base = name.clone();
        let mut n = 1;
        while sets.iter().any(|s| s.scenario == name) {
            n += 1;
            name = format!("{base}-{n}");
        }
        let set = sfc_study::sets::user(&name, insts, timed)
            .ok_or_else(|| input(format!("{file}: wrenches: empty, nothing to study")))?;
        sets.push(set);
    }
    writable(&req.out)?;
    let bar = if progress {
        Bar::quiet()
    } else {
        Bar::hidden()
    };
    let result = sfc_study::user(&config, &sets, &methods, &bar);
    bar.finish();
    let prov = Provenance {
        command: command(req),
        note: None,
        revision: None,
        quick: !req.full,
        elapsed: bar.elapsed(),
    };
    let files = sfc_report::write_user(&result, &req.out, &prov)
        .map_err(|e| input(format!("--out: {e}")))?;
    let recommended: Vec<Value> = result
        .recommend
        .iter()
        .map(|r| {
            json!({
                "set": r.scenario,
                "model": r.model,
                "tolerance": r.tolerance,
                "j": r.j,
                "k": r.k,
                "linearization": Some(&r.linearization).filter(|l| !l.is_empty()),
                "edges_per_contact": r.edges_per_contact,
                "excess_p95": r.excess_p95,
                "judged_by": r.judged_by,
                "q1_error_p95": r.q1_error_p95,
            })
        })
        .collect();
    Ok(json!({
        "out": req.out.display().to_string(),
        "files": files
            .iter()
            .filter_map(|f| f.file_name().map(|n| n.to_string_lossy().into_owned()))
            .collect::<Vec<_>>(),
        "sets": result.sets.iter().map(|s| json!({
            "set": s.scenario,
            "model": s.model,
            "grasps": s.grasps,
            "wrenches": s.wrenches,
            "trajectory": s.trajectory,
        })).collect::<Vec<_>>(),
        "recommended": recommended,
    }))
}
