//! Table I at scale: how good is each plan-feasibility condition?
//!
//! Runs seeded trials of the corridor task (motion-capture noise σ 2 mm / 0.02 rad, plant
//! friction drawn within ±30 % of the model's). Every `--check-every` ticks while the robot
//! pushes in proper contact, every condition judges the current reference **on the same
//! noisy state**: Alg. 1 (Dubins), the MPC-prediction condition at T = 2.5, 5.0 and 7.5 s,
//! and two of ours (below). Alg. 1 with the on-reference test drives the tree. Half the
//! trials have the box shoved mid-push (3–15 cm, up to ±0.6 rad over 1 s), so that some
//! checks meet plans that truly are infeasible.
//!
//! **Ground truth** of a check: from the true (noise-free) plant state, copied with the
//! robot's actuation (`--mismatch`: delay, gains and slip, commands on their way included),
//! rollouts follow the current reference from the tracked sample with the MPC, at N = 25 and
//! then (if that one fails) at N = 50, no replanning, for 7.5 s (or to the reference's end);
//! the best of them decides, and a check whose every failing rollout lost contact is
//! marked so (`contact_lost` in the CSV). A rollout was feasible if the plant
//! reports no obstacle collision, proper contact is never lost for more than 0.5 s, and the
//! object stays within 5 cm of the reference sample of the same time.
//!
//! **Solver failure is its own outcome.** An MPC condition whose solve fails (or returns
//! only a shifted previous solution) gives no verdict (`S` in the CSV), and a rollout whose
//! MPC fails gives no truth; such checks are counted and left out of that condition's
//! rates (the tree, likewise, takes no verdict as no reason to replan). Every solve is
//! bounded by iterations, never by wall-clock time: the CSV is the same bytes for any
//! `--threads` and any load.
//!
//! Rates: a **false negative** is "infeasible" when the truth is feasible (an unnecessary
//! replan), a **false positive** "feasible" when it is not (the dangerous error the paper does
//! not report). Per trial (share of trials with at least one, the paper's reading) and per
//! check, with 95 % Wilson intervals.
//!
//! Our conditions: **tube + Alg. 1** (the tree's ReferenceFeasible?, the same `FeasibilityChecker`
//! with its `ReferenceTube`) — feasible if the object is within 2 cm / 0.1 rad of a
//! reference sample (measurement noise), else Alg. 1; **MPC 2.5 s, noise-aware** — the MPC
//! condition with a convergence tolerance of 2 cm (3σ of the noise) instead of 1 cm.
//!
//! `cargo run --release -p push-examples --example table1 -- [--trials 500] [--seed 1] [--threads 2] [--shard K/N] [--out DIR] [--merge A.csv B.csv …]`

use clap::Parser;
use push_examples::cli::Table1Cli;
use push_examples::{MismatchSpec, Scenario};
use push_mechanics::SideContact;
use push_mechanics::{
    proper_contact, ContactTolerance, ConvexPolygon, ObjectShape, Pose2, PusherGeometry,
    ReferenceTrajectory, SplitMix64,
};
use push_mpc::{prediction_converges, ConvergenceMetric, LtvMpc, MpcConfig};
use push_planner::{FeasibilityChecker, FeasibilityConfig};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

const CONDITIONS: [&str; 6] = [
    "Dubins (Alg. 1)",
    "MPC T=2.5 s",
    "MPC T=5.0 s",
    "MPC T=7.5 s",
    "tube + Alg. 1 (ours)",
    "MPC 2.5 s noise-aware (ours)",
];
const PAPER_FN: [&str; 6] = ["40 %", "5 %", "20 %", "35 %", "—", "—"];

/// One check: the trial, time, each condition's verdict and the truth (`None`: the solver
/// failed, no verdict).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Check {
    trial: u64,
    t: f64,
    verdicts: [Option<bool>; 6],
    truth: Option<bool>,
    /// Truly infeasible because every rollout lost contact (no collision, no deviation).
    contact_lost: bool,
}

/// The MPC condition's verdict from one solve: `None` when there is no fresh prediction.
fn mpc_verdict(
    solution: Result<push_mpc::MpcSolution, push_mpc::Error>,
    metric: ConvergenceMetric,
) -> Option<bool> {
    let sol = solution.ok().filter(|s| s.status.is_fresh())?;
    Some(prediction_converges(
        &sol.prediction,
        &sol.reference,
        metric,
    ))
}

struct Judges {
    shape: ObjectShape,
    pusher: PusherGeometry,
    /// Alg. 1 for each side of the box: the paper's, and with the on-reference tube (the
    /// tree's, from the same feasibility module).
    checkers: Vec<Option<(FeasibilityChecker, FeasibilityChecker)>>,
    /// The MPC condition at 2.5, 5.0 and 7.5 s, on side 2's contact model (every side of
    /// the square box has the same one).
    mpc: [LtvMpc; 3],
    /// The ground truth's rollouts: the MPC at N = 25 and at N = 50 (the best of them).
    truth_mpc: [LtvMpc; 2],
    obstacles: Vec<ConvexPolygon>,
}

impl Judges {
    fn new(scenario: &Scenario) -> Result<Self, Box<dyn std::error::Error>> {
        let shape = scenario.shape()?;
        let pusher = scenario.pusher_geometry()?;
        // The contact models, radius and tube the tree uses.
        let contacts = SideContact::all_sides(&shape, &pusher, scenario.model_mu_contact)?;
        let config = scenario.coordinator_config()?;
        let radius = config.planner.pushing_radius(&contacts)?;
        let side2 = contacts[2]
            .clone()
            .ok_or("side 2 does not fit on the bumper")?;
        let mpc = |n| {
            MpcConfig::builder()
                .pushing(&side2)
                .horizon(n)
                .build()
                .and_then(LtvMpc::new)
        };
        let paper = FeasibilityConfig {
            tube: None,
            ..config.dubins
        };
        let tube = FeasibilityConfig {
            tube: Some(config.dubins.tube.unwrap_or_default()),
            ..config.dubins
        };
        Ok(Judges {
            checkers: contacts
                .iter()
                .map(|c| {
                    c.as_ref()
                        .map(|c| {
                            Ok::<_, push_planner::Error>((
                                FeasibilityChecker::new(c, radius, paper)?,
                                FeasibilityChecker::new(c, radius, tube)?,
                            ))
                        })
                        .transpose()
                })
                .collect::<Result<_, _>>()?,
            mpc: [mpc(25)?, mpc(50)?, mpc(75)?],
            truth_mpc: [mpc(25)?, mpc(50)?],
            obstacles: scenario.obstacle_polygons()?.0,
            shape,
            pusher,
        })
    }
}

/// Every condition's verdict on the measured (noisy) poses, in the order of `CONDITIONS`.
fn judge(
    j: &mut Judges,
    reference: &ReferenceTrajectory,
    k: usize,
    robot: Pose2,
    object: Pose2,
    world: &push_planner::CollisionWorld,
) -> [Option<bool>; 6] {
    let checkers = j.checkers.get(reference.side()).and_then(Option::as_ref);
    let feasible = |c: &FeasibilityChecker| {
        c.check(reference, object, world)
            .is_ok_and(|f| f.is_feasible())
    };
    let dubins = checkers.is_some_and(|(paper, _)| feasible(paper));
    let tube_dubins = checkers.is_some_and(|(_, tube)| feasible(tube));
    let noise_aware_metric = ConvergenceMetric {
        tolerance: 0.02,
        ..ConvergenceMetric::default()
    };
    let state = Pose2 {
        x: object.x,
        y: object.y,
        theta: robot.theta,
    };
    let mut mpc = [None; 3];
    let mut noise_aware = None;
    for (i, m) in j.mpc.iter_mut().enumerate() {
        // Each check is judged on its own: no kept solution from an earlier check.
        m.reset();
        let solution = m.solve(state, reference, k, &j.obstacles);
        if i == 0 {
            noise_aware = mpc_verdict(solution.clone(), noise_aware_metric);
        }
        mpc[i] = mpc_verdict(solution, ConvergenceMetric::default());
    }
    [
        Some(dubins),
        mpc[0],
        mpc[1],
        mpc[2],
        Some(tube_dubins),
        noise_aware,
    ]
}

/// How a ground-truth rollout ended.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Rollout {
    Feasible,
    Collision,
    ContactLost,
    Deviated,
}

/// The ground truth (see the module docs): the best of the rollouts, `None` if every
/// rollout's MPC failed; with it, whether every failing rollout lost contact.
fn truth(
    j: &mut Judges,
    plant: &push_mechanics::QuasiStaticPlant,
    actuator: &push_mechanics::Actuator,
    reference: &ReferenceTrajectory,
    k: usize,
    side: usize,
) -> (Option<bool>, bool) {
    let mut outcomes = Vec::new();
    for m in 0..j.truth_mpc.len() {
        match rollout(j, m, plant, actuator, reference, k, side) {
            Some(Rollout::Feasible) => return (Some(true), false),
            Some(r) => outcomes.push(r),
            None => {}
        }
    }
    if outcomes.is_empty() {
        return (None, false);
    }
    (
        Some(false),
        outcomes.iter().all(|&r| r == Rollout::ContactLost),
    )
}

/// One rollout with the `m`-th truth MPC; `None` if its MPC failed.
fn rollout(
    j: &mut Judges,
    m: usize,
    plant: &push_mechanics::QuasiStaticPlant,
    actuator: &push_mechanics::Actuator,
    reference: &ReferenceTrajectory,
    k: usize,
    side: usize,
) -> Option<Rollout> {
    j.truth_mpc[m].reset();
    let (mut p, mut a) = (plant.clone(), actuator.clone());
    let steps = 75.min(reference.len().saturating_sub(k).max(1));
    let mut lost = 0;
    for i in 0..steps {
        let state = Pose2 {
            x: p.object().x,
            y: p.object().y,
            theta: p.robot().theta,
        };
        // A failed solve (or a shifted one: the rollout's controller has missed) says
        // nothing about the plan: no truth from this rollout.
        let sol = j.truth_mpc[m]
            .solve(state, reference, k + i, &j.obstacles)
            .ok()
            .filter(|s| s.status.is_fresh())?;
        // Through the same actuation as the trial's robot (delay, gains, slip).
        a.command(p.time(), sol.command);
        let mut hit = false;
        let until = p.time() + 0.1;
        let driven = a.drive(&mut p, until, |out| {
            hit |= out.robot_collision.is_some() || out.object_collision.is_some();
        });
        if driven.is_err() || hit {
            return Some(Rollout::Collision);
        }
        let proper = proper_contact(
            p.robot(),
            p.object(),
            &j.shape,
            side,
            &j.pusher,
            ContactTolerance::default(),
        )
        .is_ok_and(|c| c.is_proper());
        lost = if proper { 0 } else { lost + 1 };
        if lost > 5 {
            return Some(Rollout::ContactLost);
        }
        let r = reference.samples()[(k + i + 1).min(reference.len() - 1)].state;
        if p.object().distance(r) > 0.05 {
            return Some(Rollout::Deviated);
        }
    }
    Some(Rollout::Feasible)
}

fn run_trial(
    trial: u64,
    seed: u64,
    check_every: usize,
    mismatch: &MismatchSpec,
) -> Result<Vec<Check>, String> {
    let mut rng = SplitMix64::new(seed ^ (trial.wrapping_mul(0x9E37_79B9_7F4A_7C15)));
    // Half the trials have a hand displace the box mid-push by 3–15 cm and up to ±0.6 rad,
    // so that some checks meet a plan that truly is infeasible.
    let mut disturbances = Vec::new();
    if rng.uniform() < 0.5 {
        let at = 15.0 + 30.0 * rng.uniform();
        let (d, a, turn) = (
            0.03 + 0.12 * rng.uniform(),
            2.0 * std::f64::consts::PI * rng.uniform(),
            1.2 * (rng.uniform() - 0.5),
        );
        disturbances.push((at, d * a.cos(), d * a.sin(), turn));
    }
    let scenario = Scenario {
        seed: seed.wrapping_add(trial),
        plant_mu_contact: 0.2 * (0.7 + 0.6 * rng.uniform()),
        plant_mu_ground: 0.35 * (0.7 + 0.6 * rng.uniform()),
        time_limit: 200.0,
        mismatch: mismatch.clone(),
        ..Scenario::default()
    };
    // The displacement is relative to where the box is then: place it when it falls due.
    let mut scenario = scenario;
    let pending = disturbances;
    let mut judges = Judges::new(&scenario).map_err(|e| e.to_string())?;
    if let Some(&(at, dx, dy, turn)) = pending.first() {
        scenario
            .disturbances
            .push(push_coordinator::Disturbance::Shove {
                at,
                duration: 1.0,
                velocity: [dx, dy],
                omega: turn,
            });
    }
    let mut checks = Vec::new();
    let mut ticks = 0usize;
    scenario
        .run_with(
            |_, _, _| {},
            |t, coordinator, sim| {
                ticks += 1;
                if !ticks.is_multiple_of(check_every) || !coordinator.in_proper_contact() {
                    return;
                }
                let Some((reference, k)) = coordinator.pushing_progress() else {
                    return;
                };
                let side = reference.side();
                let (robot, object) = coordinator.poses();
                let verdicts = judge(
                    &mut judges,
                    reference,
                    k,
                    robot,
                    object,
                    coordinator.world(),
                );
                let (truth, contact_lost) = truth(
                    &mut judges,
                    &sim.plant(),
                    &sim.actuator(),
                    reference,
                    k,
                    side,
                );
                checks.push(Check {
                    trial,
                    t,
                    verdicts,
                    truth,
                    contact_lost,
                });
            },
        )
        .map_err(|e| e.to_string())?;
    Ok(checks)
}

fn wilson(k: usize, n: usize) -> (f64, f64, f64) {
    if n == 0 {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let (k, n, z) = (k as f64, n as f64, 1.96);
    let p = k / n;
    let d = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / d;
    let h = z * ((p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt()) / d;
    (p, (c - h).max(0.0), (c + h).min(1.0))
}

/// A 95 % percentile interval of a rate over checks, resampling whole trials (`(count,
/// total)` per trial): checks within a trial are not independent, and this interval says
/// how much the rate moves with the trials drawn. 2,000 resamples from a fixed seed, so the
/// same checks give the same interval.
fn cluster_bootstrap(per_trial: &[(usize, usize)]) -> (f64, f64) {
    const RESAMPLES: usize = 2000;
    let m = per_trial.len();
    if per_trial.iter().map(|p| p.1).sum::<usize>() == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mut rng = SplitMix64::new(0x0b00_7572_6170);
    let mut rates: Vec<f64> = (0..RESAMPLES)
        .filter_map(|_| {
            let (mut k, mut n) = (0, 0);
            for _ in 0..m {
                let (a, b) = per_trial[(rng.next_u64() % m as u64) as usize];
                k += a;
                n += b;
            }
            (n > 0).then(|| k as f64 / n as f64)
        })
        .collect();
    rates.sort_by(f64::total_cmp);
    let at = |q: f64| rates[((q * (rates.len() - 1) as f64).round() as usize).min(rates.len() - 1)];
    (at(0.025), at(0.975))
}

fn read_csv(path: &str) -> Result<Vec<Check>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 10 {
            return Err(format!("{path}:{}: expected 10 fields", i + 1));
        }
        let b = |s: &str| match s {
            "1" => Ok(Some(true)),
            "0" => Ok(Some(false)),
            "S" => Ok(None),
            other => Err(format!(
                "{path}:{}: verdict {other} is not 1, 0 or S",
                i + 1
            )),
        };
        let num = |s: &str| {
            s.parse::<f64>()
                .map_err(|_| format!("{path}:{}: bad number {s}", i + 1))
        };
        let mut v = [None; 6];
        for (k, slot) in v.iter_mut().enumerate() {
            *slot = b(f[2 + k])?;
        }
        out.push(Check {
            trial: f[0]
                .parse()
                .map_err(|_| format!("{path}:{}: bad trial {}", i + 1, f[0]))?,
            t: num(f[1])?,
            verdicts: v,
            truth: b(f[8])?,
            contact_lost: match f[9] {
                "1" => true,
                "0" => false,
                other => {
                    return Err(format!(
                        "{path}:{}: contact_lost {other} is not 0 or 1",
                        i + 1
                    ))
                }
            },
        });
    }
    Ok(out)
}

fn csv(checks: &[Check]) -> String {
    let code = |v: Option<bool>| match v {
        Some(true) => "1",
        Some(false) => "0",
        None => "S",
    };
    let mut out = String::from(
        "trial,t,dubins,mpc25,mpc50,mpc75,tube_dubins,mpc25_noise_aware,truth,contact_lost\n",
    );
    for c in checks {
        let v: Vec<&str> = c.verdicts.iter().map(|&b| code(b)).collect();
        let lost = u8::from(c.contact_lost);
        out += &format!(
            "{},{:.1},{},{},{lost}\n",
            c.trial,
            c.t,
            v.join(","),
            code(c.truth)
        );
    }
    out
}

fn write_csv(path: &str, checks: &[Check]) -> std::io::Result<()> {
    std::fs::write(path, csv(checks))
}

struct Rates {
    fn_trial: (f64, f64, f64),
    fn_check: (f64, f64, f64),
    fp_check: (f64, f64, f64),
    /// 95 % intervals of the per-check rates from a bootstrap over trials.
    fn_check_boot: (f64, f64),
    fp_check_boot: (f64, f64),
    /// Checks with no verdict or no truth (solver failures), left out of the rates.
    no_verdict: usize,
}

fn rates(checks: &[Check]) -> Vec<Rates> {
    let trials: std::collections::BTreeSet<u64> = checks.iter().map(|c| c.trial).collect();
    (0..6)
        .map(|i| {
            // (verdict, truth) of the checks where both exist.
            let judged: Vec<(u64, bool, bool)> = checks
                .iter()
                .filter_map(|c| Some((c.trial, c.verdicts[i]?, c.truth?)))
                .collect();
            let feasible = judged.iter().filter(|c| c.2).count();
            let fn_checks = judged.iter().filter(|c| c.2 && !c.1).count();
            let fp_checks = judged.iter().filter(|c| !c.2 && c.1).count();
            let fn_trials = trials
                .iter()
                .filter(|&&t| judged.iter().any(|c| c.0 == t && c.2 && !c.1))
                .count();
            // Per trial: (false negatives, feasible checks, false positives, infeasible).
            let per_trial: Vec<[usize; 4]> = trials
                .iter()
                .map(|&t| {
                    let mine = judged.iter().filter(|c| c.0 == t);
                    mine.fold([0; 4], |[a, b, c, d], j| {
                        let (verdict, truth) = (j.1, j.2);
                        [
                            a + usize::from(truth && !verdict),
                            b + usize::from(truth),
                            c + usize::from(!truth && verdict),
                            d + usize::from(!truth),
                        ]
                    })
                })
                .collect();
            let pairs = |k: usize, n: usize| -> Vec<(usize, usize)> {
                per_trial.iter().map(|r| (r[k], r[n])).collect()
            };
            Rates {
                fn_trial: wilson(fn_trials, trials.len()),
                fn_check: wilson(fn_checks, feasible),
                fp_check: wilson(fp_checks, judged.len() - feasible),
                fn_check_boot: cluster_bootstrap(&pairs(0, 1)),
                fp_check_boot: cluster_bootstrap(&pairs(2, 3)),
                no_verdict: checks.len() - judged.len(),
            }
        })
        .collect()
}

/// A bar chart of the rates with their 95 % intervals: one group per condition, sized so
/// every label fits; each bar carries its value, so a rate near 0 % is still read.
fn svg(r: &[Rates]) -> String {
    const GROUP: f64 = 150.0;
    const BAR: f64 = 34.0;
    let (left, plot_h, top) = (60.0, 260.0, 56.0);
    let w = left + GROUP * r.len() as f64 + 20.0;
    let h = top + plot_h + 70.0;
    let y = |p: f64| top + plot_h * (1.0 - p);
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" font-family="Helvetica, Arial, sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>"#
    );
    s += r##"<text x="10" y="20" font-size="14">Feasibility conditions: false-negative and false-positive rates, 95 % Wilson intervals</text>"##;
    let series = [
        ("false negatives per trial", "#1f77b4"),
        ("false negatives per check", "#9ecae1"),
        ("false positives per check", "#d62728"),
    ];
    for (k, (name, colour)) in series.iter().enumerate() {
        let x = left + 230.0 * k as f64;
        s += &format!(
            r##"<rect x="{x:.1}" y="30" width="14" height="12" fill="{colour}"/><text x="{:.1}" y="40" fill="#222">{name}</text>"##,
            x + 20.0
        );
    }
    for p in [0.0, 0.25, 0.5, 0.75, 1.0] {
        s += &format!(
            r##"<line x1="{left}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#e5e5e5"/><text x="{:.1}" y="{:.1}" text-anchor="end" fill="#333">{:.0} %</text>"##,
            y(p),
            w - 20.0,
            y(p),
            left - 6.0,
            y(p) + 4.0,
            p * 100.0
        );
    }
    s += &format!(
        r##"<line x1="{left}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#333"/>"##,
        y(0.0),
        w - 20.0,
        y(0.0)
    );
    for (i, rate) in r.iter().enumerate() {
        let x0 = left + 12.0 + i as f64 * GROUP;
        for (j, v) in [rate.fn_trial, rate.fn_check, rate.fp_check]
            .iter()
            .enumerate()
        {
            let x = x0 + j as f64 * (BAR + 6.0);
            if v.0.is_nan() {
                s += &format!(
                    r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#999">n/a</text>"##,
                    x + BAR / 2.0,
                    y(0.0) - 4.0
                );
                continue;
            }
            s += &format!(
                r#"<rect x="{x:.1}" y="{:.1}" width="{BAR}" height="{:.1}" fill="{}"/>"#,
                y(v.0).min(y(0.0) - 1.5),
                (plot_h * v.0).max(1.5),
                series[j].1
            );
            s += &format!(
                r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#000"/>"##,
                x + BAR / 2.0,
                y(v.1),
                x + BAR / 2.0,
                y(v.2)
            );
            s += &format!(
                r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="10" fill="#222">{:.0}</text>"##,
                x + BAR / 2.0,
                y(v.2) - 4.0,
                v.0 * 100.0
            );
        }
        // A parenthetical goes on a line of its own, so neighbouring labels never meet.
        let (name, note) = match CONDITIONS[i].split_once(" (") {
            Some((a, b)) => (a.to_string(), format!("({b} · paper FN: {}", PAPER_FN[i])),
            None => (
                CONDITIONS[i].to_string(),
                format!("paper FN: {}", PAPER_FN[i]),
            ),
        };
        let mid = x0 + 1.5 * BAR + 6.0;
        s += &format!(
            r##"<text x="{mid:.1}" y="{:.1}" text-anchor="middle" fill="#222">{name}</text><text x="{mid:.1}" y="{:.1}" text-anchor="middle" font-size="10" fill="#666">{note}</text>"##,
            y(0.0) + 20.0,
            y(0.0) + 36.0,
        );
    }
    s + "</svg>\n"
}

/// Runs `trials` on `threads` threads; the checks sorted by trial and time, so the result
/// is the same for any thread count.
fn run_trials(
    trials: &[u64],
    seed: u64,
    check_every: usize,
    threads: usize,
    mismatch: &MismatchSpec,
) -> Vec<Check> {
    let next = AtomicUsize::new(0);
    let results = Mutex::new(Vec::new());
    let done = AtomicUsize::new(0);
    let started = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(&trial) = trials.get(i) else { break };
                let r = run_trial(trial, seed, check_every, mismatch);
                if let Ok(mut v) = results.lock() {
                    match r {
                        Ok(c) => v.extend(c),
                        Err(e) => eprintln!("trial {trial}: {e}"),
                    }
                }
                // Progress only: wall-clock time decides nothing here.
                let n = done.fetch_add(1, Ordering::SeqCst) + 1;
                let rate = n as f64 / started.elapsed().as_secs_f64();
                let eta = (trials.len() - n) as f64 / rate.max(1e-9);
                if terminal {
                    eprint!(
                        "\r{n}/{} trials, {rate:.2}/s, ETA {eta:.0} s   ",
                        trials.len()
                    );
                } else if n.is_multiple_of(25) || n == trials.len() {
                    eprintln!("{n}/{} trials, {rate:.2}/s, ETA {eta:.0} s", trials.len());
                }
            });
        }
    });
    if terminal {
        eprintln!();
    }
    let mut checks = results.into_inner().unwrap_or_default();
    checks.sort_by(|a, b| a.trial.cmp(&b.trial).then(a.t.total_cmp(&b.t)));
    checks
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = Table1Cli::parse();
    let out = cli.out.dir("table1");
    std::fs::create_dir_all(&out)?;
    let checks: Vec<Check> = if !cli.merge.is_empty() {
        let mut all = Vec::new();
        for path in &cli.merge {
            all.extend(read_csv(&path.display().to_string())?);
        }
        // The shards' checks in the single run's order, whatever order the files came in.
        all.sort_by(|a: &Check, b: &Check| a.trial.cmp(&b.trial).then(a.t.total_cmp(&b.t)));
        all
    } else {
        let (trials, seed) = (cli.trials, cli.seed);
        let (threads, check_every) = (cli.threads as usize, cli.check_every as usize);
        let (shard, shards) = cli.shard;
        let mine: Vec<u64> = (0..trials).filter(|t| t % shards == shard).collect();
        let started = Instant::now();
        let mismatch = MismatchSpec::from_arg(&cli.mismatch)?.scaled(cli.mismatch_level)?;
        let checks = run_trials(&mine, seed, check_every, threads, &mismatch);
        let elapsed = started.elapsed().as_secs_f64();
        println!(
            "{} trials on {threads} thread(s) in {elapsed:.1} s: {:.3} trials/s",
            mine.len(),
            mine.len() as f64 / elapsed
        );
        let csv = format!("{out}/checks_shard{shard}of{shards}.csv");
        write_csv(&csv, &checks)?;
        println!("wrote {csv}");
        checks
    };
    let trials = checks
        .iter()
        .map(|c| c.trial)
        .collect::<std::collections::BTreeSet<_>>()
        .len();
    let truth_feasible = checks.iter().filter(|c| c.truth == Some(true)).count();
    let no_truth = checks.iter().filter(|c| c.truth.is_none()).count();
    let lost = checks.iter().filter(|c| c.contact_lost).count();
    println!(
        "{trials} trials with checks, {} checks ({truth_feasible} truly feasible, {} not of which {lost} by contact loss alone, {no_truth} without truth: every rollout's MPC failed)",
        checks.len(),
        checks.len() - truth_feasible - no_truth
    );
    println!("| condition | paper FN | FN per trial [95 % CI] | FN per check [95 % CI] [bootstrap over trials] | FP per check [95 % CI] [bootstrap over trials] | no verdict (solver) |");
    println!("|---|---|---|---|---|---|");
    let r = rates(&checks);
    let pct = |v: (f64, f64, f64)| {
        if v.0.is_nan() {
            "—".to_string()
        } else {
            format!(
                "{:.1} % [{:.1}, {:.1}]",
                100.0 * v.0,
                100.0 * v.1,
                100.0 * v.2
            )
        }
    };
    let boot = |b: (f64, f64)| {
        if b.0.is_nan() {
            String::new()
        } else {
            format!(" [{:.1}, {:.1}]", 100.0 * b.0, 100.0 * b.1)
        }
    };
    for (i, rate) in r.iter().enumerate() {
        println!(
            "| {} | {} | {} | {}{} | {}{} | {} |",
            CONDITIONS[i],
            PAPER_FN[i],
            pct(rate.fn_trial),
            pct(rate.fn_check),
            boot(rate.fn_check_boot),
            pct(rate.fp_check),
            boot(rate.fp_check_boot),
            rate.no_verdict
        );
    }
    std::fs::write(format!("{out}/table1.svg"), svg(&r))?;
    println!("wrote {out}/table1.svg");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bootstrap_over_trials_widens_with_clustering() {
        // The same 10 failures in 100 checks: spread over 10 trials, or all in one of them.
        let spread: Vec<(usize, usize)> = (0..10).map(|_| (1, 10)).collect();
        let clustered: Vec<(usize, usize)> =
            (0..10).map(|t| (if t == 0 { 10 } else { 0 }, 10)).collect();
        let (a, b) = cluster_bootstrap(&spread);
        let (c, d) = cluster_bootstrap(&clustered);
        assert!(
            (a - 0.1).abs() < 1e-12 && (b - 0.1).abs() < 1e-12,
            "{a} {b}"
        );
        assert!(c == 0.0 && d >= 0.2, "{c} {d}");
        assert_eq!(cluster_bootstrap(&clustered), (c, d), "seeded");
        assert!(cluster_bootstrap(&[(0, 0)]).0.is_nan());
    }

    #[test]
    fn wilson_intervals() {
        let (p, lo, hi) = wilson(5, 10);
        assert!(
            (p - 0.5).abs() < 1e-12 && (lo - 0.2366).abs() < 1e-3 && (hi - 0.7634).abs() < 1e-3
        );
        let (p, lo, hi) = wilson(0, 50);
        assert!(p == 0.0 && lo == 0.0 && hi > 0.05 && hi < 0.08);
        assert!(wilson(0, 0).0.is_nan());
    }

    #[test]
    fn rates_count_false_negatives_and_positives_and_csv_round_trips() {
        let c = |trial, verdict, truth| Check {
            trial,
            t: 1.0,
            verdicts: [verdict; 6],
            truth,
            contact_lost: truth == Some(false) && trial == 1,
        };
        let (yes, no) = (Some(true), Some(false));
        // Trial 0: one unnecessary "infeasible"; trial 1: one dangerous "feasible"; trial 2:
        // solver failures, which count as neither.
        let checks = vec![
            c(0, no, yes),
            c(0, yes, yes),
            c(1, yes, no),
            c(1, yes, yes),
            c(2, None, yes),
            c(2, no, None),
        ];
        let r = rates(&checks);
        assert!((r[0].fn_trial.0 - 1.0 / 3.0).abs() < 1e-12);
        assert!((r[0].fn_check.0 - 1.0 / 3.0).abs() < 1e-12);
        assert!((r[0].fp_check.0 - 1.0).abs() < 1e-12);
        assert_eq!(r[0].no_verdict, 2);
        let path = std::env::temp_dir().join("table1_roundtrip.csv");
        let path = path.to_string_lossy().to_string();
        write_csv(&path, &checks).unwrap();
        let back = read_csv(&path).unwrap();
        assert_eq!(back, checks);
    }

    #[test]
    fn the_csv_is_the_same_bytes_for_any_thread_count() {
        let trials = [0, 1, 2, 3];
        let ideal = MismatchSpec::default();
        let one = csv(&run_trials(&trials, 5, 10, 1, &ideal));
        assert!(one.lines().count() > 10, "{one}");
        for threads in [2, 8] {
            assert_eq!(
                csv(&run_trials(&trials, 5, 10, threads, &ideal)),
                one,
                "{threads} threads"
            );
        }
    }

    /// Shards run as separate processes, each taking its index from a scheduler's variables
    /// (`--shard auto/3`: Slurm array tasks counted from 1, a Kubernetes completion index),
    /// merge to the single process's checks, byte for byte.
    #[test]
    fn scheduler_shards_merge_to_the_single_run() {
        const CHILD: &str = "TABLE1_TEST_SHARD_OUT";
        const TRIALS: u64 = 3;
        if let Ok(out) = std::env::var(CHILD) {
            let cli = Table1Cli::try_parse_from(["table1", "--shard", "auto/3"]).unwrap();
            let (k, n) = cli.shard;
            let mine: Vec<u64> = (0..TRIALS).filter(|t| t % n == k).collect();
            write_csv(&out, &run_trials(&mine, 5, 10, 1, &MismatchSpec::default())).unwrap();
            return;
        }
        let dir = std::env::temp_dir().join(format!("table1-shards-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let schedulers: [&[(&str, &str)]; 3] = [
            &[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_MIN", "1")],
            &[("JOB_COMPLETION_INDEX", "1")],
            &[("SLURM_ARRAY_TASK_ID", "3"), ("SLURM_ARRAY_TASK_MIN", "1")],
        ];
        let mut merged = Vec::new();
        for (k, vars) in schedulers.iter().enumerate() {
            let out = dir.join(format!("shard{k}.csv"));
            let status = std::process::Command::new(std::env::current_exe().unwrap())
                .args(["--exact", "tests::scheduler_shards_merge_to_the_single_run"])
                .env(CHILD, &out)
                .env_remove("SLURM_ARRAY_TASK_ID")
                .env_remove("SLURM_ARRAY_TASK_MIN")
                .env_remove("JOB_COMPLETION_INDEX")
                .envs(vars.iter().copied())
                .stdout(std::process::Stdio::null())
                .status()
                .unwrap();
            assert!(status.success(), "shard {k}");
            merged.extend(read_csv(&out.display().to_string()).unwrap());
        }
        merged.sort_by(|a, b| a.trial.cmp(&b.trial).then(a.t.total_cmp(&b.t)));
        let single = run_trials(&[0, 1, 2], 5, 10, 1, &MismatchSpec::default());
        assert!(!single.is_empty());
        assert_eq!(csv(&merged), csv(&single));
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn one_trial_produces_checks() {
        let checks = run_trial(0, 7, 10, &MismatchSpec::default()).unwrap();
        assert!(checks.len() > 5, "{} checks", checks.len());
        assert!(checks.iter().all(|c| c.trial == 0));
    }
}
