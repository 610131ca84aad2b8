//! docs/bad-input.md is the test: every row of its table runs the `sfc` binary and checks the
//! exit status and the one line on stderr (data-driven, so the table and the tests cannot drift).

use std::path::PathBuf;
use std::process::Command;

struct Row {
    kind: String,
    args: Vec<String>,
    exit: i32,
    needle: String,
    /// What stdout holds (the batch table's fifth column); `None`: stdout is empty.
    stdout: Option<String>,
}

fn code_span(cell: &str) -> Option<String> {
    let cell = cell.trim();
    cell.strip_prefix('`')
        .and_then(|c| c.strip_suffix('`'))
        .map(str::to_string)
}

fn rows() -> Vec<Row> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let doc = root.join("../../docs/bad-input.md");
    let text = std::fs::read_to_string(&doc).expect("docs/bad-input.md is readable");
    let fixtures = root.join("tests");
    let mut out = Vec::new();
    for line in text.lines().filter(|l| l.starts_with("| ")) {
        let cells: Vec<&str> = line.trim_matches('|').split(" | ").collect();
        let (kind, command, exit, needle, stdout) = match cells[..] {
            [kind, command, exit, needle] => (kind, command, exit, needle, None),
            [kind, command, exit, needle, stdout] => (kind, command, exit, needle, Some(stdout)),
            _ => continue,
        };
        let stdout = match stdout.map(code_span) {
            None => None,
            Some(Some(s)) => Some(s),
            Some(None) => continue, // the header and the separator
        };
        let (Some(command), Ok(exit), Some(needle)) = (
            code_span(command),
            exit.trim().parse::<i32>(),
            code_span(needle),
        ) else {
            continue; // the header and the separator
        };
        let mut words = command.split_whitespace();
        assert_eq!(words.next(), Some("sfc"), "{line}");
        let args = words
            .map(|w| {
                if w.starts_with("bad-input/") || w.starts_with("cases/") {
                    fixtures.join(w).to_string_lossy().into_owned()
                } else {
                    w.to_string()
                }
            })
            .collect();
        out.push(Row {
            kind: kind.trim().to_string(),
            args,
            exit,
            needle,
            stdout,
        });
    }
    out
}

#[test]
fn every_row_of_the_bad_input_table_holds() {
    let rows = rows();
    assert!(rows.len() >= 40, "the table has {} rows", rows.len());
    let mut failures = Vec::new();
    for row in &rows {
        let out = Command::new(env!("CARGO_BIN_EXE_sfc"))
            .args(&row.args)
            .output()
            .expect("sfc runs");
        let err = String::from_utf8_lossy(&out.stderr);
        let problems = [
            (out.status.code() != Some(row.exit)).then(|| format!("exit {:?}", out.status.code())),
            (err.lines().count() != 1).then(|| format!("{} lines on stderr", err.lines().count())),
            (!err.contains(&row.needle)).then(|| format!("stderr lacks `{}`", row.needle)),
            match &row.stdout {
                None => (!out.stdout.is_empty()).then(|| "stdout not empty".to_string()),
                Some(text) => (!String::from_utf8_lossy(&out.stdout).contains(text.as_str()))
                    .then(|| format!("stdout lacks `{text}`")),
            },
            err.contains("panicked").then(|| "panic".to_string()),
        ];
        let problems: Vec<String> = problems.into_iter().flatten().collect();
        if !problems.is_empty() {
            failures.push(format!(
                "{}: {}: {}",
                row.kind,
                problems.join(", "),
                err.trim()
            ));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn the_good_fixture_is_good() {
    let good = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/bad-input/good.json");
    for args in [
        vec!["inspect"],
        vec!["closure"],
        vec!["solve", "--method", "polar"],
        vec!["solve", "--method", "socp"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_sfc"))
            .arg(args[0])
            .arg(&good)
            .args(&args[1..])
            .output()
            .expect("sfc runs");
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        assert!(!v.is_null());
    }
}
