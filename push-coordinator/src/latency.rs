//! Latency compensation: poses measured some time ago, predicted to the control instant.
//!
//! Motion capture, a localisation stack or a network deliver poses late, stamped with the
//! time they were measured. Acting on them as if they were current makes the controller
//! chase where the robot was: with 200 ms of latency the robot has moved 4 cm at full
//! speed, more than the contact tolerances. The coordinator therefore predicts both poses
//! to `now` before anything reads them:
//! - the robot, from its measured pose, through the commands it was sent since the stamp
//!   (each held until the next, as [`Robot::send_velocity`](crate::Robot) promises);
//! - the object, while the robot pushes it in proper contact, carried rigidly with the
//!   robot (the sticking contact model every push is planned with); otherwise held where it
//!   was measured.
//!
//! A pose stamped `now` is used as it is, bit for bit. What it assumes: the base follows
//! its commands without lag (an actuation delay is not modelled), and the contact sticks
//! while pushing (a box that slides on the bumper is seen where it is once its measurement
//! arrives).

use crate::Stamped;
use push_mechanics::{integrate_arc, Pose2, Unicycle};
use std::collections::VecDeque;
use std::time::Duration;

/// Most commands kept: with the 10 Hz control period this spans over 400 s, far beyond
/// any pose age the coordinator accepts; a faster loop keeps the newest.
const MAX_COMMANDS: usize = 4096;

/// The commands sent to the robot, with the times they were sent (the stamps' clock), for
/// as long as a pose may be old.
#[derive(Debug, Clone, Default)]
pub(crate) struct CommandHistory {
    sent: VecDeque<(Duration, Unicycle)>,
}

impl CommandHistory {
    /// Records `u`, sent at `at`, and forgets what is older than `keep` before it (the
    /// command in force at that boundary is kept: it covers the window's start). A time
    /// before the newest recorded one (the caller's clock jumped back) starts afresh.
    pub(crate) fn record(&mut self, at: Duration, u: Unicycle, keep: Duration) {
        if self.sent.back().is_some_and(|(t, _)| *t > at) {
            self.sent.clear();
        }
        self.sent.push_back((at, u));
        let horizon = at.saturating_sub(keep);
        while self.sent.len() > MAX_COMMANDS || self.sent.get(1).is_some_and(|(t, _)| *t <= horizon)
        {
            self.sent.pop_front();
        }
    }

    /// The robot's displacement in its own frame from `from` to `to` (`from ≤ to`) under
    /// the recorded commands; at rest before the first.
    pub(crate) fn displacement(&self, from: Duration, to: Duration) -> Pose2 {
        let mut pose = Pose2 {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        };
        for (i, &(start, u)) in self.sent.iter().enumerate() {
            let end = self.sent.get(i + 1).map_or(to, |(t, _)| *t);
            let (a, b) = (start.max(from), end.min(to));
            if b > a {
                pose = integrate_arc(pose, u, (b - a).as_secs_f64());
            }
        }
        pose
    }

    /// The robot's pose at `to`, from its pose `pose` at `from` (either order).
    pub(crate) fn carry(&self, pose: Pose2, from: Duration, to: Duration) -> Pose2 {
        if to >= from {
            pose.compose(self.displacement(from, to))
        } else {
            pose.compose(self.displacement(to, from).inverse())
        }
    }
}

/// The robot's and the object's poses predicted to `now` (module docs). `pushed` says
/// whether the robot, at the object's measurement, pushes it in proper contact.
pub(crate) fn predict(
    history: &CommandHistory,
    robot: Stamped<Pose2>,
    object: Stamped<Pose2>,
    now: Duration,
    pushed: impl FnOnce(Pose2, Pose2) -> bool,
) -> (Pose2, Pose2) {
    if robot.stamp == now && object.stamp == now {
        return (robot.value, object.value);
    }
    let robot_now = if robot.stamp == now {
        robot.value
    } else {
        history.carry(robot.value, robot.stamp, now)
    };
    if object.stamp == now {
        return (robot_now, object.value);
    }
    let robot_then = if object.stamp == robot.stamp {
        robot.value
    } else {
        history.carry(robot.value, robot.stamp, object.stamp)
    };
    let object_now = if pushed(robot_then, object.value) {
        // Rigidly with the robot: the same pose in its frame.
        let held = robot_then.relative(object.value);
        history.carry(robot_then, object.stamp, now).compose(held)
    } else {
        object.value
    };
    (robot_now, object_now)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(v: u64) -> Duration {
        Duration::from_millis(v)
    }

    fn pose(x: f64, y: f64, theta: f64) -> Pose2 {
        Pose2 { x, y, theta }
    }

    fn history(commands: &[(u64, f64, f64)]) -> CommandHistory {
        let mut h = CommandHistory::default();
        for &(t, v, w) in commands {
            h.record(ms(t), Unicycle::new(v, w), ms(1000));
        }
        h
    }

    #[test]
    fn the_robot_moves_by_the_commands_sent_since_its_stamp() {
        // 0.1 m/s from 0 to 100 ms, 0.2 m/s from 100 ms on.
        let h = history(&[(0, 0.1, 0.0), (100, 0.2, 0.0)]);
        let (r, o) = predict(
            &h,
            Stamped {
                value: pose(1.0, 2.0, 0.0),
                stamp: ms(50),
            },
            Stamped {
                value: pose(5.0, 5.0, 0.0),
                stamp: ms(50),
            },
            ms(250),
            |_, _| false,
        );
        // 0.1 × 0.05 + 0.2 × 0.15 = 0.035 m ahead; the object, not pushed, held.
        assert!((r.x - 1.035).abs() < 1e-12 && r.y == 2.0, "{r:?}");
        assert_eq!((o.x, o.y), (5.0, 5.0));
    }

    #[test]
    fn a_turning_robot_follows_its_arc_and_carries_a_pushed_object() {
        let h = history(&[(0, 0.1, 0.5)]);
        let robot = pose(0.0, 0.0, 0.0);
        let object = pose(0.1, 0.0, 0.0);
        let (r, o) = predict(
            &h,
            Stamped {
                value: robot,
                stamp: ms(0),
            },
            Stamped {
                value: object,
                stamp: ms(0),
            },
            ms(300),
            |_, _| true,
        );
        let expected = integrate_arc(robot, Unicycle::new(0.1, 0.5), 0.3);
        assert!(r.distance(expected) < 1e-12 && (r.theta - 0.15).abs() < 1e-12);
        // The object keeps its place in the robot's frame.
        let held = r.relative(o);
        assert!(held.distance(pose(0.1, 0.0, 0.0)) < 1e-12 && held.theta.abs() < 1e-12);
    }

    #[test]
    fn poses_stamped_now_are_used_bit_for_bit() {
        let h = history(&[(0, 0.2, 1.0)]);
        let r = pose(0.1 + 0.2, -0.3, 3.0);
        let o = pose(0.7, 0.1, -2.0);
        let (pr, po) = predict(
            &h,
            Stamped {
                value: r,
                stamp: ms(400),
            },
            Stamped {
                value: o,
                stamp: ms(400),
            },
            ms(400),
            |_, _| true,
        );
        assert_eq!((pr, po), (r, o));
    }

    #[test]
    fn an_object_measured_at_another_time_is_carried_from_its_own_stamp() {
        // The robot measured at 200 ms, the object at 100 ms; 0.1 m/s throughout.
        let h = history(&[(0, 0.1, 0.0)]);
        let (r, o) = predict(
            &h,
            Stamped {
                value: pose(0.02, 0.0, 0.0),
                stamp: ms(200),
            },
            Stamped {
                value: pose(0.11, 0.0, 0.0),
                stamp: ms(100),
            },
            ms(300),
            |robot_then, _| (robot_then.x - 0.01).abs() < 1e-12,
        );
        assert!((r.x - 0.03).abs() < 1e-12);
        assert!((o.x - 0.13).abs() < 1e-12, "{o:?}");
    }

    #[test]
    fn before_the_first_command_the_robot_is_at_rest_and_history_stays_bounded() {
        let h = history(&[(500, 0.2, 0.0)]);
        assert!(h.displacement(ms(0), ms(500)).x == 0.0);
        let mut h = CommandHistory::default();
        for k in 0..10_000u64 {
            h.record(ms(100 * k), Unicycle::new(0.1, 0.0), ms(500));
        }
        // The window's commands and the one in force at its start.
        assert_eq!(h.sent.len(), 6);
        assert!((h.displacement(ms(999_500), ms(999_900)).x - 0.04).abs() < 1e-12);
        // The clock jumps back: afresh.
        h.record(ms(10), Unicycle::new(0.0, 0.0), ms(500));
        assert_eq!(h.sent.len(), 1);
    }
}
