//! What a caller may look at while the task runs: the tree, the plan, the models, poses.

use super::Coordinator;
use crate::blackboard::{Blackboard, Mode};
use crate::SafetyCause;
use bt_core::{Status, Tree};
use push_mechanics::{ConvexPolygon, Pose2, ReferenceTrajectory, SideContact};
use push_mpc::{LtvMpc, MpcSolution};
use push_planner::{CollisionWorld, FeasibilityChecker, ManipulationPlan, Planner};
use std::time::Duration;

impl Coordinator {
    /// The tree (for rendering and inspection).
    pub fn tree(&self) -> &Tree<Blackboard> {
        &self.tree
    }
    /// The current plan.
    pub fn plan(&self) -> Option<&ManipulationPlan> {
        self.bb.plan.as_deref()
    }
    /// Its version (0: none yet).
    pub fn plan_version(&self) -> u32 {
        self.bb.plan_version
    }
    /// The collision world built from the obstacles.
    pub fn world(&self) -> &CollisionWorld {
        &self.bb.world
    }
    /// The planner (with the pushing radius and the repositioning model in use).
    pub fn planner(&self) -> &Planner {
        &self.bb.planner
    }
    /// The contact model of each side (`None`: not pushable), shared by every consumer.
    pub fn contacts(&self) -> &[Option<SideContact>] {
        &self.bb.contacts
    }
    /// Alg. 1 for each contact the planner may push with, in the order of
    /// [`Planner::contact_modes`].
    pub fn checkers(&self) -> &[FeasibilityChecker] {
        &self.bb.checkers
    }
    /// The MPC for each contact, in the order of [`Planner::contact_modes`].
    pub fn controllers(&self) -> &[LtvMpc] {
        &self.bb.mpc
    }
    /// The latest MPC solution, if any.
    pub fn mpc_solution(&self) -> Option<&MpcSolution> {
        self.bb.solution.as_ref().map(|s| &s.1)
    }
    /// The task time at which the latest MPC solution was computed, if any.
    pub fn mpc_solution_time(&self) -> Option<Duration> {
        self.bb.solution.as_ref().map(|s| s.0)
    }
    /// The obstacles' version as last read ([`Obstacles::version`](crate::Obstacles::version)).
    pub fn obstacles_version(&self) -> u64 {
        self.obstacles_version
    }
    /// The last poses read (world frame): robot, object.
    pub fn poses(&self) -> (Pose2, Pose2) {
        (self.bb.robot, self.bb.object)
    }
    /// `Some` once the task succeeded or failed.
    pub fn finished(&self) -> Option<Status> {
        self.finished
    }
    /// Whether the current contact is proper (for logs).
    pub fn in_proper_contact(&self) -> bool {
        self.bb.in_proper_contact()
    }
    /// The current plan's action index.
    pub fn action(&self) -> usize {
        self.bb.action
    }
    /// While pushing: the current action's reference and the sample the MPC tracks now.
    pub fn pushing_progress(&self) -> Option<(&ReferenceTrajectory, usize)> {
        if self.bb.mode != Mode::Push {
            return None;
        }
        Some((self.bb.reference()?, self.bb.tracked_index()?))
    }
    /// The obstacle source's current obstacles (the world follows them by version).
    pub fn obstacles(&self) -> Vec<ConvexPolygon> {
        self.obstacles.obstacles()
    }
    /// The leaf that last ran.
    pub fn active(&self) -> &'static str {
        self.active
    }
    /// The cause of the safety stop in force, if any.
    pub fn safety_fault(&self) -> Option<&SafetyCause> {
        self.fault.as_ref()
    }
    /// The task time (see [`Coordinator::step`]).
    pub fn task_time(&self) -> Duration {
        self.bb.now
    }

    /// The blackboard, for the leaves' unit tests.
    #[cfg(test)]
    pub(crate) fn blackboard_mut(&mut self) -> &mut Blackboard {
        &mut self.bb
    }
}
