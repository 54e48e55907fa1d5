"""The paper's conditions and actions as py_trees behaviours.

Build the paper's tree (or any other) in py_trees from these behaviours, and let
``PyTreesCoordinator`` tick it inside the coordinator's step: each behaviour ticks the
coordinator's own leaf on its blackboard, so a py_trees tree drives the same robot, MPC and
safety stops as the built-in one. The composites carry the paper's semantics as py_trees
spells them (``Selector(memory=False)`` is its reactive Fallback, ``Sequence(memory=True)``
its Sequence with memory).

>>> import py_trees, pushing
>>> from pushing import pytrees
>>> sim, coordinator = pushing.Scenario("corridor.json").build()  # doctest: +SKIP
>>> driver = pytrees.PyTreesCoordinator(coordinator, pytrees.paper_tree())  # doctest: +SKIP
>>> report = driver.step(0.0)  # doctest: +SKIP
"""

import py_trees
from py_trees.common import Status

from ._pushing import Leaves

__all__ = [
    "AlignWithSide",
    "ComputePlan",
    "EscapePush",
    "FarFromObject",
    "MoveAway",
    "MoveInContact",
    "ObjectAtTarget",
    "PaperLeaf",
    "PushAlongTrajectory",
    "PyTreesCoordinator",
    "ProperContact",
    "ReferenceFeasible",
    "paper_tree",
]

# The coordinator's leaves during the tick under way (set by PyTreesCoordinator.step).
_leaves = None


class PaperLeaf(py_trees.behaviour.Behaviour):
    """A behaviour that ticks one of the coordinator's leaves (its ``leaf``, the paper's
    name); preempted while running (``terminate(INVALID)``), it halts the leaf."""

    leaf = ""

    def __init__(self, name=None):
        super().__init__(name or self.leaf)

    def update(self):
        if _leaves is None:
            raise RuntimeError(f"{self.name}: ticked outside PyTreesCoordinator.step")
        return Status[_leaves.tick(self.leaf)]

    def terminate(self, new_status):
        if new_status == Status.INVALID and self.status == Status.RUNNING and _leaves is not None:
            _leaves.halt(self.leaf)


def _leaf(class_name, paper_name, doc):
    return type(class_name, (PaperLeaf,), {"leaf": paper_name, "__doc__": doc})


ObjectAtTarget = _leaf("ObjectAtTarget", "ObjectAtTarget?", "The object is at the target (condition).")
ReferenceFeasible = _leaf("ReferenceFeasible", "ReferenceFeasible?", "The plan's reference is still reachable: Alg. 1 or the MPC's prediction (condition).")
ComputePlan = _leaf("ComputePlan", "ComputePlan!", "Plans from the object's pose (action).")
EscapePush = _leaf("EscapePush", "EscapePush!", "Plans starting with an escape push (action; the recovery tree's last resort).")
ProperContact = _leaf("ProperContact", "ProperContact?", "The robot is in full-side contact with the plan's side (condition).")
FarFromObject = _leaf("FarFromObject", "FarFromObject?", "The robot is clear of the object (condition).")
MoveAway = _leaf("MoveAway", "MoveAway!", "Backs the robot away from the object (action).")
AlignWithSide = _leaf("AlignWithSide", "AlignWithSide!", "Drives to the pose in front of the plan's side (action).")
MoveInContact = _leaf("MoveInContact", "MoveInContact!", "Moves into contact with the side (action).")
PushAlongTrajectory = _leaf("PushAlongTrajectory", "PushAlongTrajectory!", "Pushes along the reference with the MPC (action).")


def paper_tree():
    """The paper's Fig. 6 in py_trees (the coordinator's ``PaperTask``)."""
    reposition = py_trees.composites.Sequence("RepositionRobot", memory=True, children=[
        py_trees.composites.Selector("RobotIsFree", memory=False, children=[FarFromObject(), MoveAway()]),
        AlignWithSide(),
        MoveInContact(),
    ])
    manipulate = py_trees.composites.Sequence("Manipulate", memory=False, children=[
        py_trees.composites.Selector("PlanIsFeasible", memory=False, children=[ReferenceFeasible(), ComputePlan()]),
        py_trees.composites.Selector("RobotInContact", memory=False, children=[ProperContact(), reposition]),
        PushAlongTrajectory(),
    ])
    return py_trees.composites.Selector("ManipulationTask", memory=False, children=[ObjectAtTarget(), manipulate])


class PyTreesCoordinator:
    """Drives a ``pushing.Coordinator`` with a py_trees tree: ``step(now)`` does what the
    coordinator's ``step`` does, ticking ``root`` (a behaviour, or a
    ``py_trees.trees.BehaviourTree``) when a tick is due."""

    def __init__(self, coordinator, root):
        self.coordinator = coordinator
        self.tree = root if isinstance(root, py_trees.trees.BehaviourTree) else py_trees.trees.BehaviourTree(root)

    def _tick(self, leaves):
        global _leaves
        _leaves = leaves
        try:
            self.tree.tick()
        finally:
            _leaves = None
        return self.tree.root.status.name

    def step(self, now):
        """One step at ``now`` (s); returns the ``StepReport``."""
        return self.coordinator.step_with(now, self._tick)


assert all(cls.leaf in Leaves.names() for cls in (
    ObjectAtTarget, ReferenceFeasible, ComputePlan, EscapePush, ProperContact, FarFromObject,
    MoveAway, AlignWithSide, MoveInContact, PushAlongTrajectory,
))
