#!/usr/bin/env python3
"""Record BehaviorTree.CPP 4 ticking scripted XML trees, as fixtures for bt-core's
BT.CPP conformance test (`tests/btcpp_conformance.rs`).

Regenerate with one command from the repository root:

    python3 bt-core/conformance/generate_btcpp.py

`--check` regenerates in memory and fails if the committed fixtures differ (CI runs it).
It needs `pip install behaviortreepy==0.1.4` (BT.CPP 4 for Python; see .ci/run).

Each case is one BT.CPP 4 XML document (random trees over the built-ins whose behaviour
does not depend on wall time, some with SubTrees) whose leaves are scripted: leaf type
`A7` is a StatefulActionNode and `C3` a condition, returning `script[t % len(script)]` on
tick t = 0, 1, ... The tree is ticked TICKS times with `tickExactlyOnce()`; per tick we
record the root's status, the leaves ticked in order (an action's onStart or onRunning, a
condition's tick), the actions started (onStart) and halted (onHalted). A tick may
instead be `haltTree()`.

Left out, because BT.CPP runs them on wall-clock timers and a recorded trace would
depend on the machine: Delay, Sleep, and Timeout firing (Timeout appears with a
duration no trace reaches). Nav2's control nodes are not part of BT.CPP and
behaviortreepy cannot register custom control nodes: bt-core's unit tests pin them.
"""

import json
import os
import random
import sys

import behaviortreepy as bt

SEED = 20261215
CASES = 450
# Trees over the blackboard: scripts, pre- and post-conditions, Switch, SubTree remapping.
SCRIPTED_CASES = 200
VARIABLES = ("a", "b", "c")
# Switch reads its variable as text: a string entry of its own, set by SetBlackboard.
MODE = "m"
TICKS = 30
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures",
                   "btcpp_conformance.json")

STATUS = {"S": bt.NodeStatus.SUCCESS, "F": bt.NodeStatus.FAILURE, "R": bt.NodeStatus.RUNNING}


class Recorder:
    def __init__(self):
        self.tick = 0
        self.record = None

    def status(self, script):
        return STATUS[script[self.tick % len(script)]]


REC = Recorder()


def register_leaves(factory, leaves):
    for name, kind, script in leaves:
        if kind == "condition":
            def cond(node, name=name, script=script):
                REC.record["ticked"].append(name)
                return REC.status(script)
            factory.register_simple_condition(name, cond)
        else:
            def start(node, name=name, script=script):
                REC.record["started"].append(name)
                REC.record["ticked"].append(name)
                return REC.status(script)

            def running(node, name=name, script=script):
                REC.record["ticked"].append(name)
                return REC.status(script)

            def halted(node, name=name):
                REC.record["halted"].append(name)
            factory.register_simple_stateful_action(name, start, running, halted)


def run(xml, leaves, halts, variables=()):
    factory = bt.BehaviorTreeFactory()
    register_leaves(factory, leaves)
    # The variables exist, as ints, before the tree declares its ports on them.
    bb = bt.Blackboard.create()
    for v in variables:
        bb.set_int(v, 0)
    if variables:
        bb.set_string(MODE, "0")
    tree = factory.create_tree_from_text(xml, bb)
    ticks = []
    for t in range(TICKS):
        REC.tick = t
        REC.record = {"ticked": [], "started": [], "halted": []}
        if t in halts:
            tree.halt_tree()
            REC.record["halt"] = True
        else:
            REC.record["root"] = tree.tick_exactly_once().name
        if variables:
            REC.record["blackboard"] = {v: bb.get_string(v) for v in variables + (MODE,)}
        ticks.append(REC.record)
    # Destroying the tree halts it: not part of the trace.
    REC.record = {"ticked": [], "started": [], "halted": []}
    del tree
    return ticks


class Gen:
    """Random trees as XML, with their scripted leaves."""

    def __init__(self, rng):
        self.rng = rng
        self.counter = 0
        self.leaves = []
        self.subtrees = []

    def uid(self):
        self.counter += 1
        return self.counter

    def script(self, alphabet, max_len=5):
        return "".join(self.rng.choice(alphabet) for _ in range(self.rng.randint(1, max_len)))

    def leaf(self, indent):
        r = self.rng.random()
        if r < 0.05:
            return f'{indent}<{self.rng.choice(["AlwaysSuccess", "AlwaysFailure"])}/>\n'
        if r < 0.38:
            name = f"C{self.uid()}"
            self.leaves.append((name, "condition", self.script("SF")))
        else:
            name = f"A{self.uid()}"
            self.leaves.append((name, "action", self.script("SFRRR")))
        return f'{indent}<{name} name="{name}"/>\n'

    def node(self, depth, indent="    "):
        r = self.rng.random()
        if depth >= 4 or (depth > 0 and r < 0.33):
            return self.leaf(indent)
        if depth > 0 and depth < 3 and r < 0.38 and len(self.subtrees) < 2:
            k = len(self.subtrees)
            sid = f"Sub{k + 1}"
            self.subtrees.append(None)
            body = self.node(depth + 1, "    ")
            self.subtrees[k] = f'  <BehaviorTree ID="{sid}">\n{body}  </BehaviorTree>\n'
            return f'{indent}<SubTree ID="{sid}"/>\n'
        if depth > 0 and r < 0.58:
            kind, attrs = self.rng.choice([
                ("Inverter", ""), ("ForceSuccess", ""), ("ForceFailure", ""),
                ("Repeat", f' num_cycles="{self.rng.randint(1, 3)}"'),
                ("RetryUntilSuccessful", f' num_attempts="{self.rng.randint(1, 3)}"'),
                ("KeepRunningUntilFailure", ""),
                ("RunOnce", f' then_skip="{self.rng.choice(["true", "false"])}"'),
                ("RunOnce", ""),
                ("Timeout", ' msec="3600000"'),
            ])
            d = self.uid()
            child = self.node(depth + 1, indent + "  ")
            return f'{indent}<{kind} name="D{d}"{attrs}>\n{child}{indent}</{kind}>\n'
        kind = self.rng.choice([
            "Sequence", "Sequence", "ReactiveSequence", "ReactiveSequence", "SequenceWithMemory",
            "Fallback", "Fallback", "ReactiveFallback", "ReactiveFallback",
            "Parallel", "ParallelAll", "IfThenElse", "WhileDoElse"])
        if kind in ("IfThenElse", "WhileDoElse"):
            n = self.rng.randint(2, 3)
        else:
            n = self.rng.randint(1, 4)
        attrs = ""
        if kind == "Parallel":
            attrs = (f' success_count="{self.rng.choice([-1, 1, n]) if n > 1 else -1}"'
                     f' failure_count="{self.rng.choice([1, n, -1])}"')
        if kind == "ParallelAll":
            attrs = f' max_failures="{self.rng.randint(0, n)}"'
        c = self.uid()
        # Their first child is the condition: BT.CPP throws if it returns SKIPPED.
        first = self.leaf(indent + "  ") if kind in ("IfThenElse", "WhileDoElse") else ""
        children = first + "".join(self.node(depth + 1, indent + "  ") for _ in range(n - len(first and "x")))
        return f'{indent}<{kind} name="N{c}"{attrs}>\n{children}{indent}</{kind}>\n'


class ScriptedGen(Gen):
    """Trees whose branches depend on blackboard variables a, b, c (ints, 0 at start)."""

    def expr(self):
        v = self.rng.choice(VARIABLES)
        return self.rng.choice([
            f"{v} &gt; {self.rng.randint(0, 4)}",
            f"{v} == {self.rng.randint(0, 3)}",
            f"{v} &lt; {self.rng.randint(1, 5)} &amp;&amp; {self.rng.choice(VARIABLES)} != 2",
            f"!({v} &gt;= 2) || {self.rng.choice(VARIABLES)} == 1",
        ])

    def assignment(self):
        v, w = self.rng.choice(VARIABLES), self.rng.choice(VARIABLES)
        return self.rng.choice([
            f"{v} += 1", f"{v} := {w} + 1", f"{v} = {self.rng.randint(0, 3)}",
            f"{v} := {w} &gt; 1 ? 0 : {w} + 2", f"{v} -= 1; {w} += 2",
        ])

    def leaf(self, indent):
        r = self.rng.random()
        if r < 0.2:
            return f'{indent}<Script code="{self.assignment()}"/>\n'
        if r < 0.3:
            return f'{indent}<ScriptCondition code="{self.expr()}"/>\n'
        if r < 0.35:
            return (f'{indent}<SetBlackboard output_key="{self.rng.choice(VARIABLES + (MODE,))}"'
                    f' value="{self.rng.randint(0, 3)}"/>\n')
        text = super().leaf(indent)
        if self.rng.random() < 0.4 and not text.lstrip().startswith("<Always"):
            attr = self.rng.choice(["_skipIf", "_failureIf", "_successIf", "_while",
                                    "_onSuccess", "_onFailure", "_post"])
            code = self.assignment() if attr in ("_onSuccess", "_onFailure", "_post") else self.expr()
            text = text.replace("/>", f' {attr}="{code}"/>', 1)
        return text

    def node(self, depth, indent="    "):
        r = self.rng.random()
        if 0 < depth < 3 and r < 0.12:
            body = self.node(depth + 1, indent + "  ")
            return (f'{indent}<Precondition if="{self.expr()}" else="{self.rng.choice(["FAILURE", "SUCCESS"])}">\n'
                    f'{body}{indent}</Precondition>\n')
        if 0 < depth < 3 and r < 0.2:
            k = self.rng.randint(2, 3)
            cases = "".join(f' case_{i + 1}="{self.rng.randint(0, 3)}"' for i in range(k))
            kids = "".join(self.node(depth + 1, indent + "  ") for _ in range(k + 1))
            return (f'{indent}<Switch{k} variable="{{{MODE}}}"{cases}>\n'
                    f'{kids}{indent}</Switch{k}>\n')
        if 0 < depth < 3 and r < 0.28 and len(self.subtrees) < 2:
            k = len(self.subtrees)
            sid = f"Sub{k + 1}"
            self.subtrees.append(None)
            body = self.node(depth + 1, "    ")
            self.subtrees[k] = f'  <BehaviorTree ID="{sid}">\n{body}  </BehaviorTree>\n'
            if self.rng.random() < 0.5:
                remap = ' _autoremap="true"'
            else:
                remap = "".join(f' {v}="{{{self.rng.choice(VARIABLES)}}}"' for v in VARIABLES)
                remap += f' {MODE}="{{{MODE}}}"'
            return f'{indent}<SubTree ID="{sid}"{remap}/>\n'
        text = super().node(depth, indent)
        if depth > 0 and text.lstrip().startswith("<") and self.rng.random() < 0.15:
            tag_end = text.index(">")
            if text[tag_end - 1] != "/":
                attr = self.rng.choice(["_skipIf", "_while", "_onSuccess"])
                code = self.assignment() if attr == "_onSuccess" else self.expr()
                text = text[:tag_end] + f' {attr}="{code}"' + text[tag_end:]
        return text


def document(main, subtrees):
    return ('<root BTCPP_format="4" main_tree_to_execute="Main">\n'
            f'  <BehaviorTree ID="Main">\n{main}  </BehaviorTree>\n'
            + "".join(subtrees) + "</root>\n")


class Quiet:
    """BT.CPP prints some type checks on stdout: keep them out of ours."""

    def __enter__(self):
        sys.stdout.flush()
        self.saved = os.dup(1)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.close(devnull)

    def __exit__(self, *exc):
        os.dup2(self.saved, 1)
        os.close(self.saved)


def main():
    with Quiet():
        cases, thrown = record()
    write(cases, thrown)


def record():
    rng = random.Random(SEED)
    cases = []
    # Trees on which BT.CPP throws (a logic error it detects while ticking, e.g. two
    # running children of a ReactiveSequence) are left out, and counted by reason.
    thrown = {}
    while len(cases) < CASES:
        gen = Gen(rng)
        xml = document(gen.node(0), gen.subtrees)
        halts = {rng.randint(5, TICKS - 5)} if rng.random() < 0.3 else set()
        leaves = [{"id": n, "kind": k, "script": s} for n, k, s in gen.leaves]
        try:
            ticks = run(xml, gen.leaves, halts)
        except RuntimeError as e:
            reason = str(e).split("\n")[0]
            thrown[reason] = thrown.get(reason, 0) + 1
            continue
        cases.append({"name": f"random_{len(cases)}", "xml": xml, "leaves": leaves, "ticks": ticks})
    scripted = 0
    while scripted < SCRIPTED_CASES:
        gen = ScriptedGen(rng)
        xml = document(gen.node(0), gen.subtrees)
        halts = {rng.randint(5, TICKS - 5)} if rng.random() < 0.3 else set()
        leaves = [{"id": n, "kind": k, "script": s} for n, k, s in gen.leaves]
        try:
            ticks = run(xml, gen.leaves, halts, VARIABLES)
        except RuntimeError as e:
            reason = str(e).split("\n")[0]
            thrown[reason] = thrown.get(reason, 0) + 1
            continue
        scripted += 1
        cases.append({"name": f"scripted_{scripted}", "xml": xml, "leaves": leaves,
                      "variables": list(VARIABLES), "ticks": ticks})
    return cases, thrown


def write(cases, thrown):
    doc = {
        "generator": f"behaviortreepy {bt.__version__} (BehaviorTree.CPP 4), tickExactlyOnce",
        "command": "python3 bt-core/conformance/generate_btcpp.py",
        "seed": SEED,
        "left_out_because_btcpp_threw": thrown,
        "cases": cases,
    }
    text = json.dumps(doc, separators=(",", ":")) + "\n"
    if "--check" in sys.argv:
        with open(OUT) as f:
            if f.read() != text:
                sys.exit(f"{os.path.relpath(OUT)} differs from what BehaviorTree.CPP records now: regenerate it")
        print(f"{os.path.relpath(OUT)} matches behaviortreepy {bt.__version__}", file=sys.stderr)
        return
    with open(OUT, "w") as f:
        f.write(text)
    ticks = sum(len(c["ticks"]) for c in cases)
    halts = sum(len(t["halted"]) for c in cases for t in c["ticks"])
    skipped = sum(t.get("root") == "SKIPPED" for c in cases for t in c["ticks"])
    print(f"wrote {len(cases)} cases, {ticks} ticks, {halts} leaf halts, {skipped} skipped roots "
          f"to {os.path.relpath(OUT)}", file=sys.stderr)


if __name__ == "__main__":
    main()
