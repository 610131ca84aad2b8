//! The charts, each drawn once for any plotters backend and written as SVG and PNG: one file
//! per chart, and here what they share (the axes, the legend, the series and their colours, and
//! where a label goes).

mod accuracy;
mod bracket;
mod fig1;
mod fig3;
mod q1;
mod scaling;

pub use accuracy::AccuracyVsCost;
pub use bracket::BracketVsExcess;
pub use fig1::Fig1;
pub use fig3::Fig3;
pub use q1::Q1Error;
pub use scaling::Scaling;

use crate::ReportError;
use plotters::coord::Shift;
use plotters::coord::combinators::LogCoord;
use plotters::prelude::*;
use sfc_core::{Linearization, Model};
use sfc_study::flask::FlaskRow;
use sfc_study::scaling::ScalingRow;
use sfc_study::sweep::SweepRow;
use std::path::{Path, PathBuf};

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// One chart: drawn on any backend.
pub trait Chart {
    /// The file name without extension.
    fn name(&self) -> String;
    /// Pixel size.
    fn size(&self) -> (u32, u32);
    /// Draws the chart on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

/// Writes `chart` as `<dir>/<name>.svg` and `<dir>/<name>.png`.
pub fn write(chart: &impl Chart, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    crate::fonts()?;
    let err = |e: String| ReportError::Draw {
        chart: chart.name(),
        detail: e,
    };
    let svg = dir.join(format!("{}.svg", chart.name()));
    {
        let root = SVGBackend::new(&svg, chart.size()).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        chart.draw(&root).map_err(|e| err(e.to_string()))?;
        root.present().map_err(|e| err(e.to_string()))?;
    }
    let png = dir.join(format!("{}.png", chart.name()));
    {
        let root = BitMapBackend::new(&png, chart.size()).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        chart.draw(&root).map_err(|e| err(e.to_string()))?;
        root.present().map_err(|e| err(e.to_string()))?;
    }
    Ok(vec![svg, png])
}

const FONT: &str = "sans-serif";

/// One log-scaled axis of a panel: its range and description.
struct Axis<'s> {
    range: (f64, f64),
    desc: &'s str,
}

/// The coordinates of a log-log panel.
type LogLog = Cartesian2d<LogCoord<f64>, LogCoord<f64>>;

/// Every chart's log-log panel on `area`, captioned where given: its margins and label areas,
/// and the mesh with scientific tick labels, the fonts and light grid lines, drawn.
fn log_log<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: Option<&str>,
    x: Axis,
    y: Axis,
) -> Result<ChartContext<'a, DB, LogLog>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut builder = ChartBuilder::on(area);
    if let Some(caption) = caption {
        builder.caption(caption, (FONT, 20));
    }
    let ((xlo, xhi), (ylo, yhi)) = (x.range, y.range);
    let mut chart = builder
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d((xlo..xhi).log_scale(), (ylo..yhi).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(x.desc)
        .y_desc(y.desc)
        .x_label_formatter(&sci)
        .y_label_formatter(&sci)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(BLACK.mix(0.05))
        .draw()?;
    Ok(chart)
}

/// The polar method's rows of the scenario a chart of the sweep draws (every scenario for
/// `None`).
fn polar_rows<'r>(rows: &'r [SweepRow], scenario: Option<&str>) -> Vec<&'r SweepRow> {
    rows.iter()
        .filter(|r| of_scenario(r, scenario) && r.method == "polar")
        .collect()
}

/// Where a label of `size` for the marker at pixel `at` goes ([`place_label`]), and the thin
/// line that ties it to the marker when it was moved away (empty when it sits beside it).
fn placed(
    at: (i32, i32),
    size: (i32, i32),
    taken: &mut Vec<Rect>,
    area: (&std::ops::Range<i32>, &std::ops::Range<i32>),
) -> ((i32, i32), Vec<(i32, i32)>) {
    let (w, h) = size;
    let (dx, dy) = place_label(at, size, taken, area);
    let end = (if dx > 0 { dx } else { dx + w }, dy + h / 2);
    let leader = if dy.abs() > h {
        vec![(0, 0), end]
    } else {
        Vec::new()
    };
    ((dx, dy), leader)
}

/// The `n` dashes of a dashed line along a log axis from `lo` to `hi`: each dash's ends.
fn log_dashes(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = (f64, f64)> {
    let (a, b) = (lo.ln(), hi.ln());
    let parts = (2 * n) as f64;
    (0..n).map(move |k| {
        (
            (a + (b - a) * (2 * k) as f64 / parts).exp(),
            (a + (b - a) * (2 * k + 1) as f64 / parts).exp(),
        )
    })
}

/// Every chart's legend: a light box with a thin border at `position`, text of `size` px.
fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    size: u32,
) -> DrawResult<DB> {
    chart
        .configure_series_labels()
        .position(position)
        .label_font((FONT, size))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .draw()
}

/// A pixel rectangle `(left, top, right, bottom)`.
type Rect = (i32, i32, i32, i32);

/// A generous estimate of a label's size in pixels at `px` (the font's glyphs are narrower than
/// 0.56 em on average; a label is never drawn where a wider one would not fit).
fn text_size(text: &str, px: u32) -> (i32, i32) {
    let px = px as i32;
    (text.chars().count() as i32 * px * 56 / 100, px + 4)
}

/// Where plotters draws an upper-right legend of `entries` lines of at most `longest` characters
/// in the plotting area `xs` x `ys`, enlarged a little.
fn legend_box(
    xs: &std::ops::Range<i32>,
    ys: &std::ops::Range<i32>,
    entries: usize,
    longest: usize,
    px: u32,
) -> Rect {
    let (w, _) = text_size(&"x".repeat(longest), px);
    let h = entries as i32 * (px as i32 + 6) + 20;
    (xs.end - w - 45, ys.start, xs.end, ys.start + h)
}

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// The offset from `at` of a label of `size` that overlaps nothing `taken` and stays inside the
/// plotting area: right of the marker, above or below it, then left, then further out. The
/// label's box joins `taken`.
fn place_label(
    at: (i32, i32),
    size: (i32, i32),
    taken: &mut Vec<Rect>,
    area: (&std::ops::Range<i32>, &std::ops::Range<i32>),
) -> (i32, i32) {
    let (w, h) = size;
    let mut candidates = Vec::new();
    for step in 0..16 {
        let lift = step * (h + 2);
        for (dx, dy) in [
            (9, -h / 2 - lift),
            (9, -h / 2 + lift),
            (-w - 9, -h / 2 - lift),
            (-w - 9, -h / 2 + lift),
        ] {
            candidates.push((dx, dy));
        }
    }
    let inside = |r: &Rect| {
        r.0 >= area.0.start && r.2 <= area.0.end && r.1 >= area.1.start && r.3 <= area.1.end
    };
    let boxed = |(dx, dy): (i32, i32)| (at.0 + dx, at.1 + dy, at.0 + dx + w, at.1 + dy + h);
    // The first candidate inside the area with no overlap; failing that, the one inside that
    // overlaps least.
    let overlap = |r: &Rect| -> i64 {
        taken
            .iter()
            .filter(|t| overlaps(t, r))
            .map(|t| {
                i64::from(r.2.min(t.2) - r.0.max(t.0)) * i64::from(r.3.min(t.3) - r.1.max(t.1))
            })
            .sum()
    };
    let chosen = candidates
        .iter()
        .copied()
        .filter(|c| inside(&boxed(*c)))
        .min_by_key(|c| overlap(&boxed(*c)))
        .unwrap_or((9, -h / 2));
    taken.push(boxed(chosen));
    // The marker itself is not to be covered by a later label.
    taken.push((at.0 - 8, at.1 - 8, at.0 + 8, at.1 + 8));
    chosen
}

/// Colours that stay apart in print (the Tableau 10 set).
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn method_color(method: &str) -> RGBColor {
    match method {
        "polar" => PALETTE[0],
        "polar-warm" => PALETTE[7],
        "l1lp-microlp" => PALETTE[3],
        "l1lp-clarabel" => PALETTE[4],
        "l1lp-highs" => PALETTE[5],
        "socp" => PALETTE[2],
        _ => PALETTE[6],
    }
}

fn model_color(model: &str) -> RGBColor {
    match model {
        "point" => PALETTE[3],
        "soft-linear" => PALETTE[0],
        _ => PALETTE[1],
    }
}

/// One series of the sweep's charts: the rows of one scenario and model.
struct Series {
    scenario: String,
    model: String,
    /// The legend's name: the model, or `scenario, model` on a chart of several scenarios.
    name: String,
    color: RGBColor,
}

impl Series {
    fn holds(&self, r: &SweepRow) -> bool {
        r.scenario == self.scenario && r.model == self.model
    }
}

/// A series' `(J, K)` cells as dots of its colour at `alpha`, with their legend entry.
fn cells<'a, DB: DrawingBackend + 'a, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'a, DB, CT>,
    se: &Series,
    pts: &[(f64, f64)],
    alpha: f64,
) -> DrawResult<DB> {
    let style = se.color.mix(alpha).filled();
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, 4, style)))?
        .label(format!("{}: one cell (J, K)", se.name))
        .legend(move |(x, y)| Circle::new((x + 12, y), 4, style));
    Ok(())
}

/// The series of `rows`: one per model coloured by model where the rows are of one scenario,
/// else one per (scenario, model) in turn through the palette.
fn series(rows: &[&SweepRow]) -> Vec<Series> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in rows {
        let key = (r.scenario.clone(), r.model.clone());
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    let one = keys.iter().all(|k| k.0 == keys[0].0);
    keys.into_iter()
        .enumerate()
        .map(|(i, (scenario, model))| Series {
            name: if one {
                model.clone()
            } else {
                format!("{scenario}, {model}")
            },
            color: if one {
                model_color(&model)
            } else {
                PALETTE[i % PALETTE.len()]
            },
            scenario,
            model,
        })
        .collect()
}

/// The scenarios a chart of the sweep draws: one, or `None` for every row.
fn of_scenario(r: &SweepRow, scenario: Option<&str>) -> bool {
    scenario.is_none_or(|s| r.scenario == s)
}

/// The title's name of what a chart of the sweep draws.
fn scenario_title(rows: &[&SweepRow], scenario: Option<&str>) -> String {
    match scenario {
        Some(s) => s.to_string(),
        None => {
            let mut names: Vec<&str> = Vec::new();
            for r in rows {
                if !names.contains(&r.scenario.as_str()) {
                    names.push(&r.scenario);
                }
            }
            names.join(", ")
        }
    }
}

fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo.is_finite() && hi.is_finite() {
        (lo / 2.0, hi * 2.0)
    } else {
        (1e-3, 1.0)
    }
}

fn sci(v: &f64) -> String {
    if *v >= 0.01 && *v < 10_000.0 {
        let s = format!("{v}");
        if s.len() <= 6 { s } else { format!("{v:.3}") }
    } else {
        format!("{v:.0e}")
    }
}
