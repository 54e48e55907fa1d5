//! One piece of work, once, for counting its instructions with valgrind's callgrind (a
//! count does not depend on the machine's load, as times do): the full plan of the corridor
//! task, or Alg. 1's worst case (by our footprint rule or the authors' occupied cells), in the authors' arena with `N` 2 cm squares scattered or
//! clustered. `--run none` builds the same world and does nothing else, so that the
//! difference of two counts is the work's own. `push-planner/benches/instructions.sh`
//! prints the table of BENCHMARKS.md.
//!
//! `valgrind --tool=callgrind target/release/examples/instructions -- --obstacles N --layout scattered|clustered --run plan|alg1|alg1-cells|none`

#[path = "../benches/common/scenes.rs"]
mod scenes;

use push_planner::{
    CollisionRule, FeasibilityChecker, FeasibilityConfig, OccupiedCellRule, PlannerConfig,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let n: usize = value("--obstacles").map_or(Ok(0), |v| v.parse())?;
    let world = match value("--layout").as_deref() {
        Some("clustered") => scenes::clustered_arena(n, 7),
        _ => scenes::cluttered_arena(n, 7),
    };
    let contact = scenes::contacts()[2].clone().expect("side 2");
    let checker = FeasibilityChecker::new(&contact, 0.47, FeasibilityConfig::default())?;
    // The authors' rule at 5 cm from occupied cells, so that the start is free among the
    // 2 cm squares and every candidate is examined.
    let cells = FeasibilityChecker::new(
        &contact,
        0.47,
        FeasibilityConfig {
            rule: CollisionRule::OccupiedCells(OccupiedCellRule {
                distance: 0.05,
                ..OccupiedCellRule::default()
            }),
            ..FeasibilityConfig::default()
        },
    )?;
    let (unreachable, object) = scenes::unreachable_reference();
    let planner = scenes::planner(world.clone(), PlannerConfig::default());
    let (start, target) = scenes::corridor_task();
    // The clearance field is built at the first query: build it here, in the setup.
    let _ = world.point_clearance_bound(start.position(), 1.0);
    let _ = planner.world().point_clearance_bound(start.position(), 1.0);
    // So are the authors' occupied cells, at the first check by their rule.
    let _ = cells.check(&unreachable, object, &world);
    match value("--run").as_deref() {
        Some("plan") => {
            let plan = planner.plan(start, target)?;
            println!("plan: {} actions, {:.2} m", plan.actions.len(), plan.length);
        }
        Some("alg1") => {
            let verdict = std::hint::black_box(checker.check(&unreachable, object, &world));
            println!("alg1: {:?}", verdict.is_ok());
        }
        Some("alg1-cells") => {
            let verdict = std::hint::black_box(cells.check(&unreachable, object, &world))?;
            match verdict {
                push_planner::Feasibility::Infeasible { examined, reason } => {
                    println!("alg1 by the authors' cells: {reason:?}, {examined} examined")
                }
                other => println!("alg1 by the authors' cells: {other:?}"),
            }
        }
        _ => println!("setup only"),
    }
    Ok(())
}
