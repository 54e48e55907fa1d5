//! What a plan is: the target, the pushing actions, the manipulation plan.

use push_mechanics::{Pose2, PoseTolerance, ReferenceTrajectory, Vector2};

/// Where the object must go (world frame).
///
/// In a settings file (serde): `{"x": m, "y": m}` for a position, `{"x", "y", "theta":
/// rad}` for a pose (finite; the heading is normalised to (−π, π]).
///
/// ```
/// use push_planner::Target;
/// let t: Target = serde_json::from_str(r#"{"x": 1.9, "y": 1.0}"#).unwrap();
/// assert!(matches!(t, Target::Position(p) if p.x == 1.9));
/// let p: Target = serde_json::from_str(r#"{"x": 1.9, "y": 1.0, "theta": 4.0}"#).unwrap();
/// assert!(matches!(p, Target::Pose(q) if q.theta < 0.0));
/// assert!(serde_json::from_str::<Target>(r#"{"x": 1e999, "y": 0}"#).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "TargetFile", into = "TargetFile")]
pub enum Target {
    /// A position, any orientation (the authors' check).
    Position(Vector2<f64>),
    /// A full pose.
    Pose(Pose2),
}

/// A target as a settings file writes it.
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetFile {
    x: f64,
    y: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    theta: Option<f64>,
}

impl TryFrom<TargetFile> for Target {
    type Error = push_mechanics::Error;
    fn try_from(f: TargetFile) -> Result<Self, Self::Error> {
        match f.theta {
            Some(theta) => Ok(Target::Pose(Pose2::new(f.x, f.y, theta)?)),
            None => {
                Pose2::new(f.x, f.y, 0.0)?;
                Ok(Target::Position(Vector2::new(f.x, f.y)))
            }
        }
    }
}

impl From<Target> for TargetFile {
    fn from(t: Target) -> Self {
        let p = t.position();
        TargetFile {
            x: p.x,
            y: p.y,
            theta: match t {
                Target::Position(_) => None,
                Target::Pose(q) => Some(q.theta),
            },
        }
    }
}

impl Target {
    /// The target position.
    pub fn position(&self) -> Vector2<f64> {
        match self {
            Target::Position(p) => *p,
            Target::Pose(p) => p.position(),
        }
    }

    /// The paper's ObjectAtTarget?: the object's centre within `within.distance` (m) of
    /// the target and, for a pose target, its heading within `within.heading` (rad).
    ///
    /// ```
    /// use push_planner::Target;
    /// use push_mechanics::{Pose2, PoseTolerance, Vector2};
    /// let within = PoseTolerance::new(0.1, 0.2).unwrap();
    /// let object = Pose2::new(1.05, 0.0, 1.0).unwrap();
    /// assert!(Target::Position(Vector2::new(1.0, 0.0)).reached(object, within));
    /// assert!(!Target::Pose(Pose2::new(1.0, 0.0, 0.0).unwrap()).reached(object, within));
    /// ```
    pub fn reached(&self, object: Pose2, within: PoseTolerance) -> bool {
        let close = (object.position() - self.position()).norm() <= within.distance;
        match self {
            Target::Position(_) => close,
            Target::Pose(p) => close && within.holds(object, *p),
        }
    }
}

/// How an action moves the object: what its executor does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PushMotion {
    /// The side sticks to the bumper: a controller tracks the reference (the paper's push).
    Sticking,
    /// A [`SlidingTurn`](push_mechanics::SlidingTurn): the robot's axle turns `angle` (rad,
    /// positive) at `radius` (m) in `direction`, the side sliding along the bumper from the
    /// action's placement to that of contact mode `ends_in`, in which the next action starts.
    /// The sticking model does not hold: the reference is the sliding model's, for pictures
    /// and progress, and the turn is carried out as commanded.
    SlidingTurn {
        /// Which way the robot turns.
        direction: push_mechanics::TurnDirection,
        /// The axle's turning radius (m).
        radius: f64,
        /// How far it turns (rad, positive).
        angle: f64,
        /// The contact mode the side ends in (an index of
        /// [`contact_modes`](crate::Planner::contact_modes)).
        ends_in: usize,
    },
}

/// One pushing action: push with contact `contact` (side `side`, placed `lateral` along the
/// bumper) along `trajectory` (timed pushing states), moving as `motion` says.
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
    /// How the action moves the object.
    pub motion: PushMotion,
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
