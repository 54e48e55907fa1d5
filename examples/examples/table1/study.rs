//! The feasibility conditions under study, judged on one state, and the checks' CSV.
//!
//! A check stores what each condition's verdict depends on, not the verdict: Alg. 1 at
//! several clearances, the distance to the on-reference tube, each MPC prediction's start
//! and end distances, and the clearance along each prediction. Every condition at
//! every threshold follows from it ([`Condition::verdict`]), which is how the FN–FP curves
//! come from one run.

use push_mechanics::{normalize_angle, Pose2, ReferenceTrajectory, SideContact};
use push_mpc::{ConvergenceMetric, LtvMpc, MpcConfig};
use push_planner::{CollisionWorld, FeasibilityChecker, FeasibilityConfig, OccupiedCellRule};

/// Alg. 1's clearances (m) judged at each check: the paper's 0 first.
pub const CLEARANCES: [f64; 5] = [0.0, 0.005, 0.01, 0.02, 0.03];
/// The largest distance the authors' collision rule is judged at (m): theirs, 0.4.
pub const CELLS_CAP: f64 = 0.4;
/// The authors' collision rule's distances along its curve (m).
const CELL_DISTANCES: &[f64] = &[0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4];
/// The MPC conditions' horizons (samples of 0.1 s): T = 2.5, 5.0 and 7.5 s.
pub const HORIZONS: [usize; 3] = [25, 50, 75];

/// What the conditions said about one state, and the truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Check {
    /// Trial (or designed episode).
    pub trial: u64,
    /// Time in the trial (s), or the state's number in a designed episode.
    pub t: f64,
    /// Alg. 1 feasible at each of [`CLEARANCES`].
    pub alg1: [bool; 5],
    /// The authors' collision rule (`CollisionRule::OccupiedCells`, 5 cm cells): the largest
    /// distance (m, up to [`CELLS_CAP`]) from occupied cell centres at which Alg. 1 still
    /// finds the reference feasible; feasible at distance d ⇔ `cells ≥ d`.
    pub cells: f64,
    /// Distance (m) of the object to the on-reference tube's nearest sample:
    /// `max(‖Δp‖, |Δθ| / 5)` (a 2 cm tube is 2 cm and 0.1 rad).
    pub tube: f64,
    /// Per horizon: the prediction's start and end distances from the reference (the
    /// paper's metric), `None` when the solve gave no fresh prediction.
    pub mpc: [Option<(f64, f64)>; 3],
    /// Per horizon: the same prediction's start and end distances by the authors' rule
    /// (`ConvergenceMetric::authors`: the reference poses of the same time, positions only).
    pub mpc_authors: [Option<(f64, f64)>; 3],
    /// Per horizon: the least clearance (m) of robot and object in contact along the
    /// prediction (exact below 5 cm, capped there), `None` with no fresh prediction.
    pub clearance: [Option<f64>; 3],
    /// Ground truth (`None`: every rollout's MPC failed).
    pub truth: Option<bool>,
    /// Infeasible only by contact loss.
    pub contact_lost: bool,
}

/// One condition with its knob: the verdict at any threshold, the paper's (or our) operating
/// point, and the thresholds its curve sweeps.
pub struct Condition {
    /// Its name in the tables.
    pub name: &'static str,
    /// The paper's FN rate (Table I), if it has one.
    pub paper_fn: &'static str,
    /// What the knob is.
    pub knob: &'static str,
    /// The knob's values along the curve.
    pub sweep: &'static [f64],
    /// The operating point's knob.
    pub operating: f64,
    /// The verdict at a knob value (`None`: no verdict, the solver failed).
    pub verdict: fn(&Check, f64) -> Option<bool>,
}

fn alg1(c: &Check, clearance: f64) -> Option<bool> {
    let i = CLEARANCES.iter().position(|&x| x == clearance)?;
    Some(c.alg1[i])
}

/// The paper's MPC test (`prediction_converges`, 1 cm tolerance) with the end distance
/// required below `ratio` times the start's: 1 is the paper's "closer at the end".
fn converges(d: Option<(f64, f64)>, ratio: f64, tolerance: f64) -> Option<bool> {
    let (d0, d1) = d?;
    Some(d1.is_finite() && (d1 < ratio * d0 || d1 <= tolerance))
}

/// The authors' MPC test: the end distance below `ratio` times the start's, no tolerance.
fn converges_authors(d: Option<(f64, f64)>, ratio: f64) -> Option<bool> {
    let (d0, d1) = d?;
    Some(d1.is_finite() && d1 < ratio * d0)
}

const RATIOS: &[f64] = &[0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 4.0];
const TUBES: &[f64] = &[0.0, 0.005, 0.01, 0.02, 0.03, 0.05];

/// The conditions, in the tables' order: the paper's four as we build them, the same four
/// by the authors' rules, then ours.
pub const CONDITIONS: [Condition; 11] = [
    Condition {
        name: "Dubins (Alg. 1)",
        paper_fn: "40 %",
        knob: "clearance (m)",
        sweep: &CLEARANCES,
        operating: 0.0,
        verdict: alg1,
    },
    Condition {
        name: "MPC T=2.5 s",
        paper_fn: "5 %",
        knob: "end / start distance",
        sweep: RATIOS,
        operating: 1.0,
        verdict: |c, x| converges(c.mpc[0], x, 0.01),
    },
    Condition {
        name: "MPC T=5.0 s",
        paper_fn: "20 %",
        knob: "end / start distance",
        sweep: RATIOS,
        operating: 1.0,
        verdict: |c, x| converges(c.mpc[1], x, 0.01),
    },
    Condition {
        name: "MPC T=7.5 s",
        paper_fn: "35 %",
        knob: "end / start distance",
        sweep: RATIOS,
        operating: 1.0,
        verdict: |c, x| converges(c.mpc[2], x, 0.01),
    },
    Condition {
        name: "Dubins, authors' cells (0.4 m)",
        paper_fn: "40 %",
        knob: "distance from occupied cells (m)",
        sweep: CELL_DISTANCES,
        operating: CELLS_CAP,
        verdict: |c, x| Some(c.cells >= x),
    },
    Condition {
        name: "MPC T=2.5 s, authors' rule",
        paper_fn: "5 %",
        knob: "end / start distance",
        sweep: RATIOS,
        operating: 1.0,
        verdict: |c, x| converges_authors(c.mpc_authors[0], x),
    },
    Condition {
        name: "MPC T=5.0 s, authors' rule",
        paper_fn: "20 %",
        knob: "end / start distance",
        sweep: RATIOS,
        operating: 1.0,
        verdict: |c, x| converges_authors(c.mpc_authors[1], x),
    },
    Condition {
        name: "MPC T=7.5 s, authors' rule",
        paper_fn: "35 %",
        knob: "end / start distance",
        sweep: RATIOS,
        operating: 1.0,
        verdict: |c, x| converges_authors(c.mpc_authors[2], x),
    },
    Condition {
        name: "tube + Alg. 1 (ours, the tree's)",
        paper_fn: "—",
        knob: "tube (m)",
        sweep: TUBES,
        operating: 0.02,
        verdict: |c, x| Some(c.tube <= x || c.alg1[0]),
    },
    Condition {
        name: "Alg. 1 and MPC 2.5 s (both)",
        paper_fn: "—",
        knob: "clearance (m)",
        sweep: &CLEARANCES,
        operating: 0.0,
        verdict: |c, x| Some(alg1(c, x)? && converges(c.mpc[0], 1.0, 0.01)?),
    },
    Condition {
        name: "MPC 5.0 s, collision-checked (ours)",
        paper_fn: "—",
        knob: "end / start distance",
        sweep: RATIOS,
        operating: 0.75,
        verdict: |c, x| Some(converges(c.mpc[1], x, 0.01)? && c.clearance[1]? > 0.0),
    },
];

/// `f` for each side that can be pushed (`None` for the others), or the first error.
pub fn per_side<T, E>(
    contacts: &[Option<SideContact>],
    f: impl Fn(&SideContact) -> Result<T, E>,
) -> Result<Vec<Option<T>>, E> {
    contacts
        .iter()
        .map(|c| c.as_ref().map(&f).transpose())
        .collect()
}

/// The conditions' machinery for one task, prepared once per trial.
pub struct Judges {
    contacts: Vec<Option<SideContact>>,
    /// Alg. 1 per side at each clearance.
    alg1: Vec<Option<Vec<FeasibilityChecker>>>,
    /// The MPC conditions per side, one per horizon.
    mpc: Vec<Option<Vec<LtvMpc>>>,
    obstacles: Vec<push_mechanics::ConvexPolygon>,
}

impl Judges {
    /// For `contacts` (per side), pushing radius `radius`, the MPC's control horizon
    /// (`None`: inputs free over the horizon) and the obstacles.
    pub fn new(
        contacts: &[Option<SideContact>],
        radius: f64,
        control_horizon: Option<usize>,
        obstacles: Vec<push_mechanics::ConvexPolygon>,
    ) -> Result<Self, Box<dyn std::error::Error>> {
        let alg1 = per_side(contacts, |c| {
            CLEARANCES
                .iter()
                .map(|&clearance| {
                    let config = FeasibilityConfig {
                        clearance,
                        ..FeasibilityConfig::default()
                    };
                    FeasibilityChecker::new(c, radius, config)
                })
                .collect::<Result<Vec<_>, _>>()
        })?;
        let mpc = per_side(contacts, |c| {
            HORIZONS
                .iter()
                .map(|&n| {
                    let b = MpcConfig::builder().pushing(c).horizon(n);
                    match control_horizon {
                        Some(nc) => b.control_horizon(nc.min(n)),
                        None => b,
                    }
                    .build()
                    .and_then(LtvMpc::new)
                })
                .collect::<Result<Vec<_>, _>>()
        })?;
        Ok(Judges {
            contacts: contacts.to_vec(),
            alg1,
            mpc,
            obstacles,
        })
    }

    /// Every condition's inputs for the measured (noisy) `robot` and `object` (world
    /// frame) on `reference` at tracked sample `k`, for the check `(trial, t)`; the truth
    /// is left unknown.
    pub fn judge(
        &mut self,
        (trial, t): (u64, f64),
        reference: &ReferenceTrajectory,
        k: usize,
        robot: Pose2,
        object: Pose2,
        world: &CollisionWorld,
    ) -> Check {
        let side = reference.side();
        let mut check = Check {
            trial,
            t,
            alg1: [false; 5],
            cells: 0.0,
            tube: f64::INFINITY,
            mpc: [None; 3],
            mpc_authors: [None; 3],
            clearance: [None; 3],
            truth: None,
            contact_lost: false,
        };
        let Some(contact) = self.contacts.get(side).and_then(Option::as_ref) else {
            return check;
        };
        if let Some(checkers) = self.alg1.get(side).and_then(Option::as_ref) {
            // Feasible at a clearance means feasible at every smaller one: stop at the first
            // clearance that fails.
            for (slot, checker) in check.alg1.iter_mut().zip(checkers) {
                *slot = checker
                    .check(reference, object, world)
                    .is_ok_and(|f| f.is_feasible());
                if !*slot {
                    break;
                }
            }
            let rule = OccupiedCellRule {
                distance: CELLS_CAP,
                ..OccupiedCellRule::default()
            };
            check.cells = checkers[0]
                .occupied_cell_margin(reference, object, world, rule)
                .unwrap_or(0.0);
        }
        let ideal = contact.ideal_pushing_state(object);
        check.tube = reference
            .samples()
            .iter()
            .map(|s| {
                s.state
                    .distance(ideal)
                    .max(normalize_angle(s.state.theta - ideal.theta).abs() / 5.0)
            })
            .fold(f64::INFINITY, f64::min);
        let state = Pose2 {
            x: object.x,
            y: object.y,
            theta: robot.theta,
        };
        let metric = ConvergenceMetric::default();
        let footprint = self
            .alg1
            .get(side)
            .and_then(Option::as_ref)
            .map(|c| c[0].footprint().clone());
        if let Some(mpcs) = self.mpc.get_mut(side).and_then(Option::as_mut) {
            for (i, m) in mpcs.iter_mut().enumerate() {
                // Each check is judged on its own: no kept solution from an earlier check.
                m.reset();
                let Some(sol) = m
                    .solve(state, reference, k, &self.obstacles)
                    .ok()
                    .filter(|s| s.status.is_fresh())
                else {
                    continue;
                };
                let (Some(first), Some(last)) = (sol.prediction.first(), sol.prediction.last())
                else {
                    continue;
                };
                check.mpc[i] = Some((
                    metric.distance(*first, &sol.reference),
                    metric.distance(*last, &sol.reference),
                ));
                check.mpc_authors[i] = ConvergenceMetric::authors()
                    .endpoint_distances(&sol.prediction, &sol.reference);
                if let Some(f) = &footprint {
                    // Robot and object in contact at each predicted robot pose: what Alg. 1
                    // checks along its paths, here along the controller's own prediction.
                    check.clearance[i] = Some(
                        sol.robot_prediction
                            .iter()
                            .map(|&q| world.separation(f, q, 0.05).min(0.05))
                            .fold(0.05, f64::min),
                    );
                }
            }
        }
        check
    }
}

/// The first line of [`csv`]'s output.
pub const CSV_HEADER: &str = "trial,t,alg1_0mm,alg1_5mm,alg1_10mm,alg1_20mm,alg1_30mm,tube,mpc25_d0,mpc25_d1,mpc50_d0,mpc50_d1,mpc75_d0,mpc75_d1,mpc25_clearance,mpc50_clearance,mpc75_clearance,truth,contact_lost,alg1_cells_margin,mpc25_authors_d0,mpc25_authors_d1,mpc50_authors_d0,mpc50_authors_d1,mpc75_authors_d0,mpc75_authors_d1";

/// The checks as CSV: one line each, verdict inputs and truth (`S`: none).
pub fn csv(checks: &[Check]) -> String {
    let b = |v: bool| if v { "1" } else { "0" };
    // Shortest round-trip form: a merge must give the verdicts of the run (d1 < d0 at
    // equality to six decimals flipped 2.7 % of the FP verdicts when rounded).
    let opt = |v: Option<f64>| v.map_or("S".to_string(), |x| format!("{x}"));
    let mut out = format!("{CSV_HEADER}\n");
    for c in checks {
        let alg1: Vec<&str> = c.alg1.iter().map(|&v| b(v)).collect();
        let pairs = |m: &[Option<(f64, f64)>; 3]| -> Vec<String> {
            m.iter()
                .flat_map(|d| [opt(d.map(|d| d.0)), opt(d.map(|d| d.1))])
                .collect()
        };
        let (mpc, authors) = (pairs(&c.mpc), pairs(&c.mpc_authors));
        let clearance: Vec<String> = c.clearance.iter().map(|&x| opt(x)).collect();
        out += &format!(
            "{},{:.1},{},{},{},{},{},{},{},{}\n",
            c.trial,
            c.t,
            alg1.join(","),
            c.tube,
            mpc.join(","),
            clearance.join(","),
            c.truth.map_or("S", b),
            b(c.contact_lost),
            c.cells,
            authors.join(",")
        );
    }
    out
}

/// Reads [`csv`]'s output back.
pub fn read_csv(path: &str) -> Result<Vec<Check>, String> {
    let text = push_mechanics::read_user_text(path.as_ref(), push_mechanics::MAX_DATA_BYTES, None)
        .map_err(|e| e.to_string())?;
    // A shard is recognised by its header: anything else is not one, even if it has no rows.
    if text.lines().next() != Some(CSV_HEADER) {
        return Err(format!(
            "{path}: not a table1 checks CSV (its first line is not the header)"
        ));
    }
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let at = |what: &str| format!("{path}:{}: {what}", i + 1);
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 26 {
            return Err(at("expected 26 fields"));
        }
        let flag = |s: &str| match s {
            "1" => Ok(true),
            "0" => Ok(false),
            other => Err(at(&format!("{other} is not 0 or 1"))),
        };
        let num = |s: &str| s.parse::<f64>().map_err(|_| at(&format!("bad number {s}")));
        let opt = |s: &str| if s == "S" { Ok(None) } else { num(s).map(Some) };
        let mut alg1 = [false; 5];
        for (k, slot) in alg1.iter_mut().enumerate() {
            *slot = flag(f[2 + k])?;
        }
        let pairs = |from: usize| -> Result<[Option<(f64, f64)>; 3], String> {
            let mut m = [None; 3];
            for (k, slot) in m.iter_mut().enumerate() {
                *slot = match (opt(f[from + 2 * k])?, opt(f[from + 1 + 2 * k])?) {
                    (Some(a), Some(b)) => Some((a, b)),
                    _ => None,
                };
            }
            Ok(m)
        };
        out.push(Check {
            trial: f[0].parse().map_err(|_| at("bad trial"))?,
            t: num(f[1])?,
            alg1,
            cells: num(f[19])?,
            tube: num(f[7])?,
            mpc: pairs(8)?,
            mpc_authors: pairs(20)?,
            clearance: [opt(f[14])?, opt(f[15])?, opt(f[16])?],
            truth: if f[17] == "S" {
                None
            } else {
                Some(flag(f[17])?)
            },
            contact_lost: flag(f[18])?,
        });
    }
    Ok(out)
}
