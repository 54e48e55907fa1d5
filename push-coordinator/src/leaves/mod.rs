//! The paper's action leaves as small adapters: each reads the blackboard, calls a domain
//! function (the planner, the repositioning model, the contact model) and sets the mode the
//! control loop carries out. One file per leaf kind: a new leaf is a new file here and a
//! line in [`tree_registry`](crate::tree_registry).

mod compute_plan;
mod moves;
mod push;

pub(crate) use compute_plan::ComputePlan;
pub(crate) use moves::{
    align_done, align_goals, contact_done, contact_goals, move_away_goals, Done, Goals, Move,
};
pub(crate) use push::Push;

/// The leaves' ports: what flows between them through the blackboard.
pub mod ports {
    use bt_core::Port;

    /// The manipulation plan (`Arc<ManipulationPlan>`): ComputePlan! and EscapePush! write
    /// it; ReferenceFeasible? and ProperContact? judge it only while it is the plan under
    /// way; AlignWithSide!, MoveInContact! and PushAlongTrajectory! take it up when they
    /// start. Unsetting the entry (`<UnsetBlackboard key="plan"/>`) makes the tree replan.
    pub const PLAN: &str = "plan";
    /// Where the plan is, when a tree leaves the port out.
    pub const PLAN_ENTRY: &str = "{plan}";

    pub(crate) fn plan_output() -> Port {
        Port::output(PLAN)
            .with_default(PLAN_ENTRY)
            .describe("the manipulation plan found (Arc<ManipulationPlan>)")
    }

    pub(crate) fn plan_input() -> Port {
        Port::input_any(PLAN)
            .with_default(PLAN_ENTRY)
            .describe("the manipulation plan to judge or carry out (Arc<ManipulationPlan>)")
    }
}

/// The leaves' names, as in the paper's Fig. 6.
pub mod names {
    /// ObjectAtTarget?
    pub const OBJECT_AT_TARGET: &str = "ObjectAtTarget?";
    /// ReferenceFeasible?
    pub const REFERENCE_FEASIBLE: &str = "ReferenceFeasible?";
    /// ComputePlan!
    pub const COMPUTE_PLAN: &str = "ComputePlan!";
    /// ProperContact?
    pub const PROPER_CONTACT: &str = "ProperContact?";
    /// FarFromObject?
    pub const FAR_FROM_OBJECT: &str = "FarFromObject?";
    /// MoveAway!
    pub const MOVE_AWAY: &str = "MoveAway!";
    /// AlignWithSide!
    pub const ALIGN_WITH_SIDE: &str = "AlignWithSide!";
    /// MoveInContact!
    pub const MOVE_IN_CONTACT: &str = "MoveInContact!";
    /// PushAlongTrajectory!
    pub const PUSH: &str = "PushAlongTrajectory!";
    /// EscapePush! (not in the paper: the recovery tree's last resort when planning fails).
    pub const ESCAPE_PUSH: &str = "EscapePush!";
    /// Every leaf, in the tree's order.
    pub const ALL: [&str; 10] = [
        OBJECT_AT_TARGET,
        REFERENCE_FEASIBLE,
        COMPUTE_PLAN,
        ESCAPE_PUSH,
        PROPER_CONTACT,
        FAR_FROM_OBJECT,
        MOVE_AWAY,
        ALIGN_WITH_SIDE,
        MOVE_IN_CONTACT,
        PUSH,
    ];
}

#[cfg(test)]
mod tests;
