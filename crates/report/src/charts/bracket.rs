//! The certified gap against the true excess.

use super::*;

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
        let rows = polar_rows(self.rows, self.scenario);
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
            let (xdesc, ydesc) = (
                format!("{stat} of true excess s / s_exact - 1 [1] (log)"),
                format!("{stat} of certified gap s / s_lower - 1 [1] (log)"),
            );
            let x = Axis {
                range: (lo, hi),
                desc: &xdesc,
            };
            let y = Axis {
                range: (lo, hi),
                desc: &ydesc,
            };
            let mut chart = log_log(area, Some(title), x, y)?;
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
