//! A quasi-static simulation of a robot pushing a polygonal object among rigid obstacles.

use crate::collide::{manifold, overlap, penetration, place, Manifold};
use crate::error::{at_most, finite, non_negative, positive, Error};
use crate::pose::arc_chord;
use crate::rng::SplitMix64;
use crate::settings::Validate;
use crate::shape::convex_ccw;
use crate::{normalize_angle, ObjectShape, Pose2, PusherGeometry, Unicycle};
use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// Standard deviations of motion-capture noise added by [`QuasiStaticPlant::measure`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseNoise {
    /// Position noise, per axis (m).
    pub position: f64,
    /// Heading noise (rad).
    pub heading: f64,
}

impl PoseNoise {
    /// `pose` as a motion-capture system would report it: Gaussian noise drawn from `rng`
    /// on x, y and the heading, in that order.
    ///
    /// ```
    /// use push_mechanics::{Pose2, PoseNoise, SplitMix64};
    /// let noise = PoseNoise { position: 0.002, heading: 0.02 };
    /// let pose = Pose2::new(1.0, 2.0, 0.5)?;
    /// let seen = noise.sample(pose, &mut SplitMix64::new(7));
    /// assert_eq!(seen, noise.sample(pose, &mut SplitMix64::new(7))); // seeded
    /// assert!(seen.distance(pose) < 0.02 && seen != pose);
    /// assert_eq!(PoseNoise::default().sample(pose, &mut SplitMix64::new(7)), pose);
    /// # Ok::<(), push_mechanics::Error>(())
    /// ```
    pub fn sample(&self, pose: Pose2, rng: &mut SplitMix64) -> Pose2 {
        Pose2 {
            x: pose.x + self.position * rng.gaussian(),
            y: pose.y + self.position * rng.gaussian(),
            theta: normalize_angle(pose.theta + self.heading * rng.gaussian()),
        }
    }
}

/// The plant's own physical parameters: they may differ from those the planner and the
/// MPC assume (wrong friction, as in the paper's problem statement).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// Pusher–object Coulomb friction μ_c (at the bumper and anywhere on the footprint).
    pub mu_contact: f64,
    /// Object–floor friction μ_g: sets the force scale f_max = μ_g m g.
    pub mu_ground: f64,
    /// Object mass (kg).
    pub object_mass: f64,
    /// Limit-surface constant c (m); `None` uses the shape's (uniform pressure).
    pub limit_surface_c: Option<f64>,
    /// Longest internal integration step (s).
    pub max_substep: f64,
    /// Measurement noise of [`QuasiStaticPlant::measure`].
    pub noise: PoseNoise,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl Default for PlantParams {
    /// The authors' friction (μ_c = 0.2, μ_g = 0.35), a 100 g box, 1 ms steps, no noise.
    fn default() -> Self {
        PlantParams {
            mu_contact: 0.2,
            mu_ground: 0.35,
            object_mass: 0.1,
            limit_surface_c: None,
            max_substep: 1e-3,
            noise: PoseNoise::default(),
            seed: 0,
        }
    }
}

/// What one contact point did during a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ContactMode {
    /// Touching and moving with the robot.
    Sticking,
    /// Touching and slipping towards the contact tangent's positive direction.
    SlidingPositive,
    /// Touching and slipping towards the tangent's negative direction.
    SlidingNegative,
    /// Touching (within the margin) but moving apart or at rest.
    Separating,
}

/// The contact between robot and object after a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactState {
    /// Contact points (world frame), up to two.
    pub points: [Vector2<f64>; 2],
    /// What each point did.
    pub modes: [Option<ContactMode>; 2],
    /// Unit normal from robot into object (world frame).
    pub normal: Vector2<f64>,
    /// Normal force the robot applies, summed over the points (N).
    pub normal_force: f64,
}

impl ContactState {
    /// `true` if the robot pushes the object (some point sticks or slides).
    pub fn pushing(&self) -> bool {
        self.modes
            .iter()
            .flatten()
            .any(|m| *m != ContactMode::Separating)
    }
    /// `true` if every pushing point sticks.
    pub fn sticking(&self) -> bool {
        self.pushing()
            && self
                .modes
                .iter()
                .flatten()
                .all(|m| matches!(m, ContactMode::Sticking | ContactMode::Separating))
    }
}

/// What happened during [`QuasiStaticPlant::step`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepOutcome {
    /// The contact at the end of the step.
    pub contact: ContactState,
    /// The robot would have entered this obstacle, so it stopped.
    pub robot_collision: Option<usize>,
    /// The object would have entered this obstacle, so it and the robot stopped.
    pub object_collision: Option<usize>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Shove {
    start: f64,
    end: f64,
    twist: Vector3<f64>,
}

#[derive(Debug, Clone)]
struct Obstacle {
    vertices: Vec<Vector2<f64>>,
    /// `[x0, y0, x1, y1]`: walls are long and thin, so a box culls far better than a circle.
    aabb: [f64; 4],
}

const MARGIN: f64 = 1e-3;

/// A robot with a flat bumper pushing a convex object on a floor, quasi-statically.
///
/// State: robot pose and object pose (world frame, the object's at its centroid), and the
/// robot's actual (v, ω), which follows commands within the acceleration limits.
///
/// Each internal step (≤ `max_substep`):
/// 1. contact between the robot's whole footprint and the object is found (separating
///    axes; a face contact is its two end points);
/// 2. the object's twist comes from the contact wrench through an ellipsoidal limit surface,
///    `ξ ∝ (f_x, f_y, m / c²)`, with each point sticking, sliding (Coulomb, μ_c) or
///    separating, the mode chosen by complementarity among the few combinations; a gap
///    closes but never turns into penetration;
/// 3. robot and object move by exact constant-twist motions; a move into an obstacle is not
///    made and is reported instead.
///
/// Inside the motion cone the object moves exactly as the rigid sticking model says; outside
/// it, it slides. Noise ([`measure`](Self::measure)) is deterministic for a seed.
///
/// ```
/// use push_mechanics::*;
/// let shape = ObjectShape::square(0.09).unwrap();
/// let robot = PusherGeometry::turtlebot3_burger();
/// let object = Pose2::new(0.5, 0.0, 0.0).unwrap();
/// let start = ideal_robot_pose(object, &shape, 2, &robot).unwrap();
/// let mut plant = QuasiStaticPlant::new(shape, robot, PlantParams::default(), start, object).unwrap();
/// plant.set_velocity(Unicycle::new(0.05, 0.0)).unwrap();
/// for _ in 0..100 {
///     plant.step(0.01, Unicycle::new(0.05, 0.0)).unwrap();
/// }
/// assert!((plant.object().x - 0.55).abs() < 1e-9); // pushed 5 cm straight
/// assert!(plant.object().y.abs() < 1e-12 && plant.object().theta.abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct QuasiStaticPlant {
    shape: ObjectShape,
    pusher: PusherGeometry,
    params: PlantParams,
    c: f64,
    obstacles: Vec<Obstacle>,
    robot: Pose2,
    object: Pose2,
    velocity: Unicycle,
    time: f64,
    shoves: Vec<Shove>,
    rng: SplitMix64,
    last_mode: Option<usize>,
    robot_world: Vec<Vector2<f64>>,
    object_world: Vec<Vector2<f64>>,
    scratch: Vec<Vector2<f64>>,
    contact: ContactState,
}

impl QuasiStaticPlant {
    /// A plant with robot and object at the given world poses. Fails on invalid parameters
    /// or poses, or if the robot overlaps the object.
    pub fn new(
        shape: ObjectShape,
        pusher: PusherGeometry,
        params: PlantParams,
        robot: Pose2,
        object: Pose2,
    ) -> Result<Self, Error> {
        let params = params.validated()?;
        let c = params.limit_surface_c.unwrap_or(shape.limit_surface_c());
        let mut plant = QuasiStaticPlant {
            rng: SplitMix64::new(params.seed),
            shape,
            pusher,
            params,
            c,
            obstacles: Vec::new(),
            robot: robot.validated()?,
            object: object.validated()?,
            velocity: Unicycle::STOP,
            time: 0.0,
            shoves: Vec::new(),
            last_mode: None,
            robot_world: Vec::new(),
            object_world: Vec::new(),
            scratch: Vec::new(),
            contact: ContactState::default(),
        };
        plant.place_bodies();
        if penetration(&plant.robot_world, &plant.object_world) > MARGIN {
            return Err(Error::Overlap("the robot"));
        }
        Ok(plant)
    }

    /// Adds a rigid convex obstacle (world-frame vertices). Fails on a bad polygon or if it
    /// overlaps the robot or the object now. Returns its index, used in [`StepOutcome`].
    pub fn add_obstacle(&mut self, vertices: &[[f64; 2]]) -> Result<usize, Error> {
        let vertices = convex_ccw(vertices)?;
        let aabb = aabb(&vertices);
        if overlap(&vertices, &self.robot_world, 0.0) {
            return Err(Error::Overlap("an obstacle (robot inside it)"));
        }
        if overlap(&vertices, &self.object_world, 0.0) {
            return Err(Error::Overlap("an obstacle"));
        }
        self.obstacles.push(Obstacle { vertices, aabb });
        Ok(self.obstacles.len() - 1)
    }

    /// Robot pose (world frame, axle centre).
    pub fn robot(&self) -> Pose2 {
        self.robot
    }
    /// Object pose (world frame, centroid).
    pub fn object(&self) -> Pose2 {
        self.object
    }
    /// The robot's actual velocity.
    pub fn velocity(&self) -> Unicycle {
        self.velocity
    }
    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }
    /// The contact after the last step.
    pub fn contact(&self) -> ContactState {
        self.contact
    }
    /// The object's shape.
    pub fn shape(&self) -> &ObjectShape {
        &self.shape
    }
    /// The robot's geometry.
    pub fn pusher(&self) -> &PusherGeometry {
        &self.pusher
    }
    /// The plant's parameters.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// Sets the robot's actual velocity at once (for starting a test mid-motion).
    pub fn set_velocity(&mut self, u: Unicycle) -> Result<(), Error> {
        self.velocity = self.clamp(u.validated()?);
        Ok(())
    }

    /// Moves the object to `pose` (world frame) at once: the paper's "malicious actor"
    /// picking it up and putting it down. Fails, leaving it in place, if it would overlap
    /// the robot or an obstacle.
    pub fn displace_object(&mut self, pose: Pose2) -> Result<(), Error> {
        let pose = pose.validated()?;
        place(self.shape.vertices(), pose, &mut self.scratch);
        if penetration(&self.scratch, &self.robot_world) > MARGIN {
            return Err(Error::Overlap("the robot"));
        }
        if self
            .obstacles
            .iter()
            .any(|o| overlap(&o.vertices, &self.scratch, 0.0))
        {
            return Err(Error::Overlap("an obstacle"));
        }
        self.object = pose;
        std::mem::swap(&mut self.object_world, &mut self.scratch);
        Ok(())
    }

    /// Puts robot and object at `robot` and `object` (world frame) at rest, as a study
    /// does to start from a chosen state (e.g. the robot placed in contact with a displaced
    /// object). Fails, leaving both in place, on an invalid pose or if the two overlap each
    /// other or an obstacle.
    ///
    /// ```
    /// use push_mechanics::*;
    /// let shape = ObjectShape::square(0.09)?;
    /// let pusher = PusherGeometry::turtlebot3_burger();
    /// let mut plant = QuasiStaticPlant::new(shape.clone(), pusher.clone(), PlantParams::default(),
    ///     Pose2::new(-1.0, 0.0, 0.0)?, Pose2::new(0.5, 0.0, 0.0)?)?;
    /// let object = Pose2::new(0.2, 0.1, 0.3)?;
    /// let robot = ideal_robot_pose(object, &shape, 2, &pusher)?;
    /// plant.place(robot, object)?;
    /// assert_eq!((plant.robot(), plant.object()), (robot, object));
    /// assert!(plant.place(object, object).is_err()); // overlapping
    /// # Ok::<(), push_mechanics::Error>(())
    /// ```
    pub fn place(&mut self, robot: Pose2, object: Pose2) -> Result<(), Error> {
        let mut placed = self.clone();
        placed.robot = robot.validated()?;
        placed.object = object.validated()?;
        placed.place_bodies();
        if penetration(&placed.robot_world, &placed.object_world) > MARGIN {
            return Err(Error::Overlap("the robot"));
        }
        for body in [&placed.robot_world, &placed.object_world] {
            if placed
                .obstacles
                .iter()
                .any(|o| overlap(&o.vertices, body, 0.0))
            {
                return Err(Error::Overlap("an obstacle"));
            }
        }
        placed.velocity = Unicycle::STOP;
        placed.contact = ContactState::default();
        placed.last_mode = None;
        *self = placed;
        Ok(())
    }

    /// Shoves the object with a hand: from `start` for `duration` seconds (plant time) its
    /// centre moves at `velocity` (m/s, world frame) and it turns at `omega` (rad/s),
    /// whatever the robot does, except that it stops short of the robot and of obstacles.
    pub fn shove_object(
        &mut self,
        start: f64,
        duration: f64,
        velocity: Vector2<f64>,
        omega: f64,
    ) -> Result<(), Error> {
        let start = finite("shove start", start)?;
        let duration = positive("shove duration", duration)?;
        finite("shove velocity", velocity.x)?;
        finite("shove velocity", velocity.y)?;
        finite("shove omega", omega)?;
        self.shoves.push(Shove {
            start,
            end: start + duration,
            twist: Vector3::new(velocity.x, velocity.y, omega),
        });
        Ok(())
    }

    /// Robot and object poses as a motion-capture system would report them: the true poses
    /// plus Gaussian noise of [`PlantParams::noise`], from the plant's seeded generator.
    pub fn measure(&mut self) -> (Pose2, Pose2) {
        let n = self.params.noise;
        let r = n.sample(self.robot, &mut self.rng);
        let o = n.sample(self.object, &mut self.rng);
        (r, o)
    }

    fn clamp(&self, u: Unicycle) -> Unicycle {
        let l = self.pusher.limits();
        Unicycle::new(
            u.v.clamp(-l.v_max, l.v_max),
            u.omega.clamp(-l.omega_max, l.omega_max),
        )
    }

    fn place_bodies(&mut self) {
        place(self.pusher.footprint(), self.robot, &mut self.robot_world);
        place(self.shape.vertices(), self.object, &mut self.object_world);
    }

    /// Advances `dt` seconds with the command `u` (clamped to the velocity limits and
    /// reached within the acceleration limits). Fails on `dt ≤ 0` or non-finite input.
    pub fn step(&mut self, dt: f64, u: Unicycle) -> Result<StepOutcome, Error> {
        let dt = at_most("plant step dt", positive("plant step dt", dt)?, 1e3)?;
        let target = self.clamp(u.validated()?);
        let n = (dt / self.params.max_substep).ceil().max(1.0);
        if n > 1e7 {
            return Err(Error::NotPositive {
                what: "plant step dt / max_substep below 1e7: dt",
                value: dt,
            });
        }
        let h = dt / n;
        let mut outcome = StepOutcome::default();
        for _ in 0..n as usize {
            self.substep(h, target, &mut outcome);
        }
        outcome.contact = self.contact;
        Ok(outcome)
    }

    fn substep(&mut self, h: f64, target: Unicycle, outcome: &mut StepOutcome) {
        let l = self.pusher.limits();
        let dv = (target.v - self.velocity.v).clamp(-l.accel_max * h, l.accel_max * h);
        let dw = (target.omega - self.velocity.omega).clamp(-l.alpha_max * h, l.alpha_max * h);
        self.velocity = Unicycle::new(self.velocity.v + dv, self.velocity.omega + dw);
        let u = self.velocity;

        // The object's twist (world frame, about its centre).
        let shove = self
            .shoves
            .iter()
            .find(|s| s.start <= self.time && self.time < s.end)
            .map(|s| s.twist);
        let contact = manifold(&self.robot_world, &self.object_world, MARGIN);
        let xi = match shove {
            Some(t) => t,
            None => match &contact {
                Some(m) => self.solve(m, u, h),
                None => {
                    self.contact = ContactState::default();
                    Vector3::zeros()
                }
            },
        };
        if contact.is_none() {
            self.contact = ContactState::default();
        }

        let robot_next = crate::integrate_arc(self.robot, u, h);
        let object_next = advance(self.object, xi, h);
        place(self.pusher.footprint(), robot_next, &mut self.scratch);
        if let Some(i) = self.hit(&self.scratch) {
            outcome.robot_collision = Some(i);
            self.velocity = Unicycle::STOP;
            self.time += h;
            return;
        }
        let robot_world_next = std::mem::take(&mut self.scratch);
        place(self.shape.vertices(), object_next, &mut self.scratch);
        let blocked = self.hit(&self.scratch);
        let into_robot = shove.is_some()
            && penetration(&robot_world_next, &self.scratch)
                > penetration(&self.robot_world, &self.object_world).max(1e-4);
        if let Some(i) = blocked {
            outcome.object_collision = Some(i);
            self.velocity = Unicycle::STOP;
            self.scratch = robot_world_next;
        } else if into_robot {
            // The hand cannot push the object through the robot: only the robot moves,
            // unless that too would overlap.
            self.scratch = robot_world_next;
            if penetration(&self.scratch, &self.object_world) <= MARGIN {
                self.robot = robot_next;
                std::mem::swap(&mut self.robot_world, &mut self.scratch);
            }
        } else {
            self.robot = robot_next;
            self.object = object_next;
            self.robot_world = robot_world_next;
            std::mem::swap(&mut self.object_world, &mut self.scratch);
        }
        self.time += h;
    }

    fn hit(&self, body: &[Vector2<f64>]) -> Option<usize> {
        let b = aabb(body);
        self.obstacles.iter().position(|o| {
            let a = o.aabb;
            a[0] <= b[2]
                && b[0] <= a[2]
                && a[1] <= b[3]
                && b[1] <= a[3]
                && overlap(&o.vertices, body, 1e-9)
        })
    }

    /// The quasi-static object twist for contact `m` and robot velocity `u` over `h`.
    fn solve(&mut self, m: &Manifold, u: Unicycle, h: f64) -> Vector3<f64> {
        let n = m.normal;
        let t = Vector2::new(-n.y, n.x);
        let (s, c) = self.robot.theta.sin_cos();
        let centre = self.object.position();
        let mu = self.params.mu_contact;
        let c2 = self.c * self.c;
        let mut rows = [Point::default(); 2];
        for (row, &(p, gap)) in rows.iter_mut().zip(&m.points[..m.count]) {
            let r = p - centre;
            let arm = p - self.robot.position();
            let vr = Vector2::new(u.v * c - u.omega * arm.y, u.v * s + u.omega * arm.x);
            *row = Point {
                wn: Vector3::new(n.x, n.y, r.perp(&n)),
                wt: Vector3::new(t.x, t.y, r.perp(&t)),
                an: n.dot(&vr) - if gap >= 0.0 { gap / h } else { 0.2 * gap / h },
                at: t.dot(&vr),
            };
        }
        let pts = &rows[..m.count];
        let metric = Vector3::new(1.0, 1.0, 1.0 / c2);
        let combos = if m.count == 1 { 4 } else { 16 };
        let mut best: Option<(f64, usize, Vector3<f64>, [f64; 4])> = None;
        let first = self.last_mode.filter(|&k| k < combos);
        for combo in first.into_iter().chain(0..combos) {
            if let Some((xi, lambda, violation)) = try_modes(pts, combo, mu, &metric) {
                if violation <= 1e-12 {
                    best = Some((violation, combo, xi, lambda));
                    break;
                }
                if best.is_none_or(|b| violation < b.0) {
                    best = Some((violation, combo, xi, lambda));
                }
            }
        }
        let Some((_, combo, xi, lambda)) = best else {
            return Vector3::zeros();
        };
        self.last_mode = Some(combo);
        let mut state = ContactState {
            normal: n,
            ..ContactState::default()
        };
        // Force scale: the wrench lies on the limit surface, |F|_LS = 1, when the object moves.
        let f_max = self.params.mu_ground * self.params.object_mass * 9.81;
        let speed = (xi.x * xi.x + xi.y * xi.y + c2 * xi.z * xi.z).sqrt();
        let scale = if speed > 1e-12 { f_max / speed } else { 0.0 };
        for k in 0..m.count {
            state.points[k] = m.points[k].0;
            let mode = mode_of(combo, k);
            let slip = pts[k].wt.dot(&xi) - pts[k].at;
            state.modes[k] = Some(match mode {
                Mode::Separate => ContactMode::Separating,
                Mode::Stick => ContactMode::Sticking,
                Mode::Slide(_) if slip > 0.0 => ContactMode::SlidingPositive,
                Mode::Slide(_) => ContactMode::SlidingNegative,
            });
            state.normal_force += scale * lambda[2 * k];
        }
        self.contact = state;
        xi
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Point {
    wn: Vector3<f64>,
    wt: Vector3<f64>,
    /// Robot's normal velocity at the point, less the gap-closing allowance.
    an: f64,
    /// Robot's tangential velocity at the point.
    at: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Separate,
    Stick,
    Slide(f64),
}

/// Mode combinations, most likely first: stick, slide either way, separate.
fn mode_of(combo: usize, k: usize) -> Mode {
    match (combo >> (2 * k)) & 3 {
        0 => Mode::Stick,
        1 => Mode::Slide(1.0),
        2 => Mode::Slide(-1.0),
        _ => Mode::Separate,
    }
}

/// Solves one mode combination; returns the twist, the (λ_n, λ_t) per point and how much
/// the combination's inequalities are violated (0: consistent).
fn try_modes(
    pts: &[Point],
    combo: usize,
    mu: f64,
    metric: &Vector3<f64>,
) -> Option<(Vector3<f64>, [f64; 4], f64)> {
    // Columns (wrench directions) and equations (velocity rows), at most 4 each.
    let mut cols = [Vector3::zeros(); 4];
    let mut eq_rows = [Vector3::zeros(); 4];
    let mut rhs = [0.0; 4];
    let mut k_cols = 0;
    // Sticking points on one face share their tangential wrench column: merge them.
    let modes = [mode_of(combo, 0), mode_of(combo, 1)];
    let stick_count = (0..pts.len()).filter(|&k| modes[k] == Mode::Stick).count();
    let merge = stick_count == 2 && (pts[0].wt - pts[1].wt).norm() < 1e-9;
    for (k, p) in pts.iter().enumerate() {
        match modes[k] {
            Mode::Separate => {}
            Mode::Stick => {
                cols[k_cols] = p.wn;
                eq_rows[k_cols] = p.wn;
                rhs[k_cols] = p.an;
                k_cols += 1;
                if !(merge && k == 1) {
                    cols[k_cols] = p.wt;
                    eq_rows[k_cols] = p.wt;
                    rhs[k_cols] = p.at;
                    k_cols += 1;
                }
            }
            Mode::Slide(sigma) => {
                cols[k_cols] = p.wn - sigma * mu * p.wt;
                eq_rows[k_cols] = p.wn;
                rhs[k_cols] = p.an;
                k_cols += 1;
            }
        }
    }
    let mut lambda_cols = [0.0; 4];
    let xi = if k_cols == 0 {
        Vector3::zeros()
    } else {
        let mut g = [[0.0; 5]; 4];
        for i in 0..k_cols {
            for j in 0..k_cols {
                g[i][j] = eq_rows[i].component_mul(metric).dot(&cols[j]);
            }
            g[i][4] = rhs[i];
        }
        solve_dense(&mut g, k_cols, &mut lambda_cols)?;
        let mut xi = Vector3::zeros();
        for j in 0..k_cols {
            xi += cols[j] * lambda_cols[j];
        }
        xi.component_mul(metric)
    };
    // Unpack (λ_n, λ_t) per point and measure violations.
    let mut lambda = [0.0; 4];
    let mut violation = 0.0;
    let mut j = 0;
    let scale = pts
        .iter()
        .map(|p| p.an.abs() + p.at.abs())
        .fold(1e-9, f64::max);
    let mut shared_t = 0.0;
    for (k, p) in pts.iter().enumerate() {
        let vn = p.wn.dot(&xi) - p.an;
        let vt = p.wt.dot(&xi) - p.at;
        match modes[k] {
            Mode::Separate => violation += (-vn).max(0.0) / scale,
            Mode::Stick => {
                let ln = lambda_cols[j];
                j += 1;
                let lt = if merge && k == 1 {
                    0.0
                } else {
                    j += 1;
                    lambda_cols[j - 1]
                };
                lambda[2 * k] = ln;
                lambda[2 * k + 1] = lt;
                violation += (-ln).max(0.0);
                if merge {
                    shared_t += lt;
                } else {
                    violation += (lt.abs() - mu * ln).max(0.0);
                }
            }
            Mode::Slide(sigma) => {
                let ln = lambda_cols[j];
                j += 1;
                lambda[2 * k] = ln;
                lambda[2 * k + 1] = -sigma * mu * ln;
                violation += (-ln).max(0.0);
                // The slip must go the way the friction opposes (strictly, or it sticks).
                if sigma * vt <= 1e-12 * scale {
                    violation += (1e-12 * scale - sigma * vt) / scale + 1e-9;
                }
            }
        }
    }
    if merge {
        violation += (shared_t.abs() - mu * (lambda[0] + lambda[2])).max(0.0);
    }
    Some((xi, lambda, violation))
}

/// Gaussian elimination with partial pivoting on an `n × n` system stored as `[A | b]`.
fn solve_dense(g: &mut [[f64; 5]; 4], n: usize, x: &mut [f64; 4]) -> Option<()> {
    let norm = g
        .iter()
        .take(n)
        .flat_map(|r| r[..n].iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for col in 0..n {
        let pivot = (col..n).max_by(|&a, &b| g[a][col].abs().total_cmp(&g[b][col].abs()))?;
        if g[pivot][col].abs() <= 1e-12 * norm.max(1e-300) {
            return None;
        }
        g.swap(col, pivot);
        let pivot_row = g[col];
        for row in g.iter_mut().take(n).skip(col + 1) {
            let f = row[col] / pivot_row[col];
            for (x, p) in row[col..n].iter_mut().zip(&pivot_row[col..n]) {
                *x -= f * p;
            }
            row[4] -= f * pivot_row[4];
        }
    }
    for row in (0..n).rev() {
        let mut s = g[row][4];
        for k in row + 1..n {
            s -= g[row][k] * x[k];
        }
        x[row] = s / g[row][row];
    }
    Some(())
}

/// The pose after moving `h` seconds with a constant *body* twist equal to the world twist
/// `xi` (about the centre) at the start: the same exact motion the robot's arcs make.
fn advance(pose: Pose2, xi: Vector3<f64>, h: f64) -> Pose2 {
    let (s, c) = pose.theta.sin_cos();
    // Body-frame velocity.
    let (u, w) = (c * xi.x + s * xi.y, -s * xi.x + c * xi.y);
    let (sa, ca) = arc_chord(0.0, xi.z, h);
    let (dx, dy) = (sa * u - ca * w, ca * u + sa * w);
    Pose2 {
        x: pose.x + c * dx - s * dy,
        y: pose.y + s * dx + c * dy,
        theta: normalize_angle(pose.theta + xi.z * h),
    }
}

fn aabb(points: &[Vector2<f64>]) -> [f64; 4] {
    points
        .iter()
        .fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |a, p| {
            [a[0].min(p.x), a[1].min(p.y), a[2].max(p.x), a[3].max(p.y)]
        })
}

impl Validate for PlantParams {
    type Error = Error;
    /// Checks every parameter.
    fn validate(&self) -> Result<(), Error> {
        // Bounds far past physical values, so that nothing derived from them overflows.
        at_most(
            "plant mu_contact",
            non_negative("plant mu_contact", self.mu_contact)?,
            1e3,
        )?;
        at_most(
            "plant mu_ground",
            positive("plant mu_ground", self.mu_ground)?,
            1e3,
        )?;
        at_most(
            "object mass",
            positive("object mass", self.object_mass)?,
            1e6,
        )?;
        if let Some(c) = self.limit_surface_c {
            at_most(
                "plant limit-surface constant",
                positive("plant limit-surface constant", c)?,
                1e6,
            )?;
        }
        at_most(
            "max substep",
            positive("max substep", self.max_substep)?,
            1.0,
        )?;
        at_most(
            "position noise",
            non_negative("position noise", self.noise.position)?,
            1.0,
        )?;
        at_most(
            "heading noise",
            non_negative("heading noise", self.noise.heading)?,
            1.0,
        )?;
        Ok(())
    }
}
