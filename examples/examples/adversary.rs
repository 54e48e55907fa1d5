//! The paper's Fig. 8 in simulation: mid-push an external actor displaces the object
//! (contact is lost: the tree moves away, realigns, moves into contact and pushes on), and
//! later displaces it so that the plan becomes infeasible (the tree replans). Prints the
//! events in order, writes the log and the picture, exits 0 on success.
//!
//! `cargo run --release -p push-examples --example adversary -- [--scenario FILE] [--seed N] [--out DIR] [--bag DIR]`

use clap::Parser;
use push_examples::cli::AdversaryCli;

fn main() {
    let cli = AdversaryCli::parse();
    let scenario = cli
        .scenario
        .load(Some("adversary.json"))
        .unwrap_or_else(|e| {
            eprintln!("cannot read the scenario: {e}");
            std::process::exit(2);
        });
    let out = cli.out.dir("adversary");
    let episode = match cli.bag.run(&scenario, |_, _, _| {}, |_, _, _, _| {}) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("failure: {e}");
            std::process::exit(1);
        }
    };
    for (t, e) in episode.log.events() {
        println!(
            "{t:6.1} s  {}",
            serde_json::to_string(e).unwrap_or_default()
        );
    }
    for (t, p) in &episode.log.disturbances {
        println!(
            "{t:6.1} s  disturbance: object put at ({:.2}, {:.2}, {:.2})",
            p.x, p.y, p.theta
        );
    }
    let _ = std::fs::create_dir_all(&out);
    if let Ok(mut f) = std::fs::File::create(format!("{out}/run.jsonl")) {
        let _ = episode.log.write_jsonl(&mut f);
    }
    let _ = std::fs::write(format!("{out}/run.svg"), episode.log.to_svg(&episode.world));
    println!(
        "{}: {} after {:.1} s, {} plans; {out}/run.svg",
        if episode.success {
            "success"
        } else {
            "failure"
        },
        episode.reason,
        episode.time,
        episode.log.plans.len()
    );
    if !episode.success {
        std::process::exit(1);
    }
}
