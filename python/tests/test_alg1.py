"""Alg. 1 from Python: the extension's verdicts are those of the pure-Python Alg. 1
(bench/alg1_pure.py) on the same windows, feasible and infeasible ones."""

import sys
from pathlib import Path

import numpy as np
import pytest

import pushing

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
import alg1_pure  # noqa: E402


def windows(seed=1, count=60):
    """Object poses near the corridor plan's reference: the windows both check."""
    world = pushing.CollisionWorld.authors_arena()
    planner = pushing.Planner(world)
    action = planner.plan((-0.35, -0.5, 0.0), (1.9, 1.0)).actions[0]
    rng = np.random.default_rng(seed)
    reference = action.reference
    picks = rng.integers(0, len(reference), count)
    objects = reference[picks, 1:4] + rng.normal(0.0, [0.08, 0.08, 0.4], (count, 3))
    return world, planner, action, objects


def pure_inputs(checker, world, reference):
    return dict(
        states=[tuple(r) for r in reference[:, 1:4]],
        goals=[tuple(g) for g in checker.robot_goals(reference)],
        footprint=[[tuple(v) for v in part] for part in checker.footprint],
        obstacles=[[tuple(v) for v in o] for o in world.obstacles],
        bounds=world.bounds,
        rho=checker.radius,
        step=checker.settings["sampling"]["step"],
        lookahead=checker.settings["lookahead"],
    )


def pure_check(checker, inputs, obj):
    robot = tuple(checker.robot_pose(obj))
    return alg1_pure.check(robot, tuple(checker.pushing_state(robot)), **inputs)


def test_alg1_agrees_with_the_pure_python_alg1_on_every_window():
    world, planner, action, objects = windows()
    checker = planner.feasibility_checker(action.contact)
    inputs = pure_inputs(checker, world, action.reference)
    verdicts = []
    for obj in objects:
        try:
            ours = checker.check(action, obj)
        except pushing.InvalidInputError:
            continue
        assert pure_check(checker, inputs, obj) == ours.index, obj
        verdicts.append(ours.feasible)
    # Both kinds of window were judged.
    assert any(verdicts) and not all(verdicts)


def test_the_worst_case_examines_every_sample_and_finds_none():
    world = pushing.CollisionWorld.authors_arena()
    checker = pushing.Planner(world).feasibility_checker(2)
    reference = beyond_the_lower_block()
    verdict = checker.check(reference, (-0.35, -0.5, 0.0))
    assert not verdict and verdict.examined == 200 and verdict.reason == "EveryPathCollides"
    inputs = pure_inputs(checker, world, reference)
    assert pure_check(checker, inputs, (-0.35, -0.5, 0.0)) is None


def beyond_the_lower_block(n=200):
    """A straight reference beyond the arena's lower block (the Rust bench's worst case)."""
    reference = np.zeros((n, 6))
    reference[:, 0] = np.arange(n) * 0.1
    reference[:, 1] = 1.45 + 0.005 * np.arange(n)
    reference[:, 2] = -0.6
    reference[:, 4] = 0.05
    return reference


def test_a_bad_reference_array_is_refused():
    checker = pushing.Planner(pushing.CollisionWorld.authors_arena()).feasibility_checker(0)
    with pytest.raises(pushing.InvalidInputError):
        checker.check(np.zeros((5, 3)), (0.0, 0.0, 0.0))
    bad = beyond_the_lower_block()
    bad[3, 0] = bad[2, 0]  # time must increase
    with pytest.raises(pushing.PushingError):
        checker.check(bad, (0.0, 0.0, 0.0))
    with pytest.raises(pushing.InvalidInputError):
        pushing.Planner(pushing.CollisionWorld.authors_arena()).feasibility_checker(99)
