"""U-turns driven as arcs: the end of one lane to the start of the next, without stopping.

A boustrophedon's lane change is two corners: the lane's end A (heading h) and the next
lane's start B, a lane width 2r to the side, where the robot drives back (heading h + pi).
Stopping at A, turning a quarter, driving 2r, stopping and turning another quarter takes
about 6.5 s on a 0.9 m lane width; the half circle of radius r through A and B, driven at
the largest yaw rate (v = r * w_max), takes about pi / w_max = 3.1 s and never stops.

The half circle bulges r beyond A, so it needs room: the footprint along it must stay
inside the area and clear of the map's obstacles. Where the area's edge is too near, A and
B move back along their lanes (the headland run along the edge covers what the lanes then
leave: the lanes end at most ``max_pull_back`` farther off the edge).

Everything here is plain geometry; ``ArcTracker`` is the control law the coordinator's
``DriveArc`` behaviour runs (commands straight to the base, like its Unstick drive).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from matplotlib.path import Path


@dataclass
class UTurn:
    """A half circle from the end of one lane (``start``) to the start of the next (``end``)."""

    start: np.ndarray     # (x, y) of A, where the arc begins
    end: np.ndarray       # (x, y) where it ends, on B's lane line
    centre: np.ndarray    # (x, y)
    radius: float         # m, half the lane width
    heading: float        # rad, h: the robot's heading along A's lane
    side: float           # +1: the arc turns left (counter-clockwise), -1: right

    def poses(self, step: float = 0.1) -> np.ndarray:
        """(N, 3) poses along the arc, A to the end, headings along it."""
        n = max(4, int(math.ceil(math.pi * self.radius / step)) + 1)
        a0 = self.heading - self.side * math.pi / 2          # angle of A seen from the centre
        phi = np.linspace(0.0, math.pi, n)
        ang = a0 + self.side * phi
        x = self.centre[0] + self.radius * np.cos(ang)
        y = self.centre[1] + self.radius * np.sin(ang)
        return np.column_stack([x, y, self.heading + self.side * phi])

    def swept(self, robot) -> float:
        """rad, how far round the arc the robot (x, y) has got (0 at A, pi at the end)."""
        a0 = self.heading - self.side * math.pi / 2
        a = math.atan2(robot[1] - self.centre[1], robot[0] - self.centre[0])
        phi = self.side * math.remainder(a - a0, 2 * math.pi)
        return phi if phi > -math.pi / 2 else phi + 2 * math.pi


def _unit(v) -> np.ndarray:
    n = math.hypot(*v)
    return np.asarray(v, float) / n if n > 1e-9 else np.zeros(2)


def u_turn_at(poses: np.ndarray, i: int, min_width: float, max_width: float,
              tolerance: float = 0.25) -> UTurn | None:
    """The U-turn from pose ``i`` (A, a lane's end) to pose ``i + 1`` (B, the next lane's
    start), or None when the two are not one: the lane into A and the lane out of B run
    opposite ways (within ``tolerance`` rad), B lies min_width..max_width to A's side and
    not more than a tenth of that along the lanes."""
    if i < 1 or i + 2 >= len(poses):
        return None
    p0, a, b, p3 = (poses[k, :2] for k in (i - 1, i, i + 1, i + 2))
    into, out = _unit(a - p0), _unit(p3 - b)
    if not into.any() or not out.any():
        return None
    h = math.atan2(into[1], into[0])
    if abs(math.remainder(math.atan2(out[1], out[0]) - h - math.pi, 2 * math.pi)) > tolerance:
        return None
    ab = b - a
    normal = np.array([-into[1], into[0]])                 # left of the lane
    lateral, along = float(np.dot(ab, normal)), float(np.dot(ab, into))
    width = abs(lateral)
    if not (min_width <= width <= max_width) or abs(along) > 0.1 * width + 0.05:
        return None
    side = 1.0 if lateral > 0 else -1.0
    r = width / 2.0
    centre = a + side * r * normal
    return UTurn(start=a.copy(), end=a + side * width * normal, centre=centre, radius=r,
                 heading=h, side=side)


def footprint_points(poses: np.ndarray, half_length: float, half_width: float) -> np.ndarray:
    """(N * 8, 2) corners and side midpoints of the rectangular footprint at each pose."""
    u = np.array([1, 1, -1, -1, 1, 0, -1, 0], float) * half_length
    v = np.array([1, -1, -1, 1, 0, -1, 0, 1], float) * half_width
    c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    x = poses[:, 0:1] + c * u - s * v
    y = poses[:, 1:2] + s * u + c * v
    return np.column_stack([x.ravel(), y.ravel()])


def arc_fits(turn: UTurn, outline: Path, half_length: float, half_width: float, margin: float,
             clear_of_obstacles) -> bool:
    """The footprint (grown by ``margin``) along the arc stays inside the area's ``outline``
    and ``clear_of_obstacles(xy) -> bool array`` holds at every arc pose."""
    poses = turn.poses()
    corners = footprint_points(poses, half_length + margin, half_width + margin)
    if not outline.contains_points(corners).all():
        return False
    return bool(np.all(clear_of_obstacles(poses[:, :2])))


def plan_u_turns(poses: np.ndarray, area, clear_of_obstacles, *, min_width: float,
                 max_width: float, half_length: float, half_width: float, margin: float,
                 max_pull_back, min_lane: float = 0.1, step: float = 0.05):
    """Poses with each U-turn that can be driven as an arc marked, and A and B moved back
    along their lanes (by the least multiple of ``step``, at most ``max_pull_back(A's xy)``
    m, and never past the pose before A or after B: ``min_lane`` short of them) until the
    arc fits.

    Returns (poses copy, {index of A: UTurn})."""
    poses = np.array(poses, float).reshape(-1, 3)
    outline = Path(np.asarray(area, float))
    turns = {}
    for i in range(1, len(poses) - 2):
        if i - 1 in turns:
            continue
        turn = u_turn_at(poses, i, min_width, max_width)
        if turn is None:
            continue
        room = min(max_pull_back(poses[i, :2]),
                   math.hypot(*(poses[i, :2] - poses[i - 1, :2])) - min_lane,
                   math.hypot(*(poses[i + 2, :2] - poses[i + 1, :2])) - min_lane)
        into = np.array([math.cos(turn.heading), math.sin(turn.heading)])
        steps = int(math.floor(room / step + 1e-9)) + 1 if room >= 0 else 0
        for k in range(steps):
            back = k * step
            moved = replace(turn, start=turn.start - back * into, end=turn.end - back * into,
                            centre=turn.centre - back * into)
            if arc_fits(moved, outline, half_length, half_width, margin, clear_of_obstacles):
                poses[i, :2] = moved.start
                poses[i + 1, :2] = poses[i + 1, :2] - back * into
                turns[i] = moved
                break
    return poses, turns


@dataclass
class ArcTracker:
    """Drives a ``UTurn`` at the largest yaw rate: the commanded curvature is the circle's
    1/r plus feedback of the heading error (to the circle's tangent) and of the radius
    error, and the speed is what that curvature allows at ``max_rate`` (v = w / kappa,
    at most ``max_speed``).

    ``command(robot)`` -> (v, w, state) with state "driving", "done" (round to within
    ``finish_angle`` of the way back: the navigation takes the next lane over) or "lost"
    (more than ``max_radius_error`` off the circle: stop, hand back)."""

    turn: UTurn
    max_rate: float = 1.0            # rad/s
    max_speed: float = 0.8           # m/s
    heading_gain: float = 2.0        # 1/m of curvature per rad of heading error
    radius_gain: float = 4.0         # 1/m of curvature per m of radius error
    finish_angle: float = 0.25       # rad (the yaw rate's ramp down to 0 turns ~0.25 more)
    max_radius_error: float = 0.25   # m

    def command(self, robot) -> tuple:
        t = self.turn
        rel = np.asarray(robot[:2], float) - t.centre
        rho = math.hypot(*rel)
        if abs(rho - t.radius) > self.max_radius_error:
            return 0.0, 0.0, "lost"
        swept = t.swept(robot)
        back = t.heading + math.pi
        if swept >= math.pi - self.finish_angle or (
                swept > math.pi / 2 and abs(math.remainder(robot[2] - back, 2 * math.pi)) < self.finish_angle):
            return 0.0, 0.0, "done"
        tangent = math.atan2(rel[1], rel[0]) + t.side * math.pi / 2
        heading_error = math.remainder(tangent - robot[2], 2 * math.pi)
        # Signed curvature (left > 0); outside the circle (rho > r) it turns harder.
        kappa = t.side / t.radius + self.heading_gain * heading_error \
            + t.side * self.radius_gain * (rho - t.radius)
        if abs(kappa) < 1e-6:
            return self.max_speed, 0.0, "driving"
        v = min(self.max_speed, self.max_rate / abs(kappa))
        return v, kappa * v, "driving"
