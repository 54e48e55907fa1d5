"""Alg. 1 called from Python (the extension) against the same work in pure Python
(bench/alg1_pure.py), on the same windows, with the same verdicts.

    pip install ./python && python3 python/bench/alg1.py

Windows: the typical ones, object poses scattered about the authors'-arena plan's reference
(as tests/test_alg1.py draws them), and the worst case, a reference beyond the lower block
that every one of its 200 Dubins paths runs into. Prints a Markdown table: the median time
per check over the windows (each window timed as the best of `--repeat` runs), and the
ratio.
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import pushing

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))
import alg1_pure  # noqa: E402
from test_alg1 import beyond_the_lower_block, pure_inputs, windows  # noqa: E402


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def measure(checker, world, reference, objects, repeat):
    inputs = pure_inputs(checker, world, reference)
    ours, pure, examined = [], [], []
    for obj in objects:
        robot = tuple(checker.robot_pose(obj))
        here = tuple(checker.pushing_state(robot))
        verdict = checker.check(reference, obj)
        assert alg1_pure.check(robot, here, **inputs) == verdict.index
        examined.append(verdict.examined)
        ours.append(best(lambda: checker.check(reference, obj), repeat))
        pure.append(best(lambda: alg1_pure.check(robot, here, **inputs), repeat))
    return statistics.median(ours), statistics.median(pure), statistics.median(examined)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    world, planner, action, objects = windows(seed=1, count=60)
    checker = planner.feasibility_checker(action.contact)
    reference = action.reference
    valid = []
    for obj in objects:
        try:
            checker.check(reference, obj)
            valid.append(obj)
        except pushing.InvalidInputError:
            pass
    rows = [("%d object poses scattered about the plan's reference (feasible and not)" % len(valid),) + measure(checker, world, reference, valid, args.repeat)]
    worst = planner.feasibility_checker(2)
    rows.append(("worst case: 200 paths, all colliding",) + measure(worst, world, beyond_the_lower_block(), [np.array([-0.35, -0.5, 0.0])], args.repeat))
    print(f"pushing {pushing.__version__}, best of {args.repeat} per window\n")
    print("| windows | paths examined (median) | Alg. 1 from Python (`pushing`) | pure Python | ratio |")
    print("|---|---|---|---|---|")
    for name, ours, pure, examined in rows:
        print(f"| {name} | {examined:g} | {ours * 1e6:.1f} µs | {pure * 1e3:.2f} ms | {pure / ours:.0f}× |")


if __name__ == "__main__":
    main()
