//! `sfc-report`: the study's rows as CSV files and charts (SVG and PNG). The only crate that
//! draws. Text is rasterized with the pure-Rust `ab_glyph` from a font committed beside this
//! crate (`fonts/DejaVuSans.ttf`), so no system font is needed.
//!
//! The CSV files of a study, with their fixed columns first (here of an empty study, which still
//! writes every header):
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("sfc-report-doctest-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! let files = sfc_report::write_csv(&sfc_study::Study::default(), &dir)?;
//! let sweep = std::fs::read_to_string(dir.join("sweep.csv"))?;
//! assert!(sweep.starts_with("scenario,model,j,k,edges_per_contact,primitive_wrenches,method,"));
//! assert!(files.len() >= 4);
//! # std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod charts;
pub mod csv;
pub mod findings;
pub mod progress;

pub use findings::Provenance;

use sfc_study::Study;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a report could not be written.
#[derive(Debug, Error)]
pub enum ReportError {
    /// A file could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A chart could not be drawn.
    #[error("chart {chart}: {detail}")]
    Draw {
        /// The chart's name.
        chart: String,
        /// The backend's message.
        detail: String,
    },
    /// The committed font could not be loaded.
    #[error("the committed font could not be loaded")]
    Font,
}

static FONT_BYTES: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// Registers the committed font as `sans-serif` (once).
pub(crate) fn fonts() -> Result<(), ReportError> {
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, FONT_BYTES)
            .is_ok()
    });
    if ok { Ok(()) } else { Err(ReportError::Font) }
}

fn write_file(path: PathBuf, text: &str) -> Result<PathBuf, ReportError> {
    std::fs::write(&path, text).map_err(|source| ReportError::Io {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

/// Writes the five CSV files into `dir`; returns their paths.
pub fn write_csv(study: &Study, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    Ok(vec![
        write_file(dir.join("sweep.csv"), &csv::sweep(study))?,
        write_file(dir.join("scaling.csv"), &csv::scaling(study))?,
        write_file(dir.join("recommend.csv"), &csv::recommend(study))?,
        write_file(dir.join("flask-forces.csv"), &csv::flask(study))?,
        write_file(dir.join("q1-standins.csv"), &csv::q1_standins(study))?,
    ])
}

/// Draws the six charts into `dir` (SVG and PNG each); returns their paths.
pub fn write_charts(study: &Study, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let mut out = Vec::new();
    out.extend(charts::write(&charts::Fig1 { j: 10, k: 3 }, dir)?);
    out.extend(charts::write(
        &charts::Fig3::flask(&study.flask, "soft-linear"),
        dir,
    )?);
    out.extend(charts::write(
        &charts::AccuracyVsCost {
            rows: &study.sweep,
            scenario: Some("random"),
        },
        dir,
    )?);
    out.extend(charts::write(
        &charts::Scaling {
            rows: &study.scaling,
        },
        dir,
    )?);
    out.extend(charts::write(
        &charts::BracketVsExcess {
            rows: &study.sweep,
            scenario: Some("random"),
        },
        dir,
    )?);
    out.extend(charts::write(
        &charts::Q1Error {
            rows: &study.sweep,
            standins: &study.q1_standins,
            scenario: Some("random"),
        },
        dir,
    )?);
    Ok(out)
}

/// Everything of reports/: the five CSV files, the six charts and README.md (with the
/// findings of [`findings::readme`]); returns the paths written.
pub fn write_reports(
    study: &Study,
    dir: &Path,
    prov: &Provenance,
) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = write_csv(study, dir)?;
    files.extend(write_charts(study, dir)?);
    files.push(write_file(
        dir.join("README.md"),
        &findings::readme(study, prov),
    )?);
    Ok(files)
}

/// The name of a user's trajectory's forces file: `<set>-forces.csv`.
pub fn trajectory_csv(set: &str) -> String {
    format!("{set}-forces.csv")
}

/// The name (without extension) of a user's trajectory's chart: `fig3-<set>-forces`.
pub fn trajectory_chart(set: &str) -> String {
    format!("fig3-{set}-forces")
}

/// The folder of `sfc study` on a user's files: `sweep.csv`, `recommend.csv`,
/// `q1-standins.csv`, the `accuracy-vs-cost`, `bracket-vs-excess` and `q1-error-vs-edges` charts
/// of every set, for each trajectory its
/// forces (CSV and the Fig. 3 chart), and README.md ([`findings::user_readme`]); returns the
/// paths written.
pub fn write_user(
    study: &Study,
    dir: &Path,
    prov: &Provenance,
) -> Result<Vec<PathBuf>, ReportError> {
    let mut out = vec![
        write_file(dir.join("sweep.csv"), &csv::sweep(study))?,
        write_file(dir.join("recommend.csv"), &csv::recommend(study))?,
        write_file(dir.join("q1-standins.csv"), &csv::q1_standins(study))?,
    ];
    for t in &study.trajectories {
        out.push(write_file(
            dir.join(trajectory_csv(&t.scenario)),
            &csv::forces(&t.rows),
        )?);
    }
    out.extend(charts::write(
        &charts::AccuracyVsCost {
            rows: &study.sweep,
            scenario: None,
        },
        dir,
    )?);
    out.extend(charts::write(
        &charts::BracketVsExcess {
            rows: &study.sweep,
            scenario: None,
        },
        dir,
    )?);
    out.extend(charts::write(
        &charts::Q1Error {
            rows: &study.sweep,
            standins: &study.q1_standins,
            scenario: None,
        },
        dir,
    )?);
    for t in &study.trajectories {
        let cell = findings::trajectory_cell(t);
        out.extend(charts::write(
            &charts::Fig3 {
                rows: &t.rows,
                model: &t.model,
                name: trajectory_chart(&t.scenario),
                what: format!("{} ({} model)", t.scenario, t.model),
                cell,
            },
            dir,
        )?);
    }
    out.push(write_file(
        dir.join("README.md"),
        &findings::user_readme(study, prov),
    )?);
    Ok(out)
}
