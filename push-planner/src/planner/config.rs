//! The planner's settings.

use super::{PathGuide, MAX_GUIDE_CELLS};
use crate::{Error, RepositionConfig, Sampling};
use push_mechanics::{SideContact, Validate};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;
use std::time::Duration;

/// Planner settings (SI units); [`PlannerConfig::validate`] checks them, `Planner::new`
/// refuses what it rejects. Serde: any field may be left out (its default applies),
/// unknown fields are refused.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerConfig {
    /// Turning radius of pushing paths, for the planner and Alg. 1 alike. Null: the
    /// largest R_min of the pushable sides' motion cones times `1 + radius_margin` (the
    /// authors' 0.47 m for their box and robot). A radius below R_min is refused
    /// ([`Error::RadiusBelowMotionCone`]).
    #[schemars(range(max = 1e3), extend("exclusiveMinimum" = 0.0, "unit" = "m"))]
    pub radius: Option<f64>,
    /// Margin over R_min when `radius` is null (0.40 m × 1.175 = 0.47 m, the authors').
    #[default(0.175)]
    #[schemars(range(min = 0.0, max = 10.0))]
    pub radius_margin: f64,
    /// Pushing speed.
    #[default(0.05)]
    #[schemars(range(max = 10.0), extend("exclusiveMinimum" = 0.0, "unit" = "m/s"))]
    pub push_speed: f64,
    /// Reference sample time.
    #[default(0.1)]
    #[schemars(range(max = 10.0), extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub sample_time: f64,
    /// The first layer, which finds the object's path: a search over the clearance grid
    /// ([`PathGuide::ClearanceGrid`], the default), or the paper's RRT\*
    /// ([`PathGuide::RrtStar`], with the four settings below).
    pub guide: PathGuide,
    /// RRT\* samples ([`PathGuide::RrtStar`] only).
    #[default(1500)]
    #[schemars(range(min = 1, max = 1_000_000))]
    pub iterations: usize,
    /// RRT\* steering step ([`PathGuide::RrtStar`] only).
    #[default(0.15)]
    #[schemars(range(min = 0.01, max = 1e3), extend("unit" = "m"))]
    pub step: f64,
    /// Probability of sampling the target ([`PathGuide::RrtStar`] only).
    #[default(0.05)]
    #[schemars(range(min = 0.0), extend("exclusiveMaximum" = 1.0))]
    pub goal_bias: f64,
    /// Largest rewiring radius, at least `step` ([`PathGuide::RrtStar`] only).
    #[default(0.5)]
    #[schemars(range(max = 1e4), extend("exclusiveMinimum" = 0.0, "unit" = "m"))]
    pub rewire_radius: f64,
    /// Clearance the object's centre keeps along the guide's path. A cost term beside the
    /// length, and a bound away from tight ends (see `tight_end_ramp`).
    #[default(0.12)]
    #[schemars(range(min = 0.0), extend("unit" = "m"))]
    pub clearance: f64,
    /// A start or target closer to obstacles than `clearance` (a box shoved against a wall,
    /// or to be put down against one) is planned from or to: near it the clearance asked is
    /// its own (less 1 cm), growing by this much per metre away from it up to `clearance`.
    /// Null: the full clearance everywhere, as in the paper (no path leaves a tight start,
    /// a tight target is refused). The A* layer still checks robot and object footprints
    /// along every push. (Formerly `start_clearance_ramp`, still read.)
    #[serde(alias = "start_clearance_ramp")]
    #[default(Some(0.5))]
    #[schemars(range(max = 100.0), extend("exclusiveMinimum" = 0.0, "unit" = "m/m"))]
    pub tight_end_ramp: Option<f64>,
    /// Weight of the clearance term: an edge costs `length · (1 + w / clearance)`.
    #[default(0.05)]
    #[schemars(range(min = 0.0), extend("unit" = "m"))]
    pub clearance_weight: f64,
    /// Cost of one repositioning (side change), in metres of pushing.
    #[default(1.0)]
    #[schemars(range(min = 0.0), extend("unit" = "m"))]
    pub side_change_cost: f64,
    /// Extra cost of turning where the robot has less than `narrow_room` of clearance:
    /// `weight · (1 − clearance/room)` per metre of arc. Plans then straighten before a
    /// narrow passage instead of turning in its mouth, where a shove leaves a turned box
    /// no full-side push fits (mid-push shoves recovered: 195 of 200 at 0, 199 at 1.0).
    /// 0: the paper's cost, length and side changes only.
    #[default(1.0)]
    #[schemars(range(min = 0.0, max = 100.0))]
    pub narrow_turn_weight: f64,
    /// Clearance below which turning costs extra.
    #[default(0.2)]
    #[schemars(range(max = 10.0), extend("exclusiveMinimum" = 0.0, "unit" = "m"))]
    pub narrow_room: f64,
    /// Where no plan with every side centred on the bumper exists, the search also places
    /// sides this far off centre, either way, capped where the side would overhang the
    /// bumper; placements whose motion cone needs a tighter turn than the pushing radius
    /// are left out. A 9 cm box 4 cm off centre on the 17.8 cm bumper leaves the robot 4 mm
    /// past the box on that side instead of 4.4 cm, so that it can push along a wall 5 cm
    /// off (boxes set down near a wall recovered: 148 of 200 centred only, 160 at 0.02, 172
    /// at 0.03, 175 at 0.04). 0: centred only, as in the paper.
    #[default(0.04)]
    #[schemars(range(min = 0.0, max = 10.0), extend("unit" = "m"))]
    pub lateral_contact: f64,
    /// Where no plan with sticking pushes exists (the last of the search's passes), the
    /// search also takes sliding turns ([`SlidingTurnPush`](crate::SlidingTurnPush)) at
    /// this axle radius: from a side placed off centre (`lateral_contact`) to the side
    /// centred, turning the box 42.5° at 0.15 m with the authors' box and friction, where
    /// a sticking push has no room to turn. Below `b/μ_c − room` for every side (it must
    /// slide; 0.36 m for the authors'), and wide enough that the side does not pivot off
    /// the bumper. Null: sticking pushes only, as in the paper.
    #[default(Some(0.15))]
    #[schemars(range(max = 10.0), extend("exclusiveMinimum" = 0.0, "unit" = "m"))]
    pub sliding_turn_radius: Option<f64>,
    /// How the robot repositions between pushes.
    pub reposition: RepositionConfig,
    /// How A* edges and escape pushes are checked: each checked pose clear by the
    /// guaranteed gap. A push that starts closer than that gap (a box set down beside a
    /// wall), or that ends at the target closer than it (a box to be put down there), is
    /// checked every 1 cm, with a fifth of the gap, so that it may leave or arrive.
    #[default(Sampling { step: 0.05, guaranteed_gap: true })]
    pub sampling: Sampling,
    /// Spacing of the A* layer's waypoints along the guide's path.
    #[default(0.6)]
    #[schemars(range(min = 0.01, max = 100.0), extend("unit" = "m"))]
    pub waypoint_spacing: f64,
    /// How many waypoints ahead one A* edge may reach. (Formerly `lookahead`, still read.)
    #[serde(alias = "lookahead")]
    #[default(5)]
    #[schemars(range(min = 1, max = 64))]
    pub lookahead_waypoints: usize,
    /// Pushing headings tried at each waypoint: the path's direction and this many more,
    /// alternating ± multiples of `heading_spread`. (At a position target, also the chord,
    /// the heading held, every eighth of a turn and square to the wall beside it.)
    #[default(4)]
    #[schemars(range(max = 16))]
    pub extra_headings: usize,
    /// Spacing of the extra headings.
    #[default(0.35)]
    #[schemars(range(min = 0.0), extend("unit" = "rad"))]
    pub heading_spread: f64,
    /// Length of one push of the search's lattice off the guide's path. Where no push
    /// along the guide's waypoints leaves a pose (a box set down beside a wall, whose side
    /// the path's heading cannot take up), the search also takes pushes of this length,
    /// straight or turning at the pushing radius, from wherever pushes end; poses closer
    /// than half of it (and headings within half its turn) count as one.
    #[default(0.1)]
    #[schemars(range(min = 0.01, max = 10.0), extend("unit" = "m"))]
    pub lattice_step: f64,
    /// Most lattice pushing from where the search left the guide's path. Room enough to
    /// push a box along a wall and turn it away at the pushing radius; it bounds the
    /// lattice's share of the search to the neighbourhood of the poses no join leaves.
    #[default(1.0)]
    #[schemars(range(min = 0.0, max = 100.0), extend("unit" = "m"))]
    pub lattice_reach: f64,
    /// Most A* node expansions for one plan (the search's budget: a count, so that a
    /// seeded plan is the same on any machine under any load).
    #[default(200_000)]
    #[schemars(range(min = 1, max = 100_000_000))]
    pub max_expansions: usize,
    /// A wall-clock deadline for one plan, **for hardware only**; null: none. With a
    /// deadline the result depends on the machine's speed and load; when it passes,
    /// `plan` fails with [`Error::NoPlan`] naming it.
    #[serde(with = "push_mechanics::seconds::option")]
    #[schemars(with = "Option<f64>", extend("exclusiveMinimum" = 0.0, "unit" = "s"))]
    pub deadline: Option<Duration>,
    /// Seed of the RRT* sampler.
    #[default(1)]
    pub seed: u64,
}

impl Validate for PlannerConfig {
    type Error = Error;
    /// Every setting finite, in range, and consistent with the others.
    fn validate(&self) -> Result<(), Error> {
        let c = self;
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let non_negative = |v: f64| v.is_finite() && v >= 0.0;
        if let Some(r) = c.radius {
            if !positive(r) || r > 1e3 {
                return Err(Error::BadRadius(r));
            }
        }
        c.reposition.validate()?;
        for (ok, field, problem) in [
            (
                positive(c.push_speed) && c.push_speed <= 10.0,
                "push_speed",
                "must be in (0, 10] m/s",
            ),
            (
                positive(c.sample_time) && c.sample_time <= 10.0,
                "sample_time",
                "must be in (0, 10] s",
            ),
            (
                c.push_speed * c.sample_time >= 1e-4,
                "push_speed·sample_time",
                "must be at least 0.1 mm (a reference sample every 0.1 mm or more)",
            ),
            (
                // Regression: 1e-300 was accepted and one coordinator step took 25 s.
                c.step.is_finite() && (0.01..=1e3).contains(&c.step),
                "step",
                "must be in [0.01, 1000] m",
            ),
            (
                positive(c.rewire_radius) && c.rewire_radius <= 1e4,
                "rewire_radius",
                "must be positive and at most 10 km",
            ),
            (
                c.rewire_radius >= c.step,
                "rewire_radius",
                "must be at least step",
            ),
            (
                non_negative(c.clearance),
                "clearance",
                "must be ≥ 0 and finite",
            ),
            (
                non_negative(c.clearance_weight),
                "clearance_weight",
                "must be ≥ 0 and finite",
            ),
            (
                c.tight_end_ramp.is_none_or(|r| positive(r) && r <= 100.0),
                "tight_end_ramp",
                "must be in (0, 100] or none",
            ),
            (
                c.sliding_turn_radius
                    .is_none_or(|r| positive(r) && r <= 10.0),
                "sliding_turn_radius",
                "must be in (0, 10] m or none",
            ),
            (
                non_negative(c.side_change_cost),
                "side_change_cost",
                "must be ≥ 0 and finite",
            ),
            (
                non_negative(c.narrow_turn_weight) && c.narrow_turn_weight <= 100.0,
                "narrow_turn_weight",
                "must be in [0, 100]",
            ),
            (
                positive(c.narrow_room) && c.narrow_room <= 10.0,
                "narrow_room",
                "must be in (0, 10] m",
            ),
            (
                non_negative(c.lateral_contact) && c.lateral_contact <= 10.0,
                "lateral_contact",
                "must be in [0, 10] m",
            ),
            (
                non_negative(c.radius_margin) && c.radius_margin <= 10.0,
                "radius_margin",
                "must be in [0, 10]",
            ),
            (
                positive(c.sampling.step) && c.sampling.step >= 1e-4,
                "sampling.step",
                "must be finite and at least 0.1 mm",
            ),
            (
                (0.0..1.0).contains(&c.goal_bias),
                "goal_bias",
                "must be in [0, 1)",
            ),
            (
                (1..=1_000_000).contains(&c.iterations),
                "iterations",
                "must be in 1..=1000000",
            ),
            (
                positive(c.waypoint_spacing) && (0.01..=100.0).contains(&c.waypoint_spacing),
                "waypoint_spacing",
                "must be in [0.01, 100] m",
            ),
            (
                (1..=64).contains(&c.lookahead_waypoints),
                "lookahead_waypoints",
                "must be in 1..=64",
            ),
            (
                match c.guide {
                    PathGuide::ClearanceGrid { cells } => (1000..=MAX_GUIDE_CELLS).contains(&cells),
                    PathGuide::RrtStar => true,
                },
                "guide.clearance_grid.cells",
                "must be in 1000..=4194304",
            ),
            (
                c.lattice_step.is_finite() && (0.01..=10.0).contains(&c.lattice_step),
                "lattice_step",
                "must be in [0.01, 10] m",
            ),
            (
                c.lattice_reach.is_finite() && (0.0..=100.0).contains(&c.lattice_reach),
                "lattice_reach",
                "must be in [0, 100] m",
            ),
            (
                (1..=100_000_000).contains(&c.max_expansions),
                "max_expansions",
                "must be in 1..=100000000",
            ),
            (
                non_negative(c.heading_spread) && c.extra_headings <= 16,
                "headings",
                "heading_spread ≥ 0 and finite, at most 16 extra headings",
            ),
            (
                c.deadline.is_none_or(|d| !d.is_zero()),
                "deadline",
                "must be positive when given",
            ),
        ] {
            if !ok {
                return Err(Error::Config { field, problem });
            }
        }
        Ok(())
    }
}

impl PlannerConfig {
    /// The pushing radius for these contact models (see [`PlannerConfig::radius`]).
    pub fn pushing_radius(&self, contacts: &[Option<SideContact>]) -> Result<f64, Error> {
        let min_radius = contacts
            .iter()
            .flatten()
            .map(SideContact::min_radius)
            .fold(0.0, f64::max);
        let radius = self
            .radius
            .unwrap_or(min_radius * (1.0 + self.radius_margin));
        if !(radius.is_finite() && radius > 0.0 && radius <= 1e3) {
            return Err(Error::BadRadius(radius));
        }
        if radius < min_radius {
            return Err(Error::RadiusBelowMotionCone { radius, min_radius });
        }
        Ok(radius)
    }
}
