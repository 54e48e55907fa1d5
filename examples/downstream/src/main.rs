//! A downstream robot stack: one base type holds the hardware state (here a simulated
//! plant standing in for a driver), implements `Robot`, `Localization` and `Obstacles`,
//! and is shared as an `Arc<Mutex<_>>` between the coordinator, which runs on its own
//! thread, and this thread, which keeps a handle on the base to advance its physics and
//! watch it.
//!
//! The task (robot, box, arena, target, settings) is read from `task.yaml`, written by
//! hand, through push-coordinator's scenario format.
//!
//! The two threads run in lockstep on virtual time (a channel per direction), so the run
//! is the same on any machine; on hardware, the coordinator's thread would read a
//! monotonic clock and the driver would run by itself.

use push_coordinator::{
    ConvexPolygon, Coordinator, HardwareError, Localization, Obstacles, PlantParams, Pose2,
    PusherGeometry, PushingTask, QuasiStaticPlant, Robot, Scenario, Stamped, Status, Unicycle,
};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// The hardware state a driver would hold: the last command and what the sensors see.
struct Base {
    plant: QuasiStaticPlant,
    command: Unicycle,
    obstacles: Vec<ConvexPolygon>,
    bounds: [f64; 4],
}

impl Robot for Base {
    fn send_velocity(&mut self, command: Unicycle) -> Result<(), HardwareError> {
        self.command = command;
        Ok(())
    }
    fn stop(&mut self) -> Result<(), HardwareError> {
        self.command = Unicycle::STOP;
        Ok(())
    }
    fn geometry(&self) -> PusherGeometry {
        self.plant.pusher().clone()
    }
}

impl Localization for Base {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        Ok(self.stamped(self.plant.robot()))
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        Ok(self.stamped(self.plant.object()))
    }
}

impl Obstacles for Base {
    fn obstacles(&self) -> Vec<ConvexPolygon> {
        self.obstacles.clone()
    }
    fn bounds(&self) -> [f64; 4] {
        self.bounds
    }
}

impl Base {
    fn stamped(&self, value: Pose2) -> Stamped<Pose2> {
        Stamped {
            stamp: Duration::from_secs_f64(self.plant.time()),
            value,
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scenario = Scenario::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/task.yaml"))?;
    let shape = scenario.shape()?;
    let (obstacles, bounds) = scenario.obstacle_polygons()?;
    let mut plant = QuasiStaticPlant::new(
        shape.clone(),
        scenario.pusher_geometry(),
        PlantParams::default(),
        scenario.robot,
        scenario.object,
    )?;
    for o in &obstacles {
        let v: Vec<[f64; 2]> = o.vertices().iter().map(|p| [p.x, p.y]).collect();
        plant.add_obstacle(&v)?;
    }
    let base = Arc::new(Mutex::new(Base {
        plant,
        command: Unicycle::STOP,
        obstacles,
        bounds,
    }));

    let target = scenario.target;
    let task = PushingTask { shape, target };
    // Deterministic planning: the scenario's settings, as in simulation.
    let config = scenario.coordinator_config()?;
    // Three clones of one handle: the blanket impls make each an `Arc<Mutex<Base>>` robot,
    // localization and obstacle source.
    let mut coordinator = Coordinator::new(
        task,
        config,
        Box::new(base.clone()),
        Box::new(base.clone()),
        Box::new(base.clone()),
    )?;

    let (to_coordinator, clock) = mpsc::channel::<Duration>();
    let (to_driver, reports) = mpsc::channel::<Result<Option<Status>, String>>();
    let worker = std::thread::spawn(move || {
        for now in clock {
            let report = coordinator.step(now).map_err(|e| e.to_string());
            let done = matches!(report, Err(_)) || coordinator.finished().is_some();
            let _ = to_driver.send(report.map(|_| coordinator.finished()));
            if done {
                break;
            }
        }
    });

    let dt = 0.01;
    let mut outcome = None;
    for k in 0..(180.0 / dt) as u64 {
        to_coordinator.send(Duration::from_millis(10 * k))?;
        match reports.recv()? {
            Ok(None) => {}
            Ok(Some(status)) => {
                outcome = Some(status);
                break;
            }
            Err(e) => return Err(format!("coordinator failed: {e}").into()),
        }
        let mut b = base.lock().map_err(|_| "base poisoned")?;
        let u = b.command;
        b.plant.step(dt, u)?;
    }
    drop(to_coordinator);
    worker.join().map_err(|_| "coordinator thread panicked")?;

    let b = base.lock().map_err(|_| "base poisoned")?;
    let object = b.plant.object();
    let miss = (object.position() - target.position()).norm();
    println!(
        "outcome {outcome:?} at t = {:.1} s: object at ({:.3}, {:.3}), {:.3} m from the target",
        b.plant.time(),
        object.x,
        object.y,
        miss
    );
    if outcome != Some(Status::Success) || miss > 0.10 {
        return Err("the box did not reach the target".into());
    }
    Ok(())
}
