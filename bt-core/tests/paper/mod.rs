// The paper's tree (Fig. 6) over a context of plain flags; shared by tests and benches.
#![allow(dead_code)]

use bt_core::{Node, Status, Tree};

/// What the leaves of the paper's tree read and do.
#[derive(Debug, Clone)]
pub struct PaperCtx {
    pub at_target: bool,
    pub feasible: bool,
    pub plan: Status,
    pub contact: bool,
    pub far: bool,
    pub move_away: Status,
    pub align: Status,
    pub move_in: Status,
    pub push: Status,
}

impl PaperCtx {
    /// Pushing: not at target, plan feasible, in contact, push running.
    pub fn pushing() -> Self {
        PaperCtx {
            at_target: false,
            feasible: true,
            plan: Status::Success,
            contact: true,
            far: true,
            move_away: Status::Running,
            align: Status::Running,
            move_in: Status::Running,
            push: Status::Running,
        }
    }
}

/// Fig. 6: reactive Fallbacks, the reactive Manipulate sequence, Reposition with memory.
pub fn paper_tree() -> Node<PaperCtx> {
    Node::reactive_fallback(
        "ManipulationTask",
        vec![
            Node::condition("ObjectAtTarget?", |c: &PaperCtx| c.at_target),
            Node::reactive_sequence(
                "Manipulate",
                vec![
                    Node::reactive_fallback(
                        "PlanIsFeasible",
                        vec![
                            Node::condition("ReferenceFeasible?", |c: &PaperCtx| c.feasible),
                            Node::action_fn("ComputePlan!", |c: &mut PaperCtx| c.plan),
                        ],
                    ),
                    Node::reactive_fallback(
                        "RobotInContact",
                        vec![
                            Node::condition("ProperContact?", |c: &PaperCtx| c.contact),
                            Node::sequence_with_memory(
                                "RepositionRobot",
                                vec![
                                    Node::reactive_fallback(
                                        "RobotIsFree",
                                        vec![
                                            Node::condition("FarFromObject?", |c: &PaperCtx| c.far),
                                            Node::action_fn("MoveAway!", |c: &mut PaperCtx| {
                                                c.move_away
                                            }),
                                        ],
                                    ),
                                    Node::action_fn("AlignWithSide!", |c: &mut PaperCtx| c.align),
                                    Node::action_fn("MoveInContact!", |c: &mut PaperCtx| c.move_in),
                                ],
                            ),
                        ],
                    ),
                    Node::action_fn("PushAlongTrajectory!", |c: &mut PaperCtx| c.push),
                ],
            ),
        ],
    )
}

pub fn built() -> Tree<PaperCtx> {
    match Tree::new(paper_tree()) {
        Ok(t) => t,
        Err(e) => panic!("paper tree builds: {e}"),
    }
}

/// The paper tree's leaves, for loading its BT.CPP XML (BT.CPP's semantics).
#[cfg(feature = "xml")]
pub fn registry() -> bt_core::Registry<PaperCtx> {
    let mut r = bt_core::Registry::new();
    r.register_condition("ObjectAtTarget", |c: &PaperCtx| c.at_target)
        .register_condition("ReferenceFeasible", |c: &PaperCtx| c.feasible)
        .register_condition("ProperContact", |c: &PaperCtx| c.contact)
        .register_condition("FarFromObject", |c: &PaperCtx| c.far)
        .register_action_fn("ComputePlan", |c: &mut PaperCtx| c.plan)
        .register_action_fn("MoveAway", |c: &mut PaperCtx| c.move_away)
        .register_action_fn("AlignWithSide", |c: &mut PaperCtx| c.align)
        .register_action_fn("MoveInContact", |c: &mut PaperCtx| c.move_in)
        .register_action_fn("PushAlongTrajectory", |c: &mut PaperCtx| c.push);
    r
}
