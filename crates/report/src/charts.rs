//! The charts, each drawn once for any plotters backend and written as SVG and PNG.

use crate::ReportError;
use plotters::coord::Shift;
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

/// The paper's Fig. 1: the sections `S_l` (bicone, eq. 7) and `S_e` (ellipsoid, eq. 8) at
/// `f_n = 1`, with the inscribed polytopes of the linearization, in normalized coordinates
/// (`f_o / mu`, `f_t / mu`, `f_s / mu_s`), drawn from the edges the code actually uses.
#[derive(Debug, Clone, Copy)]
pub struct Fig1 {
    /// `J`.
    pub j: usize,
    /// `K` of the ellipsoid's polytope (the bicone's is always 1).
    pub k: usize,
}

type P3 = (f64, f64, f64);

/// Plotters' 3-D y axis is vertical: (f_o, f_t, f_s) goes to (x, z, y).
fn p3(o: f64, t: f64, s: f64) -> P3 {
    (o, s, t)
}

/// The polytope of `edges` (south pole, rings of `n` south to north, north pole): its faces.
fn polytope_faces(edges: &[[f64; 4]], n: usize) -> Vec<Vec<P3>> {
    let v: Vec<P3> = edges.iter().map(|e| p3(e[1], e[2], e[3])).collect();
    let rings = (v.len() - 2) / n;
    let at = |r: usize, j: usize| v[1 + r * n + j % n];
    let mut faces = Vec::new();
    for j in 0..n {
        faces.push(vec![v[0], at(0, j), at(0, j + 1)]);
        faces.push(vec![v[v.len() - 1], at(rings - 1, j), at(rings - 1, j + 1)]);
        for r in 0..rings.saturating_sub(1) {
            faces.push(vec![at(r, j), at(r, j + 1), at(r + 1, j + 1), at(r + 1, j)]);
        }
    }
    faces
}

impl Chart for Fig1 {
    fn name(&self) -> String {
        "fig1-linearization".to_string()
    }
    fn size(&self) -> (u32, u32) {
        (1400, 720)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            &format!(
                "Fig. 1: sections of the soft-finger cones at f_n = 1 and their inscribed polytopes (J = {})",
                self.j
            ),
            (FONT, 26),
        )?;
        let panels = root.split_evenly((1, 2));
        let unit = Model::SoftLinear { mu: 1.0, mu_s: 1.0 };
        let unit_e = Model::SoftElliptic { mu: 1.0, mu_s: 1.0 };
        let (lin_l, lin_e) = match (
            Linearization::new(self.j, 1),
            Linearization::new(self.j, self.k),
        ) {
            (Ok(a), Ok(b)) => (a, b),
            _ => return Ok(()),
        };
        let cases = [
            (
                format!(
                    "S_l (eq. 7, bicone): linear model, K = 1, {} edges",
                    lin_l.edges_per_contact(&unit)
                ),
                lin_l.edges(&unit),
                true,
            ),
            (
                format!(
                    "S_e (eq. 8, ellipsoid): elliptic model, K = {}, {} edges",
                    self.k,
                    lin_e.edges_per_contact(&unit_e)
                ),
                lin_e.edges(&unit_e),
                false,
            ),
        ];
        for (panel, (title, edges, bicone)) in panels.iter().zip(cases) {
            let mut chart = ChartBuilder::on(panel)
                .caption(title, (FONT, 20))
                .margin(20)
                .build_cartesian_3d(-1.2..1.2, -1.2..1.2, -1.2..1.2)?;
            chart.with_projection(|mut p| {
                p.yaw = 0.55;
                p.pitch = 0.3;
                p.scale = 0.72;
                p.into_matrix()
            });
            chart
                .configure_axes()
                .light_grid_style(BLACK.mix(0.08))
                .max_light_lines(2)
                .label_style((FONT, 13))
                .draw()?;
            // The exact boundary as a wireframe: parallels and meridians.
            let grey = BLACK.mix(0.35).stroke_width(1);
            let radius = |s: f64| {
                if bicone {
                    1.0 - s.abs()
                } else {
                    (1.0 - s * s).max(0.0).sqrt()
                }
            };
            let parallels: Vec<f64> = (-5..=5).map(|i| i as f64 / 6.0).collect();
            for (i, &s) in parallels.iter().enumerate() {
                let pts: Vec<P3> = (0..=72)
                    .map(|a| {
                        let th = a as f64 * std::f64::consts::TAU / 72.0;
                        p3(radius(s) * th.cos(), radius(s) * th.sin(), s)
                    })
                    .collect();
                let series = chart.draw_series(LineSeries::new(pts, grey))?;
                if i == 0 {
                    series
                        .label(if bicone {
                            "exact section S_l: |f_o, f_t| / mu + |f_s| / mu_s <= 1"
                        } else {
                            "exact section S_e: (f_o^2 + f_t^2) / mu^2 + f_s^2 / mu_s'^2 <= 1"
                        })
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], grey));
                }
            }
            for m in 0..12 {
                let th = m as f64 * std::f64::consts::TAU / 12.0;
                let pts: Vec<P3> = (-40..=40)
                    .map(|i| {
                        let s = i as f64 / 40.0;
                        p3(radius(s) * th.cos(), radius(s) * th.sin(), s)
                    })
                    .collect();
                chart.draw_series(LineSeries::new(pts, grey))?;
            }
            // The inscribed polytope: translucent faces, dark edges, vertices.
            let color = if bicone { PALETTE[0] } else { PALETTE[1] };
            let n = self.j;
            let faces = polytope_faces(&edges, n);
            chart.draw_series(
                faces
                    .iter()
                    .map(|f| Polygon::new(f.clone(), color.mix(0.12).filled())),
            )?;
            let edge_style = color.stroke_width(2);
            let mut first = true;
            for f in &faces {
                let mut loop_pts = f.clone();
                loop_pts.push(f[0]);
                let s = chart.draw_series(LineSeries::new(loop_pts, edge_style))?;
                if first {
                    s.label("inscribed polytope (eq. 9-10): vertices on the boundary")
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 24, y)], edge_style)
                        });
                    first = false;
                }
            }
            chart.draw_series(
                edges
                    .iter()
                    .map(|e| Circle::new(p3(e[1], e[2], e[3]), 3, color.filled())),
            )?;
            let label = (FONT, 16).into_font().color(&BLACK);
            chart.draw_series([
                Text::new("f_o / (mu f_n) [1]", p3(-0.3, 1.9, -1.2), label.clone()),
                Text::new("f_t / (mu f_n) [1]", p3(1.6, -0.2, -1.2), label.clone()),
                Text::new("f_s / (mu_s f_n) [1]", p3(-1.3, 1.3, 1.3), label.clone()),
            ])?;
            legend(&mut chart, SeriesLabelPosition::UpperRight, 15)?;
        }
        Ok(())
    }
}

/// The paper's Fig. 3: each finger's `f_n, f_o, f_t, f_s` along a trajectory, the polar
/// method solid and the exact SOCP dashed: the flask (`J = 10, K = 1`), or a user's trajectory
/// at its recommended cell.
#[derive(Debug, Clone)]
pub struct Fig3<'a> {
    /// The rows of `flask-forces.csv` (or of a trajectory's forces).
    pub rows: &'a [FlaskRow],
    /// The model drawn.
    pub model: &'a str,
    /// The file name without extension (`fig3-flask-forces` for the paper's figure).
    pub name: String,
    /// What is drawn, for the title: `the whirling flask (soft-linear model, mu = 0.2, ...)`.
    pub what: String,
    /// The polar method's cell, for the title and legend: `J = 10, K = 1`.
    pub cell: String,
}

impl Fig3<'_> {
    /// The paper's figure: the flask in `model` at `J = 10, K = 1`.
    pub fn flask<'a>(rows: &'a [FlaskRow], model: &'a str) -> Fig3<'a> {
        Fig3 {
            rows,
            model,
            name: "fig3-flask-forces".to_string(),
            what: format!("the whirling flask ({model} model, mu = 0.2, mu_s = 0.4 mm)"),
            cell: "J = 10, K = 1".to_string(),
        }
    }
}

impl Chart for Fig3<'_> {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn size(&self) -> (u32, u32) {
        (1400, 950)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            &format!(
                "Fig. 3: finger forces on {}: polar {} solid, exact SOCP dashed",
                self.what, self.cell
            ),
            (FONT, 22),
        )?;
        let rows: Vec<&FlaskRow> = self.rows.iter().filter(|r| r.model == self.model).collect();
        type Component = (&'static str, &'static str, fn(&FlaskRow) -> f64);
        let comps: [Component; 4] = [
            ("normal force f_n", "f_n [N]", |r| r.f_n),
            ("tangential force f_o", "f_o [N]", |r| r.f_o),
            ("tangential force f_t", "f_t [N]", |r| r.f_t),
            ("spin moment f_s", "f_s [N mm]", |r| r.f_s),
        ];
        let t_min = rows.iter().map(|r| r.t).fold(f64::INFINITY, f64::min);
        let t_min = if t_min.is_finite() { t_min } else { 0.0 };
        let t_max = rows
            .iter()
            .map(|r| r.t)
            .fold(t_min, f64::max)
            .max(t_min + 1e-9);
        for (idx, (area, (title, unit, get))) in
            root.split_evenly((2, 2)).iter().zip(comps).enumerate()
        {
            let vals: Vec<f64> = rows.iter().map(|r| get(r)).collect();
            let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let (lo, hi) = if lo.is_finite() && hi.is_finite() {
                let pad = ((hi - lo) * 0.08).max(1e-3);
                (lo - pad, hi + pad)
            } else {
                (-1.0, 1.0)
            };
            let mut chart = ChartBuilder::on(area)
                .caption(title, (FONT, 19))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(70)
                .build_cartesian_2d(t_min..t_max, lo..hi)?;
            chart
                .configure_mesh()
                .x_desc("time t [s]")
                .y_desc(unit)
                .y_label_formatter(&|v: &f64| {
                    format!("{:.1}", if v.abs() < 1e-9 { 0.0 } else { *v })
                })
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .light_line_style(BLACK.mix(0.05))
                .draw()?;
            let fingers = rows.iter().map(|r| r.finger).max().unwrap_or(0);
            for finger in 1..=fingers {
                let color = PALETTE[(finger - 1) % PALETTE.len()];
                let pts = |method: &str| -> Vec<(f64, f64)> {
                    rows.iter()
                        .filter(|r| r.finger == finger && r.method == method)
                        .map(|r| (r.t, get(r)))
                        .collect()
                };
                let solid = color.stroke_width(2);
                let s = chart.draw_series(LineSeries::new(pts("polar"), solid))?;
                if idx == 0 {
                    s.label(format!("finger {finger}, polar ({})", self.cell))
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], solid));
                }
                let dashed = color.mix(0.9).stroke_width(2);
                let s = chart.draw_series(DashedLineSeries::new(pts("socp"), 7, 5, dashed))?;
                if idx == 0 {
                    s.label(format!("finger {finger}, exact SOCP"))
                        .legend(move |(x, y)| {
                            EmptyElement::at((x, y))
                                + PathElement::new(vec![(0, 0), (7, 0)], dashed)
                                + PathElement::new(vec![(12, 0), (19, 0)], dashed)
                        });
                }
            }
            if idx == 0 {
                legend(&mut chart, SeriesLabelPosition::UpperRight, 13)?;
            }
        }
        Ok(())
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

/// p95 excess against cost, one point per `(J, K)` cell of the polar method (the random
/// families in reports/, a user's sets in `sfc study`), Pareto fronts drawn, MuJoCo's and
/// GraspIt!'s linearizations labelled, the exact answer's time a dashed vertical line.
#[derive(Debug, Clone)]
pub struct AccuracyVsCost<'a> {
    /// The sweep's rows (those of `scenario`, method `polar`, are drawn).
    pub rows: &'a [SweepRow],
    /// The scenario drawn, `None` for every scenario of the rows (one series per set).
    pub scenario: Option<&'a str>,
}

impl Chart for AccuracyVsCost<'_> {
    fn name(&self) -> String {
        "accuracy-vs-cost".to_string()
    }
    fn size(&self) -> (u32, u32) {
        (1500, 720)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let rows: Vec<SweepRow> = self
            .rows
            .iter()
            .filter(|r| of_scenario(r, self.scenario) && r.method == "polar")
            .cloned()
            .collect();
        let refs: Vec<&SweepRow> = rows.iter().collect();
        let all = series(&refs);
        let root = root.titled(
            &format!(
                "Accuracy against cost of the linearization ({} grasps, polar method): one point per (J, K)",
                scenario_title(&refs, self.scenario)
            ),
            (FONT, 24),
        )?;
        type Cost = fn(&SweepRow) -> Option<f64>;
        let panels: [(&str, &str, Cost); 2] = [
            (
                "against time per solve",
                "median time per solve, polar cold [us] (log)",
                |r| r.time_median_ns.map(|t| t / 1e3),
            ),
            (
                "against edges per contact",
                "edges per contact l (log)",
                |r| r.edges_per_contact.map(|e| e as f64),
            ),
        ];
        let (ylo, yhi) = log_range(rows.iter().filter_map(|r| r.excess_p95));
        // The exact method's median time per model: cells right of it cost more than the exact
        // answer.
        let exact: Vec<(&Series, f64)> = all
            .iter()
            .filter_map(|se| {
                let t = self
                    .rows
                    .iter()
                    .find(|r| se.holds(r) && r.method == "socp")?
                    .time_median_ns?
                    / 1e3;
                (t > 0.0).then_some((se, t))
            })
            .collect();
        for (pi, (area, (title, xdesc, cost))) in
            root.split_evenly((1, 2)).iter().zip(panels).enumerate()
        {
            let extra: Vec<f64> = if pi == 0 {
                exact.iter().map(|e| e.1).collect()
            } else {
                Vec::new()
            };
            let (xlo, xhi) = log_range(rows.iter().filter_map(cost).chain(extra));
            let mut chart = ChartBuilder::on(area)
                .caption(title, (FONT, 20))
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(80)
                .build_cartesian_2d((xlo..xhi).log_scale(), (ylo..yhi).log_scale())?;
            chart
                .configure_mesh()
                .x_desc(xdesc)
                .y_desc("p95 of relative excess s / s_exact - 1 [1] (log)")
                .x_label_formatter(&sci)
                .y_label_formatter(&sci)
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .light_line_style(BLACK.mix(0.05))
                .draw()?;
            let front = sfc_study::recommend::pareto(&rows, cost);
            for se in &all {
                let color = se.color;
                let pts: Vec<(f64, f64, bool)> = rows
                    .iter()
                    .zip(&front)
                    .filter(|(r, _)| se.holds(r))
                    .filter_map(|(r, f)| {
                        let (x, y) = (cost(r)?, r.excess_p95?);
                        (x > 0.0 && y > 0.0 && y.is_finite()).then_some((x, y, *f))
                    })
                    .collect();
                let dots: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.1)).collect();
                cells(&mut chart, se, &dots, 0.55)?;
                let mut f: Vec<(f64, f64)> =
                    pts.iter().filter(|p| p.2).map(|p| (p.0, p.1)).collect();
                f.sort_by(|a, b| a.0.total_cmp(&b.0));
                let style = color.stroke_width(2);
                chart
                    .draw_series(LineSeries::new(f, style))?
                    .label(format!("{}: Pareto front", se.name))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
            }
            // The named rows of popular tools: each label placed where it overlaps no other
            // label and not the legend (upper right of the left panel).
            let (xs, ys) = chart.plotting_area().get_pixel_range();
            let mut taken: Vec<Rect> = Vec::new();
            if pi == 0 {
                let entries = all.len() * 2 + exact.len();
                let longest = all
                    .iter()
                    .map(|se| format!("{}: exact answer's time (native SOCP)", se.name).len())
                    .max()
                    .unwrap_or(0);
                taken.push(legend_box(&xs, &ys, entries, longest, 14));
            }
            for r in rows.iter().filter(|r| !r.label.is_empty()) {
                let (Some(x), Some(y)) = (cost(r), r.excess_p95) else {
                    continue;
                };
                if !(x > 0.0 && y > 0.0 && y.is_finite()) {
                    continue;
                }
                let of = all
                    .iter()
                    .find(|se| se.holds(r))
                    .map_or(r.model.as_str(), |se| se.name.as_str());
                let name = match r.label.as_str() {
                    "mujoco-condim4" => format!("MuJoCo pyramid ({of})"),
                    "graspit" if all.iter().any(|se| se.scenario != all[0].scenario) => {
                        format!("GraspIt! ellipsoid ({of})")
                    }
                    "graspit" => "GraspIt! ellipsoid (20 edges)".to_string(),
                    other => other.to_string(),
                };
                let at = chart.backend_coord(&(x, y));
                let (w, h) = text_size(&name, 14);
                let (dx, dy) = place_label(at, (w, h), &mut taken, (&xs, &ys));
                // A label moved away from its marker is tied to it by a thin line.
                let end = (if dx > 0 { dx } else { dx + w }, dy + h / 2);
                let leader = if dy.abs() > h {
                    vec![(0, 0), end]
                } else {
                    Vec::new()
                };
                chart.draw_series([EmptyElement::at((x, y))
                    + Cross::new((0, 0), 7, BLACK.stroke_width(2))
                    + PathElement::new(leader, BLACK.mix(0.45).stroke_width(1))
                    + Text::new(name, (dx, dy), (FONT, 14).into_font().color(&BLACK))])?;
            }
            if pi == 0 {
                for (se, t) in &exact {
                    let style = se.color.stroke_width(2);
                    let dashes = (0..24).map(|k| {
                        let (a, b) = (ylo.ln(), yhi.ln());
                        let y0 = (a + (b - a) * (2 * k) as f64 / 48.0).exp();
                        let y1 = (a + (b - a) * (2 * k + 1) as f64 / 48.0).exp();
                        PathElement::new(vec![(*t, y0), (*t, y1)], style)
                    });
                    chart
                        .draw_series(dashes)?
                        .label(format!("{}: exact answer's time (native SOCP)", se.name))
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 8, y)], style));
                }
                legend(&mut chart, SeriesLabelPosition::UpperRight, 14)?;
            }
        }
        Ok(())
    }
}

/// The certificate against the truth: for every `(J, K)` cell, the certified gap
/// `s / s_lower - 1` (no SOCP) against the true excess `s / s_exact - 1`, median and max. The
/// law `s_lower <= s_exact` puts every point on or above the diagonal.
#[derive(Debug, Clone)]
pub struct BracketVsExcess<'a> {
    /// The sweep's rows (those of `scenario`, method `polar`, are drawn).
    pub rows: &'a [SweepRow],
    /// The scenario drawn, `None` for every scenario of the rows (one series per set).
    pub scenario: Option<&'a str>,
}

impl Chart for BracketVsExcess<'_> {
    fn name(&self) -> String {
        "bracket-vs-excess".to_string()
    }
    fn size(&self) -> (u32, u32) {
        (1500, 720)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let rows: Vec<&SweepRow> = self
            .rows
            .iter()
            .filter(|r| of_scenario(r, self.scenario) && r.method == "polar")
            .collect();
        let all = series(&rows);
        let root = root.titled(
            &format!(
                "Certified gap (circumscribed cones, no SOCP) against the true excess over the exact SOCP ({} grasps, polar method): one point per (J, K)",
                scenario_title(&rows, self.scenario)
            ),
            (FONT, 22),
        )?;
        type Pick = fn(&SweepRow) -> Option<(f64, f64)>;
        let panels: [(&str, &str, Pick); 2] = [
            ("largest over the wrenches", "max", |r| {
                r.excess_max.zip(r.gap_max)
            }),
            ("median over the wrenches", "median", |r| {
                r.excess_median.zip(r.gap_median)
            }),
        ];
        let ok = |(x, y): (f64, f64)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite();
        let points: Vec<(f64, f64)> = rows
            .iter()
            .flat_map(|r| panels.iter().filter_map(|p| (p.2)(r)))
            .filter(|p| ok(*p))
            .collect();
        let (lo, hi) = log_range(points.iter().flat_map(|p| [p.0, p.1]));
        for (pi, (area, (title, stat, pick))) in
            root.split_evenly((1, 2)).iter().zip(panels).enumerate()
        {
            let mut chart = ChartBuilder::on(area)
                .caption(title, (FONT, 20))
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(80)
                .build_cartesian_2d((lo..hi).log_scale(), (lo..hi).log_scale())?;
            chart
                .configure_mesh()
                .x_desc(format!("{stat} of true excess s / s_exact - 1 [1] (log)"))
                .y_desc(format!("{stat} of certified gap s / s_lower - 1 [1] (log)"))
                .x_label_formatter(&sci)
                .y_label_formatter(&sci)
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .light_line_style(BLACK.mix(0.05))
                .draw()?;
            let diag = BLACK.mix(0.6).stroke_width(1);
            chart
                .draw_series(LineSeries::new([(lo, lo), (hi, hi)], diag))?
                .label("gap = excess (the certificate is exact)")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], diag));
            for se in &all {
                let pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| se.holds(r))
                    .filter_map(|r| pick(r))
                    .filter(|p| ok(*p))
                    .collect();
                cells(&mut chart, se, &pts, 0.6)?;
            }
            if pi == 0 {
                legend(&mut chart, SeriesLabelPosition::UpperLeft, 14)?;
            }
        }
        Ok(())
    }
}

/// Log-log time per solve against `ml`, per method, with the fitted slopes in the legend.
#[derive(Debug, Clone)]
pub struct Scaling<'a> {
    /// The rows of `scaling.csv`.
    pub rows: &'a [ScalingRow],
}

impl Chart for Scaling<'_> {
    fn name(&self) -> String {
        "scaling".to_string()
    }
    fn size(&self) -> (u32, u32) {
        (1500, 760)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            "Cost against problem size ml (the paper's O(ml) claim): median time per solve, log-log, slope of the fit [95% interval]",
            (FONT, 22),
        )?;
        let series = [
            ("m", "varying m at l = 12 (J = 10, K = 1)"),
            ("l", "varying l at m = 8"),
        ];
        let (ylo, yhi) = log_range(
            self.rows
                .iter()
                .filter_map(|r| r.time_median_ns.map(|t| t / 1e3)),
        );
        for (area, (key, title)) in root.split_evenly((1, 2)).iter().zip(series) {
            let rows: Vec<&ScalingRow> = self.rows.iter().filter(|r| r.series == key).collect();
            let (xlo, xhi) = log_range(rows.iter().map(|r| r.ml as f64));
            let mut chart = ChartBuilder::on(area)
                .caption(title, (FONT, 20))
                .margin(15)
                .x_label_area_size(50)
                .y_label_area_size(80)
                .build_cartesian_2d((xlo..xhi).log_scale(), (ylo..yhi).log_scale())?;
            chart
                .configure_mesh()
                .x_desc("primitive wrenches ml (log)")
                .y_desc("median time per solve [us] (log)")
                .x_label_formatter(&sci)
                .y_label_formatter(&sci)
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 16))
                .light_line_style(BLACK.mix(0.05))
                .draw()?;
            let mut methods: Vec<&str> = Vec::new();
            for r in &rows {
                if !methods.contains(&r.method.as_str()) {
                    methods.push(&r.method);
                }
            }
            for method in methods {
                let color = method_color(method);
                let pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| r.method == method)
                    .filter_map(|r| r.time_median_ns.map(|t| (r.ml as f64, t / 1e3)))
                    .collect();
                let fit = rows.iter().find(|r| r.method == method);
                let label = match fit.and_then(|r| r.slope.zip(r.slope_low).zip(r.slope_high)) {
                    Some(((s, lo), hi)) => format!("{method}: slope {s:.2} [{lo:.2}, {hi:.2}]"),
                    None => format!("{method}: too few points for a slope"),
                };
                let style = color.stroke_width(2);
                chart
                    .draw_series(LineSeries::new(pts.clone(), style))?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
            }
            legend(&mut chart, SeriesLabelPosition::UpperLeft, 14)?;
        }
        Ok(())
    }
}

/// Ferrari and Canny's Q1 error `1 - Q1_lin / Q1_exact` (p95 over the grasps) against edges per
/// contact, one point per `(J, K)` cell of the polar method, the front of the cheapest cells
/// drawn, and the field's stand-ins for the soft finger marked against the exact soft-finger Q1
/// of the same grasps: MuJoCo's pyramid, GraspIt!'s rings and an 8-edge point cone without spin
/// friction. A dashed line marks the exact Q1's bracket width, below which an error is not
/// resolved.
#[derive(Debug, Clone)]
pub struct Q1Error<'a> {
    /// The sweep's rows (those of `scenario`, method `polar`, are drawn).
    pub rows: &'a [SweepRow],
    /// The stand-ins (those of `scenario` are drawn).
    pub standins: &'a [sfc_study::q1::StandinRow],
    /// The scenario drawn, `None` for every scenario of the rows (one series per set).
    pub scenario: Option<&'a str>,
}

/// The rows of `points` (edges, error) that no other point beats in both: the cheapest cells for
/// their error, in order of edges.
fn lower_front(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for p in sorted {
        if front.last().is_none_or(|l| p.1 < l.1) {
            front.push(p);
        }
    }
    front
}

impl Chart for Q1Error<'_> {
    fn name(&self) -> String {
        "q1-error-vs-edges".to_string()
    }
    fn size(&self) -> (u32, u32) {
        (1200, 760)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let rows: Vec<&SweepRow> = self
            .rows
            .iter()
            .filter(|r| of_scenario(r, self.scenario) && r.method == "polar")
            .collect();
        let standins: Vec<&sfc_study::q1::StandinRow> = self
            .standins
            .iter()
            .filter(|r| self.scenario.is_none_or(|s| r.scenario == s))
            .collect();
        let all = series(&rows);
        let root = root.titled(
            &format!(
                "Q1 error of the linearized cones against the exact cones' Q1 of the same grasps ({} grasps, p95 over the grasps)",
                scenario_title(&rows, self.scenario)
            ),
            (FONT, 22),
        )?;
        let ok = |(x, y): (f64, f64)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite();
        let point = |r: &SweepRow| Some((r.edges_per_contact? as f64, r.q1_error_p95?));
        let marks: Vec<(f64, f64)> = standins
            .iter()
            .filter_map(|s| Some((s.edges_per_contact? as f64, s.q1_error_p95?)))
            .filter(|p| ok(*p))
            .collect();
        let drawn: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|r| point(r))
            .filter(|p| ok(*p))
            .chain(marks.iter().copied())
            .collect();
        let (xlo, xhi) = log_range(drawn.iter().map(|p| p.0));
        let tol = sfc_study::q1::TOL;
        let (ylo, yhi) = log_range(drawn.iter().map(|p| p.1).chain([tol]));
        let mut chart = ChartBuilder::on(&root)
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d((xlo..xhi).log_scale(), (ylo..yhi.max(1.5)).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("edges per contact l (log)")
            .y_desc("p95 of Q1 error 1 - Q1_lin / Q1_exact [1] (log)")
            .x_label_formatter(&sci)
            .y_label_formatter(&sci)
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .light_line_style(BLACK.mix(0.05))
            .draw()?;
        for se in &all {
            let color = se.color;
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| se.holds(r))
                .filter_map(|r| point(r))
                .filter(|p| ok(*p))
                .collect();
            cells(&mut chart, se, &pts, 0.5)?;
            let style = color.stroke_width(2);
            chart
                .draw_series(LineSeries::new(lower_front(&pts), style))?
                .label(format!("{}: the cheapest cells for their error", se.name))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
        }
        let floor = BLACK.mix(0.5).stroke_width(1);
        let dashes = (0..30).map(|k| {
            let (a, b) = (xlo.ln(), xhi.ln());
            let x0 = (a + (b - a) * (2 * k) as f64 / 60.0).exp();
            let x1 = (a + (b - a) * (2 * k + 1) as f64 / 60.0).exp();
            PathElement::new(vec![(x0, tol), (x1, tol)], floor)
        });
        chart
            .draw_series(dashes)?
            .label("exact Q1 bracketed to this width: smaller errors are not resolved")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 8, y)], floor));
        // The stand-ins, each label placed where it overlaps no other label and not the legend.
        let (xs, ys) = chart.plotting_area().get_pixel_range();
        let longest = all
            .iter()
            .map(|se| format!("{}: the cheapest cells for their error", se.name).len())
            .chain([66])
            .max()
            .unwrap_or(0);
        // The legend sits lower left, where coarse cells (large errors) never are.
        let upper_right = legend_box(&xs, &ys, all.len() * 2 + 1, longest, 14);
        let (w, h) = (upper_right.2 - upper_right.0, upper_right.3 - upper_right.1);
        let mut taken: Vec<Rect> = vec![(xs.start, ys.end - h, xs.start + w, ys.end)];
        // No label covers a marker or a cell's point.
        for p in &drawn {
            let (px, py) = chart.backend_coord(p);
            taken.push((px - 8, py - 8, px + 8, py + 8));
        }
        let several = standins.iter().any(|s| s.scenario != standins[0].scenario);
        for s in &standins {
            let (Some(x), Some(y)) = (s.edges_per_contact.map(|e| e as f64), s.q1_error_p95) else {
                continue;
            };
            if !ok((x, y)) {
                continue;
            }
            let of = if several {
                format!("{}, {}", s.scenario, s.model)
            } else {
                s.model.clone()
            };
            let name = match s.standin.as_str() {
                "mujoco-pyramid" => format!("MuJoCo pyramid ({of})"),
                "graspit" => format!("GraspIt! rings ({of})"),
                "point-cone-8" => format!("point cone, 8 edges, no spin ({of})"),
                other => format!("{other} ({of})"),
            };
            let at = chart.backend_coord(&(x, y));
            let (w, h) = text_size(&name, 14);
            let (dx, dy) = place_label(at, (w, h), &mut taken, (&xs, &ys));
            let end = (if dx > 0 { dx } else { dx + w }, dy + h / 2);
            let leader = if dy.abs() > h {
                vec![(0, 0), end]
            } else {
                Vec::new()
            };
            // The stand-in's shape, in its model's colour.
            let color = all
                .iter()
                .find(|se| se.scenario == s.scenario && se.model == s.model)
                .map_or(BLACK, |se| se.color);
            let style = color.stroke_width(3);
            let mark: DynElement<DB, (i32, i32)> = match s.standin.as_str() {
                "mujoco-pyramid" => Cross::new((0, 0), 7, style).into_dyn(),
                "graspit" => TriangleMarker::new((0, 0), 8, style).into_dyn(),
                _ => Rectangle::new([(-6, -6), (6, 6)], style).into_dyn(),
            };
            // A label left of its marker ends at the marker's side of its box.
            let font = (FONT, 14).into_font().color(&BLACK);
            let text = if dx < 0 {
                Text::new(
                    name,
                    (dx + w, dy),
                    font.pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Right,
                        plotters::style::text_anchor::VPos::Top,
                    )),
                )
            } else {
                Text::new(name, (dx, dy), font)
            };
            chart.draw_series([EmptyElement::at((x, y))
                + mark
                + PathElement::new(leader, BLACK.mix(0.45).stroke_width(1))
                + text])?;
        }
        legend(&mut chart, SeriesLabelPosition::LowerLeft, 14)?;
        Ok(())
    }
}
