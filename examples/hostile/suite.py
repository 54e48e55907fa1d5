#!/usr/bin/env python3
"""The project's own hostile-input suite: the examples and the bridge handed special files,
huge and truncated files, huge counts and extreme settings. Each case runs in its own
process under a 256 MB address-space cap and must end, within its deadline, with a typed
refusal: exit 1 or 2 (never a panic's 101, a signal or a hang) and a message naming the
cause on stderr (or, for the bridge, an error reply).

    python3 examples/hostile/suite.py [--bin-dir target/debug] [--deadline 2]

Run by .ci/run before its busy loops (the deadline is wall-clock, a hang guard, not a
benchmark). Prints one line per case and a summary; exits 1 if any case fails.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

MEMORY_CAP = 256 << 20


def cap_memory():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_CAP, MEMORY_CAP))


def cases(bins, tmp):
    ex = lambda name: os.path.join(bins, "examples", name)
    bridge = os.path.join(bins, "bridge")

    def write(name, content, mode="w"):
        path = os.path.join(tmp, name)
        with open(path, mode) as f:
            f.write(content)
        return path

    fifo = os.path.join(tmp, "fifo.json")
    os.mkfifo(fifo)
    huge = write("huge.json", "{" + " " * (5 << 20) + "}")
    truncated = write("truncated.json", '{"bounds": [0, 0,')
    garbage = write("garbage.json", os.urandom(4096), "wb")
    not_utf8 = write("latin1.json", b'{"feasibility": "\xe9"}', "wb")
    yaml_as_json = write("task.json", "target: {x: 1, y: 1}\n")
    # A "billion laughs" document: nine levels of aliases, each nine of the last.
    laughs = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for k in range(1, 10):
        laughs.append("a%d: &a%d [%s]" % (k, k, ", ".join(["*a%d" % (k - 1)] * 9)))
    bomb = write("bomb.yaml", "\n".join(laughs) + "\nobstacles: *a9\n")
    deep_json = write("deep.json", '{"obstacles": ' + "[" * 100000 + "]" * 100000 + "}")
    deep_yaml = write("deep.yaml", "obstacles: " + "[" * 100000 + "]" * 100000 + "\n")
    twice = write("twice.yaml", "seed: 1\nseed: 2\n")
    big_map_yaml = write("big_map.yaml", "image: m.pgm\n" + "#" * (1 << 20) + "\n")

    def scenario(name, fields):
        return write(name, json.dumps(fields))

    map_yaml = lambda image: write(
        "map_%d.yaml" % len(os.listdir(tmp)),
        "image: %s\nresolution: 0.05\norigin: [0, 0, 0]\n" % image,
    )
    map_fifo = os.path.join(tmp, "map_fifo.pgm")
    os.mkfifo(map_fifo)
    huge_pgm = write("huge.pgm", b"P5 30000 30000 255\n" + b"\x00" * 1024, "wb")
    extreme = [
        ("bounds ±1e300", {"bounds": [-1e300, -1e300, 1e300, 1e300]}),
        ("bounds 20 km", {"bounds": [0, 0, 20000, 10]}),
        ("planner step 1e-300", {"coordinator": {"planner": {"step": 1e-300}}}),
        ("time limit 1e300", {"time_limit": 1e300}),
        ("tick period 1e300 s", {"coordinator": {"tick_period": "1e300 s"}}),
        ("overwritten mu_contact", {"coordinator": {"mu_contact": 0.5}}),
        ("object at 1e300", {"object": {"x": 1e300, "y": 0, "theta": 0}}),
        ("regular 10⁹ sides", {"shape": {"regular": {"sides": 1000000000, "circumradius": 0.1}}}),
        ("motion check step 1e-4 of 10 m", {"coordinator": {"planner": {"reposition": {"motion": {"resolution": 10, "check_step": 0.0001}}}}}),
    ]
    out = []
    for label, path in [
        ("/dev/zero", "/dev/zero"),
        ("/dev/urandom", "/dev/urandom"),
        ("a FIFO", fifo),
        ("a directory", tmp),
        ("a missing file", os.path.join(tmp, "missing.json")),
        ("5 MB of JSON", huge),
        ("truncated JSON", truncated),
        ("random bytes", garbage),
        ("not UTF-8", not_utf8),
        ("YAML named .json", yaml_as_json),
        ("a YAML alias bomb", bomb),
        ("JSON nested 10⁵ deep", deep_json),
        ("YAML nested 10⁵ deep", deep_yaml),
        ("YAML with a key twice", twice),
    ]:
        out.append(("corridor --scenario " + label, [ex("corridor"), "--scenario", path], None))
        out.append(("bridge --scenario " + label, [bridge, "--scenario", path], ""))
    for label, image in [("/dev/zero", "/dev/zero"), ("a FIFO", map_fifo), ("30000² pixels", huge_pgm)]:
        s = scenario("map_%s.json" % len(out), {"map": map_yaml(image)})
        out.append(("map image " + label, [ex("depot"), "--scenario", s, "--plans", "1"], None))
    for label, target in [("/dev/zero", "/dev/zero"), ("a FIFO", fifo), ("a directory", tmp),
                          ("of 1 MB", big_map_yaml)]:
        s = scenario("map_as_%s.json" % len(out), {"map": target})
        out.append(("map YAML " + label, [ex("depot"), "--scenario", s, "--plans", "1"], None))
    for label, fields in extreme:
        s = scenario("extreme_%d.json" % len(out), fields)
        out.append(("scenario " + label, [ex("corridor"), "--scenario", s], None))
    out += [
        ("table1 --trials 10¹²", [ex("table1"), "--trials", "1000000000000"], None),
        ("table1 --mismatch-level nan", [ex("table1"), "--mismatch-level", "nan"], None),
        ("table1 --mismatch /dev/zero", [ex("table1"), "--mismatch", "/dev/zero", "--trials", "1"], None),
        ("table1 --merge /dev/zero", [ex("table1"), "--merge", "/dev/zero"], None),
        ("table1 --merge a FIFO", [ex("table1"), "--merge", fifo], None),
        ("table1 --merge 5 MB garbage", [ex("table1"), "--merge", huge], None),
        ("families --first 2⁶⁴−1", [ex("families"), "--first", "18446744073709551615"], None),
        ("families --seeds 10⁹", [ex("families"), "--seeds", "1000000000"], None),
        ("depot --plans 10¹²", [ex("depot"), "--plans", "1000000000000"], None),
        ("custom_robot --time-scale nan", [ex("custom_robot"), "--time-scale", "nan"], None),
    ]
    # The bridge's stdin: a line far past its limit, NaN poses, a clock far in the past.
    out += [
        ("bridge: a 1 MB line", [bridge], "x" * (1 << 20) + "\n"),
        ("bridge: a 100 MB line without newline", [bridge], "x" * (100 << 20)),
        ("bridge: random bytes", [bridge], os.urandom(1 << 16).decode("latin1")),
        ("bridge: NaN pose", [bridge], '{"t": 0, "robot": {"x": NaN, "y": 0, "theta": 0}}\n'),
        ("bridge: time 1e300", [bridge], '{"t": 1e300}\n'),
    ]
    return out


def run(label, argv, stdin, deadline):
    t0 = time.monotonic()
    try:
        p = subprocess.run(
            argv,
            input=stdin.encode("latin1") if stdin is not None else None,
            stdin=None if stdin is not None else subprocess.DEVNULL,
            capture_output=True,
            timeout=deadline,
            preexec_fn=cap_memory,
        )
    except subprocess.TimeoutExpired:
        return False, "no answer within %.1f s" % deadline, deadline
    elapsed = time.monotonic() - t0
    err = p.stderr.decode("utf-8", "replace").strip().splitlines()
    out = p.stdout.decode("utf-8", "replace").strip().splitlines()
    if stdin is not None:
        # The bridge answers each bad line with an error reply and ends at end of input.
        replies = [l for l in out if '"error"' in l]
        ok = p.returncode in (0, 1, 2) and (replies or p.returncode in (1, 2))
        says = (replies[-1] if replies else (err[-1] if err else ""))[:140]
        return bool(ok), "exit %d: %s" % (p.returncode, says), elapsed
    ok = p.returncode in (1, 2) and bool(err)
    return ok, "exit %d: %s" % (p.returncode, (err[-1] if err else "(no message)")[:140]), elapsed


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin-dir", default="target/debug")
    ap.add_argument("--deadline", type=float, default=2.0)
    a = ap.parse_args()
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        all_cases = cases(a.bin_dir, tmp)
        for label, argv, stdin in all_cases:
            ok, says, elapsed = run(label, argv, stdin, a.deadline)
            failures += not ok
            print("%-4s %5.2f s  %-42s %s" % ("ok" if ok else "FAIL", elapsed, label, says))
    print("%d of %d hostile cases answered with a typed refusal within %.1f s and %d MB"
          % (len(all_cases) - failures, len(all_cases), a.deadline, MEMORY_CAP >> 20))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
