//! The crate's error types: [`Error`], and the causes it carries, each naming the layer
//! that failed and what would help ([`NoPlan`], [`Placement`], [`MapError`]).

use crate::world::Blocker;
use serde::Serialize;

/// What went wrong planning or checking.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input rejected by push-mechanics (non-finite pose, bad polygon, …).
    #[error(transparent)]
    Mechanics(#[from] push_mechanics::Error),
    /// A turning radius that is not positive and finite.
    #[error("turning radius must be positive and finite, got {0}")]
    BadRadius(f64),
    /// A turning radius tighter than the contact's motion cone allows: the pushed object
    /// would slip.
    #[error("turning radius {radius} m is below the motion cone's R_min of {min_radius} m")]
    RadiusBelowMotionCone {
        /// The radius asked for (m).
        radius: f64,
        /// The smallest the contact allows (m).
        min_radius: f64,
    },
    /// A sampling step or gap that is not positive and finite.
    #[error("{what} must be positive and finite, got {value}")]
    BadStep {
        /// Which quantity.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// This Dubins word cannot connect the two configurations.
    #[error("no {0:?} path between these configurations")]
    NoPath(crate::DubinsWord),
    /// An occupancy-grid file or array that cannot be read.
    #[error("map: {0}")]
    Map(#[from] MapError),
    /// The object's start pose cannot be planned from.
    #[error("start {0}")]
    StartInvalid(Placement),
    /// The target cannot be reached by any plan.
    #[error("target {0}")]
    TargetInvalid(Placement),
    /// A layer of the planner found no plan: which one, and how far it got.
    #[error("no plan: {0}")]
    NoPlan(#[from] NoPlan),
    /// An input that would need more memory or time than the documented limit.
    #[error("{what}: {size} exceeds the limit of {limit}")]
    TooLarge {
        /// What would be too large.
        what: &'static str,
        /// How large it would be.
        size: f64,
        /// The limit.
        limit: usize,
    },
    /// A planner setting out of range.
    #[error("planner config: {field} {problem}")]
    Config {
        /// Which setting.
        field: &'static str,
        /// What is wrong.
        problem: &'static str,
    },
}

impl Error {
    /// The error's variant in snake case (`"no_plan"`, `"start_invalid"`, …): what a log
    /// or a bridge client matches on.
    pub fn kind(&self) -> &'static str {
        match self {
            Error::Mechanics(_) => "mechanics",
            Error::BadRadius(_) => "bad_radius",
            Error::RadiusBelowMotionCone { .. } => "radius_below_motion_cone",
            Error::BadStep { .. } => "bad_step",
            Error::NoPath(_) => "no_path",
            Error::Map(_) => "map",
            Error::StartInvalid(_) => "start_invalid",
            Error::TargetInvalid(_) => "target_invalid",
            Error::NoPlan(_) => "no_plan",
            Error::TooLarge { .. } => "too_large",
            Error::Config { .. } => "config",
        }
    }
}

/// `{"kind": …, "message": …, "detail": {…}}`, the detail where the cause is structured
/// ([`NoPlan`], [`Placement`], [`MapError`], the two radii).
impl Serialize for Error {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        #[derive(Serialize)]
        struct Radii {
            radius: f64,
            min_radius: f64,
        }
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("kind", self.kind())?;
        m.serialize_entry("message", &self.to_string())?;
        match self {
            Error::NoPlan(d) => m.serialize_entry("detail", d)?,
            Error::StartInvalid(d) | Error::TargetInvalid(d) => m.serialize_entry("detail", d)?,
            Error::Map(d) => m.serialize_entry("detail", d)?,
            &Error::RadiusBelowMotionCone { radius, min_radius } => {
                m.serialize_entry("detail", &Radii { radius, min_radius })?
            }
            _ => {}
        }
        m.end()
    }
}

/// Why a start or a target cannot be used. Positions in the world frame (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "problem", rename_all = "snake_case")]
#[non_exhaustive]
pub enum Placement {
    /// A coordinate is NaN or infinite.
    #[error("is not finite")]
    NotFinite,
    /// Outside the map's bounds `[x0, y0, x1, y1]`.
    #[error("({:.3}, {:.3}) is outside the map {bounds:?}", position[0], position[1])]
    OutsideMap {
        /// Where it is.
        position: [f64; 2],
        /// The map's bounds.
        bounds: [f64; 4],
    },
    /// The object there (or the target point) overlaps an obstacle or the map's edge.
    #[error("({:.3}, {:.3}) collides with {blocker}", position[0], position[1])]
    InCollision {
        /// Where it is.
        position: [f64; 2],
        /// What it hits.
        blocker: Blocker,
    },
    /// Closer to the nearest obstacle than `required`: the object cannot fit there at any
    /// heading, or (with `PlannerConfig::tight_end_ramp` off, the paper's rule) the path's
    /// clearance cannot end there.
    #[error(
        "({:.3}, {:.3}) has {clearance:.3} m of clearance, less than the {required:.3} m the path keeps",
        position[0], position[1]
    )]
    TooLittleClearance {
        /// Where it is.
        position: [f64; 2],
        /// Its distance to the nearest obstacle or edge (m).
        clearance: f64,
        /// The clearance needed (m).
        required: f64,
    },
}

/// Which layer of the two-layer planner found no plan, with how far it got.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "layer", rename_all = "snake_case")]
#[non_exhaustive]
pub enum NoPlan {
    /// RRT* (first layer) used its iteration budget without connecting to the target.
    /// A tree of one node means no edge could leave the start: it is closer to an
    /// obstacle than `clearance` allows.
    #[error(
        "RRT* did not reach the target in {iterations} iterations ({nodes} nodes; the closest came {best_distance:.3} m from it)"
    )]
    PathBudget {
        /// Iterations run (`PlannerConfig::iterations`).
        iterations: usize,
        /// Nodes in the tree, the start included.
        nodes: usize,
        /// Distance from the target of the tree's closest node (m).
        best_distance: f64,
    },
    /// The clearance grid (the default first layer) has no path from the start to the
    /// target that keeps the clearance asked: none exists at its resolution.
    #[error(
        "no path keeping the clearance reaches the target on the guide's grid ({cells} cells of {resolution:.3} m; the closest came {best_distance:.3} m from it)"
    )]
    NoGuidePath {
        /// Cells of the grid.
        cells: usize,
        /// Their side (m).
        resolution: f64,
        /// Distance from the target of the closest point reached (m).
        best_distance: f64,
    },
    /// The first layer passed the (hardware-only) `PlannerConfig::deadline`.
    #[error("the guide passed its deadline after {iterations} iterations ({nodes} nodes)")]
    PathDeadline {
        /// Iterations run.
        iterations: usize,
        /// Nodes in the tree.
        nodes: usize,
    },
    /// A* (second layer) found no side of the object the robot can reach at the start.
    #[error("no side of the object at the start can be reached by the robot")]
    NoStartingSide,
    /// A* used `PlannerConfig::max_expansions` before reaching the target.
    #[error(
        "A* used its {expansions} expansions; it got as far as waypoint {reached_waypoint} of {waypoints} at ({:.3}, {:.3})",
        reached[0], reached[1]
    )]
    SearchBudget {
        /// Expansions used.
        expansions: usize,
        /// The furthest waypoint a push reached (0: none left the start).
        reached_waypoint: usize,
        /// Waypoints on the path, the start included.
        waypoints: usize,
        /// That waypoint's position.
        reached: [f64; 2],
    },
    /// A* passed the (hardware-only) `PlannerConfig::deadline`.
    #[error("A* passed its deadline after {expansions} expansions")]
    SearchDeadline {
        /// Expansions used.
        expansions: usize,
    },
    /// A* explored every pushing trajectory and side change: none reaches the target.
    /// A wider path clearance or a smaller turning radius (down to R_min) may help.
    #[error(
        "no sequence of pushes at turning radius {radius:.3} m (motion-cone R_min {min_radius:.3} m) reaches the target; the furthest reached waypoint {reached_waypoint} of {waypoints} at ({:.3}, {:.3})",
        reached[0], reached[1]
    )]
    NoSideSequence {
        /// The turning radius the pushes use (m).
        radius: f64,
        /// The largest R_min of the pushable sides (m).
        min_radius: f64,
        /// The furthest waypoint a push reached.
        reached_waypoint: usize,
        /// Waypoints on the path, the start included.
        waypoints: usize,
        /// That waypoint's position.
        reached: [f64; 2],
    },
    /// No straight push of any reachable side leads to a pose a plan leaves (see
    /// [`crate::Planner::escape_push`]).
    #[error("no escape push: no push of a reachable side, from {clearance:.3} m of clearance, leads to a plan")]
    NoEscapePush {
        /// The object's clearance where it is (m).
        clearance: f64,
    },
    /// Cornered: no push the robot can make, of any side it can reach, straight or turning
    /// at the pushing radius for up to 0.5 m, leaves the object more room (clearance) than
    /// it has; every one pushes it deeper towards the obstacles (see
    /// [`crate::Planner::escape_push`]). A pusher that cannot pull has no way out: a box
    /// 12–26 cm from both walls of a corner leaves the robot only the sides that face out
    /// of it, and a side pushes the box away from the robot.
    #[error("cornered: no push of a side the robot can reach ({modes} contact modes) leaves the object more than its {clearance:.3} m of clearance (the most any leaves: {best:.3} m)")]
    Cornered {
        /// The object's clearance where it is (m).
        clearance: f64,
        /// The contact modes the robot can take up.
        modes: usize,
        /// The most clearance a free push of theirs leaves the object (m; 0 with none).
        best: f64,
    },
    /// The robot alone (repositioning) found no collision-free path to its goal: the
    /// lattice A* of [`crate::robot_path`] ran out of nodes or of its `max_expansions`
    /// (0 expansions: the goal pose itself is not free).
    #[error(
        "no collision-free path for the robot alone after {expansions} lattice expansions (the closest came {closest:.3} m from the goal)"
    )]
    RobotPath {
        /// Expansions used.
        expansions: usize,
        /// How far from the goal the closest pose reached was (m).
        closest: f64,
    },
}

/// An occupancy-grid map that cannot be read.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "problem", rename_all = "snake_case")]
#[non_exhaustive]
pub enum MapError {
    /// A file could not be read.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// What the operating system said.
        reason: String,
    },
    /// The map's YAML metadata is malformed, incomplete or out of range.
    #[error("{path}{}: {reason}", line.map(|l| format!(" line {l}")).unwrap_or_default())]
    Metadata {
        /// The YAML file.
        path: String,
        /// The 1-based line, where one is to blame.
        line: Option<usize>,
        /// What is wrong.
        reason: String,
    },
    /// The image (PGM P2/P5 or PNG) cannot be decoded.
    #[error("{}{reason}", path.as_ref().map(|p| format!("{p}: ")).unwrap_or_default())]
    Image {
        /// The image file, when read from one.
        path: Option<String>,
        /// What is wrong.
        reason: String,
    },
    /// The grid's cells, resolution or origin are unusable.
    #[error("{0}")]
    Grid(String),
}
