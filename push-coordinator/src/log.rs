//! The record of a run: per tick, as JSON lines, and as an SVG picture.

use crate::CoordinatorEvent;
use push_mechanics::Pose2;
use push_planner::{CollisionWorld, ManipulationPlan, SvgFrame, SIDE_COLOURS};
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

    /// A picture of the run: arena, obstacles, each plan coloured by side (superseded plans
    /// faded and dashed), the object's (thick) and robot's (thin) paths, where contact was
    /// lost (red ×), disturbances (purple ◆) and replans (black ○), and a timeline of the
    /// active leaf underneath. World frame, 1 m = 200 px.
    pub fn to_svg(&self, world: &CollisionWorld) -> String {
        let f = SvgFrame::new(world);
        let (w, h) = (f.width, f.height);
        let timeline = 120.0;
        let (x, y) = (|v: f64| f.x(v), |v: f64| f.y(v));
        let mut s = f.begin(world, timeline);
        let newest = self.plans.last().map(|p| p.0);
        for (version, plan) in &self.plans {
            let current = Some(*version) == newest;
            let (opacity, dash) = if current {
                (0.9, "")
            } else {
                (0.35, r#" stroke-dasharray="6,4""#)
            };
            for a in &plan.actions {
                let colour = SIDE_COLOURS[a.side % SIDE_COLOURS.len()];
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
        let object = self.records.iter().map(|r| (r.object.x, r.object.y));
        s += &f.polyline(object, r##"stroke="#111" stroke-width="2""##, "object");
        let robot = self.records.iter().map(|r| (r.robot.x, r.robot.y));
        s += &f.polyline(robot, r##"stroke="#888" stroke-width="1""##, "robot");
        for r in &self.records {
            for e in &r.events {
                let (px, py) = (x(r.object.x), y(r.object.y));
                match e {
                    CoordinatorEvent::ContactLost => {
                        let _ = writeln!(
                            s,
                            r##"<text x="{px:.1}" y="{py:.1}" fill="#d00" font-size="16" text-anchor="middle">×</text>"##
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
                y(p.y)
            );
        }
        // Timeline of the active leaf.
        let leaves = [
            "ComputePlan!",
            "MoveAway!",
            "AlignWithSide!",
            "MoveInContact!",
            "PushAlongTrajectory!",
        ];
        let colours = ["#17becf", "#bcbd22", "#ff7f0e", "#2ca02c", "#1f77b4"];
        let t_end = self.records.last().map_or(1.0, |r| r.t).max(1e-6);
        let top = h + 10.0;
        for (i, name) in leaves.iter().enumerate() {
            let row = top + i as f64 * 20.0;
            let _ = writeln!(
                s,
                r##"<text x="4" y="{:.1}" fill="#333">{name}</text>"##,
                row + 12.0
            );
            for pair in self.records.windows(2) {
                if pair[0].active == *name {
                    let x0 = 130.0 + (w - 140.0) * pair[0].t / t_end;
                    let x1 = 130.0 + (w - 140.0) * pair[1].t / t_end;
                    let _ = writeln!(
                        s,
                        r#"<rect x="{x0:.1}" y="{:.1}" width="{:.1}" height="14" fill="{}"/>"#,
                        row + 2.0,
                        (x1 - x0).max(0.5),
                        colours[i]
                    );
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }
}
