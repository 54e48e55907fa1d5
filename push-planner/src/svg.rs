//! An SVG picture of a scene: obstacles, the RRT* tree, and a plan coloured by side.

use crate::{CollisionWorld, ManipulationPlan};
use push_mechanics::Pose2;
use std::fmt::Write;

/// Colours of sides 0, 1, 2, … in pictures.
pub const SIDE_COLOURS: [&str; 6] = [
    "#d62728", "#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b",
];

/// The mapping of scene pictures: world frame, 1 m = 200 px, y up; shared by every
/// picture of the arena.
#[derive(Debug, Clone, Copy)]
pub struct SvgFrame {
    x0: f64,
    y1: f64,
    scale: f64,
    /// Width of the map in pixels.
    pub width: f64,
    /// Height of the map in pixels.
    pub height: f64,
}

impl SvgFrame {
    /// The frame of `world`'s bounds.
    pub fn new(world: &CollisionWorld) -> Self {
        let b = world.bounds();
        let scale = 200.0;
        SvgFrame {
            x0: b[0],
            y1: b[3],
            scale,
            width: (b[2] - b[0]) * scale,
            height: (b[3] - b[1]) * scale,
        }
    }
    /// Picture x of world x.
    pub fn x(&self, v: f64) -> f64 {
        (v - self.x0) * self.scale
    }
    /// Picture y of world y.
    pub fn y(&self, v: f64) -> f64 {
        (self.y1 - v) * self.scale
    }
    /// Opens the `<svg>` (with `extra_height` pixels below the map) and draws the map's
    /// bounds and `world`'s obstacles.
    pub fn begin(&self, world: &CollisionWorld, extra_height: f64) -> String {
        let (w, h) = (self.width, self.height);
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{:.0}" font-family="Helvetica" font-size="11">"#,
            h + extra_height
        );
        let _ = writeln!(
            s,
            r##"<rect width="{w:.1}" height="{h:.1}" fill="#fafafa" stroke="#333"/>"##
        );
        for o in world.obstacles() {
            let pts: Vec<String> = o
                .vertices()
                .iter()
                .map(|p| format!("{:.1},{:.1}", self.x(p.x), self.y(p.y)))
                .collect();
            let _ = writeln!(s, r##"<polygon points="{}" fill="#555"/>"##, pts.join(" "));
        }
        s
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
            format!("<polyline points=\"{}\" fill=\"none\" {attributes}><title>{title}</title></polyline>\n", pts.join(" "))
        }
    }
}

/// Draws `world` (bounds, obstacles), and if given the plan's RRT* tree (light grey), its
/// object path (dashed) and its pushing trajectories coloured by side, and the start pose.
/// World frame, 1 m = 200 px, y up.
pub fn render_svg(
    world: &CollisionWorld,
    plan: Option<&ManipulationPlan>,
    start: Option<Pose2>,
) -> String {
    let f = SvgFrame::new(world);
    let (x, y) = (|v: f64| f.x(v), |v: f64| f.y(v));
    let mut s = f.begin(world, 0.0);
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
    }
    if let Some(p) = start {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.1}" cy="{:.1}" r="6" fill="#000"/>"##,
            x(p.x),
            y(p.y)
        );
    }
    s.push_str("</svg>\n");
    s
}
