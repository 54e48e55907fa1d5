//! A simulated robot stack over push-mechanics' quasi-static plant. Each backend (robot,
//! localization, obstacles) sits in its own file with its own tests.

mod localization;
mod obstacles;
mod robot;

use localization::SimLocalization;
use obstacles::SimObstacles;
use push_mechanics::Validate;
use robot::SimRobot;

use crate::{Localization, Obstacles, Robot};
use push_mechanics::{
    Actuator, ConvexPolygon, ModelMismatch, ObjectShape, PlantParams, Pose2, PusherGeometry,
    QuasiStaticPlant, Unicycle, Vector2,
};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

/// An external action on the object (the paper's "malicious actor"), at plant time `at` (s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Disturbance {
    /// Pick the object up and put it down at `pose` (world frame).
    Displace {
        /// When (s).
        at: f64,
        /// Where.
        pose: Pose2,
    },
    /// Push the object by hand at `velocity` (m/s, world frame) and `omega` (rad/s) for
    /// `duration` seconds.
    Shove {
        /// When (s).
        at: f64,
        /// How long (s).
        duration: f64,
        /// Linear velocity (m/s).
        velocity: [f64; 2],
        /// Turn rate (rad/s).
        omega: f64,
    },
    /// A new obstacle appears (a wall put down, a door closing): solid in the plant and
    /// known to the coordinator's `Obstacles` from then on. Refused by the plant (and then
    /// not put down) where it would overlap the robot or the object.
    Wall {
        /// When (s).
        at: f64,
        /// Its convex outline, world frame (m).
        vertices: Vec<[f64; 2]>,
    },
}

impl Disturbance {
    /// When it happens (s).
    pub fn time(&self) -> f64 {
        match self {
            Disturbance::Displace { at, .. }
            | Disturbance::Shove { at, .. }
            | Disturbance::Wall { at, .. } => *at,
        }
    }
}

/// A simulated world's make-up.
#[derive(Debug, Clone)]
pub struct SimConfig {
    /// The object.
    pub shape: ObjectShape,
    /// The robot.
    pub pusher: PusherGeometry,
    /// The plant's physics and noise (may differ from the models').
    pub plant: PlantParams,
    /// Map bounds `[x0, y0, x1, y1]`.
    pub bounds: [f64; 4],
    /// Obstacles (world frame).
    pub obstacles: Vec<ConvexPolygon>,
    /// Start poses (world frame).
    pub robot: Pose2,
    /// The object's start pose.
    pub object: Pose2,
    /// Scheduled disturbances.
    pub disturbances: Vec<Disturbance>,
    /// Seconds of localization dropout `(from, to)`, for testing the safety stop.
    pub dropouts: Vec<(f64, f64)>,
    /// How the robot and the object differ from the models: the actuation (delay, gains,
    /// slip) between the robot's commands and the plant, and the physics and noise applied
    /// on top of `plant` ([`ModelMismatch::ideal`] for none).
    pub mismatch: ModelMismatch,
}

impl Validate for SimConfig {
    type Error = push_mechanics::Error;
    /// The bounds, disturbances and dropouts: each finite and in order, each disturbance's
    /// outline a convex polygon (a bad scenario, not a miss later).
    fn validate(&self) -> Result<(), push_mechanics::Error> {
        use push_mechanics::Error;
        let [x0, y0, x1, y1] = self.bounds;
        for (what, v) in [
            ("sim bounds", x0),
            ("sim bounds", y0),
            ("sim bounds", x1),
            ("sim bounds", y1),
        ] {
            if !v.is_finite() {
                return Err(Error::NotFinite { what, value: v });
            }
        }
        if x0 >= x1 || y0 >= y1 {
            return Err(Error::EmptyRange {
                what: "sim bounds (x0 < x1, y0 < y1)",
                low: x0.max(y0),
                high: x1.min(y1),
            });
        }
        for d in &self.disturbances {
            let ok = match d {
                Disturbance::Displace { at, pose } => at.is_finite() && pose.is_finite(),
                Disturbance::Shove {
                    at,
                    duration,
                    velocity,
                    omega,
                } => [*at, *duration, velocity[0], velocity[1], *omega]
                    .iter()
                    .all(|v| v.is_finite()),
                // The outline is checked now: a bad polygon is a bad scenario, not a miss.
                Disturbance::Wall { at, vertices } => {
                    ConvexPolygon::new(vertices)?;
                    at.is_finite()
                }
            };
            // Not finite, a disturbance would never fall due: refused, not silently dropped.
            if !ok {
                return Err(Error::NotFinite {
                    what: "sim disturbance",
                    value: d.time(),
                });
            }
        }
        for &(from, to) in &self.dropouts {
            if !(from.is_finite() && to.is_finite() && from <= to) {
                return Err(Error::EmptyRange {
                    what: "sim dropout (finite, from ≤ to)",
                    low: from,
                    high: to,
                });
            }
        }
        Ok(())
    }
}

pub(crate) struct Inner {
    pub(crate) plant: QuasiStaticPlant,
    /// Commands on their way to the wheels.
    pub(crate) actuator: Actuator,
    pub(crate) pending: Vec<Disturbance>,
    pub(crate) dropouts: Vec<(f64, f64)>,
    pub(crate) measured: Option<(Pose2, Pose2, f64)>,
    pub(crate) collisions: usize,
    pub(crate) collision_log: Vec<(f64, Pose2, Pose2, bool)>,
    pub(crate) applied: Vec<(f64, Disturbance)>,
    /// The obstacles the world's `Obstacles` reports, and their version (bumped by walls).
    pub(crate) known: Vec<ConvexPolygon>,
    pub(crate) known_version: u64,
}

impl Inner {
    /// Steps the plant to time `until`, each stretch under the command the wheels then
    /// execute (a delayed command takes effect within a step).
    fn run_until(&mut self, until: f64) -> Result<(), push_mechanics::Error> {
        let mut outcomes = Vec::new();
        let result = self
            .actuator
            .drive(&mut self.plant, until, |o| outcomes.push(o));
        for o in outcomes {
            self.note(o);
        }
        result
    }

    fn note(&mut self, out: push_mechanics::StepOutcome) {
        for (hit, robot) in [(out.robot_collision, true), (out.object_collision, false)] {
            if hit.is_some() {
                self.collisions += 1;
                let (r, o) = (self.plant.robot(), self.plant.object());
                self.collision_log.push((self.plant.time(), r, o, robot));
            }
        }
    }
}

/// The world's state, shared by the world and its handles. A panic elsewhere cannot
/// corrupt it (every update is one assignment or one plant step), so a poisoned lock is
/// taken over rather than turned into a second panic.
fn lock(inner: &Mutex<Inner>) -> MutexGuard<'_, Inner> {
    inner.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The simulated world: advance it with [`SimWorld::advance`], give its [`SimHandles`] to
/// a [`Coordinator`](crate::Coordinator). One virtual clock (the plant's) drives all, so a
/// run is deterministic for a seed.
pub struct SimWorld {
    inner: Arc<Mutex<Inner>>,
    pusher: PusherGeometry,
    bounds: [f64; 4],
}

/// The three trait objects of a [`SimWorld`].
pub struct SimHandles {
    /// The robot.
    pub robot: Box<dyn Robot>,
    /// Motion capture (noisy, as configured).
    pub localization: Box<dyn Localization>,
    /// The obstacles.
    pub obstacles: Box<dyn Obstacles>,
}

impl SimWorld {
    /// Builds the plant with its obstacles.
    pub fn new(config: SimConfig) -> Result<Self, push_mechanics::Error> {
        config.validate()?;
        let params = config
            .mismatch
            .apply(config.plant, config.shape.limit_surface_c())?;
        let actuator = Actuator::new(config.mismatch, config.plant.seed)?;
        let mut plant = QuasiStaticPlant::new(
            config.shape,
            config.pusher.clone(),
            params,
            config.robot,
            config.object,
        )?;
        for o in &config.obstacles {
            let v: Vec<[f64; 2]> = o.vertices().iter().map(|p| [p.x, p.y]).collect();
            plant.add_obstacle(&v)?;
        }
        let mut pending = config.disturbances;
        pending.sort_by(|a, b| a.time().total_cmp(&b.time()));
        Ok(SimWorld {
            inner: Arc::new(Mutex::new(Inner {
                plant,
                actuator,
                pending,
                dropouts: config.dropouts,
                measured: None,
                collisions: 0,
                collision_log: Vec::new(),
                applied: Vec::new(),
                known: config.obstacles,
                known_version: 0,
            })),
            pusher: config.pusher,
            bounds: config.bounds,
        })
    }

    /// Handles for the coordinator, sharing this world.
    pub fn handles(&self) -> SimHandles {
        SimHandles {
            robot: Box::new(SimRobot {
                inner: self.inner.clone(),
                pusher: self.pusher.clone(),
            }),
            localization: Box::new(SimLocalization {
                inner: self.inner.clone(),
            }),
            obstacles: Box::new(SimObstacles {
                bounds: self.bounds,
                inner: self.inner.clone(),
            }),
        }
    }

    /// Advances the plant `dt` seconds under the last command, applying disturbances that
    /// fall due. Returns those that took effect: a displacement or a wall that would
    /// overlap the robot or an obstacle is not applied (the hand misses) and not returned.
    pub fn advance(&mut self, dt: f64) -> Result<Vec<Disturbance>, push_mechanics::Error> {
        let mut inner = lock(&self.inner);
        let end = inner.plant.time() + dt;
        let mut applied = Vec::new();
        while let Some(d) = inner.pending.first().cloned().filter(|d| d.time() < end) {
            inner.pending.remove(0);
            inner.run_until(d.time())?;
            let took_effect = match &d {
                Disturbance::Displace { pose, .. } => {
                    // An overlapping placement is refused by the plant: the hand misses.
                    inner.plant.displace_object(*pose).is_ok()
                }
                Disturbance::Shove {
                    at,
                    duration,
                    velocity,
                    omega,
                } => {
                    inner.plant.shove_object(
                        *at,
                        *duration,
                        Vector2::new(velocity[0], velocity[1]),
                        *omega,
                    )?;
                    true
                }
                Disturbance::Wall { vertices, .. } => {
                    // Overlapping the robot or the object, the wall cannot be put down.
                    let added = inner.plant.add_obstacle(vertices).is_ok();
                    if added {
                        if let Ok(polygon) = ConvexPolygon::new(vertices) {
                            inner.known.push(polygon);
                            inner.known_version += 1;
                        }
                    }
                    added
                }
            };
            if !took_effect {
                continue;
            }
            let t = inner.plant.time();
            inner.applied.push((t, d.clone()));
            applied.push(d);
        }
        inner.run_until(end)?;
        inner.measured = None;
        Ok(applied)
    }

    /// Plant time (s).
    pub fn time(&self) -> f64 {
        lock(&self.inner).plant.time()
    }
    /// A copy of the robot's actuation in its current state (commands on their way), to
    /// roll a what-if forward with the same mismatch ([`Actuator::drive`]).
    pub fn actuator(&self) -> Actuator {
        lock(&self.inner).actuator.clone()
    }
    /// A copy of the plant in its current (true) state, e.g. to roll a what-if forward.
    pub fn plant(&self) -> QuasiStaticPlant {
        lock(&self.inner).plant.clone()
    }
    /// True robot and object poses (world frame).
    pub fn true_poses(&self) -> (Pose2, Pose2) {
        let i = lock(&self.inner);
        (i.plant.robot(), i.plant.object())
    }
    /// Steps in which the robot or the object would have hit an obstacle.
    pub fn collisions(&self) -> usize {
        lock(&self.inner).collisions
    }
    /// Each refused move: time, robot and object poses, and whether the robot (or the
    /// object) would have hit.
    pub fn collision_log(&self) -> Vec<(f64, Pose2, Pose2, bool)> {
        lock(&self.inner).collision_log.clone()
    }
    /// The command the robot's wheels are executing (after the mismatch's delay, gains
    /// and slip).
    pub fn command(&self) -> Unicycle {
        let mut i = lock(&self.inner);
        let now = i.plant.time();
        i.actuator.executed(now)
    }
    /// Disturbances applied so far, with their times.
    pub fn applied_disturbances(&self) -> Vec<(f64, Disturbance)> {
        lock(&self.inner).applied.clone()
    }
}

#[cfg(test)]
pub(crate) mod tests;
