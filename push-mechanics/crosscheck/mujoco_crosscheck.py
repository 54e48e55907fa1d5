#!/usr/bin/env python3
"""Cross-check the quasi-static plant against MuJoCo on four pushes of the 9 cm box.

    pip install 'mujoco==3.3.7'
    python3 push-mechanics/crosscheck/mujoco_crosscheck.py

Runs `cargo run -p push-mechanics --example crosscheck_scenarios` for the plant's
trajectories, replays each push in MuJoCo with a kinematic (mocap) bumper following the
same robot motion, and prints the deviation of the box's pose, every 0.5 s and at the end.
MuJoCo supports the box at its four bottom corners, so the plant runs with c = a/sqrt(2).
Not part of `cargo test`: MuJoCo is a heavy, optional dependency.
"""

import json
import math
import os
import subprocess
import sys

import mujoco
import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

MODEL = """
<mujoco>
  <option timestep="0.0005" cone="elliptic" impratio="20" noslip_iterations="20" integrator="implicitfast"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1" contype="0" conaffinity="0"/>
    <body name="box" pos="{x} {y} 0.045" euler="0 0 {theta}">
      <freejoint/>
      <geom name="box" type="box" size="0.045 0.045 0.045" mass="0.1" contype="0" conaffinity="0"/>
    </body>
    <body name="robot" mocap="true" pos="{rx} {ry} 0">
      <geom name="bumper" type="box" size="0.005 0.089 0.04" pos="0.03 0 0.045" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <contact>
    <pair geom1="box" geom2="floor" condim="3" friction="0.35 0.35" solref="0.001 1"/>
    <pair geom1="box" geom2="bumper" condim="3" friction="0.2 0.2" solref="0.001 1"/>
  </contact>
</mujoco>
"""


def arc(x, y, th, v, w, t):
    if abs(w) < 1e-12:
        return x + v * t * math.cos(th), y + v * t * math.sin(th), th
    return (x + v / w * (math.sin(th + w * t) - math.sin(th)),
            y - v / w * (math.cos(th + w * t) - math.cos(th)), th + w * t)


def yaw(quat):
    w, x, y, z = quat
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def run_mujoco(scenario):
    x0, y0, th0 = scenario["object0"]
    robot0 = (x0 - 0.08, 0.0, 0.0)
    model = mujoco.MjModel.from_xml_string(MODEL.format(x=x0, y=y0, theta=th0, rx=robot0[0], ry=robot0[1]))
    data = mujoco.MjData(model)
    box = model.body("box").id
    # Let the box settle on the floor with the bumper at rest behind it.
    while data.time < 0.2:
        mujoco.mj_step(model, data)
    t0 = data.time
    samples = []
    next_sample = 0.5
    v, w = scenario["v"], scenario["omega"]
    end = scenario["samples"][-1][0]
    while data.time - t0 < end - 1e-9:
        rx, ry, rth = arc(*robot0, v, w, data.time - t0 + model.opt.timestep)
        data.mocap_pos[0] = [rx, ry, 0.0]
        data.mocap_quat[0] = [math.cos(rth / 2), 0, 0, math.sin(rth / 2)]
        mujoco.mj_step(model, data)
        if data.time - t0 >= next_sample - 1e-9:
            p = data.xpos[box]
            samples.append([next_sample, p[0], p[1], yaw(data.xquat[box])])
            next_sample += 0.5
    return samples


def main():
    out = subprocess.run(
        ["cargo", "run", "-q", "-p", "push-mechanics", "--example", "crosscheck_scenarios"],
        cwd=ROOT, check=True, capture_output=True, text=True).stdout
    lines = [json.loads(l) for l in out.splitlines()]
    print(f"MuJoCo {mujoco.__version__} vs push-mechanics QuasiStaticPlant (c = a/sqrt2, mu_c 0.2, mu_g 0.35), R_min = {lines[0]['r_min']:.3f} m")
    print(f"{'scenario':<16}{'t (s)':>6}{'plant x,y,theta':>30}{'mujoco x,y,theta':>30}{'|dp| mm':>10}{'dtheta deg':>12}")
    worst = {}
    for sc in lines[1:]:
        mj = run_mujoco(sc)
        for (t, px, py, pt), (_, mx, my, mt) in zip(sc["samples"], mj):
            dp = math.hypot(px - mx, py - my) * 1000
            dt = math.degrees(wrap(pt - mt))
            worst[sc["name"]] = (dp, dt)
            print(f"{sc['name']:<16}{t:>6.1f}{px:>10.4f}{py:>10.4f}{pt:>10.4f}{mx:>10.4f}{my:>10.4f}{mt:>10.4f}{dp:>10.2f}{dt:>12.2f}")
    print()
    for name, (dp, dt) in worst.items():
        print(f"final deviation {name:<16} position {dp:6.2f} mm, heading {dt:6.2f} deg")


if __name__ == "__main__":
    sys.exit(main())
