//! The episode driver: a scenario run in its simulated world to a verdict or its time
//! limit.

use super::Scenario;
use crate::{
    Coordinator, CoordinatorEvent, Error, PushingTask, RunLog, RunRecord, SimConfig, SimWorld,
    StepReport,
};
use push_mechanics::{PlantParams, Pose2};
use push_planner::CollisionWorld;
use std::time::Duration;

/// How an episode ended.
#[derive(Debug)]
pub struct Episode {
    /// The object reached the target.
    pub success: bool,
    /// Why it ended.
    pub reason: String,
    /// Simulated time (s).
    pub time: f64,
    /// Obstacle collisions the plant refused.
    pub collisions: usize,
    /// Each refused move: time, robot and object poses, robot (true) or object.
    pub collision_log: Vec<(f64, Pose2, Pose2, bool)>,
    /// The run's record.
    pub log: RunLog,
    /// The collision world (for pictures).
    pub world: CollisionWorld,
    /// The object's true pose at the end (world frame), not the measured one.
    pub final_object: Pose2,
}

impl Scenario {
    /// Runs the scenario to the end; `progress` is called every simulated second.
    pub fn run(&self, progress: impl FnMut(f64, &str, f64)) -> Result<Episode, Error> {
        self.run_with(progress, |_, _, _, _| {})
    }

    /// The simulated world and the coordinator for this scenario, before the first step.
    pub fn build(&self) -> Result<(SimWorld, Coordinator), Error> {
        let shape = self.shape()?;
        let pusher = self.pusher_geometry();
        let (obstacles, bounds) = self.obstacle_polygons()?;
        let plant = PlantParams {
            mu_contact: self.plant_mu_contact,
            mu_ground: self.plant_mu_ground,
            noise: self.noise,
            seed: self.seed,
            ..PlantParams::default()
        };
        let sim = SimWorld::new(SimConfig {
            shape: shape.clone(),
            pusher,
            plant,
            bounds,
            obstacles,
            robot: self.robot,
            object: self.object,
            disturbances: self.disturbances.clone(),
            dropouts: self.dropouts.clone(),
            mismatch: self.mismatch.resolve()?,
        })?;
        let target = self.target;
        let h = sim.handles();
        let coordinator = Coordinator::new(
            PushingTask { shape, target },
            self.coordinator_config()?,
            h.robot,
            h.localization,
            h.obstacles,
        )?;
        Ok((sim, coordinator))
    }

    /// [`Scenario::run`], calling `hook` after every tree tick with the time, the coordinator,
    /// the simulated world and the tick's events (for studies that look over its shoulder).
    pub fn run_with(
        &self,
        progress: impl FnMut(f64, &str, f64),
        hook: impl FnMut(f64, &Coordinator, &SimWorld, &[CoordinatorEvent]),
    ) -> Result<Episode, Error> {
        self.run_with_steps(progress, hook, |_, _, _| Ok(()))
    }

    /// [`Scenario::run_with`], also calling `each_step` after every coordinator step with
    /// its task time and report (a recorder's hook, e.g. [`RosBag::record`](crate::RosBag::record));
    /// an error from it ends the run with that error.
    pub fn run_with_steps(
        &self,
        mut progress: impl FnMut(f64, &str, f64),
        mut hook: impl FnMut(f64, &Coordinator, &SimWorld, &[CoordinatorEvent]),
        mut each_step: impl FnMut(Duration, &Coordinator, &StepReport) -> Result<(), Error>,
    ) -> Result<Episode, Error> {
        let (mut sim, mut coordinator) = self.build()?;
        let tolerance = self.coordinator_config()?.target_tolerance.distance;
        let goal = self.target.position();
        let mut log = RunLog {
            target: Some((goal, tolerance)),
            ..RunLog::default()
        };
        let dt = 0.1;
        let mut step = 0u64;
        let mut pending_events: Vec<CoordinatorEvent> = Vec::new();
        loop {
            let t = step as f64 * dt;
            let now = Duration::from_secs_f64(t);
            let report = coordinator.step(now)?;
            each_step(now, &coordinator, &report)?;
            pending_events.extend(report.events);
            if log.plans.last().map(|p| p.0) != Some(coordinator.plan_version()) {
                if let Some(plan) = coordinator.plan() {
                    log.plans.push((coordinator.plan_version(), plan.clone()));
                }
            }
            if let Some(status) = report.status {
                hook(t, &coordinator, &sim, &pending_events);
                let (robot, object) = coordinator.poses();
                let u = sim.command();
                log.records.push(RunRecord {
                    t,
                    status: status.as_str().to_string(),
                    active: report.active.to_string(),
                    command: [u.v, u.omega],
                    plan_version: coordinator.plan_version(),
                    action: coordinator.action(),
                    contact: coordinator.in_proper_contact(),
                    robot,
                    object,
                    events: std::mem::take(&mut pending_events),
                });
            }
            if step.is_multiple_of(10) {
                let (_, object) = sim.true_poses();
                progress(t, report.active, (object.position() - goal).norm());
            }
            if let Some((success, reason)) = self.verdict(&coordinator, &log, t) {
                return Ok(Episode {
                    success,
                    reason,
                    time: t,
                    collisions: sim.collisions(),
                    collision_log: sim.collision_log(),
                    log,
                    world: coordinator.world().clone(),
                    final_object: sim.true_poses().1,
                });
            }
            for _ in sim.advance(dt)? {
                let (_, object) = sim.true_poses();
                log.disturbances.push((sim.time(), object));
            }
            step += 1;
        }
    }

    /// How the episode ended at `t`, if it did: success, or why not.
    fn verdict(&self, coordinator: &Coordinator, log: &RunLog, t: f64) -> Option<(bool, String)> {
        match coordinator.finished() {
            Some(bt_core::Status::Success) => Some((true, "object at target".to_string())),
            Some(_) => Some((
                false,
                log.events()
                    .iter()
                    .rev()
                    .find_map(|(_, e)| match e {
                        CoordinatorEvent::TaskFailed { leaf: "", reason } => Some(reason.clone()),
                        CoordinatorEvent::TaskFailed { leaf, reason } => {
                            Some(format!("{leaf}: {reason}"))
                        }
                        _ => None,
                    })
                    .unwrap_or_else(|| "the tree failed".into()),
            )),
            None if t > self.time_limit => Some((
                false,
                format!("time limit of {} s reached", self.time_limit),
            )),
            None => None,
        }
    }
}
