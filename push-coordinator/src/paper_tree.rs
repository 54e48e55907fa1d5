//! The tree of the paper's Fig. 6, written down once.

use crate::blackboard::Blackboard;
use crate::leaves::{self, names, ComputePlan, Done, Goals, Move, Push};
use bt_core::Node;

fn mv(name: &'static str, goals: Goals, done: Done) -> Node<Blackboard> {
    Node::action(name, Move::new(name, goals, done))
}

fn far_from_object(bb: &Blackboard, _: &[push_mechanics::Pose2]) -> bool {
    bb.far_from_object()
}

/// The tree of the paper's Fig. 6 over the coordinator's [`Blackboard`]:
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
                            Node::action(names::COMPUTE_PLAN, ComputePlan::default()),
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
