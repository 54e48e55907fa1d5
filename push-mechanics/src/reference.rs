//! Timed reference trajectories: what the planner produces and the MPC tracks.

use crate::error::{finite, Error};
use crate::{normalize_angle, Pose2, Unicycle};
use serde::{Deserialize, Serialize};

/// One sample of a reference: at time `t` (s), the pushing state `state` (object centre in
/// the world frame, robot heading; see [`StickingModel`](crate::StickingModel)) and the
/// nominal robot command `u` that continues from it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReferenceSample {
    /// Time from the start of the reference (s).
    pub t: f64,
    /// Pushing state (world frame).
    pub state: Pose2,
    /// Nominal command.
    pub u: Unicycle,
}

/// A validated reference for pushing one side: samples with finite values and strictly
/// increasing time (default spacing T = 0.1 s).
///
/// ```
/// use push_mechanics::{Pose2, ReferenceTrajectory, StickingModel, Unicycle};
/// let model = StickingModel::centred(0.08).unwrap();
/// let r = ReferenceTrajectory::from_commands(
///     Pose2::default(), &[Unicycle::new(0.05, 0.0); 10], 0.1, &model, 2).unwrap();
/// assert_eq!(r.len(), 11);
/// assert!((r.last().state.x - 0.05).abs() < 1e-12);
/// assert!(ReferenceTrajectory::new(vec![], 2).is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceTrajectory {
    samples: Vec<ReferenceSample>,
    side: usize,
}

impl ReferenceTrajectory {
    /// Default sample time T (s).
    pub const DEFAULT_SAMPLE_TIME: f64 = 0.1;

    /// A reference for `side` from samples; fails on none, non-finite values, or time that
    /// does not strictly increase. Headings are normalised.
    pub fn new(mut samples: Vec<ReferenceSample>, side: usize) -> Result<Self, Error> {
        if samples.is_empty() {
            return Err(Error::EmptyReference);
        }
        for s in samples.iter_mut() {
            finite("reference time", s.t)?;
            s.state = s.state.validated()?;
            s.u = s.u.validated()?;
            s.state.theta = normalize_angle(s.state.theta);
        }
        for i in 1..samples.len() {
            if samples[i].t <= samples[i - 1].t {
                return Err(Error::TimeNotIncreasing { index: i });
            }
        }
        Ok(ReferenceTrajectory { samples, side })
    }

    /// Integrates `commands` (each held `dt` seconds) from `start` with `model`: the
    /// reference of an open-loop push. The last sample's command is zero (stop).
    pub fn from_commands(
        start: Pose2,
        commands: &[Unicycle],
        dt: f64,
        model: &crate::StickingModel,
        side: usize,
    ) -> Result<Self, Error> {
        crate::error::positive("reference sample time", dt)?;
        let mut state = start.validated()?;
        let mut samples = Vec::with_capacity(commands.len() + 1);
        for (k, &u) in commands.iter().enumerate() {
            let u = u.validated()?;
            samples.push(ReferenceSample {
                t: k as f64 * dt,
                state,
                u,
            });
            state = model.step(state, u, dt);
        }
        samples.push(ReferenceSample {
            t: commands.len() as f64 * dt,
            state,
            u: Unicycle::STOP,
        });
        Self::new(samples, side)
    }

    /// The samples.
    pub fn samples(&self) -> &[ReferenceSample] {
        &self.samples
    }
    /// Number of samples (at least 1).
    pub fn len(&self) -> usize {
        self.samples.len()
    }
    /// Never true.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }
    /// The side of the object this reference pushes.
    pub fn side(&self) -> usize {
        self.side
    }
    /// First sample.
    pub fn first(&self) -> &ReferenceSample {
        &self.samples[0]
    }
    /// Last sample.
    pub fn last(&self) -> &ReferenceSample {
        &self.samples[self.samples.len() - 1]
    }
    /// Time span from first to last sample (s).
    pub fn duration(&self) -> f64 {
        self.last().t - self.first().t
    }
    /// Index of the sample whose position is nearest to `state`'s (ties: the earliest).
    pub fn nearest_index(&self, state: Pose2) -> usize {
        let mut best = (0, f64::INFINITY);
        for (i, s) in self.samples.iter().enumerate() {
            let d = s.state.distance(state);
            if d < best.1 {
                best = (i, d);
            }
        }
        best.0
    }
    /// Index of the last sample at or before time `t` (0 before the start). A sample
    /// within 1 ns after `t` counts as at it: times summed in steps of the sample time
    /// and times computed from a clock differ by rounding.
    pub fn index_at(&self, t: f64) -> usize {
        self.samples
            .partition_point(|s| s.t <= t + 1e-9)
            .saturating_sub(1)
    }
}
