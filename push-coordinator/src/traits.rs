//! What a robot stack provides: a robot to command, poses to read, obstacles to avoid.
//!
//! All poses are in the world frame (the motion-capture frame in the paper), SI units,
//! headings in (−π, π]. Times are on the coordinator's clock (the `now` given to
//! [`Coordinator::step`](crate::Coordinator::step)): a ROS 2 node converts message stamps to
//! it, a simulator uses its own time.
//!
//! All three are `Send`, so the coordinator that owns them can run on its own thread, a
//! ROS 2 executor thread or an async task. To keep a handle on your own hardware state
//! while the coordinator drives it, hand over an `Arc<Mutex<T>>`: each trait is
//! implemented for it (and for `Box<T>`). A poisoned mutex (a thread panicked while
//! holding it) refuses commands and poses, but a `stop` still goes through.

use crate::HardwareError;
use push_mechanics::{ConvexPolygon, Pose2, PusherGeometry, Unicycle};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::time::Duration;

/// A differential-drive robot with a flat front bumper.
///
/// Implement this for new hardware: `send_velocity` forwards a unicycle command (v along the
/// heading in m/s, ω counter-clockwise in rad/s) to the base, `stop` brings it to rest. Both
/// must return quickly (queue the command, do not wait for motion).
pub trait Robot: Send {
    /// Commands a velocity, held until the next command.
    fn send_velocity(&mut self, command: Unicycle) -> Result<(), HardwareError>;
    /// Stops the robot (v = 0, ω = 0).
    fn stop(&mut self) -> Result<(), HardwareError>;
    /// Its bumper, footprint and velocity limits; read once, when the coordinator is built.
    fn geometry(&self) -> PusherGeometry;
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
pub trait Localization: Send {
    /// The robot's axle-centre pose.
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError>;
    /// The object's pose at its centroid.
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError>;
}

/// The known obstacles (world frame), as convex polygons. The coordinator reads them when
/// it is built and again whenever [`Obstacles::version`] changes (it asks at every tick).
pub trait Obstacles: Send {
    /// The current obstacle set.
    fn obstacles(&self) -> Vec<ConvexPolygon>;
    /// The map bounds `[x0, y0, x1, y1]` (world frame).
    fn bounds(&self) -> [f64; 4];
    /// A number that changes whenever `obstacles` or `bounds` would answer differently (a
    /// map server's update counter). Asked at every tick, so it must be cheap. The
    /// default, a constant, is a map that never changes.
    fn version(&self) -> u64 {
        0
    }
}

impl<R: Robot + ?Sized> Robot for Box<R> {
    fn send_velocity(&mut self, command: Unicycle) -> Result<(), HardwareError> {
        (**self).send_velocity(command)
    }
    fn stop(&mut self) -> Result<(), HardwareError> {
        (**self).stop()
    }
    fn geometry(&self) -> PusherGeometry {
        (**self).geometry()
    }
}

impl<L: Localization + ?Sized> Localization for Box<L> {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        (**self).robot_pose()
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        (**self).object_pose()
    }
}

impl<O: Obstacles + ?Sized> Obstacles for Box<O> {
    fn obstacles(&self) -> Vec<ConvexPolygon> {
        (**self).obstacles()
    }
    fn bounds(&self) -> [f64; 4] {
        (**self).bounds()
    }
    fn version(&self) -> u64 {
        (**self).version()
    }
}

fn locked<'a, T: ?Sized>(m: &'a Mutex<T>, what: &str) -> Result<MutexGuard<'a, T>, HardwareError> {
    m.lock()
        .map_err(|_| HardwareError::Other(format!("{what} mutex poisoned by a panicked thread")))
}

impl<R: Robot + ?Sized> Robot for Arc<Mutex<R>> {
    fn send_velocity(&mut self, command: Unicycle) -> Result<(), HardwareError> {
        locked(self, "robot")?.send_velocity(command)
    }
    fn stop(&mut self) -> Result<(), HardwareError> {
        // A stop matters most when something has gone wrong: a poisoned lock does not block it.
        self.lock().unwrap_or_else(PoisonError::into_inner).stop()
    }
    fn geometry(&self) -> PusherGeometry {
        self.lock()
            .unwrap_or_else(PoisonError::into_inner)
            .geometry()
    }
}

impl<L: Localization + ?Sized> Localization for Arc<Mutex<L>> {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        locked(self, "localization")?.robot_pose()
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        locked(self, "localization")?.object_pose()
    }
}

impl<O: Obstacles + ?Sized> Obstacles for Arc<Mutex<O>> {
    fn obstacles(&self) -> Vec<ConvexPolygon> {
        self.lock()
            .unwrap_or_else(PoisonError::into_inner)
            .obstacles()
    }
    fn bounds(&self) -> [f64; 4] {
        self.lock().unwrap_or_else(PoisonError::into_inner).bounds()
    }
    fn version(&self) -> u64 {
        self.lock()
            .unwrap_or_else(PoisonError::into_inner)
            .version()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Base(Vec<Unicycle>);
    impl Robot for Base {
        fn send_velocity(&mut self, u: Unicycle) -> Result<(), HardwareError> {
            self.0.push(u);
            Ok(())
        }
        fn stop(&mut self) -> Result<(), HardwareError> {
            self.send_velocity(Unicycle::STOP)
        }
        fn geometry(&self) -> PusherGeometry {
            PusherGeometry::turtlebot3_burger()
        }
    }

    #[test]
    fn a_shared_base_is_driven_through_its_mutex_and_still_stops_when_poisoned() {
        let base = Arc::new(Mutex::new(Base(vec![])));
        let mut handle: Box<dyn Robot> = Box::new(base.clone());
        handle.send_velocity(Unicycle::new(0.1, 0.0)).unwrap();
        assert_eq!(base.lock().unwrap().0, [Unicycle::new(0.1, 0.0)]);

        let poisoner = base.clone();
        let _ = std::thread::spawn(move || {
            let _guard = poisoner.lock().unwrap();
            panic!("a driver thread dies holding the lock");
        })
        .join();
        assert!(base.is_poisoned());
        let refused = handle.send_velocity(Unicycle::new(0.2, 0.0));
        assert!(matches!(refused, Err(HardwareError::Other(m)) if m.contains("poisoned")));
        handle.stop().unwrap();
        assert_eq!(handle.geometry().bumper_x(), 0.035);
        let sent = base
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .0
            .clone();
        assert_eq!(sent, [Unicycle::new(0.1, 0.0), Unicycle::STOP]);
    }
}
