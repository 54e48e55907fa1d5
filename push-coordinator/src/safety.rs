//! Safety as wrappers around any robot stack: [`SafeRobot`] around a [`Robot`],
//! [`PoseGuard`] around a [`Localization`], and [`SafetyCause`], the reason a stop names.
//!
//! The coordinator wraps whatever it is given in both, so no stop can be bypassed by a
//! driver: a command that is not finite is never sent, one beyond the base's limits is
//! clamped, a failing `send_velocity` is followed by an attempt to `stop()`, and a pose that
//! is missing, not finite, too old, or stamped in the future is never acted on.
//!
//! ```
//! use push_coordinator::{HardwareError, PoseGuard, Robot, SafeRobot, SafetyCause, Stamped, Localization};
//! use push_mechanics::{Pose2, PusherGeometry, Unicycle};
//! use std::time::Duration;
//!
//! struct Base(PusherGeometry, Vec<Unicycle>);
//! impl Robot for Base {
//!     fn send_velocity(&mut self, u: Unicycle) -> Result<(), HardwareError> { self.1.push(u); Ok(()) }
//!     fn stop(&mut self) -> Result<(), HardwareError> { self.send_velocity(Unicycle::STOP) }
//!     fn geometry(&self) -> PusherGeometry { self.0.clone() }
//! }
//! let mut base = SafeRobot::new(Base(PusherGeometry::turtlebot3_burger(), vec![]));
//! base.send_velocity(Unicycle::new(5.0, 0.0)).unwrap(); // clamped to 0.22 m/s
//! assert!(base.send_velocity(Unicycle::new(f64::NAN, 0.0)).is_err()); // refused: stopped
//! assert_eq!(base.inner().1, vec![Unicycle::new(0.22, 0.0), Unicycle::STOP]);
//!
//! struct Mocap(Duration);
//! impl Localization for Mocap {
//!     fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
//!         Ok(Stamped { stamp: self.0, value: Pose2::default() })
//!     }
//!     fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> { self.robot_pose() }
//! }
//! let mut guard = PoseGuard::new(Mocap(Duration::from_secs(10)), Duration::from_millis(500), Duration::from_millis(50));
//! assert!(guard.read(Duration::from_millis(10_100)).is_ok());
//! assert!(matches!(guard.read(Duration::from_secs(11)), Err(SafetyCause::PoseStale { .. })));
//! assert!(matches!(guard.read(Duration::from_secs(9)), Err(SafetyCause::PoseFromFuture { .. })));
//! ```

use crate::{HardwareError, Localization, Robot, Stamped};
use push_mechanics::{Pose2, PusherGeometry, Unicycle};
use serde::Serialize;
use std::time::Duration;

/// Why the robot was stopped for safety. Times in seconds.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "cause", rename_all = "snake_case")]
#[non_exhaustive]
pub enum SafetyCause {
    /// A pose could not be read (`what`: `"robot"` or `"object"`).
    PoseUnavailable {
        /// Whose pose.
        what: &'static str,
        /// What the localization said.
        reason: String,
    },
    /// A pose with a NaN or infinite component.
    PoseNotFinite {
        /// Whose pose.
        what: &'static str,
    },
    /// A pose older than `max_pose_age`.
    PoseStale {
        /// Whose pose.
        what: &'static str,
        /// Its age (s).
        age: f64,
    },
    /// A pose stamped later than `now` by more than `max_pose_lead`: a clock offset or a
    /// frozen driver repeating a future stamp; never trusted.
    PoseFromFuture {
        /// Whose pose.
        what: &'static str,
        /// How far ahead of `now` (s).
        ahead: f64,
    },
    /// `now` went backwards: by at most `max_clock_jump`, the stop holds until `now` passes
    /// the newest time seen; by more (a reset), the next step goes on from the new time.
    ClockWentBackwards {
        /// By how much, from the newest time seen (s).
        by: f64,
    },
    /// `now` jumped forward by more than `max_clock_jump`.
    ClockJumped {
        /// By how much (s).
        by: f64,
    },
    /// The robot refused a command (a stop was attempted).
    CommandFailed {
        /// What the robot said.
        reason: String,
    },
    /// The controller has no command (the MPC's miss policy is exhausted).
    ControllerFailed {
        /// What failed.
        reason: String,
    },
    /// A changed obstacle set cannot be used (a bad polygon, bounds out of range); the
    /// stop holds until a usable version comes.
    ObstaclesUnusable {
        /// Why.
        reason: String,
    },
}

impl std::fmt::Display for SafetyCause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SafetyCause::PoseUnavailable { what, reason } => write!(f, "{what} pose: {reason}"),
            SafetyCause::PoseNotFinite { what } => write!(f, "{what} pose is not finite"),
            SafetyCause::PoseStale { what, age } => write!(f, "{what} pose is {age:.3} s old"),
            SafetyCause::PoseFromFuture { what, ahead } => {
                write!(f, "{what} pose is stamped {ahead:.3} s in the future")
            }
            SafetyCause::ClockWentBackwards { by } => write!(f, "clock went back {by:.3} s"),
            SafetyCause::ClockJumped { by } => write!(f, "clock jumped {by:.3} s ahead"),
            SafetyCause::CommandFailed { reason } => write!(f, "command failed: {reason}"),
            SafetyCause::ControllerFailed { reason } => write!(f, "controller: {reason}"),
            SafetyCause::ObstaclesUnusable { reason } => write!(f, "obstacles: {reason}"),
        }
    }
}

/// A [`Robot`] that never passes on a bad command: non-finite commands are refused (and
/// the robot stopped), commands beyond the base's velocity limits are clamped to them, and
/// a failing `send_velocity` is followed by an attempt to `stop()`.
#[derive(Debug)]
pub struct SafeRobot<R> {
    inner: R,
    /// Read once: a robot's bumper and limits do not change during a task.
    geometry: PusherGeometry,
}

impl<R: Robot> SafeRobot<R> {
    /// Wraps `inner`.
    pub fn new(inner: R) -> Self {
        let geometry = inner.geometry();
        SafeRobot { inner, geometry }
    }
    /// The wrapped robot.
    pub fn inner(&self) -> &R {
        &self.inner
    }
    /// The wrapped robot, mutably.
    pub fn inner_mut(&mut self) -> &mut R {
        &mut self.inner
    }

    /// `command` clamped to the base's velocity limits: what [`Robot::send_velocity`]
    /// passes on.
    pub fn limited(&self, command: Unicycle) -> Unicycle {
        let l = self.geometry.limits();
        Unicycle::new(
            command.v.clamp(-l.v_max, l.v_max),
            command.omega.clamp(-l.omega_max, l.omega_max),
        )
    }

    fn stop_after(&mut self, error: HardwareError) -> HardwareError {
        match self.inner.stop() {
            Ok(()) => error,
            Err(e) => HardwareError::Other(format!("{error}; the stop that followed failed: {e}")),
        }
    }
}

impl<R: Robot> Robot for SafeRobot<R> {
    fn send_velocity(&mut self, command: Unicycle) -> Result<(), HardwareError> {
        if !(command.v.is_finite() && command.omega.is_finite()) {
            let e = HardwareError::Other(format!("refused a non-finite command {command:?}"));
            return Err(self.stop_after(e));
        }
        match self.inner.send_velocity(self.limited(command)) {
            Ok(()) => Ok(()),
            Err(e) => Err(self.stop_after(e)),
        }
    }
    fn stop(&mut self) -> Result<(), HardwareError> {
        self.inner.stop()
    }
    fn geometry(&self) -> PusherGeometry {
        self.geometry.clone()
    }
}

/// Reads robot and object poses from any [`Localization`] and passes on only those fit
/// to act on at `now`: present, finite, at most `max_age` old and at most `max_lead`
/// ahead of `now` (stamps and `now` on the same clock).
#[derive(Debug)]
pub struct PoseGuard<L> {
    inner: L,
    max_age: Duration,
    max_lead: Duration,
}

impl<L: Localization> PoseGuard<L> {
    /// Wraps `inner`.
    pub fn new(inner: L, max_age: Duration, max_lead: Duration) -> Self {
        PoseGuard {
            inner,
            max_age,
            max_lead,
        }
    }
    /// The wrapped localization.
    pub fn inner(&self) -> &L {
        &self.inner
    }

    /// The robot's and the object's poses (world frame), with their stamps, if both are
    /// fit to act on at `now`.
    pub fn read(&mut self, now: Duration) -> Result<(Stamped<Pose2>, Stamped<Pose2>), SafetyCause> {
        let robot = self.inner.robot_pose();
        let robot = self.check(robot, "robot", now)?;
        let object = self.inner.object_pose();
        let object = self.check(object, "object", now)?;
        Ok((robot, object))
    }

    fn check(
        &self,
        reading: Result<Stamped<Pose2>, HardwareError>,
        what: &'static str,
        now: Duration,
    ) -> Result<Stamped<Pose2>, SafetyCause> {
        let s = reading.map_err(|e| SafetyCause::PoseUnavailable {
            what,
            reason: e.to_string(),
        })?;
        if !s.value.is_finite() {
            return Err(SafetyCause::PoseNotFinite { what });
        }
        if s.stamp > now.saturating_add(self.max_lead) {
            return Err(SafetyCause::PoseFromFuture {
                what,
                ahead: (s.stamp - now).as_secs_f64(),
            });
        }
        let age = now.saturating_sub(s.stamp);
        if age > self.max_age {
            return Err(SafetyCause::PoseStale {
                what,
                age: age.as_secs_f64(),
            });
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A base that records what reaches it and can be made to fail.
    struct Base {
        geometry: PusherGeometry,
        sent: Vec<Unicycle>,
        stops: usize,
        fail_send: bool,
        fail_stop: bool,
    }

    impl Base {
        fn new() -> Self {
            Base {
                geometry: PusherGeometry::turtlebot3_burger(),
                sent: vec![],
                stops: 0,
                fail_send: false,
                fail_stop: false,
            }
        }
    }

    impl Robot for Base {
        fn send_velocity(&mut self, u: Unicycle) -> Result<(), HardwareError> {
            if self.fail_send {
                return Err(HardwareError::Disconnected("cable".into()));
            }
            self.sent.push(u);
            Ok(())
        }
        fn stop(&mut self) -> Result<(), HardwareError> {
            self.stops += 1;
            if self.fail_stop {
                return Err(HardwareError::Timeout("no ack".into()));
            }
            Ok(())
        }
        fn geometry(&self) -> PusherGeometry {
            self.geometry.clone()
        }
    }

    #[test]
    fn commands_are_clamped_to_the_base_limits() {
        let mut r = SafeRobot::new(Base::new());
        r.send_velocity(Unicycle::new(-3.0, 100.0)).unwrap();
        assert_eq!(r.inner().sent, vec![Unicycle::new(-0.22, 2.84)]);
    }

    #[test]
    fn a_non_finite_command_is_never_sent_and_the_robot_is_stopped() {
        let mut r = SafeRobot::new(Base::new());
        for u in [
            Unicycle::new(f64::NAN, 0.0),
            Unicycle::new(0.1, f64::INFINITY),
        ] {
            assert!(r.send_velocity(u).is_err());
        }
        assert!(r.inner().sent.is_empty());
        assert_eq!(r.inner().stops, 2);
    }

    #[test]
    fn a_failing_send_is_followed_by_a_stop_attempt() {
        let mut r = SafeRobot::new(Base::new());
        r.inner_mut().fail_send = true;
        let e = r.send_velocity(Unicycle::new(0.1, 0.0)).unwrap_err();
        assert!(e.to_string().contains("cable"));
        assert_eq!(r.inner().stops, 1);
        // Both failing: the error says so.
        r.inner_mut().fail_stop = true;
        let e = r.send_velocity(Unicycle::new(0.1, 0.0)).unwrap_err();
        assert!(e.to_string().contains("stop that followed failed"), "{e}");
        assert_eq!(r.inner().stops, 2);
    }

    struct Fixed(Result<Stamped<Pose2>, HardwareError>);
    impl Localization for Fixed {
        fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
            self.0.clone()
        }
        fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
            self.0.clone()
        }
    }

    fn guard(stamp_ms: u64, value: Pose2) -> PoseGuard<Fixed> {
        PoseGuard::new(
            Fixed(Ok(Stamped {
                stamp: Duration::from_millis(stamp_ms),
                value,
            })),
            Duration::from_millis(500),
            Duration::from_millis(50),
        )
    }

    #[test]
    fn each_pose_fault_names_its_cause() {
        let now = Duration::from_secs(10);
        assert!(guard(9_600, Pose2::default()).read(now).is_ok());
        assert!(guard(10_050, Pose2::default()).read(now).is_ok());
        assert!(matches!(
            guard(9_400, Pose2::default()).read(now),
            Err(SafetyCause::PoseStale { what: "robot", .. })
        ));
        // Regression: a future stamp never went stale (the age saturated at zero).
        assert!(matches!(
            guard(18_000, Pose2::default()).read(now),
            Err(SafetyCause::PoseFromFuture { ahead, .. }) if (ahead - 8.0).abs() < 1e-9
        ));
        let nan = Pose2 {
            x: f64::NAN,
            y: 0.0,
            theta: 0.0,
        };
        assert!(matches!(
            guard(10_000, nan).read(now),
            Err(SafetyCause::PoseNotFinite { .. })
        ));
        let mut missing = PoseGuard::new(
            Fixed(Err(HardwareError::NoData("occluded".into()))),
            Duration::from_millis(500),
            Duration::from_millis(50),
        );
        assert!(matches!(
            missing.read(now),
            Err(SafetyCause::PoseUnavailable { reason, .. }) if reason.contains("occluded")
        ));
    }
}
