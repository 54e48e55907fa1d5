//! The coordinator's settings and the task.

use crate::Error;
use push_mechanics::{ContactTolerance, ObjectShape, Pose2};
use push_mpc::ConvergenceMetric;
use push_planner::{FeasibilityConfig, PlannerConfig, Target};
use std::time::Duration;

/// Which condition decides ReferenceFeasible? (paper Sec. IV-A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FeasibilityCondition {
    /// Alg. 1: a collision-free Dubins path to some reference pose.
    Dubins,
    /// The MPC's prediction converges to the reference (`prediction_converges`).
    MpcPrediction,
    /// Both must hold.
    Both,
}

/// How ComputePlan! runs the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanningMode {
    /// On a worker thread; the action polls it (hardware: the tick never waits).
    Background,
    /// Computed when the action starts and delivered on the next tick (simulation: a run
    /// is deterministic whatever the host's speed).
    Deterministic,
}

/// What to do: push `shape` to `target` (world frame).
#[derive(Debug, Clone)]
pub struct PushingTask {
    /// The object.
    pub shape: ObjectShape,
    /// Where it must go.
    pub target: Target,
}

/// Settings; defaults are the authors' (ARCHITECTURE.md).
#[derive(Debug, Clone)]
pub struct CoordinatorConfig {
    /// Tree period: 200 ms.
    pub tick_period: Duration,
    /// Control (MPC) period: 100 ms.
    pub control_period: Duration,
    /// ObjectAtTarget? distance (m): 0.10.
    pub target_tolerance: f64,
    /// ObjectAtTarget? heading tolerance for a pose target (rad).
    pub target_heading_tolerance: f64,
    /// ProperContact? rectangle: 0.025 m, 0.1 rad.
    pub contact: ContactTolerance,
    /// FarFromObject? and the standoff of MoveAway!/AlignWithSide! (m): 0.25.
    pub standoff: f64,
    /// Push done when the object is this close to the action's last pose (m, rad).
    pub push_done: (f64, f64),
    /// Which feasibility condition ReferenceFeasible? uses.
    pub feasibility: FeasibilityCondition,
    /// Alg. 1 settings.
    pub dubins: FeasibilityConfig,
    /// MPC-prediction settings: horizon N and the distance metric.
    pub mpc_horizon: usize,
    /// Metric of `prediction_converges`.
    pub convergence: ConvergenceMetric,
    /// Pusher–object friction the models assume (the plant's may differ).
    pub mu_contact: f64,
    /// Poses older than this stop the robot: 0.5 s.
    pub max_pose_age: Duration,
    /// Poses stamped later than `now` by more than this stop the robot: 50 ms (clock
    /// offsets between the pose source and the coordinator must stay below it).
    pub max_pose_lead: Duration,
    /// A step whose `now` is more than this after the last one's is a clock jump: the
    /// robot is stopped and the gap counts as one control period of pause: 1 s.
    pub max_clock_jump: Duration,
    /// Planner settings.
    pub planner: PlannerConfig,
    /// How the planner runs.
    pub planning: PlanningMode,
    /// Give up a repositioning move after this long.
    pub move_timeout: Duration,
}

impl Default for CoordinatorConfig {
    fn default() -> Self {
        CoordinatorConfig {
            tick_period: Duration::from_millis(200),
            control_period: Duration::from_millis(100),
            target_tolerance: 0.10,
            target_heading_tolerance: 0.2,
            contact: ContactTolerance::default(),
            standoff: 0.25,
            push_done: (0.01, 0.1),
            feasibility: FeasibilityCondition::Dubins,
            dubins: FeasibilityConfig::default(),
            mpc_horizon: 25,
            convergence: ConvergenceMetric::default(),
            mu_contact: 0.2,
            max_pose_age: Duration::from_millis(500),
            max_pose_lead: Duration::from_millis(50),
            max_clock_jump: Duration::from_secs(1),
            planner: PlannerConfig::default(),
            planning: PlanningMode::Background,
            move_timeout: Duration::from_secs(30),
        }
    }
}

impl CoordinatorConfig {
    pub(crate) fn validate(&self) -> Result<(), Error> {
        let bad = |what: &str| Err(Error::Config(what.to_string()));
        let hour = Duration::from_secs(3600);
        for (d, what) in [
            (self.tick_period, "tick_period"),
            (self.control_period, "control_period"),
            (self.max_pose_age, "max_pose_age"),
            (self.max_clock_jump, "max_clock_jump"),
            (self.move_timeout, "move_timeout"),
        ] {
            if d.is_zero() || d > 24 * hour {
                return bad(&format!("{what} must be positive and at most a day"));
            }
        }
        if self.max_pose_lead > hour {
            return bad("max_pose_lead must be at most an hour");
        }
        if self.max_clock_jump < self.tick_period.max(self.control_period) {
            return bad("max_clock_jump must be at least the tick and control periods");
        }
        let c = self.convergence;
        let usable = |v: f64| v.is_finite() && v >= 0.0;
        if !usable(c.tolerance) || !usable(c.heading_weight) {
            return bad("convergence tolerance and heading weight must be ≥ 0 and finite");
        }
        self.planner.validate()?;
        for (v, what) in [
            (self.target_tolerance, "target_tolerance"),
            (self.standoff, "standoff"),
            (self.push_done.0, "push_done distance"),
            (self.push_done.1, "push_done heading"),
            (self.mu_contact, "mu_contact"),
            (self.target_heading_tolerance, "target_heading_tolerance"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(&format!("{what} must be positive and finite"));
            }
        }
        if self.mpc_horizon == 0 {
            return bad("mpc_horizon must be at least 1");
        }
        self.contact.validated()?;
        Ok(())
    }
}

/// The target's pose for distance checks (heading only meaningful for `Target::Pose`).
pub(crate) fn target_pose(t: &Target) -> Pose2 {
    match t {
        Target::Pose(p) => *p,
        Target::Position(p) => Pose2 {
            x: p.x,
            y: p.y,
            theta: 0.0,
        },
    }
}
