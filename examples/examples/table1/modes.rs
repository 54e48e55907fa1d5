//! The study's three modes: `shadow` (every condition on the states the tree met),
//! `driving` (each condition drives its own trials) and `designed` (states chosen
//! independently of any condition).

use crate::study::{Check, Judges};
use crate::truth::GroundTruth;
use push_coordinator::{
    CollisionRule, CoordinatorEvent, Disturbance, OccupiedCellRule, ReplanReason,
};
use push_examples::{MismatchSpec, Scenario};
use push_mechanics::{Actuator, Pose2, ReferenceTrajectory, SideContact, SplitMix64};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// The study's settings shared by every mode.
#[derive(Clone, Debug)]
pub struct Settings {
    /// First seed.
    pub seed: u64,
    /// Model mismatch of the simulated robot and box.
    pub mismatch: MismatchSpec,
    /// The MPC conditions' control horizon (`None`: inputs free).
    pub control_horizon: Option<usize>,
    /// Driving: the MPC condition's convergence test.
    pub convergence: push_mpc::ConvergenceMetric,
    /// Driving: the distance the authors' collision rule keeps (m).
    pub cells_distance: f64,
    /// Shadow: check every this many ticks.
    pub check_every: usize,
    /// Designed: states per episode.
    pub states: usize,
}

/// Trial `trial`'s corridor task: plant frictions within ±30 % of the model's; with
/// `shove`, half the trials have a hand displace the box mid-push by 3–15 cm and up to
/// ±0.6 rad over 1 s, so that some states are truly infeasible.
fn trial_scenario(trial: u64, s: &Settings, shove: bool) -> (Scenario, SplitMix64) {
    let mut rng = SplitMix64::new(s.seed ^ (trial.wrapping_mul(0x9E37_79B9_7F4A_7C15)));
    let shoved = rng.uniform() < 0.5;
    let (at, d, a, turn) = (
        15.0 + 30.0 * rng.uniform(),
        0.03 + 0.12 * rng.uniform(),
        2.0 * std::f64::consts::PI * rng.uniform(),
        1.2 * (rng.uniform() - 0.5),
    );
    let mut scenario = Scenario {
        seed: s.seed.wrapping_add(trial),
        plant_mu_contact: 0.2 * (0.7 + 0.6 * rng.uniform()),
        plant_mu_ground: 0.35 * (0.7 + 0.6 * rng.uniform()),
        time_limit: 200.0,
        mismatch: s.mismatch.clone(),
        ..Scenario::default()
    };
    // The paper's contact, centred on the bumper: the study's judges and truth model each
    // side that way.
    scenario.coordinator.planner.lateral_contact = 0.0;
    if shove && shoved {
        scenario.disturbances.push(Disturbance::Shove {
            at,
            duration: 1.0,
            velocity: [d * a.cos(), d * a.sin()],
            omega: turn,
        });
    }
    (scenario, rng)
}

/// The conditions' judges, the ground truth and the contact models for `scenario`.
struct Machinery {
    judges: Judges,
    truth: GroundTruth,
    contacts: Vec<Option<SideContact>>,
}

fn machinery(scenario: &Scenario, s: &Settings) -> Result<Machinery, Box<dyn std::error::Error>> {
    let shape = scenario.shape()?;
    let pusher = scenario.pusher_geometry();
    let contacts = SideContact::all_sides(&shape, &pusher, scenario.model_mu_contact)?;
    let config = scenario.coordinator_config()?;
    let radius = config.planner.pushing_radius(&contacts)?;
    let obstacles = scenario.obstacle_polygons()?.0;
    let actuator = Actuator::new(scenario.mismatch.resolve()?, scenario.seed)?;
    Ok(Machinery {
        judges: Judges::new(&contacts, radius, s.control_horizon, obstacles.clone())?,
        truth: GroundTruth::new(&contacts, radius, obstacles, actuator)?,
        contacts,
    })
}

/// Shadow mode: while the tree (tube + Alg. 1) pushes in proper contact, every
/// `check_every` ticks, every condition judges the same measured state and the truth is
/// rolled out.
pub fn shadow_trial(trial: u64, s: &Settings) -> Result<Vec<Check>, String> {
    let (scenario, _) = trial_scenario(trial, s, true);
    let Machinery {
        mut judges,
        mut truth,
        ..
    } = machinery(&scenario, s).map_err(|e| e.to_string())?;
    let mut checks = Vec::new();
    let mut ticks = 0usize;
    scenario
        .run_with(
            |_, _, _| {},
            |t, coordinator, sim, _| {
                ticks += 1;
                if !ticks.is_multiple_of(s.check_every) || !coordinator.in_proper_contact() {
                    return;
                }
                let Some((reference, k)) = coordinator.pushing_progress() else {
                    return;
                };
                let (robot, object) = coordinator.poses();
                let world = coordinator.world();
                let mut check = judges.judge((trial, t), reference, k, robot, object, world);
                let verdict = truth.judge(&sim.plant(), &sim.actuator(), reference, k, world);
                check.truth = verdict.feasible;
                check.contact_lost = verdict.contact_lost;
                checks.push(check);
            },
        )
        .map_err(|e| e.to_string())?;
    Ok(checks)
}

/// A condition that drives the tree in `driving` mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Driver {
    /// The paper's Alg. 1, no tube.
    Dubins,
    /// The MPC prediction at horizon N (Alg. 1 out of proper contact, as the coordinator
    /// documents).
    Mpc(usize),
    /// The tree's default: the on-reference tube, then Alg. 1.
    TubeDubins,
    /// Alg. 1 by the authors' collision rule (`CollisionRule::OccupiedCells`), no tube.
    AuthorsCells,
}

/// The drivers in the tables' order.
pub const DRIVERS: [(Driver, &str, &str); 6] = [
    (Driver::Dubins, "Dubins (Alg. 1)", "40 %"),
    (Driver::Mpc(25), "MPC T=2.5 s", "5 %"),
    (Driver::Mpc(50), "MPC T=5.0 s", "20 %"),
    (Driver::Mpc(75), "MPC T=7.5 s", "35 %"),
    (Driver::TubeDubins, "tube + Alg. 1 (ours)", "—"),
    (Driver::AuthorsCells, "Dubins, authors' cells", "40 %"),
];

/// One driven trial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrivenRun {
    /// Index into [`DRIVERS`].
    pub driver: usize,
    /// Trial.
    pub trial: u64,
    /// Object at target (true pose).
    pub success: bool,
    /// Task time (s).
    pub time: f64,
    /// Replans the condition started (Alg. 1 or the prediction said infeasible).
    pub replans: usize,
    /// …of which the truth judged these, up to the first unnecessary one (the trial's FN
    /// is decided then; later replans are counted but not rolled out). A replan of a plan
    /// that was never pushed (its reference not yet tracked) is counted, not judged.
    pub judged: usize,
    /// When the first unnecessary replan started (s): the truth found the plan feasible.
    pub unnecessary_at: Option<f64>,
    /// Judged replans where no rollout gave a truth.
    pub unknown: usize,
    /// Replans the condition started before its plan was pushed at all (not judged: the
    /// truth rolls a push out from the robot in contact).
    pub unpushed: usize,
}

/// Driving mode: the condition drives the tree; each replan it starts is judged by the
/// truth from the state it was started in, against the plan it abandoned.
pub fn driving_trial(trial: u64, driver: usize, s: &Settings) -> Result<DrivenRun, String> {
    let (mut scenario, _) = trial_scenario(trial, s, true);
    let mut truth = machinery(&scenario, s).map_err(|e| e.to_string())?.truth;
    let c = &mut scenario.coordinator;
    match DRIVERS[driver].0 {
        Driver::Dubins => c.dubins.tube = None,
        Driver::Mpc(n) => {
            scenario.feasibility = "mpc".into();
            c.mpc.horizon = n;
            c.mpc.control_horizon = s.control_horizon.map(|nc| nc.min(n));
            c.convergence = s.convergence;
        }
        Driver::TubeDubins => {}
        Driver::AuthorsCells => {
            c.dubins.tube = None;
            c.dubins.rule = CollisionRule::OccupiedCells(OccupiedCellRule {
                distance: s.cells_distance,
                ..OccupiedCellRule::default()
            });
        }
    }
    let mut run = DrivenRun {
        driver,
        trial,
        success: false,
        time: 0.0,
        replans: 0,
        judged: 0,
        unnecessary_at: None,
        unknown: 0,
        unpushed: 0,
    };
    // The plan under way: (version, action, reference, tracked sample, time seen).
    let mut pushing: Option<(u32, usize, ReferenceTrajectory, usize, f64)> = None;
    let dt = ReferenceTrajectory::DEFAULT_SAMPLE_TIME;
    let episode = scenario
        .run_with(
            |_, _, _| {},
            |t, coordinator, sim, events| {
                let by_condition = events.iter().any(|e| {
                    matches!(
                        e,
                        CoordinatorEvent::Replan {
                            reason: ReplanReason::DubinsInfeasible
                                | ReplanReason::PredictionDiverges,
                            ..
                        }
                    )
                });
                if by_condition {
                    run.replans += 1;
                    run.unpushed += usize::from(pushing.is_none());
                }
                if let (true, None, Some((_, _, reference, k, seen))) =
                    (by_condition, run.unnecessary_at, &pushing)
                {
                    run.judged += 1;
                    let k = (k + ((t - seen) / dt).round() as usize).min(reference.len() - 1);
                    let world = coordinator.world();
                    match truth
                        .judge(&sim.plant(), &sim.actuator(), reference, k, world)
                        .feasible
                    {
                        Some(true) => run.unnecessary_at = Some(t),
                        Some(false) => {}
                        None => run.unknown += 1,
                    }
                }
                if let Some((reference, k)) = coordinator.pushing_progress() {
                    let key = (coordinator.plan_version(), coordinator.action());
                    match &mut pushing {
                        Some((v, a, _, kk, seen)) if (*v, *a) == key => {
                            (*kk, *seen) = (k, t);
                        }
                        _ => pushing = Some((key.0, key.1, reference.clone(), k, t)),
                    }
                } else if pushing
                    .as_ref()
                    .is_some_and(|p| p.0 != coordinator.plan_version())
                {
                    pushing = None;
                }
            },
        )
        .map_err(|e| e.to_string())?;
    run.success = episode.success;
    run.time = episode.time;
    Ok(run)
}

/// Designed mode: one episode plans the corridor task once, then draws `states` states
/// from its references: the object displaced 0–15 cm sideways and 0–0.6 rad (either way)
/// from a reference sample anywhere along the plan, walls included, the robot in proper
/// contact with it at rest. Every condition judges the measured (noisy) state; the truth
/// is rolled out from the true one.
pub fn designed_episode(episode: u64, s: &Settings) -> Result<Vec<Check>, String> {
    let (scenario, mut rng) = trial_scenario(episode, s, false);
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let Machinery {
        mut judges,
        mut truth,
        contacts,
    } = machinery(&scenario, s).map_err(|x| e(&*x))?;
    let (sim, coordinator) = scenario.build().map_err(|x| e(&x))?;
    let target = scenario.target;
    let plan = coordinator
        .planner()
        .plan(scenario.object, target)
        .map_err(|x| e(&x))?;
    let samples: Vec<(usize, usize)> = plan
        .actions
        .iter()
        .enumerate()
        .flat_map(|(a, act)| (0..act.trajectory.len()).map(move |k| (a, k)))
        .collect();
    // The simulated plant's noise (the mismatch's, if it sets one) and its robot at rest.
    let noise = sim.plant().params().noise;
    let actuator = sim.actuator();
    let world = coordinator.world();
    let mut checks = Vec::new();
    let mut attempts = 0;
    while checks.len() < s.states && attempts < 50 * s.states {
        attempts += 1;
        let (a, k) = samples[(rng.next_u64() % samples.len() as u64) as usize];
        let reference = &plan.actions[a].trajectory;
        let Some(contact) = contacts[reference.side()].as_ref() else {
            continue;
        };
        let state = reference.samples()[k].state;
        let sign = |rng: &mut SplitMix64| if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
        let lateral = 0.15 * rng.uniform() * sign(&mut rng);
        let turn = 0.6 * rng.uniform() * sign(&mut rng);
        let (sn, cs) = state.theta.sin_cos();
        let object = Pose2 {
            x: state.x - sn * lateral,
            y: state.y + cs * lateral,
            theta: push_mechanics::normalize_angle(state.theta - contact.heading_offset() + turn),
        };
        let robot = contact.robot_pose(object);
        let mut plant = sim.plant();
        if plant.place(robot, object).is_err() {
            continue; // the box or the robot would be inside a wall
        }
        let (mr, mo) = (
            noise.sample(robot, &mut rng),
            noise.sample(object, &mut rng),
        );
        let mut check = judges.judge((episode, checks.len() as f64), reference, k, mr, mo, world);
        let verdict = truth.judge(&plant, &actuator, reference, k, world);
        check.truth = verdict.feasible;
        check.contact_lost = verdict.contact_lost;
        checks.push(check);
    }
    Ok(checks)
}

/// Runs `job` for every item on `threads` threads; the results in the items' order, so
/// they are the same for any thread count. A failed item is reported and left out.
pub fn run_parallel<T: Send>(
    items: &[u64],
    threads: usize,
    job: impl Fn(u64) -> Result<T, String> + Sync,
) -> Vec<T> {
    let next = AtomicUsize::new(0);
    let results = Mutex::new(Vec::new());
    let done = AtomicUsize::new(0);
    let started = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(&item) = items.get(i) else { break };
                let r = job(item);
                match r {
                    Ok(v) => {
                        if let Ok(mut all) = results.lock() {
                            all.push((i, v));
                        }
                    }
                    Err(e) => eprintln!("item {item}: {e}"),
                }
                // Progress only: wall-clock time decides nothing here.
                let n = done.fetch_add(1, Ordering::SeqCst) + 1;
                let rate = n as f64 / started.elapsed().as_secs_f64();
                let eta = (items.len() - n) as f64 / rate.max(1e-9);
                if terminal {
                    eprint!("\r{n}/{} done, {rate:.2}/s, ETA {eta:.0} s   ", items.len());
                } else if n.is_multiple_of(50) || n == items.len() {
                    eprintln!("{n}/{} done, {rate:.2}/s, ETA {eta:.0} s", items.len());
                }
            });
        }
    });
    if terminal {
        eprintln!();
    }
    let mut all = results.into_inner().unwrap_or_default();
    all.sort_by_key(|r| r.0);
    all.into_iter().map(|r| r.1).collect()
}
