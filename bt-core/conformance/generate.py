#!/usr/bin/env python3
"""Record py_trees 2.6 ticking scripted trees, as fixtures for bt-core's conformance test.

Regenerate with one command from the repository root:

    python3 bt-core/conformance/generate.py

`--check` regenerates in memory and fails if the committed fixtures differ (CI runs it).

It installs nothing itself: it needs `pip install py-trees==2.6.0` (see .ci/run).
Each case is a tree (JSON, see `build`) whose leaves return scripted statuses by tick
number (`script[t % len(script)]`, t = 0, 1, ...), ticked TICKS times with a virtual
clock at 0.2 s per tick (for Timeout). Per tick we record the root's status, the leaves
ticked in order, the leaves whose initialise() ran (an action's on_start), and the
leaves halted, i.e. stopped with INVALID while RUNNING. A tick may instead be a halt of
the whole tree (`root.stop(INVALID)`).
"""

import json
import os
import random
import sys

import py_trees
from py_trees import common, composites, decorators

assert py_trees.version.__version__ == "2.6.0", f"need py_trees 2.6.0, found {py_trees.version.__version__}"

SEED = 20261213
CASES = 400
TICKS = 30
TICK_PERIOD = 0.2
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures", "py_trees_conformance.json")

STATUS = {"S": common.Status.SUCCESS, "F": common.Status.FAILURE, "R": common.Status.RUNNING}
NAME = {common.Status.SUCCESS: "SUCCESS", common.Status.FAILURE: "FAILURE", common.Status.RUNNING: "RUNNING"}


class World:
    """The shared tick counter, virtual time and per-tick record."""

    def __init__(self):
        self.tick = 0
        self.record = None

    def now(self):
        return self.tick * TICK_PERIOD


WORLD = World()
# Timeout reads time.monotonic(); give it the virtual clock.
decorators.time.monotonic = WORLD.now


class Scripted(py_trees.behaviour.Behaviour):
    def __init__(self, name, script):
        super().__init__(name)
        self.script = script

    def initialise(self):
        WORLD.record["started"].append(self.name)

    def update(self):
        WORLD.record["ticked"].append(self.name)
        return STATUS[self.script[WORLD.tick % len(self.script)]]

    def terminate(self, new_status):
        if new_status == common.Status.INVALID and self.status == common.Status.RUNNING:
            WORLD.record["halted"].append(self.name)


def build(spec):
    t = spec["type"]
    kids = [build(c) for c in spec.get("children", [])]
    name = spec["name"]
    if t in ("action", "condition"):
        return Scripted(name, spec["script"])
    if t == "sequence":
        return composites.Sequence(name, memory=spec["memory"], children=kids)
    if t == "fallback":
        return composites.Selector(name, memory=spec["memory"], children=kids)
    if t == "parallel":
        policy = {
            "success_on_all": common.ParallelPolicy.SuccessOnAll(synchronise=False),
            "success_on_all_synchronised": common.ParallelPolicy.SuccessOnAll(synchronise=True),
            "success_on_one": common.ParallelPolicy.SuccessOnOne(),
        }[spec["policy"]]
        return composites.Parallel(name, policy=policy, children=kids)
    child = kids[0]
    if t == "inverter":
        return decorators.Inverter(name, child)
    if t == "force_success":
        return decorators.FailureIsSuccess(name, child)
    if t == "force_failure":
        return decorators.SuccessIsFailure(name, child)
    if t == "repeat":
        return decorators.Repeat(name, child, num_success=spec["n"])
    if t == "retry":
        return decorators.Retry(name, child, num_failures=spec["n"])
    if t == "timeout":
        return decorators.Timeout(name, child, duration=spec["seconds"])
    if t == "run_once":
        return decorators.OneShot(name, child, policy=common.OneShotPolicy.ON_COMPLETION)
    if t == "guard":
        script = spec["script"]
        return decorators.EternalGuard(name, child, condition=lambda: script[WORLD.tick % len(script)] == "T")
    raise ValueError(t)


def run(spec, halts):
    root = build(spec)
    WORLD.tick = 0
    ticks = []
    for t in range(TICKS):
        WORLD.tick = t
        WORLD.record = {"ticked": [], "started": [], "halted": []}
        if t in halts:
            root.stop(common.Status.INVALID)
            WORLD.record["halt"] = True
        else:
            root.tick_once()
            WORLD.record["root"] = NAME[root.status]
        ticks.append(WORLD.record)
    return ticks


class Gen:
    def __init__(self, rng):
        self.rng = rng
        self.counter = 0

    def name(self, prefix):
        self.counter += 1
        return f"{prefix}{self.counter}"

    def script(self, alphabet, max_len=5):
        return [self.rng.choice(alphabet) for _ in range(self.rng.randint(1, max_len))]

    def leaf(self):
        if self.rng.random() < 0.35:
            return {"type": "condition", "name": self.name("C"), "script": self.script("SF")}
        return {"type": "action", "name": self.name("A"), "script": self.script("SFRRR")}

    def node(self, depth):
        r = self.rng.random()
        if depth >= 4 or (depth > 0 and r < 0.35):
            return self.leaf()
        if depth > 0 and r < 0.55:
            kind = self.rng.choice(
                ["inverter", "inverter", "force_success", "force_failure", "repeat", "retry",
                 "timeout", "run_once", "guard"])
            spec = {"type": kind, "name": self.name("D"), "children": [self.node(depth + 1)]}
            if kind in ("repeat", "retry"):
                spec["n"] = self.rng.randint(1, 3)
            if kind == "timeout":
                spec["seconds"] = self.rng.choice([0.3, 0.5, 0.7, 1.1])
            if kind == "guard":
                spec["script"] = self.script("TTTF", 6)
            return spec
        kind = self.rng.choice(["sequence", "sequence", "fallback", "fallback", "parallel"])
        children = [self.node(depth + 1) for _ in range(self.rng.randint(1, 4))]
        spec = {"type": kind, "name": self.name(kind[0].upper()), "children": children}
        if kind == "parallel":
            spec["policy"] = self.rng.choice(["success_on_all", "success_on_all_synchronised", "success_on_one"])
        else:
            spec["memory"] = self.rng.random() < 0.5
        return spec


def paper_tree():
    """Fig. 6 with leaves scripted through a story: plan, reposition, push, contact lost, replan, done."""
    n = TICKS

    def story(*phases):
        out = []
        for letter, count in phases:
            out += [letter] * count
        return (out + [out[-1]] * n)[:n]

    def cond(name, *phases):
        return {"type": "condition", "name": name, "script": story(*phases)}

    def act(name, *phases):
        return {"type": "action", "name": name, "script": story(*phases)}

    return {
        "type": "fallback", "memory": False, "name": "ManipulationTask", "children": [
            cond("ObjectAtTarget?", ("F", 27), ("S", 3)),
            {"type": "sequence", "memory": False, "name": "Manipulate", "children": [
                {"type": "fallback", "memory": False, "name": "PlanFeasible", "children": [
                    cond("ReferenceFeasible?", ("F", 3), ("S", 16), ("F", 2), ("S", 9)),
                    act("ComputePlan!", ("R", 2), ("S", 1), ("R", 16), ("R", 1), ("S", 10)),
                ]},
                {"type": "fallback", "memory": False, "name": "Contact", "children": [
                    cond("ProperContact?", ("F", 9), ("S", 5), ("F", 4), ("S", 12)),
                    {"type": "sequence", "memory": True, "name": "RepositionRobot", "children": [
                        {"type": "fallback", "memory": False, "name": "Clearance", "children": [
                            cond("FarFromObject?", ("F", 4), ("S", 10), ("F", 1), ("S", 15)),
                            act("MoveAway!", ("R", 30)),
                        ]},
                        act("AlignWithSide!", ("R", 6), ("S", 1), ("R", 9), ("S", 14)),
                        act("MoveInContact!", ("R", 8), ("S", 1), ("R", 8), ("S", 13)),
                    ]},
                ]},
                act("PushAlongTrajectory!", ("R", 30)),
            ]},
        ],
    }


def main():
    rng = random.Random(SEED)
    cases = [{"name": "paper_fig6_story", "tree": paper_tree(), "ticks": run(paper_tree(), set())}]
    for i in range(CASES):
        gen = Gen(rng)
        spec = gen.node(0)
        halts = {rng.randint(5, TICKS - 5)} if rng.random() < 0.3 else set()
        cases.append({"name": f"random_{i}", "tree": spec, "ticks": run(spec, halts)})
    doc = {
        "generator": f"py_trees {py_trees.version.__version__}",
        "command": "python3 bt-core/conformance/generate.py",
        "seed": SEED,
        "tick_period_s": TICK_PERIOD,
        "cases": cases,
    }
    text = json.dumps(doc, separators=(",", ":")) + "\n"
    if "--check" in sys.argv:
        with open(OUT) as f:
            if f.read() != text:
                sys.exit(f"{os.path.relpath(OUT)} differs from what py_trees produces now: regenerate it")
        print(f"{os.path.relpath(OUT)} matches py_trees {py_trees.version.__version__}", file=sys.stderr)
        return
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        f.write(text)
    ticks = sum(len(c["ticks"]) for c in cases)
    halts = sum(len(t["halted"]) for c in cases for t in c["ticks"])
    print(f"wrote {len(cases)} cases, {ticks} ticks, {halts} leaf halts to {os.path.relpath(OUT)}", file=sys.stderr)


if __name__ == "__main__":
    main()
