"""Behavior trees from BT.CPP XML with Python leaves: ports, blackboard objects, halts,
exceptions; and every trace BehaviorTree.CPP itself recorded (bt-core's conformance
fixture, which `.ci/run` rechecks against behaviortreepy) replayed with Python leaves."""

import json

import numpy as np
import pytest

import pushing
from conftest import REPO

FIXTURE = REPO / "bt-core" / "tests" / "fixtures" / "btcpp_conformance.json"


def doc(body):
    return f'<root BTCPP_format="4"><BehaviorTree ID="Main">{body}</BehaviorTree></root>'


def test_ports_carry_script_values_and_python_objects():
    xml = doc('<Sequence><Script code="n := 2"/><Double x="{n}" y="{m}"/>'
              '<MakeArray size="{m}" out="{arr}"/><Sum values="{arr}" total="{s}"/></Sequence>')
    tree = pushing.BehaviorTree(
        xml,
        actions={
            "Double": lambda p: ("SUCCESS", {"y": 2 * p["x"]}),
            "MakeArray": lambda p: ("SUCCESS", {"out": np.arange(p["size"])}),
            "Sum": lambda p: ("SUCCESS", {"total": float(p["values"].sum())}),
        },
        ports={
            "Double": {"inputs": ["x"], "outputs": ["y"]},
            "MakeArray": {"inputs": ["size"], "outputs": ["out"]},
            "Sum": {"inputs": ["values"], "outputs": ["total"]},
        },
    )
    assert tree.tick() == "SUCCESS"
    assert tree["m"] == 4 and tree["s"] == 6.0
    assert isinstance(tree["arr"], np.ndarray)
    tree["n"] = 5
    assert tree.tick() == "SUCCESS" and tree["n"] == 2  # the script set it again
    with pytest.raises(KeyError):
        tree["missing"]


def test_a_running_action_is_halted_when_its_guard_fails():
    calls = []
    door = {"open": True}

    class Walk:
        def on_start(self, p):
            calls.append("start")
            return "RUNNING"

        def on_running(self, p):
            calls.append("running")
            return "RUNNING"

        def on_halted(self):
            calls.append("halted")

    tree = pushing.BehaviorTree(
        doc('<ReactiveSequence><DoorOpen/><Walk/></ReactiveSequence>'),
        conditions={"DoorOpen": lambda p: door["open"]},
        actions={"Walk": Walk()},
    )
    assert tree.tick() == "RUNNING" and tree.tick() == "RUNNING"
    door["open"] = False
    assert tree.tick() == "FAILURE"
    assert calls == ["start", "running", "halted"]


def test_an_exception_in_a_leaf_fails_it_and_is_raised_with_its_cause():
    def broken(p):
        raise ZeroDivisionError("no")

    tree = pushing.BehaviorTree(doc('<Fallback><Broken/><AlwaysSuccess/></Fallback>'),
                                actions={"Broken": broken})
    with pytest.raises(pushing.LeafError) as e:
        tree.tick()
    assert isinstance(e.value.__cause__, ZeroDivisionError)
    assert "Broken" in str(e.value)


def test_bad_trees_and_bad_returns_are_typed_errors():
    with pytest.raises(pushing.TreeError):
        pushing.BehaviorTree(doc('<Sequence><Unknown/></Sequence>'))
    with pytest.raises(pushing.TreeError):
        pushing.BehaviorTree("<root>")
    with pytest.raises(pushing.TreeError):
        pushing.BehaviorTree(doc('<Leaf undeclared="1"/>'), actions={"Leaf": lambda p: "SUCCESS"})
    tree = pushing.BehaviorTree(doc('<Leaf/>'), actions={"Leaf": lambda p: "MAYBE"})
    with pytest.raises(pushing.LeafError):
        tree.tick()
    tree = pushing.BehaviorTree(doc('<Leaf/>'), actions={"Leaf": lambda p: ("SUCCESS", {"x": 1})})
    with pytest.raises(pushing.LeafError, match="output port"):
        tree.tick()


def btcpp_text(value):
    """A blackboard value as BT.CPP's `get_string` prints it."""
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, float):
        return f"{value:.6f}"
    return str(value)


def replay(case):
    trace = {}
    tick = [0]

    def status(script):
        return {"S": "SUCCESS", "F": "FAILURE", "R": "RUNNING"}[script[tick[0] % len(script)]]

    conditions, actions = {}, {}
    for leaf in case["leaves"]:
        name, script = leaf["id"], leaf["script"]
        if leaf["kind"] == "condition":
            def cond(p, name=name, script=script):
                trace["ticked"].append(name)
                return status(script) == "SUCCESS"
            conditions[name] = cond
        else:
            class Act:
                def __init__(self, name, script):
                    self.name, self.script = name, script

                def on_start(self, p):
                    trace["started"].append(self.name)
                    trace["ticked"].append(self.name)
                    return status(self.script)

                def on_running(self, p):
                    trace["ticked"].append(self.name)
                    return status(self.script)

                def on_halted(self):
                    trace["halted"].append(self.name)
            actions[name] = Act(name, script)
    tree = pushing.BehaviorTree(case["xml"], conditions=conditions, actions=actions)
    variables = case.get("variables", [])
    for v in variables:
        tree[v] = 0
    if variables:
        tree["m"] = "0"
    ticks = []
    for t, expected in enumerate(case["ticks"]):
        tick[0] = t
        trace.clear()
        trace.update(ticked=[], started=[], halted=[])
        if expected.get("halt"):
            tree.halt()
            trace["halt"] = True
        else:
            trace["root"] = tree.tick()
        if variables:
            trace["blackboard"] = {v: btcpp_text(tree[v]) for v in variables + ["m"]}
        ticks.append(dict(trace))
    return ticks


def test_python_leaves_tick_as_behaviortree_cpp_recorded_them():
    cases = json.loads(FIXTURE.read_text())["cases"]
    assert len(cases) >= 600
    for case in cases:
        assert replay(case) == case["ticks"], case["name"]
