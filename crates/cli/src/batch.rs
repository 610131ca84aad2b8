//! `sfc batch solve|closure`: a grasp database (JSON Lines, one scenario object per line) in one
//! run. Lines are read in blocks, each block solved in parallel (rayon) and written in input order,
//! so the output streams and memory is bounded by the block whatever the file's length. A line that
//! is not a valid scenario gets `{"line": i, "error": "..."}` and every other line is still
//! answered; the exit status is then 2 (1 if a method failed on a valid line).

use crate::input::{Failure, input, linearization};
use crate::solve::{self, Output, SolveSpec};
use rayon::prelude::*;
use serde::Serialize;
use sfc_scenarios::Scenario;
use std::io::{BufRead, BufReader, Read, Write};

/// What every line gets.
pub(crate) enum Job {
    Solve { spec: SolveSpec, summary: bool },
    Closure { j: usize, k: usize },
}

/// Lines per block per thread: large enough to keep every thread busy, small enough that a block's
/// output (a few hundred documents) is all the memory the run holds.
const LINES_PER_THREAD: usize = 64;

/// `--threads`: at least 1; `None` is every core.
pub(crate) fn threads(t: Option<i64>) -> Result<Option<usize>, Failure> {
    match t {
        None => Ok(None),
        Some(n) if n >= 1 => usize::try_from(n)
            .map(Some)
            .map_err(|_| input(format!("--threads: too large, got {n}"))),
        Some(n) => Err(input(format!("--threads: must be at least 1, got {n}"))),
    }
}

#[derive(Serialize)]
struct LineError<'a> {
    error: &'a str,
    line: usize,
}

/// One line's answer: its output line, or the failure that replaced it.
fn answer(job: &Job, number: usize, text: &str) -> (Vec<u8>, Option<Failure>) {
    let mut out = Vec::new();
    let result = Scenario::from_json(text)
        .map_err(|e| input(e.to_string()))
        .and_then(|s| match job {
            Job::Solve { spec, summary } => {
                let output = if *summary {
                    Output::Summary
                } else {
                    Output::Json
                };
                solve::solve_scenario(&s, spec, output, Some(number), &mut out)
            }
            Job::Closure { j, k } => {
                let mut report = crate::closure_report(&s.contacts, *j, *k)?;
                if let Some(obj) = report.as_object_mut() {
                    obj.insert("line".to_string(), serde_json::json!(number));
                }
                out.extend_from_slice(report.to_string().as_bytes());
                out.push(b'\n');
                Ok(())
            }
        });
    match result {
        Ok(()) => (out, None),
        Err(f) => {
            let message = match &f {
                Failure::Input(m) => m.clone(),
                Failure::Internal(m) => format!("internal error: {m}"),
            };
            let mut line = serde_json::to_vec(&LineError {
                error: &message,
                line: number,
            })
            .unwrap_or_default();
            line.push(b'\n');
            (line, Some(f))
        }
    }
}

/// Every line of `file` (or standard input for `-`) through `job`. Returns the exit status: 0, or
/// 2 if a line was refused, 1 if a method failed on one.
pub(crate) fn batch(
    file: &str,
    stdin: &mut dyn Read,
    threads: Option<usize>,
    job: &Job,
    out: &mut dyn Write,
    progress: bool,
) -> Result<u8, Failure> {
    // The flags are refused before any line is read.
    match job {
        Job::Solve { spec, .. } => spec.validate()?,
        Job::Closure { j, k } => {
            linearization(*j, *k)?;
        }
    }
    let pool = {
        let b = rayon::ThreadPoolBuilder::new();
        match threads {
            Some(n) => b.num_threads(n),
            None => b,
        }
        .build()
        .map_err(|e| Failure::Internal(format!("threads: {e}")))?
    };
    let reader: Box<dyn BufRead + '_> = if file == "-" {
        Box::new(BufReader::new(stdin))
    } else {
        let f = std::fs::File::open(file).map_err(|e| input(format!("{file}: {e}")))?;
        Box::new(BufReader::new(f))
    };
    let bar = progress.then(|| {
        let b = indicatif::ProgressBar::new_spinner();
        b.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        b.set_message("lines");
        b
    });
    let block = LINES_PER_THREAD * pool.current_num_threads();
    let mut lines = reader.lines();
    let (mut number, mut code) = (0usize, 0u8);
    loop {
        let mut chunk = Vec::with_capacity(block);
        while chunk.len() < block {
            match lines.next() {
                None => break,
                Some(line) => {
                    number += 1;
                    let line = line.map_err(|e| input(format!("{file}: line {number}: {e}")))?;
                    // Blank lines (a trailing newline, spacing) are not grasps.
                    if !line.trim().is_empty() {
                        chunk.push((number, line));
                    }
                }
            }
        }
        if chunk.is_empty() {
            break;
        }
        let answers: Vec<(Vec<u8>, Option<Failure>)> = pool.install(|| {
            chunk
                .par_iter()
                .map(|(n, text)| answer(job, *n, text))
                .collect()
        });
        for (text, failure) in answers {
            out.write_all(&text)
                .map_err(|e| Failure::Internal(format!("stdout: {e}")))?;
            code = match (code, failure) {
                (_, Some(Failure::Internal(_))) | (1, _) => 1,
                (_, Some(Failure::Input(_))) => 2,
                (c, None) => c,
            };
        }
        if let Some(b) = &bar {
            b.set_position(number as u64);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(code)
}
