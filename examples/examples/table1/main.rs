//! Table I at scale: how good is each plan-feasibility condition, and which should drive
//! the tree?
//!
//! The corridor task, seeded: motion-capture noise, plant frictions within ±30 % of the
//! model's, and the robot's and box's departure from the models (`--mismatch ideal|paper|
//! FILE`, scaled by `--mismatch-level`). Three modes:
//!
//! - **`designed`** (default): states independent of any condition. Each episode plans the
//!   task once, then puts the box 0–15 cm sideways and 0–0.6 rad off a random reference
//!   sample (next to walls too), the robot in contact; every condition judges the measured
//!   state. FN and FP per check, with Wilson intervals and a bootstrap over episodes.
//! - **`driving`**: as in the paper, each condition drives its own trials (the same trials
//!   for each: half of them shoved mid-push); every replan the condition starts is judged
//!   by the truth from that state. FN per trial = trials with an unnecessary replan.
//! - **`shadow`**: the tree (tube + Alg. 1) drives; every `--check-every` ticks (default:
//!   every tick) in proper contact, every condition judges the same state.
//!
//! The conditions: Alg. 1, the MPC prediction at T = 2.5 / 5.0 / 7.5 s (control horizon
//! `--control-horizon`, 1 s by default: the paper attributes its horizon ordering to it), and
//! ours (see `study.rs`). Each has a knob (Alg. 1's clearance, the MPC's required end/start
//! distance ratio, the tube's width, the clearance along the prediction): the FN–FP
//! curves sweep it. The ground truth (`truth.rs`)
//! asks whether the system can still follow the plan from the true state: the best of
//! MPC rollouts at N = 25, 50 and a Dubins rejoin, under the same mismatch.
//!
//! A solver failure is its own outcome (`S` in the CSV), never "infeasible". Every solve is
//! bounded by iterations, never by wall-clock time: the CSV is the same bytes for any
//! `--threads`, any `--shard` split and any load.
//!
//! `cargo run --release -p push-examples --example table1 -- [--mode designed|driving|shadow] [--trials 500] [--mismatch paper] [--threads 2] [--shard K/N] [--out DIR] [--merge A.csv B.csv …] [--sensitivity]`

mod charts;
mod modes;
mod stats;
mod study;
mod truth;

use clap::{CommandFactory, Parser};
use modes::{DrivenRun, Settings, DRIVERS};
use push_examples::cli::{MpcRule, Table1Cli, Table1Mode};
use push_examples::MismatchSpec;
use push_mpc::ConvergenceMetric;
use stats::{pct, wilson, Rate};
use std::time::Instant;
use study::{Check, CONDITIONS};

/// What makes this run's figures, as each picture names it: the command line (without
/// `--threads` and `--out`, which change no result) and the commit of the source tree it
/// runs from (`-dirty` with uncommitted changes; `unknown` outside a git checkout).
fn made_by() -> &'static str {
    static MADE: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    MADE.get_or_init(|| {
        let git = |what: &[&str]| {
            std::process::Command::new("git")
                .args(what)
                .current_dir(env!("CARGO_MANIFEST_DIR"))
                .output()
                .ok()
                .filter(|o| o.status.success())
                .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        };
        let commit = match (
            git(&["rev-parse", "--short=7", "HEAD"]),
            git(&["status", "--porcelain", "--untracked-files=no"]),
        ) {
            (Some(c), Some(changes)) if changes.is_empty() => c,
            (Some(c), Some(_)) => format!("{c}-dirty"),
            _ => "unknown".to_string(),
        };
        format!(
            "{} · commit {commit}",
            results_command(std::env::args().skip(1))
        )
    })
}

/// The command line `table1 ARGS…` less the options that change no result (`--threads`,
/// `--out`, with their values, as `--out DIR` or `--out=DIR`).
fn results_command(args: impl IntoIterator<Item = String>) -> String {
    let mut kept = vec!["table1".to_string()];
    let mut skip = false;
    for a in args {
        if std::mem::take(&mut skip) {
            continue;
        }
        let flag = a.split('=').next().unwrap_or_default();
        if flag == "--threads" || flag == "--out" {
            skip = !a.contains('=');
            continue;
        }
        kept.push(a);
    }
    kept.join(" ")
}

/// A rate with its 95 % interval: `(rate, low, high)`.
type Interval = (f64, f64, f64);

/// The checks of a shadow or designed run on the shard's trials.
fn run_checks(mode: Table1Mode, trials: &[u64], threads: usize, s: &Settings) -> Vec<Check> {
    let per: Vec<Vec<Check>> = modes::run_parallel(trials, threads, |t| match mode {
        Table1Mode::Designed => modes::designed_episode(t, s),
        _ => modes::shadow_trial(t, s),
    });
    per.into_iter().flatten().collect()
}

/// Every driver on each of `trials`, trial-major.
fn run_driven(trials: &[u64], threads: usize, s: &Settings) -> Vec<DrivenRun> {
    let n = DRIVERS.len() as u64;
    let items: Vec<u64> = trials
        .iter()
        .flat_map(|&t| (0..n).map(move |d| t * n + d))
        .collect();
    modes::run_parallel(&items, threads, |i| {
        modes::driving_trial(i / n, (i % n) as usize, s)
    })
}

/// Per condition at its operating point: FN per trial, FN and FP per check, no verdict.
struct Rates {
    fn_trial: (f64, f64, f64),
    fn_check: Rate,
    fp_check: Rate,
    no_verdict: usize,
}

/// FN and FP per check of `condition` at knob `x`.
fn rates_at(checks: &[Check], condition: usize, x: f64) -> Rates {
    let verdict = CONDITIONS[condition].verdict;
    // (trial, verdict, truth) where both exist.
    let judged: Vec<(u64, bool, bool)> = checks
        .iter()
        .filter_map(|c| Some((c.trial, verdict(c, x)?, c.truth?)))
        .collect();
    let trials: std::collections::BTreeSet<u64> = checks.iter().map(|c| c.trial).collect();
    let fn_trials = trials
        .iter()
        .filter(|&&t| judged.iter().any(|c| c.0 == t && c.2 && !c.1))
        .count();
    Rates {
        fn_trial: wilson(fn_trials, trials.len()),
        fn_check: Rate::over(judged.iter().map(|&(t, v, truth)| (t, truth, !v))),
        fp_check: Rate::over(judged.iter().map(|&(t, v, truth)| (t, !truth, v))),
        no_verdict: checks.len() - judged.len(),
    }
}

/// The table and pictures of a shadow or designed run; returns FN per check at each
/// condition's operating point (for the sensitivity chart).
fn report_checks(
    mode: Table1Mode,
    checks: &[Check],
    out: &str,
    tag: &str,
) -> Result<Vec<Interval>, Box<dyn std::error::Error>> {
    let trials = checks
        .iter()
        .map(|c| c.trial)
        .collect::<std::collections::BTreeSet<_>>()
        .len();
    let feasible = checks.iter().filter(|c| c.truth == Some(true)).count();
    let no_truth = checks.iter().filter(|c| c.truth.is_none()).count();
    let lost = checks.iter().filter(|c| c.contact_lost).count();
    let unit = if mode == Table1Mode::Designed {
        "episode"
    } else {
        "trial"
    };
    println!(
        "{trials} {unit}s with checks, {} checks: {feasible} truly feasible, {} truly infeasible ({lost} by contact loss alone), {no_truth} without truth (every rollout's MPC failed)",
        checks.len(),
        checks.len() - feasible - no_truth
    );
    println!("| condition | paper FN | FN per {unit} | FN per check [Wilson] [bootstrap] | FP per check [Wilson] [bootstrap] | no verdict |");
    println!("|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    let mut fn_at_op = Vec::new();
    for (i, c) in CONDITIONS.iter().enumerate() {
        let r = rates_at(checks, i, c.operating);
        println!(
            "| {} | {} | {} | {} | {} | {} |",
            c.name,
            c.paper_fn,
            pct(r.fn_trial),
            r.fn_check.text(),
            r.fp_check.text(),
            r.no_verdict
        );
        fn_at_op.push(r.fn_check.wilson);
        rows.push((
            c.name.to_string(),
            format!("paper FN: {}", c.paper_fn),
            vec![r.fn_trial, r.fn_check.wilson, r.fp_check.wilson],
        ));
    }
    let series = [
        format!("false negatives per {unit}"),
        "false negatives per check".to_string(),
        "false positives per check".to_string(),
    ];
    let series: Vec<&str> = series.iter().map(String::as_str).collect();
    let bars = charts::bars(
        &format!("Feasibility conditions ({mode:?} mode): FN and FP, 95 % Wilson intervals"),
        made_by(),
        &series,
        &rows,
    );
    std::fs::write(format!("{out}/table1_{tag}.svg"), bars)?;
    println!("\nFN–FP curves (per check; each condition's knob swept; * = operating point):");
    println!("| condition | knob | value | FN per check | FP per check |");
    println!("|---|---|---|---|---|");
    let mut curves = Vec::new();
    for (i, c) in CONDITIONS.iter().enumerate() {
        let mut points = Vec::new();
        for &x in c.sweep {
            let r = rates_at(checks, i, x);
            let star = if x == c.operating { " *" } else { "" };
            println!(
                "| {} | {} | {x}{star} | {} | {} |",
                c.name,
                c.knob,
                r.fn_check.text(),
                r.fp_check.text()
            );
            let with_boot = |r: &Rate| (r.wilson.0, r.boot.0, r.boot.1);
            points.push((with_boot(&r.fp_check), with_boot(&r.fn_check), x));
        }
        let op = c.sweep.iter().position(|&x| x == c.operating);
        curves.push((c.name.to_string(), c.knob.to_string(), points, op));
    }
    let svg = charts::curves(
        &format!("FN against FP per check as each condition's knob sweeps ({mode:?} mode)"),
        made_by(),
        &curves,
    );
    std::fs::write(format!("{out}/curves_{tag}.svg"), svg)?;
    println!("wrote {out}/table1_{tag}.svg and {out}/curves_{tag}.svg");
    Ok(fn_at_op)
}

/// The table and picture of a driving run; returns FN per trial per driver.
fn report_driven(
    runs: &[DrivenRun],
    out: &str,
    tag: &str,
) -> Result<Vec<Interval>, Box<dyn std::error::Error>> {
    println!("| condition driving | paper FN | FN per trial [Wilson] | replans per trial | of which before a push (not judged) | success | mean task time | trials |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    let mut out_fn = Vec::new();
    for (d, (_, name, paper)) in DRIVERS.iter().enumerate() {
        let mine: Vec<&DrivenRun> = runs.iter().filter(|r| r.driver == d).collect();
        let n = mine.len();
        let fn_trials = mine.iter().filter(|r| r.unnecessary_at.is_some()).count();
        let success = mine.iter().filter(|r| r.success).count();
        let replans: usize = mine.iter().map(|r| r.replans).sum();
        let unpushed: usize = mine.iter().map(|r| r.unpushed).sum();
        let time = mine.iter().map(|r| r.time).sum::<f64>() / n.max(1) as f64;
        let fn_rate = wilson(fn_trials, n);
        let success_rate = wilson(success, n);
        println!(
            "| {name} | {paper} | {} | {:.2} | {:.2} | {} | {time:.1} s | {n} |",
            pct(fn_rate),
            replans as f64 / n.max(1) as f64,
            unpushed as f64 / n.max(1) as f64,
            pct(success_rate),
        );
        out_fn.push(fn_rate);
        rows.push((
            name.to_string(),
            format!("paper FN: {paper}"),
            vec![fn_rate, success_rate],
        ));
    }
    let svg = charts::bars(
        "Each condition driving the tree: false negatives per trial and success, 95 % Wilson intervals",
        made_by(),
        &["trials with an unnecessary replan", "object at target"],
        &rows,
    );
    std::fs::write(format!("{out}/table1_{tag}.svg"), svg)?;
    println!("wrote {out}/table1_{tag}.svg");
    Ok(out_fn)
}

/// The first line of a driving-mode CSV.
const DRIVEN_HEADER: &str =
    "trial,driver,success,time,replans,judged,unnecessary_at,unknown,unpushed";

fn driven_csv(runs: &[DrivenRun]) -> String {
    let mut out = format!("{DRIVEN_HEADER}\n");
    for r in runs {
        out += &format!(
            "{},{},{},{:.1},{},{},{},{},{}\n",
            r.trial,
            r.driver,
            u8::from(r.success),
            r.time,
            r.replans,
            r.judged,
            r.unnecessary_at
                .map_or("-".to_string(), |t| format!("{t:.1}")),
            r.unknown,
            r.unpushed
        );
    }
    out
}

fn read_driven(path: &str) -> Result<Vec<DrivenRun>, String> {
    let text = push_mechanics::read_user_text(path.as_ref(), push_mechanics::MAX_DATA_BYTES, None)
        .map_err(|e| e.to_string())?;
    if text.lines().next() != Some(DRIVEN_HEADER) {
        return Err(format!(
            "{path}: not a driving-mode CSV (its first line is not the header)"
        ));
    }
    let mut runs = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let bad = || format!("{path}:{}: expected {DRIVEN_HEADER}", i + 1);
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 9 {
            return Err(bad());
        }
        let int = |s: &str| s.parse::<usize>().map_err(|_| bad());
        let driver = int(f[1])?;
        if driver >= DRIVERS.len() || !matches!(f[2], "0" | "1") {
            return Err(bad());
        }
        runs.push(DrivenRun {
            trial: f[0].parse().map_err(|_| bad())?,
            driver,
            success: f[2] == "1",
            time: f[3].parse().map_err(|_| bad())?,
            replans: int(f[4])?,
            judged: int(f[5])?,
            unnecessary_at: match f[6] {
                "-" => None,
                t => Some(t.parse().map_err(|_| bad())?),
            },
            unknown: int(f[7])?,
            unpushed: int(f[8])?,
        });
    }
    Ok(runs)
}

/// Writes `text` to `path` whole: into a temporary file renamed over it, so a merge job
/// watching for the shards never reads one half-written.
fn write_whole(path: &str, text: &str) -> std::io::Result<()> {
    let tmp = format!("{path}.part");
    std::fs::write(&tmp, text)?;
    std::fs::rename(tmp, path)
}

/// Runs (or merges) one study at one mismatch level and reports it; FN per condition.
fn study(
    cli: &Table1Cli,
    settings: &Settings,
    out: &str,
    tag: &str,
) -> Result<Vec<Interval>, Box<dyn std::error::Error>> {
    let (shard, shards) = cli.shard;
    let mine: Vec<u64> = (0..cli.trials).filter(|t| t % shards == shard).collect();
    let threads = cli.threads as usize;
    let started = Instant::now();
    let timed = |what: &str| {
        let elapsed = started.elapsed().as_secs_f64();
        println!(
            "{} {what} on {threads} thread(s) in {elapsed:.1} s ({:?} mode)",
            mine.len(),
            cli.mode
        );
    };
    let csv_path = format!("{out}/{tag}_shard{shard}of{shards}.csv");
    if cli.mode == Table1Mode::Driving {
        let runs = if cli.merge.is_empty() {
            let runs = run_driven(&mine, threads, settings);
            timed(&format!("trials × {} conditions", DRIVERS.len()));
            write_whole(&csv_path, &driven_csv(&runs))?;
            println!("wrote {csv_path}");
            runs
        } else {
            let mut all = Vec::new();
            for p in &cli.merge {
                all.extend(read_driven(&p.display().to_string())?);
            }
            all.sort_by_key(|r| (r.trial, r.driver));
            all
        };
        return report_driven(&runs, out, tag);
    }
    let checks = if cli.merge.is_empty() {
        let checks = run_checks(cli.mode, &mine, threads, settings);
        timed(if cli.mode == Table1Mode::Designed {
            "episodes"
        } else {
            "trials"
        });
        write_whole(&csv_path, &study::csv(&checks))?;
        println!("wrote {csv_path}");
        checks
    } else {
        let mut all = Vec::new();
        for p in &cli.merge {
            all.extend(study::read_csv(&p.display().to_string())?);
        }
        // The shards' checks in the single run's order, whatever order the files came in.
        all.sort_by(|a, b| a.trial.cmp(&b.trial).then(a.t.total_cmp(&b.t)));
        all
    };
    report_checks(cli.mode, &checks, out, tag)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = Table1Cli::parse();
    // The source tree as the run starts, not as it may be by its end.
    made_by();
    if cli.mpc_rule == MpcRule::Authors && cli.mode != Table1Mode::Driving {
        // Designed and shadow modes judge both rules at every check, as named conditions.
        Table1Cli::command()
            .error(
                clap::error::ErrorKind::ArgumentConflict,
                "--mpc-rule authors is a driving-mode setting: designed and shadow modes \
                 judge the authors' rule at every check (the `authors' rule` conditions)",
            )
            .exit();
    }
    let out = cli.out.dir("table1");
    std::fs::create_dir_all(&out)?;
    let base = MismatchSpec::from_arg(&cli.mismatch).map_err(|e| e.to_string())?;
    let settings = |level: f64| -> Result<Settings, String> {
        Ok(Settings {
            seed: cli.seed,
            mismatch: base.scaled(level).map_err(|e| e.to_string())?,
            control_horizon: (cli.control_horizon > 0).then_some(cli.control_horizon as usize),
            convergence: match cli.mpc_rule {
                MpcRule::Ours => ConvergenceMetric {
                    tolerance: cli.mpc_tolerance,
                    ..ConvergenceMetric::default()
                },
                MpcRule::Authors => ConvergenceMetric::authors(),
            },
            cells_distance: cli.cells_distance,
            check_every: cli.check_every as usize,
            states: cli.states as usize,
        })
    };
    let mut mode = format!("{:?}", cli.mode).to_lowercase();
    if cli.mpc_rule == MpcRule::Authors {
        // Its own files and charts: `driving_authors-mpc_*`.
        mode += "_authors-mpc";
        println!("the MPC conditions use the authors' rule (ConvergenceMetric::authors)");
    }
    let main = study(&cli, &settings(cli.mismatch_level)?, &out, &mode)?;
    if cli.sensitivity {
        let mut lines: Vec<charts::Line> = Vec::new();
        let names: Vec<&str> = match cli.mode {
            Table1Mode::Driving => DRIVERS.iter().map(|d| d.1).collect(),
            _ => CONDITIONS.iter().map(|c| c.name).collect(),
        };
        for name in &names {
            lines.push((name.to_string(), Vec::new()));
        }
        for level in [0.0, 1.0, 2.0] {
            let fns = if level == cli.mismatch_level {
                main.clone()
            } else {
                println!("\nAt mismatch level {level}:");
                study(
                    &cli,
                    &settings(level)?,
                    &out,
                    &format!("{mode}_level{level}"),
                )?
            };
            for (line, f) in lines.iter_mut().zip(fns) {
                line.1.push((level, f.0, f.1, f.2));
            }
        }
        let unit = if cli.mode == Table1Mode::Driving {
            "trial"
        } else {
            "check"
        };
        let svg = charts::sensitivity(
            &format!(
                "False negatives per {unit} against the mismatch level ({mode} mode, profile {})",
                cli.mismatch
            ),
            made_by(),
            &lines,
        );
        std::fs::write(format!("{out}/sensitivity_{mode}.svg"), svg)?;
        println!("wrote {out}/sensitivity_{mode}.svg");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> Settings {
        Settings {
            seed: 5,
            mismatch: MismatchSpec::default(),
            control_horizon: Some(10),
            convergence: ConvergenceMetric::default(),
            cells_distance: 0.4,
            check_every: 10,
            states: 4,
        }
    }

    #[test]
    fn rates_count_false_negatives_and_positives_and_the_csv_round_trips() {
        let c = |trial, feasible: bool, truth| Check {
            trial,
            t: 1.0,
            alg1: [feasible; 5],
            cells: if feasible { 0.4 } else { 0.1 },
            tube: 0.5,
            mpc: [Some((0.01, if feasible { 0.0 } else { 0.1 })); 3],
            mpc_authors: [Some((0.01, if feasible { 0.0 } else { 0.1 })); 3],
            clearance: [Some(0.01); 3],
            truth,
            contact_lost: truth == Some(false) && trial == 1,
        };
        let (yes, no) = (Some(true), Some(false));
        // Trial 0: one unnecessary "infeasible"; trial 1: one dangerous "feasible"; trial 2:
        // no truth, which counts as neither.
        let mut checks = vec![
            c(0, false, yes),
            c(0, true, yes),
            c(1, true, no),
            c(1, true, yes),
            c(2, false, None),
        ];
        checks[4].mpc = [None; 3];
        checks[4].mpc_authors = [None; 3];
        // The paper's Alg. 1 and MPC 2.5 s, and the same two by the authors' rules.
        for condition in [0, 1, 4, 5] {
            let r = rates_at(&checks, condition, CONDITIONS[condition].operating);
            assert!((r.fn_trial.0 - 1.0 / 3.0).abs() < 1e-12);
            assert!((r.fn_check.wilson.0 - 1.0 / 3.0).abs() < 1e-12);
            assert!((r.fp_check.wilson.0 - 1.0).abs() < 1e-12);
            assert_eq!(r.no_verdict, 1);
        }
        // Values with no short decimal form, and equal start and end distances, survive the
        // CSV exactly (a rounded CSV flipped d1 < d0 verdicts in a merge).
        checks[1].mpc[0] = Some((0.1 + 0.2, 1.0 / 3.0));
        checks[1].mpc[1] = Some((1.0 / 3.0, 1.0 / 3.0 + 1e-12));
        checks[1].mpc_authors[2] = Some((0.7 / 3.0, 0.7 / 3.0));
        checks[1].cells = 0.1 + 0.2;
        checks[1].tube = f64::INFINITY;
        let path = std::env::temp_dir().join(format!("table1_roundtrip{}.csv", std::process::id()));
        let path = path.to_string_lossy().to_string();
        std::fs::write(&path, study::csv(&checks)).unwrap();
        let back = study::read_csv(&path).unwrap();
        assert_eq!(back, checks);
        let runs = vec![
            DrivenRun {
                driver: 3,
                trial: 9,
                success: true,
                time: 61.5,
                replans: 2,
                judged: 2,
                unnecessary_at: Some(30.2),
                unknown: 0,
                unpushed: 3,
            },
            DrivenRun {
                driver: 0,
                trial: 9,
                success: false,
                time: 200.1,
                replans: 1,
                judged: 1,
                unnecessary_at: None,
                unknown: 1,
                unpushed: 0,
            },
        ];
        std::fs::write(&path, driven_csv(&runs)).unwrap();
        assert_eq!(read_driven(&path).unwrap(), runs);
        let _ = std::fs::remove_file(path);
    }

    #[test]
    fn the_csv_is_the_same_bytes_for_any_thread_count() {
        let trials = [0, 1, 2, 3];
        for mode in [Table1Mode::Shadow, Table1Mode::Designed] {
            let one = study::csv(&run_checks(mode, &trials, 1, &settings()));
            assert!(one.lines().count() > 10, "{one}");
            assert_eq!(
                study::csv(&run_checks(mode, &trials, 3, &settings())),
                one,
                "{mode:?}"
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
            let checks = run_checks(Table1Mode::Designed, &mine, 1, &settings());
            std::fs::write(&out, study::csv(&checks)).unwrap();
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
            merged.extend(study::read_csv(&out.display().to_string()).unwrap());
        }
        merged.sort_by(|a, b| a.trial.cmp(&b.trial).then(a.t.total_cmp(&b.t)));
        let single = run_checks(Table1Mode::Designed, &[0, 1, 2], 1, &settings());
        assert!(!single.is_empty());
        assert_eq!(study::csv(&merged), study::csv(&single));
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_figure_names_the_command_less_the_options_that_change_no_result() {
        let args = "--mode driving --threads 2 --trials=10 --out=/tmp/x --out /tmp/y --seed 3";
        assert_eq!(
            results_command(args.split(' ').map(String::from)),
            "table1 --mode driving --trials=10 --seed 3"
        );
    }

    #[test]
    fn designed_states_are_judged_and_have_truths() {
        let checks = modes::designed_episode(0, &settings()).unwrap();
        assert_eq!(checks.len(), 4);
        assert!(
            checks.iter().all(|c| c.trial == 0 && c.truth.is_some()),
            "{checks:?}"
        );
    }

    /// The replans a condition starts are judged: MPC T = 5 s (driver 2) replans in every
    /// trial. (The paper's Alg. 1 rarely does since the last push to a position target goes
    /// straight in: in none of `table1 --mode driving --seed 5 --trials 40`.)
    #[test]
    fn a_driving_trial_judges_the_replans_its_condition_starts() {
        let s = settings();
        let run = modes::driving_trial(0, 2, &s).unwrap();
        assert!(run.replans > 0, "{run:?}");
        assert!(run.judged >= 1 && run.judged <= run.replans && run.unknown <= run.judged);
        assert_eq!(run, modes::driving_trial(0, 2, &s).unwrap(), "seeded");
    }
}
