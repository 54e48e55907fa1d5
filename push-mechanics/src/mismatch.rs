//! Model mismatch: how a simulated robot and object differ from the models the planner
//! and the MPC use, as a real robot does. Actuation (a delay, gain errors on v and ω,
//! wheel slip) is applied by an [`Actuator`] between the commands sent and the plant;
//! physics (both frictions, the limit-surface constant) by scaling the plant's
//! parameters; measurement noise replaces the motion capture's.

use crate::error::{at_most, non_negative, positive};
use crate::settings::Validate;
use crate::{Error, PlantParams, PoseNoise, QuasiStaticPlant, SplitMix64, StepOutcome, Unicycle};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Longest actuation delay accepted (s).
pub const MAX_DELAY: f64 = 2.0;

/// How the simulated robot and object differ from the models (see the module docs).
/// Named profiles: [`ModelMismatch::ideal`] (none) and [`ModelMismatch::paper`] (a guess at
/// the authors' TurtleBot3 and box, documented there).
///
/// In a scenario file: `"mismatch": "paper"`, or the fields below.
///
/// ```
/// use push_mechanics::{ModelMismatch, PlantParams, Validate};
/// let paper = ModelMismatch::paper();
/// let plant = paper.apply(PlantParams::default(), 0.0287)?;
/// assert!((plant.mu_contact - 0.25).abs() < 1e-12);
/// assert!(ModelMismatch { v_gain: -1.0, ..ModelMismatch::ideal() }.validated().is_err());
/// # Ok::<(), push_mechanics::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelMismatch {
    /// Time from a command being sent to the wheels following it (s).
    pub delay: f64,
    /// Executed v / commanded v.
    pub v_gain: f64,
    /// Executed ω / commanded ω.
    pub omega_gain: f64,
    /// Wheel slip: each command's v and ω are further scaled by 1 + N(0, σ²) (clamped to
    /// ±3σ), drawn per command, as unequal slip of the two wheels would.
    pub wheel_slip: f64,
    /// Plant μ_c / model μ_c.
    pub mu_contact_factor: f64,
    /// Plant μ_g / model μ_g (scales the force, not the kinematics, of quasi-static pushing).
    pub mu_ground_factor: f64,
    /// Plant limit-surface constant c / the shape's (uniform pressure).
    pub limit_surface_factor: f64,
    /// Motion-capture noise, replacing the scenario's when set.
    pub noise: Option<PoseNoise>,
}

impl Default for ModelMismatch {
    fn default() -> Self {
        ModelMismatch::ideal()
    }
}

impl ModelMismatch {
    /// No mismatch: the plant is the models' (the noise is the scenario's).
    pub fn ideal() -> Self {
        ModelMismatch {
            delay: 0.0,
            v_gain: 1.0,
            omega_gain: 1.0,
            wheel_slip: 0.0,
            mu_contact_factor: 1.0,
            mu_ground_factor: 1.0,
            limit_surface_factor: 1.0,
            noise: None,
        }
    }

    /// A documented guess at the authors' real robot, as no figure of theirs gives it:
    ///
    /// * **0.15 s delay**: a TurtleBot3 takes `cmd_vel` over ROS 2 and a serial link to its
    ///   OpenCR board, which ramps the Dynamixel wheel speeds; 0.1–0.2 s from command to
    ///   motion is what such stacks show, and the middle is taken.
    /// * **v gain 0.9, ω gain 0.85**: the wheels lose speed under the load of the box and
    ///   turn less than commanded on a smooth floor (differential drives under-rotate more
    ///   than they under-translate, hence the lower ω gain); 10–20 % is the range given.
    /// * **wheel slip σ 0.05** per command.
    /// * **μ_c × 1.25, μ_g × 1.0, c × 1.1**: the paper estimates μ_c = 0.2 but a bumper's
    ///   friction varies along it and with wear; the floor friction scales forces only; a
    ///   real box's pressure is not uniform (a slightly larger c).
    /// * **2.5 mm / 0.025 rad noise**: motion capture of a 9 cm box with few markers, with
    ///   the delay of the tracking pipeline folded into the pose's scatter.
    pub fn paper() -> Self {
        ModelMismatch {
            delay: 0.15,
            v_gain: 0.9,
            omega_gain: 0.85,
            wheel_slip: 0.05,
            mu_contact_factor: 1.25,
            mu_ground_factor: 1.0,
            limit_surface_factor: 1.1,
            noise: Some(PoseNoise {
                position: 0.0025,
                heading: 0.025,
            }),
        }
    }

    /// A profile by name: `ideal` or `paper`.
    pub fn named(name: &str) -> Option<Self> {
        match name {
            "ideal" => Some(ModelMismatch::ideal()),
            "paper" => Some(ModelMismatch::paper()),
            _ => None,
        }
    }

    /// Every field between no mismatch (0) and this profile (1), or beyond it (2: twice its
    /// departure from ideal), for sensitivity studies. The profile's noise scales too, so
    /// level 0 is a noise-free, ideal robot (unlike [`ModelMismatch::ideal`], which keeps
    /// the scenario's noise).
    pub fn scaled(&self, level: f64) -> Result<Self, Error> {
        let level = at_most(
            "mismatch level",
            non_negative("mismatch level", level)?,
            10.0,
        )?;
        let lerp = |ideal: f64, v: f64| ideal + level * (v - ideal);
        ModelMismatch {
            delay: lerp(0.0, self.delay),
            v_gain: lerp(1.0, self.v_gain),
            omega_gain: lerp(1.0, self.omega_gain),
            wheel_slip: lerp(0.0, self.wheel_slip),
            mu_contact_factor: lerp(1.0, self.mu_contact_factor),
            mu_ground_factor: lerp(1.0, self.mu_ground_factor),
            limit_surface_factor: lerp(1.0, self.limit_surface_factor),
            noise: self.noise.map(|n| PoseNoise {
                position: level * n.position,
                heading: level * n.heading,
            }),
        }
        .validated()
    }

    /// The plant's parameters under this mismatch: frictions and limit surface scaled
    /// (`shape_c`: the shape's own limit-surface constant, used when the plant has none),
    /// the noise replaced when set.
    pub fn apply(&self, plant: PlantParams, shape_c: f64) -> Result<PlantParams, Error> {
        let m = self.validated()?;
        PlantParams {
            mu_contact: plant.mu_contact * m.mu_contact_factor,
            mu_ground: plant.mu_ground * m.mu_ground_factor,
            limit_surface_c: if m.limit_surface_factor == 1.0 {
                plant.limit_surface_c
            } else {
                Some(plant.limit_surface_c.unwrap_or(shape_c) * m.limit_surface_factor)
            },
            noise: m.noise.unwrap_or(plant.noise),
            ..plant
        }
        .validated()
    }
}

/// The robot's actuation under a [`ModelMismatch`]: commands take effect `delay` after
/// they are sent, scaled by the gains and by a slip drawn per command. Deterministic for a
/// seed.
///
/// ```
/// use push_mechanics::{Actuator, ModelMismatch, Unicycle};
/// let mut a = Actuator::new(ModelMismatch { delay: 0.2, v_gain: 0.5, ..ModelMismatch::ideal() }, 7)?;
/// a.command(0.0, Unicycle::new(0.2, 0.0));
/// assert_eq!(a.next_change(), Some(0.2));
/// assert_eq!(a.executed(0.1), Unicycle::STOP);       // not yet
/// assert_eq!(a.executed(0.2).v, 0.1);                // then at half the speed
/// # Ok::<(), push_mechanics::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Actuator {
    mismatch: ModelMismatch,
    queue: VecDeque<(f64, Unicycle)>,
    executing: Unicycle,
    rng: SplitMix64,
}

/// Most commands waiting out the delay (a 100 Hz sender fills 2 s with 200).
const MAX_QUEUED: usize = 1024;

impl Actuator {
    /// An actuator at rest.
    pub fn new(mismatch: ModelMismatch, seed: u64) -> Result<Self, Error> {
        Ok(Actuator {
            mismatch: mismatch.validated()?,
            queue: VecDeque::new(),
            executing: Unicycle::STOP,
            rng: SplitMix64::new(seed ^ 0x6163_7475_6174_6f72),
        })
    }

    /// A command sent at time `now` (s); it takes effect at `now + delay`. Of more than
    /// 1,024 commands waiting out the delay, the oldest is dropped (memory stays bounded).
    pub fn command(&mut self, now: f64, u: Unicycle) {
        let slip = |rng: &mut SplitMix64, sigma: f64| {
            1.0 + (sigma * rng.gaussian()).clamp(-3.0 * sigma, 3.0 * sigma)
        };
        let (sv, sw) = (
            slip(&mut self.rng, self.mismatch.wheel_slip),
            slip(&mut self.rng, self.mismatch.wheel_slip),
        );
        let executed = Unicycle::new(
            u.v * self.mismatch.v_gain * sv,
            u.omega * self.mismatch.omega_gain * sw,
        );
        if self.queue.len() == MAX_QUEUED {
            self.queue.pop_front();
        }
        self.queue.push_back((now + self.mismatch.delay, executed));
    }

    /// When the executed command next changes (s), if a command is waiting.
    pub fn next_change(&self) -> Option<f64> {
        self.queue.front().map(|&(t, _)| t)
    }

    /// Steps `plant` to time `until` (s), each stretch under the command the wheels then
    /// execute: a delayed command takes effect within the step. `each` sees every
    /// stretch's outcome.
    pub fn drive(
        &mut self,
        plant: &mut QuasiStaticPlant,
        until: f64,
        mut each: impl FnMut(StepOutcome),
    ) -> Result<(), Error> {
        loop {
            let now = plant.time();
            if until - now <= 1e-12 {
                return Ok(());
            }
            let u = self.executed(now);
            let stop = self
                .next_change()
                .filter(|&t| t > now + 1e-12 && t < until)
                .unwrap_or(until);
            each(plant.step(stop - now, u)?);
        }
    }

    /// The command the wheels execute at time `now` (commands due by then take effect).
    pub fn executed(&mut self, now: f64) -> Unicycle {
        while let Some(&(t, u)) = self.queue.front() {
            if t > now + 1e-12 {
                break;
            }
            self.executing = u;
            self.queue.pop_front();
        }
        self.executing
    }
}

impl Validate for ModelMismatch {
    type Error = Error;
    /// Checks every field.
    fn validate(&self) -> Result<(), Error> {
        at_most(
            "mismatch delay",
            non_negative("mismatch delay", self.delay)?,
            MAX_DELAY,
        )?;
        for (what, gain) in [
            ("mismatch v_gain", self.v_gain),
            ("mismatch omega_gain", self.omega_gain),
            ("mismatch mu_contact_factor", self.mu_contact_factor),
            ("mismatch mu_ground_factor", self.mu_ground_factor),
            ("mismatch limit_surface_factor", self.limit_surface_factor),
        ] {
            at_most(what, positive(what, gain)?, 10.0)?;
        }
        at_most(
            "mismatch wheel_slip",
            non_negative("mismatch wheel_slip", self.wheel_slip)?,
            0.3,
        )?;
        if let Some(n) = self.noise {
            at_most(
                "mismatch noise position",
                non_negative("mismatch noise position", n.position)?,
                1.0,
            )?;
            at_most(
                "mismatch noise heading",
                non_negative("mismatch noise heading", n.heading)?,
                1.0,
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ideal_changes_nothing() {
        let plant = PlantParams::default();
        assert_eq!(ModelMismatch::ideal().apply(plant, 0.03).unwrap(), plant);
        let mut a = Actuator::new(ModelMismatch::ideal(), 1).unwrap();
        a.command(1.0, Unicycle::new(0.1, -0.3));
        assert_eq!(a.executed(1.0), Unicycle::new(0.1, -0.3));
    }

    #[test]
    fn commands_wait_out_the_delay_in_order() {
        let m = ModelMismatch {
            delay: 0.15,
            ..ModelMismatch::ideal()
        };
        let mut a = Actuator::new(m, 1).unwrap();
        a.command(0.0, Unicycle::new(0.1, 0.0));
        a.command(0.1, Unicycle::new(0.2, 0.0));
        assert_eq!(a.executed(0.14), Unicycle::STOP);
        assert_eq!(a.executed(0.15).v, 0.1);
        assert_eq!(a.next_change(), Some(0.25));
        assert_eq!(a.executed(0.3).v, 0.2);
        assert_eq!(a.next_change(), None);
    }

    #[test]
    fn slip_is_seeded_and_bounded() {
        let m = ModelMismatch {
            wheel_slip: 0.1,
            ..ModelMismatch::ideal()
        };
        let run = |seed| {
            let mut a = Actuator::new(m, seed).unwrap();
            (0..200)
                .map(|k| {
                    a.command(k as f64, Unicycle::new(0.1, 0.1));
                    a.executed(k as f64)
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(run(3), run(3));
        assert_ne!(run(3), run(4));
        assert!(run(3).iter().all(|u| (u.v - 0.1).abs() <= 0.03 + 1e-12));
        let mean = run(5).iter().map(|u| u.omega).sum::<f64>() / 200.0;
        assert!((mean - 0.1).abs() < 0.003, "{mean}");
    }

    #[test]
    fn bad_profiles_are_refused() {
        for m in [
            ModelMismatch {
                delay: -0.1,
                ..ModelMismatch::ideal()
            },
            ModelMismatch {
                delay: f64::NAN,
                ..ModelMismatch::ideal()
            },
            ModelMismatch {
                delay: 10.0,
                ..ModelMismatch::ideal()
            },
            ModelMismatch {
                omega_gain: 0.0,
                ..ModelMismatch::ideal()
            },
            ModelMismatch {
                wheel_slip: 2.0,
                ..ModelMismatch::ideal()
            },
            ModelMismatch {
                mu_contact_factor: f64::INFINITY,
                ..ModelMismatch::ideal()
            },
            ModelMismatch {
                noise: Some(PoseNoise {
                    position: -1.0,
                    heading: 0.0,
                }),
                ..ModelMismatch::ideal()
            },
        ] {
            assert!(m.validated().is_err(), "{m:?}");
        }
        assert!(ModelMismatch::paper().scaled(-1.0).is_err());
    }

    #[test]
    fn levels_interpolate_from_ideal() {
        let p = ModelMismatch::paper();
        assert_eq!(p.scaled(0.0).unwrap().delay, 0.0);
        assert_eq!(p.scaled(1.0).unwrap(), p);
        let twice = p.scaled(2.0).unwrap();
        assert!((twice.delay - 0.3).abs() < 1e-12 && (twice.v_gain - 0.8).abs() < 1e-12);
        assert_eq!(ModelMismatch::named("paper"), Some(p));
        assert_eq!(ModelMismatch::named("real"), None);
        let json = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<ModelMismatch>(&json).unwrap(), p);
        assert!(serde_json::from_str::<ModelMismatch>(r#"{"delai": 0.1}"#).is_err());
    }
}
