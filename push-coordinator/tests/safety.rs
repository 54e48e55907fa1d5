//! Safety stops that cannot be bypassed: each fault stops the robot within one control
//! period, names its cause once, and clears when the fault does; any clock value is
//! answered at once.

mod common;

use push_coordinator::*;
use push_mechanics::Vector2;
use push_mechanics::{ObjectShape, Pose2, Unicycle};
use push_planner::Target;
use std::sync::{Arc, Mutex};
use std::time::Duration;

fn sim() -> SimWorld {
    SimWorld::new(sim_config()).unwrap()
}

fn sim_config() -> SimConfig {
    common::arena()
}

/// A coordinator of the corridor arena's world with `config`, pushing to `target`.
fn built(config: CoordinatorConfig, target: Vector2<f64>) -> Result<Coordinator, Error> {
    let h = sim().handles();
    Coordinator::new(
        PushingTask {
            shape: ObjectShape::square(0.09).unwrap(),
            target: Target::Position(target),
        },
        config,
        h.robot,
        h.localization,
        h.obstacles,
    )
}

fn coordinator(
    robot: Box<dyn Robot>,
    localization: Box<dyn Localization>,
    world: &SimWorld,
) -> Coordinator {
    let config = CoordinatorConfig {
        planning: PlanningMode::Deterministic,
        ..CoordinatorConfig::default()
    };
    Coordinator::new(
        PushingTask {
            shape: ObjectShape::square(0.09).unwrap(),
            target: Target::Position(Vector2::new(1.9, 1.0)),
        },
        config,
        robot,
        localization,
        world.handles().obstacles,
    )
    .unwrap()
}

/// Commands as the base saw them, and a switch to make `send_velocity` fail.
#[derive(Default)]
struct Log {
    sent: Vec<Unicycle>,
    stops: usize,
    failed_sends: usize,
    failing: bool,
}

struct Flaky(Box<dyn Robot>, Arc<Mutex<Log>>);

impl Robot for Flaky {
    fn send_velocity(&mut self, u: Unicycle) -> Result<(), HardwareError> {
        if self.1.lock().unwrap().failing {
            self.1.lock().unwrap().failed_sends += 1;
            return Err(HardwareError::Disconnected("CAN bus".into()));
        }
        self.1.lock().unwrap().sent.push(u);
        self.0.send_velocity(u)
    }
    fn stop(&mut self) -> Result<(), HardwareError> {
        self.1.lock().unwrap().stops += 1;
        self.0.stop()
    }
    fn geometry(&self) -> PusherGeometry {
        self.0.geometry()
    }
}

fn causes(events: &[CoordinatorEvent]) -> Vec<SafetyCause> {
    events
        .iter()
        .filter_map(|e| match e {
            CoordinatorEvent::SafetyStop { cause } => Some(cause.clone()),
            _ => None,
        })
        .collect()
}

fn resumed(events: &[CoordinatorEvent]) -> bool {
    events
        .iter()
        .any(|e| matches!(e, CoordinatorEvent::Resumed))
}

#[test]
fn regression_a_failing_send_velocity_is_followed_by_a_stop_and_resumes() {
    let mut world = sim();
    let log = Arc::new(Mutex::new(Log::default()));
    let h = world.handles();
    let mut c = coordinator(
        Box::new(Flaky(h.robot, log.clone())),
        h.localization,
        &world,
    );
    let mut events = vec![];
    let mut resumed_after = false;
    for k in 0..80 {
        log.lock().unwrap().failing = (40..50).contains(&k);
        let (stops, failed) = {
            let log = log.lock().unwrap();
            (log.stops, log.failed_sends)
        };
        let r = c.step(Duration::from_millis(100 * k)).unwrap();
        if log.lock().unwrap().failed_sends > failed {
            // Stopped in the same step as the failed command.
            assert!(r.stopped, "step {k}");
            assert!(
                log.lock().unwrap().stops > stops,
                "step {k}: no stop attempt"
            );
            assert_eq!(world.command(), Unicycle::STOP);
        }
        resumed_after |= log.lock().unwrap().failed_sends > 0 && resumed(&r.events);
        events.extend(r.events);
        world.advance(0.1).unwrap();
    }
    assert!(log.lock().unwrap().failed_sends > 0);
    assert!(resumed_after);
    let c = causes(&events);
    assert!(!c.is_empty());
    assert!(c
        .iter()
        .all(|c| matches!(c, SafetyCause::CommandFailed { reason } if reason.contains("CAN bus"))));
}

/// Poses whose stamp the test sets.
struct Stamping(Arc<Mutex<Option<Duration>>>, Box<dyn Localization>);

impl Stamping {
    fn restamp(
        &self,
        s: Result<Stamped<Pose2>, HardwareError>,
    ) -> Result<Stamped<Pose2>, HardwareError> {
        s.map(|mut p| {
            if let Some(t) = *self.0.lock().unwrap() {
                p.stamp = t;
            }
            p
        })
    }
}

impl Localization for Stamping {
    fn robot_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        let s = self.1.robot_pose();
        self.restamp(s)
    }
    fn object_pose(&mut self) -> Result<Stamped<Pose2>, HardwareError> {
        let s = self.1.object_pose();
        self.restamp(s)
    }
}

#[test]
fn regression_a_pose_stamped_in_the_future_stops_the_robot() {
    // A frozen driver repeating a future stamp let the robot drive blind for 8 s.
    let mut world = sim();
    let stamp = Arc::new(Mutex::new(None));
    let h = world.handles();
    let mut c = coordinator(
        h.robot,
        Box::new(Stamping(stamp.clone(), h.localization)),
        &world,
    );
    let mut events = vec![];
    for k in 0..60u64 {
        *stamp.lock().unwrap() = (30..40).contains(&k).then(|| Duration::from_secs(100));
        let r = c.step(Duration::from_millis(100 * k)).unwrap();
        assert_eq!(r.stopped, (30..40).contains(&k), "step {k}");
        if k == 40 {
            assert!(resumed(&r.events));
        }
        events.extend(r.events);
        world.advance(0.1).unwrap();
    }
    assert!(matches!(
        causes(&events)[..],
        [SafetyCause::PoseFromFuture { what: "robot", .. }]
    ));
}

#[test]
fn a_clock_reset_stops_the_robot_and_goes_on_from_the_new_time() {
    let mut world = sim();
    let h = world.handles();
    let mut c = coordinator(h.robot, h.localization, &world);
    for k in 0..30u64 {
        c.step(Duration::from_millis(100 * k)).unwrap();
        world.advance(0.1).unwrap();
    }
    let before = c.task_time();
    // The host's clock restarts at 1 s (back by more than `max_clock_jump`: a reset); the
    // simulator's stamps follow it from here.
    let r = c.step(Duration::from_millis(1000)).unwrap();
    assert!(r.stopped);
    assert_eq!(world.command(), Unicycle::STOP);
    assert!(matches!(
        causes(&r.events)[..],
        [SafetyCause::ClockWentBackwards { by }] if (by - 1.9).abs() < 1e-9
    ));
    assert_eq!(c.task_time(), before);
}

/// Regression: after the clock went back from 1.0 to 0.5 s the coordinator resumed at the
/// next step and drove at 0.999999 s, behind the newest time it had seen. A clock a little
/// behind holds the stop until it passes that time.
#[test]
fn regression_a_clock_slightly_backwards_holds_the_stop_until_it_catches_up() {
    let mut world = sim();
    let h = world.handles();
    let mut c = coordinator(h.robot, h.localization, &world);
    for k in 0..30u64 {
        c.step(Duration::from_millis(100 * k)).unwrap();
        world.advance(0.1).unwrap();
    }
    let before = c.task_time();
    for now in [2_400, 2_500, 2_800, 2_899] {
        let r = c.step(Duration::from_millis(now)).unwrap();
        assert!(r.stopped, "at {now} ms");
        assert_eq!(world.command(), Unicycle::STOP);
        assert_eq!(c.task_time(), before);
    }
    let r = c.step(Duration::from_millis(3_000)).unwrap();
    assert!(!r.stopped, "{:?}", r.events);
    assert!(r.events.contains(&CoordinatorEvent::Resumed));
    assert_eq!(c.task_time(), before + Duration::from_millis(100));
}

#[test]
fn regression_time_jumps_are_answered_at_once_and_stop_the_robot() {
    // The catch-up loops were O(jump / period): an epoch clock after a zero one took 114 s.
    let world = sim();
    let h = world.handles();
    let mut c = coordinator(h.robot, h.localization, &world);
    c.step(Duration::ZERO).unwrap();
    for now in [
        Duration::from_secs(1_700_000_000),
        Duration::from_secs(u64::MAX / 2),
        Duration::MAX,
    ] {
        let before = c.task_time();
        let r = c.step(now).unwrap();
        assert!(r.stopped);
        assert!(matches!(
            c.safety_fault(),
            Some(SafetyCause::ClockJumped { .. })
        ));
        // The gap counts as one control period of pause.
        assert_eq!(c.task_time() - before, Duration::from_millis(100));
    }
}

#[test]
fn a_clock_jump_pauses_the_task_and_it_resumes_on_fresh_poses() {
    let mut world = sim();
    let h = world.handles();
    let stamp = Arc::new(Mutex::new(None));
    let mut c = coordinator(
        h.robot,
        Box::new(Stamping(stamp.clone(), h.localization)),
        &world,
    );
    let offset = Duration::from_secs(3600);
    let mut resumed_after_jump = false;
    for k in 0..120u64 {
        let mut now = Duration::from_millis(100 * k);
        if k >= 60 {
            // An hour's suspension: the host's clock and the stamps are an hour on.
            now += offset;
            *stamp.lock().unwrap() = Some(now);
        }
        let r = c.step(now).unwrap();
        if k == 60 {
            assert!(r.stopped);
            assert!(matches!(
                causes(&r.events)[..],
                [SafetyCause::ClockJumped { .. }]
            ));
        }
        if k == 61 {
            resumed_after_jump = resumed(&r.events);
        }
        world.advance(0.1).unwrap();
    }
    assert!(resumed_after_jump);
    assert!(c.finished().is_none(), "a pause is not a failure");
    assert!(c.plan_version() >= 1);
}

#[test]
fn invalid_timing_settings_are_refused() {
    for config in [
        CoordinatorConfig {
            max_clock_jump: Duration::from_millis(50),
            ..CoordinatorConfig::default()
        },
        CoordinatorConfig {
            max_pose_age: Duration::ZERO,
            ..CoordinatorConfig::default()
        },
        CoordinatorConfig {
            tick_period: Duration::from_secs(1_000_000),
            ..CoordinatorConfig::default()
        },
    ] {
        let r = built(config, Vector2::new(1.9, 1.0));
        assert!(matches!(r, Err(Error::Config(_))));
    }
}

#[test]
fn a_contact_break_inside_proper_contacts_rectangle_is_refused() {
    // It would stop pushes that ProperContact? accepts.
    for contact_break in [
        ContactTolerance {
            along: 0.02,
            ..CoordinatorConfig::default().contact_break
        },
        ContactTolerance {
            heading: 0.05,
            ..CoordinatorConfig::default().contact_break
        },
        ContactTolerance {
            overhang: -0.001,
            ..CoordinatorConfig::default().contact_break
        },
        ContactTolerance {
            overhang: f64::NAN,
            ..CoordinatorConfig::default().contact_break
        },
    ] {
        let config = CoordinatorConfig {
            contact_break,
            ..CoordinatorConfig::default()
        };
        let r = built(config, Vector2::new(1.9, 1.0));
        assert!(matches!(r, Err(Error::Config(_))), "{contact_break:?}");
    }
}

#[test]
fn a_contact_hold_outside_proper_contact_or_the_break_is_refused() {
    let d = CoordinatorConfig::default();
    for contact_hold in [
        // Tighter than ProperContact?'s heading: a push would end where it may start.
        ContactTolerance {
            heading: 0.05,
            ..d.contact_hold
        },
        // Looser than the break's overhang: the break would end what the hold keeps.
        ContactTolerance {
            overhang: 0.02,
            ..d.contact_hold
        },
    ] {
        let config = CoordinatorConfig {
            contact_hold,
            ..CoordinatorConfig::default()
        };
        let r = built(config, Vector2::new(1.9, 1.0));
        assert!(matches!(r, Err(Error::Config(_))), "{contact_hold:?}");
    }
}

mod whole_range {
    use super::*;
    use proptest::prelude::*;

    fn any_f64() -> impl Strategy<Value = f64> {
        prop_oneof![
            6 => 0.01f64..3.0,
            2 => prop::num::f64::ANY,
            1 => Just(0.0),
            1 => Just(f64::INFINITY),
            1 => Just(f64::NAN),
            1 => Just(f64::MAX),
        ]
    }

    fn any_duration() -> impl Strategy<Value = Duration> {
        prop_oneof![
            6 => (1u64..2_000).prop_map(Duration::from_millis),
            1 => Just(Duration::ZERO),
            1 => Just(Duration::MAX),
            1 => any::<u64>().prop_map(Duration::from_nanos),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(10_000))]

        /// The coordinator's settings over the whole range: a coordinator, or a typed error.
        #[test]
        fn coordinator_config(
            tick in any_duration(), control in any_duration(), age in any_duration(),
            lead in any_duration(), jump in any_duration(), timeout in any_duration(),
            tolerance in any_f64(), standoff in any_f64(), mu in any_f64(),
            horizon in prop_oneof![5 => 1usize..60, 1 => 0usize..5000],
            radius in any_f64(), x in any_f64(), y in any_f64(),
            brk in (any_f64(), any_f64(), any_f64()),
        ) {
            let config = CoordinatorConfig {
                tick_period: tick,
                control_period: control,
                max_pose_age: age,
                max_pose_lead: lead,
                max_clock_jump: jump,
                move_timeout: timeout,
                target_tolerance: push_mechanics::PoseTolerance { distance: tolerance, heading: 0.2 },
                mu_contact: mu,
                mpc: push_mpc::MpcSettings { horizon, ..Default::default() },
                contact_break: ContactTolerance { along: brk.0, heading: brk.1, overhang: brk.2 },
                planner: PlannerConfig {
                    radius: Some(radius),
                    reposition: RepositionConfig { standoff, ..RepositionConfig::default() },
                    ..PlannerConfig::default()
                },
                planning: PlanningMode::Deterministic,
                ..CoordinatorConfig::default()
            };
            if let Ok(mut c) = built(config, Vector2::new(x, y)) {
                prop_assert!(!tick.is_zero() && !control.is_zero() && jump >= tick.max(control));
                // A step at any time is answered.
                let _ = c.step(Duration::from_secs(1));
            }
        }

        /// The simulated world's settings over the whole range.
        #[test]
        fn sim_world(
            b in [any_f64(), any_f64(), any_f64(), any_f64()], at in any_f64(),
            duration in any_f64(), from in any_f64(), to in any_f64(), dt in any_f64(),
        ) {
            let config = SimConfig {
                bounds: b,
                disturbances: vec![Disturbance::Shove { at, duration, velocity: [0.1, 0.0], omega: 0.0 }],
                dropouts: vec![(from, to)],
                mismatch: push_mechanics::ModelMismatch::ideal(),
                ..sim_config()
            };
            if let Ok(mut world) = SimWorld::new(config) {
                prop_assert!(b[0] < b[2] && b[1] < b[3]);
                let _ = world.advance(dt);
                let (r, o) = world.true_poses();
                prop_assert!(r.is_finite() && o.is_finite());
            }
        }
    }
}

/// An obstacle source whose version and bounds the test sets.
struct Changing(Arc<Mutex<(u64, [f64; 4])>>, Box<dyn Obstacles>);

impl Obstacles for Changing {
    fn obstacles(&self) -> Vec<ConvexPolygon> {
        self.1.obstacles()
    }
    fn bounds(&self) -> [f64; 4] {
        self.0.lock().unwrap().1
    }
    fn version(&self) -> u64 {
        self.0.lock().unwrap().0
    }
}

#[test]
fn an_obstacle_update_that_cannot_be_used_stops_the_robot_until_a_usable_one_comes() {
    let mut world = sim();
    let h = world.handles();
    let bounds = sim_config().bounds;
    let state = Arc::new(Mutex::new((0, bounds)));
    let config = CoordinatorConfig {
        planning: PlanningMode::Deterministic,
        ..CoordinatorConfig::default()
    };
    let task = PushingTask {
        shape: ObjectShape::square(0.09).unwrap(),
        target: Target::Position(Vector2::new(1.9, 1.0)),
    };
    let obstacles = Box::new(Changing(state.clone(), h.obstacles));
    let mut c = Coordinator::new(task, config, h.robot, h.localization, obstacles).unwrap();
    let mut events = vec![];
    for k in 0..60u64 {
        // Steps 20–29: a map update with NaN bounds; step 30: a good one again.
        match k {
            20 => *state.lock().unwrap() = (1, [f64::NAN, -1.0, 2.25, 1.5]),
            30 => *state.lock().unwrap() = (2, bounds),
            _ => {}
        }
        let r = c.step(Duration::from_millis(100 * k)).unwrap();
        assert_eq!(r.stopped, (20..30).contains(&k), "step {k}");
        if (20..30).contains(&k) {
            assert_eq!(world.command(), Unicycle::STOP);
        }
        events.extend(r.events);
        world.advance(0.1).unwrap();
    }
    assert!(matches!(
        causes(&events)[..],
        [SafetyCause::ObstaclesUnusable { .. }]
    ));
    assert!(resumed(&events));
    // Only the usable version was taken; the same map again blocks nothing.
    let changed: Vec<_> = events
        .iter()
        .filter_map(|e| match e {
            CoordinatorEvent::ObstaclesChanged {
                version,
                blocks_plan,
            } => Some((*version, *blocks_plan)),
            _ => None,
        })
        .collect();
    assert_eq!(changed, [(2, false)]);
}
