//! The JSON-lines bridge: drive the coordinator from a simulator or robot stack that is not
//! written in Rust.
//!
//! Protocol (one JSON object per line, UTF-8, world frame, SI units):
//!
//! * host → bridge: `{"t": 12.3, "robot": {"x": …, "y": …, "theta": …, "stamp": 12.28}, "object": {…}}`
//!   — the host's time `t` (s, a virtual clock: it may run faster or slower than real
//!   time) and the measured poses. `stamp` (optional, default `t`) is when a pose was
//!   measured, on the host's clock: poses older than the coordinator's `max_pose_age`, or
//!   stamped in the future, stop the robot. A pose may be `null`: no measurement this
//!   cycle, the last one (with its stamp) stands. The tree ticks at 5 Hz and the MPC runs
//!   at 10 Hz of that time.
//! * bridge → host, one line per line received, always of one shape:
//!   `{"t": 12.3, "v": 0.05, "omega": 0.01, "status": "running", "active": "PushAlongTrajectory!", "plan_version": 1, "stopped": false, "events": [...], "error": null}`;
//!   `status` is `"running"`, `"success"` or `"failure"`; `stopped` is a safety stop (its
//!   cause is in `events`).
//! * A line that cannot be acted on — not UTF-8, longer than [`MAX_LINE_BYTES`] (discarded
//!   without being held in memory), not JSON (NUL bytes, nesting deeper than 128), a
//!   missing or **unknown field at any level** (a misspelt `"stamp"` is refused, not
//!   ignored), a number out of range — is answered with the same shape, `v = 0`,
//!   `omega = 0`, `stopped: true`, `t` when it could be read, and `"error"` saying why;
//!   the bridge keeps serving. Time going backwards or jumping is the coordinator's
//!   safety stop, reported in `events`.
//! * End of input: a clean exit.
//!
//! The scenario gives the arena, the object, the robot's geometry and the coordinator's
//! settings; its start poses, plant friction, noise and disturbances are the host's
//! business (the host simulates or is the world).

use crate::Scenario;
use push_coordinator::{
    Coordinator, HardwareError, Localization, Obstacles, PushingTask, Robot, Stamped,
};
use push_mechanics::{ConvexPolygon, Pose2, PusherGeometry, Unicycle};
use serde::{Deserialize, Serialize};
use std::io::{BufRead, Write};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::time::Duration;

/// Longest input line the bridge reads (bytes, newline excluded): 64 KiB.
pub const MAX_LINE_BYTES: usize = 64 * 1024;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Input {
    t: f64,
    robot: Option<PoseInput>,
    object: Option<PoseInput>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
struct PoseInput {
    x: f64,
    y: f64,
    theta: f64,
    #[serde(default)]
    stamp: Option<f64>,
}

#[derive(Serialize)]
struct Output<'a> {
    t: Option<f64>,
    v: f64,
    omega: f64,
    status: &'static str,
    active: &'a str,
    plan_version: u32,
    stopped: bool,
    events: Vec<push_coordinator::CoordinatorEvent>,
    error: Option<String>,
}

#[derive(Default)]
struct Shared {
    robot: Option<Stamped<Pose2>>,
    object: Option<Stamped<Pose2>>,
    command: Unicycle,
}

/// The bridge's state, shared with the coordinator's handles; every update is one
/// assignment, so a poisoned lock is taken over.
fn lock(shared: &Mutex<Shared>) -> MutexGuard<'_, Shared> {
    shared.lock().unwrap_or_else(PoisonError::into_inner)
}

struct BridgeRobot(Arc<Mutex<Shared>>, PusherGeometry);
struct BridgeLocalization(Arc<Mutex<Shared>>);
struct BridgeObstacles(Vec<ConvexPolygon>, [f64; 4]);

impl Robot for BridgeRobot {
    fn send_velocity(&mut self, command: Unicycle) -> Result<(), HardwareError> {
        lock(&self.0).command = command;
        Ok(())
    }
    fn stop(&mut self) -> Result<(), HardwareError> {
        lock(&self.0).command = Unicycle::STOP;
        Ok(())
    }
    fn geometry(&self) -> PusherGeometry {
        self.1.clone()
    }
}

impl Localization for BridgeLocalization {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        (lock(&self.0).robot).ok_or_else(|| HardwareError::NoData("no robot pose yet".into()))
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        (lock(&self.0).object).ok_or_else(|| HardwareError::NoData("no object pose yet".into()))
    }
}

impl Obstacles for BridgeObstacles {
    fn obstacles(&self) -> Vec<ConvexPolygon> {
        self.0.clone()
    }
    fn bounds(&self) -> [f64; 4] {
        self.1
    }
}

/// Seconds on the host's clock as a `Duration`, or why not.
fn host_time(what: &str, seconds: f64) -> Result<Duration, String> {
    Duration::try_from_secs_f64(seconds).map_err(|_| {
        format!("{what} must be finite, not negative and below 1.8e19 s, got {seconds}")
    })
}

/// The bridge's state: answers one line at a time.
pub struct Bridge {
    shared: Arc<Mutex<Shared>>,
    coordinator: Coordinator,
}

impl Bridge {
    /// A bridge for the scenario's arena, object and target (its plant settings are the
    /// host's business).
    pub fn new(scenario: &Scenario) -> Result<Self, String> {
        let shared = Arc::new(Mutex::new(Shared::default()));
        let (obstacles, bounds) = scenario.obstacle_polygons().map_err(|e| e.to_string())?;
        let shape = scenario.shape().map_err(|e| e.to_string())?;
        let pusher = scenario.pusher_geometry();
        let target = scenario.target;
        let mut config = scenario.coordinator_config().map_err(|e| e.to_string())?;
        // A host's time may run faster than ours: plan on a thread only when it cannot.
        config.planning = push_coordinator::PlanningMode::Deterministic;
        let coordinator = Coordinator::new(
            PushingTask { shape, target },
            config,
            Box::new(BridgeRobot(shared.clone(), pusher)),
            Box::new(BridgeLocalization(shared.clone())),
            Box::new(BridgeObstacles(obstacles, bounds)),
        )
        .map_err(|e| e.to_string())?;
        Ok(Bridge {
            shared,
            coordinator,
        })
    }

    /// The coordinator behind the bridge.
    pub fn coordinator(&self) -> &Coordinator {
        &self.coordinator
    }

    fn status(&self) -> &'static str {
        match self.coordinator.finished() {
            Some(bt_core::Status::Success) => "success",
            Some(bt_core::Status::Failure) => "failure",
            _ => "running",
        }
    }

    /// The stop reply to a line that could not be acted on (`t` if it was read).
    pub fn error_reply(&self, t: Option<f64>, message: impl Into<String>) -> String {
        let out = Output {
            t,
            v: 0.0,
            omega: 0.0,
            status: self.status(),
            active: self.coordinator.active(),
            plan_version: self.coordinator.plan_version(),
            stopped: true,
            events: Vec::new(),
            error: Some(message.into()),
        };
        serde_json::to_string(&out).unwrap_or_else(|_| {
            r#"{"t":null,"v":0.0,"omega":0.0,"status":"running","active":"","plan_version":0,"stopped":true,"events":[],"error":"internal"}"#.into()
        })
    }

    /// The answer to one input line (without the newline).
    pub fn handle_line(&mut self, line: &str) -> String {
        let input: Input = match serde_json::from_str(line.trim()) {
            Ok(i) => i,
            Err(e) => {
                let t = serde_json::from_str::<serde_json::Value>(line.trim())
                    .ok()
                    .and_then(|v| v.get("t").and_then(serde_json::Value::as_f64));
                return self.error_reply(t, format!("malformed line: {e}"));
            }
        };
        let t = input.t;
        let now = match host_time("t", t) {
            Ok(now) => now,
            Err(e) => return self.error_reply(None, e),
        };
        let mut poses = [None, None];
        for (slot, (what, pose)) in poses
            .iter_mut()
            .zip([("robot", input.robot), ("object", input.object)])
        {
            let Some(p) = pose else { continue };
            let value = match Pose2::new(p.x, p.y, p.theta) {
                Ok(v) => v,
                Err(e) => return self.error_reply(Some(t), format!("{what}: {e}")),
            };
            let stamp = match host_time(&format!("{what}.stamp"), p.stamp.unwrap_or(t)) {
                Ok(s) => s,
                Err(e) => return self.error_reply(Some(t), e),
            };
            *slot = Some(Stamped { stamp, value });
        }
        {
            let mut shared = lock(&self.shared);
            // `null`: no measurement this cycle; the last one stands (and ages).
            if let Some(r) = poses[0] {
                shared.robot = Some(r);
            }
            if let Some(o) = poses[1] {
                shared.object = Some(o);
            }
        }
        let report = match self.coordinator.step(now) {
            Ok(r) => r,
            Err(e) => return self.error_reply(Some(t), format!("coordinator: {e}")),
        };
        let status = self.status();
        let u = if status == "running" && !report.stopped {
            lock(&self.shared).command
        } else {
            Unicycle::STOP
        };
        let out = Output {
            t: Some(t),
            v: u.v,
            omega: u.omega,
            status,
            active: report.active,
            plan_version: self.coordinator.plan_version(),
            stopped: report.stopped,
            events: report.events,
            error: None,
        };
        serde_json::to_string(&out).unwrap_or_else(|e| self.error_reply(Some(t), e.to_string()))
    }

    /// Serves lines from `input` until its end, one answer line per input line on
    /// `output`; a line over [`MAX_LINE_BYTES`] is answered with an error and skipped
    /// without being held whole, a line that is not UTF-8 likewise. Returns when the input
    /// ends or the output fails (the host went away).
    pub fn serve(
        &mut self,
        mut input: impl BufRead,
        mut output: impl Write,
    ) -> std::io::Result<()> {
        let mut line = Vec::new();
        loop {
            line.clear();
            let mut too_long = false;
            let mut ended = false;
            loop {
                let chunk = match input.fill_buf() {
                    Ok(c) => c,
                    Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                    Err(e) => return Err(e),
                };
                if chunk.is_empty() {
                    ended = true;
                    break;
                }
                let (part, newline) = match chunk.iter().position(|&b| b == b'\n') {
                    Some(i) => (&chunk[..i], true),
                    None => (chunk, false),
                };
                if !too_long {
                    if line.len() + part.len() > MAX_LINE_BYTES {
                        too_long = true;
                        line.clear();
                    } else {
                        line.extend_from_slice(part);
                    }
                }
                let used = part.len() + usize::from(newline);
                input.consume(used);
                if newline {
                    break;
                }
            }
            if ended && line.is_empty() && !too_long {
                return Ok(());
            }
            let answer = if too_long {
                self.error_reply(None, format!("line longer than {MAX_LINE_BYTES} bytes"))
            } else {
                match std::str::from_utf8(&line) {
                    Ok(text) if text.trim().is_empty() => {
                        if ended {
                            return Ok(());
                        }
                        continue;
                    }
                    Ok(text) => self.handle_line(text),
                    Err(e) => self.error_reply(None, format!("line is not UTF-8: {e}")),
                }
            };
            writeln!(output, "{answer}")?;
            output.flush()?;
            if ended {
                return Ok(());
            }
        }
    }
}
