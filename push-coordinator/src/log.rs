//! The record of a run: per tick, as JSON lines, and as an SVG picture.

use crate::CoordinatorEvent;
use push_mechanics::Pose2;
use push_mechanics::Vector2;
use push_planner::{nice_step, CollisionWorld, ManipulationPlan, Mark, SvgFrame, SIDE_COLOURS};
use serde::Serialize;
use std::fmt::Write as _;
use std::io::Write;

/// One tick of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRecord {
    /// Time (s).
    pub t: f64,
    /// Root status (`SUCCESS`, `FAILURE`, `RUNNING`).
    pub status: String,
    /// The active leaf.
    pub active: String,
    /// Command (v, ω).
    pub command: [f64; 2],
    /// Plan version.
    pub plan_version: u32,
    /// Current action.
    pub action: usize,
    /// Proper contact.
    pub contact: bool,
    /// Robot pose (measured, world frame).
    pub robot: Pose2,
    /// Object pose (measured, world frame).
    pub object: Pose2,
    /// Events since the last record.
    pub events: Vec<CoordinatorEvent>,
}

/// A whole run: records, the plans by version, and external events.
#[derive(Debug, Clone, Default)]
pub struct RunLog {
    /// The records.
    pub records: Vec<RunRecord>,
    /// Every plan computed, with its version.
    pub plans: Vec<(u32, ManipulationPlan)>,
    /// Disturbances: time and where the object was.
    pub disturbances: Vec<(f64, Pose2)>,
    /// The target's position (world frame) and its tolerance (m), for pictures.
    pub target: Option<(Vector2<f64>, f64)>,
}

impl RunLog {
    /// The records as JSON lines.
    pub fn write_jsonl(&self, out: &mut impl Write) -> std::io::Result<()> {
        for r in &self.records {
            serde_json::to_writer(&mut *out, r)?;
            out.write_all(b"\n")?;
        }
        Ok(())
    }

    /// The events in order, with their times.
    pub fn events(&self) -> Vec<(f64, &CoordinatorEvent)> {
        self.records
            .iter()
            .flat_map(|r| r.events.iter().map(move |e| (r.t, e)))
            .collect()
    }

    /// A picture of the run: the map with axes in metres, a scale bar and a legend; each
    /// plan coloured by side (superseded plans faded and dashed), the object's (thick) and
    /// robot's (thin) paths, their start poses, the target with its tolerance, where
    /// contact was lost (red ×), disturbances (purple ◆) and replans (black ○); underneath,
    /// a timeline of the active leaf on a time axis in seconds. World frame, y up.
    pub fn to_svg(&self, world: &CollisionWorld) -> String {
        use crate::leaves::names;
        let f = SvgFrame::new(world);
        let leaves = [
            names::COMPUTE_PLAN,
            names::ESCAPE_PUSH,
            names::MOVE_AWAY,
            names::ALIGN_WITH_SIDE,
            names::MOVE_IN_CONTACT,
            names::PUSH,
        ];
        let timeline = 40.0 + 20.0 * leaves.len() as f64;
        let mut s = f.begin(world, timeline);
        let (plans, sides) = self.svg_plans(&f);
        s += &plans;
        if let Some((position, tolerance)) = self.target {
            s += &f.target(position, tolerance);
        }
        let object = self.records.iter().map(|r| (r.object.x, r.object.y));
        s += &f.polyline(object, r##"stroke="#111" stroke-width="2""##, "object");
        let robot = self.records.iter().map(|r| (r.robot.x, r.robot.y));
        s += &f.polyline(robot, r##"stroke="#888" stroke-width="1""##, "robot");
        if let Some(first) = self.records.first() {
            s += &f.pose(first.object, "#111", "object start");
            s += &f.pose(first.robot, "#888", "robot start");
        }
        s += &self.svg_marks(&f);
        s += &self.svg_legend(&f, sides);
        s += &self.timeline(&f, &leaves);
        s.push_str("</svg>\n");
        s
    }

    /// Every plan's pushes, coloured by side (superseded plans faint and dashed), and the
    /// sides pushed.
    fn svg_plans(&self, f: &SvgFrame) -> (String, Vec<usize>) {
        let mut s = String::new();
        let newest = self.plans.last().map(|p| p.0);
        let mut sides: Vec<usize> = Vec::new();
        for (version, plan) in &self.plans {
            let current = Some(*version) == newest;
            let (opacity, dash) = if current {
                (0.9, "")
            } else {
                (0.35, r#" stroke-dasharray="6,4""#)
            };
            for a in &plan.actions {
                let colour = SIDE_COLOURS[a.side % SIDE_COLOURS.len()];
                sides.push(a.side);
                let points = a
                    .trajectory
                    .samples()
                    .iter()
                    .map(|p| (p.state.x, p.state.y));
                let style =
                    format!(r#"stroke="{colour}" stroke-width="4" opacity="{opacity}"{dash}"#);
                s += &f.polyline(points, &style, &format!("plan v{version}, side {}", a.side));
            }
        }
        (s, sides)
    }

    /// Marks where contact was lost, a replan began and a disturbance came.
    fn svg_marks(&self, f: &SvgFrame) -> String {
        let mut s = String::new();
        let (x, y) = (|v: f64| f.x(v), |v: f64| f.y(v));
        for r in &self.records {
            for e in &r.events {
                let (px, py) = (x(r.object.x), y(r.object.y));
                match e {
                    CoordinatorEvent::ContactLost => {
                        let _ = writeln!(
                            s,
                            r##"<text x="{px:.1}" y="{:.1}" fill="#d00" font-size="16" text-anchor="middle">×</text>"##,
                            py + 5.0
                        );
                    }
                    CoordinatorEvent::Replan { .. } => {
                        let _ = writeln!(
                            s,
                            r##"<circle cx="{px:.1}" cy="{py:.1}" r="7" fill="none" stroke="#000" stroke-width="1.5"/>"##
                        );
                    }
                    _ => {}
                }
            }
        }
        for (_, p) in &self.disturbances {
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" fill="#90c" font-size="16" text-anchor="middle">◆</text>"##,
                x(p.x),
                y(p.y) + 5.0
            );
        }
        s
    }

    /// The legend: only what the picture shows.
    fn svg_legend(&self, f: &SvgFrame, mut sides: Vec<usize>) -> String {
        sides.sort_unstable();
        sides.dedup();
        let side_labels: Vec<(String, &str)> = sides
            .iter()
            .map(|&k| {
                (
                    format!("push on side {k}"),
                    SIDE_COLOURS[k % SIDE_COLOURS.len()],
                )
            })
            .collect();
        let mut legend: Vec<(Mark<'_>, &str)> = vec![(Mark::Fill("#555"), "obstacle")];
        legend.extend(
            side_labels
                .iter()
                .map(|(t, c)| (Mark::Line(c, 4.0, false), t.as_str())),
        );
        if self.plans.len() > 1 {
            legend.push((Mark::Line("#999", 4.0, true), "superseded plan"));
        }
        legend.extend([
            (Mark::Line("#111", 2.0, false), "object path"),
            (Mark::Line("#888", 1.0, false), "robot path"),
            (Mark::Arrow("#111"), "object start"),
            (Mark::Arrow("#888"), "robot start"),
        ]);
        let happened = |f: fn(&CoordinatorEvent) -> bool| self.events().iter().any(|(_, e)| f(e));
        if self.target.is_some() {
            legend.push((Mark::Ring("#2ca02c"), "target and tolerance"));
        }
        if happened(|e| matches!(e, CoordinatorEvent::Replan { .. })) {
            legend.push((Mark::Ring("#000"), "replan"));
        }
        if happened(|e| matches!(e, CoordinatorEvent::ContactLost)) {
            legend.push((Mark::Symbol("×", "#d00"), "contact lost"));
        }
        if !self.disturbances.is_empty() {
            legend.push((Mark::Symbol("◆", "#90c"), "disturbance"));
        }
        f.legend(&legend)
    }

    /// The active leaf over time, one row per leaf, on a time axis in seconds.
    fn timeline(&self, f: &SvgFrame, leaves: &[&str]) -> String {
        let colours = ["#17becf", "#bcbd22", "#ff7f0e", "#2ca02c", "#1f77b4"];
        let mut s = String::new();
        let t_end = self.records.last().map_or(1.0, |r| r.t).max(1e-6);
        let [_, right] = f.map_x_range();
        let left = 150.0;
        let at = |t: f64| left + (right - left) * t / t_end;
        let top = f.below_map() + 6.0;
        for (i, name) in leaves.iter().enumerate() {
            let row = top + i as f64 * 20.0;
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" fill="#333" text-anchor="end">{name}</text>"##,
                left - 6.0,
                row + 12.0
            );
            // One bar per stretch of records with this leaf active.
            let mut from: Option<f64> = None;
            for pair in self.records.windows(2) {
                let active = pair[0].active == *name;
                if active && from.is_none() {
                    from = Some(pair[0].t);
                }
                let ends = active && pair[1].active != *name;
                let last = std::ptr::eq(&pair[1], self.records.last().unwrap_or(&pair[1]));
                if let (Some(t0), true) = (from, ends || (active && last)) {
                    let (x0, x1) = (at(t0), at(pair[1].t));
                    let _ = writeln!(
                        s,
                        r#"<rect x="{x0:.1}" y="{:.1}" width="{:.1}" height="14" fill="{}"/>"#,
                        row + 2.0,
                        (x1 - x0).max(1.0),
                        colours[i % colours.len()]
                    );
                    from = None;
                }
            }
        }
        let axis = top + 20.0 * leaves.len() as f64 + 4.0;
        let _ = writeln!(
            s,
            r##"<line x1="{left:.1}" y1="{axis:.1}" x2="{right:.1}" y2="{axis:.1}" stroke="#333"/>"##
        );
        let step = nice_step(t_end, 10.0);
        let mut t = 0.0;
        while t <= t_end + 1e-9 {
            let px = at(t);
            let _ = writeln!(
                s,
                r##"<line x1="{px:.1}" y1="{axis:.1}" x2="{px:.1}" y2="{:.1}" stroke="#333"/><text x="{px:.1}" y="{:.1}" text-anchor="middle" fill="#333">{t:.0}</text>"##,
                axis + 5.0,
                axis + 18.0
            );
            t += step;
        }
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" fill="#333">t (s)</text>"##,
            right + 8.0,
            axis + 18.0
        );
        s
    }
}
