//! The README.md of a study's folder: the findings in numbers, computed from the study's rows
//! (never typed in), with the command that regenerates them, the machine and the versions.
//! [`readme`] writes reports/README.md (the built-in sets, the scaling study, the paper's
//! figures); [`user_readme`] the folder of `sfc study` on a user's files. The tables they share
//! (the recommendations, MuJoCo and GraspIt! against the front, the exact answer against the
//! linearized one) are one function each.

use sfc_study::Study;
use sfc_study::recommend::{Judge, pareto};
use sfc_study::sweep::SweepRow;
use std::fmt::Write as _;
use std::time::Duration;

fn pct(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_infinite() => "inf".to_string(),
        Some(v) => format!("{:.3}%", v * 100.0),
        None => "-".to_string(),
    }
}

fn us(ns: Option<f64>) -> String {
    match ns {
        Some(v) if v < 1e4 => format!("{:.3} us", v / 1e3),
        Some(v) if v < 1e7 => format!("{:.1} us", v / 1e3),
        Some(v) => format!("{:.1} ms", v / 1e6),
        None => "-".to_string(),
    }
}

fn cell(r: &SweepRow) -> String {
    match r.linearization.as_str() {
        "graspit" => "GraspIt! rings".to_string(),
        _ => format!(
            "J = {}, K = {}",
            r.j.map_or("-".into(), |v| v.to_string()),
            r.k.map_or("-".into(), |v| v.to_string())
        ),
    }
}

/// Where a folder of reports comes from: the command that regenerates it and what ran it.
#[derive(Debug, Clone, Default)]
pub struct Provenance {
    /// The command that regenerates the folder, as a reader types it.
    pub command: String,
    /// A line under the command, if any.
    pub note: Option<String>,
    /// The source revision (git), where known.
    pub revision: Option<String>,
    /// A small grid (`--quick`, `--grid quick`): the numbers show the pipeline, not the findings.
    pub quick: bool,
    /// How long the study took.
    pub elapsed: Duration,
}

fn command(out: &mut String, prov: &Provenance) {
    let _ = writeln!(out, "```\n{}\n```\n", prov.command);
    if let Some(note) = &prov.note {
        let _ = writeln!(out, "{note}\n");
    }
}

/// The date, the revision, the machine, the toolchain and the solvers' versions.
fn environment(out: &mut String, prov: &Provenance) {
    let _ = writeln!(
        out,
        "- Generated: {} ({}), the study took {:.1} s.\n- Machine: {}.\n- Toolchain: {}.\n- Solvers and libraries (Cargo.lock): {}.\n- Timing: in-process, single-threaded, one method at a time (the accuracy pass alone runs in parallel); medians. The machine is shared, so absolute times move between runs by 10-30%; ratios measured in one run are steadier.\n",
        run("date", &["-u", "+%Y-%m-%d %H:%M UTC"]),
        match &prov.revision {
            Some(r) => format!("sfc {}, git {r}", env!("CARGO_PKG_VERSION")),
            None => format!("sfc {}", env!("CARGO_PKG_VERSION")),
        },
        prov.elapsed.as_secs_f64(),
        machine(),
        run("rustc", &["--version"]),
        lock_versions()
            .iter()
            .map(|(n, v)| format!("{n} {v}"))
            .collect::<Vec<_>>()
            .join(", "),
    );
}

fn run(cmd: &str, args: &[&str]) -> String {
    std::process::Command::new(cmd)
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".to_string())
}

fn machine() -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let cpu = cpuinfo
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split(':').nth(1))
        .map_or("unknown CPU".to_string(), |s| s.trim().to_string());
    let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
    let mem = meminfo
        .lines()
        .find(|l| l.starts_with("MemTotal"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|kb| kb.parse::<f64>().ok())
        .map_or("unknown".to_string(), |kb| {
            format!("{:.0} GiB", kb / 1024.0 / 1024.0)
        });
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} cores available, {mem} memory")
}

fn lock_versions() -> Vec<(String, String)> {
    // The workspace's lock file, read when this crate is compiled: the versions built in.
    let text = include_str!("../../../Cargo.lock");
    let wanted = [
        "clarabel",
        "microlp",
        "highs",
        "highs-sys",
        "faer",
        "nalgebra",
        "plotters",
        "rayon",
    ];
    let mut out = Vec::new();
    let mut name = String::new();
    for line in text.lines() {
        if let Some(n) = line.strip_prefix("name = ") {
            name = n.trim_matches('"').to_string();
        } else if let Some(v) = line.strip_prefix("version = ")
            && wanted.contains(&name.as_str())
            && !out.iter().any(|(n, _)| n == &name)
        {
            out.push((name.clone(), v.trim_matches('"').to_string()));
        }
    }
    out
}

/// The paper's example cell on the flask, per model.
fn paper_cells(study: &Study) -> Vec<&SweepRow> {
    study
        .sweep
        .iter()
        .filter(|r| {
            r.scenario == "flask"
                && r.method == "polar"
                && r.linearization == "paper"
                && r.j == Some(10)
                && r.k == Some(1)
        })
        .collect()
}

/// The headline table: every method on the paper's example (flask, soft-linear, J = 10, K = 1).
pub fn headline(study: &Study) -> String {
    let mut out = String::new();
    let rows: Vec<&SweepRow> = study
        .sweep
        .iter()
        .filter(|r| {
            r.scenario == "flask"
                && r.model == "soft-linear"
                && ((r.j == Some(10) && r.k == Some(1) && r.linearization == "paper")
                    || r.method == "socp")
        })
        .collect();
    let polar = rows
        .iter()
        .find(|r| r.method == "polar")
        .and_then(|r| r.time_median_ns);
    let _ = writeln!(
        out,
        "| method (flask, soft-linear, J = 10, K = 1) | median time per solve | vs polar cold | median pivots / iterations | excess p95 | max |\n|---|---|---|---|---|---|"
    );
    for r in rows {
        let ratio = match (r.time_median_ns, polar) {
            (Some(t), Some(p)) if p > 0.0 => format!("{:.1}x", t / p),
            _ => "-".to_string(),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} |",
            r.method,
            us(r.time_median_ns),
            ratio,
            r.iterations_median
                .map_or("-".into(), |v| format!("{v:.0}")),
            if r.method == "socp" {
                "(reference)".to_string()
            } else {
                pct(r.excess_p95)
            },
            if r.method == "socp" {
                "".to_string()
            } else {
                pct(r.excess_max)
            },
        );
    }
    out
}

/// reports/README.md: the built-in sets' findings, section by section.
pub fn readme(study: &Study, prov: &Provenance) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "# Reports: the swept-(J, K) study, the scaling study and the paper's figures\n\n\
         Everything in this folder is written by one command, on the machine below; nothing here is \
         typed by hand (this file included: its numbers are computed from the same rows as the CSV files).\n"
    );
    if prov.quick {
        let _ = writeln!(
            o,
            "**This is a `--quick` run** (a small grid for CI): the numbers show that the pipeline works, \
             not what the full study finds.\n"
        );
    }
    command(&mut o, prov);
    environment(&mut o, prov);
    let _ = writeln!(
        o,
        "## Files\n\n\
         | file | what |\n|---|---|\n\
         | `sweep.csv` | one row per scenario, model, (J, K) cell and method: excess against the exact SOCP (median, p95, max), time, pivots/iterations, Step-4 corrections, Pareto flags; for the polar rows the certified gap (median, max) and bracket violations |\n\
         | `scaling.csv` | time per solve against ml for every method, varying m and l separately, with the fitted log-log slope and its 95% interval |\n\
         | `recommend.csv` | the cheapest (J, K) per model whose p95 excess (`judged_by = excess`), or p95 Q1 error (`judged_by = q1`), is within 0.1, 0.01, 0.001 |\n\
         | `q1-standins.csv` | MuJoCo's pyramid, GraspIt!'s rings and the 8-edge point cone without spin friction, judged on Q1 against the exact soft-finger Q1 |\n\
         | `flask-forces.csv` | every finger's f_n, f_o, f_t, f_s along the flask trajectory, polar and SOCP |\n\
         | `fig1-linearization.{{svg,png}}` | the paper's Fig. 1: S_l and S_e with their inscribed polytopes |\n\
         | `fig3-flask-forces.{{svg,png}}` | the paper's Fig. 3: finger forces on the flask, polar solid, SOCP dashed |\n\
         | `accuracy-vs-cost.{{svg,png}}` | p95 excess against time per solve and against edges per contact, Pareto fronts, MuJoCo and GraspIt! labelled |\n\
         | `scaling.{{svg,png}}` | log-log time against ml per method, slopes in the legend |\n\
         | `bracket-vs-excess.{{svg,png}}` | per (J, K) cell, the certified gap (circumscribed cones, no SOCP) against the true excess, max and median |\n\
         | `q1-error-vs-edges.{{svg,png}}` | per (J, K) cell, the p95 Q1 error against edges per contact, the stand-ins marked |\n"
    );

    o.push_str(&paper_example(study));
    o.push_str(&scaling_slopes(study));
    o.push_str(&step4_rates(study));
    o.push_str(&front_section(study));
    o.push_str(&recommendation_section(study));
    o.push_str(&certificate_tightness(study));
    o.push_str(&q1_section(study));
    o.push_str(&exact_section(study));
    checks(&mut o, study, true);
    let _ = writeln!(
        o,
        "\n## What the numbers mean\n\n\
         - Scenarios: the flask (the paper's section 4, mu = 0.2, mu_s = 0.4 mm, inertia as docs/equations.md states) in both soft models; \
         random families per model (point, soft-linear, soft-elliptic) on a sphere, a cylinder and a box, seeded, \
         kept only if force-closure with the coarsest cones (J = 3, K = 1); random wrenches (forces to 2 N, moments to 80 N mm).\n\
         - `primitive_wrenches` is the median ml over a set's grasps (random families mix m = 3..20).\n{MEANING}"
    );
    o
}

/// Section 1: the paper's `J = 10, K = 1` on the flask, and every method on the same example.
fn paper_example(study: &Study) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "## 1. The paper's J = 10, K = 1 on the flask\n");
    let _ = writeln!(
        o,
        "Relative excess `s / s_exact - 1` of the linearized least `s` over the exact SOCP's, at every point of the trajectory:\n\n\
         | model | edges per contact | points | excess median | p95 | max |\n|---|---|---|---|---|---|"
    );
    for r in paper_cells(study) {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} |",
            r.model,
            r.edges_per_contact.unwrap_or(0),
            r.accuracy_samples,
            pct(r.excess_median),
            pct(r.excess_p95),
            pct(r.excess_max)
        );
    }
    let _ = writeln!(
        o,
        "\nEvery method on the same example (flask trajectory, timed points):\n"
    );
    o.push_str(&headline(study));
    o.push('\n');
    o
}

/// Section 2: the fitted slopes of time per solve in `ml`, and the warm start against the cold one.
fn scaling_slopes(study: &Study) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "## 2. Is the cost O(ml)? Fitted slopes of time per solve in ml\n\n\
         `time ~ ml^slope`, least squares in log-log over each series, 95% interval from Student's t. \
         A slope of 1 is linear cost.\n\n\
         | method | slope, m varies (l = 12) | slope, l varies (m = 8) | ml range | time at the largest ml |\n|---|---|---|---|---|"
    );
    let mut methods: Vec<&str> = Vec::new();
    for r in &study.scaling {
        if !methods.contains(&r.method.as_str()) {
            methods.push(&r.method);
        }
    }
    for m in &methods {
        let slope = |series: &str| {
            study
                .scaling
                .iter()
                .find(|r| r.method == *m && r.series == series)
                .and_then(|r| r.slope.zip(r.slope_low).zip(r.slope_high))
                .map_or("-".to_string(), |((s, lo), hi)| {
                    format!("{s:.2} [{lo:.2}, {hi:.2}]")
                })
        };
        let rows: Vec<_> = study.scaling.iter().filter(|r| r.method == *m).collect();
        let lo = rows.iter().map(|r| r.ml).min().unwrap_or(0);
        let big = rows
            .iter()
            .filter(|r| r.time_median_ns.is_some())
            .max_by_key(|r| r.ml);
        let failures: usize = rows.iter().map(|r| r.failures).sum();
        let _ = writeln!(
            o,
            "| {m} | {} | {} | {lo} .. {} | {}{} |",
            slope("m"),
            slope("l"),
            rows.iter().map(|r| r.ml).max().unwrap_or(0),
            big.map_or("-".to_string(), |r| format!(
                "{} (ml = {})",
                us(r.time_median_ns),
                r.ml
            )),
            if failures > 0 {
                format!("; {failures} failed answers (points with failures are not fitted)")
            } else {
                String::new()
            }
        );
    }
    o.push_str(&warm_against_cold(study));
    o.push('\n');
    o
}

/// Section 3: how often the paper's Step 4 (eq. 20) needed the correction.
fn step4_rates(study: &Study) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "## 3. How often the paper's Step 4 needed the correction\n\n\
         Solves of the polar method (all wrenches of every set, all J) in which eq. (20), \
         `lambda_1 = -W_1^+ w_ext`, had a negative coefficient, so that the paper's forces would have \
         left the cone and the correction (the LP's optimal basis) was used:\n\n\
         | scenario | model | K | solves | corrections | rate |\n|---|---|---|---|---|---|"
    );
    let mut groups: Vec<(String, String, usize)> = Vec::new();
    for r in study
        .sweep
        .iter()
        .filter(|r| r.method == "polar" && r.linearization == "paper")
    {
        let key = (r.scenario.clone(), r.model.clone(), r.k.unwrap_or(0));
        if !groups.contains(&key) {
            groups.push(key);
        }
    }
    for (sc, model, k) in &groups {
        let rows: Vec<_> = study
            .sweep
            .iter()
            .filter(|r| {
                r.method == "polar"
                    && r.linearization == "paper"
                    && &r.scenario == sc
                    && &r.model == model
                    && r.k == Some(*k)
            })
            .collect();
        let solves: usize = rows.iter().map(|r| r.solves).sum();
        let corr: u64 = rows.iter().map(|r| r.step4_corrections).sum();
        let _ = writeln!(
            o,
            "| {sc} | {model} | {k} | {solves} | {corr} | {} |",
            if solves > 0 {
                format!("{:.2}%", 100.0 * corr as f64 / solves as f64)
            } else {
                "-".into()
            }
        );
    }
    o.push('\n');
    o
}

/// Section 4: MuJoCo's and GraspIt!'s linearizations against the Pareto front.
fn front_section(study: &Study) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "## 4. MuJoCo's and GraspIt!'s linearizations against the Pareto front\n\n\
         Random families, polar method."
    );
    o.push_str(&against_front(study, |s| s == "random"));
    o.push('\n');
    o
}

/// Section 5: the recommended `(J, K)` per tolerance.
fn recommendation_section(study: &Study) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "## 5. Recommended (J, K) per tolerance\n");
    o.push_str(&recommendations(study, |_| true));
    o.push('\n');
    o
}

/// Section 6: the certified gap against the true excess.
fn certificate_tightness(study: &Study) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "## 6. How tight is the certificate? Certified gap against true excess\n\n\
         The polar method on the circumscribed cones gives `s_lower <= s_exact` without the SOCP; the certified gap \
         `s / s_lower - 1` bounds the true excess `s / s_exact - 1` from above. Per model, over the paper's grid \
         (polar rows of `sweep.csv`): the ratio gap / excess of each cell's largest values (median over cells, and its range), \
         and the wrenches where the bracket failed to hold the exact optimum (`bracket_violations`, the law says 0):\n\n\
         | scenario | model | cells | gap_max / excess_max: median | range | gap at the paper's J = 10, K = 1 (max) | true excess there (max) | bracket violations |\n|---|---|---|---|---|---|---|---|"
    );
    for scenario in ["flask", "random"] {
        for model in ["point", "soft-linear", "soft-elliptic"] {
            let rows: Vec<&SweepRow> = study
                .sweep
                .iter()
                .filter(|r| r.scenario == scenario && r.model == model && r.method == "polar")
                .collect();
            if rows.is_empty() {
                continue;
            }
            let mut ratios: Vec<f64> = rows
                .iter()
                .filter_map(|r| {
                    let (g, e) = (r.gap_max?, r.excess_max?);
                    (e > 0.0 && g.is_finite() && e.is_finite()).then_some(g / e)
                })
                .collect();
            ratios.sort_by(f64::total_cmp);
            let med = sfc_study::stats::median(&ratios);
            let paper = rows
                .iter()
                .find(|r| r.j == Some(10) && r.k == Some(1) && r.linearization == "paper");
            let violations: usize = rows.iter().map(|r| r.bracket_violations).sum();
            let _ = writeln!(
                o,
                "| {scenario} | {model} | {} | {} | {} | {} | {} | {violations} |",
                rows.len(),
                med.map_or("-".into(), |v| format!("{v:.2}")),
                match (ratios.first(), ratios.last()) {
                    (Some(a), Some(b)) => format!("{a:.2} .. {b:.2}"),
                    _ => "-".into(),
                },
                pct(paper.and_then(|r| r.gap_max)),
                pct(paper.and_then(|r| r.excess_max)),
            );
        }
    }
    o.push('\n');
    o
}

/// Section 7: Ferrari and Canny's Q1 for soft fingers.
fn q1_section(study: &Study) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "## 7. Grasp quality: Ferrari and Canny's Q1 for soft fingers\n"
    );
    o.push_str(&q1_findings(study, |_| true));
    o.push('\n');
    o
}

/// The exact reference against clarabel, and where linearizing stops paying.
fn exact_section(study: &Study) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "## The exact reference: native against clarabel, and where linearizing stops paying\n"
    );
    o.push_str(&exact_against_linearized(study, |_| true));
    o.push('\n');
    o
}

/// What every folder's numbers mean: excess, time, the named linearizations.
const MEANING: &str = "- Excess: `s / s_exact - 1` per wrench against the exact answer (the native solver, checked against clarabel above) on the same wrench; the polar rows use every wrench of a set, the other methods the timed ones (`accuracy_samples`).\n\
     - Time: median per solve, measured in-process around the solve only (set-up, which depends only on the grasp, is excluded for every method alike); \
     fast solves are timed in chunks of about 50 us so the clock's cost is negligible. `polar` is cold (every wrench from the grasp's precomputed start vertices), \
     `polar-warm` starts from the previous wrench's optimum.\n\
     - MuJoCo's pyramidal cone for condim = 4 has the edges of J = 4, K = 1 (`label = mujoco-condim4`); GraspIt!'s soft contact uses rings of 1, 5, 8, 5, 1 directions at 90, 45, 0, -45, -90 degrees on the ellipsoid (`label = graspit`, `j = 8, k = 2`, 20 edges).\n";

/// The warm start against the cold one along the `l` series: where it wins, and where the method
/// falls back to the cold start (large grasps, `Polar::warm_start`).
fn warm_against_cold(study: &Study) -> String {
    let time = |method: &str, l: usize| {
        study
            .scaling
            .iter()
            .find(|r| r.method == method && r.series == "l" && r.l == l)
            .and_then(|r| r.time_median_ns)
    };
    let mut ls: Vec<usize> = study
        .scaling
        .iter()
        .filter(|r| r.series == "l" && r.method == "polar")
        .map(|r| r.l)
        .collect();
    ls.sort_unstable();
    let ratios: Vec<(usize, f64)> = ls
        .iter()
        .filter_map(|&l| Some((l, time("polar-warm", l)? / time("polar", l)?)))
        .collect();
    let (Some(first), Some(last)) = (ratios.first(), ratios.last()) else {
        return String::new();
    };
    // From where on the warm start no longer saves a tenth.
    let from = ratios
        .iter()
        .rposition(|(_, r)| *r < 0.9)
        .and_then(|i| ratios.get(i + 1))
        .map(|(l, _)| *l);
    let mut o = format!(
        "\npolar-warm against polar (cold) along the l series (m = 8): warm takes {:.2} of cold's time at l = {}",
        first.1, first.0
    );
    match from {
        Some(l) => {
            let tail: Vec<String> = ratios
                .iter()
                .filter(|(x, _)| *x >= l)
                .map(|(x, r)| format!("{r:.2} at l = {x}"))
                .collect();
            let _ = writeln!(
                o,
                ", and from l = {l} on it saves less than a tenth ({}). On a large grasp the \
                 method keeps the mean columns visited by warm and by cold solves and starts warm \
                 only while warm is the cheaper (`Polar::warm_start`), so there its cost is at \
                 most the cold start's.",
                tail.join(", ")
            );
        }
        None => {
            let _ = writeln!(
                o,
                " and {:.2} at l = {}. On grasps of 2048 columns or more the warm start is the \
                 primal simplex from the last optimum's basis (its columns of negative multiplier \
                 swapped for artificial ones), which prices the basic columns' neighbours on their \
                 rings first and then one segment of the columns per pivot, where a warm walk would \
                 run a ratio test over every column.",
                last.1, last.0
            );
        }
    }
    o
}

/// MuJoCo's pyramid (`J = 4, K = 1`) and GraspIt!'s rings against the Pareto front of the polar
/// method, on the sets whose name passes `scenario`: the explanation and the table.
fn against_front(study: &Study, scenario: impl Fn(&str) -> bool) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "A cell is on the front if no other cell of its set is at most as costly \
         and at most as inexact (p95 excess), and strictly better in one; cost by edges per contact \
         (machine-independent) and by measured time. `dominated by` names the cell with the lowest \
         p95 excess among those with at most as many edges.\n\n\
         | linearization | scenario | model | edges | excess p95 | time | on front (edges) | on front (time) | dominated by |\n|---|---|---|---|---|---|---|---|---|"
    );
    let rows: Vec<SweepRow> = study
        .sweep
        .iter()
        .filter(|r| scenario(&r.scenario) && r.method == "polar")
        .cloned()
        .collect();
    let by_edges = pareto(&rows, |r| r.edges_per_contact.map(|e| e as f64));
    let by_time = pareto(&rows, |r| r.time_median_ns);
    for (i, r) in rows.iter().enumerate().filter(|(_, r)| !r.label.is_empty()) {
        let better = rows
            .iter()
            .filter(|b| {
                b.scenario == r.scenario
                    && b.model == r.model
                    && b.edges_per_contact <= r.edges_per_contact
                    && b.excess_p95.zip(r.excess_p95).is_some_and(|(x, y)| x < y)
            })
            .min_by(|a, b| {
                a.excess_p95
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&b.excess_p95.unwrap_or(f64::INFINITY))
            });
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            if r.label == "graspit" {
                "GraspIt! (rings 1, 5, 8, 5, 1)"
            } else {
                "MuJoCo condim = 4 (J = 4, K = 1)"
            },
            r.scenario,
            r.model,
            r.edges_per_contact.unwrap_or(0),
            pct(r.excess_p95),
            us(r.time_median_ns),
            if by_edges[i] { "yes" } else { "no" },
            if by_time[i] { "yes" } else { "no" },
            better.map_or("-".to_string(), |b| format!(
                "{} ({} edges, p95 {})",
                cell(b),
                b.edges_per_contact.unwrap_or(0),
                pct(b.excess_p95)
            )),
        );
    }
    o
}

/// The recommended `(J, K)` per tolerance of the sets whose name passes `scenario`
/// (`recommend.csv`): the explanation and the table.
fn recommendations(study: &Study, scenario: impl Fn(&str) -> bool) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "The cheapest cell (fewest edges per contact, ties by time) whose p95 excess is within the \
         tolerance (`recommend.csv`):\n\n\
         | scenario | model | tolerance | (J, K) | edges | excess p95 | time (polar cold) |\n|---|---|---|---|---|---|---|"
    );
    for r in study
        .recommend
        .iter()
        .filter(|r| scenario(&r.scenario) && r.judged_by == Judge::Excess.name())
    {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} | {} |",
            r.scenario,
            r.model,
            r.tolerance,
            match (r.j, r.k) {
                (Some(j), Some(k)) if r.linearization == "graspit" =>
                    format!("GraspIt! ({j}, {k})"),
                (Some(j), Some(k)) => format!("({j}, {k})"),
                _ => "none in the grid".to_string(),
            },
            r.edges_per_contact.map_or("-".into(), |e| e.to_string()),
            pct(r.excess_p95),
            us(r.time_median_ns)
        );
    }
    o
}

/// A recommended cell, in words.
fn recommended_cell(r: &sfc_study::recommend::RecommendRow) -> String {
    match (r.j, r.k) {
        (Some(j), Some(k)) if r.linearization == "graspit" => format!("GraspIt! ({j}, {k})"),
        (Some(j), Some(k)) => format!("({j}, {k})"),
        _ => "none in the grid".to_string(),
    }
}

/// Ferrari and Canny's Q1 of the sets whose name passes `scenario`: the exact reference, which
/// `(J, K)` each tolerance needs, the paper's cell, and the field's stand-ins for the soft finger.
fn q1_findings(study: &Study, scenario: impl Fn(&str) -> bool) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Ferrari and Canny's Q1 (the radius of the largest ball of wrenches, `|(f, m / L)|` with `L` \
         the grasp's characteristic length, inside the wrench space of total normal force 1) of the \
         linearized cones against the exact cones' Q1 of the same grasp: the error is \
         `1 - Q1_lin / Q1_exact`, per grasp, with the exact Q1 bracketed by `sfc-quality` to a \
         relative width of {:e} (smaller errors are not resolved). Grasps that the exact cones do \
         not make force closure have Q1 = 0 and no error.\n\n\
         | scenario | model | grasps with a bracket | not force closure | exact Q1 failed |\n\
         |---|---|---|---|---|",
        sfc_study::q1::TOL
    );
    for s in study.sets.iter().filter(|s| scenario(&s.scenario)) {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} |",
            s.scenario, s.model, s.q1_bracketed, s.q1_not_closure, s.q1_failures
        );
    }
    o.push_str(&q1_needs(study, &scenario));
    o.push_str(&q1_paper_cell(study, &scenario));
    o.push_str(&q1_standins(study, &scenario));
    o
}

/// Which `(J, K)` each tolerance needs on Q1 (`recommend.csv`, `judged_by = q1`).
fn q1_needs(study: &Study, scenario: &impl Fn(&str) -> bool) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\nThe cheapest cell (fewest edges per contact, ties by the time of one Q1) whose p95 Q1 \
         error is within the tolerance (`recommend.csv`, `judged_by = q1`):\n"
    );
    let q1_rows: Vec<_> = study
        .recommend
        .iter()
        .filter(|r| scenario(&r.scenario) && r.judged_by == Judge::Q1.name())
        .collect();
    let mut groups: Vec<(&str, &str)> = Vec::new();
    for r in &q1_rows {
        if !groups.contains(&(r.scenario.as_str(), r.model.as_str())) {
            groups.push((r.scenario.as_str(), r.model.as_str()));
        }
    }
    for (sc, model) in &groups {
        let needs: Vec<String> = q1_rows
            .iter()
            .filter(|r| r.scenario == *sc && r.model == *model)
            .map(|r| {
                format!(
                    "within {}% needs (J, K) = {}{}",
                    r.tolerance * 100.0,
                    recommended_cell(r),
                    match (r.edges_per_contact, r.q1_error_p95) {
                        (Some(e), Some(p)) => format!(
                            " ({e} edges, p95 {}, {} per Q1)",
                            pct(Some(p)),
                            us(r.q1_time_median_ns)
                        ),
                        _ => String::new(),
                    }
                )
            })
            .collect();
        let _ = writeln!(o, "- {sc}, {model}: Q1 {}.", needs.join("; "));
    }
    o
}

/// The Q1 error of the paper's `J = 10, K = 1` (polar rows of `sweep.csv`).
fn q1_paper_cell(study: &Study, scenario: &impl Fn(&str) -> bool) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\nThe paper's J = 10, K = 1 (polar rows of `sweep.csv`):\n\n\
         | scenario | model | grasps | Q1 error median | p95 | max | time per Q1 |\n\
         |---|---|---|---|---|---|---|"
    );
    for r in study.sweep.iter().filter(|r| {
        scenario(&r.scenario)
            && r.method == "polar"
            && r.linearization == "paper"
            && r.j == Some(10)
            && r.k == Some(1)
    }) {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} | {} |",
            r.scenario,
            r.model,
            r.q1_samples,
            pct(r.q1_error_median),
            pct(r.q1_error_p95),
            pct(r.q1_error_max),
            us(r.q1_time_median_ns)
        );
    }
    o
}

/// The field's stand-ins for the soft finger against the exact soft-finger Q1.
fn q1_standins(study: &Study, scenario: &impl Fn(&str) -> bool) -> String {
    let mut o = String::new();
    let standins: Vec<_> = study
        .q1_standins
        .iter()
        .filter(|r| scenario(&r.scenario))
        .collect();
    if !standins.is_empty() {
        let _ = writeln!(
            o,
            "\nThe field's stand-ins for the soft finger, each against the exact soft-finger Q1 of the \
         same grasps (`q1-standins.csv`): MuJoCo's pyramid (J = 4, K = 1 on the soft model), \
         GraspIt!'s rings, and a point contact of the same `mu` with no spin friction and 8 edges \
         (the usual dataset setting):\n\n\
         | scenario | model | stand-in | edges | grasps | Q1 error median | p95 | max |\n\
         |---|---|---|---|---|---|---|---|"
        );
        for r in &standins {
            let _ = writeln!(
                o,
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                r.scenario,
                r.model,
                standin_name(&r.standin),
                r.edges_per_contact.map_or("-".into(), |e| e.to_string()),
                r.q1_samples,
                pct(r.q1_error_median),
                pct(r.q1_error_p95),
                pct(r.q1_error_max)
            );
        }
        let mut keys: Vec<(&str, &str)> = Vec::new();
        for r in &standins {
            if !keys.contains(&(r.scenario.as_str(), r.model.as_str())) {
                keys.push((r.scenario.as_str(), r.model.as_str()));
            }
        }
        o.push('\n');
        for (sc, model) in keys {
            let errs: Vec<String> = standins
                .iter()
                .filter(|r| r.scenario == sc && r.model == model)
                .map(|r| {
                    format!(
                        "{} by {} (median; p95 {})",
                        standin_name(&r.standin),
                        pct(r.q1_error_median),
                        pct(r.q1_error_p95)
                    )
                })
                .collect();
            let _ = writeln!(o, "- {sc}, {model}: on Q1, {} err.", errs.join(", "));
        }
    }
    o
}

/// A stand-in's name in the findings.
fn standin_name(name: &str) -> &str {
    match name {
        "mujoco-pyramid" => "MuJoCo's pyramid",
        "graspit" => "GraspIt!'s rings",
        "point-cone-8" => "the 8-edge point cone",
        other => other,
    }
}

/// The exact reference checked against clarabel, and the exact answer's time against the
/// linearized cells', on the sets whose name passes `scenario`: where linearizing stops paying.
fn exact_against_linearized(study: &Study, scenario: impl Fn(&str) -> bool) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "The exact least `s` of every wrench comes from the native solver (`sfc-socp`, in the six \
         dual variables: Newton's method on the optimum's active set, an interior point behind it; \
         every answer accepted only on its certificates: relative gap at most {:e}, equilibrium \
         residual at most {:e}). On every {}-th grasp of each set it is checked \
         against clarabel (a general conic solver, tolerance 1e-12):\n\n\
         | scenario | model | compared | infeasible for both | largest relative difference | status mismatches |\n\
         |---|---|---|---|---|---|",
        sfc_socp::GAP_TOL,
        sfc_socp::FEAS_TOL,
        sfc_study::sweep::CROSSCHECK_STRIDE,
    );
    for c in study.crosscheck.iter().filter(|c| scenario(&c.scenario)) {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {:.1e} | {} |",
            c.scenario, c.model, c.compared, c.infeasible, c.max_rel, c.mismatches
        );
    }
    let _ = writeln!(
        o,
        "\nMedian time per solve of the exact answer against the linearized one: the cells of the polar \
         method (cold) that are cheaper than the exact answer, and the finest of them. Right of the \
         dashed lines in `accuracy-vs-cost` a linearization costs more than the exact answer.\n\n\
         | scenario | model | exact, native | exact, clarabel | polar cells cheaper than native | finest such cell (edges per contact) |\n\
         |---|---|---|---|---|---|"
    );
    let mut keys: Vec<(&str, &str)> = study
        .sweep
        .iter()
        .filter(|r| r.method == "socp" && scenario(&r.scenario))
        .map(|r| (r.scenario.as_str(), r.model.as_str()))
        .collect();
    keys.dedup();
    for (scenario, model) in keys {
        let of = |m: &str| {
            study
                .sweep
                .iter()
                .find(|r| r.scenario == scenario && r.model == model && r.method == m)
                .and_then(|r| r.time_median_ns)
        };
        let (Some(native), clarabel) = (of("socp"), of("socp-clarabel")) else {
            continue;
        };
        let polar: Vec<&SweepRow> = study
            .sweep
            .iter()
            .filter(|r| r.scenario == scenario && r.model == model && r.method == "polar")
            .collect();
        let cheaper: Vec<&&SweepRow> = polar
            .iter()
            .filter(|r| r.time_median_ns.is_some_and(|t| t < native))
            .collect();
        let finest = cheaper
            .iter()
            .max_by_key(|r| r.edges_per_contact.unwrap_or(0))
            .map_or("none".to_string(), |r| {
                format!("{} ({})", cell(r), r.edges_per_contact.unwrap_or(0))
            });
        let _ = writeln!(
            o,
            "| {scenario} | {model} | {} | {} | {} of {} | {finest} |",
            us(Some(native)),
            us(clarabel),
            cheaper.len(),
            polar.len()
        );
    }
    o
}

/// The README.md of `sfc study`'s folder, from the same rows as its CSV files: the user's sets,
/// then per set the recommended `(J, K)` per tolerance, where linearizing stops paying against
/// the exact solver, MuJoCo's and GraspIt!'s linearizations against the front, and the forces
/// along each trajectory.
pub fn user_readme(study: &Study, prov: &Provenance) -> String {
    let mut o = String::new();
    let names: Vec<&str> = study.sets.iter().map(|s| s.scenario.as_str()).collect();
    let _ = writeln!(
        o,
        "# The swept-(J, K) study of {}\n\n\
         Written by `sfc study` on the machine below: how far the linearized least `s` (the polar \
         method on the paper's cones of `J` directions per ring and `K` rings) lies above the exact \
         one, what each cell costs, and which cell to take. Nothing here is typed by hand: the \
         numbers are computed from the same rows as the CSV files.\n",
        names.join(", ")
    );
    if prov.quick {
        let _ = writeln!(
            o,
            "**A quick grid**: a few cells, short timings; `--grid full` sweeps J from 3 to 64 and K from 1 to 8.\n"
        );
    }
    command(&mut o, prov);
    environment(&mut o, prov);
    let _ = writeln!(
        o,
        "## Files\n\n| file | what |\n|---|---|\n\
         | `sweep.csv` | one row per set, (J, K) cell and method: excess against the exact answer (median, p95, max), time, pivots/iterations, Step-4 corrections, Pareto flags; for the polar rows the certified gap and bracket violations (the columns of the project's reports/sweep.csv) |\n\
         | `recommend.csv` | per set, the cheapest (J, K) whose p95 excess (`judged_by = excess`), or p95 Q1 error (`judged_by = q1`), is within 0.1, 0.01, 0.001 |\n\
         | `q1-standins.csv` | per soft set, MuJoCo's pyramid, GraspIt!'s rings and the 8-edge point cone without spin friction, judged on Q1 against the exact soft-finger Q1 |\n\
         | `accuracy-vs-cost.{{svg,png}}` | p95 excess against time per solve and against edges per contact, one point per cell, Pareto fronts, MuJoCo and GraspIt! labelled, the exact answer's time dashed |\n\
         | `bracket-vs-excess.{{svg,png}}` | per cell, the certified gap (circumscribed cones, no exact solve) against the true excess |\n\
         | `q1-error-vs-edges.{{svg,png}}` | per cell, the p95 Q1 error against edges per contact, the stand-ins marked |"
    );
    for t in &study.trajectories {
        let _ = writeln!(
            o,
            "| `{}` | every finger's f_n, f_o, f_t, f_s along `{}`, polar at {} and the exact answer (the columns of flask-forces.csv) |\n\
             | `{}.{{svg,png}}` | the same drawn (the paper's Fig. 3 for this trajectory): polar solid, exact dashed |",
            crate::trajectory_csv(&t.scenario),
            t.scenario,
            trajectory_cell(t),
            crate::trajectory_chart(&t.scenario),
        );
    }
    o.push_str(&user_sets(study));
    let all = |_: &str| true;
    let _ = writeln!(o, "\n## Recommended (J, K) per tolerance\n");
    o.push_str(&recommendations(study, all));
    let _ = writeln!(
        o,
        "\n## Where linearizing stops paying: the exact answer against the linearized one\n"
    );
    o.push_str(&exact_against_linearized(study, all));
    let _ = writeln!(
        o,
        "\n## MuJoCo's and GraspIt!'s linearizations against the Pareto front\n\nPolar method, per set."
    );
    o.push_str(&against_front(study, all));
    let _ = writeln!(o, "\n## Grasp quality: Ferrari and Canny's Q1\n");
    o.push_str(&q1_findings(study, all));
    o.push_str(&user_trajectories(study));
    checks(&mut o, study, false);
    let _ = writeln!(
        o,
        "\n## What the numbers mean\n\n\
         - A set is one file: its grasps (one, or one per line of a JSON Lines file) and their wrenches. \
         A set that mixes friction models is `mixed`; its grid is that of its widest model, and `edges_per_contact` is that model's.\n\
         - `primitive_wrenches` is the median ml over a set's grasps, each contact counted with its own model's edges.\n{MEANING}"
    );
    o
}

/// A user's sets: what each holds and what the exact cones made of it.
fn user_sets(study: &Study) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\n## The sets\n\n\
         | set | model | grasps | contacts | wrenches | timed | trajectory | infeasible for the exact cones | no exact answer |\n|---|---|---|---|---|---|---|---|---|"
    );
    for s in &study.sets {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            s.scenario,
            s.model,
            s.grasps,
            if s.contacts.0 == s.contacts.1 {
                s.contacts.0.to_string()
            } else {
                format!("{} .. {}", s.contacts.0, s.contacts.1)
            },
            s.wrenches,
            s.timed,
            if s.trajectory { "yes" } else { "no" },
            s.exact_infeasible,
            s.exact_failures
        );
    }
    o
}

/// The forces along a user's trajectories at the recommended cell against the exact answer.
fn user_trajectories(study: &Study) -> String {
    let mut o = String::new();
    if study.trajectories.is_empty() {
        return o;
    }
    let _ = writeln!(
        o,
        "\n## The forces along the trajectories\n\n\
         The polar method at the cell recommended for a tolerance of {} (the next looser one if \
         none meets it; the most accurate cell of the grid if none meets any), against the exact \
         answer, at every point:\n\n\
         | set | cell | for tolerance | points | largest s / s_exact - 1 | points left out (an answer failed verify) |\n|---|---|---|---|---|---|",
        sfc_study::trajectory::DRAWN_TOLERANCE
    );
    for t in &study.trajectories {
        let both = compared(t);
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} |",
            t.scenario,
            trajectory_cell(t),
            t.tolerance
                .map_or("none met".to_string(), |v| v.to_string()),
            both.len(),
            pct(largest_excess(&both)),
            t.failures
        );
    }
    o
}

/// A trajectory's cell, in words.
pub(crate) fn trajectory_cell(t: &sfc_study::trajectory::Trajectory) -> String {
    if t.linearization == "graspit" {
        "GraspIt! rings".to_string()
    } else {
        format!("J = {}, K = {}", t.j, t.k)
    }
}

/// The points of a trajectory with an answer of both methods: `(s_polar, s_exact)`, in the
/// trajectory's order (matched by instant in one pass over the rows).
fn compared(t: &sfc_study::trajectory::Trajectory) -> Vec<(f64, f64)> {
    let exact: std::collections::HashMap<u64, f64> = t
        .rows
        .iter()
        .filter(|r| r.method == "socp" && r.finger == 1)
        .map(|r| (r.t.to_bits(), r.s))
        .collect();
    t.rows
        .iter()
        .filter(|r| r.method == "polar" && r.finger == 1)
        .filter_map(|r| Some((r.s, *exact.get(&r.t.to_bits())?)))
        .collect()
}

/// The largest relative excess of the polar method over the exact answer among `compared`.
fn largest_excess(compared: &[(f64, f64)]) -> Option<f64> {
    compared
        .iter()
        .filter(|(_, e)| *e > 0.0)
        .map(|(s, e)| s / e - 1.0)
        .reduce(f64::max)
}

/// The checks every folder ends with: failed answers, infeasible wrenches, the bracket,
/// inscription. `builtin`: the folder has the scaling study and the flask figure too.
fn checks(o: &mut String, study: &Study, builtin: bool) {
    let failures: usize = study.sweep.iter().map(|r| r.failures).sum();
    let infeasible: usize = study.sweep.iter().map(|r| r.infeasible).sum();
    let violations: usize = study.sweep.iter().map(|r| r.bracket_violations).sum();
    let trajectory: usize = study.trajectories.iter().map(|t| t.failures).sum();
    let min_excess = study
        .sweep
        .iter()
        .filter(|r| r.method == "polar")
        .filter_map(|r| r.excess_median)
        .fold(f64::INFINITY, f64::min);
    let _ = writeln!(
        o,
        "\n## Checks\n\n\
         - Every answer of every method was checked with `sfc_core::verify` (relative tolerance {:e}); \
         answers that failed it or errors other than infeasibility: {failures} in the sweep{}.\n\
         - Wrenches the exact cones balance and the linearized ones cannot (counted as infinite excess): {infeasible}.\n\
         - The bracket `s_lower <= s_exact <= s` failed on {violations} wrenches (the law says 0).\n\
         - Inscription: the smallest median excess of any cell is {:.3e} (the linearized cones are inside the exact ones, so the excess is >= 0 up to solver tolerance).",
        sfc_study::sweep::VERIFY_TOL,
        if builtin {
            format!(
                ", {} in the scaling study, {} on the flask figure",
                study.scaling.iter().map(|r| r.failures).sum::<usize>(),
                study.flask_failures
            )
        } else {
            format!(", {trajectory} along the trajectories")
        },
        min_excess,
    );
    let _ = writeln!(o, "{}", statuses(&study.sweep));
}

/// Per method, the answers that were neither optimal nor infeasible, over every row of the
/// sweep: `unproven` (no verdict either way, after the exact problem's proof was tried) and
/// `failed` (an error, or an answer that failed `verify`).
fn statuses(sweep: &[sfc_study::sweep::SweepRow]) -> String {
    let mut methods: Vec<(String, usize, usize)> = Vec::new();
    for r in sweep {
        match methods.iter_mut().find(|(m, _, _)| *m == r.method) {
            Some(entry) => {
                entry.1 += r.unproven;
                entry.2 += r.failures;
            }
            None => methods.push((r.method.clone(), r.unproven, r.failures)),
        }
    }
    let list: Vec<String> = methods
        .iter()
        .map(|(m, u, f)| format!("{m} {u} unproven, {f} failed"))
        .collect();
    format!(
        "- Answers neither optimal nor infeasible, per method over the whole sweep: {}.",
        list.join("; ")
    )
}

#[cfg(test)]
mod tests;
