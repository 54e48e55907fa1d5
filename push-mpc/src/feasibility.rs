//! The paper's second feasibility condition: does the MPC's prediction converge to the reference?

use push_mechanics::{normalize_angle, Pose2};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;

/// How far a pose is from a reference: `min over samples of ‖Δp‖ + heading_weight·|Δθ|`
/// (or, `time_aligned`, from the reference pose of the same time).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema, SmartDefault)]
pub struct ConvergenceMetric {
    /// Metres counted per radian of heading error.
    #[default(0.05)]
    #[schemars(range(min = 0.0), extend("unit" = "m/rad"))]
    pub heading_weight: f64,
    /// Distances at or below this count as "on the reference": a prediction that starts
    /// and ends on it converges, though its final distance need not be smaller than noise.
    #[default(0.01)]
    #[schemars(range(min = 0.0), extend("unit" = "m"))]
    pub tolerance: f64,
    /// Compare the prediction's first and last poses with the reference window's first and
    /// last (the poses of the same time), not with the nearest reference pose: the authors'
    /// code (`CheckPushingPaths` in ARSControl/pushing_behaviour_tree compares
    /// `mpc_path[0]` with `mpc_ref[0]` and `mpc_path[-1]` with `mpc_ref[-1]`). A prediction
    /// that lags the reference in time is then judged as not converging.
    #[serde(default)]
    pub time_aligned: bool,
}

impl push_mechanics::Validate for ConvergenceMetric {
    type Error = crate::Error;
    /// Both finite and not negative.
    fn validate(&self) -> Result<(), crate::Error> {
        let usable = |v: f64| v.is_finite() && v >= 0.0;
        if usable(self.tolerance) && usable(self.heading_weight) {
            Ok(())
        } else {
            Err(crate::Error::Config {
                field: "convergence",
                problem: "tolerance and heading weight must be ≥ 0 and finite".into(),
            })
        }
    }
}

impl ConvergenceMetric {
    /// The authors' rule: positions only, the poses of the same time, no tolerance
    /// ("the final position not closer to the reference than the initial one" is
    /// infeasible).
    ///
    /// ```
    /// use push_mechanics::Pose2;
    /// use push_mpc::{prediction_converges, ConvergenceMetric};
    /// let at = |x: f64, y: f64| Pose2 { x, y, theta: 0.0 };
    /// let reference: Vec<Pose2> = (0..10).map(|i| at(0.05 * i as f64, 0.0)).collect();
    /// // On the reference's path but a step behind it in time: ours converges (nearest
    /// // pose), the authors' does not (the pose of the same time is 5 cm ahead).
    /// let lagging: Vec<Pose2> = (0..10).map(|i| at(0.05 * (i as f64 - 1.0).max(0.0), 0.0)).collect();
    /// assert!(prediction_converges(&lagging, &reference, ConvergenceMetric::default()));
    /// assert!(!prediction_converges(&lagging, &reference, ConvergenceMetric::authors()));
    /// ```
    pub fn authors() -> Self {
        ConvergenceMetric {
            heading_weight: 0.0,
            tolerance: 0.0,
            time_aligned: true,
        }
    }

    /// The prediction's first and last distances from `reference` (pushing states, world
    /// frame; time-aligned: the reference window of the prediction's times), or `None` for
    /// an empty or non-finite input.
    pub fn endpoint_distances(
        &self,
        prediction: &[Pose2],
        reference: &[Pose2],
    ) -> Option<(f64, f64)> {
        let (first, last) = (prediction.first()?, prediction.last()?);
        if reference.is_empty() || !first.is_finite() || !last.is_finite() {
            return None;
        }
        let (d0, d1) = if self.time_aligned {
            // A window shorter than the prediction is padded with its last pose.
            let at = |k: usize| reference[k.min(reference.len() - 1)];
            let gap = |p: Pose2, r: Pose2| {
                p.distance(r) + self.heading_weight * normalize_angle(p.theta - r.theta).abs()
            };
            (gap(*first, at(0)), gap(*last, at(prediction.len() - 1)))
        } else {
            (
                self.distance(*first, reference),
                self.distance(*last, reference),
            )
        };
        (d0.is_finite() && d1.is_finite()).then_some((d0, d1))
    }

    /// The distance of `pose` from the nearest of `reference`'s poses.
    pub fn distance(&self, pose: Pose2, reference: &[Pose2]) -> f64 {
        reference
            .iter()
            .map(|r| {
                pose.distance(*r)
                    + self.heading_weight * normalize_angle(pose.theta - r.theta).abs()
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// The paper's condition (Sec. IV-A): the reference is feasible for the controller if the
/// final pose of its prediction is closer to the reference than the initial one — here, or
/// if the final pose is within `metric.tolerance` of it. Poses are pushing states in the
/// world frame; `reference` is the part of the reference the prediction should rejoin (e.g.
/// [`MpcSolution::reference`](crate::MpcSolution::reference)). An empty prediction or
/// reference, or non-finite values, do not converge.
///
/// ```
/// use push_mechanics::Pose2;
/// use push_mpc::{prediction_converges, ConvergenceMetric};
/// let reference: Vec<Pose2> = (0..10).map(|i| Pose2 { x: 0.05 * i as f64, y: 0.0, theta: 0.0 }).collect();
/// let closing: Vec<Pose2> = (0..10).map(|i| Pose2 { x: 0.05 * i as f64, y: 0.05 - 0.005 * i as f64, theta: 0.0 }).collect();
/// let drifting: Vec<Pose2> = (0..10).map(|i| Pose2 { x: 0.05 * i as f64, y: 0.05 + 0.005 * i as f64, theta: 0.0 }).collect();
/// let m = ConvergenceMetric::default();
/// assert!(prediction_converges(&closing, &reference, m));
/// assert!(!prediction_converges(&drifting, &reference, m));
/// ```
pub fn prediction_converges(
    prediction: &[Pose2],
    reference: &[Pose2],
    metric: ConvergenceMetric,
) -> bool {
    metric
        .endpoint_distances(prediction, reference)
        .is_some_and(|(d0, d1)| d1 < d0 || d1 <= metric.tolerance)
}
