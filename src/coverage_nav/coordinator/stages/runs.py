"""The straight runs of a plan: a pass pose (not a corner) starts a run that ends at the
next corner or where the path bends. The robot is sent to a run's end instead of each pose
on it (``run_end``), joins a run's line before driving it (``off_run``, ``joined_run``)
and is sent to a pose where the path bends a little (``bends_at``).

Functions of a mission ``m`` (``MissionState``): its plan (``poses``, ``corners``), what it
saw blocked last (``blocked``) and its config.
"""
from __future__ import annotations

import math

import numpy as np

from coverage_nav.coordinator.stages.clearance import clearance_needed, is_clear


def run_end(m, index: int, robot=None) -> np.ndarray:
    """The goal for pass pose ``index``: the end of its straight run (the next corner
    pose, or where the path bends), when the robot is within ``approach_distance`` of
    the pose; else the pose."""
    pose = m.poses[index]
    if (not m.config.drive_runs or robot is None
            or math.hypot(pose[0] - robot[0], pose[1] - robot[1]) > m.config.approach_distance):
        return pose
    j = index
    while j + 1 < len(m.poses) and not m.corners[j] and _unblocked(m, j + 1):
        if j > index:
            a = m.poses[j, :2] - m.poses[j - 1, :2]
            b = m.poses[j + 1, :2] - m.poses[j, :2]
            bend = abs(math.remainder(math.atan2(b[1], b[0]) - math.atan2(a[1], a[0]), 2 * math.pi))
            if bend > 0.05:
                break
        j += 1
    return m.poses[j]


def _unblocked(m, index: int) -> bool:
    """Pose ``index`` is not blocked by what was last seen (a run's goal stops short of
    an obstacle found on it: move_base would find no plan to a goal inside it)."""
    if m.blocked is None or m.config.obstacle_clearance <= 0:
        return True
    return is_clear(m.poses[index, :2], m.blocked, m.grid, clearance_needed(m, index) - 0.05)


def _run_frame(m, index: int, robot):
    """(along, lateral) of ``robot`` in the frame of the straight run that pose
    ``index`` starts (its end: ``run_end``); None for a run shorter than 0.3 m."""
    pose = m.poses[index, :2]
    end = run_end(m, index, (pose[0], pose[1]))[:2]
    run = end - pose
    length = math.hypot(*run)
    if length < 0.3:
        return None
    u = run / length
    rel = np.asarray(robot[:2], float) - pose
    return float(np.dot(rel, u)), abs(float(u[0] * rel[1] - u[1] * rel[0]))


def off_run(m, index: int, robot) -> bool:
    """True when ``robot`` is more than ``line_tolerance`` off the line of the straight
    run that pass pose ``index`` starts (driven to its end from there, the robot would
    cut across the line the run was planned on: a wall pass 0.2 m off its wall)."""
    if robot is None or m.config.line_tolerance <= 0:
        return False
    frame = _run_frame(m, index, robot)
    return frame is not None and frame[1] > m.config.line_tolerance


def bends_at(m, index: int, angle: float = 0.05) -> bool:
    """True when the path turns at pass pose ``index`` by more than ``angle`` rad (less
    than a corner): the run the robot is on ends there, so it is driven to, not past
    at pass_distance (its goal would be the next run's end, cutting the bend short)."""
    if index <= 0 or index + 1 >= len(m.poses):
        return False
    a = m.poses[index, :2] - m.poses[index - 1, :2]
    b = m.poses[index + 1, :2] - m.poses[index, :2]
    if math.hypot(*a) < 1e-6 or math.hypot(*b) < 1e-6:
        return False
    return abs(math.remainder(math.atan2(b[1], b[0]) - math.atan2(a[1], a[0]), 2 * math.pi)) > angle


def joined_run(m, index: int, robot) -> bool:
    """A robot joining the run of pose ``index`` is done: within ``join_distance`` of
    the pose, on the line (``line_tolerance``) within ``pass_distance`` before it, or
    past it already (it does not turn back for it)."""
    c = m.config
    pose = m.poses[index, :2]
    if math.hypot(robot[0] - pose[0], robot[1] - pose[1]) <= c.join_distance:
        return True
    frame = _run_frame(m, index, robot)
    if frame is None:
        return False
    along, lateral = frame
    return along >= 0.0 or (along >= -c.pass_distance and lateral <= c.line_tolerance)
