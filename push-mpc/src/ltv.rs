//! The LTV-MPC: linearise the sticking model along the reference, solve a sparse QP.

use crate::config::MpcConfig;
use crate::qp::{Limits, Pattern, Qp};
use crate::Error;
use clarabel::solver::SolverStatus;
use push_mechanics::{
    normalize_angle, ConvexPolygon, Discretization, Pose2, ReferenceTrajectory, Unicycle, Vector2,
};
use std::time::{Duration, Instant};

/// How the solver finished when it returned a usable solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveStatus {
    /// Solved to full accuracy.
    Solved,
    /// Solved to reduced accuracy (accepted).
    AlmostSolved,
    /// The iteration limit or the deadline was hit, and the last iterate satisfies every
    /// constraint to 1e-4: used as it is.
    LastIterate,
    /// This solve missed (limit hit with an infeasible iterate, or a numerical failure):
    /// the previous solution, shifted to this window, is returned. Its prediction is not a
    /// fresh one: feasibility checks should treat it as "no verdict".
    Shifted,
}

impl SolveStatus {
    /// Whether this solution comes from a solve of this window (not [`SolveStatus::Shifted`]).
    pub fn is_fresh(self) -> bool {
        self != SolveStatus::Shifted
    }
}

/// One MPC solution.
#[derive(Debug, Clone, PartialEq)]
pub struct MpcSolution {
    /// The command to apply now (clamped to the bounds and the motion cone).
    pub command: Unicycle,
    /// The whole optimal input sequence, N commands.
    pub inputs: Vec<Unicycle>,
    /// Predicted pushing states (object centre, robot heading; world frame), N + 1 of them,
    /// from the current state: the sticking model rolled out under `inputs`.
    pub prediction: Vec<Pose2>,
    /// Predicted robot poses (world frame), N + 1.
    pub robot_prediction: Vec<Pose2>,
    /// The reference window the prediction was compared with, N + 1 states.
    pub reference: Vec<Pose2>,
    /// QP objective.
    pub cost: f64,
    /// Solver status.
    pub status: SolveStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Time for linearisation, data update and solve (reported only: nothing decides on it).
    pub solve_time: Duration,
    /// Largest obstacle-constraint slack used (m): 0 when every footprint keeps its margin.
    pub max_slack: f64,
}

/// Linear time-varying MPC that makes a pushed object track a [`ReferenceTrajectory`].
///
/// State: the pushing state (object centre, robot heading). Input: the robot's (v, ω). At
/// each solve the sticking model is linearised around the reference window (not the current
/// state) with exact discretisation, and a sparse QP over deviations from the reference is
/// solved by one kept clarabel solver whose data is updated in place:
///
/// * cost `Σ δxᵀQδx + δuᵀRδu + δx_Nᵀ Q_N δx_N + ρ Σ s`,
/// * dynamics `δx_{k+1} = A_k δx_k + B_k δu_k + r_k` (`r_k`: the reference's own model error),
/// * `0 ≤ v ≤ v_max`, `|ω| ≤ ω_max`, optional rate bounds, motion cone `−v/R_R ≤ ω ≤ v/R_L`,
/// * obstacles: for every step and footprint circle, the half-plane through the nearest
///   obstacle point, `nᵀ(c − o) ≥ radius + margin − s`, `s ≥ 0` (exact penalty ρ, so the
///   problem stays feasible when a footprint is already too close).
///
/// The window starts at a reference index chosen by the caller: by time
/// ([`ReferenceTrajectory::index_at`]) while tracking, which keeps the reference's timing;
/// by [`ReferenceTrajectory::nearest_index`] when rejoining after a reposition. A window past
/// the reference's end is padded with its final pose at zero velocity.
///
/// ```
/// use push_mpc::{LtvMpc, MpcConfig};
/// use push_mechanics::{Pose2, ReferenceTrajectory, Unicycle};
///
/// let config = MpcConfig::builder().build().unwrap();
/// let model = *config.model();
/// let reference = ReferenceTrajectory::from_commands(
///     Pose2::default(), &[Unicycle::new(0.05, 0.02); 100], 0.1, &model, 2).unwrap();
/// let mut mpc = LtvMpc::new(config).unwrap();
/// // 1 cm to the left of the reference: the MPC steers back right.
/// let state = Pose2::new(0.0, 0.01, 0.0).unwrap();
/// let solution = mpc.solve(state, &reference, 0, &[]).unwrap();
/// assert!(solution.command.v > 0.0 && solution.command.omega < 0.02);
/// assert_eq!(solution.prediction.len(), 26);
/// ```
pub struct LtvMpc {
    /// With the obstacle rows.
    full: Core,
    /// Without them, for windows where no obstacle is near: a smaller QP.
    free: Core,
    /// The last fresh solution's inputs and reference window, for bridging misses.
    last: Option<Kept>,
    /// Consecutive misses bridged so far.
    misses: u32,
}

/// The sticking model rolled out from `state` under `inputs`: pushing states and robot
/// poses, one more than the inputs.
fn rollout(
    model: &push_mechanics::StickingModel,
    state: Pose2,
    inputs: &[Unicycle],
    dt: f64,
) -> (Vec<Pose2>, Vec<Pose2>) {
    let mut prediction = Vec::with_capacity(inputs.len() + 1);
    let mut s = state;
    prediction.push(s);
    for u in inputs {
        s = model.step(s, *u, dt);
        prediction.push(s);
    }
    let robot = prediction.iter().map(|p| model.robot_pose(*p)).collect();
    (prediction, robot)
}

/// What a miss needs of the last fresh solution; its buffers are reused solve to solve.
#[derive(Debug, Clone)]
struct Kept {
    start: usize,
    key: ReferenceKey,
    inputs: Vec<Unicycle>,
    reference: Vec<Pose2>,
    max_slack: f64,
}

/// Enough of a reference to tell whether a kept solution was computed on it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ReferenceKey {
    t0: f64,
    len: usize,
    side: usize,
}

impl ReferenceKey {
    fn of(r: &ReferenceTrajectory) -> Self {
        ReferenceKey {
            t0: r.first().t,
            len: r.len(),
            side: r.side(),
        }
    }
}

/// One QP of fixed structure and its solver.
struct Core {
    config: MpcConfig,
    qp: Qp,
    layout: Layout,
    a_values: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    x: Vec<f64>,
    previous: Option<Unicycle>,
}

/// Where variables and rows live.
#[derive(Debug, Clone, Copy)]
struct Layout {
    n: usize,
    /// Control horizon: inputs Nc … N − 1 equal input Nc − 1 (2 equality rows each).
    nc: usize,
    circles: usize,
    du: usize,
    slack: usize,
    vars: usize,
    eq_rows: usize,
    rows_per_step: usize,
    rows: usize,
}

const INPUT_ROWS: usize = 4;

impl Layout {
    fn new(c: &MpcConfig) -> Self {
        let n = c.horizon;
        let circles = c.circles.len();
        let du = 3 * (n + 1);
        let slack = du + 2 * n;
        let vars = slack + circles * n;
        let nc = c.control_horizon;
        let eq_rows = 3 * (n + 1) + 2 * (n - nc);
        let rows_per_step = INPUT_ROWS
            + if c.cone.is_some() { 2 } else { 0 }
            + if c.rate.is_some() { 4 } else { 0 };
        let rows = eq_rows + n * rows_per_step + 2 * circles * n;
        Layout {
            n,
            nc,
            circles,
            du,
            slack,
            vars,
            eq_rows,
            rows_per_step,
            rows,
        }
    }
}

impl LtvMpc {
    /// Builds the QPs' sparsity patterns and their solvers for this configuration.
    pub fn new(config: MpcConfig) -> Result<Self, Error> {
        let mut bare = config.clone();
        bare.circles.clear();
        Ok(LtvMpc {
            full: Core::new(config)?,
            free: Core::new(bare)?,
            last: None,
            misses: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &MpcConfig {
        &self.full.config
    }

    /// How far from the reference window's positions (and the state's) an obstacle can
    /// still constrain a solve (m): the activation distance plus the footprint circles'
    /// reach from the object's centre. Obstacles farther away may be left out of the
    /// `obstacles` given to [`LtvMpc::solve`] without changing its result.
    pub fn obstacle_reach(&self) -> f64 {
        let c = &self.full.config;
        let reach = c
            .circles
            .iter()
            .map(|k| (k.x - c.model.offset().x).hypot(k.y - c.model.offset().y) + k.radius)
            .fold(0.0, f64::max);
        c.activation_distance + reach
    }

    /// Forgets the previous command (used by the rate bounds) and the kept solution.
    pub fn reset(&mut self) {
        self.full.previous = None;
        self.free.previous = None;
        self.last = None;
        self.misses = 0;
    }

    /// Consecutive missed solves bridged by the previous solution so far (0 after a
    /// fresh solve).
    pub fn consecutive_misses(&self) -> u32 {
        self.misses
    }

    /// The box `[x0, y0, x1, y1]` (world frame) around `state` and the reference window a
    /// solve from sample `start` looks at: the obstacles within
    /// [`obstacle_reach`](Self::obstacle_reach) of it are all that can constrain the solve
    /// (a map may hold thousands).
    pub fn window_bounds(
        &self,
        state: Pose2,
        reference: &ReferenceTrajectory,
        start: usize,
    ) -> [f64; 4] {
        let samples = reference.samples();
        let last = samples.len() - 1;
        samples[start.min(last)..=(start + self.full.config.horizon).min(last)]
            .iter()
            .map(|s| s.state)
            .chain([state])
            .fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |a, p| {
                [a[0].min(p.x), a[1].min(p.y), a[2].max(p.x), a[3].max(p.y)]
            })
    }

    /// Solves for the command at pushing state `state` (world frame), tracking `reference`
    /// from sample `start`, keeping clear of `obstacles` (world frame).
    ///
    /// **Miss policy.** A solve that hits its iteration limit (or its deadline, on hardware)
    /// returns its last iterate if that satisfies the constraints to 1e-4
    /// ([`SolveStatus::LastIterate`]). Otherwise, and on a numerical failure, the previous
    /// fresh solution on the same reference is shifted to this window (its inputs advanced
    /// by `start − previous start` steps, the last one held, the prediction rolled out
    /// again from `state`; [`SolveStatus::Shifted`]), for at most
    /// `max_consecutive_misses` calls in a row; after that, or with no usable previous
    /// solution, `solve` fails with [`Error::Solver`]. Every outcome is a function of the
    /// inputs and the previous calls alone (without a deadline).
    ///
    /// On `Err` the caller should stop the robot (see [`Error`]).
    pub fn solve(
        &mut self,
        state: Pose2,
        reference: &ReferenceTrajectory,
        start: usize,
        obstacles: &[ConvexPolygon],
    ) -> Result<MpcSolution, Error> {
        let c = &self.full.config;
        let reach = self.obstacle_reach();
        let samples = reference.samples();
        let near = |p: Vector2<f64>| obstacles.iter().any(|o| o.distance(p) < reach);
        let window = samples
            .iter()
            .skip(start.min(samples.len() - 1))
            .take(c.horizon + 1);
        let active = near(state.position()) || window.clone().any(|s| near(s.state.position()));
        let result = if active {
            self.full.solve(state, reference, start, obstacles)
        } else {
            self.free.solve(state, reference, start, &[])
        };
        let key = ReferenceKey::of(reference);
        let result = match result {
            Ok(sol) => {
                self.misses = 0;
                match &mut self.last {
                    Some(k) => {
                        k.inputs.clone_from(&sol.inputs);
                        k.reference.clone_from(&sol.reference);
                        (k.start, k.key, k.max_slack) = (start, key, sol.max_slack);
                    }
                    None => {
                        self.last = Some(Kept {
                            start,
                            key,
                            inputs: sol.inputs.clone(),
                            reference: sol.reference.clone(),
                            max_slack: sol.max_slack,
                        })
                    }
                }
                Ok(sol)
            }
            Err(e @ Error::Solver { .. }) => match self.shifted(state, start, key) {
                Some(sol) if self.misses < self.full.config.max_misses => {
                    self.misses += 1;
                    Ok(sol)
                }
                _ => {
                    self.misses = self.misses.saturating_add(1);
                    Err(e)
                }
            },
            Err(e) => Err(e),
        };
        if let Ok(sol) = &result {
            self.full.previous = Some(sol.command);
            self.free.previous = Some(sol.command);
        }
        #[cfg(feature = "tracing")]
        match &result {
            Ok(sol) if sol.status.is_fresh() => tracing::trace!(
                status = ?sol.status,
                iterations = sol.iterations,
                cost = sol.cost,
                obstacles = active,
                "MPC solved"
            ),
            Ok(sol) => tracing::warn!(
                status = ?sol.status,
                misses = self.misses,
                "MPC missed: using a fallback"
            ),
            Err(e) => tracing::error!(error = %e, misses = self.misses, "MPC failed"),
        }
        result
    }

    /// The kept solution advanced to window `start` and rolled out from `state`.
    fn shifted(&self, state: Pose2, start: usize, key: ReferenceKey) -> Option<MpcSolution> {
        let kept = self.last.as_ref()?;
        let shift = start.checked_sub(kept.start)?;
        let n = kept.inputs.len();
        if kept.key != key || shift >= n || !state.is_finite() {
            return None;
        }
        let core = &self.full;
        let model = core.config.model;
        let dt = core.config.sample_time;
        let hold = kept.inputs[n - 1];
        let inputs: Vec<Unicycle> = (0..n)
            .map(|k| core.safe(kept.inputs.get(k + shift).copied().unwrap_or(hold)))
            .collect();
        let (prediction, robot_prediction) = rollout(&model, state, &inputs, dt);
        let last_ref = kept.reference[n];
        let reference = (0..=n)
            .map(|k| kept.reference.get(k + shift).copied().unwrap_or(last_ref))
            .collect();
        Some(MpcSolution {
            command: inputs[0],
            robot_prediction,
            inputs,
            prediction,
            reference,
            cost: f64::NAN,
            status: SolveStatus::Shifted,
            iterations: 0,
            solve_time: Duration::ZERO,
            max_slack: kept.max_slack,
        })
    }

    /// [`LtvMpc::solve`] with the window chosen by time `t` (s) since the reference's start.
    pub fn solve_at_time(
        &mut self,
        state: Pose2,
        reference: &ReferenceTrajectory,
        t: f64,
        obstacles: &[ConvexPolygon],
    ) -> Result<MpcSolution, Error> {
        if !t.is_finite() {
            return Err(Error::Mechanics(push_mechanics::Error::NotFinite {
                what: "MPC time",
                value: t,
            }));
        }
        let start = reference.index_at(reference.first().t + t);
        self.solve(state, reference, start, obstacles)
    }

    /// Changes the weights without rebuilding the solvers.
    pub fn set_weights(
        &mut self,
        q: [f64; 3],
        r: [f64; 2],
        terminal: [f64; 3],
    ) -> Result<(), Error> {
        self.full.set_weights(q, r, terminal)?;
        self.free.set_weights(q, r, terminal)
    }
}

impl Core {
    fn new(config: MpcConfig) -> Result<Self, Error> {
        let layout = Layout::new(&config);
        let (p_pattern, p_values) = Self::cost_pattern(&config, &layout);
        let (a_pattern, a_values) = Self::constraint_pattern(&config, &layout);
        let mut q = vec![0.0; layout.vars];
        for v in q.iter_mut().skip(layout.slack) {
            *v = config.slack_weight;
        }
        let b = vec![0.0; layout.rows];
        let limits = Limits {
            max_iter: config.max_iter,
            deadline: config.deadline,
        };
        let qp = Qp::new(
            p_pattern,
            &p_values,
            &q,
            a_pattern,
            &a_values,
            &b,
            layout.eq_rows,
            limits,
        )?;
        Ok(Core {
            config,
            qp,
            layout,
            a_values,
            q,
            b,
            x: Vec::new(),
            previous: None,
        })
    }

    fn cost_pattern(c: &MpcConfig, l: &Layout) -> (Pattern, Vec<f64>) {
        let mut entries = Vec::with_capacity(l.vars);
        let mut values = Vec::with_capacity(l.vars);
        for k in 0..=l.n {
            let w = if k == 0 {
                [0.0; 3]
            } else if k == l.n {
                c.terminal
            } else {
                c.q
            };
            for (i, wi) in w.iter().enumerate() {
                entries.push((3 * k + i, 3 * k + i));
                values.push(2.0 * wi);
            }
        }
        for k in 0..l.n {
            for (i, ri) in c.r.iter().enumerate() {
                entries.push((l.du + 2 * k + i, l.du + 2 * k + i));
                values.push(2.0 * ri);
            }
        }
        for j in l.slack..l.vars {
            entries.push((j, j));
            values.push(1e-6 * c.slack_weight);
        }
        (Pattern::new(l.vars, l.vars, &entries), values)
    }

    /// The constraint matrix's pattern; the values are those of a straight reference and are
    /// overwritten at every solve in the same order (see `fill`).
    fn constraint_pattern(c: &MpcConfig, l: &Layout) -> (Pattern, Vec<f64>) {
        let mut entries = Vec::new();
        let mut push = |r: usize, col: usize| entries.push((r, col));
        // Dynamics.
        for i in 0..3 {
            push(i, i);
        }
        for k in 0..l.n {
            let row = 3 * (k + 1);
            for i in 0..3 {
                push(row + i, 3 * (k + 1) + i);
                for j in 0..3 {
                    push(row + i, 3 * k + j);
                }
                for j in 0..2 {
                    push(row + i, l.du + 2 * k + j);
                }
            }
        }
        // Move blocking: δu_k − δu_{Nc−1} (v and ω rows), k = Nc … N − 1.
        for k in l.nc..l.n {
            let row = 3 * (l.n + 1) + 2 * (k - l.nc);
            for i in 0..2 {
                push(row + i, l.du + 2 * k + i);
                push(row + i, l.du + 2 * (l.nc - 1) + i);
            }
        }
        // Inputs.
        for k in 0..l.n {
            let row = l.eq_rows + k * l.rows_per_step;
            let (v, w) = (l.du + 2 * k, l.du + 2 * k + 1);
            push(row, v);
            push(row + 1, v);
            push(row + 2, w);
            push(row + 3, w);
            let mut r = row + INPUT_ROWS;
            if c.cone.is_some() {
                push(r, v);
                push(r, w);
                push(r + 1, v);
                push(r + 1, w);
                r += 2;
            }
            if c.rate.is_some() {
                for (off, col) in [(0, v), (1, v), (2, w), (3, w)] {
                    push(r + off, col);
                    if k > 0 {
                        push(r + off, col - 2);
                    }
                }
            }
        }
        // Obstacles: per step k = 1..N and circle j, a row on δx_k and its slack, and the
        // slack's sign row.
        let obs = l.eq_rows + l.n * l.rows_per_step;
        for k in 1..=l.n {
            for j in 0..l.circles {
                let row = obs + 2 * ((k - 1) * l.circles + j);
                let s = l.slack + (k - 1) * l.circles + j;
                for i in 0..3 {
                    push(row, 3 * k + i);
                }
                push(row, s);
                push(row + 1, s);
            }
        }
        let pattern = Pattern::new(l.rows, l.vars, &entries);
        let values = vec![0.0; entries.len()];
        (pattern, values)
    }

    fn solve(
        &mut self,
        state: Pose2,
        reference: &ReferenceTrajectory,
        start: usize,
        obstacles: &[ConvexPolygon],
    ) -> Result<MpcSolution, Error> {
        let began = Instant::now();
        let state = state.validated()?;
        let l = self.layout;
        let c = &self.config;
        let model = c.model;
        let dt = c.sample_time;

        // Reference window: N + 1 states, N inputs, headings unwrapped along the window.
        let samples = reference.samples();
        let last = samples.len() - 1;
        let mut xr = Vec::with_capacity(l.n + 1);
        let mut ur = Vec::with_capacity(l.n);
        for k in 0..=l.n {
            let i = start.saturating_add(k);
            let (mut s, u) = if i <= last {
                (samples[i].state, samples[i].u)
            } else {
                (samples[last].state, Unicycle::STOP)
            };
            if let Some(prev) = xr.last() {
                let p: &Pose2 = prev;
                s.theta = p.theta + normalize_angle(s.theta - p.theta);
            }
            xr.push(s);
            if k < l.n {
                ur.push(if i < last { u } else { Unicycle::STOP });
            }
        }

        // Values of A in the pattern's insertion order, b, and q.
        let a = &mut self.a_values;
        let b = &mut self.b;
        let mut idx = 0;
        let mut put = |v: f64| {
            a[idx] = v;
            idx += 1;
        };
        put(1.0);
        put(1.0);
        put(1.0);
        b[0] = state.x - xr[0].x;
        b[1] = state.y - xr[0].y;
        b[2] = normalize_angle(state.theta - xr[0].theta);
        for k in 0..l.n {
            let (ad, bd) = model.discrete_jacobians(xr[k], ur[k], dt, Discretization::Exact);
            for i in 0..3 {
                put(1.0);
                for j in 0..3 {
                    put(-ad[(i, j)]);
                }
                for j in 0..2 {
                    put(-bd[(i, j)]);
                }
            }
            let next = model.step(xr[k], ur[k], dt);
            let row = 3 * (k + 1);
            b[row] = next.x - xr[k + 1].x;
            b[row + 1] = next.y - xr[k + 1].y;
            b[row + 2] = normalize_angle(next.theta - xr[k + 1].theta);
        }
        // Held inputs equal the last free one: δu_k − δu_{Nc−1} = u_ref,Nc−1 − u_ref,k.
        for k in l.nc..l.n {
            let row = 3 * (l.n + 1) + 2 * (k - l.nc);
            let (held, u) = (ur[l.nc - 1], ur[k]);
            for (i, gap) in [(0, held.v - u.v), (1, held.omega - u.omega)] {
                put(1.0);
                put(-1.0);
                b[row + i] = gap;
            }
        }
        for k in 0..l.n {
            let row = l.eq_rows + k * l.rows_per_step;
            let u = ur[k];
            put(1.0);
            b[row] = c.v_max - u.v;
            put(-1.0);
            b[row + 1] = u.v;
            put(1.0);
            b[row + 2] = c.omega_max - u.omega;
            put(-1.0);
            b[row + 3] = c.omega_max + u.omega;
            let mut r = row + INPUT_ROWS;
            if let Some(cone) = &c.cone {
                let (kl, kr) = (cone.kappa_left(), cone.kappa_right());
                put(-kl);
                put(1.0);
                b[r] = kl * u.v - u.omega;
                put(-kr);
                put(-1.0);
                b[r + 1] = kr * u.v + u.omega;
                r += 2;
            }
            if let Some([dv, dw]) = c.rate {
                // u_k − u_{k−1} within ±rate, with u_{−1} the previous command.
                let prev = if k == 0 {
                    self.previous.unwrap_or(u)
                } else {
                    ur[k - 1]
                };
                for (off, sign, bound, du_ref) in [
                    (0, 1.0, dv, u.v - prev.v),
                    (1, -1.0, dv, u.v - prev.v),
                    (2, 1.0, dw, u.omega - prev.omega),
                    (3, -1.0, dw, u.omega - prev.omega),
                ] {
                    put(sign);
                    if k > 0 {
                        put(-sign);
                    }
                    b[r + off] = bound - sign * du_ref;
                }
            }
        }
        let obs_row = l.eq_rows + l.n * l.rows_per_step;
        for (k, x) in xr.iter().enumerate().skip(1) {
            let (s, co) = x.theta.sin_cos();
            let d = model.offset();
            for (j, circle) in c.circles.iter().enumerate() {
                let row = obs_row + 2 * ((k - 1) * c.circles.len() + j);
                // Circle centre: c = p_o + R(θ)(ℓ − d); ∂c/∂θ = R'(θ)(ℓ − d).
                let (lx, ly) = (circle.x - d.x, circle.y - d.y);
                let centre = Vector2::new(x.x + co * lx - s * ly, x.y + s * lx + co * ly);
                let dtheta = Vector2::new(-s * lx - co * ly, co * lx - s * ly);
                let mut nearest: Option<(Vector2<f64>, f64)> = None;
                for o in obstacles {
                    let (p, dist) = o.closest_point(centre);
                    if nearest.is_none_or(|(_, d0)| dist < d0) {
                        nearest = Some((p, dist));
                    }
                }
                match nearest {
                    Some((p, dist)) if dist < c.activation_distance && dist.abs() > 1e-9 => {
                        // Outward normal from the obstacle towards the circle (flipped inside).
                        let n = (centre - p) / dist;
                        put(-n.x);
                        put(-n.y);
                        put(-n.dot(&dtheta));
                        put(-1.0);
                        b[row] = dist - circle.radius - c.obstacle_margin;
                    }
                    _ => {
                        put(0.0);
                        put(0.0);
                        put(0.0);
                        put(-1.0);
                        b[row] = 1e3;
                    }
                }
                put(-1.0);
                b[row + 1] = 0.0;
            }
        }

        let result = self.qp.solve(&self.a_values, &self.q, &self.b)?;
        let (objective, iterations, solver_status) =
            (result.objective, result.iterations, result.status);
        self.x.clear();
        self.x.extend_from_slice(result.x);
        if self.x.iter().any(|v| !v.is_finite()) {
            return Err(Error::Solver {
                status: "non-finite solution".into(),
                iterations,
            });
        }
        let status = match solver_status {
            SolverStatus::Solved => SolveStatus::Solved,
            SolverStatus::AlmostSolved => SolveStatus::AlmostSolved,
            SolverStatus::MaxIterations | SolverStatus::MaxTime
                if self.qp.violation(&self.x, &self.b, l.eq_rows) <= 1e-4 =>
            {
                SolveStatus::LastIterate
            }
            other => {
                return Err(Error::Solver {
                    status: format!("{other:?}"),
                    iterations,
                })
            }
        };
        let x = &self.x;
        let inputs: Vec<Unicycle> = (0..l.n)
            .map(|k| {
                let u = Unicycle::new(ur[k].v + x[l.du + 2 * k], ur[k].omega + x[l.du + 2 * k + 1]);
                self.safe(u)
            })
            .collect();
        let max_slack = x[l.slack..].iter().fold(0.0f64, |m, &v| m.max(v));
        let (prediction, robot_prediction) = rollout(&model, state, &inputs, dt);
        let command = inputs[0];
        Ok(MpcSolution {
            command,
            inputs,
            prediction,
            robot_prediction,
            reference: xr,
            cost: objective,
            status,
            iterations,
            solve_time: began.elapsed(),
            max_slack,
        })
    }

    fn set_weights(&mut self, q: [f64; 3], r: [f64; 2], terminal: [f64; 3]) -> Result<(), Error> {
        let ok = q
            .iter()
            .chain(&terminal)
            .all(|w| w.is_finite() && *w >= 0.0)
            && r.iter().all(|w| w.is_finite() && *w > 0.0);
        if !ok {
            return Err(Error::Config {
                field: "weights",
                problem: "state weights ≥ 0, input weights > 0, all finite".into(),
            });
        }
        self.config.q = q;
        self.config.r = r;
        self.config.terminal = terminal;
        let (_, values) = Self::cost_pattern(&self.config, &self.layout);
        self.qp.update_p(&values)
    }

    /// Clamps a command to the bounds and projects it into the motion cone (rounding can put
    /// a QP solution a hair outside).
    fn safe(&self, u: Unicycle) -> Unicycle {
        let c = &self.config;
        let v = u.v.clamp(0.0, c.v_max);
        let mut w = u.omega.clamp(-c.omega_max, c.omega_max);
        if let Some(cone) = &c.cone {
            w = w.clamp(-cone.kappa_right() * v, cone.kappa_left() * v);
        }
        Unicycle::new(v, w)
    }
}
