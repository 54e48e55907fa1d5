"""One MPC solve and its prediction; the quasi-static plant."""

import numpy as np
import pytest

import pushing


@pytest.fixture
def corridor_plan(corridor_path):
    planner = pushing.Scenario(corridor_path).planner()
    return planner, planner.plan((-0.35, -0.5, 0.0), (1.9, 1.0))


def test_the_mpc_steers_back_to_its_reference(corridor_plan):
    planner, plan = corridor_plan
    action = plan.actions[0]
    mpc = planner.mpc(action.contact)
    state = action.reference[0, 1:4] + np.array([0.0, 0.0, 0.0])
    on = mpc.solve(state, action, 0)
    n = mpc.horizon
    assert on.prediction.shape == (n + 1, 3) and on.inputs.shape == (n, 2)
    assert on.status in ("Solved", "AlmostSolved", "LastIterate")
    v, omega = on.command
    assert 0.0 < v <= 0.22
    # 2 cm to the reference's left (its heading + 90°): it turns right, relative to on it.
    heading = action.reference[0, 3]
    left = state + np.array([-0.02 * np.sin(heading), 0.02 * np.cos(heading), 0.0])
    mpc.reset()
    off = mpc.solve(left, action, 0)
    assert off.command[1] < omega
    # Its prediction ends nearer the reference than it starts.
    gap = np.hypot(*(off.prediction[:, :2] - off.reference[:, :2]).T)
    assert gap[-1] < gap[0]


def test_a_plant_push_moves_the_box_forward_and_a_nan_command_is_refused():
    plant = pushing.Plant(0.09, robot=(-0.2, 0.0, 0.0), object=(0.0, 0.0, 0.0))
    start = plant.object.copy()
    outcome = None
    for _ in range(40):
        outcome = plant.step(0.1, 0.05, 0.0)
    assert outcome["pushing"]
    assert plant.object[0] > start[0] + 0.05
    assert abs(plant.object[1]) < 0.02
    assert plant.time == pytest.approx(4.0)
    with pytest.raises(pushing.PushingError):
        plant.step(0.1, float("nan"), 0.0)
    with pytest.raises(pushing.ConfigError):
        pushing.Plant(0.09, (-0.2, 0.0, 0.0), (0.0, 0.0, 0.0), params={"mu_ground": "much"})
    with pytest.raises(pushing.PushingError):
        pushing.Plant(0.09, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))  # overlapping
