//! `cargo xtask check-reports DIR`: every file `reproduce` writes is there and parses: each CSV
//! has its fixed columns and rows of the right width whose numeric fields parse; each SVG is an
//! SVG document and each PNG starts with the PNG signature; README.md is not empty.

use std::path::Path;

/// Each CSV and its fixed columns.
const FILES: &[(&str, &[&str])] = &[
    ("sweep.csv", sfc_report::csv::SWEEP_COLUMNS),
    ("scaling.csv", sfc_report::csv::SCALING_COLUMNS),
    ("recommend.csv", sfc_report::csv::RECOMMEND_COLUMNS),
    ("flask-forces.csv", sfc_report::csv::FLASK_COLUMNS),
    ("q1-standins.csv", sfc_report::csv::Q1_STANDIN_COLUMNS),
];

/// The columns that hold words; every other column must be a number (or empty: "does not apply").
const TEXT_COLUMNS: &[&str] = &[
    "scenario",
    "model",
    "method",
    "linearization",
    "label",
    "series",
    "pareto_time",
    "pareto_edges",
    "judged_by",
    "standin",
];

const CHARTS: &[&str] = &[
    "fig1-linearization",
    "fig3-flask-forces",
    "accuracy-vs-cost",
    "scaling",
    "bracket-vs-excess",
    "q1-error-vs-edges",
];

pub fn check(dir: &Path) -> Result<String, String> {
    let mut summary = Vec::new();
    for (name, columns) in FILES {
        let path = dir.join(name);
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        if header != *columns {
            return Err(format!("{name}: header {header:?}, expected {columns:?}"));
        }
        let mut rows = 0;
        for (i, line) in lines.enumerate() {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != header.len() {
                return Err(format!(
                    "{name}: row {}: {} fields, expected {}",
                    i + 1,
                    fields.len(),
                    header.len()
                ));
            }
            for (col, value) in header.iter().zip(&fields) {
                if !TEXT_COLUMNS.contains(col) && !value.is_empty() && value.parse::<f64>().is_err()
                {
                    return Err(format!(
                        "{name}: row {}: {col} = {value:?} is not a number",
                        i + 1
                    ));
                }
            }
            rows += 1;
        }
        if rows == 0 {
            return Err(format!("{name}: no rows"));
        }
        summary.push(format!("{name}: {rows} rows"));
    }
    for chart in CHARTS {
        let svg = dir.join(format!("{chart}.svg"));
        let text = std::fs::read_to_string(&svg).map_err(|e| format!("{}: {e}", svg.display()))?;
        if !text.contains("<svg") || !text.trim_end().ends_with("</svg>") {
            return Err(format!("{}: not an SVG document", svg.display()));
        }
        let png = dir.join(format!("{chart}.png"));
        let bytes = std::fs::read(&png).map_err(|e| format!("{}: {e}", png.display()))?;
        if !bytes.starts_with(b"\x89PNG\r\n\x1a\n") || bytes.len() < 1000 {
            return Err(format!("{}: not a PNG image", png.display()));
        }
        summary.push(format!(
            "{chart}: svg {} B, png {} B",
            text.len(),
            bytes.len()
        ));
    }
    let readme = dir.join("README.md");
    let text =
        std::fs::read_to_string(&readme).map_err(|e| format!("{}: {e}", readme.display()))?;
    if text.trim().is_empty() {
        return Err(format!("{}: empty", readme.display()));
    }
    summary.push(format!("README.md: {} lines", text.lines().count()));
    Ok(summary.join("\n"))
}
