"""The coordinator on a robot stack written in Python: a plant-backed robot, motion capture
and a map, all Python objects; faults in them are safety stops that resume."""

import json

import numpy as np

import pushing


class Stack:
    """Robot, localization and obstacles over a `pushing.Plant` (the Python side owns the
    simulation: the coordinator only sees these three objects)."""

    def __init__(self, scenario):
        self.obstacles_list = [np.array(o) for o in scenario["obstacles"]]
        self.bounds_ = tuple(scenario["bounds"])
        o, r = scenario["object"], scenario["robot"]
        self.plant = pushing.Plant(0.09, (r["x"], r["y"], r["theta"]), (o["x"], o["y"], o["theta"]))
        for ob in self.obstacles_list:
            self.plant.add_obstacle(ob)
        self.command = (0.0, 0.0)
        self.fail_sends = 0
        self.sent = 0

    # Robot
    def send_velocity(self, v, omega):
        if self.fail_sends > 0:
            self.fail_sends -= 1
            raise ConnectionError("base unreachable")
        self.command = (v, omega)
        self.sent += 1

    def stop(self):
        self.command = (0.0, 0.0)

    # Localization
    def robot_pose(self):
        return self.plant.time, self.plant.robot

    def object_pose(self):
        return self.plant.time, self.plant.object

    # Obstacles
    def obstacles(self):
        return self.obstacles_list

    def bounds(self):
        return self.bounds_


def drive(coordinator, stack, t=0.0, limit=300.0):
    """Steps the coordinator and the plant every 0.1 s from `t` until the task ends."""
    events = []
    while t < limit and coordinator.finished is None:
        report = coordinator.step(t)
        events += report.events
        stack.plant.step(0.1, *stack.command)
        t = round(t + 0.1, 10)
    return events


def test_a_python_robot_stack_pushes_the_box_through_the_corridor(corridor_path):
    spec = json.loads(corridor_path.read_text())
    stack = Stack(spec)
    coordinator = pushing.Coordinator(stack, stack, stack, target=(1.9, 1.0))
    drive(coordinator, stack)
    assert coordinator.finished == "SUCCESS"
    # ObjectAtTarget?'s default tolerance (docs/SETTINGS.md, target_tolerance).
    assert np.hypot(*(stack.plant.object[:2] - np.array([1.9, 1.0]))) <= 0.10
    assert coordinator.plan is not None and stack.sent > 100


def test_a_failing_base_is_a_safety_stop_then_a_resume(corridor_path):
    spec = json.loads(corridor_path.read_text())
    stack = Stack(spec)
    coordinator = pushing.Scenario(corridor_path).coordinator(stack, stack, stack)
    for k in range(30):
        coordinator.step(k * 0.1)
        stack.plant.step(0.1, *stack.command)
    stack.fail_sends = 3
    events = drive(coordinator, stack, t=3.0)
    kinds = [e["event"] for e in events]
    stop = kinds.index("safety_stop")
    assert "ConnectionError: base unreachable" in json.dumps(events[stop])
    assert "resumed" in kinds[stop:]
    assert coordinator.finished == "SUCCESS"


def test_lost_poses_stop_the_robot_until_they_return(corridor_path):
    spec = json.loads(corridor_path.read_text())
    stack = Stack(spec)
    coordinator = pushing.Coordinator(stack, stack, stack, target=(1.9, 1.0))
    for k in range(20):
        coordinator.step(k * 0.1)
        stack.plant.step(0.1, *stack.command)
    real = stack.object_pose
    stack.object_pose = lambda: None  # the marker is occluded
    report = coordinator.step(2.0)
    assert report.stopped and coordinator.safety_fault
    stack.object_pose = real
    events = drive(coordinator, stack, t=2.1)
    assert "resumed" in [e["event"] for e in events]
    assert coordinator.finished == "SUCCESS"


def test_a_bad_time_and_bad_settings_are_refused(corridor_path):
    spec = json.loads(corridor_path.read_text())
    stack = Stack(spec)
    coordinator = pushing.Coordinator(stack, stack, stack, target=(1.9, 1.0))
    for bad in (float("nan"), -1.0, float("inf")):
        try:
            coordinator.step(bad)
        except pushing.InvalidInputError:
            pass
        else:
            raise AssertionError(f"step({bad}) was accepted")
    try:
        pushing.Coordinator(stack, stack, stack, target=(1.9, 1.0), settings={"tick_period": "-5 ms"})
    except pushing.ConfigError:
        pass
    else:
        raise AssertionError("a negative tick period was accepted")
