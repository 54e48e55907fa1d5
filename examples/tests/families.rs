//! The scenario families (push_examples::families) over their first 20 seeds, each held to
//! a lower bound; the counts over 200 seeds are in BENCHMARKS.md (`--example families`).

use push_examples::families::{run, Family, FamilyCount};

fn family(f: Family) -> FamilyCount {
    let c = run(f, 0..20, 2);
    eprintln!("{}: {c:?}", f.name());
    // Every failure says why, with the leaf that failed.
    for (seed, why) in &c.failures {
        assert!(
            why.contains('!') || why.contains("true error"),
            "seed {seed}: {why}"
        );
    }
    c
}

#[test]
fn the_plain_corridor_always_succeeds_without_contact() {
    let c = family(Family::Corridor);
    assert_eq!((c.succeeded, c.contacts), (20, 0), "{c:?}");
}

#[test]
fn a_mid_push_shove_is_recovered_without_contact() {
    // Measured: 20 of these 20, 200 of 200.
    let c = family(Family::Shove);
    assert!(c.succeeded >= 19 && c.contacts == 0, "{c:?}");
}

#[test]
fn a_box_put_down_in_the_corridor_is_pushed_on_without_contact() {
    // Measured: 20 of these 20, 200 of 200.
    let c = family(Family::IntoCorridor);
    assert!(c.succeeded >= 19 && c.contacts == 0, "{c:?}");
}

#[test]
fn a_wall_across_the_plan_is_planned_around_without_contact() {
    let c = family(Family::Wall);
    assert_eq!((c.succeeded, c.contacts), (20, 0), "{c:?}");
}

#[test]
fn a_box_put_down_near_a_wall_is_recovered_without_contact() {
    // Measured: 20 of these 20, 180 of 200 — the open case (BENCHMARKS.md): from 13 of the
    // 200 poses, between the outer bottom wall and the left block, no full-side push at a
    // 0.47 m radius leaves.
    let c = family(Family::NearWall);
    assert!(c.succeeded >= 18 && c.contacts == 0, "{c:?}");
}

#[test]
fn a_shove_that_leaves_the_box_by_a_wall_is_recovered_without_contact() {
    // Measured: 20 of these 20, 198 of 200.
    let c = family(Family::WallShove);
    assert!(
        c.succeeded >= 19 && c.contacts == 0 && c.missed_disturbances == 0,
        "{c:?}"
    );
}

#[test]
fn a_box_is_put_down_against_a_wall_or_in_a_corner_within_3_cm_without_contact() {
    // Measured: 20 of these 20, 200 of 200.
    let c = family(Family::WallTarget);
    assert!(c.succeeded >= 18 && c.contacts == 0, "{c:?}");
}

#[test]
fn wall_targets_lie_2_to_12_cm_from_a_wall_and_leave_room_for_the_box() {
    let world = push_planner::CollisionWorld::authors_arena();
    let mut corners = 0;
    for seed in 0..200 {
        let s = Family::WallTarget.scenario(seed);
        let goal = s.target.position();
        // The box's side (4.5 cm from its centre) 2–12 cm from the nearest wall.
        let gap = world.point_clearance(goal) - 0.045;
        assert!(
            (0.02 - 1e-9..=0.12 + 1e-9).contains(&gap),
            "seed {seed}: {gap}"
        );
        assert!((s.coordinator.target_tolerance.distance - 0.03).abs() < 1e-12);
        // In a corner: near a second wall too (its distance along the other axis).
        let near = |dx: f64, dy: f64| {
            !world.point_free(goal + push_mechanics::Vector2::new(dx, dy) * (0.045 + 0.12 + 1e-6))
        };
        let (x, y) = (
            near(1.0, 0.0) || near(-1.0, 0.0),
            near(0.0, 1.0) || near(0.0, -1.0),
        );
        corners += usize::from(x && y);
    }
    // Four of the nine places are corners.
    assert!((60..=120).contains(&corners), "{corners} corners");
}

#[test]
fn a_wall_shove_leaves_the_box_5_to_15_cm_from_an_obstacle_beside_where_it_was_pushed() {
    let world = push_planner::CollisionWorld::authors_arena();
    let shape = push_mechanics::ObjectShape::square(0.09).unwrap();
    let footprint = push_planner::Footprint::object(&shape).unwrap();
    for seed in 0..4 {
        let s = Family::WallShove.scenario(seed);
        let [push_coordinator::Disturbance::Displace { at, pose }] = s.disturbances[..] else {
            panic!("seed {seed}: {:?}", s.disturbances);
        };
        assert!((15.0..=45.2).contains(&at), "seed {seed}: at {at}");
        let gap = world.clearance(&footprint, pose);
        assert!(
            (0.049..=0.151).contains(&gap),
            "seed {seed}: {gap} m at {pose:?}"
        );
        // The same scenario again: the draw is a function of the seed.
        assert_eq!(
            Family::WallShove.scenario(seed).disturbances,
            s.disturbances
        );
    }
}
