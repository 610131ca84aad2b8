//! Q1's error against edges per contact.

use super::*;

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
        let rows = polar_rows(self.rows, self.scenario);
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
        let x = Axis {
            range: (xlo, xhi),
            desc: "edges per contact l (log)",
        };
        let y = Axis {
            range: (ylo, yhi.max(1.5)),
            desc: "p95 of Q1 error 1 - Q1_lin / Q1_exact [1] (log)",
        };
        let mut chart = log_log(&root, None, x, y)?;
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
        let dashes = log_dashes(xlo, xhi, 30)
            .map(|(x0, x1)| PathElement::new(vec![(x0, tol), (x1, tol)], floor));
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
            let ((dx, dy), leader) = placed(at, (w, h), &mut taken, (&xs, &ys));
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
