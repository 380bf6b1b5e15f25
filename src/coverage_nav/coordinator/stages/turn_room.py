"""Plan poses as a robot that turns in place can drive them near the area's edges: which
poses it must stop at (``corner_flags``), each heading for the next (``heading_to_next``),
a planner's cell-sized jogs dropped (``simplify``), turn poses moved off the edges
(``keep_turn_room``) and the lanes rejoined where they were planned (``rejoin_lanes``).
Pure functions on (N, 3) arrays of x, y, yaw; ``drivable_poses`` chains them for a
mission's plan, ``approach_pose`` gives the stop before a pose near the edge.
"""
from __future__ import annotations

import math

import numpy as np

from coverage_nav.coordinator.stages.area_maps import edge_distance
from coverage_nav.coordinator.stages.clearance import clear_pose


def corner_flags(poses: np.ndarray, corner_angle: float) -> np.ndarray:
    """Bool per pose: the robot must stop there exactly (the path turns sharply, the pose's
    heading differs from the way on, or it is the last one); the others may be passed."""
    n = len(poses)
    flags = np.ones(n, bool)
    if n < 3:
        return flags
    d = np.diff(poses[:, :2], axis=0)
    heading = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs(np.angle(np.exp(1j * np.diff(heading))))
    off = np.abs(np.angle(np.exp(1j * (poses[1:-1, 2] - heading[1:]))))
    flags[1:-1] = (turn > corner_angle) | (off > corner_angle)
    return flags


def rejoin_lanes(planned: np.ndarray, moved: np.ndarray, distance: float,
                 angle: float = 0.0) -> np.ndarray:
    """``moved`` (``planned`` with some poses moved off the edge) with a pose put back on
    each planned segment ``distance`` from a moved end (farther where the move is sideways:
    so far that the way to the moved end is no steeper than ``angle``; 0: no such bound),
    where the segment is long enough: the robot turns off the edge but drives the lane
    where it was planned."""
    planned = np.asarray(planned, float).reshape(-1, 3)
    moved = np.asarray(moved, float).reshape(-1, 3)
    if distance <= 0 or len(moved) < 2:
        return moved.copy()

    def reach(q, m, u, towards):
        # How far from the planned end q the line is left for the moved end m: the way
        # from there to m runs (reach - along) on and `sideways` off the line.
        d = np.asarray(m, float) - q
        sideways = abs(float(u[0] * d[1] - u[1] * d[0]))
        along = towards * float(np.dot(d, u))
        return max(distance, sideways / math.tan(angle) + along) if angle > 0 else distance

    out = [moved[0]]
    for i in range(len(moved) - 1):
        q0, q1 = planned[i, :2], planned[i + 1, :2]
        seg = q1 - q0
        length = math.hypot(*seg)
        m0 = not np.allclose(moved[i, :2], q0)
        m1 = not np.allclose(moved[i + 1, :2], q1)
        if (m0 or m1) and length > 0:
            u = seg / length
            d0 = reach(q0, moved[i, :2], u, 1.0) if m0 else 0.0
            d1 = reach(q1, moved[i + 1, :2], u, -1.0) if m1 else 0.0
            if length > d0 + d1 + 0.1 and length > 2.0 * distance + 0.1:
                yaw = math.atan2(u[1], u[0])
                if m0:
                    out.append(np.array([*(q0 + d0 * u), yaw]))
                if m1:
                    out.append(np.array([*(q1 - d1 * u), yaw]))
        out.append(moved[i + 1])
    return np.vstack(out)


def simplify(poses: np.ndarray, tolerance: float) -> np.ndarray:
    """Douglas-Peucker on the poses' positions: the fewest poses whose polyline stays
    within ``tolerance`` of the original one (first and last kept)."""
    poses = np.asarray(poses, float).reshape(-1, 3)
    if len(poses) < 3 or tolerance <= 0:
        return poses.copy()
    keep = np.zeros(len(poses), bool)
    keep[0] = keep[-1] = True
    stack = [(0, len(poses) - 1)]
    while stack:
        i, j = stack.pop()
        if j <= i + 1:
            continue
        a, b = poses[i, :2], poses[j, :2]
        seg = b - a
        pts = poses[i + 1:j, :2] - a
        length = math.hypot(*seg)
        if length < 1e-9:
            dist = np.hypot(pts[:, 0], pts[:, 1])
        else:
            dist = np.abs(seg[0] * pts[:, 1] - seg[1] * pts[:, 0]) / length
            # Past either end counts by the distance to that end (a pose going back).
            t = (pts @ seg) / (length * length)
            dist = np.where(t < 0, np.hypot(pts[:, 0], pts[:, 1]), dist)
            dist = np.where(t > 1, np.hypot(*(poses[i + 1:j, :2] - b).T), dist)
        k = int(np.argmax(dist))
        if dist[k] > tolerance:
            keep[i + 1 + k] = True
            stack += [(i, i + 1 + k), (i + 1 + k, j)]
    return poses[keep].copy()


def heading_to_next(poses: np.ndarray) -> np.ndarray:
    """Each pose's yaw set to the direction of the next pose (the last keeps its yaw; a
    pose on top of the next keeps its own)."""
    out = np.asarray(poses, float).reshape(-1, 3).copy()
    if len(out) < 2:
        return out
    d = np.diff(out[:, :2], axis=0)
    far = np.hypot(d[:, 0], d[:, 1]) > 1e-3
    out[:-1, 2] = np.where(far, np.arctan2(d[:, 1], d[:, 0]), out[:-1, 2])
    return out


def keep_turn_room(poses: np.ndarray, corners: np.ndarray, area, clearance: float,
                   corner_clearance: float = 0.0) -> np.ndarray:
    """Moves every corner pose (the robot stops and turns in place there) at least
    ``clearance`` from each edge of the ``area`` polygon (the virtual walls), along the
    edge's inward normal; a turning square robot sweeps its circumscribed circle, which
    the planner's robot_radius (the lanes' distance from the edge) does not leave room for.
    Headings stay as planned (along the lanes and walls: turned towards a pose nearer the
    wall, the footprint would not fit there). A pose that would leave the polygon is kept
    where it was. A pose near two edges meeting at more than 30 degrees (a corner of the
    area) keeps ``corner_clearance`` when that is larger: arriving along one wall, the
    robot stops a few centimetres off the pose and has both walls to turn between.
    Returns a new (N, 3) array."""
    from shapely.geometry import Point, Polygon

    out = np.asarray(poses, float).reshape(-1, 3).copy()
    ring = np.asarray(area, float).reshape(-1, 2)
    if len(ring) < 3 or clearance <= 0:
        return out
    poly = Polygon(ring)
    if not poly.is_valid or poly.area <= 0:
        return out
    sign = 1.0 if poly.exterior.is_ccw else -1.0       # inward normal = left of a ccw edge
    a, b = ring, np.roll(ring, -1, axis=0)
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    keep = length > 1e-9
    a, d, length = a[keep], d[keep], length[keep]
    u = d / length[:, None]
    normal = sign * np.c_[-u[:, 1], u[:, 0]]
    for i in np.nonzero(np.asarray(corners, bool))[0]:
        p = out[i, :2].copy()
        room = clearance
        if corner_clearance > clearance and _in_area_corner(p, a, u, normal, length, clearance):
            room = corner_clearance
        for _ in range(3):                             # a corner of the area: two edges
            rel = p - a
            along = (rel * u).sum(axis=1)
            dist = (rel * normal).sum(axis=1)
            near = (along > -room) & (along < length + room) & (dist < room) & (dist > -room)
            if not near.any():
                break
            k = int(np.argmin(np.where(near, dist, np.inf)))
            p = p + (room - dist[k]) * normal[k]
        if not np.allclose(p, out[i, :2]) and poly.contains(Point(*p)):
            out[i, :2] = p
    return out


def _in_area_corner(p, a, u, normal, length, clearance: float) -> bool:
    """``p`` is within ``clearance`` of two edges whose directions differ by > 30 deg."""
    rel = p - a
    along = (rel * u).sum(axis=1)
    dist = (rel * normal).sum(axis=1)
    near = np.nonzero((along > -clearance) & (along < length + clearance)
                      & (dist < clearance) & (dist > -clearance))[0]
    for j in near:
        for k in near:
            if j < k and float(np.dot(normal[j], normal[k])) < math.cos(math.radians(30)):
                return True
    return False


# --- a mission's plan (``MissionState`` ``m``) -------------------------------------------
def drivable_poses(m, poses) -> np.ndarray:
    """``poses`` as the robot can drive them: each heading for the next pose (a planner's
    in-between headings, e.g. diagonal ones at wall steps, would make the robot turn in
    place where it has no room), then turn room from the area's edges
    (``keep_turn_room``) and the map's obstacles. Unchanged when ``turn_clearance`` is 0."""
    c = m.config
    poses = np.asarray(poses, float).reshape(-1, 3)
    if c.turn_clearance <= 0 or len(poses) == 0:
        return poses
    poses = heading_to_next(simplify(poses, c.jog_tolerance))
    corners = corner_flags(poses, c.corner_angle)
    moved = keep_turn_room(poses, corners, m.goal.area, c.turn_clearance, c.corner_turn_clearance)
    moved = _map_turn_room(m, moved, corners)
    return rejoin_lanes(poses, moved, c.rejoin_distance, c.rejoin_angle)


def _map_turn_room(m, poses, corners) -> np.ndarray:
    """Corner poses moved ``corner_turn_clearance`` off the map's obstacles too (a wall
    the area runs over, a block in its corner: the headland round them turns there),
    where that takes at most ``clear_shift`` and keeps them as far inside the area
    (``keep_turn_room`` moved them off the area's edges). At 0.56 m from circuit's block
    and 0.53 m from the edge the robot stood 30 s at such a corner."""
    c = m.config
    need = max(c.corner_turn_clearance, c.turn_clearance)
    out = np.asarray(poses, float).copy()
    if m.grid is None or len(out) == 0:
        return out
    tight = np.nonzero(np.asarray(corners, bool) & ~m.maps.clear_of_map_obstacles(out[:, :2], need))[0]
    walls = ~m.grid.free_mask() if len(tight) else None
    for i in tight:
        moved = clear_pose(out[i], walls, m.grid, need, c.clear_shift)
        if moved is None:
            continue
        before, after = edge_distance(m.goal.area, out[i, :2])[0], edge_distance(m.goal.area, moved[:2])[0]
        if after >= min(before, c.turn_clearance) - 0.5 * m.grid.resolution:
            out[i] = moved
    return out


def approach_pose(m, pose, robot) -> np.ndarray | None:
    """The stop before ``pose`` when the robot (x, y, yaw) is farther than
    ``approach_distance`` (and not in the wall's band, driving along it) and the pose
    nearer the area's edge than ``turn_clearance``: the pose moved off the edge
    (``keep_turn_room``); else None."""
    c = m.config
    if robot is None or c.turn_clearance <= 0 or c.approach_distance <= 0:
        return None
    pose = np.asarray(pose, float).reshape(3)
    way = pose[:2] - np.asarray(robot[:2], float)
    far = math.hypot(*way)
    moved = keep_turn_room(pose.reshape(1, 3), np.ones(1, bool), m.goal.area, c.turn_clearance,
                           c.corner_turn_clearance)[0]
    if np.allclose(moved[:2], pose[:2]) or far < 0.3:
        return None
    # Nearer: only a way in that heads into the edge (steeper than approach_angle);
    # along a lane the way is parallel to the wall. Farther too when the robot is in
    # the wall's band already (no farther off it than a turn pose) and the way runs
    # along the wall (a headland run): a stop off the edge first made it drive the
    # whole run diagonally, 0.5 -> 0.66 m off the wall, leaving the edge's strip.
    _, inward = edge_distance(m.goal.area, pose[:2])
    into = -float(np.dot(way, inward)) / far
    in_band = edge_distance(m.goal.area, robot[:2])[0] <= c.turn_clearance + c.line_tolerance
    if into < math.sin(c.approach_angle) and (far <= c.approach_distance or in_band):
        return None
    return moved
