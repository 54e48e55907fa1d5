//! Trees, registries and their clocks move between threads: a tree built on one thread
//! ticks on another (a ROS 2 executor thread, a tokio task).

use bt_core::{Node, Registry, Status, Tree, VirtualClock};
use std::time::Duration;

fn assert_send<T: Send>() {}

#[test]
fn tree_registry_and_clocks_are_send() {
    assert_send::<Tree<u32>>();
    assert_send::<Tree<std::rc::Rc<u32>>>(); // the context is borrowed per tick, never owned
    assert_send::<Registry<u32>>();
    assert_send::<VirtualClock>();
    assert_send::<bt_core::Blackboard>();
    assert_send::<bt_core::PortMap>();
    assert_send::<Tree<bt_core::Blackboard>>();
}

#[test]
fn an_xml_tree_with_scripts_and_subtrees_ticks_on_another_thread() {
    let mut registry = Registry::<bt_core::Blackboard>::new();
    registry.with_blackboard();
    let mut tree = registry
        .load_tree(
            r#"<root BTCPP_format="4" main_tree_to_execute="M">
      <BehaviorTree ID="M"><Sequence><Script code="n := 1"/><SubTree ID="S" k="{n}"/></Sequence></BehaviorTree>
      <BehaviorTree ID="S"><Script code="k += 41"/></BehaviorTree></root>"#,
        )
        .unwrap();
    let bb = std::thread::spawn(move || {
        let mut bb = bt_core::Blackboard::new();
        assert_eq!(tree.tick(&mut bb), Status::Success);
        bb
    })
    .join()
    .unwrap();
    assert_eq!(bb.value("n"), Some(bt_core::Value::Int(42)));
}

#[test]
fn a_tree_built_here_ticks_on_another_thread() {
    let clock = VirtualClock::new();
    let root = Node::timeout(
        "Deadline",
        Duration::from_millis(250),
        Node::action_fn("Work!", |n: &mut u32| {
            *n += 1;
            Status::Running
        }),
    );
    let mut tree = Tree::new(root).unwrap().with_clock(clock.clone());
    let handle = std::thread::spawn(move || {
        let mut count = 0;
        let mut statuses = Vec::new();
        for _ in 0..4 {
            statuses.push(tree.tick(&mut count));
            clock.advance(Duration::from_millis(100));
        }
        (statuses, count)
    });
    let (statuses, count) = handle.join().unwrap();
    use Status::*;
    assert_eq!(statuses, [Running, Running, Running, Failure]);
    assert_eq!(count, 4); // py_trees: the child ticks, then the deadline is judged
}

#[test]
fn an_xml_tree_loads_on_one_thread_and_ticks_on_another() {
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence><Ready/><Go/></Sequence></BehaviorTree></root>"#;
    let mut registry = Registry::new();
    registry
        .register_condition("Ready", |n: &u32| *n < 2)
        .register_action_fn("Go", |n: &mut u32| {
            *n += 1;
            Status::Success
        });
    let registry = std::thread::spawn(move || registry).join().unwrap();
    let mut tree = registry.load_tree(xml).unwrap();
    let (status, n) = std::thread::spawn(move || {
        let mut n = 0;
        let s = [tree.tick(&mut n), tree.tick(&mut n), tree.tick(&mut n)];
        (s, n)
    })
    .join()
    .unwrap();
    assert_eq!(status, [Status::Success, Status::Success, Status::Failure]);
    assert_eq!(n, 2);
}
