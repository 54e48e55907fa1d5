//! Nav2's control nodes, pinned to the behaviour of their Nav2 sources tick by tick
//! (BehaviorTree.CPP cannot load them without Nav2, so no recorded trace covers them).

use bt_core::{nav2, Action, Node, Registry, Status, Tree, VirtualClock};
use std::time::Duration;

/// Scripted leaves that log what happens to them.
#[derive(Default)]
struct Log {
    tick: usize,
    events: Vec<String>,
}

struct Leaf(&'static str, &'static str);

impl Action<Log> for Leaf {
    fn on_start(&mut self, log: &mut Log) -> Status {
        self.on_running(log)
    }
    fn on_running(&mut self, log: &mut Log) -> Status {
        log.events.push(self.0.to_string());
        let script = self.1.as_bytes();
        match script[log.tick.min(script.len() - 1)] {
            b'S' => Status::Success,
            b'F' => Status::Failure,
            _ => Status::Running,
        }
    }
    fn on_halted(&mut self, log: &mut Log) {
        log.events.push(format!("halt {}", self.0));
    }
}

fn leaf(name: &'static str, script: &'static str) -> Node<Log> {
    Node::action(name, Leaf(name, script))
}

/// Ticks the tree `n` times, returning per tick the root status and the leaf events.
fn run(tree: &mut Tree<Log>, n: usize) -> Vec<(Status, String)> {
    let mut log = Log::default();
    (0..n)
        .map(|t| {
            log.tick = t;
            let s = tree.tick(&mut log);
            (s, std::mem::take(&mut log.events).join(" "))
        })
        .collect()
}

fn st(s: &str) -> Status {
    match s {
        "S" => Status::Success,
        "F" => Status::Failure,
        _ => Status::Running,
    }
}

fn expect(got: &[(Status, String)], want: &[(&str, &str)]) {
    let want: Vec<(Status, String)> = want.iter().map(|(s, e)| (st(s), e.to_string())).collect();
    assert_eq!(got, want.as_slice());
}

#[test]
fn pipeline_sequence_keeps_earlier_stages_ticking() {
    let mut tree = Tree::new(Node::control(
        "P",
        "PipelineSequence",
        nav2::PipelineSequence::default(),
        vec![leaf("plan", "SRRRF"), leaf("follow", "RRRRR")],
    ))
    .unwrap();
    expect(
        &run(&mut tree, 5),
        &[
            ("R", "plan follow"),
            // The planner runs again (pre-empted): the controller is still ticked.
            ("R", "plan follow"),
            ("R", "plan follow"),
            ("R", "plan follow"),
            ("F", "plan halt follow"),
        ],
    );
}

#[test]
fn recovery_node_alternates_and_counts_retries() {
    let mut tree = Tree::new(Node::control(
        "R",
        "RecoveryNode",
        nav2::RecoveryNode::new(1),
        vec![leaf("nav", "FFFFS"), leaf("clear", "RRSSS")],
    ))
    .unwrap();
    expect(
        &run(&mut tree, 5),
        &[
            // The failure hands over to the recovery in the same tick.
            ("R", "nav clear"),
            ("R", "clear"),
            // The recovery succeeds: the action is retried at once, fails, no retries left.
            ("F", "clear nav"),
            // A new run starts afresh, with its one recovery, all in one tick.
            ("F", "nav clear nav"),
            ("S", "nav"),
        ],
    );
}

#[test]
fn recovery_node_succeeds_when_the_action_does_after_recovering() {
    let mut tree = Tree::new(Node::control(
        "R",
        "RecoveryNode",
        nav2::RecoveryNode::new(6),
        vec![leaf("nav", "FRRS"), leaf("clear", "SSSS")],
    ))
    .unwrap();
    // Within one tick the action fails, the recovery succeeds and the action is retried,
    // six times over (the action fails throughout tick 0); a new run then succeeds.
    let six = "nav clear ".repeat(6) + "nav";
    expect(
        &run(&mut tree, 4),
        &[
            ("F", six.as_str()),
            ("R", "nav"),
            ("R", "nav"),
            ("S", "nav"),
        ],
    );
}

#[test]
fn round_robin_takes_turns() {
    let mut tree = Tree::new(Node::control(
        "RR",
        "RoundRobin",
        nav2::RoundRobin::default(),
        vec![leaf("a", "FFFF"), leaf("b", "SRSF"), leaf("c", "SSSF")],
    ))
    .unwrap();
    expect(
        &run(&mut tree, 4),
        &[
            ("S", "a b"),
            // The turn resumes after b.
            ("S", "c"),
            ("S", "a b"),
            // Every child fails in a row, starting with c.
            ("F", "c a b"),
        ],
    );
}

#[test]
fn rate_controller_ticks_a_running_child_every_tick() {
    let clock = VirtualClock::new();
    let mut tree = Tree::new(Node::control(
        "Rate",
        "RateController",
        nav2::RateController::new(1.0),
        vec![leaf("plan", "RRSSSSSSS")],
    ))
    .unwrap()
    .with_clock(clock.clone());
    let mut log = Log::default();
    let mut out = Vec::new();
    for t in 0..9 {
        log.tick = t;
        out.push((
            tree.tick(&mut log),
            std::mem::take(&mut log.events).join(" "),
        ));
        clock.advance(Duration::from_millis(300));
    }
    // Ticked while running (0–0.6 s), succeeded at 0.6 s; due again at 1.6 s (t = 1.8 s).
    expect(
        &out,
        &[
            ("R", "plan"),
            ("R", "plan"),
            ("S", "plan"),
            ("R", ""),
            ("R", ""),
            ("R", ""),
            ("S", "plan"),
            ("R", ""),
            ("R", ""),
        ],
    );
}

#[test]
fn speed_controller_rate_follows_the_speed() {
    let clock = VirtualClock::new();
    let control = nav2::SpeedController::new(
        [0.1, 1.0],
        [0.0, 0.5],
        Box::new(|log: &Log| if log.tick < 100 { 0.5 } else { 0.0 }),
    );
    let mut tree = Tree::new(Node::control(
        "Speed",
        "SpeedController",
        control,
        vec![leaf("plan", "S")],
    ))
    .unwrap()
    .with_clock(clock.clone());
    let mut log = Log::default();
    let mut at = Vec::new();
    for t in 0..300 {
        log.tick = t;
        tree.tick(&mut log);
        if !log.events.is_empty() {
            at.push(t);
            log.events.clear();
        }
        clock.advance(Duration::from_millis(100));
    }
    // First period at max_rate (1 s, as Nav2 main), then 1 Hz at full speed until t = 10 s,
    // then 0.1 Hz when stopped; the timer restarts each time the period elapses.
    assert_eq!(&at[..4], &[0, 10, 20, 30]);
    let stopped: Vec<_> = at.iter().filter(|&&t| t > 110).collect();
    let gaps: Vec<_> = stopped.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(gaps.iter().all(|&g| g == 100), "{at:?}");
}

#[test]
fn nav2_style_tree_loads_and_recovers() {
    // The shape of Nav2's navigate_w_replanning_and_recovery.xml, without its ports.
    let xml = r#"<root BTCPP_format="4" main_tree_to_execute="NavigateWithReplanning">
  <BehaviorTree ID="NavigateWithReplanning">
    <RecoveryNode number_of_retries="6" name="NavigateRecovery">
      <PipelineSequence name="NavigateWithReplanning">
        <RateController hz="1.0">
          <RecoveryNode number_of_retries="1" name="ComputePathToPose">
            <ComputePathToPose/>
            <ClearGlobalCostmap name="ClearGlobalCostmap-Context"/>
          </RecoveryNode>
        </RateController>
        <RecoveryNode number_of_retries="1" name="FollowPath">
          <FollowPath/>
          <ClearLocalCostmap name="ClearLocalCostmap-Context"/>
        </RecoveryNode>
      </PipelineSequence>
      <ReactiveFallback name="RecoveryFallback">
        <GoalUpdated/>
        <RoundRobin name="RecoveryActions">
          <Sequence name="ClearingActions">
            <ClearLocalCostmap name="ClearLocalCostmap-Subtree"/>
            <ClearGlobalCostmap name="ClearGlobalCostmap-Subtree"/>
          </Sequence>
          <Spin/>
          <Wait/>
          <BackUp/>
        </RoundRobin>
      </ReactiveFallback>
    </RecoveryNode>
  </BehaviorTree>
</root>"#;
    #[derive(Default)]
    struct Robot {
        follow_calls: u32,
        spins: u32,
    }
    let mut registry = Registry::<Robot>::new();
    nav2::register(&mut registry);
    registry
        .register_action_fn("ComputePathToPose", |_: &mut Robot| Status::Success)
        .register_action_fn("ClearGlobalCostmap", |_: &mut Robot| Status::Success)
        .register_action_fn("ClearLocalCostmap", |_: &mut Robot| Status::Success)
        // The controller fails its first five attempts, then arrives.
        .register_action_fn("FollowPath", |r: &mut Robot| {
            r.follow_calls += 1;
            if r.follow_calls <= 5 {
                Status::Failure
            } else {
                Status::Success
            }
        })
        .register_condition("GoalUpdated", |_: &Robot| false)
        .register_action_fn("Spin", |r: &mut Robot| {
            r.spins += 1;
            Status::Success
        })
        .register_action_fn("Wait", |_: &mut Robot| Status::Success)
        .register_action_fn("BackUp", |_: &mut Robot| Status::Success);
    let clock = VirtualClock::new();
    let mut tree = registry.load_tree(xml).unwrap().with_clock(clock.clone());
    let mut robot = Robot::default();
    let mut ticks = 0;
    let status = loop {
        ticks += 1;
        let s = tree.tick(&mut robot);
        clock.advance(Duration::from_millis(100));
        if s != Status::Running || ticks > 200 {
            break s;
        }
    };
    assert_eq!(status, Status::Success);
    // Clearing the local costmap (FollowPath's own recovery) absorbs every other
    // failure; the others reach the RoundRobin, which took turns: clear, then spin.
    assert_eq!(robot.follow_calls, 6);
    assert_eq!(robot.spins, 1);
}
