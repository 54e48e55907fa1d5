//! Simulated motion capture: noisy poses of the plant, stamped with its time, with
//! scheduled dropouts.

use super::{lock, Inner};
use crate::{HardwareError, Localization, Stamped};
use push_mechanics::Pose2;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// The plant's poses behind the [`Localization`] trait.
pub(crate) struct SimLocalization {
    pub(crate) inner: Arc<Mutex<Inner>>,
}

impl SimLocalization {
    fn measure(&mut self) -> Result<(Pose2, Pose2, f64), HardwareError> {
        let mut inner = lock(&self.inner);
        let t = inner.plant.time();
        if inner.dropouts.iter().any(|&(a, b)| t >= a && t < b) {
            return Err(HardwareError::NoData("motion capture dropout".into()));
        }
        // One noisy measurement per plant state, shared by both calls.
        if inner.measured.is_none() {
            let (r, o) = inner.plant.measure();
            inner.measured = Some((r, o, t));
        }
        inner
            .measured
            .ok_or_else(|| HardwareError::NoData("no measurement".into()))
    }
}

impl Localization for SimLocalization {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        let (r, _, t) = self.measure()?;
        Ok(Stamped {
            stamp: Duration::from_secs_f64(t),
            value: r,
        })
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        let (_, o, t) = self.measure()?;
        Ok(Stamped {
            stamp: Duration::from_secs_f64(t),
            value: o,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::sim::tests::world_with_dropout;
    use crate::Localization;
    use std::time::Duration;

    #[test]
    fn one_noisy_measurement_per_plant_state_stamped_with_its_time_and_dropouts() {
        let mut w = world_with_dropout(0.2, 0.3);
        let mut mocap = w.handles().localization;
        let (a, b) = (mocap.robot_pose().unwrap(), mocap.robot_pose().unwrap());
        assert_eq!(a, b, "both calls see the same measurement");
        assert_eq!(a.stamp, Duration::ZERO);
        w.advance(0.1).unwrap();
        let c = mocap.robot_pose().unwrap();
        assert!((c.stamp.as_secs_f64() - 0.1).abs() < 1e-9);
        assert_ne!(c.value, a.value, "noise (and time) change the measurement");
        w.advance(0.15).unwrap();
        assert!(mocap.object_pose().is_err(), "inside the dropout");
        w.advance(0.1).unwrap();
        assert!(mocap.object_pose().is_ok());
    }
}
