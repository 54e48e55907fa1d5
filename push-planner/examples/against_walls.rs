//! Boxes set down beside a wall: how often a plan (or an escape push that leads to one)
//! leaves them, by the gap to the nearest obstacle and by how far the box is turned from
//! square to the walls (the authors' arena, whose walls are all axis-aligned), and what the
//! others end with. `cargo run --release -p push-planner --example against_walls`

use push_mechanics::{ObjectShape, Pose2, PusherGeometry, SideContact, SplitMix64, Vector2};
use push_planner::{CollisionWorld, Error, Footprint, NoPlan, Planner, PlannerConfig, Target};
use std::f64::consts::FRAC_PI_4;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let shape = ObjectShape::square(0.09)?;
    let contacts = SideContact::all_sides(&shape, &PusherGeometry::turtlebot3_burger(), 0.2)?;
    let world = CollisionWorld::authors_arena();
    let planner = Planner::new(&contacts, world.clone(), PlannerConfig::default())?;
    let object = Footprint::object(&shape)?;
    let target = Target::Position(Vector2::new(1.9, 1.0));
    let b = world.bounds();
    println!("| gap (cm) | turned from square (rad) | boxes | plan | escape push, then plan | cornered | no escape |");
    println!("|---|---|---|---|---|---|---|");
    for (gap_lo, gap_hi) in [(0.005, 0.01), (0.01, 0.02), (0.02, 0.04), (0.04, 0.08)] {
        for (turn_lo, turn_hi) in [(0.0, 0.3), (0.3, FRAC_PI_4)] {
            let mut rng = SplitMix64::new(1);
            let (mut n, mut counts) = (0, [0usize; 4]);
            while n < 50 {
                let p = Vector2::new(
                    b[0] + rng.uniform() * (b[2] - b[0]),
                    b[1] + rng.uniform() * (b[3] - b[1]),
                );
                // Square to the walls plus a turn in the band, either way, any quadrant.
                let turn = turn_lo + rng.uniform() * (turn_hi - turn_lo);
                let sign = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
                let quadrant = (rng.uniform() * 4.0).floor() - 1.0;
                let pose = Pose2::new(p.x, p.y, quadrant * 2.0 * FRAC_PI_4 + sign * turn)?;
                let gap = world.separation(&object, pose, 0.1);
                if !(gap_lo..gap_hi).contains(&gap) || (p - target.position()).norm() < 0.5 {
                    continue;
                }
                n += 1;
                let k = match planner.plan(pose, target) {
                    Ok(_) => 0,
                    Err(_) => match planner.escape_push(pose, target) {
                        Ok(_) => 1,
                        Err(Error::NoPlan(NoPlan::Cornered { .. })) => 2,
                        Err(_) => 3,
                    },
                };
                counts[k] += 1;
            }
            println!(
                "| {:.1}–{:.1} | {turn_lo:.2}–{turn_hi:.2} | {n} | {} | {} | {} | {} |",
                100.0 * gap_lo,
                100.0 * gap_hi,
                counts[0],
                counts[1],
                counts[2],
                counts[3]
            );
        }
    }
    Ok(())
}
