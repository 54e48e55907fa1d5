//! Nav2's own unit tests of the nodes bt-core ports, transcribed: each test names the Nav2
//! test file and the ros-navigation/navigation2 commit it comes from. Nav2's `DummyNode`
//! returns whatever status the test last set and keeps it; here a leaf reads its status
//! from the context, and `Tree::status` reads the child's status back (`None` is BT.CPP's
//! IDLE). Sleeps become a virtual clock; odometry and transforms become functions of the
//! context.

use bt_core::{nav2, Node, NodeId, Status, Tree, VirtualClock};
use std::time::Duration;

/// The statuses the dummy children return, set by the test, and a count of ticks per child.
#[derive(Default)]
struct Dummies {
    next: [Option<Status>; 3],
    /// A status to switch to after this many of the child's ticks (Nav2's `RecoveryDummy`
    /// `returnSuccessOn` / `returnFailureOn`).
    switch: [Option<(u32, Status)>; 3],
    ticks: [u32; 3],
    x: f64,
    speed: f64,
}

fn dummy(k: usize) -> Node<Dummies> {
    Node::action_fn(["first", "second", "third"][k], move |d: &mut Dummies| {
        if let Some((after, status)) = d.switch[k] {
            if d.ticks[k] == after {
                d.next[k] = Some(status);
            }
        }
        d.ticks[k] += 1;
        d.next[k].unwrap_or(Status::Running)
    })
}

fn child(tree: &Tree<Dummies>, k: u32) -> Option<Status> {
    tree.status(NodeId(k + 1))
}

const S: Option<Status> = Some(Status::Success);
const F: Option<Status> = Some(Status::Failure);
const R: Option<Status> = Some(Status::Running);
const K: Option<Status> = Some(Status::Skipped);

fn recovery() -> Tree<Dummies> {
    Tree::new(Node::control(
        "recovery_node",
        "RecoveryNode",
        nav2::RecoveryNode::new(1),
        vec![dummy(0), dummy(1)],
    ))
    .unwrap()
}

/// `nav2_behavior_tree/test/plugins/control/test_recovery_node.cpp` @ 4074d04,
/// `test_running`.
#[test]
fn recovery_node_test_running() {
    let (mut tree, mut d) = (recovery(), Dummies::default());
    d.next[0] = R;
    assert_eq!(tree.tick(&mut d), Status::Running);
    d.next[0] = F;
    d.next[1] = R;
    assert_eq!(tree.tick(&mut d), Status::Running);
}

/// `test_recovery_node.cpp` @ 4074d04, `test_only_two_children`: Nav2 throws at the first
/// tick; here the tree refuses to be built.
#[test]
fn recovery_node_test_only_two_children() {
    let three = Node::control(
        "recovery_node",
        "RecoveryNode",
        nav2::RecoveryNode::new(1),
        vec![dummy(0), dummy(1), dummy(2)],
    );
    assert!(Tree::new(three).is_err());
}

/// `test_recovery_node.cpp` @ 4074d04, `test_success_one_retry`: the failure, the
/// recovery and the retry happen in one tick.
#[test]
fn recovery_node_test_success_one_retry() {
    let (mut tree, mut d) = (recovery(), Dummies::default());
    d.next[0] = S;
    assert_eq!(tree.tick(&mut d), Status::Success);
    d.ticks = [0; 3];
    d.switch[0] = Some((1, Status::Success));
    d.next[0] = F;
    d.next[1] = S;
    assert_eq!(tree.tick(&mut d), Status::Success);
    assert_eq!(tree.status(NodeId(0)), S);
    assert_eq!((child(&tree, 0), child(&tree, 1)), (None, None));
}

/// `test_recovery_node.cpp` @ 4074d04, `test_failure_one_retry`.
#[test]
fn recovery_node_test_failure_one_retry() {
    let (mut tree, mut d) = (recovery(), Dummies::default());
    d.next[0] = F;
    d.next[1] = F;
    assert_eq!(tree.tick(&mut d), Status::Failure);
    assert_eq!(tree.status(NodeId(0)), F);
    assert_eq!((child(&tree, 0), child(&tree, 1)), (None, None));
    d.ticks = [0; 3];
    d.switch[0] = Some((1, Status::Failure));
    d.next[0] = F;
    d.next[1] = S;
    assert_eq!(tree.tick(&mut d), Status::Failure);
    assert_eq!((child(&tree, 0), child(&tree, 1)), (None, None));
}

/// `test_recovery_node.cpp` @ 4074d04, `test_skipping`.
#[test]
fn recovery_node_test_skipping() {
    let (mut tree, mut d) = (recovery(), Dummies::default());
    d.next[0] = K;
    d.next[1] = S;
    assert_eq!(tree.tick(&mut d), Status::Skipped);
    assert_eq!((child(&tree, 0), child(&tree, 1)), (None, None));
    d.next[0] = F;
    d.next[1] = K;
    assert_eq!(tree.tick(&mut d), Status::Failure);
    assert_eq!((child(&tree, 0), child(&tree, 1)), (None, None));
}

fn round_robin() -> Tree<Dummies> {
    Tree::new(Node::control(
        "round_robin",
        "RoundRobin",
        nav2::RoundRobin::default(),
        vec![dummy(0), dummy(1), dummy(2)],
    ))
    .unwrap()
}

/// `nav2_behavior_tree/test/plugins/control/test_round_robin_node.cpp` @ 224218d,
/// `test_failure`.
#[test]
fn round_robin_test_failure() {
    let (mut tree, mut d) = (round_robin(), Dummies::default());
    d.next = [F, R, None];
    assert_eq!(tree.tick(&mut d), Status::Running);
    d.next[1] = F;
    d.next[2] = R;
    assert_eq!(tree.tick(&mut d), Status::Running);
    d.next[2] = F;
    assert_eq!(tree.tick(&mut d), Status::Failure);
    assert_eq!(
        (child(&tree, 0), child(&tree, 1), child(&tree, 2)),
        (None, None, None)
    );
}

/// `test_round_robin_node.cpp` @ 224218d, `test_behavior` (Nav2's IDLE children are never
/// reached in it).
#[test]
fn round_robin_test_behavior() {
    let (mut tree, mut d) = (round_robin(), Dummies::default());
    for (statuses, want) in [
        ([R, None, None], Status::Running),
        ([F, R, None], Status::Running),
        ([F, S, None], Status::Success),
        ([None, None, R], Status::Running),
        ([R, None, F], Status::Running),
        ([F, S, F], Status::Success),
    ] {
        d.next = statuses;
        assert_eq!(tree.tick(&mut d), want, "{statuses:?}");
    }
    assert_eq!(
        (child(&tree, 0), child(&tree, 1), child(&tree, 2)),
        (None, None, None)
    );
}

/// `test_round_robin_node.cpp` @ 224218d, `test_skikpped` (sic).
#[test]
fn round_robin_test_skipped() {
    let (mut tree, mut d) = (round_robin(), Dummies::default());
    for (statuses, want) in [
        ([K, S, F], Status::Success),
        ([K, K, F], Status::Failure),
        ([K, K, K], Status::Skipped),
    ] {
        d.next = statuses;
        assert_eq!(tree.tick(&mut d), want, "{statuses:?}");
        assert_eq!(
            (child(&tree, 0), child(&tree, 1), child(&tree, 2)),
            (None, None, None)
        );
    }
}

/// `nav2_behavior_tree/test/plugins/decorator/test_rate_controller.cpp` @ 224218d,
/// `test_behavior`. (Its fixture assigns the double 10.0 to a string port, which BT.CPP
/// cannot parse, so the node keeps its constructor's 1 Hz: the test's alternation is 1 Hz.)
#[test]
fn rate_controller_test_behavior() {
    let clock = VirtualClock::new();
    let mut tree = Tree::new(Node::control(
        "rate_controller",
        "RateController",
        nav2::RateController::new(1.0),
        vec![dummy(0)],
    ))
    .unwrap()
    .with_clock(clock.clone());
    let mut d = Dummies::default();
    d.next[0] = S;
    assert_eq!(tree.tick(&mut d), Status::Success);
    assert_eq!(child(&tree, 0), None);
    for i in 0..10 {
        d.next[0] = S;
        clock.advance(Duration::from_millis(500));
        if i % 2 == 1 {
            assert_eq!(tree.tick(&mut d), Status::Success, "{i}");
            assert_eq!(child(&tree, 0), None);
        } else {
            assert_eq!(tree.tick(&mut d), Status::Running, "{i}");
        }
    }
}

/// `nav2_behavior_tree/test/plugins/decorator/test_distance_controller.cpp` @ 0f9d571,
/// `test_behavior` (distance 1.0 m, the robot moved 0.51 m at a time).
#[test]
fn distance_controller_test_behavior() {
    let control = nav2::DistanceController::new(1.0, Box::new(|d: &Dummies| Some([d.x, 0.0])));
    let mut tree = Tree::new(Node::control(
        "distance_controller",
        "DistanceController",
        control,
        vec![dummy(0)],
    ))
    .unwrap();
    let mut d = Dummies::default();
    d.next[0] = S;
    assert_eq!(tree.tick(&mut d), Status::Success);
    assert_eq!(child(&tree, 0), None);
    for i in 1..=20 {
        d.x = i as f64 * 0.51;
        d.next[0] = S;
        if i % 2 == 1 {
            assert_eq!(tree.tick(&mut d), Status::Running, "{i}");
        } else {
            assert_eq!(tree.tick(&mut d), Status::Success, "{i}");
            assert_eq!(child(&tree, 0), None);
        }
    }
}

/// `nav2_behavior_tree/test/plugins/decorator/test_speed_controller.cpp` @ 09337b5,
/// `test_behavior`, against `speed_controller.cpp` @ a852208 (min/max rate 0.1/1 Hz,
/// min/max speed 0/0.5 m/s: the first period 1 s, then from the speed when it elapses).
#[test]
fn speed_controller_test_behavior() {
    let clock = VirtualClock::new();
    let control =
        nav2::SpeedController::new([0.1, 1.0], [0.0, 0.5], Box::new(|d: &Dummies| d.speed));
    let mut tree = Tree::new(Node::control(
        "speed_controller",
        "SpeedController",
        control,
        vec![dummy(0)],
    ))
    .unwrap()
    .with_clock(clock.clone());
    let second = || clock.advance(Duration::from_secs(1));
    let mut d = Dummies {
        speed: 0.223,
        ..Dummies::default()
    };
    d.next[0] = S;
    assert_eq!(tree.tick(&mut d), Status::Success);
    assert_eq!(child(&tree, 0), None);
    // The period is 1 s: not yet due.
    assert_eq!(tree.tick(&mut d), Status::Running);
    d.next[0] = S;
    second();
    // Due; the new period is ≈ 2 s (0.223 m/s).
    assert_eq!(tree.tick(&mut d), Status::Success);
    d.speed = 0.0;
    second();
    assert_eq!(tree.tick(&mut d), Status::Running);
    d.next[0] = S;
    second();
    // Due; the new period is 10 s (stopped).
    assert_eq!(tree.tick(&mut d), Status::Success);
    for _ in 0..9 {
        second();
        assert_eq!(tree.tick(&mut d), Status::Running);
    }
    d.next[0] = S;
    second();
    assert_eq!(tree.tick(&mut d), Status::Success);
}
