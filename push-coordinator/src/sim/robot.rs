//! The simulated robot: commands go to the plant, held until the next one.

use super::{lock, Inner};
use crate::{HardwareError, Robot};
use push_mechanics::{PusherGeometry, Unicycle};
use std::sync::{Arc, Mutex};

/// The plant's robot behind the [`Robot`] trait.
pub(crate) struct SimRobot {
    pub(crate) inner: Arc<Mutex<Inner>>,
    pub(crate) pusher: PusherGeometry,
}

impl Robot for SimRobot {
    fn send_velocity(&mut self, command: Unicycle) -> Result<(), HardwareError> {
        let command = command
            .validated()
            .map_err(|e| HardwareError::Other(e.to_string()))?;
        let mut i = lock(&self.inner);
        let now = i.plant.time();
        i.actuator.command(now, command);
        Ok(())
    }
    fn stop(&mut self) -> Result<(), HardwareError> {
        let mut i = lock(&self.inner);
        let now = i.plant.time();
        i.actuator.command(now, Unicycle::STOP);
        Ok(())
    }
    fn geometry(&self) -> PusherGeometry {
        self.pusher.clone()
    }
}

#[cfg(test)]
mod tests {
    use crate::sim::tests::world;
    use crate::Robot;
    use push_mechanics::Unicycle;

    #[test]
    fn commands_reach_the_plant_and_bad_ones_are_refused() {
        let w = world();
        let mut robot = w.handles().robot;
        robot.send_velocity(Unicycle::new(0.1, 0.2)).unwrap();
        assert_eq!(w.command(), Unicycle::new(0.1, 0.2));
        assert!(robot.send_velocity(Unicycle::new(f64::NAN, 0.0)).is_err());
        assert_eq!(w.command(), Unicycle::new(0.1, 0.2));
        robot.stop().unwrap();
        assert_eq!(w.command(), Unicycle::STOP);
        assert_eq!(robot.geometry().bumper_x(), 0.035);
    }
}
