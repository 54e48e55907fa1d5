"""Alg. 1 in pure Python: the same work as `pushing.FeasibilityChecker.check`, written the
way a Python implementation of the paper would be (the authors' system is Python).

For the object's pose and a reference (pushing states), with the robot+object footprint in
contact, obstacles as convex polygons and the map's bounds: place the robot in contact;
refuse a start in collision; from the reference sample nearest the object, skip
`lookahead` metres ahead; then, from there to the end and back towards the start, build the
shortest Dubins path of radius `rho` from the robot to the robot pose that pushes along the
sample, and check the footprint every `step` metres along it (touching counts as a
collision, as does leaving the bounds). The first collision-free path wins.

Only the standard library: this is the baseline `bench/alg1.py` measures the extension
against, and `tests/test_alg1.py` checks it gives the extension's verdicts.
"""

import math

TWO_PI = 2.0 * math.pi
SQ_SLACK = 1e-12
ANGLE_SLACK = 1e-6


def mod2pi(x):
    m = x - TWO_PI * math.floor(x / TWO_PI)
    return 0.0 if m > TWO_PI - ANGLE_SLACK else m


# Each word: segment types ('L', 'S', 'R') and its normalised lengths, or None.
def _words(alpha, beta, d):
    sa, sb, ca, cb = math.sin(alpha), math.sin(beta), math.cos(alpha), math.cos(beta)
    c_ab = math.cos(alpha - beta)
    d_sq = d * d
    out = []
    p_sq = 2.0 + d_sq - 2.0 * c_ab + 2.0 * d * (sa - sb)
    if p_sq >= -SQ_SLACK:
        t1 = math.atan2(cb - ca, d + sa - sb)
        out.append(("LSL", (mod2pi(t1 - alpha), math.sqrt(max(p_sq, 0.0)), mod2pi(beta - t1))))
    p_sq = 2.0 + d_sq - 2.0 * c_ab + 2.0 * d * (sb - sa)
    if p_sq >= -SQ_SLACK:
        t1 = math.atan2(ca - cb, d - sa + sb)
        out.append(("RSR", (mod2pi(alpha - t1), math.sqrt(max(p_sq, 0.0)), mod2pi(t1 - beta))))
    p_sq = -2.0 + d_sq + 2.0 * c_ab + 2.0 * d * (sa + sb)
    if p_sq >= -SQ_SLACK:
        p = math.sqrt(max(p_sq, 0.0))
        t0 = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        out.append(("LSR", (mod2pi(t0 - alpha), p, mod2pi(t0 - mod2pi(beta)))))
    p_sq = -2.0 + d_sq + 2.0 * c_ab - 2.0 * d * (sa + sb)
    if p_sq >= -SQ_SLACK:
        p = math.sqrt(max(p_sq, 0.0))
        t0 = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        out.append(("RSL", (mod2pi(alpha - t0), p, mod2pi(beta - t0))))
    t0 = (6.0 - d_sq + 2.0 * c_ab + 2.0 * d * (sa - sb)) / 8.0
    if abs(t0) <= 1.0:
        phi = math.atan2(ca - cb, d - sa + sb)
        p = mod2pi(TWO_PI - math.acos(t0))
        t = mod2pi(alpha - phi + mod2pi(p / 2.0))
        out.append(("RLR", (t, p, mod2pi(alpha - beta - t + mod2pi(p)))))
    t0 = (6.0 - d_sq + 2.0 * c_ab + 2.0 * d * (sb - sa)) / 8.0
    if abs(t0) <= 1.0:
        phi = math.atan2(ca - cb, d + sa - sb)
        p = mod2pi(TWO_PI - math.acos(t0))
        t = mod2pi(-alpha - phi + p / 2.0)
        out.append(("LRL", (t, p, mod2pi(mod2pi(beta) - alpha - t + mod2pi(p)))))
    return out


def dubins_shortest(q0, q1, rho):
    """(word, normalised lengths) of the shortest path from q0 to q1 (x, y, theta)."""
    dx, dy = q1[0] - q0[0], q1[1] - q0[1]
    d = math.hypot(dx, dy) / rho
    theta = mod2pi(math.atan2(dy, dx)) if d > 0.0 else 0.0
    alpha, beta = mod2pi(q0[2] - theta), mod2pi(q1[2] - theta)
    best = None
    for word, params in _words(alpha, beta, d):
        cost = params[0] + params[1] + params[2]
        if best is None or cost < best[0]:
            best = (cost, word, params)
    return best[1], best[2]


def _segment(t, q, kind):
    x, y, th = q
    if kind == "L":
        return (x + math.sin(th + t) - math.sin(th), y - math.cos(th + t) + math.cos(th), th + t)
    if kind == "R":
        return (x - math.sin(th - t) + math.sin(th), y + math.cos(th - t) - math.cos(th), th - t)
    return (x + math.cos(th) * t, y + math.sin(th) * t, th)


def dubins_sample(q0, rho, word, params, s):
    """The pose s metres along the path."""
    t = min(max(s / rho, 0.0), params[0] + params[1] + params[2])
    q = (0.0, 0.0, q0[2])
    for kind, length in zip(word, params):
        if t <= length:
            q = _segment(t, q, kind)
            break
        q = _segment(length, q, kind)
        t -= length
    return (q[0] * rho + q0[0], q[1] * rho + q0[1], q[2])


def _placed(part, pose):
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return [(pose[0] + c * x - s * y, pose[1] + s * x + c * y) for x, y in part]


def _separated(a, b):
    """True if a separating axis leaves a gap between convex polygons a and b."""
    for poly in (a, b):
        n = len(poly)
        for i in range(n):
            x0, y0 = poly[i]
            x1, y1 = poly[(i + 1) % n]
            nx, ny = y1 - y0, x0 - x1
            amin = min(nx * x + ny * y for x, y in a)
            amax = max(nx * x + ny * y for x, y in a)
            bmin = min(nx * x + ny * y for x, y in b)
            bmax = max(nx * x + ny * y for x, y in b)
            if amax < bmin or bmax < amin:
                return True
    return False


def collides(footprint, pose, obstacles, bounds):
    """The footprint's parts at pose touch an obstacle or the bounds' edge."""
    x0, y0, x1, y1 = bounds
    for part in footprint:
        body = _placed(part, pose)
        xs = [p[0] for p in body]
        ys = [p[1] for p in body]
        if min(xs) <= x0 or min(ys) <= y0 or max(xs) >= x1 or max(ys) >= y1:
            return True
        for obstacle in obstacles:
            if not _separated(body, obstacle):
                return True
    return False


def path_collides(footprint, q0, q1, rho, step, obstacles, bounds):
    word, params = dubins_shortest(q0, q1, rho)
    length = (params[0] + params[1] + params[2]) * rho
    n = math.ceil(length / step)
    for i in range(n + 1):
        s = min(i * step, length)
        if collides(footprint, dubins_sample(q0, rho, word, params, s), obstacles, bounds):
            return True
    return False


def check(robot, here, states, goals, footprint, obstacles, bounds, rho, step=0.1, lookahead=0.25):
    """Alg. 1: the index of the reference sample reached, or None.

    robot: the robot's pose in contact with the object; here: its pushing state; states:
    the reference's pushing states (x, y, theta); goals: the robot poses pushing along each;
    footprint: convex parts (robot frame); obstacles: convex polygons; bounds:
    (x0, y0, x1, y1).
    """
    if collides(footprint, robot, obstacles, bounds):
        return None
    nearest = min(range(len(states)), key=lambda i: (math.hypot(states[i][0] - here[0], states[i][1] - here[1]), i))
    first, along = nearest, 0.0
    while first + 1 < len(states) and along < lookahead:
        a, b = states[first], states[first + 1]
        along += math.hypot(a[0] - b[0], a[1] - b[1])
        first += 1
    for index in list(range(first, len(states))) + list(range(first - 1, -1, -1)):
        if not path_collides(footprint, robot, goals[index], rho, step, obstacles, bounds):
            return index
    return None

