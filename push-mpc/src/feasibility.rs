//! The paper's second feasibility condition: does the MPC's prediction converge to the reference?

use push_mechanics::{normalize_angle, Pose2};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use smart_default::SmartDefault;

/// How far a pose is from a reference: `min over samples of ‖Δp‖ + heading_weight·|Δθ|`.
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
    let (Some(first), Some(last)) = (prediction.first(), prediction.last()) else {
        return false;
    };
    if reference.is_empty() || !first.is_finite() || !last.is_finite() {
        return false;
    }
    let d0 = metric.distance(*first, reference);
    let d1 = metric.distance(*last, reference);
    d1.is_finite() && (d1 < d0 || d1 <= metric.tolerance)
}
