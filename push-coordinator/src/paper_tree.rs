//! The tree of the paper's Fig. 6, written down once, and the same tree with a recovery
//! branch where the paper plans once.

use crate::blackboard::Blackboard;
use crate::leaves::{self, names, ComputePlan, Done, Goals, Move, Push};
use bt_core::Node;

fn mv(name: &'static str, goals: Goals, done: Done) -> Node<Blackboard> {
    Node::action(name, Move::new(name, goals, done))
}

fn far_from_object(bb: &Blackboard, _: &[push_mechanics::Pose2]) -> bool {
    bb.far_from_object()
}

/// The tree of the paper's Fig. 6 over the coordinator's [`Blackboard`], exactly (the
/// coordinator's tree with `recovery: false`): a failed plan fails the task.
///
/// ```text
/// ManipulationTask (reactive fallback)
/// ├── ObjectAtTarget?
/// └── Manipulate (reactive sequence)
///     ├── PlanIsFeasible (reactive fallback): ReferenceFeasible?, ComputePlan!
///     ├── RobotInContact (reactive fallback)
///     │   ├── ProperContact?
///     │   └── RepositionRobot (sequence with memory)
///     │       ├── RobotIsFree (reactive fallback): FarFromObject?, MoveAway!
///     │       ├── AlignWithSide!
///     │       └── MoveInContact!
///     └── PushAlongTrajectory!
/// ```
pub fn paper_tree() -> Node<Blackboard> {
    manipulation_task(Node::action(names::COMPUTE_PLAN, ComputePlan::default()))
}

/// Fig. 6 with a recovery branch in place of the paper's lone ComputePlan! (the
/// coordinator's default tree), in the manner of Nav2's `RecoveryNode`: planning is retried
/// `plan_attempts` times (each attempt from the object's pose of that moment, the RRT*
/// guide, when chosen, reseeded), then a plan that starts with an escape push is sought; only then does the
/// task fail, with the last reasons.
///
/// ```text
/// PlanIsFeasible (reactive fallback)
/// ├── ReferenceFeasible?
/// └── RecoverPlan (fallback with memory)
///     ├── RetryPlan (retry, plan_attempts): ComputePlan!
///     └── EscapePush!
/// ```
///
/// ```
/// let tree = bt_core::Tree::new(push_coordinator::recovery_tree(3)).unwrap();
/// assert!(tree.render_structure().contains("EscapePush!"));
/// ```
pub fn recovery_tree(plan_attempts: u32) -> Node<Blackboard> {
    manipulation_task(Node::fallback_with_memory(
        "RecoverPlan",
        vec![
            Node::retry(
                "RetryPlan",
                plan_attempts.max(1),
                Node::action(names::COMPUTE_PLAN, ComputePlan::default()),
            ),
            Node::action(names::ESCAPE_PUSH, ComputePlan::escape()),
        ],
    ))
}

/// Fig. 6 with `plan` where ComputePlan! stands.
fn manipulation_task(plan: Node<Blackboard>) -> Node<Blackboard> {
    Node::reactive_fallback(
        "ManipulationTask",
        vec![
            Node::condition(names::OBJECT_AT_TARGET, Blackboard::at_target),
            Node::reactive_sequence(
                "Manipulate",
                vec![
                    Node::reactive_fallback(
                        "PlanIsFeasible",
                        vec![
                            Node::condition(
                                names::REFERENCE_FEASIBLE,
                                Blackboard::reference_feasible,
                            ),
                            plan,
                        ],
                    ),
                    Node::reactive_fallback(
                        "RobotInContact",
                        vec![
                            Node::condition(names::PROPER_CONTACT, Blackboard::proper_contact),
                            Node::sequence_with_memory(
                                "RepositionRobot",
                                vec![
                                    Node::reactive_fallback(
                                        "RobotIsFree",
                                        vec![
                                            Node::condition(
                                                names::FAR_FROM_OBJECT,
                                                Blackboard::far_from_object,
                                            ),
                                            mv(
                                                names::MOVE_AWAY,
                                                leaves::move_away_goals,
                                                far_from_object,
                                            ),
                                        ],
                                    ),
                                    mv(
                                        names::ALIGN_WITH_SIDE,
                                        leaves::align_goals,
                                        leaves::align_done,
                                    ),
                                    mv(
                                        names::MOVE_IN_CONTACT,
                                        leaves::contact_goals,
                                        leaves::contact_done,
                                    ),
                                ],
                            ),
                        ],
                    ),
                    Node::action(names::PUSH, Push),
                ],
            ),
        ],
    )
}
