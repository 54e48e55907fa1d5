#!/usr/bin/env python3
"""Time one tick of the paper's tree (Fig. 6) in py_trees 2.6, with constant leaves while
pushing (ObjectAtTarget fails, ReferenceFeasible and ProperContact succeed,
PushAlongTrajectory runs), for comparison with `cargo bench -p bt-core --bench tick`
(paper_tree_tick_pushing). Prints the median of 15 repeats of 20,000 ticks.

    python3 bt-core/conformance/bench_py_trees.py
"""

import statistics
import timeit

import py_trees
from py_trees import common, composites


class Const(py_trees.behaviour.Behaviour):
    def __init__(self, name, status):
        super().__init__(name)
        self.result = status

    def update(self):
        return self.result


S, F, R = common.Status.SUCCESS, common.Status.FAILURE, common.Status.RUNNING


def paper_tree():
    return composites.Selector("ManipulationTask", memory=False, children=[
        Const("ObjectAtTarget?", F),
        composites.Sequence("Manipulate", memory=False, children=[
            composites.Selector("PlanIsFeasible", memory=False, children=[
                Const("ReferenceFeasible?", S), Const("ComputePlan!", S)]),
            composites.Selector("RobotInContact", memory=False, children=[
                Const("ProperContact?", S),
                composites.Sequence("RepositionRobot", memory=True, children=[
                    composites.Selector("RobotIsFree", memory=False, children=[
                        Const("FarFromObject?", S), Const("MoveAway!", R)]),
                    Const("AlignWithSide!", R), Const("MoveInContact!", R)])]),
            Const("PushAlongTrajectory!", R)])])


def main():
    root = paper_tree()
    root.tick_once()
    assert root.status == R
    n = 20_000
    runs = timeit.repeat(root.tick_once, number=n, repeat=15)
    per_tick = [r / n * 1e6 for r in runs]
    print(f"py_trees {py_trees.version.__version__} paper tree tick: median {statistics.median(per_tick):.2f} us "
          f"(min {min(per_tick):.2f}, max {max(per_tick):.2f}) over 15 x {n} ticks")


if __name__ == "__main__":
    main()
