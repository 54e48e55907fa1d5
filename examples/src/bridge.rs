//! The JSON-lines bridge: drive the coordinator from a simulator or robot stack that is not
//! written in Rust.
//!
//! Protocol (one JSON object per line, world frame, SI units):
//!
//! * host → bridge: `{"t": 12.3, "robot": {"x": …, "y": …, "theta": …}, "object": {…}}` —
//!   the host's time (s, a virtual clock: it may run faster or slower than real time) and
//!   the measured poses. The tree ticks at 5 Hz and the MPC runs at 10 Hz of that time.
//! * bridge → host, one line per line received:
//!   `{"t": 12.3, "v": 0.05, "omega": 0.01, "status": "running", "active": "PushAlongTrajectory!", "plan_version": 1, "events": [...]}`;
//!   `status` is `"running"`, `"success"` or `"failure"`.
//! * A malformed line, a non-finite number, or time going backwards is answered with
//!   `{"error": "…", "v": 0.0, "omega": 0.0}` (stop) and the bridge keeps serving.
//! * End of input: a clean exit.

use crate::Scenario;
use push_coordinator::{
    Coordinator, HardwareError, Localization, Obstacles, PushingTask, Robot, Stamped,
};
use push_mechanics::{ConvexPolygon, ObjectShape, Pose2, PusherGeometry, Unicycle, Vector2};
use push_planner::Target;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::rc::Rc;
use std::time::Duration;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Input {
    t: f64,
    robot: Pose2,
    object: Pose2,
}

#[derive(Serialize)]
struct Output<'a> {
    t: f64,
    v: f64,
    omega: f64,
    status: &'static str,
    active: &'a str,
    plan_version: u32,
    events: Vec<push_coordinator::CoordinatorEvent>,
}

#[derive(Serialize)]
struct ErrorOutput {
    error: String,
    v: f64,
    omega: f64,
}

#[derive(Default)]
struct Shared {
    poses: Option<(f64, Pose2, Pose2)>,
    command: Unicycle,
}

struct BridgeRobot(Rc<RefCell<Shared>>, PusherGeometry);
struct BridgeLocalization(Rc<RefCell<Shared>>);
struct BridgeObstacles(Vec<ConvexPolygon>, [f64; 4]);

impl Robot for BridgeRobot {
    fn send_velocity(&mut self, command: Unicycle) -> Result<(), HardwareError> {
        self.0.borrow_mut().command = command;
        Ok(())
    }
    fn stop(&mut self) -> Result<(), HardwareError> {
        self.0.borrow_mut().command = Unicycle::STOP;
        Ok(())
    }
    fn geometry(&self) -> &PusherGeometry {
        &self.1
    }
}

impl BridgeLocalization {
    fn get(&self, robot: bool) -> Result<Stamped<Pose2>, HardwareError> {
        let (t, r, o) = self
            .0
            .borrow()
            .poses
            .ok_or_else(|| HardwareError::NoData("no poses yet".into()))?;
        Ok(Stamped {
            stamp: Duration::from_secs_f64(t),
            value: if robot { r } else { o },
        })
    }
}

impl Localization for BridgeLocalization {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        self.get(true)
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        self.get(false)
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

/// The bridge's state: answers one line at a time.
pub struct Bridge {
    shared: Rc<RefCell<Shared>>,
    coordinator: Coordinator,
    last_t: Option<f64>,
}

impl Bridge {
    /// A bridge for the scenario's arena, object and target (its plant settings are the
    /// host's business).
    pub fn new(scenario: &Scenario) -> Result<Self, String> {
        let shared = Rc::new(RefCell::new(Shared::default()));
        let (obstacles, bounds) = scenario.obstacle_polygons()?;
        let shape = ObjectShape::square(scenario.object_side).map_err(|e| e.to_string())?;
        let target = match scenario.target.theta {
            Some(theta) => Target::Pose(
                Pose2::new(scenario.target.x, scenario.target.y, theta)
                    .map_err(|e| e.to_string())?,
            ),
            None => Target::Position(Vector2::new(scenario.target.x, scenario.target.y)),
        };
        let mut config = scenario.coordinator_config()?;
        // A host's time may run faster than ours: plan on a thread only when it cannot.
        config.planning = push_coordinator::PlanningMode::Deterministic;
        let coordinator = Coordinator::new(
            PushingTask { shape, target },
            config,
            Box::new(BridgeRobot(
                shared.clone(),
                PusherGeometry::turtlebot3_burger(),
            )),
            Box::new(BridgeLocalization(shared.clone())),
            Box::new(BridgeObstacles(obstacles, bounds)),
        )
        .map_err(|e| e.to_string())?;
        Ok(Bridge {
            shared,
            coordinator,
            last_t: None,
        })
    }

    fn error(message: impl Into<String>) -> String {
        serde_json::to_string(&ErrorOutput {
            error: message.into(),
            v: 0.0,
            omega: 0.0,
        })
        .unwrap_or_else(|_| r#"{"error":"internal","v":0.0,"omega":0.0}"#.into())
    }

    /// The answer to one input line (without the newline).
    pub fn handle_line(&mut self, line: &str) -> String {
        let input: Input = match serde_json::from_str(line.trim()) {
            Ok(i) => i,
            Err(e) => return Self::error(format!("malformed line: {e}")),
        };
        if !(input.t.is_finite() && input.t >= 0.0) {
            return Self::error("t must be finite and not negative");
        }
        if !input.robot.is_finite() || !input.object.is_finite() {
            return Self::error("poses must be finite");
        }
        if self.last_t.is_some_and(|last| input.t < last) {
            return Self::error(format!(
                "time went backwards: {} after {}",
                input.t,
                self.last_t.unwrap_or(0.0)
            ));
        }
        self.last_t = Some(input.t);
        self.shared.borrow_mut().poses = Some((input.t, input.robot, input.object));
        let report = match self.coordinator.step(Duration::from_secs_f64(input.t)) {
            Ok(r) => r,
            Err(e) => return Self::error(format!("coordinator: {e}")),
        };
        let status = match self.coordinator.finished() {
            Some(bt_core::Status::Success) => "success",
            Some(bt_core::Status::Failure) => "failure",
            _ => "running",
        };
        let u = if status == "running" {
            self.shared.borrow().command
        } else {
            Unicycle::STOP
        };
        let out = Output {
            t: input.t,
            v: u.v,
            omega: u.omega,
            status,
            active: report.active,
            plan_version: self.coordinator.plan_version(),
            events: report.events,
        };
        serde_json::to_string(&out).unwrap_or_else(|e| Self::error(e.to_string()))
    }
}
