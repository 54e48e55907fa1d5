//! Driving the robot alone to a pose (repositioning), with a closed-form controller.

use crate::Error;
use push_mechanics::{normalize_angle, Pose2, PoseTolerance, Unicycle, Validate, VelocityLimits};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;

/// Closer than this to the goal position (m), only the heading is steered.
const NEAR: f64 = 0.03;
/// Following waypoints, a heading error beyond this (rad) is turned away in place before
/// driving on, and the speed falls to zero towards it: the robot stays on the straight
/// legs its path was checked along (driving off at 0.35 rad, it curved 5 cm beside a 30 cm
/// leg, through a 2 cm margin). Seven standard deviations of 0.02 rad of heading noise.
pub const TURN_IN_PLACE_BEYOND: f64 = 0.15;

/// Following a leg, the robot steers at the point of the leg's line this far beyond it
/// (m), or at the waypoint if that is further: 2 mm of position noise turns its course by
/// 13 mrad, and 4 cm off the line it turns 0.26 rad towards it.
pub const LEG_LOOKAHEAD: f64 = 0.15;

/// When a waypoint of a repositioning move counts as reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
#[serde(default, deny_unknown_fields)]
pub struct WaypointTolerance {
    /// An intermediate waypoint: within this distance, any heading.
    #[default(0.04)]
    #[schemars(range(min = 0.0), extend("unit" = "m"))]
    pub pass: f64,
    /// The last waypoint (a corner: within `arrive.distance` along its heading).
    #[default(PoseTolerance { distance: 0.01, heading: 0.04 })]
    pub arrive: PoseTolerance,
}

impl Validate for WaypointTolerance {
    type Error = Error;
    /// The tolerances finite and not negative.
    fn validate(&self) -> Result<(), Error> {
        if self.pass.is_finite() && self.pass >= 0.0 && self.arrive.validate().is_ok() {
            Ok(())
        } else {
            Err(Error::Config {
                field: "waypoint tolerance",
                problem: "must be finite and not negative".into(),
            })
        }
    }
}

/// A pose-stabilising unicycle controller for repositioning moves (robot not in contact):
/// the polar-coordinate law of Aicardi et al. / Astolfi, `v = k_ρ ρ cos α`,
/// `ω = k_α α + k_ρ (sin α cos α / α)(α + k_φ φ)` (α: bearing of the goal from the robot's
/// heading, φ: from the goal's heading), driving forwards or backwards (whichever
/// faces the goal), with speeds clamped to the limits. Within 3 cm of the goal, where the
/// bearing is dominated by measurement noise, it turns to the goal heading and creeps
/// along it (what is left sideways stays: paths end on a straight leg to the goal's
/// position, so it is small).
///
/// This is the documented alternative to running the MPC in a robot-only mode: a move
/// away, an alignment or an approach are short, obstacle-free by construction of their goal
/// poses (the coordinator places them around the object), and this law converges from any
/// start without a solver. It does not itself avoid obstacles or the object: the caller picks
/// goals with a clear straight approach.
///
/// ```
/// use push_mechanics::{integrate_arc, Pose2, PoseTolerance, VelocityLimits};
/// use push_mpc::PoseController;
/// let ctl = PoseController::new(VelocityLimits::TURTLEBOT3_BURGER).unwrap();
/// let goal = Pose2::new(0.5, 0.2, 1.0).unwrap();
/// let mut p = Pose2::default();
/// for _ in 0..600 {
///     p = integrate_arc(p, ctl.command(p, goal), 0.02);
/// }
/// assert!(PoseTolerance::new(0.01, 0.05).unwrap().holds(p, goal));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseController {
    limits: VelocityLimits,
    k_rho: f64,
    k_alpha: f64,
    k_phi: f64,
}

impl PoseController {
    /// Gains k_ρ = 0.8, k_α = 3.0, k_φ = 1.5 (a stable choice: k_ρ > 0, k_α > 0, k_φ > 0).
    pub fn new(limits: VelocityLimits) -> Result<Self, Error> {
        Ok(PoseController {
            limits: limits.validated()?,
            k_rho: 0.8,
            k_alpha: 3.0,
            k_phi: 1.5,
        })
    }

    /// The command that moves `robot` towards `goal` (both world frame).
    pub fn command(&self, robot: Pose2, goal: Pose2) -> Unicycle {
        if !robot.is_finite() || !goal.is_finite() {
            return Unicycle::STOP;
        }
        let (dx, dy) = (goal.x - robot.x, goal.y - robot.y);
        let rho = dx.hypot(dy);
        let heading_error = normalize_angle(goal.theta - robot.theta);
        if rho < NEAR {
            // At the position the bearing is noise: turn to the heading, creeping along it
            // to take up what remains of the position error.
            let along = dx * robot.theta.cos() + dy * robot.theta.sin();
            let w = (2.0 * heading_error).clamp(-self.limits.omega_max, self.limits.omega_max);
            let v = (self.k_rho * along).clamp(-self.limits.v_max, self.limits.v_max);
            return Unicycle::new(v, w);
        }
        let bearing = dy.atan2(dx);
        // With the goal behind, drive backwards: a virtual robot facing the other way
        // (heading + π) runs the same law towards a goal turned by π.
        let (heading, goal_heading, direction) =
            if normalize_angle(bearing - robot.theta).abs() > std::f64::consts::FRAC_PI_2 {
                (
                    robot.theta + std::f64::consts::PI,
                    goal.theta + std::f64::consts::PI,
                    -1.0,
                )
            } else {
                (robot.theta, goal.theta, 1.0)
            };
        let alpha = normalize_angle(bearing - heading);
        let phi = normalize_angle(bearing - goal_heading);
        let v = direction * self.k_rho * rho * alpha.cos();
        let sinc = if alpha.abs() < 1e-6 {
            1.0
        } else {
            alpha.sin() / alpha
        };
        let w = self.k_alpha * alpha + self.k_rho * sinc * alpha.cos() * (alpha + self.k_phi * phi);
        let l = self.limits;
        let scale = (v.abs() / l.v_max).max(w.abs() / l.omega_max).max(1.0);
        Unicycle::new(v / scale, w / scale)
    }

    /// Follows `waypoints` (world frame) from `*next`: skips those already reached (an
    /// intermediate one within `tolerance.pass`; a corner, where the path turns by more
    /// than [`TURN_IN_PLACE_BEYOND`], also within `arrive` along its heading; the last
    /// within `arrive`), then steers to the next. Within 3 cm of a
    /// corner it holds the corner's heading and creeps along it (the bearing is noise
    /// there).
    /// An intermediate waypoint's heading says which way to drive to it: forwards if it
    /// lies ahead along that heading, backwards if behind. Facing further off than
    /// [`TURN_IN_PLACE_BEYOND`] from the waypoint (or from straight away from it, backing),
    /// the robot first turns in place, then drives on. A path of straight legs
    /// and turns in place (`push_planner::robot_path`) is so driven along its legs. `None`
    /// once the last is reached.
    pub fn follow(
        &self,
        robot: Pose2,
        waypoints: &[Pose2],
        next: &mut usize,
        tolerance: WaypointTolerance,
    ) -> Option<Unicycle> {
        while let Some(&g) = waypoints.get(*next) {
            let last = *next + 1 == waypoints.len();
            let reached = if last {
                tolerance.arrive.holds(robot, g)
            } else {
                let rho = robot.distance(g);
                if corner(waypoints, *next) {
                    // A corner the path turns at in place must be reached closely along
                    // its leg; what is left sideways the next leg takes up.
                    rho <= tolerance.pass && to_go(robot, g).abs() <= tolerance.arrive.distance
                } else {
                    rho <= tolerance.pass
                }
            };
            if !reached {
                break;
            }
            *next += 1;
        }
        let g = *waypoints.get(*next)?;
        if *next + 1 == waypoints.len() {
            return Some(self.command(robot, g));
        }
        let (dx, dy) = (g.x - robot.x, g.y - robot.y);
        if dx.hypot(dy) < NEAR && corner(waypoints, *next) {
            // Near a corner the bearing is noise (2 mm of it is 0.2 rad at 1 cm): hold
            // the leg's heading and creep along it.
            let along = dx * robot.theta.cos() + dy * robot.theta.sin();
            let heading_error = normalize_angle(g.theta - robot.theta);
            let l = self.limits;
            return Some(Unicycle::new(
                (self.k_rho * along).clamp(-l.v_max, l.v_max),
                (2.0 * heading_error).clamp(-l.omega_max, l.omega_max),
            ));
        }
        // Forwards if the waypoint lies ahead along its heading, backwards if behind. On
        // the leg's line (through the waypoint along its heading, within `pass` of it),
        // steered at the point of the line LEG_LOOKAHEAD beyond the robot, or at the
        // waypoint if that is further: aiming at the waypoint itself, its bearing from a few
        // centimetres off is noise (near-wall seed 180: backing 5 cm, the robot swung
        // 0.14 rad and its corner touched the wall). Off the line, at the waypoint.
        let ahead = dx * g.theta.cos() + dy * g.theta.sin() >= 0.0;
        let motion = if ahead {
            g.theta
        } else {
            g.theta + std::f64::consts::PI
        };
        let (sin, cos) = motion.sin_cos();
        let along = dx * cos + dy * sin;
        let aside = dy * cos - dx * sin;
        let on_line = aside.abs() <= tolerance.pass;
        let course = motion
            + aside.atan2(if on_line {
                along.max(LEG_LOOKAHEAD)
            } else {
                along
            });
        let facing = if ahead {
            course
        } else {
            course + std::f64::consts::PI
        };
        let heading_error = normalize_angle(facing - robot.theta);
        let l = self.limits;
        if heading_error.abs() > TURN_IN_PLACE_BEYOND {
            let w = (2.0 * heading_error).clamp(-l.omega_max, l.omega_max);
            return Some(Unicycle::new(0.0, w));
        }
        // Slower the further it is turned off its course (stopped at the turn-in-place
        // threshold), so that it drives the checked leg, not a curve beside it.
        let on_leg = 1.0 - heading_error.abs() / TURN_IN_PLACE_BEYOND;
        let direction = if ahead { 1.0 } else { -1.0 };
        let v = direction * (self.k_rho * along.hypot(aside)).min(l.v_max) * on_leg;
        let w = (self.k_alpha * heading_error).clamp(-l.omega_max, l.omega_max);
        Some(Unicycle::new(v, w))
    }
}

/// Whether the path turns in place at intermediate waypoint `i` (by more than
/// [`TURN_IN_PLACE_BEYOND`]).
fn corner(waypoints: &[Pose2], i: usize) -> bool {
    waypoints.get(i + 1).is_some_and(|next| {
        normalize_angle(next.theta - waypoints[i].theta).abs() > TURN_IN_PLACE_BEYOND
    })
}

/// How far `goal` still lies ahead of `robot` along the goal's heading (m; negative once
/// passed).
fn to_go(robot: Pose2, goal: Pose2) -> f64 {
    (goal.x - robot.x) * goal.theta.cos() + (goal.y - robot.y) * goal.theta.sin()
}

#[cfg(test)]
mod tests {
    use super::*;
    use push_mechanics::integrate_arc;
    use std::f64::consts::FRAC_PI_2;

    /// A robot that answers its commands with a lag, measured with motion-capture noise.
    struct LaggingNoisyRobot {
        pose: Pose2,
        velocity: Unicycle,
        seed: u64,
    }

    impl LaggingNoisyRobot {
        /// At the origin, still, its noise drawn from `seed`.
        fn at_rest(seed: u64) -> Self {
            LaggingNoisyRobot {
                pose: Pose2::default(),
                velocity: Unicycle::STOP,
                seed: seed.wrapping_mul(0x9E37_79B9_7F4A_7C15),
            }
        }

        /// Zero-mean noise of standard deviation `sigma` (a sum of 12 uniforms).
        fn noise(&mut self, sigma: f64) -> f64 {
            let mut sum = -6.0;
            for _ in 0..12 {
                self.seed ^= self.seed << 13;
                self.seed ^= self.seed >> 7;
                self.seed ^= self.seed << 17;
                sum += (self.seed >> 11) as f64 / (1u64 << 53) as f64;
            }
            sigma * sum
        }

        fn measured(&mut self) -> Pose2 {
            let p = self.pose;
            Pose2 {
                x: p.x + self.noise(0.002),
                y: p.y + self.noise(0.002),
                theta: normalize_angle(p.theta + self.noise(0.02)),
            }
        }

        /// 20 ms with a first-order lag of 0.15 s on (v, ω).
        fn step(&mut self, command: Unicycle) {
            let k = 0.02 / 0.15;
            self.velocity = Unicycle::new(
                self.velocity.v + k * (command.v - self.velocity.v),
                self.velocity.omega + k * (command.omega - self.velocity.omega),
            );
            self.pose = integrate_arc(self.pose, self.velocity, 0.02);
        }
    }

    #[test]
    fn a_lagging_noisy_robot_reaches_corners_and_a_goal_beside_its_last_leg() {
        // Near a corner or the goal the bearing is noise (the MuJoCo host's robot, lagging
        // its commands, dithered there until its moves timed out; this lag model does not
        // reproduce that dither, the host run in CI does).
        let ctl = PoseController::new(VelocityLimits::TURTLEBOT3_BURGER).unwrap();
        // A corner, a leg, a turn to face back, and a goal 8 mm to the side of where the
        // turn leaves the robot: too close to steer on, too far off to ignore.
        let way = [
            Pose2::new(0.15, 0.0, 0.0).unwrap(),
            Pose2::new(0.15, 0.0, -FRAC_PI_2).unwrap(),
            Pose2::new(0.15, -0.08, -FRAC_PI_2).unwrap(),
            Pose2::new(0.158, -0.08, FRAC_PI_2).unwrap(),
        ];
        for seed in 1..=20u64 {
            let mut robot = LaggingNoisyRobot::at_rest(seed);
            let mut next = 0;
            let mut steps = 0;
            while let Some(u) = ctl.follow(robot.measured(), &way, &mut next, Default::default()) {
                robot.step(u);
                steps += 1;
                assert!(
                    steps < 1500,
                    "seed {seed}: stuck at waypoint {next}, {:?}",
                    robot.pose
                );
            }
            assert!(
                robot.pose.distance(way[3]) < 0.015,
                "seed {seed}: {:?}",
                robot.pose
            );
        }
    }

    #[test]
    fn regression_near_wall_seed_180_a_short_leg_is_backed_along_without_swinging() {
        // MoveAway!'s path beside a wall: back 5 cm, turn in place, back off. Steering at
        // the waypoint, the noisy bearing turned the SimWorld robot by up to 0.14 rad on
        // the 5 cm, swinging its back corner 1.4 cm sideways, into the wall 1.3 cm away
        // (this lagging robot: 0.031 rad; steered along the line: 0.011).
        let ctl = PoseController::new(VelocityLimits::TURTLEBOT3_BURGER).unwrap();
        let way = [
            Pose2::new(-0.05, 0.0, 0.0).unwrap(),
            Pose2::new(-0.05, 0.0, -0.75).unwrap(),
            Pose2::new(-0.2, 0.14, -0.75).unwrap(),
        ];
        let mut worst = 0.0_f64;
        for seed in 1..=20u64 {
            let mut robot = LaggingNoisyRobot::at_rest(seed);
            let mut next = 0;
            for _ in 0..1500 {
                let Some(u) = ctl.follow(robot.measured(), &way, &mut next, Default::default())
                else {
                    break;
                };
                robot.step(u);
                if next == 0 {
                    worst = worst.max(robot.pose.theta.abs());
                }
            }
            assert!(next == 3, "seed {seed}: stuck at waypoint {next}");
        }
        assert!(
            worst < 0.02,
            "the heading swung {worst} rad on the first leg"
        );
    }

    #[test]
    fn following_waypoints_passes_each_and_stops_at_the_last() {
        let ctl = PoseController::new(VelocityLimits::TURTLEBOT3_BURGER).unwrap();
        let way = [
            Pose2::new(0.3, 0.0, 0.0).unwrap(),
            Pose2::new(0.3, 0.3, 0.0).unwrap(),
            Pose2::new(0.0, 0.3, 3.0).unwrap(),
        ];
        let (mut p, mut next, mut passed) = (Pose2::default(), 0, vec![]);
        for _ in 0..5000 {
            let before = next;
            let Some(u) = ctl.follow(p, &way, &mut next, WaypointTolerance::default()) else {
                break;
            };
            if next != before {
                passed.push(p);
            }
            p = integrate_arc(p, u, 0.02);
        }
        assert_eq!(next, 3, "{p:?}");
        assert!(WaypointTolerance::default().arrive.holds(p, way[2]));
        // Each intermediate waypoint was passed within its tolerance, in order.
        assert_eq!(passed.len(), 2);
        assert!(passed[0].distance(way[0]) <= 0.04 && passed[1].distance(way[1]) <= 0.04);
    }

    #[test]
    fn legs_and_turns_in_place_are_driven_along_the_legs() {
        // A path as robot_path gives it: forwards along x, turn, forwards along y, turn,
        // backwards along −x (heading 0, the waypoint behind), then the goal pose (reached
        // by the pose law, not along a leg).
        let ctl = PoseController::new(VelocityLimits::TURTLEBOT3_BURGER).unwrap();
        let way = [
            Pose2::new(0.3, 0.0, 0.0).unwrap(),
            Pose2::new(0.3, 0.3, FRAC_PI_2).unwrap(),
            Pose2::new(0.0, 0.3, 0.0).unwrap(),
            Pose2::new(-0.05, 0.3, 0.0).unwrap(),
        ];
        let corners = [Pose2::default(), way[0], way[1], way[2]];
        let off_path = |p: Pose2| {
            corners
                .windows(2)
                .map(|w| {
                    let (a, b) = (w[0].position(), w[1].position());
                    let t =
                        ((p.position() - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
                    (p.position() - (a + (b - a) * t)).norm()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let (mut p, mut next, mut worst) = (Pose2::default(), 0, 0.0_f64);
        for _ in 0..5000 {
            let Some(u) = ctl.follow(p, &way, &mut next, WaypointTolerance::default()) else {
                break;
            };
            p = integrate_arc(p, u, 0.02);
            if next < 3 {
                worst = worst.max(off_path(p));
            }
        }
        assert_eq!(next, way.len(), "{p:?}");
        assert!(worst < 0.025, "{worst} m off the legs");
        assert!(WaypointTolerance::default().arrive.holds(p, way[3]));
    }
}
