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
    // Measured: 19 of these 20, 199 of 200.
    let c = family(Family::Shove);
    assert!(c.succeeded >= 18 && c.contacts == 0, "{c:?}");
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
fn a_box_put_down_near_a_wall_is_recovered_more_often_than_not_without_contact() {
    // Measured: 15 of these 20, 145 of 200 — the open case (BENCHMARKS.md): full-side
    // pushes at a 0.47 m radius cannot turn a box away from a wall 5–15 cm off.
    let c = family(Family::NearWall);
    assert!(c.succeeded >= 14 && c.contacts == 0, "{c:?}");
}
