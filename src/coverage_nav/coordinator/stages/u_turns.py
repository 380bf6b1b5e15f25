"""Which U-turns of a plan are driven as arcs (``motion.arc.UTurn``).

The half circle through a lane's end A and the next lane's start B bulges r beyond A, so it
needs room: the footprint along it must stay inside the area and clear of the map's
obstacles. Where the area's edge is too near, A and B move back along their lanes (the
headland run along the edge covers what the lanes then leave: the lanes end at most
``max_pull_back`` farther off the edge). Plain geometry; ``arc_turns`` applies it to a
mission's plan.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from matplotlib.path import Path

from coverage_nav.coordinator.motion.arc import UTurn
from coverage_nav.coordinator.stages.area_maps import edge_distance
from coverage_nav.coordinator.stages.clearance import is_clear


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


def arc_turns(m, poses) -> tuple:
    """(poses, {index: UTurn}): the U-turns of mission ``m``'s plan ``poses`` that fit as
    arcs, their lane ends moved back for room where the area's edge is near (a headland
    runs there) and not elsewhere (by an obstacle nothing would cover what they left)."""
    c = m.config
    poses = np.asarray(poses, float).reshape(-1, 3)
    if not c.u_turn_arcs or len(poses) < 4 or m.grid is None:
        return poses, {}
    need = c.robot_circumradius + c.arc_margin

    blocked = None if m.blocked is None else m.blocked & m.maps.inner_area()

    def clear(xy):
        ok = m.maps.clear_of_map_obstacles(xy, need)
        if blocked is not None:
            ok &= np.array([is_clear(p, blocked, m.grid, need) for p in xy], bool)
        return ok

    near_edge = c.headland_offset + c.coverage_radius + c.arc_max_width / 2
    pull = c.arc_pull_back if c.headland else 0.0
    return plan_u_turns(poses, m.goal.area, clear, min_width=c.arc_min_width,
                        max_width=c.arc_max_width, half_length=c.robot_half_length,
                        half_width=c.robot_half_width, margin=c.arc_margin,
                        max_pull_back=lambda xy: pull if edge_distance(m.goal.area, xy)[0] <= near_edge else 0.0)
