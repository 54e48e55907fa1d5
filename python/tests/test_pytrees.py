"""The paper's tree built in py_trees from pushing's behaviours drives the coordinator
exactly as the built-in tree does."""

import json

import pytest

py_trees = pytest.importorskip("py_trees")

import pushing  # noqa: E402
from pushing import pytrees  # noqa: E402


def paper_scenario(corridor_dict):
    spec = dict(corridor_dict)
    spec["coordinator"] = {"recovery": False}  # the built-in tree is then the paper's Fig. 6
    return pushing.Scenario(spec)


def run(sim, step, limit=3000):
    trace = []
    for k in range(limit):
        report = step(k * 0.1)
        trace.append((report.status, report.command, report.stopped, [e["event"] for e in report.events]))
        if report.status in ("SUCCESS", "FAILURE"):
            break
        sim.advance(0.1)
    return trace, sim.true_poses


def test_the_paper_tree_in_py_trees_runs_the_task_as_the_built_in_tree(corridor_dict):
    scenario = paper_scenario(corridor_dict)
    sim, coordinator = scenario.build()
    native, native_end = run(sim, coordinator.step)
    sim, coordinator = scenario.build()
    driver = pytrees.PyTreesCoordinator(coordinator, pytrees.paper_tree())
    ours, ours_end = run(sim, driver.step)
    assert native[-1][0] == "SUCCESS"
    assert ours == native  # every step's status, command, stop and events
    assert json.dumps([list(p) for p in ours_end]) == json.dumps([list(p) for p in native_end])


def test_a_custom_py_trees_behaviour_sits_beside_the_papers(corridor_dict):
    """A user's own behaviour in the tree: it runs every tick, before the paper's task."""
    ticks = []

    class Count(py_trees.behaviour.Behaviour):
        def update(self):
            ticks.append(1)
            return py_trees.common.Status.SUCCESS

    root = py_trees.composites.Sequence("WithCount", memory=False, children=[Count("Count"), pytrees.paper_tree()])
    sim, coordinator = paper_scenario(corridor_dict).build()
    driver = pytrees.PyTreesCoordinator(coordinator, root)
    trace, _ = run(sim, driver.step)
    assert trace[-1][0] == "SUCCESS"
    assert len(ticks) == sum(1 for t in trace if t[0] is not None)


def test_a_behaviour_ticked_outside_a_step_and_a_raising_tree_are_errors(corridor_dict):
    with pytest.raises(RuntimeError):
        pytrees.ObjectAtTarget().update()
    sim, coordinator = paper_scenario(corridor_dict).build()

    def broken(leaves):
        leaves.tick("ObjectAtTarget?")
        raise ValueError("tree bug")

    with pytest.raises(pushing.LeafError) as e:
        coordinator.step_with(0.0, broken)
    assert isinstance(e.value.__cause__, ValueError)
    assert coordinator.finished == "FAILURE"
    sim, coordinator = paper_scenario(corridor_dict).build()
    with pytest.raises(pushing.LeafError):
        coordinator.step_with(0.0, lambda leaves: leaves.tick("NoSuchLeaf?"))
    kept = []
    sim, coordinator = paper_scenario(corridor_dict).build()
    coordinator.step_with(0.0, lambda leaves: kept.append(leaves) or "RUNNING")
    with pytest.raises(pushing.TreeError):
        kept[0].tick("ObjectAtTarget?")  # after its tick


def test_reading_the_coordinator_during_its_tick_is_an_error_not_a_deadlock(corridor_dict):
    sim, coordinator = paper_scenario(corridor_dict).build()

    def peek(leaves):
        coordinator.plan_version
        return "RUNNING"

    with pytest.raises(pushing.LeafError) as e:
        coordinator.step_with(0.0, peek)
    assert isinstance(e.value.__cause__, pushing.TreeError)
