//! The command lines of the examples and the bridge (clap, derive): `--help` on each, typed
//! values, an error and exit code 2 for anything unknown or malformed, and the same flag
//! for the same thing everywhere (`--scenario FILE`, `--seed N`, `--out DIR`, `--bag DIR`).

use crate::Scenario;
use clap::{Args, Parser};
use push_coordinator::{Coordinator, CoordinatorEvent, Episode, LiveView, RosBag, SimWorld};
use std::path::PathBuf;

/// Which scenario to run, shared by every example.
#[derive(Debug, Clone, Args)]
pub struct ScenarioArgs {
    /// Scenario file (JSON, or YAML if named .yaml/.yml; fields in push_coordinator::scenario) [default: the example's own]
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Seed of the motion-capture noise and the planner, overriding the scenario's
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

impl ScenarioArgs {
    /// The scenario: `--scenario`, else `default` (a file in `examples/scenarios/`), else
    /// the built-in corridor task; `--seed` applied.
    pub fn load(&self, default: Option<&str>) -> Result<Scenario, String> {
        let path = self
            .scenario
            .as_ref()
            .map(|p| p.display().to_string())
            .or_else(|| default.map(|d| format!("{}/scenarios/{d}", env!("CARGO_MANIFEST_DIR"))));
        let mut scenario = match path {
            Some(path) => Scenario::from_file(&path).map_err(|e| e.to_string())?,
            None => Scenario::default(),
        };
        if let Some(seed) = self.seed {
            scenario.seed = seed;
        }
        Ok(scenario)
    }
}

/// Where an example writes its run log and pictures.
#[derive(Debug, Clone, Args)]
pub struct OutArgs {
    /// Folder for the run log and pictures [default: target/EXAMPLE]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Recording the example's (last) episode as a ROS 2 bag, or serving it live to Foxglove.
#[derive(Debug, Clone, Args)]
pub struct BagArgs {
    /// Record the run as a ROS 2 bag (rosbag2, MCAP storage; topics in
    /// push_coordinator::RosBag) in this folder, which must not exist or be empty
    #[arg(long, value_name = "DIR")]
    pub bag: Option<PathBuf>,
    /// Serve the same topics live to the Foxglove app on ws://localhost:PORT (Foxglove
    /// uses 8765; add --real-time to the corridor to watch at the robot's pace)
    #[arg(long, value_name = "PORT")]
    pub foxglove: Option<u16>,
}

impl BagArgs {
    /// Runs `scenario` as [`Scenario::run_with`] does, recording it into `--bag` and serving
    /// it on `--foxglove` if given (and saying where and how much).
    pub fn run(
        &self,
        scenario: &Scenario,
        progress: impl FnMut(f64, &str, f64),
        hook: impl FnMut(f64, &Coordinator, &SimWorld, &[CoordinatorEvent]),
    ) -> Result<Episode, push_coordinator::Error> {
        if self.bag.is_none() && self.foxglove.is_none() {
            return scenario.run_with(progress, hook);
        }
        let mut bag = self.bag.as_deref().map(RosBag::create).transpose()?;
        let mut live = self.foxglove.map(LiveView::serve).transpose()?;
        if let Some(live) = &live {
            println!(
                "serving the run to Foxglove on ws://localhost:{}",
                live.port()
            );
        }
        let episode = scenario.run_with_steps(progress, hook, |t, c, r| {
            if let Some(bag) = bag.as_mut() {
                bag.record(t, c, r)?;
            }
            match live.as_mut() {
                Some(live) => live.record(t, c, r),
                None => Ok(()),
            }
        })?;
        if let (Some(bag), Some(dir)) = (bag, &self.bag) {
            let counts = bag.finish()?;
            let total: u64 = counts.iter().map(|(_, n)| n).sum();
            println!(
                "bag: {total} messages on {} topics in {}",
                counts.len(),
                dir.display()
            );
        }
        Ok(episode)
    }
}

impl OutArgs {
    /// `--out`, else `target/<example>`.
    pub fn dir(&self, example: &str) -> String {
        match &self.out {
            Some(dir) => dir.display().to_string(),
            None => format!("target/{example}"),
        }
    }
}

/// `corridor`: the paper's first task in simulation.
#[derive(Debug, Parser)]
#[command(
    version,
    name = "corridor",
    about = "Push the 9 cm box through the 0.5 m corridor of the authors' arena, in simulation",
    long_about = "Push the 9 cm box through the 0.5 m corridor of the authors' arena, in \
simulation. Prints progress, writes the run log (JSON lines) and an SVG picture; exits 0 on \
success, 1 with the reason on failure, 2 on a bad command line or scenario."
)]
pub struct CorridorCli {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub out: OutArgs,
    /// Serve the coordinator's behavior tree live to Groot2 (or `btview`) on this port
    /// and the next (Nav2 uses 1667).
    #[arg(long, value_name = "PORT")]
    pub groot2: Option<u16>,
    /// Run no faster than real time, to watch it live.
    #[arg(long)]
    pub real_time: bool,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub bag: BagArgs,
}

/// `adversary`: the paper's Fig. 8 in simulation.
#[derive(Debug, Parser)]
#[command(
    version,
    name = "adversary",
    about = "Fig. 8 in simulation: the object is displaced mid-push (realign), then again (replan)"
)]
pub struct AdversaryCli {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub out: OutArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub bag: BagArgs,
}

/// `depot`: long pushes across Nav2's depot map.
#[derive(Debug, Parser)]
#[command(
    version,
    name = "depot",
    about = "Long pushes across a real ROS map (Nav2's depot): plan times, seeded episodes, one picture"
)]
pub struct DepotCli {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub scenario: ScenarioArgs,
    /// Seeds to plan, for the plan-time percentiles (1 to 100000)
    #[arg(long, value_name = "N", default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub plans: u64,
    /// Seeded episodes to simulate (success on the true pose, obstacle contacts; at most
    /// 100000)
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = clap::value_parser!(u64).range(0..=100_000))]
    pub episodes: u64,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub out: OutArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub bag: BagArgs,
}

/// `custom_robot`: a robot reached over UDP on loopback.
#[derive(Debug, Parser)]
#[command(
    version,
    name = "custom_robot",
    about = "Bring your own hardware: the coordinator drives a fake robot over UDP on loopback"
)]
pub struct CustomRobotCli {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub scenario: ScenarioArgs,
    /// How much faster than real time the fake robot and the coordinator's clock run
    #[arg(long, value_name = "X", default_value_t = 10.0, value_parser = time_scale)]
    pub time_scale: f64,
    /// Silence the robot's pose datagrams for 1 s of task time from this time (s), to show
    /// the safety stop
    #[arg(long, value_name = "T", value_parser = non_negative)]
    pub drop_link_at: Option<f64>,
}

/// `table1`: the Table I feasibility study.
#[derive(Debug, Parser)]
#[command(
    version,
    name = "table1",
    about = "Table I: false negatives and positives of the feasibility conditions over seeded trials"
)]
pub struct Table1Cli {
    /// Trials to run (split over the shards; 1 to 1000000)
    #[arg(long, value_name = "N", default_value_t = 500, value_parser = clap::value_parser!(u64).range(1..=MAX_TRIALS))]
    pub trials: u64,
    /// First seed; trial k uses seed + k
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Worker threads (the output does not depend on it)
    #[arg(long, value_name = "N", default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..=256))]
    pub threads: u64,
    /// Which study: `designed` (states chosen independently of any condition), `driving`
    /// (each condition drives its own trials, as in the paper) or `shadow` (every condition
    /// on the states the tree met)
    #[arg(long, value_enum, default_value_t = Table1Mode::Designed)]
    pub mode: Table1Mode,
    /// Shadow mode: check the conditions every N ticks of the tree (1: every tick)
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub check_every: u64,
    /// Designed mode: states drawn per episode (one plan each)
    #[arg(long, value_name = "N", default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    pub states: u64,
    /// The MPC conditions' control horizon Nc in samples of 0.1 s (inputs held after it;
    /// 0: free over the whole horizon)
    #[arg(long, value_name = "NC", default_value_t = 10, value_parser = clap::value_parser!(u64).range(0..=1000))]
    pub control_horizon: u64,
    /// Driving mode: the MPC condition's convergence tolerance (m; the paper's test passes a
    /// prediction ending this close to the reference). Designed and shadow modes sweep their
    /// own knob instead
    #[arg(long, value_name = "M", default_value_t = 0.01, value_parser = tolerance)]
    pub mpc_tolerance: f64,
    /// Driving mode: the MPC condition's rule. `ours`: the prediction's first and last
    /// poses against the nearest reference pose, with `--mpc-tolerance`; `authors`: against
    /// the reference poses of the same time, positions only, no tolerance (the authors'
    /// code; `ConvergenceMetric::authors`)
    #[arg(long, value_enum, default_value_t = MpcRule::Ours)]
    pub mpc_rule: MpcRule,
    /// Driving mode: the distance (m) the authors' collision rule keeps the object's centre
    /// from occupied 5 cm cells in the `Dubins, authors' cells` condition (theirs: 0.4).
    /// Designed and shadow modes sweep it from 0 to 0.4 instead
    #[arg(long, value_name = "M", default_value_t = 0.4, value_parser = tolerance)]
    pub cells_distance: f64,
    /// Also run at mismatch levels 0 and 2 and draw FN against the level
    #[arg(long, conflicts_with = "merge")]
    pub sensitivity: bool,
    /// Run only shard K of N (trials k with k mod N = K), e.g. `--shard 0/4`; `auto/N`
    /// takes K from the scheduler: `SLURM_ARRAY_TASK_ID` (minus `SLURM_ARRAY_TASK_MIN`) or
    /// `JOB_COMPLETION_INDEX` (a Kubernetes Indexed Job)
    #[arg(long, value_name = "K/N", default_value = "0/1", value_parser = shard)]
    pub shard: (u64, u64),
    /// Merge the checks of these CSV files (from shards) instead of running trials
    #[arg(long, value_name = "CSV", num_args = 1.., conflicts_with_all = ["trials", "shard"])]
    pub merge: Vec<PathBuf>,
    /// How the simulated robot and box differ from the models: `ideal`, `paper`, or a JSON
    /// file with `ModelMismatch`'s fields
    #[arg(long, value_name = "PROFILE|FILE", default_value = "ideal")]
    pub mismatch: String,
    /// Scale the profile's departure from ideal (0: ideal, 1: the profile, 2: twice it;
    /// at most 10)
    #[arg(long, value_name = "L", default_value_t = 1.0, value_parser = mismatch_level)]
    pub mismatch_level: f64,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub out: OutArgs,
}

/// Most trials one `table1` run takes (its results are held in memory).
pub const MAX_TRIALS: u64 = 1_000_000;
/// Largest first seed of `families` (so that first + seeds never overflows).
pub const MAX_FIRST_SEED: u64 = 1 << 48;

fn mismatch_level(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if v.is_finite() && (0.0..=10.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v} is not a level in [0, 10]"))
    }
}

fn tolerance(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if v.is_finite() && (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v} is not in [0, 1] m"))
    }
}

/// The MPC feasibility condition's rule in `table1`'s driving mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MpcRule {
    /// Nearest reference pose, heading counted, 1 cm tolerance (the coordinator's default).
    Ours,
    /// The reference poses of the same time, positions only, no tolerance.
    Authors,
}

/// The `table1` study's modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Table1Mode {
    /// Every condition on the states the tree met while pushing.
    Shadow,
    /// Each condition drives its own trials.
    Driving,
    /// States independent of any condition.
    Designed,
}

/// `families`: success over seeds, one family of trouble at a time.
#[derive(Debug, Parser)]
#[command(
    version,
    name = "families",
    about = "Run scenario families (the corridor task with one kind of trouble each) over many \
seeds and count successes on the true pose, obstacle contacts and failures with their reasons"
)]
pub struct FamiliesCli {
    /// Families to run [default: all]
    #[arg(long, value_name = "NAME", value_enum, num_args = 1..)]
    pub family: Vec<crate::families::Family>,
    /// Seeds per family
    #[arg(long, value_name = "N", default_value_t = 200, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub seeds: u64,
    /// First seed; the family's seeds are first, first + 1, … (at most 2⁴⁸)
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = clap::value_parser!(u64).range(0..=MAX_FIRST_SEED))]
    pub first: u64,
    /// Worker threads (the counts do not depend on it)
    #[arg(long, value_name = "N", default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..=256))]
    pub threads: u64,
    /// Plan the object's path with the paper's RRT* instead of the clearance grid
    #[arg(long)]
    pub rrt_star: bool,
}

/// `bridge`: the coordinator over JSON lines on stdin / stdout.
#[derive(Debug, Parser)]
#[command(
    version,
    name = "bridge",
    about = "Drive the pushing coordinator from another process over JSON lines on stdin / stdout \
(protocol: push_examples::bridge)"
)]
pub struct BridgeCli {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub scenario: ScenarioArgs,
}

fn time_scale(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if (0.1..=50.0).contains(&x) {
        Ok(x)
    } else {
        Err(format!("{x} is not within 0.1..=50"))
    }
}

fn non_negative(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(format!("{x} is not a finite time ≥ 0"))
    }
}

fn shard(s: &str) -> Result<(u64, u64), String> {
    let bad = || format!("'{s}' is not K/N with 0 ≤ K < N (or auto/N)");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let n = n.parse::<u64>().map_err(|_| bad())?;
    let k = if k == "auto" {
        scheduler_index()?
    } else {
        k.parse::<u64>().map_err(|_| bad())?
    };
    if k >= n {
        return Err(format!("{}: shard {k} of {n}", bad()));
    }
    Ok((k, n))
}

/// The shard index a scheduler gives this process: Slurm's array task (counted from the
/// array's first index) or a Kubernetes Indexed Job's completion index.
pub fn scheduler_index() -> Result<u64, String> {
    let var = |name: &str| -> Result<Option<u64>, String> {
        match std::env::var(name) {
            Ok(v) => v
                .trim()
                .parse::<u64>()
                .map(Some)
                .map_err(|_| format!("{name}={v} is not an index")),
            Err(_) => Ok(None),
        }
    };
    if let Some(task) = var("SLURM_ARRAY_TASK_ID")? {
        let first = var("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        return task.checked_sub(first).ok_or_else(|| {
            format!("SLURM_ARRAY_TASK_ID {task} is below SLURM_ARRAY_TASK_MIN {first}")
        });
    }
    var("JOB_COMPLETION_INDEX")?
        .ok_or_else(|| "--shard auto/N needs SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX".into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::error::ErrorKind;
    use clap::CommandFactory;

    #[test]
    fn every_command_line_is_consistent() {
        for cmd in [
            CorridorCli::command(),
            AdversaryCli::command(),
            DepotCli::command(),
            CustomRobotCli::command(),
            Table1Cli::command(),
            BridgeCli::command(),
        ] {
            cmd.debug_assert();
        }
    }

    #[test]
    fn help_is_help_and_unknown_or_malformed_flags_are_errors() {
        let kind = |args: &[&str]| CorridorCli::try_parse_from(args).unwrap_err().kind();
        assert_eq!(kind(&["corridor", "--help"]), ErrorKind::DisplayHelp);
        assert_eq!(
            kind(&["corridor", "--sed", "3"]),
            ErrorKind::UnknownArgument
        );
        assert_eq!(
            kind(&["corridor", "--seed", "abc"]),
            ErrorKind::ValueValidation
        );
        let ok = CorridorCli::try_parse_from(["corridor", "--seed", "7", "--out", "x"]).unwrap();
        assert_eq!(ok.scenario.seed, Some(7));
        assert_eq!(ok.out.dir("corridor"), "x");
        let default = CorridorCli::try_parse_from(["corridor"]).unwrap();
        assert_eq!(default.out.dir("corridor"), "target/corridor");
        assert_eq!(default.bag.bag, None);
        let bag = AdversaryCli::try_parse_from(["adversary", "--bag", "b"]).unwrap();
        assert_eq!(bag.bag.bag.as_deref(), Some(std::path::Path::new("b")));
        let live = CorridorCli::try_parse_from(["corridor", "--foxglove", "8765"]).unwrap();
        assert_eq!(live.bag.foxglove, Some(8765));
        assert_eq!(
            kind(&["corridor", "--foxglove", "70000"]),
            ErrorKind::ValueValidation
        );
    }

    #[test]
    fn table1_values_are_checked() {
        let parse = |args: &[&str]| Table1Cli::try_parse_from(args);
        assert_eq!(parse(&["t", "--shard", "2/4"]).unwrap().shard, (2, 4));
        for bad in ["4/4", "1", "a/b", "1/0"] {
            assert!(parse(&["t", "--shard", bad]).is_err(), "{bad}");
        }
        assert!(parse(&["t", "--threads", "0"]).is_err());
        assert!(parse(&["t", "--check-every", "0"]).is_err());
        assert!(parse(&["t", "--merge", "a.csv", "--trials", "3"]).is_err());
        let m = parse(&["t", "--merge", "a.csv", "b.csv"]).unwrap();
        assert_eq!(m.merge.len(), 2);
        let d = parse(&["t"]).unwrap();
        assert_eq!(
            (d.mode, d.check_every, d.states, d.control_horizon),
            (Table1Mode::Designed, 1, 20, 10)
        );
        assert_eq!(
            parse(&["t", "--mode", "driving"]).unwrap().mode,
            Table1Mode::Driving
        );
        for bad in [
            &["t", "--mode", "both"][..],
            &["t", "--states", "0"],
            &["t", "--control-horizon", "-1"],
            &["t", "--sensitivity", "--merge", "a.csv"],
            &["t", "--mpc-tolerance", "NaN"],
            &["t", "--mpc-tolerance", "-0.1"],
            // Regressions: 10¹² trials aborted at 1 GB; a NaN level exited 1, not 2.
            &["t", "--trials", "1000000000000"],
            &["t", "--trials", "0"],
            &["t", "--mismatch-level", "nan"],
            &["t", "--mismatch-level", "inf"],
            &["t", "--mismatch-level", "-1"],
        ] {
            assert!(parse(bad).is_err(), "{bad:?}");
        }
    }

    /// Regression: `families --first 18446744073709551615` exited 0 printing `NaN %`.
    #[test]
    fn every_count_flag_is_capped() {
        let families = |args: &[&str]| FamiliesCli::try_parse_from(args);
        assert!(families(&["f", "--first", "18446744073709551615"]).is_err());
        assert!(families(&["f", "--first", &MAX_FIRST_SEED.to_string()]).is_ok());
        assert!(families(&["f", "--seeds", "0"]).is_err());
        let depot = |args: &[&str]| DepotCli::try_parse_from(args);
        assert!(depot(&["d", "--plans", "0"]).is_err());
        assert!(depot(&["d", "--episodes", "100001"]).is_err());
        for version in [
            CorridorCli::try_parse_from(["c", "--version"]).unwrap_err(),
            FamiliesCli::try_parse_from(["f", "--version"]).unwrap_err(),
            BridgeCli::try_parse_from(["b", "--version"]).unwrap_err(),
        ] {
            assert_eq!(version.kind(), clap::error::ErrorKind::DisplayVersion);
        }
    }

    #[test]
    fn custom_robot_refuses_times_out_of_range() {
        let parse = |args: &[&str]| CustomRobotCli::try_parse_from(args);
        assert_eq!(parse(&["c"]).unwrap().time_scale, 10.0);
        assert!(parse(&["c", "--time-scale", "0"]).is_err());
        assert!(parse(&["c", "--time-scale", "NaN"]).is_err());
        assert!(parse(&["c", "--drop-link-at", "-1"]).is_err());
        assert!(parse(&["c", "--drop-link-at", "inf"]).is_err());
    }

    #[test]
    fn a_missing_scenario_file_is_an_error_naming_it() {
        let args = ScenarioArgs {
            scenario: Some("/nonexistent/s.json".into()),
            seed: None,
        };
        assert!(args.load(None).unwrap_err().contains("/nonexistent/s.json"));
        let built_in = ScenarioArgs {
            scenario: None,
            seed: Some(9),
        };
        assert_eq!(built_in.load(None).unwrap().seed, 9);
        assert!(built_in.load(Some("adversary.json")).is_ok());
    }
}
