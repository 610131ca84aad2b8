//! The `sfc` binary against its contract (the flags and outputs users' scripts rely on): every
//! test runs the real executable.

use serde_json::Value;
use std::io::Write;
use std::process::{Command, Output, Stdio};

fn sfc(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sfc"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sfc runs");
    if let Some(text) = stdin {
        // sfc may exit (on a bad flag) before it reads: a broken pipe here is not a failure.
        let _ = child
            .stdin
            .take()
            .expect("stdin")
            .write_all(text.as_bytes());
    } else {
        drop(child.stdin.take());
    }
    child.wait_with_output().expect("sfc exits")
}

fn json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "sfc failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn flask_file(points: &str) -> String {
    let out = sfc(&["scenario", "flask", "--points", points], None);
    String::from_utf8(json_ok(out)).expect("utf-8")
}

fn json_ok(out: Output) -> Vec<u8> {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// Checks a refused input: exit status 2, one line on stderr naming `needle`, no panic.
fn refused(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(err.contains(needle), "stderr should name `{needle}`: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn scenario_flask_gives_the_check_value_at_t0() {
    let v: Value = serde_json::from_str(&flask_file("301")).expect("JSON");
    assert_eq!(v["wrenches"].as_array().map(Vec::len), Some(301));
    assert_eq!(v["times"][300].as_f64(), Some(3.0));
    let w: Vec<f64> = v["wrenches"][0]
        .as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    // The file holds w_ext = -w; the paper's check value (docs/equations.md) is w.
    let expect = [-0.3185, 0.0, 0.9328, 0.0, 0.2884, 0.0];
    for i in 0..6 {
        assert!((-w[i] - expect[i]).abs() < 5e-5, "{w:?}");
    }
}

#[test]
fn inspect_shows_36_primitive_wrenches_and_the_printed_grasp_matrices() {
    let file = flask_file("3");
    let v = json(&sfc(
        &["inspect", "-", "--j", "10", "--k", "1"],
        Some(&file),
    ));
    assert_eq!(v["primitive_wrenches"].as_u64(), Some(36));
    assert_eq!(v["W"].as_array().map(Vec::len), Some(36));
    assert!(
        v["W"]
            .as_array()
            .expect("W")
            .iter()
            .all(|r| r.as_array().map(Vec::len) == Some(6))
    );
    let g2 = &v["contacts"][1]["grasp_matrix"];
    assert_eq!(v["contacts"][1]["edges"].as_u64(), Some(12));
    // Row 4 of G_2 as docs/equations.md prints it: [-90.93, -13.86, 52.50, 0.50].
    let row: Vec<f64> = (0..4).map(|k| g2[3][k].as_f64().expect("number")).collect();
    for (x, p) in row.iter().zip([-90.93, -13.86, 52.50, 0.50]) {
        assert!((x - p).abs() <= 0.005, "{row:?}");
    }
}

#[test]
fn solve_polar_on_the_flask() {
    let file = flask_file("31");
    let v = json(&sfc(
        &["solve", "-", "--method", "polar", "--j", "10", "--k", "1"],
        Some(&file),
    ));
    assert_eq!(v["method"], "polar");
    let points = v["points"].as_array().expect("points");
    assert_eq!(points.len(), 31);
    assert!((points[0]["s"].as_f64().expect("s") - 15.693).abs() < 5e-4);
    assert!(points.iter().all(|p| p["status"] == "optimal"));
    assert_eq!(points[0]["forces"].as_array().map(Vec::len), Some(3));
    let summary = json(&sfc(
        &["solve", "-", "--method", "polar", "--summary"],
        Some(&file),
    ));
    assert_eq!(summary["optimal"].as_u64(), Some(31));
    assert!(summary["s_sum"].as_f64().expect("sum") > 0.0);
}

/// `--bracket`: every point carries `s_lower <= s` and `gap = s / s_lower - 1`, and the exact
/// SOCP (run through the same binary) lies in the bracket.
#[test]
fn solve_polar_with_the_bracket_holds_the_exact_socp() {
    let file = flask_file("31");
    let args = [
        "solve",
        "-",
        "--method",
        "polar",
        "--j",
        "10",
        "--k",
        "1",
        "--bracket",
    ];
    let v = json(&sfc(&args, Some(&file)));
    let exact = json(&sfc(&["solve", "-", "--method", "socp"], Some(&file)));
    let points = v["points"].as_array().expect("points");
    let socp = exact["points"].as_array().expect("points");
    assert_eq!(points.len(), 31);
    for (p, e) in points.iter().zip(socp) {
        let s = p["s"].as_f64().expect("s");
        let lo = p["s_lower"].as_f64().expect("s_lower");
        let gap = p["gap"].as_f64().expect("gap");
        let se = e["s"].as_f64().expect("exact s");
        assert!(
            lo <= se * (1.0 + 1e-6) && se <= s * (1.0 + 1e-6),
            "{lo} {se} {s}"
        );
        assert!((gap - (s / lo - 1.0)).abs() < 1e-12);
        // The paper's J = 10: the bicone's polygon ratio 1 / cos(18 deg) - 1 = 5.1% bounds it.
        assert!(gap > 0.0 && gap < 0.06, "{gap}");
    }
    let summary = json(&sfc(&[&args[..], &["--summary"]].concat(), Some(&file)));
    assert!(summary["gap_max"].as_f64().expect("gap_max") < 0.06);
}

/// `sfc recommend`: the contract's fields; `excess_max` only with `--exact`.
#[test]
fn recommend_prints_the_cheapest_certified_cell() {
    let file = flask_file("31");
    let v = json(&sfc(
        &["recommend", "-", "--tolerance", "0.01"],
        Some(&file),
    ));
    for key in [
        "j",
        "k",
        "edges_per_contact",
        "primitive_wrenches",
        "gap_max",
    ] {
        assert!(v[key].is_number(), "{key}: {v}");
    }
    assert!(v.get("excess_max").is_none());
    assert!(v["gap_max"].as_f64().expect("gap") <= 0.01);
    assert_eq!(v["k"].as_u64(), Some(1), "the bicone has no K");
    let e = json(&sfc(
        &["recommend", "-", "--tolerance", "0.01", "--exact"],
        Some(&file),
    ));
    assert!(e["excess_max"].as_f64().expect("excess") <= 0.01);
    assert!(e["primitive_wrenches"].as_u64() <= v["primitive_wrenches"].as_u64());
}

const OPPOSED: &str = r#"{"name": "opposed", "contacts": [
  {"position": [20, 0, 0], "normal": [-1, 0, 0], "model": "frictionless"},
  {"position": [-20, 0, 0], "normal": [1, 0, 0], "model": "frictionless"}],
  "wrenches": [[3, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]]}"#;

#[test]
fn closure_of_the_flask_and_of_two_opposed_frictionless_fingers() {
    let file = flask_file("2");
    let v = json(&sfc(&["closure", "-"], Some(&file)));
    assert_eq!(v["force_closure"], true);
    let v = json(&sfc(&["closure", "-"], Some(OPPOSED)));
    assert_eq!(v["force_closure"], false);
    assert_eq!(v["primitive_wrenches"].as_u64(), Some(2));
}

#[test]
fn a_grasp_that_is_not_force_closure_solves_what_it_can() {
    let v = json(&sfc(&["solve", "-", "--method", "polar"], Some(OPPOSED)));
    let p = v["points"].as_array().expect("points");
    assert_eq!(p[0]["status"], "optimal");
    assert!((p[0]["s"].as_f64().expect("s") - 3.0).abs() < 1e-12);
    assert_eq!(p[1]["status"], "infeasible");
    assert!(p[1]["s"].is_null());
    assert_eq!(p[2]["status"], "optimal");
    assert_eq!(p[2]["s"].as_f64(), Some(0.0));
}

const GOOD: &str = r#"{"name": "one", "contacts": [
  {"position": [16, 0, 105], "normal": [-1, 0, 0], "tangent": [0, 0, 1],
   "model": "soft-linear", "mu": 0.2, "mu_s": 0.4}],
  "wrenches": [[-0.3185, 0, 0.9328, 0, 0.2884, 0]]}"#;

#[test]
fn bad_scenario_files_are_refused_with_the_field_named() {
    let cases = [
        (GOOD.replace("\"mu_s\"", "\"mu_z\""), "mu_z"),
        (GOOD.replace("\"mu\": 0.2, ", ""), "contacts[0].mu"),
        (GOOD.replace("0.2884, 0]", "0.2884]"), "wrenches[0]"),
        (GOOD[..40].to_string(), "EOF"),
        ("not json".to_string(), "expected"),
    ];
    for (text, needle) in &cases {
        for cmd in ["inspect", "closure"] {
            refused(&sfc(&[cmd, "-"], Some(text)), needle);
        }
        refused(
            &sfc(&["solve", "-", "--method", "polar"], Some(text)),
            needle,
        );
    }
}

#[test]
fn bad_flags_are_refused() {
    refused(&sfc(&["inspect", "-", "--j", "2"], Some(GOOD)), "--j");
    refused(&sfc(&["inspect", "-", "--k", "0"], Some(GOOD)), "--k");
    refused(
        &sfc(&["solve", "-", "--method", "simplex"], Some(GOOD)),
        "--method",
    );
    refused(
        &sfc(
            &["solve", "-", "--method", "polar", "--backend", "x"],
            Some(GOOD),
        ),
        "--backend",
    );
    refused(&sfc(&["scenario", "flask", "--mu", "-1"], None), "--mu");
    refused(
        &sfc(&["scenario", "flask", "--points", "0"], None),
        "--points",
    );
    refused(
        &sfc(&["inspect", "/nonexistent/file.json"], None),
        "/nonexistent/file.json",
    );
}

#[test]
fn every_method_solves_the_flask_and_agrees_on_the_opposed_fingers() {
    let file = flask_file("11");
    let polar = json(&sfc(
        &["solve", "-", "--method", "polar", "--j", "10", "--k", "1"],
        Some(&file),
    ));
    let l1lp = json(&sfc(
        &["solve", "-", "--method", "l1lp", "--j", "10", "--k", "1"],
        Some(&file),
    ));
    let socp = json(&sfc(&["solve", "-", "--method", "socp"], Some(&file)));
    for i in 0..11 {
        let p = polar["points"][i]["s"].as_f64().expect("s");
        let l = l1lp["points"][i]["s"].as_f64().expect("s");
        let e = socp["points"][i]["s"].as_f64().expect("s");
        assert!((p - l).abs() <= 1e-7 * p, "{p} vs {l}");
        assert!(e <= p * (1.0 + 1e-8), "exact {e} above linearized {p}");
    }
    let scenario: serde_json::Value = serde_json::from_str(OPPOSED).expect("json");
    let w: Vec<f64> = scenario["wrenches"][1]
        .as_array()
        .expect("wrench")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    for method in ["polar", "l1lp", "socp"] {
        let v = json(&sfc(&["solve", "-", "--method", method], Some(OPPOSED)));
        let p = v["points"].as_array().expect("points");
        assert_eq!(p[0]["status"], "optimal", "{method}");
        assert_eq!(p[1]["status"], "infeasible", "{method}");
        assert!(p[1]["s"].is_null());
        // The certificate: u with -w^T u at least 1e8 times the wrench (size 1 N here).
        let u: Vec<f64> = p[1]["certificate"]
            .as_array()
            .unwrap_or_else(|| panic!("{method}: no certificate"))
            .iter()
            .map(|x| x.as_f64().expect("number"))
            .collect();
        assert_eq!(u.len(), 6, "{method}");
        let objective: f64 = -w.iter().zip(&u).map(|(a, b)| a * b).sum::<f64>();
        assert!(objective >= 1e8 * (1.0 - 1e-9), "{method}: {objective:e}");
        assert!(p[0].get("certificate").is_none(), "{method}");
    }
}

#[test]
fn socp_backends_native_and_clarabel_agree_and_native_is_the_default() {
    let file = flask_file("11");
    let default = json(&sfc(&["solve", "-", "--method", "socp"], Some(&file)));
    let native = json(&sfc(
        &["solve", "-", "--method", "socp", "--backend", "native"],
        Some(&file),
    ));
    let clarabel = json(&sfc(
        &["solve", "-", "--method", "socp", "--backend", "clarabel"],
        Some(&file),
    ));
    assert_eq!(default["method"], "socp");
    assert_eq!(clarabel["method"], "socp-clarabel");
    for i in 0..11 {
        let d = default["points"][i]["s"].as_f64().expect("s");
        let n = native["points"][i]["s"].as_f64().expect("s");
        let c = clarabel["points"][i]["s"].as_f64().expect("s");
        assert_eq!(d, n);
        assert!((n - c).abs() <= 1e-8 * c, "native {n}, clarabel {c}");
    }
    for backend in ["native", "clarabel"] {
        let v = json(&sfc(
            &["solve", "-", "--method", "socp", "--backend", backend],
            Some(OPPOSED),
        ));
        let p = v["points"].as_array().expect("points");
        assert_eq!(p[1]["status"], "infeasible", "{backend}");
    }
}

#[test]
fn a_backend_that_is_not_compiled_in_is_a_clear_error() {
    refused(
        &sfc(
            &["solve", "-", "--method", "l1lp", "--backend", "cplex"],
            Some(GOOD),
        ),
        "--backend",
    );
    if !sfc_l1lp::BACKENDS.contains(&"highs") {
        refused(
            &sfc(
                &["solve", "-", "--method", "l1lp", "--backend", "highs"],
                Some(GOOD),
            ),
            "highs",
        );
    }
    refused(
        &sfc(
            &["solve", "-", "--method", "socp", "--backend", "mosek"],
            Some(GOOD),
        ),
        "--backend",
    );
}

/// `--format jsonl` is the document's points, one per line, with `i` (and `t`); `--format csv` is
/// the same numbers in columns; both on a trajectory with times and on an infeasible wrench.
#[test]
fn jsonl_and_csv_hold_what_the_document_holds() {
    let flask = flask_file("7");
    // A weight along z cannot be held by two fingers pressing along x without friction.
    let opposed = r#"{"contacts": [
        {"position": [10, 0, 0], "normal": [-1, 0, 0], "model": "frictionless"},
        {"position": [-10, 0, 0], "normal": [1, 0, 0], "model": "frictionless"}],
        "wrenches": [[0, 0, -1, 0, 0, 0], [0, 0, 0, 0, 0, 0]]}"#;
    for (file, extra) in [(flask.as_str(), &["--bracket"][..]), (opposed, &[][..])] {
        let base = ["solve", "-", "--method", "polar", "--j", "6", "--k", "1"];
        fn args<'a>(base: &[&'a str], extra: &[&'a str], more: &[&'a str]) -> Vec<&'a str> {
            [base, extra, more].concat()
        }
        let args = |more: &[&'static str]| args(&base, extra, more);
        let doc = json(&sfc(&args(&[]), Some(file)));
        let points = doc["points"].as_array().expect("points").clone();
        let lines = json_ok(sfc(&args(&["--format", "jsonl"]), Some(file)));
        let lines: Vec<Value> = String::from_utf8_lossy(&lines)
            .lines()
            .map(|l| serde_json::from_str(l).expect("each line is JSON"))
            .collect();
        assert_eq!(lines.len(), points.len());
        for (i, (line, point)) in lines.iter().zip(&points).enumerate() {
            let mut point = point.clone();
            point["i"] = serde_json::json!(i);
            assert_eq!(line, &point);
        }
        let csv = String::from_utf8(json_ok(sfc(&args(&["--format", "csv"]), Some(file))))
            .expect("utf-8");
        let mut rows = csv.lines();
        let header: Vec<&str> = rows.next().expect("a header").split(',').collect();
        assert_eq!(
            header[..7],
            [
                "i",
                "t",
                "status",
                "s",
                "pivots",
                "iterations",
                "step4_corrections"
            ]
        );
        let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
        for (row, point) in rows.zip(&points) {
            let cells: Vec<&str> = row.split(',').collect();
            assert_eq!(cells.len(), header.len(), "{row}");
            assert_eq!(
                cells[col("status")],
                point["status"].as_str().expect("status")
            );
            let num = |c: &str| -> Option<f64> { c.parse().ok() };
            assert_eq!(num(cells[col("s")]), point["s"].as_f64());
            assert_eq!(num(cells[col("t")]), point["t"].as_f64());
            if point["status"] == "optimal" {
                assert_eq!(num(cells[col("f1_o")]), point["forces"][1][1].as_f64());
            }
            if !extra.is_empty() {
                assert_eq!(num(cells[col("s_lower")]), point["s_lower"].as_f64());
                assert_eq!(num(cells[col("gap")]), point["gap"].as_f64());
            }
        }
    }
}

/// A long trajectory (its points formatted on a second thread, its summary read while it is
/// solved) is written as its first part alone is, point for point, and its summary is the sum of
/// its points; a bad wrench far into it is refused by index, with nothing written.
#[test]
fn a_long_trajectory_is_written_and_summarized_as_its_parts() {
    let long: Value = serde_json::from_str(&flask_file("5000")).expect("a scenario");
    let mut short = long.clone();
    for key in ["wrenches", "times"] {
        short[key].as_array_mut().expect(key).truncate(3000);
    }
    let long_text = serde_json::to_string_pretty(&long).expect("JSON");
    let long_path = write_temp("long.json", &long_text);
    let long_path = long_path.to_str().expect("a path");
    let short_path = write_temp("short.json", &short.to_string());
    let short_path = short_path.to_str().expect("a path");
    let base = ["solve", "--method", "polar", "--j", "8", "--k", "1"];
    let run = |file: &str, more: &[&str]| {
        let text = json_ok(sfc(&[&base[..], &[file], more].concat(), None));
        String::from_utf8(text).expect("utf-8")
    };
    for format in ["jsonl", "csv"] {
        let (long_out, short_out) = (
            run(long_path, &["--format", format]),
            run(short_path, &["--format", format]),
        );
        let extra = usize::from(format == "csv");
        assert_eq!(long_out.lines().count(), 5000 + extra);
        let prefix: Vec<&str> = long_out.lines().take(3000 + extra).collect();
        assert_eq!(prefix, short_out.lines().collect::<Vec<_>>(), "{format}");
    }
    let lines: Vec<Value> = run(long_path, &["--format", "jsonl"])
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON"))
        .collect();
    let doc: Value = serde_json::from_str(&run(long_path, &[])).expect("JSON");
    let points = doc["points"].as_array().expect("points");
    assert_eq!(points.len(), 5000);
    for (i, (line, point)) in lines.iter().zip(points).enumerate() {
        let mut point = point.clone();
        point["i"] = serde_json::json!(i);
        assert_eq!(line, &point);
    }
    let s_sum: f64 = lines.iter().map(|l| l["s"].as_f64().expect("s")).sum();
    for summary in [
        json(&sfc(&[&base[..], &[long_path, "--summary"]].concat(), None)),
        json(&sfc(
            &[&base[..], &["-", "--summary"]].concat(),
            Some(&long_text),
        )),
    ] {
        assert_eq!(summary["points"], 5000);
        assert_eq!(summary["optimal"], 5000);
        assert_eq!(summary["s_sum"].as_f64(), Some(s_sum));
    }
    let mut bad = long.clone();
    bad["wrenches"][4500][2] = serde_json::json!(1e300);
    let bad_path = write_temp(
        "bad-long.json",
        &serde_json::to_string_pretty(&bad).expect("JSON"),
    );
    let bad_path = bad_path.to_str().expect("a path");
    for more in [&["--summary"][..], &["--format", "jsonl"][..], &[][..]] {
        refused(
            &sfc(&[&base[..], &[bad_path], more].concat(), None),
            "wrenches[4500][2]",
        );
    }
}

/// A reader that stops early (`sfc solve ... | head -1`) ends sfc quietly: exit status 0, nothing
/// on standard error.
#[test]
fn a_closed_pipe_ends_sfc_quietly() {
    use std::io::BufRead;
    let path = write_temp("pipe.json", &flask_file("20000"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_sfc"))
        .args([
            "solve",
            path.to_str().expect("a path"),
            "--method",
            "polar",
            "--format",
            "jsonl",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sfc runs");
    let mut first = String::new();
    std::io::BufReader::new(child.stdout.take().expect("stdout"))
        .read_line(&mut first)
        .expect("a line");
    assert!(first.contains("\"i\":0"), "{first}");
    let out = child.wait_with_output().expect("sfc exits");
    assert!(out.status.success(), "{:?}", out.status);
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn write_temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sfc-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("written");
    path
}

/// Without the measured fields (the clock differs between two runs).
fn untimed(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("time_median_ns");
        o.remove("time_total_ns");
    }
    v
}

/// `sfc batch solve` and `sfc batch closure` answer every line as `sfc solve` and `sfc closure`
/// answer that grasp alone, plus `"line"`, in order, on 1 and on 2 threads.
#[test]
fn batch_equals_one_file_at_a_time() {
    let mut grasps: Vec<String> = vec![flask_file("5")];
    let seeds = sfc_scenarios::suite::random_cases(12);
    for c in seeds {
        grasps.push(
            sfc_scenarios::Scenario {
                name: c.label,
                contacts: c.contacts,
                wrenches: c.wrenches,
                times: None,
            }
            .to_json(),
        );
    }
    let compact: Vec<String> = grasps
        .iter()
        .map(|g| {
            let v: Value = serde_json::from_str(g).expect("JSON");
            v.to_string()
        })
        .collect();
    let db = write_temp("grasps.jsonl", &(compact.join("\n") + "\n"));
    let db = db.to_str().expect("a path");
    for threads in ["1", "2"] {
        for (batch, one) in [
            (
                vec![
                    "batch", "solve", db, "--method", "polar", "--j", "5", "--k", "2",
                ],
                vec!["solve", "-", "--method", "polar", "--j", "5", "--k", "2"],
            ),
            (
                vec!["batch", "solve", db, "--method", "socp", "--summary"],
                vec!["solve", "-", "--method", "socp", "--summary"],
            ),
            (
                vec!["batch", "closure", db, "--j", "4", "--k", "1"],
                vec!["closure", "-", "--j", "4", "--k", "1"],
            ),
        ] {
            let out = json_ok(sfc(&[&batch[..], &["--threads", threads]].concat(), None));
            let lines: Vec<Value> = String::from_utf8_lossy(&out)
                .lines()
                .map(|l| serde_json::from_str(l).expect("JSON"))
                .collect();
            assert_eq!(lines.len(), grasps.len(), "{batch:?}");
            for (i, (line, grasp)) in lines.iter().zip(&compact).enumerate() {
                let mut alone = json(&sfc(&one, Some(grasp)));
                alone["line"] = serde_json::json!(i + 1);
                assert_eq!(
                    untimed(line.clone()),
                    untimed(alone),
                    "{batch:?} line {}",
                    i + 1
                );
            }
        }
    }
}

/// The rows of a CSV file whose header starts with `columns`, as maps from column to field.
fn csv_rows(
    path: &std::path::Path,
    columns: &[&str],
) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).expect("the CSV file is written");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    assert!(
        header.starts_with(columns),
        "{}: header {header:?} does not start with {columns:?}",
        path.display()
    );
    lines
        .map(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            assert_eq!(fields.len(), header.len(), "{}: {l}", path.display());
            header
                .iter()
                .zip(fields)
                .map(|(h, f)| (h.to_string(), f.to_string()))
                .collect()
        })
        .collect()
}

/// `sfc study` on two trajectories (the flask in both soft models) writes every file of its
/// folder, and the excess it reports at the paper's cell (J = 10, K = 1) is the one `sfc solve`
/// gives, polar against socp, on the same file.
#[test]
fn study_writes_every_file_and_its_paper_cell_equals_sfc_solve() {
    let flask_text = flask_file("301");
    let flask = write_temp("flask.json", &flask_text);
    let other_text = String::from_utf8(json_ok(sfc(
        &[
            "scenario",
            "flask",
            "--points",
            "61",
            "--model",
            "soft-elliptic",
        ],
        None,
    )))
    .expect("utf-8");
    let other = write_temp("other.json", &other_text);
    let out = flask.with_file_name("study-quick");
    let _ = std::fs::remove_dir_all(&out);
    let args = [
        "study",
        flask.to_str().expect("a path"),
        other.to_str().expect("a path"),
        "--out",
        out.to_str().expect("a path"),
        "--grid",
        "quick",
    ];
    let v = json(&sfc(&args, None));
    for name in [
        "sweep.csv",
        "recommend.csv",
        "accuracy-vs-cost.svg",
        "accuracy-vs-cost.png",
        "bracket-vs-excess.svg",
        "bracket-vs-excess.png",
        "q1-standins.csv",
        "q1-error-vs-edges.svg",
        "q1-error-vs-edges.png",
        "flask-forces.csv",
        "fig3-flask-forces.svg",
        "fig3-flask-forces.png",
        "other-forces.csv",
        "fig3-other-forces.svg",
        "fig3-other-forces.png",
        "README.md",
    ] {
        let path = out.join(name);
        let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        assert!(len > 0, "{} is missing or empty", path.display());
        assert!(
            v["files"]
                .as_array()
                .expect("files")
                .iter()
                .any(|f| f == name),
            "stdout's files lack {name}"
        );
    }
    let sweep = csv_rows(&out.join("sweep.csv"), sfc_report::csv::SWEEP_COLUMNS);
    csv_rows(
        &out.join("recommend.csv"),
        sfc_report::csv::RECOMMEND_COLUMNS,
    );
    let forces = csv_rows(
        &out.join("flask-forces.csv"),
        sfc_report::csv::FLASK_COLUMNS,
    );
    assert_eq!(
        forces.len(),
        2 * 3 * 301,
        "polar and socp, three fingers, every point"
    );
    let paper = sweep
        .iter()
        .find(|r| {
            r["scenario"] == "flask"
                && r["method"] == "polar"
                && r["linearization"] == "paper"
                && r["j"] == "10"
                && r["k"] == "1"
        })
        .expect("the paper's cell is in the quick grid");
    let s_of = |method: &str| -> Vec<f64> {
        let v = json(&sfc(
            &["solve", "-", "--method", method, "--j", "10", "--k", "1"],
            Some(&flask_text),
        ));
        v["points"]
            .as_array()
            .expect("points")
            .iter()
            .map(|p| p["s"].as_f64().expect("every point solved"))
            .collect()
    };
    let excess: Vec<f64> = s_of("polar")
        .iter()
        .zip(s_of("socp"))
        .map(|(p, e)| p / e - 1.0)
        .collect();
    let number = |c: &str| paper[c].parse::<f64>().expect("a number");
    let max = excess.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let median = sfc_study::stats::median(&excess).expect("points");
    // Both are the same LP and SOCP optima, solved to 1e-9 relative or better.
    assert!(
        (number("excess_max") - max).abs() < 1e-8,
        "{} vs {max}",
        number("excess_max")
    );
    assert!(
        (number("excess_median") - median).abs() < 1e-8,
        "{} vs {median}",
        number("excess_median")
    );
    assert_eq!(paper["accuracy_samples"], "301");
    // The grasp's Q1 error there: `sfc quality` at the cell against its exact bracket.
    let q = json(&sfc(
        &["quality", "-", "--j", "10", "--k", "1"],
        Some(&flask_text),
    ));
    let e = json(&sfc(
        &["quality", "-", "--exact", "--tolerance", "1e-4"],
        Some(&flask_text),
    ));
    let num = |v: &serde_json::Value, key: &str| v[key].as_f64().expect(key);
    let error = 1.0 - num(&q, "q1") / (0.5 * (num(&e, "q1_lower") + num(&e, "q1_upper")));
    assert_eq!(paper["q1_samples"], "1");
    assert!(
        (number("q1_error_median") - error).abs() < 1e-9,
        "{} vs {error}",
        number("q1_error_median")
    );
    let readme = std::fs::read_to_string(out.join("README.md")).expect("README.md");
    for section in [
        "Recommended (J, K) per tolerance",
        "Where linearizing stops paying",
        "MuJoCo's and GraspIt!'s linearizations against the Pareto front",
        "The forces along the trajectories",
        "Grasp quality: Ferrari and Canny's Q1",
    ] {
        assert!(readme.contains(section), "README.md lacks {section}");
    }
}

/// `--j` and `--k` lists replace the grid's; a JSON Lines file is one set of many grasps (no
/// trajectory of its own).
#[test]
fn study_with_j_and_k_lists_and_a_grasp_database() {
    let elliptic = String::from_utf8(json_ok(sfc(
        &[
            "scenario",
            "flask",
            "--points",
            "21",
            "--model",
            "soft-elliptic",
        ],
        None,
    )))
    .expect("utf-8");
    let other = write_temp("lists-other.json", &elliptic);
    let line: Value = serde_json::from_str(&flask_file("5")).expect("JSON");
    let db: String = (0..3).map(|_| format!("{line}\n")).collect();
    let db = write_temp("study-grasps.jsonl", &db);
    let out = other.with_file_name("study-lists");
    let _ = std::fs::remove_dir_all(&out);
    let v = json(&sfc(
        &[
            "study",
            other.to_str().expect("a path"),
            db.to_str().expect("a path"),
            "--out",
            out.to_str().expect("a path"),
            "--grid",
            "quick",
            "--j",
            "4,8,16",
            "--k",
            "1,2",
            "--methods",
            "polar,l1lp-microlp",
        ],
        None,
    ));
    let sets = v["sets"].as_array().expect("sets");
    assert_eq!(sets.len(), 2);
    assert_eq!(sets[1]["set"], "study-grasps");
    assert_eq!(sets[1]["grasps"], 3);
    assert_eq!(sets[1]["wrenches"], 15);
    let sweep = csv_rows(&out.join("sweep.csv"), sfc_report::csv::SWEEP_COLUMNS);
    let mut cells: Vec<(String, String, String)> = sweep
        .iter()
        .filter(|r| r["method"] == "polar" && r["linearization"] == "paper")
        .map(|r| (r["scenario"].clone(), r["j"].clone(), r["k"].clone()))
        .collect();
    cells.sort();
    let mut expected = Vec::new();
    for j in ["16", "4", "8"] {
        expected.push(("study-grasps".to_string(), j.to_string(), "1".to_string()));
    }
    for j in ["16", "4", "8"] {
        for k in ["1", "2"] {
            expected.push(("lists-other".to_string(), j.to_string(), k.to_string()));
        }
    }
    expected.sort();
    assert_eq!(cells, expected);
    // polar, l1lp-microlp and the exact reference (always run); polar-warm was not asked for.
    assert!(sweep.iter().any(|r| r["method"] == "l1lp-microlp"));
    assert!(sweep.iter().any(|r| r["method"] == "socp"));
    assert!(!sweep.iter().any(|r| r["method"] == "polar-warm"));
    assert!(out.join("lists-other-forces.csv").exists());
    assert!(!out.join("study-grasps-forces.csv").exists());
    for name in ["accuracy-vs-cost.png", "bracket-vs-excess.svg", "README.md"] {
        assert!(out.join(name).exists(), "{name}");
    }
}

/// The grasp of `tests/cases/undecidable.json` (docs/bad-input.md, "Points a method cannot
/// answer"): its second wrench no method can decide.
fn undecidable() -> String {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/undecidable.json");
    std::fs::read_to_string(path).expect("the case file")
}

/// Exit status 1, one line on stderr naming the first point not answered.
fn not_answered(out: &Output, method: &str) -> String {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("1 point not answered (1 unproven, 0 failed); the first: wrenches[1]")
            && err.contains(method),
        "{err}"
    );
    String::from_utf8(out.stdout.clone()).expect("utf-8")
}

/// An undecidable wrench between two ordinary ones: in every format, three points, the middle
/// one `unproven` with the method's message, the other two answered as they are alone; exit
/// status 1; the JSON parses.
#[test]
fn an_undecidable_wrench_costs_no_other_point_its_answer() {
    let file = undecidable();
    let scenario: Value = serde_json::from_str(&file).expect("JSON");
    for (method, backend) in [
        ("polar", None),
        ("l1lp", None),
        ("l1lp", Some("clarabel")),
        ("socp", None),
        ("socp", Some("clarabel")),
    ] {
        let mut args = vec!["solve", "-", "--method", method];
        if let Some(b) = backend {
            args.extend(["--backend", b]);
        }
        let name = match (method, backend) {
            ("l1lp", None) => "l1lp-microlp".to_string(),
            ("socp", Some(b)) => format!("socp-{b}"),
            (m, Some(b)) => format!("{m}-{b}"),
            (m, None) => m.to_string(),
        };
        let doc: Value = serde_json::from_str(&not_answered(&sfc(&args, Some(&file)), &name))
            .expect("the document is complete JSON");
        let points = doc["points"].as_array().expect("points");
        assert_eq!(points.len(), 3, "{name}");
        let statuses: Vec<&str> = points
            .iter()
            .map(|p| p["status"].as_str().expect("a status"))
            .collect();
        assert_eq!(statuses, ["optimal", "unproven", "optimal"], "{name}");
        assert!(points[1]["s"].is_null() && points[1]["forces"] == serde_json::json!([]));
        assert!(
            points[1]["error"]
                .as_str()
                .expect("an error")
                .starts_with(&name),
            "{name}"
        );
        assert!(
            (points[0]["s"].as_f64().expect("s") - 1.0).abs() < 1e-9,
            "{name}"
        );
        assert_eq!(points[2]["s"].as_f64(), Some(0.0), "{name}");
        // Each answered point is what that wrench alone gets.
        for i in [0, 2] {
            let mut alone = scenario.clone();
            alone["wrenches"] = serde_json::json!([scenario["wrenches"][i]]);
            let one = json(&sfc(&args, Some(&alone.to_string())));
            assert_eq!(one["points"][0], points[i], "{name} wrench {i}");
        }
        let jsonl = not_answered(
            &sfc(&[&args[..], &["--format", "jsonl"]].concat(), Some(&file)),
            &name,
        );
        let lines: Vec<Value> = jsonl
            .lines()
            .map(|l| serde_json::from_str(l).expect("JSON"))
            .collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[1]["status"], "unproven");
        assert_eq!(lines[2]["i"], 2);
        let csv = not_answered(
            &sfc(&[&args[..], &["--format", "csv"]].concat(), Some(&file)),
            &name,
        );
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(rows.len(), 4, "{csv}");
        assert!(rows[0].ends_with(",error"), "{}", rows[0]);
        assert!(
            rows[2].starts_with("1,,unproven,") && rows[2].ends_with('"'),
            "{}",
            rows[2]
        );
        assert!(rows[3].starts_with("2,,optimal,0.0,"), "{}", rows[3]);
        let summary: Value = serde_json::from_str(&not_answered(
            &sfc(&[&args[..], &["--summary"]].concat(), Some(&file)),
            &name,
        ))
        .expect("JSON");
        assert_eq!(
            (
                &summary["points"],
                &summary["optimal"],
                &summary["infeasible"],
                &summary["unproven"],
                &summary["failed"]
            ),
            (
                &serde_json::json!(3),
                &serde_json::json!(2),
                &serde_json::json!(0),
                &serde_json::json!(1),
                &serde_json::json!(0)
            ),
            "{name}"
        );
    }
}

/// The same in a batch, and in a trajectory long enough to be formatted on a second thread:
/// every line and every point is written.
#[test]
fn an_undecidable_wrench_in_a_batch_and_a_long_trajectory() {
    let file = undecidable();
    let scenario: Value = serde_json::from_str(&file).expect("JSON");
    let good: Value = serde_json::from_str(&flask_file("3")).expect("JSON");
    let db = write_temp(
        "undecidable.jsonl",
        &format!("{}\n{}\n{}\n", good, scenario, good),
    );
    for threads in ["1", "2"] {
        let out = sfc(
            &[
                "batch",
                "solve",
                db.to_str().expect("a path"),
                "--method",
                "polar",
                "--threads",
                threads,
            ],
            None,
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(
            err.contains("in 1 line; the first: line 2, wrenches[1]: polar"),
            "{err}"
        );
        let lines: Vec<Value> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(|l| serde_json::from_str(l).expect("JSON"))
            .collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[1]["points"][1]["status"], "unproven");
        assert_eq!(lines[1]["points"].as_array().map(Vec::len), Some(3));
        assert_eq!(lines[2]["points"].as_array().map(Vec::len), Some(3));
    }
    // 6000 points, the undecidable one at 4500: the formatting thread's path.
    let mut long = scenario.clone();
    let mut wrenches = vec![scenario["wrenches"][0].clone(); 6000];
    wrenches[4500] = scenario["wrenches"][1].clone();
    long["wrenches"] = Value::Array(wrenches);
    for format in ["json", "jsonl"] {
        let out = sfc(
            &["solve", "-", "--method", "polar", "--format", format],
            Some(&long.to_string()),
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains("wrenches[4500]"), "{err}");
        let text = String::from_utf8_lossy(&out.stdout);
        let statuses: Vec<String> = if format == "json" {
            let doc: Value = serde_json::from_str(&text).expect("complete JSON");
            doc["points"]
                .as_array()
                .expect("points")
                .iter()
                .map(|p| p["status"].to_string())
                .collect()
        } else {
            text.lines()
                .map(|l| serde_json::from_str::<Value>(l).expect("JSON")["status"].to_string())
                .collect()
        };
        assert_eq!(statuses.len(), 6000);
        assert_eq!(
            statuses.iter().filter(|s| *s == "\"optimal\"").count(),
            5999
        );
        assert_eq!(statuses[4500], "\"unproven\"");
    }
}

/// `--gradient`: each optimal point's `grad` has the scenario's shape and equals a central
/// difference of `s` in the wrench (the file moved by hand, solved again); csv is refused.
#[test]
fn solve_with_the_gradient_gives_ds_by_each_field() {
    let file = flask_file("2");
    let doc: Value = serde_json::from_str(&file).expect("json");
    for method in ["polar", "l1lp", "socp"] {
        let out = json(&sfc(
            &["solve", "-", "--method", method, "--gradient"],
            Some(&file),
        ));
        let p = &out["points"][1];
        let g = &p["grad"];
        assert_eq!(g["wrench"].as_array().map(Vec::len), Some(6), "{method}");
        for key in ["position", "normal", "mu", "mu_s"] {
            assert_eq!(g[key].as_array().map(Vec::len), Some(3), "{method} {key}");
        }
        // d s / d w_0 by a central difference of the file.
        let w0 = doc["wrenches"][1][0].as_f64().expect("w");
        let h = 1e-5 * w0.abs().max(1.0);
        let at = |x: f64| {
            let mut d = doc.clone();
            d["wrenches"] = serde_json::json!([doc["wrenches"][1].clone()]);
            if let Some(o) = d.as_object_mut() {
                o.remove("times");
            }
            d["wrenches"][0][0] = serde_json::json!(x);
            let o = json(&sfc(
                &["solve", "-", "--method", method],
                Some(&d.to_string()),
            ));
            o["points"][0]["s"].as_f64().expect("s")
        };
        let fd = (at(w0 + h) - at(w0 - h)) / (2.0 * h);
        let analytic = g["wrench"][0].as_f64().expect("g");
        assert!(
            (analytic - fd).abs() <= 1e-5 * fd.abs().max(1.0),
            "{method}: {analytic} against {fd}"
        );
    }
    refused(
        &sfc(
            &[
                "solve",
                "-",
                "--method",
                "polar",
                "--gradient",
                "--format",
                "csv",
            ],
            Some(&file),
        ),
        "--gradient",
    );
}
