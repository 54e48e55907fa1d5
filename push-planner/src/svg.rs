//! SVG pictures of a scene: the map with axes in metres, a scale bar and a legend; the
//! obstacles, the RRT* tree, the plan coloured by side, the start and the target.
//!
//! [`SvgFrame`] is the one mapping of world to picture (world frame, y up) that every
//! picture of a map shares: the planner's here, the coordinator's run pictures.

use crate::{CollisionWorld, ManipulationPlan};
use push_mechanics::{Pose2, Vector2};
use std::fmt::Write;

/// Colours of sides 0, 1, 2, … in pictures.
pub const SIDE_COLOURS: [&str; 6] = [
    "#d62728", "#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b",
];

/// Space left of the map (y labels), above it, below it (x labels), and right of it (the
/// scale bar and the legend), in pixels.
const LEFT: f64 = 52.0;
const TOP: f64 = 12.0;
const BOTTOM: f64 = 38.0;
const PANEL: f64 = 210.0;
/// The longest side of the map, in pixels; small maps stop at 200 px/m.
const MAP_PIXELS: f64 = 1100.0;

/// What a legend entry shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark<'a> {
    /// A line: colour, width (px), dashed or not.
    Line(&'a str, f64, bool),
    /// A filled square (obstacles).
    Fill(&'a str),
    /// A text symbol (×, ◆, …) in a colour.
    Symbol(&'a str, &'a str),
    /// An open circle (a replan, a tolerance ring) in a colour.
    Ring(&'a str),
    /// An arrowhead (a start pose) in a colour.
    Arrow(&'a str),
}

/// The mapping of scene pictures: world frame, y up, at most 200 px per metre and at most
/// 1100 px along the map's longer side, with axes, a scale bar and a legend panel.
#[derive(Debug, Clone, Copy)]
pub struct SvgFrame {
    x0: f64,
    y1: f64,
    span: [f64; 2],
    /// Pixels per metre.
    pub scale: f64,
    /// Width of the map in pixels.
    pub width: f64,
    /// Height of the map in pixels.
    pub height: f64,
}

impl SvgFrame {
    /// The frame of `world`'s bounds.
    pub fn new(world: &CollisionWorld) -> Self {
        let b = world.bounds();
        let span = [b[2] - b[0], b[3] - b[1]];
        let scale = (MAP_PIXELS / span[0].max(span[1])).min(200.0);
        SvgFrame {
            x0: b[0],
            y1: b[3],
            span,
            scale,
            width: span[0] * scale,
            height: span[1] * scale,
        }
    }
    /// Picture x of world x.
    pub fn x(&self, v: f64) -> f64 {
        LEFT + (v - self.x0) * self.scale
    }
    /// Picture y of world y.
    pub fn y(&self, v: f64) -> f64 {
        TOP + (self.y1 - v) * self.scale
    }
    /// Picture y just below the map and its x axis: where a caller's extra rows begin.
    pub fn below_map(&self) -> f64 {
        TOP + self.height + BOTTOM
    }
    /// Left and right picture x of the map (for rows aligned with it).
    pub fn map_x_range(&self) -> [f64; 2] {
        [LEFT, LEFT + self.width]
    }
    /// Width of the whole picture.
    pub fn picture_width(&self) -> f64 {
        LEFT + self.width + PANEL
    }

    /// Opens the `<svg>` (with `extra_height` pixels below the map and its axes), draws the
    /// map's bounds, `world`'s obstacles, the axes in metres and the scale bar.
    pub fn begin(&self, world: &CollisionWorld, extra_height: f64) -> String {
        let (w, h) = (self.width, self.height);
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" font-family="Helvetica, Arial, sans-serif" font-size="12">"#,
            self.picture_width(),
            self.below_map() + extra_height
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            s,
            r##"<rect x="{LEFT}" y="{TOP}" width="{w:.1}" height="{h:.1}" fill="#fafafa" stroke="#333"/>"##
        );
        for o in world.obstacles() {
            let pts: Vec<String> = o
                .vertices()
                .iter()
                .map(|p| format!("{:.1},{:.1}", self.x(p.x), self.y(p.y)))
                .collect();
            let _ = writeln!(s, r##"<polygon points="{}" fill="#555"/>"##, pts.join(" "));
        }
        self.axes(&mut s);
        s
    }

    /// Ticks and labels in metres on both axes, and the scale bar at the panel's top.
    fn axes(&self, s: &mut String) {
        let step = nice_step(self.span[0].max(self.span[1]), 8.0);
        let (x0, x1) = (self.x0, self.x0 + self.span[0]);
        let (y0, y1) = (self.y1 - self.span[1], self.y1);
        let bottom = TOP + self.height;
        for v in ticks(x0, x1, step) {
            let px = self.x(v);
            let _ = writeln!(
                s,
                r##"<line x1="{px:.1}" y1="{bottom:.1}" x2="{px:.1}" y2="{:.1}" stroke="#333"/><text x="{px:.1}" y="{:.1}" text-anchor="middle" fill="#333">{}</text>"##,
                bottom + 5.0,
                bottom + 18.0,
                label(v, step)
            );
        }
        for v in ticks(y0, y1, step) {
            let py = self.y(v);
            let _ = writeln!(
                s,
                r##"<line x1="{:.1}" y1="{py:.1}" x2="{LEFT}" y2="{py:.1}" stroke="#333"/><text x="{:.1}" y="{:.1}" text-anchor="end" fill="#333">{}</text>"##,
                LEFT - 5.0,
                LEFT - 8.0,
                py + 4.0,
                label(v, step)
            );
        }
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#333">x (m), world frame</text>"##,
            LEFT + self.width / 2.0,
            bottom + 33.0
        );
        let _ = writeln!(
            s,
            r##"<text x="14" y="{:.1}" text-anchor="middle" fill="#333" transform="rotate(-90 14 {:.1})">y (m)</text>"##,
            TOP + self.height / 2.0,
            TOP + self.height / 2.0
        );
        let (bx, by) = (LEFT + self.width + 20.0, TOP + 14.0);
        // The longest round length that fits the panel.
        let mut metres = nice_step(140.0 / self.scale, 1.0);
        while metres * self.scale > 140.0 {
            metres = nice_step(metres * 0.99, 2.0);
        }
        let bar = metres * self.scale;
        let _ = writeln!(
            s,
            r##"<line x1="{bx:.1}" y1="{by:.1}" x2="{:.1}" y2="{by:.1}" stroke="#000" stroke-width="3"/><line x1="{bx:.1}" y1="{:.1}" x2="{bx:.1}" y2="{:.1}" stroke="#000"/><line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#000"/><text x="{:.1}" y="{:.1}" fill="#000">{} m</text>"##,
            bx + bar,
            by - 5.0,
            by + 5.0,
            bx + bar,
            by - 5.0,
            bx + bar,
            by + 5.0,
            bx + bar + 6.0,
            by + 4.0,
            label(metres, metres)
        );
    }

    /// The legend, in the panel right of the map (below the scale bar).
    pub fn legend(&self, entries: &[(Mark<'_>, &str)]) -> String {
        let mut s = String::new();
        let x = LEFT + self.width + 20.0;
        for (i, (mark, text)) in entries.iter().enumerate() {
            let y = TOP + 44.0 + 20.0 * i as f64;
            let _ = match *mark {
                Mark::Line(colour, width, dashed) => writeln!(
                    s,
                    r#"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{colour}" stroke-width="{width}"{}/>"#,
                    x + 26.0,
                    if dashed {
                        r#" stroke-dasharray="5,3""#
                    } else {
                        ""
                    }
                ),
                Mark::Fill(colour) => writeln!(
                    s,
                    r#"<rect x="{:.1}" y="{:.1}" width="14" height="12" fill="{colour}"/>"#,
                    x + 6.0,
                    y - 6.0
                ),
                Mark::Symbol(symbol, colour) => writeln!(
                    s,
                    r#"<text x="{:.1}" y="{:.1}" fill="{colour}" font-size="16" text-anchor="middle">{symbol}</text>"#,
                    x + 13.0,
                    y + 5.0
                ),
                Mark::Ring(colour) => writeln!(
                    s,
                    r#"<circle cx="{:.1}" cy="{y:.1}" r="6" fill="none" stroke="{colour}" stroke-width="1.5"/>"#,
                    x + 13.0
                ),
                Mark::Arrow(colour) => writeln!(s, "{}", arrowhead(x + 13.0, y, 0.0, colour)),
            };
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" fill="#222">{}</text>"##,
                x + 34.0,
                y + 4.0,
                escape(text)
            );
        }
        s
    }

    /// The target: a cross at `position` and the tolerance ring of `radius` metres.
    pub fn target(&self, position: Vector2<f64>, radius: f64) -> String {
        let (px, py) = (self.x(position.x), self.y(position.y));
        format!(
            "<circle cx=\"{px:.1}\" cy=\"{py:.1}\" r=\"{:.1}\" fill=\"#2ca02c\" fill-opacity=\"0.12\" stroke=\"#2ca02c\" stroke-width=\"1.5\" stroke-dasharray=\"4,3\"><title>target, tolerance {radius} m</title></circle>\n\
             <path d=\"M{:.1},{py:.1}H{:.1}M{px:.1},{:.1}V{:.1}\" stroke=\"#2ca02c\" stroke-width=\"2\"/>\n",
            radius * self.scale,
            px - 6.0,
            px + 6.0,
            py - 6.0,
            py + 6.0
        )
    }

    /// An arrowhead at `pose` pointing along its heading, for start poses.
    pub fn pose(&self, pose: Pose2, colour: &str, title: &str) -> String {
        format!(
            "<g><title>{}</title>{}</g>\n",
            escape(title),
            arrowhead(self.x(pose.x), self.y(pose.y), pose.theta, colour)
        )
    }

    /// A polyline through world points, with `attributes` (stroke, width, …) and an optional
    /// `<title>`.
    pub fn polyline(
        &self,
        points: impl IntoIterator<Item = (f64, f64)>,
        attributes: &str,
        title: &str,
    ) -> String {
        let pts: Vec<String> = points
            .into_iter()
            .map(|(px, py)| format!("{:.1},{:.1}", self.x(px), self.y(py)))
            .collect();
        if title.is_empty() {
            format!(
                "<polyline points=\"{}\" fill=\"none\" {attributes}/>\n",
                pts.join(" ")
            )
        } else {
            format!(
                "<polyline points=\"{}\" fill=\"none\" {attributes}><title>{}</title></polyline>\n",
                pts.join(" "),
                escape(title)
            )
        }
    }
}

/// A filled triangle of 14 px at picture point (`x`, `y`), pointing along world heading
/// `theta` (y up in the world, down in the picture).
fn arrowhead(x: f64, y: f64, theta: f64, colour: &str) -> String {
    let (s, c) = theta.sin_cos();
    let at = |fwd: f64, left: f64| (x + c * fwd - s * left, y - (s * fwd + c * left));
    let (a, b, d) = (at(9.0, 0.0), at(-5.0, 6.0), at(-5.0, -6.0));
    format!(
        r#"<polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="{colour}" stroke="white" stroke-width="1"/>"#,
        a.0, a.1, b.0, b.1, d.0, d.1
    )
}

/// The smallest of 1, 2, 2.5, 5 × 10ᵏ that cuts `span` into at most `most` steps.
pub fn nice_step(span: f64, most: f64) -> f64 {
    let raw = (span / most).max(1e-9);
    let magnitude = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * magnitude)
}

/// Multiples of `step` within [lo, hi].
fn ticks(lo: f64, hi: f64, step: f64) -> impl Iterator<Item = f64> {
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(move |k| k as f64 * step)
}

/// `v` with as many decimals as `step` needs.
fn label(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else if (step * 10.0).fract().abs() < 1e-9 {
        1
    } else {
        2
    };
    let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Draws `world` (bounds, obstacles, axes, scale), and if given the plan's RRT* tree (light
/// grey), its object path (dashed) and its pushing trajectories coloured by side, the start
/// pose and the target with its tolerance, with a legend. World frame, y up.
pub fn render_svg(
    world: &CollisionWorld,
    plan: Option<&ManipulationPlan>,
    start: Option<Pose2>,
) -> String {
    let f = SvgFrame::new(world);
    let (x, y) = (|v: f64| f.x(v), |v: f64| f.y(v));
    let mut s = f.begin(world, 0.0);
    let mut legend = vec![(Mark::Fill("#555"), "obstacle".to_string())];
    if let Some(plan) = plan {
        for (a, c) in &plan.tree {
            let _ = writeln!(
                s,
                r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#ccc" stroke-width="0.6"/>"##,
                x(a.x),
                y(a.y),
                x(c.x),
                y(c.y)
            );
        }
        s += &f.polyline(
            plan.object_path.iter().map(|p| (p.x, p.y)),
            r##"stroke="#888" stroke-width="1.5" stroke-dasharray="5,4""##,
            "",
        );
        if !plan.tree.is_empty() {
            legend.push((Mark::Line("#ccc", 1.0, false), "RRT* tree".into()));
        }
        legend.push((
            Mark::Line("#888", 1.5, true),
            "object path (layer 1)".into(),
        ));
        let mut sides: Vec<usize> = plan.actions.iter().map(|a| a.side).collect();
        sides.sort_unstable();
        sides.dedup();
        for a in &plan.actions {
            let colour = SIDE_COLOURS[a.side % SIDE_COLOURS.len()];
            let points = a
                .trajectory
                .samples()
                .iter()
                .map(|p| (p.state.x, p.state.y));
            s += &f.polyline(
                points,
                &format!(r#"stroke="{colour}" stroke-width="3""#),
                &format!("side {}", a.side),
            );
        }
        for side in sides {
            let colour = SIDE_COLOURS[side % SIDE_COLOURS.len()];
            legend.push((
                Mark::Line(colour, 3.0, false),
                format!("push on side {side}"),
            ));
        }
        if let Some(end) = plan
            .actions
            .last()
            .map(|a| a.trajectory.last().state.position())
        {
            s += &f.target(end, 0.0);
            legend.push((
                Mark::Symbol("+", "#2ca02c"),
                "target (the plan's end)".into(),
            ));
        }
    }
    if let Some(p) = start {
        s += &f.pose(p, "#000", "object start");
        legend.push((Mark::Arrow("#000"), "object start".into()));
    }
    let entries: Vec<(Mark<'_>, &str)> = legend.iter().map(|(m, t)| (*m, t.as_str())).collect();
    s += &f.legend(&entries);
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_round_and_fit() {
        assert_eq!(nice_step(3.0, 8.0), 0.5);
        assert_eq!(nice_step(30.0, 8.0), 5.0);
        assert_eq!(nice_step(100.0, 8.0), 20.0);
        assert_eq!(nice_step(0.7, 8.0), 0.1);
        assert_eq!(label(-0.5, 0.5), "-0.5");
        assert_eq!(label(1e-17, 0.25), "0.00");
        assert_eq!(ticks(-0.75, 2.25, 0.5).count(), 6); // −0.5 … 2.0
    }

    #[test]
    fn a_scene_has_axes_a_scale_a_legend_and_stays_within_its_canvas() {
        let world = CollisionWorld::authors_arena();
        let svg = render_svg(&world, None, Some(Pose2::new(-0.35, -0.5, 0.0).unwrap()));
        for needle in [
            "x (m)",
            "y (m)",
            "0.5 m",
            "obstacle",
            "object start",
            ">1.5<",
        ] {
            assert!(svg.contains(needle), "{needle}");
        }
        let f = SvgFrame::new(&world);
        assert_eq!(f.scale, 200.0);
        // A 30 m map is drawn at most 1100 px wide, not 6000.
        let big = CollisionWorld::new(0.0, 0.0, 30.0, 15.0).unwrap();
        assert!((SvgFrame::new(&big).width - 1100.0).abs() < 1e-9);
    }
}
