//! An SVG picture of a scene: obstacles, the RRT* tree, and a plan coloured by side.

use crate::{CollisionWorld, ManipulationPlan};
use push_mechanics::Pose2;
use std::fmt::Write;

/// Colours of sides 0, 1, 2, … in pictures.
pub const SIDE_COLOURS: [&str; 6] = [
    "#d62728", "#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b",
];

/// Draws `world` (bounds, obstacles), and if given the plan's RRT* tree (light grey), its
/// object path (dashed) and its pushing trajectories coloured by side, and the start pose.
/// World frame, 1 m = 200 px, y up.
pub fn render_svg(
    world: &CollisionWorld,
    plan: Option<&ManipulationPlan>,
    start: Option<Pose2>,
) -> String {
    let b = world.bounds();
    let scale = 200.0;
    let (w, h) = ((b[2] - b[0]) * scale, (b[3] - b[1]) * scale);
    let x = |v: f64| (v - b[0]) * scale;
    let y = |v: f64| (b[3] - v) * scale;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.1} {h:.1}">"#
    );
    let _ = writeln!(
        s,
        r##"<rect x="0" y="0" width="{w:.1}" height="{h:.1}" fill="#fafafa" stroke="#333"/>"##
    );
    for o in world.obstacles() {
        let pts: Vec<String> = o
            .vertices()
            .iter()
            .map(|p| format!("{:.1},{:.1}", x(p.x), y(p.y)))
            .collect();
        let _ = writeln!(s, r##"<polygon points="{}" fill="#555"/>"##, pts.join(" "));
    }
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
        let pts: Vec<String> = plan
            .object_path
            .iter()
            .map(|p| format!("{:.1},{:.1}", x(p.x), y(p.y)))
            .collect();
        let _ = writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#888" stroke-width="1.5" stroke-dasharray="5,4"/>"##,
            pts.join(" ")
        );
        for a in &plan.actions {
            let colour = SIDE_COLOURS[a.side % SIDE_COLOURS.len()];
            let pts: Vec<String> = a
                .trajectory
                .samples()
                .iter()
                .map(|p| format!("{:.1},{:.1}", x(p.state.x), y(p.state.y)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="3"><title>side {}</title></polyline>"#,
                pts.join(" "),
                a.side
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
