"""Object pushing coordinated by a behavior tree, from Rust.

Everything the Rust crates do, from Python: Dubins paths, Alg. 1 (the Dubins feasibility
check), the two-layer planner, one LTV-MPC solve and its prediction, the quasi-static
plant, SimWorld episodes, the coordinator driving a robot stack written in Python, and
behavior trees loaded from BehaviorTree.CPP XML with Python leaves. Poses are
``(x, y, theta)`` in the world frame (metres, radians in (-pi, pi]); pose lists are
``(n, 3)`` numpy arrays. Errors are ``PushingError`` subclasses whose ``kind`` names the
Rust error's variant path. ``pushing.pytrees`` (with py_trees installed) has the paper's
conditions and actions as py_trees behaviours.

>>> import pushing
>>> plan = pushing.Scenario("corridor.json").planner().plan((-0.35, -0.5, 0.0), (1.9, 1.0))  # doctest: +SKIP
"""

from ._pushing import (
    BehaviorTree,
    CollisionWorld,
    ConfigError,
    Coordinator,
    DubinsPath,
    Episode,
    Feasibility,
    FeasibilityChecker,
    HardwareError,
    InvalidInputError,
    LeafError,
    Leaves,
    ManipulationPlan,
    Mpc,
    MpcError,
    MpcSolution,
    NoPlanError,
    Planner,
    PlannerError,
    Plant,
    PushAction,
    PushingError,
    RecordError,
    Scenario,
    SimWorld,
    StepReport,
    TreeError,
    __version__,
)

__all__ = [
    "BehaviorTree",
    "CollisionWorld",
    "ConfigError",
    "Coordinator",
    "DubinsPath",
    "Episode",
    "Feasibility",
    "FeasibilityChecker",
    "HardwareError",
    "InvalidInputError",
    "LeafError",
    "Leaves",
    "ManipulationPlan",
    "Mpc",
    "MpcError",
    "MpcSolution",
    "NoPlanError",
    "Planner",
    "PlannerError",
    "Plant",
    "PushAction",
    "PushingError",
    "RecordError",
    "Scenario",
    "SimWorld",
    "StepReport",
    "TreeError",
    "__version__",
]
