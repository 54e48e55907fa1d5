//! Timed references: robot paths sampled at the pushing speed.

use super::Planner;
use crate::{DubinsPath, Error};
use push_mechanics::{ReferenceSample, ReferenceTrajectory, Unicycle};

/// Most samples one pushing reference may have (10⁶: a day of pushing at 10 Hz).
pub const MAX_REFERENCE_SAMPLES: usize = 1_000_000;

impl Planner {
    /// Samples robot paths, motions of mode `m`'s primitive `k`, at the pushing speed
    /// into a timed reference of pushing states.
    pub(super) fn timed(
        &self,
        paths: &[DubinsPath],
        m: usize,
        k: usize,
    ) -> Result<ReferenceTrajectory, Error> {
        let c = &self.config;
        let ds = c.push_speed * c.sample_time;
        let primitive = self.primitives[m][k].as_ref();
        let total: f64 = paths.iter().map(|p| p.length() / ds + 2.0).sum();
        if total.is_nan() || total > MAX_REFERENCE_SAMPLES as f64 {
            return Err(Error::TooLarge {
                what: "pushing reference (samples)",
                size: total,
                limit: MAX_REFERENCE_SAMPLES,
            });
        }
        let mut samples = Vec::with_capacity(total as usize);
        let mut t = 0.0;
        for (n, path) in paths.iter().enumerate() {
            let length = path.length();
            let steps = (length / ds).floor() as usize;
            let first = if n == 0 { 0 } else { 1 };
            for k in first..=steps {
                let s = k as f64 * ds;
                let kappa = path.curvature_at(s);
                samples.push(ReferenceSample {
                    t,
                    state: primitive.pushing_state(path, s),
                    u: Unicycle::new(c.push_speed, c.push_speed * kappa),
                });
                t += c.sample_time;
            }
            if length - steps as f64 * ds > 1e-9 {
                samples.push(ReferenceSample {
                    t: t - c.sample_time + (length - steps as f64 * ds) / c.push_speed,
                    state: primitive.pushing_state(path, length),
                    u: Unicycle::new(c.push_speed, 0.0),
                });
                t = samples.last().map_or(t, |s| s.t) + c.sample_time;
            }
        }
        if let Some(last) = samples.last_mut() {
            last.u = Unicycle::STOP;
        }
        Ok(ReferenceTrajectory::new(samples, self.contact(m).side())?)
    }
}
