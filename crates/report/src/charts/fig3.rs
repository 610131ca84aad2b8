//! The paper's Fig. 3: each finger's forces along a trajectory.

use super::*;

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
