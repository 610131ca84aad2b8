//! Accuracy against cost, one point per `(J, K)` cell.

use super::*;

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
        let refs = polar_rows(self.rows, self.scenario);
        let rows: Vec<SweepRow> = refs.iter().map(|r| (*r).clone()).collect();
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
            let x = Axis {
                range: log_range(rows.iter().filter_map(cost).chain(extra)),
                desc: xdesc,
            };
            let y = Axis {
                range: (ylo, yhi),
                desc: "p95 of relative excess s / s_exact - 1 [1] (log)",
            };
            let mut chart = log_log(area, Some(title), x, y)?;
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
                // A label moved away from its marker is tied to it by a thin line.
                let ((dx, dy), leader) = placed(at, text_size(&name, 14), &mut taken, (&xs, &ys));
                chart.draw_series([EmptyElement::at((x, y))
                    + Cross::new((0, 0), 7, BLACK.stroke_width(2))
                    + PathElement::new(leader, BLACK.mix(0.45).stroke_width(1))
                    + Text::new(name, (dx, dy), (FONT, 14).into_font().color(&BLACK))])?;
            }
            if pi == 0 {
                for (se, t) in &exact {
                    let style = se.color.stroke_width(2);
                    let dashes = log_dashes(ylo, yhi, 24)
                        .map(|(y0, y1)| PathElement::new(vec![(*t, y0), (*t, y1)], style));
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
