//! The pushing tree as data: a user's edited tree file changes the coordinator's behaviour
//! without a line of Rust, and a bad one is refused with its place.

mod common;

use push_coordinator::*;
use push_mechanics::{ObjectShape, Vector2};
use push_planner::Target;
use std::time::Duration;

fn world() -> SimWorld {
    SimWorld::new(common::arena()).unwrap()
}

/// A planner that cannot find the corridor plan, so every attempt fails.
fn failing_planner(tree_file: Option<std::path::PathBuf>) -> CoordinatorConfig {
    CoordinatorConfig {
        planning: PlanningMode::Deterministic,
        planner: PlannerConfig {
            max_expansions: 3,
            ..PlannerConfig::default()
        },
        tree_file,
        ..CoordinatorConfig::default()
    }
}

fn task() -> PushingTask {
    PushingTask {
        shape: ObjectShape::square(0.09).unwrap(),
        target: Target::Position(Vector2::new(1.9, 1.0)),
    }
}

/// The planning attempts of a task whose every plan fails, until it ends.
fn attempts(config: CoordinatorConfig) -> Vec<u32> {
    let mut world = world();
    let h = world.handles();
    let mut c = Coordinator::new(task(), config, h.robot, h.localization, h.obstacles).unwrap();
    let mut attempts = vec![];
    for k in 0..40 {
        for e in c.step(Duration::from_millis(100 * k)).unwrap().events {
            if let CoordinatorEvent::PlanFailed { attempt, .. } = e {
                attempts.push(attempt);
            }
        }
        world.advance(0.1).unwrap();
    }
    assert_eq!(c.finished(), Some(Status::Failure));
    attempts
}

/// The arena's world and a coordinator that runs the tree in `path`.
fn running(path: std::path::PathBuf) -> (SimWorld, Coordinator) {
    let world = world();
    let h = world.handles();
    let config = CoordinatorConfig {
        planning: PlanningMode::Deterministic,
        tree_file: Some(path),
        ..CoordinatorConfig::default()
    };
    let c = Coordinator::new(task(), config, h.robot, h.localization, h.obstacles).unwrap();
    (world, c)
}

fn write(name: &str, xml: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("push-tree-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, xml).unwrap();
    path
}

#[test]
fn an_edited_tree_file_changes_the_behaviour_without_rust() {
    // The shipped tree: 3 attempts, then the escape push's.
    assert_eq!(attempts(failing_planner(None)), [1, 2, 3, 4]);
    // A copy with five attempts and no escape push.
    let edited = PUSHING_TREES
        .replace(r#"num_attempts="3""#, r#"num_attempts="5""#)
        .replace(r#"<EscapePush name="EscapePush!" plan="{plan}"/>"#, "");
    assert_ne!(edited, PUSHING_TREES);
    let path = write("five_attempts.xml", &edited);
    assert_eq!(attempts(failing_planner(Some(path))), [1, 2, 3, 4, 5]);
}

#[test]
fn the_coordinator_runs_the_tree_the_file_names() {
    // A tree that only plans: it succeeds once a plan is feasible, having pushed nothing.
    let path = write(
        "plan_only.xml",
        r#"<root BTCPP_format="4"><BehaviorTree ID="PlanOnly">
             <ReactiveFallback name="Task">
               <ObjectAtTarget name="ObjectAtTarget?"/>
               <ReactiveFallback name="PlanIsFeasible">
                 <ReferenceFeasible name="ReferenceFeasible?"/>
                 <ComputePlan name="ComputePlan!"/>
               </ReactiveFallback>
             </ReactiveFallback>
           </BehaviorTree></root>"#,
    );
    let (mut world, mut c) = running(path);
    assert_eq!(c.tree().tree_id(), Some("PlanOnly"));
    let start = world.true_poses().1;
    for k in 0..30 {
        c.step(Duration::from_millis(100 * k)).unwrap();
        world.advance(0.1).unwrap();
    }
    assert_eq!(c.plan_version(), 1, "it planned");
    assert_eq!(world.true_poses().1, start, "and pushed nothing");
    assert_eq!(c.finished(), Some(Status::Success), "the tree said so");
}

#[test]
fn a_bad_tree_file_is_refused_with_its_place() {
    let refusal = |name: &str, xml: &str| {
        let h = world().handles();
        let config = CoordinatorConfig {
            tree_file: Some(write(name, xml)),
            ..CoordinatorConfig::default()
        };
        Coordinator::new(task(), config, h.robot, h.localization, h.obstacles)
            .err()
            .expect("refused")
            .to_string()
    };
    let err = refusal(
        "typo.xml",
        r#"<root BTCPP_format="4"><BehaviorTree ID="T">
  <ReactiveFallback>
    <ObjectAtTarget/>
    <PushAlongTrajectroy/>
  </ReactiveFallback></BehaviorTree></root>"#,
    );
    assert!(
        err.contains("unknown node 'PushAlongTrajectroy' at 4:5"),
        "{err}"
    );
    // A port the leaf does not have, with the ports it has.
    let err = refusal(
        "bad_port.xml",
        r#"<root BTCPP_format="4"><BehaviorTree ID="T">
  <ComputePlan path="{plan}"/></BehaviorTree></root>"#,
    );
    assert!(
        err.contains("2:3") && err.contains("is not a port of ComputePlan (its ports: plan)"),
        "{err}"
    );
    // A missing file, too.
    let h = world().handles();
    let config = CoordinatorConfig {
        tree_file: Some("/no/such/tree.xml".into()),
        ..CoordinatorConfig::default()
    };
    assert!(Coordinator::new(task(), config, h.robot, h.localization, h.obstacles).is_err());
}

/// How a tree ends that plans into `{written}`, runs `between`, and then judges
/// `{judged}`.
fn plan_then_judge(written: &str, between: &str, judged: &str) -> Option<Status> {
    let path = write(
        &format!("wired_{written}_{}_{judged}.xml", between.len()),
        &format!(
            r#"<root BTCPP_format="4"><BehaviorTree ID="Wired">
             <Sequence>
               <ComputePlan name="ComputePlan!" plan="{{{written}}}"/>
               {between}
               <ReferenceFeasible name="ReferenceFeasible?" plan="{{{judged}}}"/>
             </Sequence>
           </BehaviorTree></root>"#
        ),
    );
    let (mut world, mut c) = running(path);
    for k in 0..30 {
        c.step(Duration::from_millis(100 * k)).unwrap();
        world.advance(0.1).unwrap();
    }
    assert_eq!(c.plan_version(), 1);
    c.finished()
}

#[test]
fn the_plan_flows_through_the_blackboard_entry_the_ports_name() {
    let keep = "<AlwaysSuccess/>";
    // Judged on the entry it was written to: feasible.
    assert_eq!(plan_then_judge("mine", keep, "mine"), Some(Status::Success));
    // Judged on an entry nothing writes: no plan.
    assert_eq!(
        plan_then_judge("mine", keep, "other"),
        Some(Status::Failure)
    );
    // The entry unset (what a recovery does to force a fresh plan): no plan.
    let unset = r#"<UnsetBlackboard key="mine"/>"#;
    assert_eq!(
        plan_then_judge("mine", unset, "mine"),
        Some(Status::Failure)
    );
}

#[test]
fn the_shipped_trees_export_as_they_are_written() {
    // Groot2 and exports show the file's own tree, under its own ID.
    for (id, node) in [
        (PAPER_TASK, paper_tree().unwrap()),
        (RECOVERING_TASK, recovery_tree().unwrap()),
    ] {
        let tree = bt_core::Tree::new(node).unwrap();
        assert_eq!(tree.tree_id(), Some(id));
        let xml = tree.to_btcpp_document();
        // Groot2 shows the leaves' ports, the plan's entry among them.
        assert!(xml.contains(r#"<ComputePlan name="ComputePlan!" plan="{plan}"/>"#));
        assert!(
            xml.contains(r#"<output_port name="plan" default="{plan}">"#),
            "{xml}"
        );
        assert!(
            xml.contains(r#"<input_port name="plan" default="{plan}">"#),
            "{xml}"
        );
        let again = bt_core::Tree::new(tree_registry().load(&xml).unwrap()).unwrap();
        assert_eq!(again.to_btcpp_document(), xml);
        assert_eq!(again.render_structure(), tree.render_structure());
    }
}

/// The step (of 100 ms) at which a tree that plans after `sleep` first has a plan.
fn planned_at(sleep: &str) -> Option<u64> {
    let path = write(
        &format!("sleep_{}.xml", sleep.len()),
        &format!(
            r#"<root BTCPP_format="4"><BehaviorTree ID="SleepFirst">
             <Sequence>
               {sleep}
               <ReactiveFallback name="PlanIsFeasible">
                 <ReferenceFeasible name="ReferenceFeasible?"/>
                 <ComputePlan name="ComputePlan!"/>
               </ReactiveFallback>
             </Sequence>
           </BehaviorTree></root>"#
        ),
    );
    let (mut world, mut c) = running(path);
    for k in 0..40u64 {
        c.step(Duration::from_millis(100 * k)).unwrap();
        if c.plan_version() == 1 {
            return Some(k);
        }
        world.advance(0.1).unwrap();
    }
    None
}

/// Regression: the coordinator's tree ran on the wall clock, so a tree file's timing nodes
/// (`Sleep`, `Timeout`, Nav2's `RateController`) depended on machine load in simulation
/// (this loop takes milliseconds: on the wall clock the sleep would never end). They run
/// on task time.
#[test]
fn a_tree_files_timing_nodes_run_on_task_time() {
    let without = planned_at("<AlwaysSuccess/>").expect("plans");
    let with = planned_at(r#"<Sleep msec="1000"/>"#).expect("plans after the sleep");
    // One second of task time later, to the tick (ticks every 200 ms).
    assert_eq!(with - without, 10, "{without} {with}");
}
