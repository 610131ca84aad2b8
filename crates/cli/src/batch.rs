//! `sfc batch solve|closure`: a grasp database (JSON Lines, one scenario object per line) in one
//! run. Lines are read in blocks, each block solved in parallel (rayon) and written in input order,
//! so the output streams and memory is bounded by the block whatever the file's length. A line that
//! is not a valid scenario gets `{"line": i, "error": "..."}` and every other line is still
//! answered; the exit status is then 2. Where every line is valid but a point was not answered
//! (unproven or failed; its line is still complete), it is 1.

use crate::Ended;
use crate::input::{Failure, input, linearization};
use crate::solve::{self, Output, SolveSpec, Unanswered};
use rayon::prelude::*;
use serde::Serialize;
use sfc_scenarios::Scenario;
use std::io::{BufRead, BufReader, Read, Write};

/// What every line gets.
pub(crate) enum Job {
    Solve { spec: SolveSpec, summary: bool },
    Closure { j: usize, k: usize },
    Quality(crate::QualitySpec),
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

/// A report as one output line, with `"line"`.
fn lined(out: &mut Vec<u8>, mut report: serde_json::Value, number: usize) {
    if let Some(obj) = report.as_object_mut() {
        obj.insert("line".to_string(), serde_json::json!(number));
    }
    out.extend_from_slice(report.to_string().as_bytes());
    out.push(b'\n');
}

/// One line's answer: its output line and the points it did not answer, or the failure that
/// replaced it.
fn answer(job: &Job, number: usize, text: &str) -> (Vec<u8>, Result<Unanswered, Failure>) {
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
                let report = crate::closure_report(&s.contacts, *j, *k)?;
                lined(&mut out, report, number);
                Ok(Unanswered::default())
            }
            Job::Quality(spec) => {
                let report = crate::quality_report(&s.contacts, spec)?;
                lined(&mut out, report, number);
                Ok(Unanswered::default())
            }
        });
    match result {
        Ok(u) => (out, Ok(u)),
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
            (line, Err(f))
        }
    }
}

/// What a batch did not answer: lines refused (bad input) or failed whole, and points not
/// answered on the lines that were, each with the first one's line number.
#[derive(Default)]
struct Tally {
    refused: usize,
    first_refused: Option<usize>,
    failed_lines: usize,
    points: Unanswered,
    lines_with_points: usize,
    first_point_line: Option<usize>,
    first_failed_line: Option<(usize, String)>,
}

impl Tally {
    fn record(&mut self, line: usize, answer: Result<Unanswered, Failure>) {
        match answer {
            Ok(u) if u.count() > 0 => {
                self.lines_with_points += 1;
                self.first_point_line.get_or_insert(line);
                self.points.merge(u);
            }
            Ok(_) => {}
            Err(Failure::Input(_)) => {
                self.refused += 1;
                self.first_refused.get_or_insert(line);
            }
            Err(Failure::Internal(m)) => {
                self.failed_lines += 1;
                self.first_failed_line.get_or_insert((line, m));
            }
        }
    }

    /// The exit status and its line: 2 if a line was refused, else 1 if a line failed whole or
    /// a point was not answered, else 0.
    fn ended(&self) -> Ended {
        let points = match (&self.points.first, self.first_point_line) {
            (Some((i, error)), Some(line)) => Some(format!(
                "{} in {} line{}; the first: line {line}, wrenches[{i}]: {error}",
                self.points.counts(),
                self.lines_with_points,
                if self.lines_with_points == 1 { "" } else { "s" },
            )),
            _ => None,
        };
        let failed = self.first_failed_line.as_ref().map(|(line, m)| {
            format!(
                "{} line{} failed (the first, line {line}: {m})",
                self.failed_lines,
                if self.failed_lines == 1 { "" } else { "s" }
            )
        });
        if let Some(first) = self.first_refused {
            let mut m = format!(
                "{} line{} refused, each one's \"error\" says why (the first: line {first})",
                self.refused,
                if self.refused == 1 { " was" } else { "s were" }
            );
            for more in [failed, points].into_iter().flatten() {
                m.push_str("; ");
                m.push_str(&more);
            }
            return Ended::with(2, m);
        }
        match [failed, points]
            .into_iter()
            .flatten()
            .collect::<Vec<_>>()
            .join("; ")
        {
            m if m.is_empty() => Ended::ok(),
            m => Ended::with(1, m),
        }
    }
}

/// Every line of `file` (or standard input for `-`) through `job`. Returns how the run ended:
/// 0, 2 if a line was refused, 1 if a line failed whole or one of its points was not answered.
pub(crate) fn batch(
    file: &str,
    stdin: &mut dyn Read,
    threads: Option<usize>,
    job: &Job,
    out: &mut dyn Write,
    progress: bool,
) -> Result<Ended, Failure> {
    // The flags are refused before any line is read.
    match job {
        Job::Solve { spec, .. } => spec.validate()?,
        Job::Closure { j, k } => {
            linearization(*j, *k)?;
        }
        Job::Quality(spec) => spec.validate()?,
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
    let mut number = 0usize;
    let mut tally = Tally::default();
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
        let answers: Vec<(usize, Vec<u8>, Result<Unanswered, Failure>)> = pool.install(|| {
            chunk
                .par_iter()
                .map(|(n, text)| {
                    let (bytes, answer) = answer(job, *n, text);
                    (*n, bytes, answer)
                })
                .collect()
        });
        for (n, text, answer) in answers {
            out.write_all(&text)
                .map_err(|e| Failure::Internal(format!("stdout: {e}")))?;
            tally.record(n, answer);
        }
        if let Some(b) = &bar {
            b.set_position(number as u64);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(tally.ended())
}
