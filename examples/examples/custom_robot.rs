//! How to bring new hardware: implement `Robot` and `Localization` for a robot reached over
//! UDP, here a fake robot on loopback.
//!
//! The pieces, in the order you would write them for a real base:
//!
//! 1. **`UdpRobot`** (`Robot`): every command becomes one datagram `{"v":…,"omega":…}` to
//!    the base. Sending never blocks; a failed send is a `HardwareError::Disconnected`, which
//!    the coordinator turns into a stop and an error.
//! 2. **`UdpLocalization`** (`Localization`): a receiver thread keeps the latest
//!    `{"t":…,"robot":{…},"object":{…}}` datagram with the time it arrived. Readers get that
//!    pose and stamp; the coordinator stops the robot when it is older than its
//!    `max_pose_age` (0.5 s), so a lost link stops the robot within one tick, and it resumes
//!    by itself when datagrams come back ("reconnection" is simply the next datagram: UDP
//!    has no connection to re-open).
//! 3. **The base's own watchdog**: the fake robot stops if no command arrives for 0.3 s, as
//!    a real base should, so a dead coordinator cannot leave it driving.
//! 4. **The loop**: `Coordinator::step(now)` every 20 ms of the clock, here a monotonic clock
//!    scaled by `--time-scale` (default 10: the fake robot's physics runs ten times faster
//!    than real time, and the coordinator's clock with it).
//!
//! `cargo run --release -p push-examples --example custom_robot -- [--time-scale 10] [--drop-link-at 20]`
//! (`--drop-link-at T` silences the robot's pose datagrams for 1 s of task time at T, to
//! show the safety stop.)

use clap::Parser;
use push_coordinator::{
    Coordinator, CoordinatorConfig, CoordinatorEvent, HardwareError, Localization, Obstacles,
    PushingTask, Robot, Stamped,
};
use push_examples::cli::CustomRobotCli;
use push_examples::Scenario;
use push_mechanics::{
    ConvexPolygon, PlantParams, Pose2, PusherGeometry, QuasiStaticPlant, Unicycle,
};
use serde::{Deserialize, Serialize};
use std::net::{SocketAddr, UdpSocket};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

#[derive(Serialize, Deserialize)]
struct Command {
    v: f64,
    omega: f64,
}

#[derive(Serialize, Deserialize, Clone, Copy)]
struct Poses {
    t: f64,
    robot: Pose2,
    object: Pose2,
}

/// A clock running `scale` times faster than real time, shared by both sides.
#[derive(Clone, Copy)]
struct Clock {
    start: Instant,
    scale: f64,
}

impl Clock {
    fn now(&self) -> Duration {
        self.start.elapsed().mul_f64(self.scale)
    }
}

struct UdpRobot {
    socket: UdpSocket,
    base: SocketAddr,
    geometry: PusherGeometry,
}

impl Robot for UdpRobot {
    fn send_velocity(&mut self, u: Unicycle) -> Result<(), HardwareError> {
        let packet = serde_json::to_vec(&Command {
            v: u.v,
            omega: u.omega,
        })
        .map_err(|e| HardwareError::Other(e.to_string()))?;
        self.socket
            .send_to(&packet, self.base)
            .map(|_| ())
            .map_err(|e| HardwareError::Disconnected(e.to_string()))
    }
    fn stop(&mut self) -> Result<(), HardwareError> {
        self.send_velocity(Unicycle::STOP)
    }
    fn geometry(&self) -> PusherGeometry {
        self.geometry.clone()
    }
}

struct UdpLocalization {
    latest: Arc<Mutex<Option<(Duration, Poses)>>>,
}

impl UdpLocalization {
    /// Starts the receiver thread on `socket`.
    fn spawn(socket: UdpSocket, clock: Clock) -> Self {
        let latest = Arc::new(Mutex::new(None));
        let sink = latest.clone();
        std::thread::spawn(move || {
            let mut buf = [0u8; 1024];
            while let Ok((n, _)) = socket.recv_from(&mut buf) {
                if let Ok(p) = serde_json::from_slice::<Poses>(&buf[..n]) {
                    if let Ok(mut slot) = sink.lock() {
                        *slot = Some((clock.now(), p));
                    }
                }
            }
        });
        UdpLocalization { latest }
    }

    fn read(&self, robot: bool) -> Result<Stamped<Pose2>, HardwareError> {
        let slot = self
            .latest
            .lock()
            .map_err(|_| HardwareError::Other("receiver poisoned".into()))?;
        let (stamp, p) =
            slot.ok_or_else(|| HardwareError::NoData("no pose datagram yet".into()))?;
        Ok(Stamped {
            stamp,
            value: if robot { p.robot } else { p.object },
        })
    }
}

impl Localization for UdpLocalization {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        self.read(true)
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        self.read(false)
    }
}

struct Map(Vec<ConvexPolygon>, [f64; 4]);

impl Obstacles for Map {
    fn obstacles(&self) -> Vec<ConvexPolygon> {
        self.0.clone()
    }
    fn bounds(&self) -> [f64; 4] {
        self.1
    }
}

/// The fake robot: the plant, integrating received commands, sending poses at 50 Hz of its
/// clock, with a 0.3 s command watchdog.
fn fake_robot(
    socket: UdpSocket,
    reply_to: SocketAddr,
    clock: Clock,
    scenario: Scenario,
    drop_link: Option<f64>,
) {
    let (obstacles, _) = match scenario.obstacle_polygons() {
        Ok(o) => o,
        Err(_) => return,
    };
    let Ok(shape) = scenario.shape() else {
        return;
    };
    let pusher = scenario.pusher_geometry();
    let params = PlantParams {
        noise: scenario.noise,
        seed: scenario.seed,
        ..PlantParams::default()
    };
    let Ok(mut plant) =
        QuasiStaticPlant::new(shape, pusher, params, scenario.robot, scenario.object)
    else {
        return;
    };
    for o in &obstacles {
        let v: Vec<[f64; 2]> = o.vertices().iter().map(|p| [p.x, p.y]).collect();
        let _ = plant.add_obstacle(&v);
    }
    let _ = socket.set_nonblocking(true);
    let mut command = Unicycle::STOP;
    let mut last_command = 0.0;
    let mut buf = [0u8; 256];
    loop {
        let now = clock.now().as_secs_f64();
        while let Ok((n, _)) = socket.recv_from(&mut buf) {
            if let Ok(c) = serde_json::from_slice::<Command>(&buf[..n]) {
                command = Unicycle::new(c.v, c.omega);
                last_command = now;
            }
        }
        if now - last_command > 0.3 {
            command = Unicycle::STOP; // watchdog
        }
        let dt = now - plant.time();
        if dt > 0.0 && plant.step(dt, command).is_err() {
            return;
        }
        let silent = drop_link.is_some_and(|t| now >= t && now < t + 1.0);
        if !silent {
            let (robot, object) = plant.measure();
            if let Ok(packet) = serde_json::to_vec(&Poses {
                t: now,
                robot,
                object,
            }) {
                let _ = socket.send_to(&packet, reply_to);
            }
        }
        std::thread::sleep(Duration::from_secs_f64(0.02 / clock.scale));
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = CustomRobotCli::parse();
    let (scale, drop_link) = (cli.time_scale, cli.drop_link_at);
    let scenario = cli.scenario.load(None)?;
    let clock = Clock {
        start: Instant::now(),
        scale,
    };

    // The base and the coordinator's two sockets, all on loopback.
    let base = UdpSocket::bind("127.0.0.1:0")?;
    let commands = UdpSocket::bind("127.0.0.1:0")?;
    let poses = UdpSocket::bind("127.0.0.1:0")?;
    let (base_addr, poses_addr) = (base.local_addr()?, poses.local_addr()?);
    let fake = scenario.clone();
    std::thread::spawn(move || fake_robot(base, poses_addr, clock, fake, drop_link));

    let (obstacles, bounds) = scenario.obstacle_polygons()?;
    let task = PushingTask {
        shape: scenario.shape()?,
        target: scenario.target,
    };
    let mut coordinator = Coordinator::new(
        task,
        // On (scaled) real time: planning on a thread, as on hardware.
        CoordinatorConfig {
            planning: push_coordinator::PlanningMode::Background,
            ..scenario.coordinator_config()?
        },
        Box::new(UdpRobot {
            socket: commands,
            base: base_addr,
            geometry: scenario.pusher_geometry(),
        }),
        Box::new(UdpLocalization::spawn(poses, clock)),
        Box::new(Map(obstacles, bounds)),
    )?;
    let mut last_print = -1.0;
    loop {
        let now = clock.now();
        let report = coordinator.step(now)?;
        for e in &report.events {
            if matches!(
                e,
                CoordinatorEvent::SafetyStop { .. }
                    | CoordinatorEvent::Resumed
                    | CoordinatorEvent::PlanReady { .. }
            ) {
                println!("{:6.1} s  {}", now.as_secs_f64(), serde_json::to_string(e)?);
            }
        }
        if now.as_secs_f64() - last_print >= 5.0 {
            last_print = now.as_secs_f64();
            let (_, object) = coordinator.poses();
            println!(
                "{:6.1} s  {:<22} object at ({:.2}, {:.2})",
                now.as_secs_f64(),
                report.active,
                object.x,
                object.y
            );
        }
        if let Some(status) = coordinator.finished() {
            println!("{status} after {:.1} s of task time", now.as_secs_f64());
            return if status == bt_core::Status::Success {
                Ok(())
            } else {
                Err("the task failed".into())
            };
        }
        if now > Duration::from_secs(300) {
            return Err("time limit".into());
        }
        std::thread::sleep(Duration::from_secs_f64(0.02 / scale));
    }
}
