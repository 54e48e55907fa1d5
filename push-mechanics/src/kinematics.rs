//! Sticking-contact kinematics of robot + object, its exact arcs and its Jacobians.

use crate::error::{finite, positive, Error};
use crate::pose::{arc_chord, sinc, sinc_derivative};
use crate::{normalize_angle, Pose2, Unicycle};
use nalgebra::{Matrix3, Matrix3x2, Vector2, Vector3};

/// How [`StickingModel::discrete_jacobians`] discretises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Discretization {
    /// `A_d = I + T·A`, `B_d = T·B`.
    ForwardEuler,
    /// The Jacobians of the exact constant-input step (arcs), no discretisation error.
    Exact,
}

/// Robot and object moving as one rigid body while the contact sticks.
///
/// The state is the **pushing state** `(x_o, y_o, θ)`: the object centre's world position
/// and the robot's world heading (the object's own orientation differs from θ by the
/// constant angle of the pushed side). The input is the robot's (v, ω). With the object
/// centre at `d = (b, y0)` in the robot frame, `p_o = p_r + R(θ) d`, so
///
/// `ẋ_o = v cos θ − ω (b sin θ + y0 cos θ)`, `ẏ_o = v sin θ + ω (b cos θ − y0 sin θ)`, `θ̇ = ω`.
///
/// ```
/// use push_mechanics::{Pose2, StickingModel, Unicycle};
/// let model = StickingModel::centred(0.08).unwrap();
/// let start = model.object_state(Pose2::default());
/// assert!((start.x - 0.08).abs() < 1e-15);
/// let end = model.step(start, Unicycle::new(0.05, 0.0), 2.0);
/// assert!((end.x - 0.18).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickingModel {
    d: Vector2<f64>,
}

impl StickingModel {
    /// Object centre at `(b, y0)` in the robot frame (m).
    pub fn new(b: f64, y0: f64) -> Result<Self, Error> {
        Ok(StickingModel {
            d: Vector2::new(
                positive("contact distance b", b)?,
                finite("lateral offset", y0)?,
            ),
        })
    }

    /// Object centre straight ahead at distance `b`.
    pub fn centred(b: f64) -> Result<Self, Error> {
        Self::new(b, 0.0)
    }

    /// The object centre in the robot frame.
    pub fn offset(&self) -> Vector2<f64> {
        self.d
    }

    /// The pushing state of a robot at `robot` (world frame).
    pub fn object_state(&self, robot: Pose2) -> Pose2 {
        let (s, c) = robot.theta.sin_cos();
        Pose2 {
            x: robot.x + c * self.d.x - s * self.d.y,
            y: robot.y + s * self.d.x + c * self.d.y,
            theta: robot.theta,
        }
    }

    /// The robot pose (world frame) holding the object at pushing state `state`.
    pub fn robot_pose(&self, state: Pose2) -> Pose2 {
        let (s, c) = state.theta.sin_cos();
        Pose2 {
            x: state.x - (c * self.d.x - s * self.d.y),
            y: state.y - (s * self.d.x + c * self.d.y),
            theta: state.theta,
        }
    }

    /// `(ẋ_o, ẏ_o, θ̇)`.
    pub fn derivative(&self, state: Pose2, u: Unicycle) -> Vector3<f64> {
        let (s, c) = state.theta.sin_cos();
        let rd_perp = Vector2::new(-(s * self.d.x + c * self.d.y), c * self.d.x - s * self.d.y);
        Vector3::new(
            u.v * c + u.omega * rd_perp.x,
            u.v * s + u.omega * rd_perp.y,
            u.omega,
        )
    }

    /// Continuous-time Jacobians `A = ∂f/∂x`, `B = ∂f/∂u` at `(state, u)`.
    pub fn continuous_jacobians(
        &self,
        state: Pose2,
        u: Unicycle,
    ) -> (Matrix3<f64>, Matrix3x2<f64>) {
        let (s, c) = state.theta.sin_cos();
        let (b, y0) = (self.d.x, self.d.y);
        let a = Matrix3::new(
            0.0,
            0.0,
            -u.v * s - u.omega * (b * c - y0 * s),
            0.0,
            0.0,
            u.v * c - u.omega * (b * s + y0 * c),
            0.0,
            0.0,
            0.0,
        );
        let bm = Matrix3x2::new(c, -(b * s + y0 * c), s, b * c - y0 * s, 0.0, 1.0);
        (a, bm)
    }

    /// The state after `dt` seconds of constant `u`, exactly (the robot drives an arc).
    pub fn step(&self, state: Pose2, u: Unicycle, dt: f64) -> Pose2 {
        let robot = self.robot_pose(state);
        self.object_state(crate::integrate_arc(robot, u, dt))
    }

    /// Discrete-time Jacobians of the step of length `dt` at `(state, u)`.
    pub fn discrete_jacobians(
        &self,
        state: Pose2,
        u: Unicycle,
        dt: f64,
        method: Discretization,
    ) -> (Matrix3<f64>, Matrix3x2<f64>) {
        match method {
            Discretization::ForwardEuler => {
                let (a, b) = self.continuous_jacobians(state, u);
                (Matrix3::identity() + a * dt, b * dt)
            }
            Discretization::Exact => self.exact_jacobians(state, u, dt),
        }
    }

    fn exact_jacobians(
        &self,
        state: Pose2,
        u: Unicycle,
        dt: f64,
    ) -> (Matrix3<f64>, Matrix3x2<f64>) {
        // p_o' = p_o − R(θ)d + v·(S, C) + R(θ')d with θ' = θ + ω dt and
        // (S, C) = dt·sinc(φ)·(cos(θ+φ), sin(θ+φ)), φ = ω dt / 2.
        let theta = state.theta;
        let theta1 = normalize_angle(theta + u.omega * dt);
        let (sv, cv) = arc_chord(theta, u.omega, dt);
        let rperp = |t: f64| {
            let (s, c) = t.sin_cos();
            Vector2::new(-(s * self.d.x + c * self.d.y), c * self.d.x - s * self.d.y)
        };
        let (r0, r1) = (rperp(theta), rperp(theta1));
        // ∂/∂θ: −R'(θ)d + v·(−C, S) + R'(θ')d
        let dth = Vector2::new(-r0.x - u.v * cv + r1.x, -r0.y + u.v * sv + r1.y);
        let phi = 0.5 * u.omega * dt;
        let (sp, cp) = (theta + phi).sin_cos();
        let (k, dk) = (sinc(phi), sinc_derivative(phi));
        let half = 0.5 * dt * dt;
        let ds_dw = half * (dk * cp - k * sp);
        let dc_dw = half * (dk * sp + k * cp);
        let dw = Vector2::new(u.v * ds_dw + dt * r1.x, u.v * dc_dw + dt * r1.y);
        let a = Matrix3::new(1.0, 0.0, dth.x, 0.0, 1.0, dth.y, 0.0, 0.0, 1.0);
        let b = Matrix3x2::new(sv, dw.x, cv, dw.y, 0.0, dt);
        (a, b)
    }
}
