//! What a robot stack provides: a robot to command, poses to read, obstacles to avoid.
//!
//! All poses are in the world frame (the motion-capture frame in the paper), SI units,
//! headings in (−π, π]. Times are on the coordinator's clock (the `now` given to
//! [`Coordinator::step`](crate::Coordinator::step)): a ROS 2 node converts message stamps to
//! it, a simulator uses its own time.

use crate::HardwareError;
use push_mechanics::{ConvexPolygon, Pose2, PusherGeometry, Unicycle};
use std::time::Duration;

/// A differential-drive robot with a flat front bumper.
///
/// Implement this for new hardware: `send_velocity` forwards a unicycle command (v along the
/// heading in m/s, ω counter-clockwise in rad/s) to the base, `stop` brings it to rest. Both
/// must return quickly (queue the command, do not wait for motion).
pub trait Robot {
    /// Commands a velocity, held until the next command.
    fn send_velocity(&mut self, command: Unicycle) -> Result<(), HardwareError>;
    /// Stops the robot (v = 0, ω = 0).
    fn stop(&mut self) -> Result<(), HardwareError>;
    /// Its bumper, footprint and velocity limits.
    fn geometry(&self) -> &PusherGeometry;
}

/// A pose with the time it was measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stamped<T> {
    /// Measurement time on the coordinator's clock.
    pub stamp: Duration,
    /// The measurement.
    pub value: T,
}

/// Where the robot and the object are (world frame): motion capture, a localisation stack
/// or a simulator. Poses may be stale or missing; the coordinator stops the robot when they
/// are older than its `max_pose_age`.
pub trait Localization {
    /// The robot's axle-centre pose.
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError>;
    /// The object's pose at its centroid.
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError>;
}

/// The known obstacles (world frame), as convex polygons. The coordinator reads them once,
/// when it is built: obstacles that change during a task are not yet followed.
pub trait Obstacles {
    /// The current obstacle set.
    fn obstacles(&self) -> Vec<ConvexPolygon>;
    /// The map bounds `[x0, y0, x1, y1]` (world frame).
    fn bounds(&self) -> [f64; 4];
}
