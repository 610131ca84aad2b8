//! Cost against problem size `ml`.

use super::*;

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
            let x = Axis {
                range: log_range(rows.iter().map(|r| r.ml as f64)),
                desc: "primitive wrenches ml (log)",
            };
            let y = Axis {
                range: (ylo, yhi),
                desc: "median time per solve [us] (log)",
            };
            let mut chart = log_log(area, Some(title), x, y)?;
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
