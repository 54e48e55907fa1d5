//! The coordinator's settings and the task.

use crate::Error;
use push_mechanics::{ContactTolerance, ObjectShape, PoseTolerance, Validate};
use push_mpc::{ConvergenceMetric, MpcSettings, WaypointTolerance};
use push_planner::{FeasibilityConfig, PlannerConfig, ReferenceTube, Target};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;
use std::time::Duration;

/// Which condition decides ReferenceFeasible? (paper Sec. IV-A).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(rename_all = "snake_case")]
pub enum FeasibilityCondition {
    /// Alg. 1: a collision-free Dubins path to some reference pose.
    #[default]
    Dubins,
    /// The MPC's prediction converges to the reference (`prediction_converges`). Out of
    /// proper contact the prediction says nothing about the push (the model assumes the
    /// robot at its pusher pose), so there Alg. 1 judges until contact is regained: after
    /// a displacement the tree replans at once if no rejoin exists (Fig. 8f–g) instead of
    /// realigning with a reference it cannot reach.
    MpcPrediction,
    /// Both must hold (Alg. 1 alone out of proper contact, as for `MpcPrediction`).
    Both,
}

/// How ComputePlan! runs the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(rename_all = "snake_case")]
pub enum PlanningMode {
    /// On a worker thread; the action polls it (hardware: the tick never waits).
    #[default]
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

/// Settings; each default is the authors' value where they give one (see
/// `docs/ARCHITECTURE.md`), written once, on its field; `docs/SETTINGS.md` lists every
/// setting with its unit, default and range ([`settings_reference`](crate::settings_reference)).
/// Every knob is defined once: the standoff and the pushing radius are the planner's
/// (`planner.reposition.standoff`, `planner.radius`), used by the tree's moves and by
/// Alg. 1 alike. Serde: any field may be left out (its default applies), unknown fields are
/// refused; durations are seconds (`0.2`), a string with a unit (`"200 ms"`) or
/// `{secs, nanos}` ([`push_mechanics::seconds`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(default, deny_unknown_fields)]
pub struct CoordinatorConfig {
    /// Tree period (the paper's 200 ms).
    #[serde(with = "push_mechanics::seconds")]
    #[default(Duration::from_millis(200))]
    #[schemars(with = "f64", range(max = 86400.0), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub tick_period: Duration,
    /// Control (MPC) period (the paper's 10 Hz).
    #[serde(with = "push_mechanics::seconds")]
    #[default(Duration::from_millis(100))]
    #[schemars(with = "f64", range(max = 86400.0), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub control_period: Duration,
    /// ObjectAtTarget?: the object's centre within `distance` of the target, and for a
    /// pose target its heading within `heading`.
    #[default(PoseTolerance { distance: 0.10, heading: 0.2 })]
    pub target_tolerance: PoseTolerance,
    /// ObjectAtTarget? judges the mean of the last `target_window` object measurements
    /// (the steps' poses): one noisy sample under the tolerance is no success.
    #[default(5)]
    #[schemars(range(min = 1, max = 1000))]
    pub target_window: usize,
    /// …against the tolerance less this margin, below `target_tolerance.distance`: by
    /// default five standard deviations of the mean of five motion-capture samples at
    /// σ = 2 mm, so that the true pose is within the tolerance.
    #[default(0.005)]
    #[schemars(range(min = 0.0), extend("unit" = "m"))]
    pub target_margin: f64,
    /// ProperContact? rectangle (the authors' 0.025 m, 0.1 rad).
    pub contact: ContactTolerance,
    /// ProperContact? judges the mean of the last `condition_window` measurements of the
    /// object in the robot's frame, and Alg. 1 the mean of the last `condition_window`
    /// object measurements. With 2 mm / 0.02 rad of noise on each pose, one sample's
    /// relative heading is off by more than the 0.1 rad tolerance about once in 2,500 (a
    /// lost contact every few pushes at 20 Hz); the mean of three, once in 10⁹.
    #[default(3)]
    #[schemars(range(min = 1, max = 1000))]
    pub condition_window: usize,
    /// Hysteresis on ProperContact?: a push starts only within `contact` (the side wholly
    /// on the bumper), but once underway it goes on within this, between `contact` and
    /// `contact_break`, tolerance by tolerance.
    ///
    /// The overhang: 1 cm of the 9 cm side, still a line contact. Off-centre pushes leave
    /// the side 4 mm from the bumper's end (`planner.lateral_contact`), less than two
    /// standard deviations of the mean relative position (1.6 mm): without it, most
    /// contact losses were millimetre overhangs (measured in MuJoCo: the median 2 mm).
    /// The heading: with motion-capture noise ×2.5 (0.05 rad per pose) the mean of three
    /// relative headings has σ ≈ 0.04 rad, and 0.1 rad ended a push every few seconds
    /// (MuJoCo host: 9.8 contact losses per run at 0.1, 3.5 at 0.15, 3.4 at 0.2; nominal
    /// noise: 2.0 at all three).
    #[default(ContactTolerance { along: 0.025, heading: 0.15, overhang: 0.01 })]
    pub contact_hold: ContactTolerance,
    /// When one measurement alone stops a push, at the control rate: the object in the
    /// robot's frame off by more than noise can put it: twice `contact`'s distance along,
    /// `contact`'s heading and five standard deviations of one measurement's relative
    /// heading (0.028 rad at 0.02 rad on each pose), and five standard deviations of one
    /// measurement's relative position in overhang (2.8 mm at 2 mm on each pose). A shove
    /// or a displacement then stops the robot at the next control step, instead of the
    /// MPC chasing the object into it until the next tick's ProperContact? (on the mean of
    /// `condition_window` measurements) ends the push; the push resumes at the next step
    /// if the measurement was noise after all.
    #[default(ContactTolerance { along: 0.05, heading: 0.25, overhang: 0.015 })]
    pub contact_break: ContactTolerance,
    /// A push is done when the object is this close to the action's last pose.
    #[default(PoseTolerance { distance: 0.01, heading: 0.1 })]
    pub push_done: PoseTolerance,
    /// Past the reference's end the MPC holds its final pose; after this much more the
    /// push is done whatever the distance.
    #[serde(with = "push_mechanics::seconds")]
    #[default(Duration::from_secs(10))]
    #[schemars(with = "f64", range(min = 0.0, max = 86400.0), extend("unit" = "s"))]
    pub push_overrun: Duration,
    /// A sliding turn (an action whose side slides along the bumper as the robot turns
    /// tighter than the motion cone) starts only with the object this close to the pose it
    /// starts from: the slide is commanded, not tracked, so from elsewhere it would end
    /// elsewhere. Past it the tree replans.
    #[default(PoseTolerance { distance: 0.03, heading: 0.15 })]
    pub turn_start: PoseTolerance,
    /// AlignWithSide! is done within this of its goal.
    #[default(PoseTolerance { distance: 0.02, heading: 0.06 })]
    pub align_tolerance: PoseTolerance,
    /// When a repositioning move's waypoints count as reached.
    pub waypoints: WaypointTolerance,
    /// Which feasibility condition ReferenceFeasible? uses.
    pub feasibility: FeasibilityCondition,
    /// Alg. 1 settings; by default with the on-reference tube before the Dubins paths (a
    /// documented deviation: pure Alg. 1 failed 3 of 50 corridor runs through false
    /// negatives near the walls).
    #[default(FeasibilityConfig { tube: Some(ReferenceTube::default()), ..FeasibilityConfig::default() })]
    pub dubins: FeasibilityConfig,
    /// The LTV-MPC's settings, every one of them ([`MpcSettings`]); its `sample_time`
    /// must be the planner's, on whose samples it tracks the reference.
    pub mpc: MpcSettings,
    /// Metric of `prediction_converges`.
    pub convergence: ConvergenceMetric,
    /// The MPC condition uses a prediction at most this old.
    #[serde(with = "push_mechanics::seconds")]
    #[default(Duration::from_millis(500))]
    #[schemars(with = "f64", range(max = 86400.0), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub max_prediction_age: Duration,
    /// Pusher–object friction the models assume (the plant's may differ).
    #[default(0.2)]
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub mu_contact: f64,
    /// Poses older than this stop the robot.
    #[serde(with = "push_mechanics::seconds")]
    #[default(Duration::from_millis(500))]
    #[schemars(with = "f64", range(max = 86400.0), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub max_pose_age: Duration,
    /// Poses stamped later than `now` by more than this stop the robot (clock offsets
    /// between the pose source and the coordinator must stay below it).
    #[serde(with = "push_mechanics::seconds")]
    #[default(Duration::from_millis(50))]
    #[schemars(with = "f64", range(min = 0.0, max = 3600.0), extend("unit" = "s"))]
    pub max_pose_lead: Duration,
    /// Predict poses that arrive late to the control instant: the robot through the
    /// commands it was sent since their stamp, the object with it while pushed in proper
    /// contact (held otherwise), so that the tree, the MPC and the contact tests act on
    /// where things are, not where they were. A pose stamped `now` is used as it is.
    #[default(true)]
    pub latency_compensation: bool,
    /// A step whose `now` is more than this after the last one's is a clock jump: the
    /// robot is stopped and the gap counts as one control period of pause. A `now`
    /// behind the newest one seen by at most this holds a stop until the clock passes it;
    /// further behind, it is a reset and the task goes on from the new time. At least the
    /// tick and control periods.
    #[serde(with = "push_mechanics::seconds")]
    #[default(Duration::from_secs(1))]
    #[schemars(with = "f64", range(max = 86400.0), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub max_clock_jump: Duration,
    /// Planner settings, with the standoff and the pushing radius.
    pub planner: PlannerConfig,
    /// How the planner runs.
    pub planning: PlanningMode,
    /// Give up a repositioning move after this long. With `recovery`, the side then counts
    /// as unreachable and is replanned, as a side with no path to it is.
    #[serde(with = "push_mechanics::seconds")]
    #[default(Duration::from_secs(30))]
    #[schemars(with = "f64", range(max = 86400.0), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub move_timeout: Duration,
    /// Recovery: `true`, the shipped tree is `RecoveringTask`
    /// ([`recovery_tree`](crate::recovery_tree)), where a failed plan is retried (3 times,
    /// the tree's `RetryUntilSuccessful`; each attempt from the object's pose of that
    /// moment, with the RRT* guide's sampler reseeded: `planner.seed + failures`), then an
    /// escape push is sought, and the leaves replan an unreachable side; `false`, the
    /// paper's Fig. 6 exactly (`PaperTask`, [`paper_tree`](crate::paper_tree)), where any
    /// failure ends the task.
    #[default(true)]
    pub recovery: bool,
    /// A BehaviorTree.CPP v4 file to run instead of the shipped trees: its
    /// `main_tree_to_execute` (or its only tree), over the coordinator's leaves
    /// ([`tree_registry`](crate::tree_registry)), read as bt-core reads files (regular
    /// files only, bounded, with `<include>`s). Start from a copy of
    /// [`PUSHING_TREES`](crate::PUSHING_TREES). A bad tree is refused when the coordinator
    /// is made, with a typed error naming the line and column. Null: the shipped trees.
    pub tree_file: Option<std::path::PathBuf>,
    /// With `recovery`, how many times in a row a side the robot cannot reach is replanned
    /// before the move fails.
    #[default(3)]
    #[schemars(range(min = 1, max = 100))]
    pub side_replans: u32,
    /// When every attempt has failed with no plan found, EscapePush! seeks a plan that
    /// starts with an escape push (a straight or turning push of a reachable side into
    /// more room, `Planner::escape_push`), at most this many times in a row before an
    /// ordinary plan succeeds. 0: fail the task once the attempts have failed.
    #[default(2)]
    #[schemars(range(max = 100))]
    pub escape_pushes: u32,
    /// ComputePlan! plans from an object at rest: it waits while the object's measured
    /// speed (over the last second) is above this: by default ten times what 2 mm of
    /// motion-capture noise fakes…
    #[default(0.02)]
    #[schemars(extend("exclusiveMinimum" = 0.0, "unit" = "m/s"))]
    pub rest_speed: f64,
    /// …but at most this long (a box that keeps moving is planned from anyway).
    #[serde(with = "push_mechanics::seconds")]
    #[default(Duration::from_secs(2))]
    #[schemars(with = "f64", range(max = 86400.0), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub rest_wait: Duration,
    /// When a task that is not getting nearer its target ends with a verdict: after a
    /// stall without progress along its plans, or at a time limit.
    pub progress: crate::ProgressBound,
}

impl Validate for CoordinatorConfig {
    type Error = Error;
    /// Every setting, the nested ones with their own [`Validate`] impls.
    fn validate(&self) -> Result<(), Error> {
        let bad = |what: &str| Err(Error::Config(what.to_string()));
        let hour = Duration::from_secs(3600);
        for (d, what) in [
            (self.tick_period, "tick_period"),
            (self.control_period, "control_period"),
            (self.max_pose_age, "max_pose_age"),
            (self.max_clock_jump, "max_clock_jump"),
            (self.move_timeout, "move_timeout"),
            (self.max_prediction_age, "max_prediction_age"),
            (self.rest_wait, "rest_wait"),
        ] {
            if d.is_zero() || d > 24 * hour {
                return bad(&format!("{what} must be positive and at most a day"));
            }
        }
        if self.max_pose_lead > hour || self.push_overrun > 24 * hour {
            return bad("max_pose_lead must be at most an hour, push_overrun at most a day");
        }
        if self.max_clock_jump < self.tick_period.max(self.control_period) {
            return bad("max_clock_jump must be at least the tick and control periods");
        }
        nested("convergence", self.convergence.validate())?;
        for (t, what) in [
            (self.target_tolerance, "target_tolerance"),
            (self.push_done, "push_done"),
            (self.turn_start, "turn_start"),
            (self.align_tolerance, "align_tolerance"),
        ] {
            nested(what, t.validate())?;
        }
        for (v, what) in [
            (self.mu_contact, "mu_contact"),
            (self.rest_speed, "rest_speed"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(&format!("{what} must be positive and finite"));
            }
        }
        if !(1..=1000).contains(&self.target_window) {
            return bad("target_window must be in 1..=1000");
        }
        if !(1..=1000).contains(&self.condition_window) {
            return bad("condition_window must be in 1..=1000");
        }
        if !(self.target_margin.is_finite()
            && self.target_margin >= 0.0
            && self.target_margin < self.target_tolerance.distance)
        {
            return bad("target_margin must be ≥ 0 and below target_tolerance's distance");
        }
        if !(1..=100).contains(&self.side_replans) || self.escape_pushes > 100 {
            return bad("side_replans must be in 1..=100 and escape_pushes at most 100");
        }
        self.validate_contact()?;
        if self.mpc.sample_time != self.planner.sample_time {
            return bad("mpc.sample_time must equal planner.sample_time (the reference's samples)");
        }
        nested("mpc", self.mpc.validate())?;
        self.waypoints.validate()?;
        self.progress.validate()?;
        self.planner.validate()?;
        self.dubins.validate()?;
        Ok(())
    }
}

impl CoordinatorConfig {
    /// The contact tests' settings: the hold at least ProperContact?'s, the break at least
    /// the hold, tolerance by tolerance.
    fn validate_contact(&self) -> Result<(), Error> {
        let bad = |what: &str| Err(Error::Config(what.to_string()));
        for (t, what) in [
            (self.contact, "contact"),
            (self.contact_hold, "contact_hold"),
            (self.contact_break, "contact_break"),
        ] {
            nested(what, t.validate())?;
        }
        if !(self.contact_hold.contains(&self.contact)
            && self.contact_break.contains(&self.contact_hold))
        {
            return bad("contact_hold must lie between contact and contact_break, each tolerance");
        }
        Ok(())
    }
}

/// A nested setting's own check, its error named after the setting.
fn nested<E: std::fmt::Display>(what: &str, checked: Result<(), E>) -> Result<(), Error> {
    checked.map_err(|e| Error::Config(format!("{what}: {e}")))
}
