#!/usr/bin/env python3
"""Dubins fixtures from Andrew Walker's reference C library, for push-planner's tests.

    python3 push-planner/conformance/generate_dubins.py          # rewrite the fixtures
    python3 push-planner/conformance/generate_dubins.py --check  # fail if they differ

Downloads the `dubins==1.0.1` sdist from PyPI with pip, compiles its C core
(dubins/src/dubins.c) with the system C compiler into a shared library, and calls it
through ctypes (the sdist's Cython wrapper does not build on Python 3.11 without pinning
cython<3). Cases: random configurations and radii, plus coincident poses, straight ahead,
and tiny and large radii. For each: every word's status and normalised parameters, the
shortest path, its length, and poses sampled along it.
"""

import ctypes
import glob
import json
import math
import os
import random
import subprocess
import sys
import tarfile
import tempfile

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "fixtures", "dubins_walker.json")
SEED = 424242


class DubinsPath(ctypes.Structure):
    _fields_ = [("qi", ctypes.c_double * 3), ("param", ctypes.c_double * 3), ("rho", ctypes.c_double), ("type", ctypes.c_int)]


def build_library(tmp):
    subprocess.run([sys.executable, "-m", "pip", "download", "--quiet", "--no-deps", "--no-binary", ":all:",
                    "dubins==1.0.1", "-d", tmp], check=True)
    sdist = glob.glob(os.path.join(tmp, "dubins-1.0.1*.tar.gz"))[0]
    with tarfile.open(sdist) as t:
        t.extractall(tmp, filter="data")
    root = os.path.join(tmp, "dubins-1.0.1", "dubins")
    lib = os.path.join(tmp, "libdubins.so")
    subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-I", os.path.join(root, "include"),
                    os.path.join(root, "src", "dubins.c"), "-o", lib, "-lm"], check=True)
    return ctypes.CDLL(lib)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        lib = build_library(tmp)
        arr = ctypes.c_double * 3
        lib.dubins_path_length.restype = ctypes.c_double
        rng = random.Random(SEED)
        cases = []

        def case(q0, q1, rho):
            q0a, q1a = arr(*q0), arr(*q1)
            words = []
            for w in range(6):
                p = DubinsPath()
                err = lib.dubins_path(ctypes.byref(p), q0a, q1a, ctypes.c_double(rho), w)
                words.append(list(p.param) if err == 0 else None)
            p = DubinsPath()
            err = lib.dubins_shortest_path(ctypes.byref(p), q0a, q1a, ctypes.c_double(rho))
            entry = {"q0": q0, "q1": q1, "rho": rho, "words": words, "error": err}
            if err == 0:
                length = lib.dubins_path_length(ctypes.byref(p))
                samples = []
                for f in (0.0, 0.13, 0.37, 0.5, 0.77, 0.999):
                    q = arr()
                    s = f * length
                    lib.dubins_path_sample(ctypes.byref(p), ctypes.c_double(s), q)
                    samples.append([s, q[0], q[1], q[2]])
                entry.update({"type": p.type, "param": list(p.param), "length": length, "samples": samples})
            cases.append(entry)

        for _ in range(3000):
            q0 = [rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-math.pi, math.pi)]
            q1 = [rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-math.pi, math.pi)]
            case(q0, q1, rng.choice([rng.uniform(0.05, 3.0), 0.47, 0.4]))
        for _ in range(300):
            q0 = [rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-math.pi, math.pi)]
            case(q0, list(q0), rng.uniform(0.1, 1.0))                                   # coincident
            case(q0, [q0[0], q0[1], rng.uniform(-math.pi, math.pi)], rng.uniform(0.1, 1.0))  # turn in place
            d = rng.uniform(0.01, 3.0)
            case(q0, [q0[0] + d * math.cos(q0[2]), q0[1] + d * math.sin(q0[2]), q0[2]], rng.uniform(0.1, 2.0))  # ahead
            q1 = [rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-math.pi, math.pi)]
            case(q0, q1, rng.choice([1e-3, 1e-2, 50.0, 1000.0]))                         # tiny, large radius
        doc = {"generator": "Walker's dubins C library 1.0.1 (PyPI sdist) via ctypes",
               "command": "python3 push-planner/conformance/generate_dubins.py", "seed": SEED, "cases": cases}
    text = json.dumps(doc, separators=(",", ":")) + "\n"
    if "--check" in sys.argv:
        with open(OUT) as f:
            if f.read() != text:
                sys.exit(f"{os.path.relpath(OUT)} differs from what the C library produces now")
        print(f"{os.path.relpath(OUT)} matches the C library", file=sys.stderr)
        return
    with open(OUT, "w") as f:
        f.write(text)
    print(f"wrote {len(cases)} cases to {os.path.relpath(OUT)}", file=sys.stderr)


if __name__ == "__main__":
    main()
