//! The pushing task's behavior trees as data: BehaviorTree.CPP v4 XML
//! (`trees/pushing.xml`, the only spelling of the trees), loaded through bt-core's
//! [`Registry`] with the coordinator's conditions and actions registered under their
//! element IDs. A user changes the behaviour by editing a copy of the file (in a text
//! editor or in Groot2) and naming it in [`CoordinatorConfig::tree_file`](crate::CoordinatorConfig::tree_file).
//!
//! ```text
//! PaperTask: ManipulationTask (reactive fallback)
//! ├── ObjectAtTarget?
//! └── Manipulate (reactive sequence)
//!     ├── PlanIsFeasible (reactive fallback): ReferenceFeasible?, ComputePlan!
//!     ├── RobotInContact (reactive fallback)
//!     │   ├── ProperContact?
//!     │   └── RepositionRobot (sequence)
//!     │       ├── RobotIsFree (reactive fallback): FarFromObject?, MoveAway!
//!     │       ├── AlignWithSide!
//!     │       └── MoveInContact!
//!     └── PushAlongTrajectory!
//!
//! RecoveringTask: the same, with PlanIsFeasible's ComputePlan! replaced by
//!     RecoverPlan (fallback)
//!     ├── RetryPlan (RetryUntilSuccessful, 3 attempts): ComputePlan!
//!     └── EscapePush!
//! ```

use crate::blackboard::Blackboard;
use crate::leaves::{self, names, ports, ComputePlan, Move, Push};
use bt_core::{Error, Node, PortMap, Registry};

/// The trees as shipped: `PaperTask` (the paper's Fig. 6 exactly: any failure ends the
/// task) and `RecoveringTask` (the default, `main_tree_to_execute`: planning retried,
/// then an escape push sought, before the task fails).
pub const PUSHING_TREES: &str = include_str!("../trees/pushing.xml");

/// The ID of the paper's Fig. 6 in [`PUSHING_TREES`].
pub const PAPER_TASK: &str = "PaperTask";

/// The ID of the recovering tree in [`PUSHING_TREES`] (the coordinator's default).
pub const RECOVERING_TASK: &str = "RecoveringTask";

fn far_from_object(bb: &Blackboard, _: &[push_mechanics::Pose2]) -> bool {
    bb.far_from_object()
}

/// A [`Registry`] of the coordinator's leaves under their element IDs (the paper's names
/// without `?` and `!`): the conditions `ObjectAtTarget`, `ReferenceFeasible`,
/// `ProperContact`, `FarFromObject`, the actions `ComputePlan`, `EscapePush`, `MoveAway`,
/// `AlignWithSide`, `MoveInContact`, `PushAlongTrajectory`; BT.CPP's built-ins and
/// Nav2's control nodes ([`bt_core::nav2::register`]) may be used around them.
///
/// ```
/// use push_coordinator::{tree_registry, PUSHING_TREES};
/// // A tree that plans until the object is at its target, nothing else.
/// let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="JustPlan">
///   <ReactiveFallback><ObjectAtTarget/><ComputePlan/></ReactiveFallback>
/// </BehaviorTree></root>"#;
/// assert!(tree_registry().load(xml).is_ok());
/// // An unknown leaf is a typed error that names it and where it is.
/// let err = tree_registry().load(&xml.replace("ComputePlan", "Plan")).err().unwrap();
/// assert_eq!(err.to_string(), "unknown node 'Plan' at 2:38: register it in the Registry");
/// assert!(tree_registry().load(PUSHING_TREES).is_ok());
/// ```
pub fn tree_registry() -> Registry<Blackboard> {
    let mut r = Registry::new();
    bt_core::nav2::register(&mut r);
    let id = |name: &str| name.trim_end_matches(['?', '!']).to_string();
    let plan_in = [ports::plan_input()];
    let plan_out = [ports::plan_output()];
    let moves = |name: &'static str, goals: leaves::Goals, done: leaves::Done| {
        move |ports: PortMap| Move::new(name, goals, done, Some(ports))
    };
    r.register_condition(id(names::OBJECT_AT_TARGET), Blackboard::at_target)
        .register_condition_with_ports(
            id(names::REFERENCE_FEASIBLE),
            &plan_in,
            Blackboard::reference_feasible,
        )
        .register_condition_with_ports(
            id(names::PROPER_CONTACT),
            &plan_in,
            Blackboard::proper_contact,
        )
        .register_condition(id(names::FAR_FROM_OBJECT), Blackboard::far_from_object)
        .register_action_with_ports(id(names::COMPUTE_PLAN), &plan_out, |ports| {
            ComputePlan::new(false, ports)
        })
        .register_action_with_ports(id(names::ESCAPE_PUSH), &plan_out, |ports| {
            ComputePlan::new(true, ports)
        })
        .register_action(id(names::MOVE_AWAY), || {
            Move::new(
                names::MOVE_AWAY,
                leaves::move_away_goals,
                far_from_object,
                None,
            )
        })
        .register_action_with_ports(
            id(names::ALIGN_WITH_SIDE),
            &plan_in,
            moves(
                names::ALIGN_WITH_SIDE,
                leaves::align_goals,
                leaves::align_done,
            ),
        )
        .register_action_with_ports(
            id(names::MOVE_IN_CONTACT),
            &plan_in,
            moves(
                names::MOVE_IN_CONTACT,
                leaves::contact_goals,
                leaves::contact_done,
            ),
        )
        .register_action_with_ports(id(names::PUSH), &plan_in, |ports| Push { ports });
    r
}

/// The paper's Fig. 6 exactly ([`PAPER_TASK`] of [`PUSHING_TREES`]): a failed plan fails
/// the task.
///
/// ```
/// let tree = bt_core::Tree::new(push_coordinator::paper_tree()?)?;
/// assert!(tree.render_structure().contains("RepositionRobot"));
/// # Ok::<(), bt_core::Error>(())
/// ```
pub fn paper_tree() -> Result<Node<Blackboard>, Error> {
    tree_registry().load_id(PUSHING_TREES, PAPER_TASK)
}

/// Fig. 6 with a recovery in place of the paper's lone ComputePlan! ([`RECOVERING_TASK`]
/// of [`PUSHING_TREES`], the coordinator's default), in the manner of Nav2's
/// `RecoveryNode`: planning is retried (each attempt from the object's pose of that
/// moment, the RRT* guide, when chosen, reseeded), then a plan that starts with an escape
/// push is sought; only then does the task fail, with the last reasons.
///
/// ```
/// let tree = bt_core::Tree::new(push_coordinator::recovery_tree()?)?;
/// assert!(tree.render_structure().contains("EscapePush!"));
/// # Ok::<(), bt_core::Error>(())
/// ```
pub fn recovery_tree() -> Result<Node<Blackboard>, Error> {
    tree_registry().load_id(PUSHING_TREES, RECOVERING_TASK)
}

/// The tree the settings ask for: the user's `tree_file`, else the shipped
/// `RecoveringTask` (with `recovery`) or `PaperTask`.
pub(crate) fn for_config(config: &crate::CoordinatorConfig) -> Result<Node<Blackboard>, Error> {
    match &config.tree_file {
        Some(path) => tree_registry().load_file(path, None),
        None if config.recovery => recovery_tree(),
        None => paper_tree(),
    }
}
