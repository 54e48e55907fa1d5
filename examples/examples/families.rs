//! Scenario families over many seeds: `cargo run --release -p push-examples --example
//! families -- --seeds 200` prints, per family, the successes on the true pose, the failures
//! that ended with the object cornered (no push the robot could make gave it more room),
//! the contacts with obstacles, the disturbances the plant could not apply and every
//! failure's reason.

use clap::Parser;
use push_examples::cli::FamiliesCli;
use push_examples::families::{run_guided, Family};
use push_planner::PathGuide;

fn main() {
    let cli = FamiliesCli::parse();
    let families = if cli.family.is_empty() {
        Family::ALL.to_vec()
    } else {
        cli.family.clone()
    };
    println!(
        "| family | seeds | succeed on the true pose | ended cornered | contacts | disturbance missed | plans | escape pushes |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let (mut failures, mut contacts) = (Vec::new(), Vec::new());
    for f in families {
        let guide = if cli.rrt_star {
            PathGuide::RrtStar
        } else {
            PathGuide::default()
        };
        let c = run_guided(
            f,
            cli.first..cli.first + cli.seeds,
            cli.threads as usize,
            guide,
        );
        println!(
            "| {} | {} | {} ({:.1} %) | {} | {} | {} | {} | {} |",
            f.name(),
            c.seeds,
            c.succeeded,
            100.0 * c.succeeded as f64 / c.seeds as f64,
            c.cornered,
            c.contacts,
            c.missed_disturbances,
            c.plans,
            c.escapes
        );
        failures.extend(c.failures.into_iter().map(|(s, why)| (f.name(), s, why)));
        contacts.extend(c.contact_seeds.into_iter().map(|(s, n)| (f.name(), s, n)));
    }
    for (family, seed, why) in failures {
        println!("{family} seed {seed}: {why}");
    }
    for (family, seed, n) in contacts {
        println!("{family} seed {seed}: {n} contacts");
    }
}
