#!/usr/bin/env python3
"""An independent physics host for the pushing coordinator: MuJoCo drives the `bridge`.

The arena, the object and the target come from a scenario file (the same one the bridge
reads); everything physical is modelled here, not in our crates:

* the box (9 cm cube by default, 0.1 kg) rests on the floor on a grid of contact pads (its
  centre, its corners and the middles of its sides, pulled 20 % inwards), so that its
  support pressure is near-uniform, as the limit-surface model assumes; floor friction μ
  (`plant_mu_ground`, times a random factor with `--friction-error`), bumper friction μ_c
  (`plant_mu_contact`);
* the robot is a dynamic TurtleBot3 Burger: 1 kg base with the scenario's footprint, two
  rubber wheels (r 0.033 m, track 0.16 m) on velocity actuators with limited torque, and
  two frictionless casters. The bridge's (v, ω) become wheel speeds; the base accelerates,
  slips and is pushed back like a real one;
* motion capture: poses at 20 Hz with Gaussian noise (the scenario's `noise`);
* shoves (`--shoves N`): a sideways force of 0.7–1.0 N for 0.1 s on the box, mid-push,
  towards a random side with room for it: the box's predicted slide (the shove's impulse
  over its mass, against floor friction) plus 10 cm, at least 0.2 m; where neither side
  has that room the shove waits a second (`--shove-toward wall`: towards the nearer wall
  whenever it leaves that room; a shove straight into a wall would be the shove's contact,
  not the coordinator's);
* what a real setup gets wrong (each a factor on the scenario's value): floor friction
  (`--mu-floor-scale`), bumper friction (`--mu-contact-scale`), the box's mass
  (`--mass-scale`), motion-capture noise (`--noise-scale`); poses that arrive late
  (`--latency S`: each pose is sent S seconds after it was measured, with its true stamp);
  the task mirrored right to left (`--mirror`).

`--sweep` runs every condition of the robustness table (nominal, μ_floor ±40 %, μ_c ±50 %,
mass ×0.5 and ×2, latency 100, 200 and 300 ms, noise ×2.5, two shoves, a shove toward the nearer wall,
the mirrored task with a shove), `--seeds` runs each, and prints the table as Markdown;
`--condition NAME…` runs some of them (e.g. `two-shoves latency-200`).

Each run prints one line (success on the *true* pose, time, obstacle contacts of robot or
box, replans, the leaves after each shove), then a summary. Exit status 1 if fewer than
`--require` runs succeed on the true pose or any run touches an obstacle.

    cargo build --release -p push-examples --bin bridge
    python3 examples/mujoco/host.py --bridge target/release/bridge --seeds 40 \
        --shoves 1 --friction-error 0.3
    python3 examples/mujoco/host.py --sweep --seeds 20
"""

import argparse
import json
import math
import os
import subprocess
import sys

import mujoco
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SCENARIO = os.path.join(HERE, "..", "scenarios", "corridor.json")

PUSH = "PushAlongTrajectory!"
CONTROL_PERIOD = 0.05  # motion capture and command rate (s)
TIMESTEP = 0.002  # physics step (s)
WHEEL_RADIUS = 0.033
WHEEL_TRACK = 0.16
BOX_MASS = 0.1
BOX_HEIGHT = 0.09
OBSTACLE_HEIGHT = 0.2
OBSTACLE_GROUP = 1  # geom group of the obstacles (for the shove's ray)
SHOVE_FORCE = (0.7, 1.0)  # N
SHOVE_DURATION = 0.1  # s
SHOVE_ROOM = 0.2  # m of room wanted at least on the side the box is shoved towards
SHOVE_MARGIN = 0.1  # m beyond the box's predicted slide
AFTER_SHOVE = 15.0  # s of leaves recorded after a shove


def prism(name, vertices, z0, z1):
    """A mesh asset: the convex polygon `vertices` extruded from z0 to z1."""
    points = []
    for z in (z0, z1):
        for x, y in vertices:
            points += [x, y, z]
    return '<mesh name="%s" vertex="%s"/>' % (name, " ".join("%.6g" % p for p in points))


def pads(vertices):
    """Contact pads under the object: centre, corners and side middles, 20 % inwards."""
    cx = sum(v[0] for v in vertices) / len(vertices)
    cy = sum(v[1] for v in vertices) / len(vertices)
    out = [(cx, cy)]
    n = len(vertices)
    for i in range(n):
        a, b = vertices[i], vertices[(i + 1) % n]
        for px, py in (a, ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)):
            out.append((cx + 0.8 * (px - cx), cy + 0.8 * (py - cy)))
    return out


def object_vertices(scenario):
    if scenario.get("object_vertices"):
        return [tuple(v) for v in scenario["object_vertices"]]
    h = scenario.get("object_side", 0.09) / 2
    return [(-h, -h), (h, -h), (h, h), (-h, h)]


def robot_footprint(scenario):
    pusher = scenario.get("pusher")
    if pusher:
        return [tuple(v) for v in pusher["footprint"]]
    return [(-0.105, -0.089), (0.035, -0.089), (0.035, 0.089), (-0.105, 0.089)]


def model_xml(scenario, mu_ground, mu_contact, box_mass=BOX_MASS):
    """The arena as MJCF. Only the listed contact pairs exist: floor–wheels, floor–casters
    (frictionless), floor–pads, bumper–box, and robot or box against every obstacle. The
    wheels touch the floor as spheres (one contact point each: a cylinder's rim contacts
    scrub when turning); the real wheels lie inside the footprint, which alone meets the
    obstacles."""
    obstacles = scenario.get("obstacles", [])
    if scenario.get("map") or scenario.get("grid"):
        sys.exit("the MuJoCo host takes polygon obstacles, not maps")
    obj = object_vertices(scenario)
    foot = robot_footprint(scenario)
    side = max(max(abs(x), abs(y)) for x, y in obj)
    assets = [prism("object", obj, 0.0, BOX_HEIGHT), prism("robot", foot, 0.012, 0.10)]
    assets += [prism("obstacle%d" % i, o, 0.0, OBSTACLE_HEIGHT) for i, o in enumerate(obstacles)]
    world = [
        '<geom name="floor" type="plane" size="20 20 0.1" contype="0" conaffinity="0"/>'
    ]
    world += [
        '<geom name="obstacle%d" type="mesh" mesh="obstacle%d" group="%d" contype="0" conaffinity="0"/>'
        % (i, i, OBSTACLE_GROUP)
        for i in range(len(obstacles))
    ]
    inertia = box_mass * (2 * side) ** 2 / 6
    pad_geoms = "".join(
        '<geom name="pad%d" type="sphere" size="0.003" pos="%.5f %.5f 0.003" mass="0" contype="0" conaffinity="0"/>'
        % (i, x, y)
        for i, (x, y) in enumerate(pads(obj))
    )
    world.append(
        '<body name="object" pos="0 0 0"><freejoint/>'
        '<inertial pos="0 0 %.4f" mass="%g" diaginertia="%g %g %g"/>'
        '<geom name="object" type="mesh" mesh="object" pos="0 0 0.006" mass="0" contype="0" conaffinity="0"/>'
        "%s</body>" % (BOX_HEIGHT / 2, box_mass, inertia, inertia, inertia, pad_geoms)
    )
    wheels = "".join(
        '<body name="wheel_%s" pos="0 %.3f %.3f"><joint name="%s" type="hinge" axis="0 1 0" damping="0.0005"/>'
        '<geom name="wheel_%s" type="sphere" size="%.3f" mass="0.05" contype="0" conaffinity="0"/></body>'
        % (s, y, WHEEL_RADIUS, s, s, WHEEL_RADIUS)
        for s, y in (("left", WHEEL_TRACK / 2), ("right", -WHEEL_TRACK / 2))
    )
    back = min(x for x, _ in foot) + 0.02
    world.append(
        '<body name="robot" pos="0 0 0"><freejoint/>'
        '<inertial pos="-0.03 0 0.05" mass="1.0" diaginertia="0.004 0.004 0.003"/>'
        '<geom name="robot" type="mesh" mesh="robot" mass="0" contype="0" conaffinity="0"/>'
        '<geom name="caster_back" type="sphere" size="0.008" pos="%.3f 0 0.008" mass="0" contype="0" conaffinity="0"/>'
        '<geom name="caster_front" type="sphere" size="0.008" pos="0.02 0 0.008" mass="0" contype="0" conaffinity="0"/>'
        "%s</body>" % (back, wheels)
    )

    def pair(a, b, mu, condim=3):
        return '<pair geom1="%s" geom2="%s" condim="%d" friction="%g %g 0.001 0.0001 0.0001"/>' % (
            a, b, condim, mu, mu)

    pairs = [pair("floor", "wheel_left", 1.0), pair("floor", "wheel_right", 1.0)]
    pairs += [pair("floor", c, 0.0, condim=1) for c in ("caster_back", "caster_front")]
    pairs += [pair("floor", "pad%d" % i, mu_ground) for i in range(len(pads(obj)))]
    pairs.append(pair("robot", "object", mu_contact))
    for i in range(len(obstacles)):
        for g in ("object", "robot"):
            pairs.append(pair("obstacle%d" % i, g, 0.3))
    actuators = "".join(
        '<velocity name="%s" joint="%s" kv="0.1" ctrlrange="-9 9" forcerange="-0.6 0.6" forcelimited="true"/>'
        % (s, s)
        for s in ("left", "right")
    )
    return (
        '<mujoco model="pushing arena">'
        '<option timestep="%g" integrator="implicitfast" cone="elliptic" impratio="10" noslip_iterations="10"/>'
        "<asset>%s</asset><worldbody>%s</worldbody><contact>%s</contact>"
        "<actuator>%s</actuator></mujoco>"
        % (TIMESTEP, "".join(assets), "".join(world), "".join(pairs), actuators)
    )


def yaw(quat):
    w, x, y, z = quat
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def wrap(angle):
    a = math.remainder(angle, 2 * math.pi)
    return math.pi if a == -math.pi else a


class Arena:
    """The MuJoCo model and its state, with the poses the way motion capture sees them."""

    def __init__(self, scenario, mu_ground, mu_contact, box_mass=BOX_MASS):
        self.model = mujoco.MjModel.from_xml_string(
            model_xml(scenario, mu_ground, mu_contact, box_mass))
        self.data = mujoco.MjData(self.model)
        self.object_body = self.model.body("object").id
        self.robot_body = self.model.body("robot").id
        self.obstacle_geoms = {
            self.model.geom("obstacle%d" % i).id for i in range(len(scenario.get("obstacles", [])))
        }
        self.object_geoms = {self.model.geom("object").id}
        self.robot_geoms = {self.model.geom("robot").id}
        self.place(self.model.joint(0), scenario["object"], 0.0)
        self.place(self.model.joint(1), scenario["robot"], 0.0)
        mujoco.mj_forward(self.model, self.data)

    def place(self, joint, pose, z):
        q = self.data.qpos[joint.qposadr[0]: joint.qposadr[0] + 7]
        half = pose["theta"] / 2
        q[:] = [pose["x"], pose["y"], z, math.cos(half), 0, 0, math.sin(half)]

    def pose(self, body):
        p = self.data.xpos[body]
        return p[0], p[1], yaw(self.data.xquat[body])

    def drive(self, v, omega):
        half = omega * WHEEL_TRACK / 2
        self.data.ctrl[0] = (v - half) / WHEEL_RADIUS
        self.data.ctrl[1] = (v + half) / WHEEL_RADIUS

    def touching(self):
        """(robot touches an obstacle, box touches an obstacle) in this state."""
        robot = box = False
        for c in self.data.contact[: self.data.ncon]:
            if c.dist > 0:
                continue
            pair = {int(c.geom1), int(c.geom2)}
            if pair & self.obstacle_geoms:
                robot |= bool(pair & self.robot_geoms)
                box |= bool(pair & self.object_geoms)
        return robot, box

    def room(self, direction):
        """Free distance from the box's centre along `direction` to the nearest obstacle."""
        x, y, _ = self.pose(self.object_body)
        geomid = np.zeros(1, dtype=np.int32)
        group = np.zeros(6, dtype=np.uint8)
        group[OBSTACLE_GROUP] = 1
        d = mujoco.mj_ray(self.model, self.data, np.array([x, y, BOX_HEIGHT / 2]),
                          np.array([direction[0], direction[1], 0.0]), group, 1, -1, geomid)
        return math.inf if d < 0 else d


def mirrored(scenario):
    """The task mirrored right to left (x -> -x): poses, obstacles, the object's outline
    (vertex order reversed, so polygons keep their orientation) and the bounds."""
    def pose(p):
        q = dict(p, x=-p["x"])
        if "theta" in p:
            q["theta"] = wrap(math.pi - p["theta"])
        return q

    def polygon(vertices):
        return [[-x, y] for x, y in reversed(vertices)]

    out = dict(scenario)
    for key in ("object", "robot", "target"):
        out[key] = pose(scenario[key])
    out["obstacles"] = [polygon(o) for o in scenario.get("obstacles", [])]
    if scenario.get("object_vertices"):
        out["object_vertices"] = polygon(scenario["object_vertices"])
    if scenario.get("bounds"):
        x0, y0, x1, y1 = scenario["bounds"]
        out["bounds"] = [-x1, y0, -x0, y1]
    return out


def run(seed, args, scenario):
    rng = np.random.default_rng(seed)
    factor = 1.0 + rng.uniform(-args.friction_error, args.friction_error)
    mu_ground = scenario.get("plant_mu_ground", 0.35) * factor * args.mu_floor_scale
    mu_contact = scenario.get("plant_mu_contact", 0.2) * args.mu_contact_scale
    box_mass = BOX_MASS * args.mass_scale
    arena = Arena(scenario, mu_ground, mu_contact, box_mass)
    noise = dict(scenario.get("noise", {"position": 0.002, "heading": 0.02}))
    noise = {k: v * args.noise_scale for k, v in noise.items()}
    # Poses measured each control period, sent `latency` later with their own stamp.
    delay = int(round(args.latency / CONTROL_PERIOD))
    measured = []
    target = scenario["target"]
    tolerance = scenario.get("coordinator", {}).get("target_tolerance", {}).get("distance", 0.10)
    heading_tolerance = scenario.get("coordinator", {}).get("target_tolerance", {}).get("heading", 0.2)
    time_limit = scenario.get("time_limit", 300.0)
    bridge_scenario = dict(scenario, seed=seed)
    # Named by process too: two hosts run side by side must not share (and delete) it.
    path = os.path.join(args.workdir, "mujoco_scenario_%d_%d.json" % (os.getpid(), seed))
    with open(path, "w") as f:
        json.dump(bridge_scenario, f)
    bridge = subprocess.Popen([args.bridge, "--scenario", path], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True, bufsize=1)
    shoves_left = args.shoves
    next_shove = rng.uniform(2.0, 6.0)  # s of pushing before the next shove
    pushing_time = 0.0
    shove_until = -1.0
    shove_force = np.zeros(3)
    shoves = []  # [shove time, metres the box moved sideways, leaf sequence]
    replans, contact_losses, contacts, was_touching = 0, 0, [0, 0], (False, False)
    first_contact = None  # (time, leaf, "robot" or "box")
    status, reason, active, bound = "running", "", "", None
    steps = int(round(CONTROL_PERIOD / TIMESTEP))
    try:
        while True:
            t = arena.data.time
            poses = {}
            for name, body in (("robot", arena.robot_body), ("object", arena.object_body)):
                x, y, th = arena.pose(body)
                poses[name] = {
                    "x": x + rng.normal(0, noise["position"]),
                    "y": y + rng.normal(0, noise["position"]),
                    "theta": wrap(th + rng.normal(0, noise["heading"])),
                    "stamp": t,
                }
            measured.append(poses)
            # Until the first delayed pose arrives, the bridge has none: the oldest stands.
            poses = measured[max(0, len(measured) - 1 - delay)]
            del measured[: max(0, len(measured) - 1 - delay)]
            bridge.stdin.write(json.dumps({"t": t, **poses}) + "\n")
            bridge.stdin.flush()
            line = bridge.stdout.readline()
            if not line:
                raise RuntimeError("the bridge ended")
            reply = json.loads(line)
            if reply.get("error"):
                raise RuntimeError("the bridge refused a line: " + reply["error"])
            if args.trace and (reply["active"] != active or reply["events"]):
                print("  %6.2f s  %-22s object (%.3f, %.3f, %.2f)  robot (%.3f, %.3f, %.2f)  %s" % (
                    t, reply["active"], *arena.pose(arena.object_body), *arena.pose(arena.robot_body),
                    " ".join(json.dumps(e) for e in reply["events"])), flush=True)
            status, active = reply["status"], reply["active"]
            for e in reply["events"]:
                replans += e["event"] == "replan"
                contact_losses += e["event"] == "contact_lost"
                if e["event"] == "task_failed":
                    reason = "%s: %s" % (e.get("leaf"), e.get("reason"))
                if e["event"] == "bound_reached":
                    bound = e.get("cause", "bound")
            for s in shoves:
                if t - s[0] < AFTER_SHOVE and (not s[2] or s[2][-1] != active):
                    s[2].append(active)
            if status != "running" or t > time_limit:
                break
            arena.drive(reply["v"], reply["omega"])
            if active == PUSH:
                pushing_time += CONTROL_PERIOD
            ox, oy, _ = arena.pose(arena.object_body)
            far = math.hypot(ox - target["x"], oy - target["y"]) > 0.3
            if shoves_left and active == PUSH and pushing_time > next_shove and far:
                _, _, heading = arena.pose(arena.robot_body)
                normal = (-math.sin(heading), math.cos(heading))
                sign = 1.0 if rng.random() < 0.5 else -1.0
                magnitude = rng.uniform(*SHOVE_FORCE)
                # The room the shove needs: how far the box slides on the floor after it
                # (its impulse over the box's mass, against floor friction), plus margin.
                v0 = magnitude * SHOVE_DURATION / box_mass
                needed = max(SHOVE_ROOM, v0 * v0 / (2 * mu_ground * 9.81) + SHOVE_MARGIN)
                if args.shove_toward == "wall":
                    # Towards the nearer wall, if it leaves the shove its room.
                    sign = 1.0 if arena.room(normal) < arena.room((-normal[0], -normal[1])) else -1.0
                if arena.room((sign * normal[0], sign * normal[1])) < needed:
                    sign = -sign
                if arena.room((sign * normal[0], sign * normal[1])) < needed:
                    next_shove = pushing_time + 1.0  # no side has the room here: a bit later
                else:
                    shove_force = np.array([sign * normal[0], sign * normal[1], 0.0]) * magnitude
                    shove_until = t + SHOVE_DURATION
                    shoves.append([t, (ox, oy, shove_force[:2] / magnitude), [active]])
                    shoves_left -= 1
                    next_shove = pushing_time + rng.uniform(4.0, 8.0)
            for _ in range(steps):
                arena.data.xfrc_applied[arena.object_body, :3] = (
                    shove_force if arena.data.time < shove_until else 0.0)
                mujoco.mj_step(arena.model, arena.data)
                touching = arena.touching()
                for i, (now, before) in enumerate(zip(touching, was_touching)):
                    if now and not before:
                        contacts[i] += 1
                        if first_contact is None:
                            first_contact = (arena.data.time, active, ("robot", "box")[i])
                was_touching = touching
            for s in shoves:
                if isinstance(s[1], tuple) and t - s[0] > 1.0:
                    # How far the shove moved the box along its push (it has stopped
                    # sliding by now; the robot's pushing moves it across that).
                    x, y, _ = arena.pose(arena.object_body)
                    x0, y0, direction = s[1]
                    s[1] = (x - x0) * direction[0] + (y - y0) * direction[1]
    finally:
        bridge.stdin.close()
        bridge.wait()
        os.remove(path)
    ox, oy, oth = arena.pose(arena.object_body)
    error = math.hypot(ox - target["x"], oy - target["y"])
    # A pose target's heading too (the tree's ObjectAtTarget? compares it as given).
    heading_error = abs(wrap(oth - target["theta"])) if "theta" in target else 0.0
    return {
        "seed": seed,
        "friction": mu_ground,
        "status": status,
        "success": status == "success" and error <= tolerance and heading_error <= heading_tolerance,
        "error": error,
        "heading_error": heading_error,
        "time": arena.data.time,
        "contacts": sum(contacts),
        "robot_contacts": contacts[0],
        "box_contacts": contacts[1],
        "first_contact": first_contact,
        "replans": replans,
        "contact_losses": contact_losses,
        "shoves": shoves,
        "reason": reason,
        "bound": bound,
    }


def describe(r):
    shoves = "; ".join(
        "at %.1f s moved %s: %s" % (
            s[0], "%.3f m" % s[1] if not isinstance(s[1], tuple) else "?",
            " > ".join(s[2]))
        for s in r["shoves"])
    line = ("seed %3d  mu %.3f  %-7s  true error %.3f m%s  %6.1f s  contacts %d  replans %d"
            "  contact losses %d") % (
        r["seed"], r["friction"], "success" if r["success"] else "MISS", r["error"],
        " %.2f rad" % r["heading_error"] if r["heading_error"] else "", r["time"],
        r["contacts"], r["replans"], r["contact_losses"])
    if r["first_contact"]:
        line += "  (robot %d, box %d; first: %s at %.1f s in %s)" % (
            r["robot_contacts"], r["box_contacts"], r["first_contact"][2], r["first_contact"][0],
            r["first_contact"][1])
    if shoves:
        line += "  shoves: " + shoves
    if r["reason"]:
        line += "  failed: " + r["reason"]
    if r["bound"]:
        line += " (bound: %s)" % r["bound"]
    if r["status"] == "running":
        line += "  NO VERDICT: still running at the horizon"
    return line


# The robustness table's conditions: short name, description, what they change.
SWEEP = [
    ("nominal", "nominal", {}),
    ("floor-40", "floor friction -40 %", {"mu_floor_scale": 0.6}),
    ("floor+40", "floor friction +40 %", {"mu_floor_scale": 1.4}),
    ("bumper-50", "bumper friction -50 %", {"mu_contact_scale": 0.5}),
    ("bumper+50", "bumper friction +50 %", {"mu_contact_scale": 1.5}),
    ("mass-half", "box mass x0.5", {"mass_scale": 0.5}),
    ("mass-double", "box mass x2", {"mass_scale": 2.0}),
    ("latency-100", "latency 100 ms", {"latency": 0.1}),
    ("latency-200", "latency 200 ms", {"latency": 0.2}),
    ("latency-300", "latency 300 ms", {"latency": 0.3}),
    ("noise-2.5", "noise x2.5", {"noise_scale": 2.5}),
    ("two-shoves", "two shoves", {"shoves": 2}),
    ("wall-shove", "a shove toward the nearer wall", {"shove_toward": "wall"}),
    ("mirrored", "mirrored task, a shove", {"mirror": True}),
]


def summary(results):
    won = sum(r["success"] for r in results)
    times = [r["time"] for r in results if r["success"]]
    return {
        "won": won,
        "runs": len(results),
        "touched": sum(r["contacts"] > 0 for r in results),
        "no_verdict": sum(r["status"] == "running" for r in results),
        "failed": sum(r["status"] == "failure" for r in results),
        "replans": sum(r["replans"] for r in results) / len(results),
        "contact_losses": sum(r["contact_losses"] for r in results) / len(results),
        "time": sum(times) / len(times) if times else float("nan"),
    }


def run_all(args, scenario, label=None):
    if args.mirror:
        scenario = mirrored(scenario)
    results = []
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        r = run(seed, args, scenario)
        results.append(r)
        print(("%s: " % label if label else "") + describe(r), flush=True)
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bridge", default=os.path.join(HERE, "..", "..", "target", "release", "bridge"),
                        help="the bridge binary (default: target/release/bridge)")
    parser.add_argument("--scenario", default=DEFAULT_SCENARIO,
                        help="scenario file with polygon obstacles (default: the corridor)")
    parser.add_argument("--seeds", type=int, default=10, help="runs, seeds 1..N (default 10)")
    parser.add_argument("--first-seed", type=int, default=1)
    parser.add_argument("--shoves", type=int, default=1, help="mid-push shoves per run (default 1)")
    parser.add_argument("--friction-error", type=float, default=0.3,
                        help="floor friction times U(1-e, 1+e) per run (default 0.3)")
    parser.add_argument("--require", type=int, default=0,
                        help="exit 1 if fewer runs succeed on the true pose (default 0)")
    parser.add_argument("--mu-floor-scale", type=float, default=1.0,
                        help="floor friction times this (default 1)")
    parser.add_argument("--mu-contact-scale", type=float, default=1.0,
                        help="bumper friction times this (default 1)")
    parser.add_argument("--mass-scale", type=float, default=1.0,
                        help="the box's mass times this (default 1)")
    parser.add_argument("--noise-scale", type=float, default=1.0,
                        help="motion-capture noise times this (default 1)")
    parser.add_argument("--latency", type=float, default=0.0,
                        help="seconds between measuring a pose and sending it, stamped (default 0)")
    parser.add_argument("--shove-toward", choices=("room", "wall"), default="room",
                        help="shove towards a random side with room (default) or the nearer wall")
    parser.add_argument("--mirror", action="store_true", help="mirror the task right to left")
    parser.add_argument("--sweep", action="store_true",
                        help="run every condition of the robustness table, --seeds runs each")
    parser.add_argument("--condition", nargs="+", choices=[c[0] for c in SWEEP],
                        help="run these conditions of the table only")
    parser.add_argument("--trace", action="store_true",
                        help="print every change of leaf and every event, with the true poses")
    parser.add_argument("--workdir", default=os.environ.get("TMPDIR", "/tmp"))
    args = parser.parse_args()
    if not 0 <= args.friction_error < 1:
        parser.error("--friction-error must be in [0, 1)")
    if args.seeds < 1 or args.shoves < 0:
        parser.error("--seeds must be at least 1 and --shoves not negative")
    scales = (args.mu_floor_scale, args.mu_contact_scale, args.mass_scale, args.noise_scale)
    if not all(0 < x < 100 for x in scales) or not 0 <= args.latency <= 2:
        parser.error("scales must be in (0, 100) and --latency in [0, 2] s")
    with open(args.scenario) as f:
        scenario = json.load(f)
    if args.sweep or args.condition:
        rows = []
        for short, name, change in SWEEP:
            if args.condition and short not in args.condition:
                continue
            condition = argparse.Namespace(**dict(vars(args), **change))
            rows.append((name, summary(run_all(condition, scenario, name))))
        print("| condition | succeed on the true pose | runs with obstacle contacts | "
              "failed with a verdict | still running at the horizon | replans per run | "
              "contact losses per run | mean time of successes |")
        print("|---|---|---|---|---|---|---|---|")
        for name, m in rows:
            print("| %s | %d/%d | %d | %d | %d | %.1f | %.1f | %.1f s |" % (
                name, m["won"], m["runs"], m["touched"], m["failed"], m["no_verdict"],
                m["replans"], m["contact_losses"], m["time"]))
        short = any(m["won"] < args.require or m["touched"] or m["no_verdict"] for _, m in rows)
        sys.exit(1 if short else 0)
    m = summary(run_all(args, scenario))
    print("summary: %d/%d succeed on the true pose, %d runs with obstacle contacts, "
          "%d runs without a verdict, %.1f replans and %.1f contact losses per run, "
          "mean time of successes %.1f s" % (
              m["won"], m["runs"], m["touched"], m["no_verdict"], m["replans"],
              m["contact_losses"], m["time"]))
    if m["won"] < args.require or m["touched"] or m["no_verdict"]:
        sys.exit(1)


if __name__ == "__main__":
    main()
