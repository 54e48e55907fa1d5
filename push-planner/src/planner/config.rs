//! The planner's settings.

use super::{PathGuide, MAX_GUIDE_CELLS};
use crate::{Error, RepositionConfig, Sampling};
use push_mechanics::SideContact;
use serde::{Deserialize, Serialize};
use std::time::Duration;

/// Planner settings (SI units); [`PlannerConfig::validate`] checks them, `Planner::new`
/// refuses what it rejects. Serde: any field may be left out (its default applies),
/// unknown fields are refused.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerConfig {
    /// Turning radius of pushing paths (m), for the planner and Alg. 1 alike. `None` (the
    /// default): the largest R_min of the pushable sides' motion cones times
    /// `1 + radius_margin` (the authors' 0.47 m for their box and robot). A radius below
    /// R_min is refused ([`Error::RadiusBelowMotionCone`]).
    pub radius: Option<f64>,
    /// Margin over R_min when `radius` is `None`: 0.175 (0.40 m × 1.175 = 0.47 m).
    pub radius_margin: f64,
    /// Pushing speed (m/s): 0.05.
    pub push_speed: f64,
    /// Reference sample time (s): 0.1.
    pub sample_time: f64,
    /// The first layer, which finds the object's path: a search over the clearance grid
    /// (default, [`PathGuide::ClearanceGrid`] with 250 000 cells), or the paper's RRT\*
    /// ([`PathGuide::RrtStar`], with the four settings below).
    pub guide: PathGuide,
    /// RRT\* samples ([`PathGuide::RrtStar`] only): 1500.
    pub iterations: usize,
    /// RRT\* steering step (m, in [0.01, 1000]; [`PathGuide::RrtStar`] only): 0.15.
    pub step: f64,
    /// Probability of sampling the target ([`PathGuide::RrtStar`] only): 0.05.
    pub goal_bias: f64,
    /// Largest rewiring radius (m; [`PathGuide::RrtStar`] only): 0.5.
    pub rewire_radius: f64,
    /// Clearance the object's centre keeps along the guide's path (m): 0.12. A cost term
    /// beside the length, and a bound away from tight ends (see `tight_end_ramp`).
    pub clearance: f64,
    /// A start or target closer to obstacles than `clearance` (a box shoved against a wall,
    /// or to be put down against one) is planned from or to: near it the clearance asked is
    /// its own (less 1 cm), growing by this much per metre away from it up to `clearance`:
    /// `Some(0.5)`. `None`: the full clearance everywhere, as in the paper (no path leaves
    /// a tight start, a tight target is refused). The A* layer still checks robot and
    /// object footprints along every push. (Formerly `start_clearance_ramp`, still read.)
    #[serde(alias = "start_clearance_ramp")]
    pub tight_end_ramp: Option<f64>,
    /// Weight of the clearance term: an edge costs `length · (1 + w / clearance)`.
    pub clearance_weight: f64,
    /// Cost of one repositioning (side change), in metres of pushing.
    pub side_change_cost: f64,
    /// Extra cost of turning where the robot has less than `narrow_room` of clearance:
    /// `weight · (1 − clearance/room)` per metre of arc, 1.0. Plans then straighten before
    /// a narrow passage instead of turning in its mouth, where a shove leaves a turned box
    /// no full-side push fits (mid-push shoves recovered: 195 of 200 at 0, 199 at 1.0).
    /// 0: the paper's cost, length and side changes only.
    pub narrow_turn_weight: f64,
    /// Clearance below which turning costs extra (m): 0.2.
    pub narrow_room: f64,
    /// Where no plan with every side centred on the bumper exists, the search also places
    /// sides this far off centre, either way (m): 0.04, capped where the side would overhang
    /// the bumper; placements whose motion cone needs a tighter turn than the pushing radius
    /// are left out. A 9 cm box 4 cm off centre on the 17.8 cm bumper leaves the robot 4 mm
    /// past the box on that side instead of 4.4 cm, so that it can push along a wall 5 cm
    /// off (boxes set down near a wall recovered: 148 of 200 centred only, 160 at 0.02, 172
    /// at 0.03, 175 at 0.04). 0: centred only, as in the paper.
    pub lateral_contact: f64,
    /// How the robot repositions between pushes (standoff 0.25 m, …).
    pub reposition: RepositionConfig,
    /// How A* edges and escape pushes are checked: every 5 cm, each checked pose clear by
    /// the guaranteed gap. A push that starts closer than that gap (a box set down beside
    /// a wall), or that ends at the target closer than it (a box to be put down there), is
    /// checked every 1 cm, with a fifth of the gap, so that it may leave or arrive.
    pub sampling: Sampling,
    /// Spacing of the A* layer's waypoints along the guide's path (m): 0.6.
    pub waypoint_spacing: f64,
    /// How many waypoints ahead one A* edge may reach: 5. (Formerly `lookahead`, still
    /// read.)
    #[serde(alias = "lookahead")]
    pub lookahead_waypoints: usize,
    /// Pushing headings tried at each waypoint: the path's direction and this many more,
    /// alternating ± multiples of `heading_spread`: 4. (At a position target, also the
    /// chord, the heading held, every eighth of a turn and square to the wall beside it.)
    pub extra_headings: usize,
    /// Spacing of the extra headings (rad).
    pub heading_spread: f64,
    /// Length of one push of the search's lattice off the guide's path (m): 0.1. Where no
    /// push along the guide's waypoints leaves a pose (a box set down beside a wall, whose
    /// side the path's heading cannot take up), the search also takes pushes of this length,
    /// straight or turning at the pushing radius, from wherever pushes end; poses closer
    /// than half of it (and headings within half its turn) count as one.
    pub lattice_step: f64,
    /// Most lattice pushing from where the search left the guide's path (m): 1.0. Room
    /// enough to push a box along a wall and turn it away at the pushing radius; it bounds
    /// the lattice's share of the search to the neighbourhood of the poses no join leaves.
    pub lattice_reach: f64,
    /// Most A* node expansions for one plan (the search's budget: a count, so that a
    /// seeded plan is the same on any machine under any load).
    pub max_expansions: usize,
    /// A wall-clock deadline for one plan, **for hardware only** (default `None`). With a
    /// deadline the result depends on the machine's speed and load; when it passes,
    /// `plan` fails with [`Error::NoPlan`] naming it.
    #[serde(with = "push_mechanics::seconds::option")]
    pub deadline: Option<Duration>,
    /// Seed of the RRT* sampler.
    pub seed: u64,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            radius: None,
            radius_margin: 0.175,
            push_speed: 0.05,
            sample_time: 0.1,
            guide: PathGuide::default(),
            iterations: 1500,
            step: 0.15,
            goal_bias: 0.05,
            rewire_radius: 0.5,
            clearance: 0.12,
            tight_end_ramp: Some(0.5),
            clearance_weight: 0.05,
            side_change_cost: 1.0,
            narrow_turn_weight: 1.0,
            narrow_room: 0.2,
            lateral_contact: 0.04,
            reposition: RepositionConfig::default(),
            sampling: Sampling {
                step: 0.05,
                guaranteed_gap: true,
            },
            waypoint_spacing: 0.6,
            lookahead_waypoints: 5,
            extra_headings: 4,
            heading_spread: 0.35,
            lattice_step: 0.1,
            lattice_reach: 1.0,
            max_expansions: 200_000,
            deadline: None,
            seed: 1,
        }
    }
}

impl PlannerConfig {
    /// Checks every setting: finite, in range, and consistent with the others.
    pub fn validate(&self) -> Result<(), Error> {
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
