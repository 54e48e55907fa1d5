//! Driving the robot alone to a pose (repositioning), with a closed-form controller.

use crate::Error;
use push_mechanics::{normalize_angle, Pose2, Unicycle, VelocityLimits};

use serde::{Deserialize, Serialize};

/// Closer than this to the goal position (m), only the heading is steered.
const NEAR: f64 = 0.03;

/// When a waypoint of a repositioning move counts as reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WaypointTolerance {
    /// An intermediate waypoint: within this distance (m), any heading: 0.04.
    pub pass: f64,
    /// The last waypoint: within this distance (m): 0.01.
    pub arrive: f64,
    /// The last waypoint: within this heading error (rad): 0.04.
    pub arrive_heading: f64,
}

impl Default for WaypointTolerance {
    fn default() -> Self {
        WaypointTolerance {
            pass: 0.04,
            arrive: 0.01,
            arrive_heading: 0.04,
        }
    }
}

impl WaypointTolerance {
    /// Checks the tolerances are finite and not negative.
    pub fn validate(&self) -> Result<(), Error> {
        if [self.pass, self.arrive, self.arrive_heading]
            .iter()
            .all(|v| v.is_finite() && *v >= 0.0)
        {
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
/// along it.
///
/// This is the documented alternative to running the MPC in a robot-only mode: a move
/// away, an alignment or an approach are short, obstacle-free by construction of their goal
/// poses (the coordinator places them around the object), and this law converges from any
/// start without a solver. It does not itself avoid obstacles or the object: the caller picks
/// goals with a clear straight approach.
///
/// ```
/// use push_mechanics::{integrate_arc, Pose2, VelocityLimits};
/// use push_mpc::PoseController;
/// let ctl = PoseController::new(VelocityLimits::TURTLEBOT3_BURGER).unwrap();
/// let goal = Pose2::new(0.5, 0.2, 1.0).unwrap();
/// let mut p = Pose2::default();
/// for _ in 0..600 {
///     p = integrate_arc(p, ctl.command(p, goal), 0.02);
/// }
/// assert!(ctl.arrived(p, goal, 0.01, 0.05));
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
    /// intermediate one within `tolerance.pass`, the last within `arrive` and
    /// `arrive_heading`), then steers to the next, facing it while passing intermediate
    /// ones. `None` once the last is reached.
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
                self.arrived(robot, g, tolerance.arrive, tolerance.arrive_heading)
            } else {
                robot.distance(g) <= tolerance.pass
            };
            if !reached {
                break;
            }
            *next += 1;
        }
        let g = *waypoints.get(*next)?;
        let target = if *next + 1 == waypoints.len() {
            g
        } else {
            Pose2 {
                theta: (g.y - robot.y).atan2(g.x - robot.x),
                ..g
            }
        };
        Some(self.command(robot, target))
    }

    /// `true` when `robot` is within `position_tolerance` (m) and `heading_tolerance` (rad)
    /// of `goal`.
    pub fn arrived(
        &self,
        robot: Pose2,
        goal: Pose2,
        position_tolerance: f64,
        heading_tolerance: f64,
    ) -> bool {
        robot.distance(goal) <= position_tolerance
            && normalize_angle(goal.theta - robot.theta).abs() <= heading_tolerance
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use push_mechanics::integrate_arc;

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
        assert_eq!(next, 3);
        assert!(ctl.arrived(p, way[2], 0.01, 0.04));
        // Each intermediate waypoint was passed within its tolerance, in order.
        assert_eq!(passed.len(), 2);
        assert!(passed[0].distance(way[0]) <= 0.04 && passed[1].distance(way[1]) <= 0.04);
    }
}
