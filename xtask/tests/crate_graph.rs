//! The crate graph as ARCHITECTURE.md states it ("Invariants"): the core depends on no other crate
//! of the workspace; the three methods are independent of each other, except that the exact
//! solver seeds its active set with the polar method's LP (`sfc_polar::lp`); l1lp and socp reach
//! clarabel through `sfc-clarabel`, which depends on the core alone; the quality crate
//! uses the polar method's LP too, and the exact solver for its polar set's farthest points; only the study, the report, the command line, the Python
//! package and the benches gather the methods. Read from `cargo metadata`, normal dependencies
//! only (tests may use any crate as an independent check).

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// Each workspace crate's workspace dependencies, as ARCHITECTURE.md's map gives them.
const RULE: &[(&str, &[&str])] = &[
    ("sfc-core", &[]),
    ("sfc-scenarios", &["sfc-core"]),
    ("sfc-polar", &["sfc-core"]),
    ("sfc-clarabel", &["sfc-core"]),
    ("sfc-l1lp", &["sfc-core", "sfc-clarabel"]),
    ("sfc-socp", &["sfc-core", "sfc-clarabel", "sfc-polar"]),
    ("sfc-quality", &["sfc-core", "sfc-polar", "sfc-socp"]),
    (
        "sfc-study",
        &[
            "sfc-core",
            "sfc-scenarios",
            "sfc-polar",
            "sfc-l1lp",
            "sfc-socp",
            "sfc-quality",
        ],
    ),
    ("sfc-report", &["sfc-core", "sfc-study", "sfc-socp"]),
    (
        "sfc-cli",
        &[
            "sfc-core",
            "sfc-scenarios",
            "sfc-polar",
            "sfc-l1lp",
            "sfc-socp",
            "sfc-quality",
            "sfc-study",
            "sfc-report",
        ],
    ),
    (
        "sfc-python",
        &["sfc-core", "sfc-scenarios", "sfc-cli", "sfc-study"],
    ),
    (
        "sfc-benches",
        &[
            "sfc-core",
            "sfc-scenarios",
            "sfc-polar",
            "sfc-l1lp",
            "sfc-socp",
            "sfc-quality",
        ],
    ),
    ("xtask", &["sfc-study", "sfc-report"]),
];

fn workspace_graph() -> BTreeMap<String, BTreeSet<String>> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let out = Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(root)
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("metadata is JSON");
    let packages = meta["packages"].as_array().expect("packages");
    let names: BTreeSet<String> = packages
        .iter()
        .filter_map(|p| p["name"].as_str().map(String::from))
        .collect();
    packages
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .expect("dependencies")
                .iter()
                .filter(|d| d["kind"].is_null())
                .filter_map(|d| d["name"].as_str())
                .filter(|d| names.contains(*d))
                .map(String::from)
                .collect();
            (p["name"].as_str().expect("name").to_string(), deps)
        })
        .collect()
}

#[test]
fn the_crate_graph_is_the_one_architecture_md_states() {
    let graph = workspace_graph();
    let rule: BTreeMap<String, BTreeSet<String>> = RULE
        .iter()
        .map(|(k, v)| (k.to_string(), v.iter().map(|s| s.to_string()).collect()))
        .collect();
    let crates: BTreeSet<&String> = graph.keys().collect();
    let ruled: BTreeSet<&String> = rule.keys().collect();
    assert_eq!(
        crates, ruled,
        "a crate is missing from the rule, or the rule names one too many"
    );
    for (name, deps) in &graph {
        assert_eq!(
            deps, &rule[name],
            "{name}: its workspace dependencies differ from the rule"
        );
    }
}
