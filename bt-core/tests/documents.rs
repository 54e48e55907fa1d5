//! BT.CPP documents as people write them: several trees, `<include>`, unnamed trees,
//! raw `&&`, and Nav2-style trees with ports, remapping and SubTrees.

use bt_core::{
    nav2, Action, Blackboard, Error, Port, PortMap, Registry, Status, Value, VirtualClock,
};
use std::time::Duration;

fn registry() -> Registry<Blackboard> {
    let mut r = Registry::new();
    r.with_blackboard()
        .register_action_fn("Done", |_: &mut Blackboard| Status::Success)
        .register_action_fn("Fail", |_: &mut Blackboard| Status::Failure);
    r
}

#[test]
fn a_tree_is_chosen_by_id_or_main_tree_to_execute() {
    let xml = r#"<root BTCPP_format="4">
      <BehaviorTree ID="A"><Done/></BehaviorTree>
      <BehaviorTree ID="B"><Fail/></BehaviorTree>
    </root>"#;
    let r = registry();
    let e = r.load(xml).err().unwrap();
    assert!(e.to_string().contains("A, B"), "{e}");
    let mut bb = Blackboard::new();
    let mut b = bt_core::Tree::new(r.load_id(xml, "B").unwrap()).unwrap();
    assert_eq!(b.tick(&mut bb), Status::Failure);
    assert!(r.load_id(xml, "C").is_err());
    let main = xml.replace(
        "<root BTCPP_format=\"4\">",
        "<root BTCPP_format=\"4\" main_tree_to_execute=\"B\">",
    );
    assert_eq!(r.load_tree(&main).unwrap().tick(&mut bb), Status::Failure);
    // A single tree needs no ID.
    let unnamed = r#"<root BTCPP_format="4"><BehaviorTree><Done/></BehaviorTree></root>"#;
    assert_eq!(r.load_tree(unnamed).unwrap().tick(&mut bb), Status::Success);
}

#[test]
fn raw_ampersands_load_as_bt_cpp_reads_them() {
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="M"><Sequence>
        <Script code="a := 1; b := 2"/>
        <ScriptCondition code="a == 1 && b == 2"/>
    </Sequence></BehaviorTree></root>"#;
    let mut bb = Blackboard::new();
    assert_eq!(
        registry().load_tree(xml).unwrap().tick(&mut bb),
        Status::Success
    );
}

#[test]
fn includes_are_read_relative_to_the_including_file() {
    let dir = std::env::temp_dir().join(format!("bt-core-include-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(
        dir.join("main.xml"),
        r#"<root BTCPP_format="4" main_tree_to_execute="Main">
          <include path="sub/recovery.xml"/>
          <BehaviorTree ID="Main"><Fallback><Fail/><SubTree ID="Recover"/></Fallback></BehaviorTree>
        </root>"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("sub/recovery.xml"),
        r#"<root BTCPP_format="4"><include path="../main.xml"/>
          <BehaviorTree ID="Recover"><Done/></BehaviorTree></root>"#,
    )
    .unwrap();
    let r = registry();
    let mut tree = bt_core::Tree::new(r.load_file(dir.join("main.xml"), None).unwrap()).unwrap();
    assert_eq!(tree.tick(&mut Blackboard::new()), Status::Success);
    // From text, an include cannot be resolved: a typed error, not a silent drop.
    let text = std::fs::read_to_string(dir.join("main.xml")).unwrap();
    assert!(matches!(r.load(&text), Err(Error::InvalidXml { .. })));
    std::fs::write(
        dir.join("broken.xml"),
        r#"<root><include path="missing.xml"/></root>"#,
    )
    .unwrap();
    assert!(r.load_file(dir.join("broken.xml"), None).is_err());
    let _ = std::fs::remove_dir_all(dir);
}

/// BT.CPP's `registerBehaviorTreeFromText` more than once (what BT.CPP 4.10's examples
/// t06 and t11 need): SubTrees resolve across the registered documents, from a later load
/// too, and a repeated ID is refused with its place, leaving the registry as it was.
#[test]
fn several_documents_register_and_resolve_across_each_other() {
    let mut r = registry();
    r.register_trees(
        r#"<root BTCPP_format="4">
  <BehaviorTree ID="Recover"><Done/></BehaviorTree>
</root>"#,
    )
    .unwrap();
    r.register_trees(
        r#"<root BTCPP_format="4" main_tree_to_execute="Mission">
  <BehaviorTree ID="Mission"><Fallback><Fail/><SubTree ID="Recover"/></Fallback></BehaviorTree>
  <BehaviorTree ID="Idle"><Fail/></BehaviorTree>
</root>"#,
    )
    .unwrap();
    assert_eq!(r.registered_trees(), ["Idle", "Mission", "Recover"]);
    let mut bb = Blackboard::new();
    let mut mission = bt_core::Tree::new(r.load_registered("Mission").unwrap()).unwrap();
    assert_eq!(mission.tick(&mut bb), Status::Success);
    // A later document's only tree is its main one, and may use the registered ones.
    let text = r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><SubTree ID="Mission"/></BehaviorTree></root>"#;
    assert_eq!(r.load_tree(text).unwrap().tick(&mut bb), Status::Success);
    // A repeated ID: refused, with the line it is on; the registry is unchanged.
    let e = r
        .register_trees("<root BTCPP_format=\"4\">\n  <BehaviorTree ID=\"Idle\"><Done/></BehaviorTree>\n</root>")
        .err()
        .unwrap();
    match e {
        Error::InvalidXml { line, message, .. } => {
            assert!(
                message.contains("two BehaviorTrees with ID \"Idle\""),
                "{message}"
            );
            assert!(line >= 2, "{line}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(r.registered_trees(), ["Idle", "Mission", "Recover"]);
    assert!(r.load_registered("Nowhere").is_err());
    assert!(registry().load_registered("Mission").is_err());
    // A text cannot include; a malformed one is refused.
    assert!(r
        .register_trees(r#"<root BTCPP_format="4"><include path="x.xml"/></root>"#)
        .is_err());
    assert!(r.register_trees("<root><BehaviorTree").is_err());
}

/// Files a user names are read through a limit: devices and FIFOs are refused without
/// being read (`/dev/zero` reports a length of 0 and never ends; opening a FIFO blocks),
/// a text past `MAX_XML_BYTES` is refused before it is parsed, and an include root holds.
#[test]
fn special_files_long_texts_and_includes_outside_the_root_are_refused() {
    let r = registry();
    let message = |e: Error| e.to_string();
    #[cfg(unix)]
    for dev in ["/dev/zero", "/dev/urandom"] {
        let e = message(r.load_file(dev, None).err().unwrap());
        assert!(e.contains("not a regular file"), "{dev}: {e}");
    }
    let dir = std::env::temp_dir().join(format!("bt-core-bounded-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("inside")).unwrap();
    #[cfg(unix)]
    {
        let fifo = dir.join("fifo.xml");
        if std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .is_ok_and(|s| s.success())
        {
            let e = message(r.load_file(&fifo, None).err().unwrap());
            assert!(e.contains("not a regular file"), "{e}");
        }
    }
    let e = message(r.load_file(&dir, None).err().unwrap());
    assert!(e.contains("directory"), "{e}");
    let long = format!(
        r#"<root BTCPP_format="4"><BehaviorTree ID="M"><Done name="{}"/></BehaviorTree></root>"#,
        "x".repeat(bt_core::xml::MAX_XML_BYTES)
    );
    assert!(message(r.load(&long).err().unwrap()).contains("more than"));
    std::fs::write(dir.join("long.xml"), &long).unwrap();
    assert!(
        message(r.load_file(dir.join("long.xml"), None).err().unwrap()).contains("longer than")
    );
    std::fs::write(
        dir.join("inside/main.xml"),
        r#"<root BTCPP_format="4"><include path="../outside.xml"/>
          <BehaviorTree ID="M"><SubTree ID="O"/></BehaviorTree></root>"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("outside.xml"),
        r#"<root BTCPP_format="4"><BehaviorTree ID="O"><Done/></BehaviorTree></root>"#,
    )
    .unwrap();
    assert!(r.load_file(dir.join("inside/main.xml"), Some("M")).is_ok());
    let mut confined = registry();
    confined.include_root(dir.join("inside"));
    let e = message(
        confined
            .load_file(dir.join("inside/main.xml"), Some("M"))
            .err()
            .unwrap(),
    );
    assert!(e.contains("outside the include root"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}

/// Nav2's leaves, as a robot stack would register them: ports read and written on the
/// blackboard.
struct ComputePath(PortMap);

impl Action<Blackboard> for ComputePath {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        let Ok(Some(goal)) = self.0.get::<f64>(bb, "goal") else {
            return Status::Failure;
        };
        let planner: String = self
            .0
            .get(bb, "planner_id")
            .ok()
            .flatten()
            .unwrap_or_default();
        let _ = self
            .0
            .set_value(bb, "path", Value::Str(format!("{planner}:0->{goal}")));
        Status::Success
    }
    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        self.on_start(bb)
    }
}

struct FollowPath(PortMap);

impl Action<Blackboard> for FollowPath {
    fn on_start(&mut self, bb: &mut Blackboard) -> Status {
        self.on_running(bb)
    }
    fn on_running(&mut self, bb: &mut Blackboard) -> Status {
        let Ok(Some(path)) = self.0.get::<String>(bb, "path") else {
            return Status::Failure;
        };
        let n = match bb.value("followed") {
            Some(Value::Int(n)) => n + 1,
            _ => 1,
        };
        bb.set_value("followed", Value::Int(n)).unwrap();
        bb.set_value("last_path", Value::Str(path)).unwrap();
        if n >= 25 {
            Status::Success
        } else {
            Status::Running
        }
    }
}

#[test]
fn a_nav2_style_tree_with_ports_remapping_and_subtrees_runs() {
    // In the style of Nav2's navigate_to_pose_w_replanning_and_recovery.xml: the goal
    // reaches the planner through a SubTree's remapping, the path back through an output.
    let xml = r#"<root BTCPP_format="4" main_tree_to_execute="NavigateToPose">
  <BehaviorTree ID="NavigateToPose">
    <RecoveryNode number_of_retries="6" name="NavigateRecovery">
      <PipelineSequence name="NavigateWithReplanning">
        <RateController hz="1.0">
          <SubTree ID="PlanToGoal" target="{goal}" route="{path}" planner="GridBased"/>
        </RateController>
        <FollowPath path="{path}" controller_id="FollowPath"/>
      </PipelineSequence>
      <RoundRobin name="RecoveryActions">
        <ClearEntirely/>
        <Wait wait_duration="5"/>
      </RoundRobin>
    </RecoveryNode>
  </BehaviorTree>
  <BehaviorTree ID="PlanToGoal">
    <ComputePathToPose goal="{target}" path="{route}" planner_id="{planner}"
                       _onSuccess="@plans := @plans + 1"/>
  </BehaviorTree>
</root>"#;
    let mut r = registry();
    nav2::register(&mut r);
    r.register_action_with_ports(
        "ComputePathToPose",
        &[
            Port::input::<f64>("goal"),
            Port::output("path"),
            Port::input::<String>("planner_id"),
        ],
        ComputePath,
    )
    .register_action_with_ports(
        "FollowPath",
        &[Port::input_any("path"), Port::input_any("controller_id")],
        FollowPath,
    )
    .register_action_fn("ClearEntirely", |_: &mut Blackboard| Status::Success)
    .register_condition_with_ports(
        "Wait",
        &[Port::input::<f64>("wait_duration")],
        |bb: &Blackboard, p: &PortMap| {
            p.get::<f64>(bb, "wait_duration").ok().flatten() == Some(5.0)
        },
    );
    let clock = VirtualClock::new();
    let mut tree = r.load_tree(xml).unwrap().with_clock(clock.clone());
    let mut bb = Blackboard::new();
    bb.set_value("goal", Value::Double(3.5)).unwrap();
    bb.set_value("plans", Value::Int(0)).unwrap();
    let mut status = Status::Running;
    for _ in 0..100 {
        status = tree.tick(&mut bb);
        clock.advance(Duration::from_millis(100));
        if status != Status::Running {
            break;
        }
    }
    assert_eq!(status, Status::Success, "{:?}", bb.last_error());
    // The path came back through the remapping; replanned at 1 Hz while following.
    assert_eq!(
        bb.value("path"),
        Some(Value::Str("GridBased:0->3.5".into()))
    );
    assert_eq!(
        bb.value("last_path"),
        Some(Value::Str("GridBased:0->3.5".into()))
    );
    assert_eq!(
        bb.value("plans"),
        Some(Value::Int(3)),
        "at 0 s, 1 s and 2 s"
    );
    // The subtree's own names stayed in its scope.
    assert!(!bb.contains("target") && !bb.contains("route"));
}

#[test]
fn port_errors_are_typed_and_placed() {
    let mut r = registry();
    r.register_action_with_ports(
        "ComputePathToPose",
        &[
            Port::input::<f64>("goal"),
            Port::output("path"),
            Port::input::<String>("planner_id"),
        ],
        ComputePath,
    );
    let e = r
        .load("<root BTCPP_format=\"4\"><BehaviorTree ID=\"M\">\n  <ComputePathToPose goal=\"{g}\" speed=\"2\"/></BehaviorTree></root>")
        .err()
        .unwrap();
    assert!(
        matches!(e, Error::BadAttribute { ref attribute, line: 2, column: 3, .. } if attribute == "speed"),
        "{e:?}"
    );
    let e = r
        .load("<root><BehaviorTree ID=\"M\"><Script code=\"a := 5 % 2\"/></BehaviorTree></root>")
        .err()
        .unwrap();
    assert!(
        matches!(e, Error::BadAttribute { ref attribute, .. } if attribute == "code"),
        "{e:?}"
    );
    let e = r
        .load("<root><BehaviorTree ID=\"M\"><Done _skipIf=\"a ==\"/></BehaviorTree></root>")
        .err()
        .unwrap();
    assert!(
        matches!(e, Error::BadAttribute { ref attribute, .. } if attribute == "_skipIf"),
        "{e:?}"
    );
    // A script that fails at run time fails its node and says why.
    let mut tree = r
        .load_tree("<root><BehaviorTree ID=\"M\"><Script code=\"x = 1\"/></BehaviorTree></root>")
        .unwrap();
    let mut bb = Blackboard::new();
    assert_eq!(tree.tick(&mut bb), Status::Failure);
    assert!(
        bb.last_error().unwrap().contains("'x'"),
        "{:?}",
        bb.last_error()
    );
}
