//! The paper's Alg. 1: is the current reference still reachable by a collision-free Dubins path?

use crate::index::occupied_cells::OccupiedCells;
use crate::{CollisionWorld, DubinsPath, Error, Footprint};
use push_mechanics::{normalize_angle, Pose2, ReferenceTrajectory, SideContact, Validate};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;

/// How paths are checked: a pose every `step` metres of arc length; with
/// `guaranteed_gap`, each checked pose must also keep `step·(1 + r/ρ)/2` from obstacles
/// (r: the footprint's radius), so nothing between two checked poses can touch one.
///
/// The default is the authors': every 0.1 m, no inflation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
pub struct Sampling {
    /// Arc length between checked poses.
    #[default(0.1)]
    #[schemars(range(min = 1e-4), extend("unit" = "m"))]
    pub step: f64,
    /// Make the check conservative between samples.
    pub guaranteed_gap: bool,
}

impl Sampling {
    /// The clearance each checked pose of `path` must keep for `footprint` (m):
    /// `step·(1 + r/ρ)/2` with the guaranteed gap, else 0.
    pub fn gap(&self, footprint: &Footprint, path: &DubinsPath) -> f64 {
        if self.guaranteed_gap {
            0.5 * self.step * (1.0 + footprint.radius() / path.rho())
        } else {
            0.0
        }
    }
}

impl CollisionWorld {
    /// The arc length of the first checked pose where `footprint` (carried by `path`'s
    /// poses) collides, or `None` if the path is free. A path that would need more than
    /// [`MAX_PATH_CHECKS`] checked poses is answered `Some(0.0)` (refused as colliding:
    /// conservative, in bounded time).
    pub fn path_collision(
        &self,
        footprint: &Footprint,
        path: &DubinsPath,
        sampling: Sampling,
    ) -> Option<f64> {
        self.path_clearance_violation(footprint, path, sampling, 0.0)
    }

    /// [`CollisionWorld::path_collision`] with a required clearance: the arc length of the
    /// first checked pose where `footprint` comes within `clearance` (m) of an obstacle or
    /// the map's edge, or `None` if it keeps that clearance all along. A clearance that is
    /// negative or not finite is answered `Some(0.0)` (refused, as an oversized path is).
    pub fn path_clearance_violation(
        &self,
        footprint: &Footprint,
        path: &DubinsPath,
        sampling: Sampling,
        clearance: f64,
    ) -> Option<f64> {
        if !(clearance.is_finite() && clearance >= 0.0) {
            return Some(0.0);
        }
        let margin = sampling.gap(footprint, path) + clearance;
        let length = path.length();
        let n = (length / sampling.step).ceil();
        if n.is_nan() || n > MAX_PATH_CHECKS as f64 {
            return Some(0.0);
        }
        for i in 0..=n as usize {
            let s = (i as f64 * sampling.step).min(length);
            if self.within(footprint, path.sample(s), margin) {
                return Some(s);
            }
        }
        None
    }
}

/// Most poses [`CollisionWorld::path_collision`] checks on one path.
pub const MAX_PATH_CHECKS: usize = 1_000_000;

/// The on-reference tube: an object within `distance` and `heading` of a reference
/// sample (its ideal pushing state against the sample's) is on the reference, feasible
/// without a Dubins path. Pure Alg. 1 needs a full Dubins loop to rejoin a pose a
/// millimetre to the side, which near walls collides: the paper's false negatives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(deny_unknown_fields)]
pub struct ReferenceTube {
    /// Position tolerance: the motion-capture noise's order.
    #[default(0.02)]
    #[schemars(range(min = 0.0), extend("unit" = "m"))]
    pub distance: f64,
    /// Heading tolerance.
    #[default(0.1)]
    #[schemars(range(min = 0.0), extend("unit" = "rad"))]
    pub heading: f64,
}

/// The authors' collision rule (their Alg. 1, as their code runs it): the world as an
/// occupancy grid of `resolution` cells, a candidate path free when the object's centre,
/// at every checked pose, keeps `distance` from the centre of every occupied cell. No
/// footprint: a point kept far from the walls. On the authors' arena at 5 cm, 0.4 m
/// closes the 0.5 m corridor (its centre line is 0.275 m from the nearest occupied
/// centre).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(default, deny_unknown_fields)]
pub struct OccupiedCellRule {
    /// Cell side: the authors' map is 5 cm a pixel.
    #[default(0.05)]
    #[schemars(range(min = 0.001, max = 10.0), extend("unit" = "m"))]
    pub resolution: f64,
    /// How far the object's centre keeps from occupied cell centres (issue #30's reading of
    /// the authors' validator).
    #[default(0.4)]
    #[schemars(range(min = 0.0, max = 10.0), extend("unit" = "m"))]
    pub distance: f64,
}

/// How Alg. 1 judges a candidate path free.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum CollisionRule {
    /// Robot and object in contact, their footprints against the obstacles and the map's
    /// edge (ours).
    #[default]
    Footprint,
    /// The authors' point-and-cells rule.
    OccupiedCells(OccupiedCellRule),
}

/// Alg. 1's settings (the turning radius is the planner's, given to
/// [`FeasibilityChecker::new`], so the two cannot differ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(default, deny_unknown_fields)]
pub struct FeasibilityConfig {
    /// How each candidate path is checked (the authors': every 0.1 m, no inflation).
    pub sampling: Sampling,
    /// Candidates start this far (along the reference) ahead of the nearest sample: a pose
    /// right beside the object needs a full Dubins loop, one a little ahead only an
    /// S-curve. Changes the order of examination, never the verdict.
    #[default(0.25)]
    #[schemars(range(min = 0.0, max = 1e4), extend("unit" = "m"))]
    pub lookahead: f64,
    /// The on-reference tube tested before the Dubins paths (null: the paper's Alg. 1
    /// alone).
    pub tube: Option<ReferenceTube>,
    /// Clearance every checked pose of a candidate path must keep from obstacles and the
    /// map's edge (0, the authors': touching is free). The knob that trades Alg. 1's false
    /// negatives against its false positives (`table1`'s curves sweep it).
    /// Under [`CollisionRule::OccupiedCells`], it adds to the rule's distance.
    #[schemars(range(min = 0.0, max = 1.0), extend("unit" = "m"))]
    pub clearance: f64,
    /// What a free path is: our footprints (the default) or the authors' occupied cells.
    pub rule: CollisionRule,
}

impl Validate for FeasibilityConfig {
    type Error = Error;
    fn validate(&self) -> Result<(), Error> {
        let config = self;
        if !(config.lookahead.is_finite() && config.lookahead >= 0.0 && config.lookahead <= 1e4) {
            return Err(Error::BadStep {
                what: "lookahead",
                value: config.lookahead,
            });
        }
        if !(config.sampling.step.is_finite() && config.sampling.step >= 1e-4) {
            return Err(Error::BadStep {
                what: "sampling step",
                value: config.sampling.step,
            });
        }
        if !(config.clearance.is_finite() && (0.0..=1.0).contains(&config.clearance)) {
            return Err(Error::BadStep {
                what: "clearance",
                value: config.clearance,
            });
        }
        if let CollisionRule::OccupiedCells(r) = config.rule {
            if !(r.resolution.is_finite() && (0.001..=10.0).contains(&r.resolution)) {
                return Err(Error::BadStep {
                    what: "occupied-cell resolution",
                    value: r.resolution,
                });
            }
            if !(r.distance.is_finite() && (0.0..=10.0).contains(&r.distance)) {
                return Err(Error::BadStep {
                    what: "occupied-cell distance",
                    value: r.distance,
                });
            }
        }
        if let Some(t) = config.tube {
            if !(t.distance.is_finite()
                && t.distance >= 0.0
                && t.heading.is_finite()
                && t.heading >= 0.0)
            {
                return Err(Error::BadStep {
                    what: "reference tube",
                    value: t.distance,
                });
            }
        }
        Ok(())
    }
}

/// The verdict of Alg. 1.
#[derive(Debug, Clone, PartialEq)]
pub enum Feasibility {
    /// Reference sample `index` is reachable by the collision-free Dubins path `path`
    /// (robot poses, world frame): the controller can rejoin there.
    Feasible {
        /// The reachable sample.
        index: usize,
        /// The robot's path to it.
        path: DubinsPath,
        /// Candidates examined.
        examined: usize,
    },
    /// The object is within the [`ReferenceTube`] of sample `index`: on the reference.
    OnReference {
        /// The sample it is on.
        index: usize,
    },
    /// No sample is reachable.
    Infeasible {
        /// Why.
        reason: Infeasibility,
        /// Candidates examined.
        examined: usize,
    },
}

impl Feasibility {
    /// `true` for [`Feasibility::Feasible`] and [`Feasibility::OnReference`].
    pub fn is_feasible(&self) -> bool {
        matches!(
            self,
            Feasibility::Feasible { .. } | Feasibility::OnReference { .. }
        )
    }
}

/// Why a reference is infeasible.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Infeasibility {
    /// Robot and object, in contact where they are now, already collide.
    StartInCollision,
    /// Every candidate path collides.
    EveryPathCollides,
}

/// Alg. 1 with its footprints and model prepared once, for repeated checks.
///
/// For each reference sample (pushing state: object centre and robot heading), the sample
/// is shifted back by b to a robot pose, the shortest Dubins path at radius ρ from the
/// robot's current contact pose is built, and the robot and object in contact are checked
/// along it. The first collision-free path proves feasibility. Candidates are examined
/// starting `lookahead` metres past the sample nearest the object, going forward to the
/// end, then backward to the start: the order only changes which reachable sample is
/// reported (and how soon), never the verdict.
///
/// ```
/// use push_planner::{CollisionWorld, FeasibilityChecker, FeasibilityConfig};
/// use push_mechanics::*;
/// let contact = SideContact::new(&ObjectShape::square(0.09).unwrap(), 2,
///     &PusherGeometry::turtlebot3_burger(), 0.2).unwrap();
/// let world = CollisionWorld::authors_arena();
/// let start = Pose2::new(-0.3, 0.5, 0.0).unwrap(); // pushing state at the corridor's mouth
/// let reference = ReferenceTrajectory::from_commands(start, &[Unicycle::new(0.05, 0.0); 200], 0.1, contact.model(), 2).unwrap();
/// let checker = FeasibilityChecker::new(&contact, 0.47, FeasibilityConfig::default()).unwrap();
/// let object = Pose2::new(-0.3, 0.52, 0.05).unwrap(); // a little off
/// assert!(checker.check(&reference, object, &world).unwrap().is_feasible());
/// ```
#[derive(Debug, Clone)]
pub struct FeasibilityChecker {
    contact: SideContact,
    radius: f64,
    footprint: Footprint,
    config: FeasibilityConfig,
}

impl FeasibilityChecker {
    /// Prepares the check for pushing `contact`'s side along Dubins paths of turning
    /// radius `radius` (m), which must respect the contact's motion cone
    /// ([`Error::RadiusBelowMotionCone`]).
    pub fn new(
        contact: &SideContact,
        radius: f64,
        config: FeasibilityConfig,
    ) -> Result<Self, Error> {
        if !(radius.is_finite() && radius > 0.0 && radius <= 1e3) {
            return Err(Error::BadRadius(radius));
        }
        if radius < contact.min_radius() {
            return Err(Error::RadiusBelowMotionCone {
                radius,
                min_radius: contact.min_radius(),
            });
        }
        config.validate()?;
        Ok(FeasibilityChecker {
            footprint: Footprint::in_contact(contact)?,
            contact: contact.clone(),
            radius,
            config,
        })
    }

    /// The robot+object footprint checked along paths (robot frame).
    pub fn footprint(&self) -> &Footprint {
        &self.footprint
    }

    /// The turning radius of the checked paths (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The settings in force.
    pub fn config(&self) -> &FeasibilityConfig {
        &self.config
    }

    /// Alg. 1 (after the tube, if configured) for the object at `object` (world frame)
    /// and `reference`.
    pub fn check(
        &self,
        reference: &ReferenceTrajectory,
        object: Pose2,
        world: &CollisionWorld,
    ) -> Result<Feasibility, Error> {
        let object = object.validated()?;
        let samples = reference.samples();
        if let Some(tube) = self.config.tube {
            let state = self.contact.ideal_pushing_state(object);
            let on = samples.iter().position(|s| {
                s.state.distance(state) <= tube.distance
                    && normalize_angle(s.state.theta - state.theta).abs() <= tube.heading
            });
            if let Some(index) = on {
                return Ok(Feasibility::OnReference { index });
            }
        }
        let robot = self.contact.robot_pose(object);
        let cells = match self.config.rule {
            CollisionRule::Footprint => None,
            CollisionRule::OccupiedCells(rule) => Some((
                world.occupied_cells(rule.resolution)?,
                rule.distance + self.config.clearance,
            )),
        };
        let start_collides = match &cells {
            None => world.collides(&self.footprint, robot),
            Some((cells, d)) => cells.distance_within(object.position(), *d) < *d,
        };
        if start_collides {
            return Ok(Feasibility::Infeasible {
                reason: Infeasibility::StartInCollision,
                examined: 0,
            });
        }
        let mut examined = 0;
        for (index, path) in self.candidates(reference, robot)? {
            examined += 1;
            let free = match &cells {
                None => world
                    .path_clearance_violation(
                        &self.footprint,
                        &path,
                        self.config.sampling,
                        self.config.clearance,
                    )
                    .is_none(),
                Some((cells, d)) => {
                    // Stop at the first pose nearer than d: the path is refused then.
                    let floor = if *d > 0.0 {
                        f64::from_bits(d.to_bits() - 1)
                    } else {
                        -1.0
                    };
                    self.cell_margin(&path, cells, *d, floor) >= *d
                }
            };
            if free {
                return Ok(Feasibility::Feasible {
                    index,
                    path,
                    examined,
                });
            }
        }
        Ok(Feasibility::Infeasible {
            reason: Infeasibility::EveryPathCollides,
            examined,
        })
    }

    /// The largest distance, up to `rule.distance`, that Alg. 1 under `rule` (no tube, no
    /// clearance) could require and still find `reference` feasible from the object at
    /// `object` (world frame): over the candidate paths, the best least distance of the
    /// object's centre from occupied cell centres. Feasible at distance d ⇔ margin ≥ d, so
    /// one call gives the verdict at every distance (`table1`'s curves).
    ///
    /// ```
    /// use push_planner::*;
    /// use push_mechanics::*;
    /// let contact = SideContact::new(&ObjectShape::square(0.09).unwrap(), 2,
    ///     &PusherGeometry::turtlebot3_burger(), 0.2).unwrap();
    /// let world = CollisionWorld::authors_arena();
    /// // A push along the corridor's centre line, the object 2 cm to its side.
    /// let start = Pose2::new(0.3, 0.5, 0.0).unwrap();
    /// let reference = ReferenceTrajectory::from_commands(start, &[Unicycle::new(0.05, 0.0); 100], 0.1, contact.model(), 2).unwrap();
    /// let checker = FeasibilityChecker::new(&contact, 0.47, FeasibilityConfig::default()).unwrap();
    /// let object = Pose2::new(0.3, 0.52, 0.0).unwrap();
    /// let rule = OccupiedCellRule::default();
    /// let margin = checker.occupied_cell_margin(&reference, object, &world, rule).unwrap();
    /// // The corridor's centres are 0.275 m from the walls' cells: closed at 0.4 m.
    /// assert!(margin < 0.275 && margin < rule.distance);
    /// let strict = FeasibilityConfig { rule: CollisionRule::OccupiedCells(rule), ..FeasibilityConfig::default() };
    /// let strict = FeasibilityChecker::new(&contact, 0.47, strict).unwrap();
    /// assert!(!strict.check(&reference, object, &world).unwrap().is_feasible());
    /// ```
    pub fn occupied_cell_margin(
        &self,
        reference: &ReferenceTrajectory,
        object: Pose2,
        world: &CollisionWorld,
        rule: OccupiedCellRule,
    ) -> Result<f64, Error> {
        let object = object.validated()?;
        let probe = FeasibilityConfig {
            rule: CollisionRule::OccupiedCells(rule),
            ..FeasibilityConfig::default()
        };
        probe.validate()?;
        let cells = world.occupied_cells(rule.resolution)?;
        let cap = rule.distance;
        let mut best = cells.distance_within(object.position(), cap);
        if best <= 0.0 {
            return Ok(0.0);
        }
        let robot = self.contact.robot_pose(object);
        let mut paths_best: f64 = 0.0;
        for (_, path) in self.candidates(reference, robot)? {
            paths_best = paths_best.max(self.cell_margin(&path, &cells, best, paths_best));
            if paths_best >= best {
                break;
            }
        }
        best = best.min(paths_best);
        Ok(best)
    }

    /// The candidate paths in Alg. 1's order: to each reference sample's robot pose from
    /// `robot`, starting `lookahead` past the nearest sample, forward to the end, then
    /// back to the start.
    fn candidates<'a>(
        &'a self,
        reference: &'a ReferenceTrajectory,
        robot: Pose2,
    ) -> Result<impl Iterator<Item = (usize, DubinsPath)> + 'a, Error> {
        let samples = reference.samples();
        let model = self.contact.model();
        let here = model.object_state(robot);
        let nearest = reference.nearest_index(here);
        let mut first = nearest;
        let mut along = 0.0;
        while first + 1 < samples.len() && along < self.config.lookahead {
            along += samples[first].state.distance(samples[first + 1].state);
            first += 1;
        }
        let radius = self.radius;
        Ok((first..samples.len())
            .chain((0..first).rev())
            .filter_map(move |index| {
                let goal = model.robot_pose(samples[index].state);
                // Poses are validated and the radius positive: a path always exists.
                DubinsPath::shortest(robot, goal, radius)
                    .ok()
                    .map(|path| (index, path))
            }))
    }

    /// The least distance (capped at `cap`) of the object's centre from occupied cell
    /// centres at `path`'s checked poses; once it falls to `floor` or below it is not
    /// refined (the caller needs no less). An oversized path is 0, as it is refused.
    fn cell_margin(&self, path: &DubinsPath, cells: &OccupiedCells, cap: f64, floor: f64) -> f64 {
        let step = self.config.sampling.step;
        let length = path.length();
        let n = (length / step).ceil();
        if n.is_nan() || n > MAX_PATH_CHECKS as f64 {
            return 0.0;
        }
        let model = self.contact.model();
        let mut least = cap;
        for i in 0..=n as usize {
            let s = (i as f64 * step).min(length);
            let centre = model.object_state(path.sample(s));
            least = least.min(cells.distance_within(centre.position(), least));
            if least <= floor {
                break;
            }
        }
        least
    }
}

/// Alg. 1 as one call: is `reference` reachable from the object at `object` (world frame)
/// in `world`, pushing `contact`'s side on paths of radius `radius`? See
/// [`FeasibilityChecker`] for repeated checks.
pub fn is_reference_feasible(
    reference: &ReferenceTrajectory,
    object: Pose2,
    contact: &SideContact,
    radius: f64,
    world: &CollisionWorld,
    config: FeasibilityConfig,
) -> Result<Feasibility, Error> {
    FeasibilityChecker::new(contact, radius, config)?.check(reference, object, world)
}
