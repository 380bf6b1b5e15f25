"""What the mission tree asks of the world outside it: three collaborators, injected into
every leaf (``bt.leaf.MissionBehaviour``) so that tests script them and ``ros.mission_io``
backs them with ROS:

``planner.request(target, start, obstacles) -> concurrent.futures.Future[PlanAnswer]``
    a /plan_coverage call running elsewhere;
``nav``: ``available() -> bool``, ``send(pose)``, ``status() -> NAV_*``, ``text() -> str``,
    ``cancel()``: a MoveBase action client; ``nudge(v, w)`` where the base can be driven
    straight (Unstick, DriveArc, GiveWay);
``world``: ``robot_pose() -> (x, y, yaw) | None``, ``covered() -> bool grid | None``
    (what the coverage monitor believes), ``obstacles() -> bool grid | None`` (what the
    sensors saw that the map lacks), ``moving_obstacles() -> [track]`` (GiveWay).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

NAV_ACTIVE, NAV_SUCCEEDED, NAV_FAILED, NAV_LOST = "active", "succeeded", "failed", "lost"


@dataclass
class PlanAnswer:
    success: bool
    poses: np.ndarray
    message: str = ""
    planning_time: float = 0.0
    expected_coverage: float = 0.0
