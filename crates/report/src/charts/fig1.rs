//! The paper's Fig. 1: the exact sections and their inscribed polytopes.

use super::*;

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
