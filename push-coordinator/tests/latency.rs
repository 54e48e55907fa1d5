//! Latency compensation: with poses delivered 200 ms late (correctly stamped), the
//! coordinator acts on poses predicted to the control instant, near the true ones.

mod common;

use push_coordinator::*;
use std::collections::VecDeque;
use std::time::Duration;

/// A localization that hands out each measurement `delay` after it was taken, with its
/// own stamp (motion capture behind a slow network).
struct Delayed {
    inner: Box<dyn Localization>,
    delay: Duration,
    queue: VecDeque<(Stamped<Pose2>, Stamped<Pose2>)>,
}

impl Delayed {
    fn poll(&mut self) -> Result<(Stamped<Pose2>, Stamped<Pose2>), HardwareError> {
        let fresh = (self.inner.robot_pose()?, self.inner.object_pose()?);
        if self.queue.back().is_none_or(|b| b.0.stamp < fresh.0.stamp) {
            self.queue.push_back(fresh);
        }
        let newest = fresh.0.stamp;
        while self.queue.len() > 1 && self.queue[1].0.stamp + self.delay <= newest {
            self.queue.pop_front();
        }
        Ok(self.queue[0])
    }
}

impl Localization for Delayed {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        Ok(self.poll()?.0)
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        Ok(self.poll()?.1)
    }
}

/// Mean distances between the poses the coordinator acts on and the true ones while it
/// pushes (robot, object), over 40 s of the corridor task with 200 ms of latency; and the
/// contact losses.
fn run(compensate: bool) -> (f64, f64, usize) {
    let mut world = SimWorld::new(common::arena()).unwrap();
    let h = world.handles();
    let localization = Delayed {
        inner: h.localization,
        delay: Duration::from_millis(200),
        queue: VecDeque::new(),
    };
    let config = CoordinatorConfig {
        planning: PlanningMode::Deterministic,
        latency_compensation: compensate,
        ..CoordinatorConfig::default()
    };
    let task = PushingTask {
        shape: ObjectShape::square(0.09).unwrap(),
        target: Target::Position(Vector2::new(1.9, 1.0)),
    };
    let mut c =
        Coordinator::new(task, config, h.robot, Box::new(localization), h.obstacles).unwrap();
    let (mut robot_error, mut object_error, mut n, mut losses) = (0.0, 0.0, 0, 0);
    for k in 0..400 {
        let report = c.step(Duration::from_millis(100 * k)).unwrap();
        losses += report
            .events
            .iter()
            .filter(|e| matches!(e, CoordinatorEvent::ContactLost))
            .count();
        if c.active() == leaf_names::PUSH {
            let ((r, o), (tr, to)) = (c.poses(), world.true_poses());
            robot_error += r.distance(tr);
            object_error += o.distance(to);
            n += 1;
        }
        world.advance(0.1).unwrap();
    }
    assert!(n > 100, "pushed for {n} steps only");
    (robot_error / n as f64, object_error / n as f64, losses)
}

#[test]
fn late_poses_are_predicted_to_the_control_instant() {
    let (robot, object, losses) = run(true);
    let (robot_late, object_late, losses_late) = run(false);
    // Without compensation the poses trail by 200 ms of pushing (measured: 1.0 cm for
    // both); predicted, the robot and the object it carries are within the plant's slip
    // (measured: 0.1 and 0.3 mm). An object held where it was measured would trail as the
    // late one does.
    assert!(
        robot < 0.001 && object < 0.002,
        "predicted: {robot:.4} m, {object:.4} m"
    );
    assert!(
        robot < 0.2 * robot_late && object < 0.2 * object_late,
        "predicted {robot:.4}/{object:.4} m against late {robot_late:.4}/{object_late:.4} m"
    );
    assert!(
        losses <= losses_late,
        "{losses} contact losses against {losses_late}"
    );
}
