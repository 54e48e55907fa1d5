"""Dubins paths and the collision world; bad input raises typed errors."""

import math

import numpy as np
import pytest

import pushing


def test_a_straight_push_is_a_straight_path():
    p = pushing.DubinsPath.shortest((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), 0.47)
    assert p.word == "LSL"
    assert p.length == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(p.sample(0.5), [0.5, 0.0, 0.0], atol=1e-12)


def test_paths_end_at_their_goal_and_are_never_shorter_than_the_chord():
    rng = np.random.default_rng(7)
    for _ in range(200):
        a = rng.uniform([-2, -2, -math.pi], [2, 2, math.pi])
        b = rng.uniform([-2, -2, -math.pi], [2, 2, math.pi])
        p = pushing.DubinsPath.shortest(a, b, 0.47)
        end = p.sample(p.length)
        np.testing.assert_allclose(end[:2], b[:2], atol=1e-9)
        assert math.remainder(end[2] - b[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
        assert p.length >= math.hypot(*(b[:2] - a[:2])) - 1e-12
        samples = p.sample_every(0.1)
        assert samples.shape[1] == 4
        assert np.all(np.diff(samples[:, 0]) <= 0.1 + 1e-12)
        assert sum(p.segment_lengths) == pytest.approx(p.length)


@pytest.mark.parametrize(
    "start, rho",
    [((math.nan, 0.0, 0.0), 0.47), ((0.0, math.inf, 0.0), 0.47), ((0.0, 0.0, 0.0), -1.0), ((0.0, 0.0, 0.0), math.nan)],
)
def test_bad_poses_and_radii_are_typed_errors(start, rho):
    with pytest.raises(pushing.PushingError) as e:
        pushing.DubinsPath.shortest(start, (1.0, 0.0, 0.0), rho)
    assert e.value.kind  # the Rust variant path, e.g. "Planner.BadRadius"
    assert isinstance(e.value, (pushing.InvalidInputError, pushing.PlannerError))


def test_a_pose_must_be_three_numbers():
    with pytest.raises(pushing.InvalidInputError):
        pushing.DubinsPath.shortest((0.0, 0.0), (1.0, 0.0, 0.0), 0.47)
    with pytest.raises(pushing.InvalidInputError):
        pushing.DubinsPath.shortest("abc", (1.0, 0.0, 0.0), 0.47)


def test_a_world_from_arrays_answers_as_its_obstacles_say():
    block = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    world = pushing.CollisionWorld((-2.0, -2.0, 2.0, 2.0), [block])
    assert len(world) == 1
    assert not world.point_free(0.5, 0.5)
    assert world.point_free(-1.0, -1.0)
    assert world.point_clearance(-1.0, 0.5) == pytest.approx(1.0)
    np.testing.assert_allclose(sorted(map(tuple, world.obstacles[0])), sorted(map(tuple, block)))


def test_a_non_convex_or_degenerate_obstacle_is_refused():
    with pytest.raises(pushing.InvalidInputError) as e:
        pushing.CollisionWorld((-2.0, -2.0, 2.0, 2.0), [[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]])
    assert e.value.kind.startswith("Mechanics") or e.value.kind.startswith("Planner")
    with pytest.raises(pushing.PushingError):
        pushing.CollisionWorld((1.0, 1.0, -1.0, -1.0))


def test_a_ros_map_loads_as_a_world():
    from conftest import REPO

    world = pushing.CollisionWorld.from_ros_map(REPO / "examples" / "maps" / "depot.yaml")
    x0, y0, x1, y1 = world.bounds
    assert x1 - x0 > 10 and y1 - y0 > 10
    assert len(world) > 10
    with pytest.raises(pushing.PushingError):
        pushing.CollisionWorld.from_ros_map(REPO / "no-such-map.yaml")
