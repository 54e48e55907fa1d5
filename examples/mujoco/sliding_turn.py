#!/usr/bin/env python3
"""The sliding turn in MuJoCo: does the box slide along the bumper as our model says?

push-mechanics' `SlidingTurn` models a turn tighter than the motion cone allows, with the
box's side held flat on the bumper: the contact slides and the side moves along the bumper
towards the outside of the turn, `y(φ) = y* + (y(0) − y*) e^(−μ_c φ)` with
`y* = r − b/μ_c` (quasi-static, Coulomb friction at the bumper, any floor friction). This
script drives host.py's dynamic TurtleBot3 (wheels on torque-limited velocity actuators,
the box on near-uniform pressure pads, no shared line of physics with our crates) on such
turns, and compares where the box ends on the bumper, and whether it
stayed flat, with that formula, written here again as the check's expectation.

Each row is one condition (bumper friction and floor friction as factors on the authors'
μ_c = 0.2, μ_g = 0.35). The turn the planner takes slides the side from 4 cm off the
bumper's centre to the centre; exit status 1 if any such run ends with the side not wholly on the
bumper or tilted off it by more than `--flat` rad. The turn on to 4 cm the other way is
shown for information (how far MuJoCo's slide departs from the model's).

    python3 examples/mujoco/sliding_turn.py
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import host  # noqa: E402

MU_CONTACT = 0.2
MU_GROUND = 0.35
BUMPER_X = 0.035  # axle centre to the bumper (m), the TurtleBot3 footprint's front
HALF_SIDE = 0.045
ROOM = 0.089 - HALF_SIDE  # the side wholly on the 17.8 cm bumper
START = 0.04  # where the planner's sliding turn starts (`PlannerConfig::lateral_contact`)
SPEED = 0.03  # m/s at the axle
# (bumper friction, floor friction) as factors on the authors' values.
CONDITIONS = ((1.0, 1.0), (1.0, 0.6), (1.0, 1.4), (0.5, 1.0), (1.5, 1.0), (1.0, 0.03))


def model_lateral(y0, angle, radius, mu):
    """The model's placement after turning `angle` left from `y0` (m)."""
    b = BUMPER_X + HALF_SIDE
    fixed = radius - b / mu
    return fixed + (y0 - fixed) * math.exp(-mu * angle)


def run(radius, angle, mu_contact, mu_ground):
    """Turns left by `angle` at axle radius `radius` from the side `START` left on the bumper;
    returns (turned, lateral, tilt): the angle turned, where the side's midpoint ended on
    the bumper and how far the box turned apart from the robot (rad)."""
    b = BUMPER_X + HALF_SIDE
    scenario = {
        "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
        # A hair's gap: the box starts flat on the bumper, not inside it.
        "object": {"x": b + 2e-4, "y": START, "theta": 0.0},
    }
    arena = host.Arena(scenario, mu_ground, mu_contact)
    start = arena.pose(arena.robot_body)[2]
    steps = int(round(2.0 * angle * radius / SPEED / host.TIMESTEP))
    for _ in range(steps):
        rx, ry, rth = arena.pose(arena.robot_body)
        if host.wrap(rth - start) >= angle:
            break
        arena.drive(SPEED, SPEED / radius)
        host.mujoco.mj_step(arena.model, arena.data)
    arena.drive(0.0, 0.0)
    rx, ry, rth = arena.pose(arena.robot_body)
    ox, oy, oth = arena.pose(arena.object_body)
    c, s = math.cos(rth), math.sin(rth)
    lateral = -s * (ox - rx) + c * (oy - ry)
    return host.wrap(rth - start), lateral, host.wrap(oth - rth)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--radius", type=float, default=0.15, help="axle radius (m)")
    parser.add_argument("--flat", type=float, default=0.1, help="largest tilt accepted (rad)")
    args = parser.parse_args()
    # Model angles: the side slides from 4 cm left to the centre (the planner's turn), and
    # as far again.
    b = BUMPER_X + HALF_SIDE

    def angle_to(y1):
        fixed = args.radius - b / MU_CONTACT
        return math.log((START - fixed) / (y1 - fixed)) / MU_CONTACT

    print("| slide to (cm) | μ_c × | μ_g × | turned (°) | model, true μ_c (cm) | MuJoCo (cm) | slide vs model | tilt (°) |")
    print("|---|---|---|---|---|---|---|---|")
    bad = 0
    for to, checked in ((0.0, True), (-START, False)):
        angle = angle_to(to)
        for mc, mg in CONDITIONS:
            turned, lateral, tilt = run(args.radius, angle, MU_CONTACT * mc, MU_GROUND * mg)
            true = model_lateral(START, turned, args.radius, MU_CONTACT * mc)
            # The primitive's promise: the side ends wholly on the bumper, flat.
            off = checked and (abs(lateral) > ROOM or abs(tilt) > args.flat)
            bad += off
            print("| %+.1f%s | %.1f | %.2f | %.1f | %+.2f | %+.2f | %+.0f %% | %.1f |%s" % (
                to * 100, "" if checked else " (information)", mc, mg, math.degrees(turned),
                true * 100, lateral * 100, 100 * ((START - lateral) / (START - true) - 1),
                math.degrees(tilt), " OFF THE BUMPER OR TILTED" if off else ""))
    print("%d of %d checked runs left full-side contact" % (bad, len(CONDITIONS)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
