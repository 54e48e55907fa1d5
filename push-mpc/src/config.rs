//! The MPC's settings, as a validated builder.

use crate::Error;
use push_mechanics::Validate;
use push_mechanics::{MotionCone, ObjectShape, PusherGeometry, SideContact, StickingModel};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;

/// A circle of a footprint, in the robot frame (m): obstacle constraints keep its centre at
/// least `radius` (plus the margin) from every obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootprintCircle {
    /// Centre x in the robot frame (m).
    pub x: f64,
    /// Centre y in the robot frame (m).
    pub y: f64,
    /// Radius (m).
    pub radius: f64,
}

/// Everything [`LtvMpc`](crate::LtvMpc) needs, validated by [`MpcConfigBuilder::build`].
#[derive(Debug, Clone, PartialEq)]
pub struct MpcConfig {
    pub(crate) horizon: usize,
    pub(crate) control_horizon: usize,
    pub(crate) sample_time: f64,
    pub(crate) q: [f64; 3],
    pub(crate) r: [f64; 2],
    pub(crate) terminal: [f64; 3],
    pub(crate) v_max: f64,
    pub(crate) omega_max: f64,
    pub(crate) rate: Option<[f64; 2]>,
    pub(crate) cone: Option<MotionCone>,
    pub(crate) model: StickingModel,
    pub(crate) circles: Vec<FootprintCircle>,
    pub(crate) obstacle_margin: f64,
    pub(crate) activation_distance: f64,
    pub(crate) slack_weight: f64,
    pub(crate) max_iter: u32,
    pub(crate) deadline: Option<f64>,
    pub(crate) max_misses: u32,
}

impl MpcConfig {
    /// A builder with the paper's defaults (see [`MpcConfigBuilder`]).
    pub fn builder() -> MpcConfigBuilder {
        MpcConfigBuilder::default()
    }
    /// Horizon N (steps).
    pub fn horizon(&self) -> usize {
        self.horizon
    }
    /// Control horizon Nc ≤ N (steps): inputs after the first Nc are held at the Nc-th.
    pub fn control_horizon(&self) -> usize {
        self.control_horizon
    }
    /// Sample time T (s).
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }
    /// The sticking model the MPC predicts with.
    pub fn model(&self) -> &StickingModel {
        &self.model
    }
    /// The motion cone, if enforced.
    pub fn cone(&self) -> Option<&MotionCone> {
        self.cone.as_ref()
    }
    /// Largest forward speed (m/s).
    pub fn v_max(&self) -> f64 {
        self.v_max
    }
    /// Largest turn rate (rad/s).
    pub fn omega_max(&self) -> f64 {
        self.omega_max
    }
    /// Footprint circles (robot frame) kept clear of obstacles; the first is the object's.
    pub fn circles(&self) -> &[FootprintCircle] {
        &self.circles
    }
}

/// Builds an [`MpcConfig`]. It starts from the paper's task (9 cm box pushed on side 2 by a
/// Turtlebot3 Burger, μ_c = 0.2) and [`MpcSettings`]' defaults (`docs/SETTINGS.md` lists
/// them, under `mpc.`); the footprints are the object's circumcircle and one circle round
/// the robot. There is **no wall-clock deadline** unless one is set: a solve is a function
/// of its inputs alone, the same on a loaded machine as on an idle one.
///
/// ```
/// use push_mpc::MpcConfig;
/// let config = MpcConfig::builder().horizon(50).build().unwrap();
/// assert_eq!(config.horizon(), 50);
/// assert!(MpcConfig::builder().horizon(0).build().is_err());
/// assert!(MpcConfig::builder().weights([1.0, -1.0, 1.0], [1.0, 1.0]).build().is_err());
/// ```
#[derive(Debug, Clone)]
pub struct MpcConfigBuilder {
    config: MpcSettings,
    pushing: Option<SideContact>,
    motion_cone: bool,
}

/// The MPC's numbers, as a file holds them (serde: missing fields take their defaults,
/// unknown ones are refused); the model, cone and footprints come from the contact model
/// given to [`MpcConfigBuilder::pushing`]. The builder's methods set them one by one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(default, deny_unknown_fields)]
pub struct MpcSettings {
    /// Horizon N, in steps of `sample_time` (the paper's Table I: 25, 50, 75).
    #[default(25)]
    #[schemars(range(min = 1, max = 1000))]
    pub horizon: usize,
    /// Control horizon Nc, 1 ≤ Nc ≤ N: the inputs of steps Nc … N − 1 are held at the
    /// input of step Nc − 1 (move blocking: the prediction runs N steps, the optimiser
    /// chooses Nc inputs); null: all N inputs free.
    #[schemars(range(min = 1, max = 1000))]
    pub control_horizon: Option<usize>,
    /// Sample time T.
    #[default(0.1)]
    #[schemars(range(max = 10.0), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub sample_time: f64,
    /// Stage weights on the (x, y, θ) errors.
    #[default([200.0, 200.0, 2.0])]
    #[schemars(inner(range(min = 0.0, max = 1e12)))]
    pub q: [f64; 3],
    /// Weights on the (v, ω) deviations from the reference.
    #[default([1.0, 0.05])]
    #[schemars(inner(range(max = 1e12)), extend("exclusiveMinimum" = 0.0))]
    pub r: [f64; 2],
    /// Terminal weights on the last predicted state's error.
    #[default([1000.0, 1000.0, 10.0])]
    #[schemars(inner(range(min = 0.0, max = 1e12)))]
    pub terminal: [f64; 3],
    /// Largest forward speed; null: the pushing robot's (the Burger's 0.22); never more
    /// than the robot's.
    #[schemars(range(max = 1e3), extend("exclusiveMinimum" = 0.0, "unit" = "m/s"))]
    pub v_max: Option<f64>,
    /// Largest turn rate; null: the pushing robot's (the Burger's 2.84); never more than
    /// the robot's.
    #[schemars(range(max = 1e3), extend("exclusiveMinimum" = 0.0, "unit" = "rad/s"))]
    pub omega_max: Option<f64>,
    /// Bounds on the change of (v, ω) between consecutive steps (m/s, rad/s per step);
    /// null: none.
    #[schemars(inner(range(max = 1e12)), extend("exclusiveMinimum" = 0.0))]
    pub rate: Option<[f64; 2]>,
    /// Obstacle clearance margin.
    #[default(0.01)]
    #[schemars(range(min = 0.0, max = 1e12), extend("unit" = "m"))]
    pub obstacle_margin: f64,
    /// Obstacles nearer than this constrain a step.
    #[default(0.3)]
    #[schemars(range(max = 1e12), extend("exclusiveMinimum" = 0.0, "unit" = "m"))]
    pub activation_distance: f64,
    /// Exact-penalty weight of the obstacle slacks.
    #[default(1e4)]
    #[schemars(range(max = 1e12), extend("exclusiveMinimum" = 0.0))]
    pub slack_weight: f64,
    /// Interior-point iterations per solve: the only solver limit in simulation.
    #[default(50)]
    #[schemars(range(min = 1, max = 10000))]
    pub max_iter: u32,
    /// Wall-clock deadline per solve, **for hardware only**; null: none. With a deadline,
    /// a solve's result depends on the machine's load.
    #[schemars(range(max = 3600.0), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub deadline: Option<f64>,
    /// Consecutive missed solves (iteration limit, deadline, numerical failure) bridged by
    /// the shifted previous solution before `solve` fails; 0 turns the bridging off.
    #[default(3)]
    #[schemars(range(max = 100))]
    pub max_misses: u32,
}

impl Validate for MpcSettings {
    type Error = Error;
    fn validate(&self) -> Result<(), Error> {
        let c = self;
        let bad = |field: &'static str, problem: &str| Error::Config {
            field,
            problem: problem.to_string(),
        };
        if c.horizon == 0 {
            return Err(bad("horizon", "must be at least 1"));
        }
        if c.horizon > 1000 {
            return Err(bad("horizon", "must be at most 1000"));
        }
        if c.control_horizon
            .is_some_and(|nc| nc == 0 || nc > c.horizon)
        {
            return Err(bad("control_horizon", "must be in 1..=horizon"));
        }
        // Bounds far past useful values, so that no QP coefficient overflows.
        let positive = |v: f64| v.is_finite() && v > 0.0 && v <= 1e12;
        let non_negative = |v: f64| (0.0..=1e12).contains(&v);
        if !positive(c.sample_time) || c.sample_time > 10.0 {
            return Err(bad("sample_time", "must be positive, at most 10 s"));
        }
        if !c.q.iter().chain(&c.terminal).all(|&w| non_negative(w)) {
            return Err(bad(
                "weights",
                "state weights must be finite and not negative",
            ));
        }
        if !c.r.iter().all(|&w| positive(w)) {
            return Err(bad("weights", "input weights must be positive and finite"));
        }
        let bound = |v: Option<f64>| v.is_none_or(|v| positive(v) && v <= 1e3);
        if !bound(c.v_max) || !bound(c.omega_max) {
            return Err(bad(
                "input_bounds",
                "v_max and omega_max must be in (0, 1000]",
            ));
        }
        if let Some(r) = c.rate {
            if !r.iter().all(|&w| positive(w)) {
                return Err(bad("rate_bounds", "must be positive"));
            }
        }
        if !non_negative(c.obstacle_margin)
            || !positive(c.activation_distance)
            || !positive(c.slack_weight)
        {
            return Err(bad(
                "obstacles",
                "margin ≥ 0, activation distance and slack weight > 0",
            ));
        }
        if c.max_iter == 0 || c.max_iter > 10_000 {
            return Err(bad("max_iterations", "must be in 1..=10000"));
        }
        if c.deadline.is_some_and(|d| !positive(d) || d > 3600.0) {
            return Err(bad("deadline", "must be positive, at most an hour"));
        }
        if c.max_misses > 100 {
            return Err(bad("max_consecutive_misses", "must be at most 100"));
        }
        Ok(())
    }
}

impl Default for MpcConfigBuilder {
    fn default() -> Self {
        let mut builder = MpcConfigBuilder {
            config: MpcSettings::default(),
            pushing: None,
            motion_cone: true,
        };
        let paper = ObjectShape::square(0.09).and_then(|shape| {
            SideContact::new(&shape, 2, &PusherGeometry::turtlebot3_burger(), 0.2)
        });
        if let Ok(contact) = paper {
            builder = builder.pushing(&contact);
        }
        builder
    }
}

impl MpcConfigBuilder {
    /// Replaces every number with `settings` (e.g. read from a file).
    pub fn settings(mut self, settings: MpcSettings) -> Self {
        self.config = settings;
        self
    }
    /// The numbers as they stand.
    pub fn current_settings(&self) -> &MpcSettings {
        &self.config
    }

    /// Takes the sticking model, motion cone, footprints and the robot's velocity limits
    /// from the contact model of the side pushed (its μ_c is the model's friction; the
    /// plant's may differ).
    pub fn pushing(mut self, contact: &SideContact) -> Self {
        self.pushing = Some(contact.clone());
        self
    }
    /// Horizon N ≥ 1 (the paper's Table I: 25, 50, 75 at T = 0.1 s).
    pub fn horizon(mut self, n: usize) -> Self {
        self.config.horizon = n;
        self
    }
    /// Control horizon 1 ≤ Nc ≤ N: inputs after the first Nc are held at the Nc-th
    /// (default: none, all N inputs free).
    ///
    /// ```
    /// use push_mpc::MpcConfig;
    /// let c = MpcConfig::builder().horizon(50).control_horizon(10).build().unwrap();
    /// assert_eq!((c.horizon(), c.control_horizon()), (50, 10));
    /// assert!(MpcConfig::builder().horizon(50).control_horizon(51).build().is_err());
    /// assert!(MpcConfig::builder().control_horizon(0).build().is_err());
    /// ```
    pub fn control_horizon(mut self, nc: usize) -> Self {
        self.config.control_horizon = Some(nc);
        self
    }
    /// Sample time T > 0 (s).
    pub fn sample_time(mut self, t: f64) -> Self {
        self.config.sample_time = t;
        self
    }
    /// Stage weights: Q on (x, y, θ) errors, R on (v, ω) deviations from the reference.
    pub fn weights(mut self, q: [f64; 3], r: [f64; 2]) -> Self {
        self.config.q = q;
        self.config.r = r;
        self
    }
    /// Terminal weight on the last predicted state's error.
    pub fn terminal_weight(mut self, q_n: [f64; 3]) -> Self {
        self.config.terminal = q_n;
        self
    }
    /// Input bounds: 0 ≤ v ≤ `v_max`, |ω| ≤ `omega_max`, each at most the robot's limit
    /// (default: the robot's limits).
    pub fn input_bounds(mut self, v_max: f64, omega_max: f64) -> Self {
        self.config.v_max = Some(v_max);
        self.config.omega_max = Some(omega_max);
        self
    }
    /// Bounds on the change of (v, ω) between consecutive steps (m/s, rad/s per step).
    pub fn rate_bounds(mut self, dv: f64, domega: f64) -> Self {
        self.config.rate = Some([dv, domega]);
        self
    }
    /// Turns the motion-cone rows off (for robot motions that need not keep contact).
    pub fn without_motion_cone(mut self) -> Self {
        self.motion_cone = false;
        self
    }
    /// Obstacle handling: clearance margin (m), the distance within which an obstacle
    /// constrains a step (m), and the exact-penalty weight of the constraint slacks.
    pub fn obstacles(mut self, margin: f64, activation_distance: f64, slack_weight: f64) -> Self {
        self.config.obstacle_margin = margin;
        self.config.activation_distance = activation_distance;
        self.config.slack_weight = slack_weight;
        self
    }
    /// Interior-point iterations per solve (≥ 1). The only solver limit in
    /// simulation.
    pub fn max_iterations(mut self, max_iter: u32) -> Self {
        self.config.max_iter = max_iter;
        self
    }
    /// A wall-clock deadline per solve (s), **for hardware only** (default: none). With a
    /// deadline, a solve's result depends on the machine's load; when it is hit, the miss
    /// policy of [`LtvMpc::solve`](crate::LtvMpc::solve) applies.
    pub fn deadline(mut self, seconds: Option<f64>) -> Self {
        self.config.deadline = seconds;
        self
    }
    /// How many consecutive missed solves (iteration limit, deadline, numerical failure)
    /// the previous solution, shifted in time, may bridge before `solve` fails (0 turns
    /// the bridging off).
    pub fn max_consecutive_misses(mut self, k: u32) -> Self {
        self.config.max_misses = k;
        self
    }

    /// Checks everything ([`MpcSettings::validate`]) and derives the model, cone and
    /// footprints.
    pub fn build(self) -> Result<MpcConfig, Error> {
        self.config.validate()?;
        let c = self.config;
        let bad = |field: &'static str, problem: &str| Error::Config {
            field,
            problem: problem.to_string(),
        };
        let Some(contact) = self.pushing else {
            return Err(bad("pushing", "no side contact given"));
        };
        let model: StickingModel = *contact.model();
        let cone = self.motion_cone.then(|| *contact.cone());
        let d = model.offset();
        let mut circles = vec![FootprintCircle {
            x: d.x,
            y: d.y,
            radius: contact.shape().circumradius(),
        }];
        let pusher = contact.pusher();
        let limits = pusher.limits();
        let fp = pusher.footprint();
        let (x0, x1) = fp
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.x), b.max(p.x)));
        let (y0, y1) = fp
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.y), b.max(p.y)));
        // One circle round the robot's footprint box: a second, tighter pair would cost a
        // third more obstacle rows in every QP for 2 cm less conservatism at the corners.
        let (half_len, half_w) = (0.5 * (x1 - x0), 0.5 * (y1 - y0));
        circles.push(FootprintCircle {
            x: 0.5 * (x0 + x1),
            y: 0.5 * (y0 + y1),
            radius: half_len.hypot(half_w),
        });
        Ok(MpcConfig {
            horizon: c.horizon,
            control_horizon: c.control_horizon.unwrap_or(c.horizon),
            sample_time: c.sample_time,
            q: c.q,
            r: c.r,
            terminal: c.terminal,
            v_max: c.v_max.map_or(limits.v_max, |v| v.min(limits.v_max)),
            omega_max: c
                .omega_max
                .map_or(limits.omega_max, |w| w.min(limits.omega_max)),
            rate: c.rate,
            cone,
            model,
            circles,
            obstacle_margin: c.obstacle_margin,
            activation_distance: c.activation_distance,
            slack_weight: c.slack_weight,
            max_iter: c.max_iter,
            deadline: c.deadline,
            max_misses: c.max_misses,
        })
    }
}
