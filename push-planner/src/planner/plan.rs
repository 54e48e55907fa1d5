//! What a plan is: the target, the pushing actions, the manipulation plan.

use push_mechanics::{normalize_angle, Pose2, ReferenceTrajectory, Vector2};

/// Where the object must go (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// A position, any orientation (the authors' check).
    Position(Vector2<f64>),
    /// A full pose.
    Pose(Pose2),
}

impl Target {
    /// The target position.
    pub fn position(&self) -> Vector2<f64> {
        match self {
            Target::Position(p) => *p,
            Target::Pose(p) => p.position(),
        }
    }

    /// The paper's ObjectAtTarget?: the object's centre within `distance` (m) of the
    /// target and, for a pose target, its heading within `heading` (rad).
    pub fn reached(&self, object: Pose2, distance: f64, heading: f64) -> bool {
        let close = (object.position() - self.position()).norm() <= distance;
        match self {
            Target::Position(_) => close,
            Target::Pose(p) => close && normalize_angle(object.theta - p.theta).abs() <= heading,
        }
    }
}

/// One pushing action: push with contact `contact` (side `side`, placed `lateral` along the
/// bumper) along `trajectory` (timed pushing states).
#[derive(Debug, Clone, PartialEq)]
pub struct PushAction {
    /// The action's contact: its index in the planner's
    /// [`contact_modes`](crate::Planner::contact_modes), an id (no lookup by float).
    pub contact: usize,
    /// The side pushed.
    pub side: usize,
    /// Where the side's midpoint sits on the bumper (m, robot +y from its centre; 0 centred,
    /// see [`PlannerConfig::lateral_contact`](crate::PlannerConfig::lateral_contact)).
    pub lateral: f64,
    /// The timed reference, a pose every `sample_time` at the pushing speed.
    pub trajectory: ReferenceTrajectory,
}

/// A manipulation plan: pushing actions in order, and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct ManipulationPlan {
    /// The actions.
    pub actions: Vec<PushAction>,
    /// The guide's path of the object's centre (world frame), start to target, as the
    /// A* layer's waypoints.
    pub object_path: Vec<Vector2<f64>>,
    /// The RRT* tree's edges, for pictures (empty with the clearance grid).
    pub tree: Vec<(Vector2<f64>, Vector2<f64>)>,
    /// Total pushing length (m).
    pub length: f64,
    /// Side changes (repositionings) between actions.
    pub side_changes: usize,
    /// The guide's effort: RRT* iterations, or cells the clearance grid expanded.
    pub iterations: usize,
}
