//! Default settings on maps the planner was not developed on: Nav2's depot, a generated
//! shelving warehouse and an office floor, with starts and targets drawn anywhere in their
//! free space; targets against walls; the guide's path keeps the clearance it asks.

use push_mechanics::{ConvexPolygon, Pose2, SplitMix64, Vector2};
use push_planner::*;

mod common;
use common::contacts;

/// Nav2's depot map (30.2 × 15.4 m at 5 cm), as the examples ship it.
fn depot() -> CollisionWorld {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/maps/depot.yaml");
    OccupancyGrid::from_ros_yaml(path, MapOptions::default())
        .unwrap()
        .to_world()
        .unwrap()
}

/// A `w` × `h` m map from the origin, inside outer walls `wall` thick.
fn walled(w: f64, h: f64, wall: f64) -> CollisionWorld {
    let mut world = CollisionWorld::new(0.0, 0.0, w, h).unwrap();
    add_box(&mut world, 0.0, 0.0, w, wall);
    add_box(&mut world, 0.0, h - wall, w, h);
    add_box(&mut world, 0.0, 0.0, wall, h);
    add_box(&mut world, w - wall, 0.0, w, h);
    world
}

fn add_box(world: &mut CollisionWorld, x0: f64, y0: f64, x1: f64, y1: f64) {
    world
        .add_obstacle(ConvexPolygon::rectangle(x0, y0, x1, y1).unwrap())
        .unwrap();
}

/// A 50 × 30 m warehouse: outer walls, and four bays of shelving rows (1 m deep, 8 m long)
/// with 1.6 m aisles between them and 3 m cross-aisles between the bays.
fn shelving_warehouse() -> CollisionWorld {
    let (w, h) = (50.0, 30.0);
    let mut world = walled(w, h, 0.2);
    let mut add = |x0: f64, y0: f64, x1: f64, y1: f64| add_box(&mut world, x0, y0, x1, y1);
    for bay in 0..4 {
        let x0 = 3.0 + bay as f64 * 11.5;
        let mut y = 3.0;
        while y + 1.0 < h - 3.0 {
            add(x0, y, x0 + 8.0, y + 1.0);
            y += 2.6;
        }
    }
    world
}

/// `n` seeded (start, target) pairs at least `apart` metres apart, each where the box's
/// centre has `room` of clearance: drawn anywhere in the map's free space; the box set down
/// at heading 0, or `turned` at any heading.
fn draws(
    world: &CollisionWorld,
    n: usize,
    apart: f64,
    (room, turned): (f64, bool),
    seed: u64,
) -> Vec<(Pose2, Vector2<f64>)> {
    let mut rng = SplitMix64::new(seed);
    let b = world.bounds();
    let free = |rng: &mut SplitMix64| loop {
        let p = Vector2::new(
            b[0] + rng.uniform() * (b[2] - b[0]),
            b[1] + rng.uniform() * (b[3] - b[1]),
        );
        if world.point_clearance_within(p, room) >= room {
            return p;
        }
    };
    let mut out = Vec::new();
    while out.len() < n {
        let (s, t) = (free(&mut rng), free(&mut rng));
        if (s - t).norm() >= apart {
            let theta = if turned {
                std::f64::consts::PI * (2.0 * rng.uniform() - 1.0)
            } else {
                0.0
            };
            out.push((
                Pose2 {
                    x: s.x,
                    y: s.y,
                    theta: push_mechanics::normalize_angle(theta),
                },
                t,
            ));
        }
    }
    out
}

/// Plans `n` draws of pushes at least `apart` metres long in `world` with the default
/// settings (starts and targets with `room`, turned or not, as [`draws`]); prints how many
/// planned (BENCHMARKS.md), and fails past `failures_allowed`, listing each failure with
/// why.
fn plans_drawn(
    name: &str,
    world: CollisionWorld,
    (n, apart): (usize, f64),
    room: (f64, bool),
    seed: u64,
    failures_allowed: usize,
) {
    let pairs = draws(&world, n, apart, room, seed);
    let planner = Planner::new(&contacts(), world, PlannerConfig::default()).unwrap();
    let failed: Vec<String> = pairs
        .iter()
        .filter_map(
            |&(start, goal)| match planner.plan(start, Target::Position(goal)) {
                Ok(plan) => {
                    let end = plan.actions.last().unwrap().trajectory.last().state;
                    assert!((end.position() - goal).norm() < 1e-6);
                    None
                }
                Err(e) => Some(format!("{start:?} → {goal:?}: {e}")),
            },
        )
        .collect();
    println!("{name}: {} of {n} planned", n - failed.len());
    assert!(
        failed.len() <= failures_allowed,
        "{} of {n} failed: {failed:#?}",
        failed.len()
    );
}

#[test]
fn depot_with_default_settings_plans_99_of_100_pushes_of_10_m_drawn_anywhere() {
    plans_drawn("depot", depot(), (100, 10.0), (0.3, false), 7, 1);
}

#[test]
fn a_generated_shelving_warehouse_with_default_settings_plans_95_percent_of_15_m_pushes() {
    plans_drawn(
        "shelving warehouse",
        shelving_warehouse(),
        (50, 15.0),
        (0.3, false),
        11,
        2,
    );
}

/// A 30 × 20 m office floor: a 2 m corridor along its middle, six 5 m rooms on each side
/// behind 10 cm walls, each entered by a door `door` wide in the middle of its corridor
/// wall, with two desks (1.2 × 0.6 m) in it.
fn office_floor(door: f64) -> CollisionWorld {
    let (w, h) = (30.0, 20.0);
    let mut world = walled(w, h, 0.1);
    let mut add = |x0: f64, y0: f64, x1: f64, y1: f64| add_box(&mut world, x0, y0, x1, y1);
    for room in 0..6 {
        let (x0, x1) = (room as f64 * 5.0, room as f64 * 5.0 + 5.0);
        if room > 0 {
            add(x0 - 0.05, 0.0, x0 + 0.05, 8.95);
            add(x0 - 0.05, 11.05, x0 + 0.05, h);
        }
        let middle = x0 + 2.5;
        for (y0, y1) in [(8.95, 9.05), (10.95, 11.05)] {
            add(x0, y0, middle - door / 2.0, y1);
            add(middle + door / 2.0, y0, x1, y1);
        }
        for centre in [4.5, 15.5] {
            add(x0 + 1.0, centre - 0.3, x0 + 2.2, centre + 0.3);
            add(x0 + 3.0, centre + 1.5, x0 + 4.2, centre + 2.1);
        }
    }
    world
}

#[test]
fn an_office_floor_with_narrow_doors_plans_10_m_pushes_drawn_anywhere_at_any_heading() {
    // Starts and targets as little as 12 cm from the nearest obstacle (a box beside a desk
    // or a wall), the box set down at any heading; at least 10 m apart, most pushes go
    // from room to room through two doors.
    for door in [0.6, 0.75, 1.2] {
        plans_drawn(
            &format!("office floor, {door} m doors"),
            office_floor(door),
            (30, 10.0),
            (0.12, true),
            3,
            1,
        );
    }
}

/// The case: a target where the box stands 8 cm from a wall (a 3.5 cm gap) was
/// refused for having less than the path's 12 cm of clearance.
#[test]
fn regression_a_target_eight_centimetres_from_a_wall_is_planned_to_not_refused() {
    // The arena's right wall is at x = 2.2.
    let goal = Vector2::new(2.2 - 0.08, 0.2);
    let start = Pose2::new(-0.35, -0.5, 0.0).unwrap();
    let planner = common::planner(PlannerConfig::default());
    let plan = planner.plan(start, Target::Position(goal)).unwrap();
    let end = plan.actions.last().unwrap().trajectory.last().state;
    assert!((end.position() - goal).norm() < 1e-6);
    // The paper's rule (no ramp at either end) refuses it, as before.
    let paper = common::planner(PlannerConfig {
        tight_end_ramp: None,
        ..PlannerConfig::default()
    });
    assert!(matches!(
        paper.plan(start, Target::Position(goal)),
        Err(Error::TargetInvalid(Placement::TooLittleClearance { .. }))
    ));
    // Where the box cannot fit at any heading (its centre 4 cm from the wall, nearer than
    // its 4.5 cm half side), the target is refused with the room it needs.
    match planner.plan(start, Target::Position(Vector2::new(2.2 - 0.04, 0.2))) {
        Err(Error::TargetInvalid(Placement::TooLittleClearance { required, .. })) => {
            assert!((required - 0.045).abs() < 1e-9)
        }
        other => panic!("{other:?}"),
    }
}

/// Both guides keep what they ask: along the object's path the exact clearance is at least
/// the full clearance away from the ends, and never below the ramp from a tight end.
#[test]
fn the_guide_path_keeps_the_clearance_it_asks_near_tight_ends_and_elsewhere() {
    let config = PlannerConfig::default();
    for guide in [PathGuide::default(), PathGuide::RrtStar] {
        let planner = common::planner(PlannerConfig { guide, ..config });
        let world = planner.world();
        for (start, goal) in [
            (
                Pose2::new(-0.35, -0.5, 0.0).unwrap(),
                Vector2::new(1.9, 1.0),
            ),
            (
                Pose2::new(0.18, -0.3, 0.0).unwrap(),
                Vector2::new(2.13, 1.38),
            ),
        ] {
            let plan = planner.plan(start, Target::Position(goal)).unwrap();
            let own =
                |p: Vector2<f64>| (world.point_clearance(p) - 0.01).clamp(0.0, config.clearance);
            // A final placement push (its straight push from the pre-placement pose, the
            // path's last point before the target) keeps the footprints clear, not the
            // guide's clearance: only the guide's part is checked.
            let n = plan.object_path.len();
            let last = plan.actions.last().unwrap();
            let placed = n >= 2
                && (last.trajectory.samples()[0].state.position() - plan.object_path[n - 2]).norm()
                    < 1e-9;
            let guided = if placed { n - 1 } else { n };
            // The guide's own end: the target, or the pre-placement pose.
            let end = plan.object_path[guided - 1];
            let (from, to) = (own(start.position()), own(end));
            for w in plan.object_path[..guided].windows(2) {
                for k in 0..=100 {
                    let p = w[0] + (w[1] - w[0]) * (k as f64 / 100.0);
                    let asked = (from + 0.5 * (p - start.position()).norm())
                        .min(to + 0.5 * (p - end).norm())
                        .min(config.clearance);
                    let c = world.point_clearance(p);
                    assert!(c >= asked - 1e-9, "{guide:?}: {c} < {asked} at {p:?}");
                }
            }
        }
    }
}

/// A box to be put down 2 cm from the upper block's right face, across the target region
/// from the corridor's exit: no push along the guide turns in at 0.47 m there, so the plan
/// brings the box short of it and pushes it straight in, square to the face.
#[test]
fn a_box_is_put_down_2_cm_from_a_block_face_by_a_final_placement_push() {
    let goal = Vector2::new(1.315, 1.115); // the face is at x = 1.25
    let planner = common::planner(PlannerConfig::default());
    let plan = planner
        .plan(
            Pose2::new(-0.35, -0.5, 0.0).unwrap(),
            Target::Position(goal),
        )
        .unwrap();
    assert!(plan.actions.len() >= 2, "{plan:?}");
    let last = plan.actions.last().unwrap();
    let samples = last.trajectory.samples();
    // Straight, as long as the shortest placement push, ending at the target.
    assert!(samples.iter().all(|s| s.u.omega == 0.0));
    let (first, end) = (samples[0].state, last.trajectory.last().state);
    assert!((end.position() - goal).norm() < 1e-6);
    let length = (end.position() - first.position()).norm();
    assert!((length - PLACEMENT_LENGTHS[0]).abs() < 1e-6, "{length}");
    // Square to the face: the box moves in −x.
    assert!((end.position() - first.position()).normalize().x < -1.0 + 1e-6);
    // Every pose of every action free of obstacles, for the robot and the box in contact
    // (parry's exact distance).
    for action in &plan.actions {
        let mode = action.contact;
        assert_eq!(
            planner.contact_mode(action.side, action.lateral),
            Some(mode)
        );
        let contact = &planner.contact_modes()[mode];
        let footprint = Footprint::in_contact(contact).unwrap();
        for s in action.trajectory.samples() {
            let robot = contact.model().robot_pose(s.state);
            assert!(planner.world().clearance(&footprint, robot) > 0.0, "{s:?}");
        }
    }
}
