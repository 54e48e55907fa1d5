//! Scenario families: the corridor task with one kind of trouble each, drawn from a seed, so
//! that success can be counted over hundreds of seeds (the `families` example) and held to
//! a lower bound in the tests.
//!
//! Every family draws the plant's friction within ±30 % of the model's (the authors' 0.35
//! floor, 0.2 bumper) and keeps the default motion-capture noise (σ 2 mm / 0.02 rad). An
//! episode succeeds when the coordinator reports success **and** the object's true pose is
//! within the target tolerance; contacts count every robot or object move the plant refused
//! because it would enter an obstacle.

use crate::Scenario;
use push_coordinator::Disturbance;
use push_mechanics::{Pose2, SplitMix64, Vector2};
use std::f64::consts::PI;

/// One kind of trouble on the corridor task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Family {
    /// No disturbance.
    Corridor,
    /// A sideways hand shove mid-push: 0.4–1.1 m/s for 0.1 s (4–11 cm) in any direction,
    /// at 15–45 s.
    Shove,
    /// The object put down 5–15 cm from a wall (the left block's side, either corridor
    /// wall, the outer walls near the start), turned by at most 0.3 rad (HEADING_SPREAD), at
    /// 15–45 s: anywhere along them, corners beside the start included, wherever the robot
    /// is then (harsher than a shove, see wall-shove).
    NearWall,
    /// A shove mid-push (at 15–45 s) that leaves the object 5–15 cm from an obstacle: the
    /// shortest move from where the undisturbed episode has the object then (its heading
    /// kept, as the shoves of the shove family keep it) to that gap from the nearest
    /// obstacle, clear of the robot. The shove's outcome is what is drawn, not its force,
    /// so that the gap is exact; drawing it runs the undisturbed episode once.
    WallShove,
    /// The object put down inside the corridor, turned by at most 0.3 rad (HEADING_SPREAD), at
    /// 15–45 s.
    IntoCorridor,
    /// A 0.5 × 0.05 m wall put down across every plan's way at 6–14 s.
    Wall,
    /// The corridor task with its target moved against a wall: the box to be put down
    /// 2–12 cm from one of the five walls around the target region, or 2–12 cm from both
    /// walls of one of its four corners (each of the nine equally likely), within
    /// WALL_TARGET_TOLERANCE (3 cm); no disturbance.
    WallTarget,
}

/// The target tolerance of [`Family::WallTarget`] (m): 3 cm, a box put down where it is
/// meant to stand.
pub const WALL_TARGET_TOLERANCE: f64 = 0.03;

impl Family {
    /// All of them, in the order above.
    pub const ALL: [Family; 7] = [
        Family::Corridor,
        Family::Shove,
        Family::NearWall,
        Family::WallShove,
        Family::IntoCorridor,
        Family::Wall,
        Family::WallTarget,
    ];

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Family::Corridor => "corridor",
            Family::Shove => "shove",
            Family::NearWall => "near-wall",
            Family::WallShove => "wall-shove",
            Family::IntoCorridor => "into-corridor",
            Family::Wall => "wall",
            Family::WallTarget => "wall-target",
        }
    }

    /// The wall of [`Family::Wall`] (world frame, m).
    pub const WALL: [[f64; 2]; 4] = [[-0.25, 0.0], [0.25, 0.0], [0.25, 0.05], [-0.25, 0.05]];

    /// The family's scenario for `seed` (the same seed gives the same scenario).
    pub fn scenario(self, seed: u64) -> Scenario {
        // Distinct streams per family, so that families do not share their draws.
        let mut rng = SplitMix64::new(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ self as u64);
        let plant_mu_contact = 0.2 * (0.7 + 0.6 * rng.uniform());
        let plant_mu_ground = 0.35 * (0.7 + 0.6 * rng.uniform());
        let mid_push = 15.0 + 30.0 * rng.uniform();
        let undisturbed = Scenario {
            seed,
            plant_mu_contact,
            plant_mu_ground,
            ..Scenario::default()
        };
        let disturbances = match self {
            Family::Corridor => vec![],
            Family::Shove => {
                let speed = 0.4 + 0.7 * rng.uniform();
                let direction = 2.0 * PI * rng.uniform();
                vec![Disturbance::Shove {
                    at: mid_push,
                    duration: 0.1,
                    velocity: [speed * direction.cos(), speed * direction.sin()],
                    omega: 0.0,
                }]
            }
            Family::NearWall => vec![Disturbance::Displace {
                at: mid_push,
                pose: near_wall(&mut rng),
            }],
            Family::WallShove => {
                let gap = 0.05 + 0.10 * rng.uniform();
                wall_shove(&undisturbed, mid_push, gap)
                    .into_iter()
                    .collect()
            }
            Family::IntoCorridor => vec![Disturbance::Displace {
                at: mid_push,
                pose: Pose2 {
                    x: 0.4 + 0.7 * rng.uniform(),
                    y: 0.4 + 0.2 * rng.uniform(),
                    theta: HEADING_SPREAD * (2.0 * rng.uniform() - 1.0),
                },
            }],
            Family::Wall => vec![Disturbance::Wall {
                at: 6.0 + 8.0 * rng.uniform(),
                vertices: Self::WALL.to_vec(),
            }],
            Family::WallTarget => vec![],
        };
        if self == Family::WallTarget {
            let mut coordinator = undisturbed.coordinator;
            coordinator.target_tolerance.distance = WALL_TARGET_TOLERANCE;
            let (x, y) = target_near_wall(&mut rng);
            return Scenario {
                target: push_planner::Target::Position(Vector2::new(x, y)),
                coordinator,
                ..undisturbed
            };
        }
        Scenario {
            disturbances,
            ..undisturbed
        }
    }
}

/// The displacement of [`Family::WallShove`]: at the first tick from `at` of the
/// undisturbed episode, the object moved the least distance (over 72 directions, to 1 mm)
/// that leaves its outline `gap` from the nearest obstacle and clear of the robot by 1 cm.
/// `None` if the episode cannot run or ends before `at`, or no direction within 1 m has
/// such a pose.
fn wall_shove(undisturbed: &Scenario, at: f64, gap: f64) -> Option<Disturbance> {
    let mut then = None;
    undisturbed
        .run_with(
            |_, _, _| {},
            |t, coordinator, sim, _| {
                if then.is_none() && t >= at {
                    let (robot, object) = sim.true_poses();
                    then = Some((t, robot, object, coordinator.planner().clone()));
                }
            },
        )
        .ok()?;
    let (t, robot, object, planner) = then?;
    let world = planner.world();
    let shape = undisturbed.shape().ok()?;
    let footprint = push_planner::Footprint::object(&shape).ok()?;
    // The robot's outline then (world frame).
    let (sn, cs) = robot.theta.sin_cos();
    let robot_outline: Vec<Vector2<f64>> = undisturbed
        .pusher_geometry()
        .footprint()
        .iter()
        .map(|v| Vector2::new(robot.x + cs * v.x - sn * v.y, robot.y + sn * v.x + cs * v.y))
        .collect();
    let at_gap = |s: f64, u: Vector2<f64>| -> Option<Pose2> {
        let p = Pose2 {
            x: object.x + s * u.x,
            y: object.y + s * u.y,
            theta: object.theta,
        };
        let box_outline = shape.outline_at(p).ok()?;
        (push_mechanics::separation(box_outline.vertices(), &robot_outline) > 0.01).then_some(p)
    };
    if world.clearance(&footprint, object) <= gap {
        return None;
    }
    let mut best: Option<(f64, Pose2)> = None;
    for k in 0..72 {
        let phi = 2.0 * PI * k as f64 / 72.0;
        let u = Vector2::new(phi.cos(), phi.sin());
        let gap_at = |s: f64| {
            let p = object.position() + s * u;
            world.clearance(
                &footprint,
                Pose2 {
                    x: p.x,
                    y: p.y,
                    ..object
                },
            )
        };
        // Out from the object in 5 mm steps to the first pose within the gap, then bisect.
        let Some(far) = (1..=200)
            .map(|i| 0.005 * i as f64)
            .find(|&s| gap_at(s) <= gap)
        else {
            continue;
        };
        let (mut lo, mut hi) = (far - 0.005, far);
        while hi - lo > 0.001 {
            let mid = 0.5 * (lo + hi);
            if gap_at(mid) <= gap {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        if best.is_some_and(|(s, _)| s <= lo) {
            continue;
        }
        if let Some(p) = at_gap(lo, u) {
            best = Some((lo, p));
        }
    }
    best.map(|(_, pose)| Disturbance::Displace { at: t, pose })
}

/// Displaced boxes are put down turned by at most this much (rad) from the walls' axes: a
/// hand or a shove seldom turns a box further, and a square box turned near 45° in a
/// 0.5 m corridor leaves the robot no full-side push that fits (measured: with any heading,
/// 35 % of near-wall and 75 % of into-corridor seeds succeed).
pub const HEADING_SPREAD: f64 = 0.3;

/// A pose whose box (the default 9 cm square) lies 5–15 cm from one of the walls the task
/// passes: the gap is measured along the wall's normal, for the box's heading.
fn near_wall(rng: &mut SplitMix64) -> Pose2 {
    let gap = 0.05 + 0.10 * rng.uniform();
    let theta = HEADING_SPREAD * (2.0 * rng.uniform() - 1.0);
    let half = 0.045 * (theta.cos().abs() + theta.sin().abs());
    let along = rng.uniform();
    let (x, y) = match (rng.uniform() * 5.0) as usize {
        // The left block's left face (x = 0.25), below the corridor.
        0 => (0.25 - half - gap, -0.6 + 0.7 * along),
        // The corridor's floor (the left block's top, y = 0.25).
        1 => (0.35 + 0.8 * along, 0.25 + half + gap),
        // The corridor's ceiling (the upper block's bottom, y = 0.75).
        2 => (0.35 + 0.8 * along, 0.75 - half - gap),
        // The outer left wall (x = −0.7).
        3 => (-0.7 + half + gap, -0.6 + 1.2 * along),
        // The outer bottom wall (y = −0.95).
        _ => (-0.5 + 0.6 * along, -0.95 + half + gap),
    };
    Pose2 { x, y, theta }
}

/// A target of [`Family::WallTarget`]: the centre of a 9 cm box whose side lies 2–12 cm
/// from a wall around the target region (x 1.25–2.2 m, y −0.95–1.45 m: the right wall, the
/// top and bottom walls, the two blocks' right faces), or from both walls of a corner there.
fn target_near_wall(rng: &mut SplitMix64) -> (f64, f64) {
    let mut gap = || 0.045 + 0.02 + 0.10 * rng.uniform();
    let (g1, g2) = (gap(), gap());
    let along = rng.uniform();
    match (rng.uniform() * 9.0) as usize {
        0 => (2.2 - g1, -0.6 + 1.7 * along),
        1 => (1.45 + 0.55 * along, 1.45 - g1),
        2 => (1.45 + 0.55 * along, -0.95 + g1),
        3 => (1.25 + g1, 0.9 + 0.4 * along),
        4 => (1.25 + g1, -0.8 + 0.9 * along),
        5 => (2.2 - g1, 1.45 - g2),
        6 => (2.2 - g1, -0.95 + g2),
        7 => (1.25 + g1, 1.45 - g2),
        _ => (1.25 + g1, -0.95 + g2),
    }
}

/// What a family's seeds came to.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FamilyCount {
    /// Seeds run.
    pub seeds: usize,
    /// Succeeded on the true pose.
    pub succeeded: usize,
    /// Robot or object moves the plant refused (contacts with obstacles), over all seeds.
    pub contacts: usize,
    /// Seeds whose disturbance the plant could not apply (the hand missed: the pose
    /// overlapped the robot or an obstacle, or the wall the robot).
    pub missed_disturbances: usize,
    /// Replans over all seeds (the first plan included) and escape pushes among them.
    pub plans: usize,
    /// Plans that started with an escape push.
    pub escapes: usize,
    /// Seeds that failed with the object cornered (the last plan's error
    /// [`push_planner::NoPlan::Cornered`]): no push of a side the robot could reach gave
    /// the box more room.
    pub cornered: usize,
    /// The seeds that did not succeed, with why.
    pub failures: Vec<(u64, String)>,
    /// The seeds with contacts, with how many.
    pub contact_seeds: Vec<(u64, usize)>,
}

/// Runs `family` for `seeds` on `threads` worker threads (the count does not depend on it).
pub fn run(family: Family, seeds: std::ops::Range<u64>, threads: usize) -> FamilyCount {
    run_guided(family, seeds, threads, push_planner::PathGuide::default())
}

/// [`run`] with the planner's first layer set to `guide`.
pub fn run_guided(
    family: Family,
    seeds: std::ops::Range<u64>,
    threads: usize,
    guide: push_planner::PathGuide,
) -> FamilyCount {
    let list: Vec<u64> = seeds.collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut results: Vec<(u64, Outcome)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads.max(1))
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(&seed) = list.get(k) else {
                            break mine;
                        };
                        mine.push((seed, outcome(family, seed, guide)));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().expect("a family worker panicked"))
            .collect()
    });
    results.sort_by_key(|r| r.0);
    let mut count = FamilyCount {
        seeds: results.len(),
        ..FamilyCount::default()
    };
    for (seed, o) in results {
        count.contacts += o.contacts;
        if o.contacts > 0 {
            count.contact_seeds.push((seed, o.contacts));
        }
        count.plans += o.plans;
        count.escapes += o.escapes;
        count.missed_disturbances += usize::from(o.missed);
        count.cornered += usize::from(o.cornered);
        match o.failure {
            None => count.succeeded += 1,
            Some(why) => count.failures.push((seed, why)),
        }
    }
    count
}

struct Outcome {
    failure: Option<String>,
    cornered: bool,
    contacts: usize,
    missed: bool,
    plans: usize,
    escapes: usize,
}

fn outcome(family: Family, seed: u64, guide: push_planner::PathGuide) -> Outcome {
    let mut s = family.scenario(seed);
    s.coordinator.planner.guide = guide;
    let planned = s.disturbances.len();
    let e = match s.run(|_, _, _| {}) {
        Ok(e) => e,
        Err(e) => {
            return Outcome {
                failure: Some(format!("the episode could not run: {e}")),
                cornered: false,
                contacts: 0,
                missed: false,
                plans: 0,
                escapes: 0,
            }
        }
    };
    let goal = s.target.position();
    let error = (e.final_object.position() - goal).norm();
    let tolerance = s
        .coordinator_config()
        .map_or(f64::INFINITY, |c| c.target_tolerance.distance);
    let failure = if !e.success {
        Some(e.reason.clone())
    } else if error > tolerance {
        Some(format!(
            "reported success, but the true error is {error:.4} m"
        ))
    } else {
        None
    };
    let escapes = e
        .log
        .events()
        .iter()
        .filter(|(_, e)| matches!(e, push_coordinator::CoordinatorEvent::EscapePush { .. }))
        .count();
    let last_error = e.log.events().iter().rev().find_map(|(_, e)| match e {
        push_coordinator::CoordinatorEvent::PlanFailed { error, .. } => Some(error),
        _ => None,
    });
    let cornered = failure.is_some()
        && matches!(
            last_error,
            Some(push_planner::Error::NoPlan(
                push_planner::NoPlan::Cornered { .. }
            ))
        );
    Outcome {
        failure,
        cornered,
        contacts: e.collisions,
        missed: e.log.disturbances.len() < planned,
        plans: e.log.plans.len(),
        escapes,
    }
}
