"""What the coordinator draws for rviz on ``/coverage_mission/markers`` (a latched
visualization_msgs/MarkerArray, rviz/coverage.rviz): the coverage area (the virtual walls),
the sub-areas (the current one brighter), the current plan's poses (points and heading
ticks), the next pose (an arrow), the mission state (text) and the robot's footprint (in
base_link: rviz moves it with TF, nothing is republished as the robot drives). ROS-free: lists of points
and colours here; ros/coordinator_node.py only converts them into messages.

The node publishes only when ``marker_keys`` changes (a new plan, a new sub-area, the next
pose, a state change), never per tick, and it converts the plan's markers once per plan
(``static_markers``); a new pose or state rebuilds ``progress_markers`` alone.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Marker kinds, by visualization_msgs/Marker's names (the node maps them to its constants).
LINE_STRIP, LINE_LIST, POINTS, ARROW, TEXT = "line_strip", "line_list", "points", "arrow", "text"

AREA_COLOUR = (1.0, 0.25, 0.1, 1.0)        # the virtual walls: red-orange
SUBAREA_COLOUR = (0.3, 0.55, 1.0, 0.6)     # sub-areas: pale blue ...
CURRENT_SUBAREA_COLOUR = (0.1, 0.9, 1.0, 1.0)   # ... the one being covered: cyan
PLAN_COLOUR = (1.0, 0.85, 0.1, 0.9)        # the plan's poses: yellow
NEXT_POSE_COLOUR = (0.1, 1.0, 0.2, 1.0)    # the next pose: green
TEXT_COLOUR = (1.0, 1.0, 1.0, 1.0)
FOOTPRINT_COLOUR = (0.1, 1.0, 0.2, 1.0)    # the footprint: green
FOOTPRINT_FRAME = "base_link"

LINE_WIDTH = 0.05           # m, area edges
SUBAREA_WIDTH = 0.03        # m
POINT_SIZE = 0.12           # m, plan poses
TICK_LENGTH = 0.3           # m, a pose's heading tick
ARROW_SIZE = (0.6, 0.1, 0.15)   # m, shaft length, shaft diameter, head diameter
TEXT_HEIGHT = 0.45          # m
Z = 0.05                    # m, lines just above the map


@dataclass(frozen=True)
class MarkerSpec:
    """One marker: ``points`` (x, y, z) in the map frame for lines and points, ``pose``
    (x, y, z, yaw) for the arrow and the text; ``scale`` as visualization_msgs/Marker reads
    it for the kind (line width; point size; arrow length, width, height; text height);
    ``frame`` "" = the map's frame."""

    ns: str
    id: int
    kind: str
    colour: tuple
    scale: tuple
    points: tuple = ()
    pose: tuple = (0.0, 0.0, 0.0, 0.0)
    text: str = ""
    frame: str = ""


def _polygon(polygon) -> np.ndarray | None:
    """(N, 2) of a drawable polygon (3 or more finite vertices), else None."""
    if polygon is None:
        return None
    pts = np.asarray(polygon, float).reshape(-1, 2)
    return pts if len(pts) >= 3 and np.isfinite(pts).all() else None


def _closed(pts) -> tuple:
    if len(pts) and not np.allclose(pts[0], pts[-1]):
        pts = np.vstack([pts, pts[:1]])
    return tuple((float(x), float(y), Z) for x, y in pts)


def static_markers(area, subareas, subarea_index: int, poses, footprint=None) -> list:
    """The area's closed outline (ns ``coverage_area``), one closed line strip per sub-area
    (ns ``subareas``, id = its index; the current one ``CURRENT_SUBAREA_COLOUR``), and the
    plan's poses: points (ns ``plan_poses``) and a heading tick from each (ns
    ``plan_headings``, a line list), and the footprint's closed outline in base_link (ns
    ``footprint``). Empty inputs give no marker of that kind."""
    out = []
    if (fp := _polygon(footprint)) is not None:
        out.append(MarkerSpec("footprint", 0, LINE_STRIP, FOOTPRINT_COLOUR, (SUBAREA_WIDTH, 0.0, 0.0),
                              _closed(fp), frame=FOOTPRINT_FRAME))
    if (a := _polygon(area)) is not None:
        out.append(MarkerSpec("coverage_area", 0, LINE_STRIP, AREA_COLOUR, (LINE_WIDTH, 0.0, 0.0), _closed(a)))
    for i, poly in enumerate(subareas or []):
        current = i == subarea_index
        if (poly := _polygon(poly)) is None:
            continue
        out.append(MarkerSpec("subareas", i, LINE_STRIP,
                              CURRENT_SUBAREA_COLOUR if current else SUBAREA_COLOUR,
                              (2 * SUBAREA_WIDTH if current else SUBAREA_WIDTH, 0.0, 0.0), _closed(poly)))
    p = np.asarray(poses if poses is not None else [], float).reshape(-1, 3)
    p = p[np.isfinite(p).all(axis=1)]
    if len(p):
        out.append(MarkerSpec("plan_poses", 0, POINTS, PLAN_COLOUR, (POINT_SIZE, POINT_SIZE, 0.0),
                              tuple((float(x), float(y), Z) for x, y, _ in p)))
        ends = p[:, :2] + TICK_LENGTH * np.column_stack([np.cos(p[:, 2]), np.sin(p[:, 2])])
        ticks = []
        for (x, y, _), (ex, ey) in zip(p, ends):
            ticks += [(float(x), float(y), Z), (float(ex), float(ey), Z)]
        out.append(MarkerSpec("plan_headings", 0, LINE_LIST, PLAN_COLOUR, (0.025, 0.0, 0.0), tuple(ticks)))
    return out


def state_text(state: str, subarea_index: int, subarea_count: int, pose_index: int, pose_count: int) -> str:
    text = state or "idle"
    if subarea_count:
        text += f"  sub-area {min(subarea_index + 1, subarea_count)}/{subarea_count}"
    if pose_count:
        text += f"  pose {min(pose_index + 1, pose_count)}/{pose_count}"
    return text


def progress_markers(area, poses, pose_index: int, state: str, subarea_index: int,
                     subarea_count: int) -> list:
    """The next pose as an arrow (ns ``next_pose``; none when the plan is done or empty) and
    the state as text (ns ``state``) above the area's top-left corner (the origin without an area)."""
    out = []
    p = np.asarray(poses if poses is not None else [], float).reshape(-1, 3)
    if 0 <= pose_index < len(p) and np.isfinite(p[pose_index]).all():
        x, y, yaw = (float(v) for v in p[pose_index])
        out.append(MarkerSpec("next_pose", 0, ARROW, NEXT_POSE_COLOUR, ARROW_SIZE, pose=(x, y, Z, yaw)))
    a = _polygon(area)
    x, y = (float(a[:, 0].min()), float(a[:, 1].max()) + 2 * TEXT_HEIGHT) if a is not None else (0.0, 0.0)
    out.append(MarkerSpec("state", 0, TEXT, TEXT_COLOUR, (0.0, 0.0, TEXT_HEIGHT), pose=(x, y, 1.0, 0.0),
                          text=state_text(state, subarea_index, subarea_count, pose_index, len(p))))
    return out


def mission_markers(mission, state: str | None = None, footprint=None) -> list:
    """Every marker of a coordinator.mission.MissionState (``state`` in place of its own,
    e.g. the mission's end status), the footprint's if one is given."""
    m = mission
    return static_markers(m.goal.area, [s.polygon for s in m.subareas], m.subarea_index, m.poses, footprint) + \
        progress_markers(m.goal.area, m.poses, m.pose_index, state or m.state, m.subarea_index, m.subarea_count)


def marker_keys(mission, state: str | None = None) -> tuple:
    """(static, progress): what the markers are drawn from, cheap to compare once per tick
    (the node adds which mission it is). A new key means new markers: static for a new plan
    or sub-area, progress for the next pose (its index, or the pose moved off an obstacle)
    or the state."""
    m = mission
    nxt = tuple(float(v) for v in m.poses[m.pose_index]) if 0 <= m.pose_index < len(m.poses) else None
    return ((len(m.plans), id(m.poses), len(m.poses), m.subarea_count, m.subarea_index),
            (m.pose_index, nxt, state or m.state))


def yaw_quaternion(yaw: float) -> tuple:
    """(x, y, z, w) of a rotation by ``yaw`` about z (arrows)."""
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))
