"""The planner from a scenario dict, a settings file and a ROS map; its plans."""

import numpy as np
import pytest

import pushing
from conftest import REPO, SCENARIOS


def test_the_corridor_plans_from_its_scenario_dict(corridor_dict):
    scenario = pushing.Scenario(corridor_dict)
    plan = scenario.planner().plan(scenario.object, scenario.target)
    assert len(plan) >= 1 and plan.length > 2.0
    first = plan.actions[0].reference
    assert first.shape[1] == 6
    # The reference starts at the object and the last action ends near the target.
    assert np.hypot(*(first[0, 1:3] - scenario.object[:2])) < 0.05
    last = plan.actions[-1].reference
    assert np.hypot(*(last[-1, 1:3] - np.array(scenario.target))) < 0.05
    assert np.all(np.diff(first[:, 0]) > 0)
    path = plan.object_path
    assert path.shape[1] == 2 and len(path) >= 2


def test_the_same_seed_gives_the_same_plan(corridor_path):
    a = pushing.Scenario(corridor_path).planner().plan((-0.35, -0.5, 0.0), (1.9, 1.0))
    b = pushing.Scenario(str(corridor_path)).planner().plan((-0.35, -0.5, 0.0), (1.9, 1.0))
    assert len(a) == len(b)
    for x, y in zip(a.actions, b.actions):
        assert np.array_equal(x.reference, y.reference)


def test_planner_settings_from_a_file_and_a_dict(tmp_path):
    world = pushing.CollisionWorld.authors_arena()
    settings = tmp_path / "planner.yaml"
    settings.write_text("seed: 5\n")
    a = pushing.Planner(world, settings=settings).plan((-0.35, -0.5, 0.0), (1.9, 1.0))
    b = pushing.Planner(world, settings={"seed": 5}).plan((-0.35, -0.5, 0.0), (1.9, 1.0))
    assert np.array_equal(a.actions[0].reference, b.actions[0].reference)
    with pytest.raises(pushing.ConfigError, match="no_such_setting"):
        pushing.Planner(world, settings={"no_such_setting": 1})
    (tmp_path / "bad.yaml").write_text("seed: [\n")
    with pytest.raises(pushing.ConfigError):
        pushing.Planner(world, settings=tmp_path / "bad.yaml")


def test_the_depot_plans_from_its_ros_map():
    scenario = pushing.Scenario(SCENARIOS / "depot.json")
    planner = scenario.planner()
    plan = planner.plan(scenario.object, scenario.target)
    assert plan.length > 5.0
    world = pushing.CollisionWorld.from_ros_map(REPO / "examples" / "maps" / "depot.yaml")
    assert len(world) == len(planner.world)


def test_a_target_in_an_obstacle_is_refused_with_its_kind():
    planner = pushing.Planner(pushing.CollisionWorld.authors_arena())
    with pytest.raises(pushing.PlannerError) as e:
        planner.check_target((0.75, -0.5))  # inside the lower block
    assert e.value.kind.startswith("Planner.TargetInvalid")
    with pytest.raises(pushing.PlannerError) as e:
        planner.plan((-0.35, -0.5, 0.0), (0.75, -0.5))
    assert not isinstance(e.value, pushing.NoPlanError) or e.value.kind.startswith("Planner.NoPlan")


def test_an_unreachable_target_is_a_no_plan_error():
    # A target boxed in by four walls: the search ends, bounded, with NoPlan.
    walls = [
        [[0.9, 0.9], [1.5, 0.9], [1.5, 0.95], [0.9, 0.95]],
        [[0.9, 1.45], [1.5, 1.45], [1.5, 1.5], [0.9, 1.5]],
        [[0.9, 0.9], [0.95, 0.9], [0.95, 1.5], [0.9, 1.5]],
        [[1.45, 0.9], [1.5, 0.9], [1.5, 1.5], [1.45, 1.5]],
    ]
    world = pushing.CollisionWorld((-1.0, -1.0, 2.5, 2.5), walls)
    with pytest.raises(pushing.NoPlanError) as e:
        pushing.Planner(world).plan((0.0, 0.0, 0.0), (1.2, 1.2))
    assert e.value.kind.startswith("Planner.NoPlan")


def test_a_box_turned_in_a_narrow_corridor_is_planned_with_a_sliding_turn():
    scenario = pushing.Scenario(SCENARIOS / "narrow_turn.json")
    plan = scenario.planner().plan(scenario.object, scenario.target)
    motions = [a.motion for a in plan.actions]
    assert motions[-1] == "sliding_turn" and set(motions[:-1]) == {"sticking"}
    turn = plan.actions[-1].reference
    # The turn's commands curve at its 0.15 m radius.
    assert np.allclose(turn[:-1, 5] / turn[:-1, 4], 1 / 0.15)
    assert "motion=sliding_turn" in repr(plan.actions[-1])
