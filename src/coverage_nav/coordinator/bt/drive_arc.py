"""DriveArc: the leaf that drives a U-turn as a half circle (``motion.arc``; which U-turns:
``stages.u_turns``).

DrivePose hands a lane's end over at ``arc_entry`` with the robot still moving
(``mission.arc_pending``); this leaf cancels the navigation goal and commands the base
straight (as Unstick does) along the arc, then leaves the next lane to the navigation
without a stop. It checks the arc against the costmap's obstacles before it starts and
twice a second on the way; an obstacle, a robot off the circle, stale odometry or a
timeout stop the robot and hand the pose back to the navigation (stop, turn, go, as without arcs).
SUCCESS in every case: the arc is a shortcut, never a reason to give a pose up.
"""
from __future__ import annotations

import math

import numpy as np
import py_trees
from py_trees.common import Status

from coverage_nav.coordinator.mission import MissionState
from coverage_nav.coordinator.motion.arc import ArcTracker
from coverage_nav.coordinator.stages.clearance import is_clear


class DriveArc(py_trees.behaviour.Behaviour):
    """SUCCESS at once when no arc is pending; else RUNNING while the arc is driven."""

    CHECK_PERIOD = 0.5     # s (sim), obstacles along the rest of the arc re-read this often
    STALE_ODOMETRY = 0.5   # s (sim), older /odom: the base or its driver is gone, stop (the sim's watchdog)

    def __init__(self, name: str, mission: MissionState, planner=None, nav=None, world=None):
        super().__init__(name)
        self.mission, self.nav, self.world = mission, nav, world

    def initialise(self) -> None:
        m = self.mission
        self.turn, m.arc_pending = m.arc_pending, None
        self.tracker = None if self.turn is None else ArcTracker(self.turn, max_rate=m.config.arc_rate)
        self.driving = False
        self.last_v = 0.0
        self.started = self.checked = m.now()

    def _blocked_ahead(self, robot) -> bool:
        """A map or costmap obstacle within circumradius + arc_margin of the arc's poses
        still ahead of the robot."""
        m, c = self.mission, self.mission.config
        poses = self.turn.poses()
        ahead = poses[np.linspace(0.0, math.pi, len(poses)) >= self.turn.swept(robot) - 0.2]
        if not len(ahead):
            return False
        need = c.robot_circumradius + c.arc_margin
        obstacles = getattr(self.world, "obstacles", None)
        grid = obstacles() if obstacles is not None else None
        if grid is None:
            return not m.maps.clear_of_map_obstacles(ahead[:, :2], need).all()
        blocked = m.unmapped.blocked_cells(grid) & m.maps.inner_area()     # not the virtual walls' cells
        return any(not is_clear(p, blocked, m.grid, need) for p in ahead[:, :2])

    def _hand_back(self, why: str) -> Status:
        m = self.mission
        m.log(f"pose {m.pose_index}: arc {why}; stop, turn, go instead")
        self._stop()
        return Status.SUCCESS

    def update(self) -> Status:
        m = self.mission
        if self.tracker is None:
            return Status.SUCCESS
        robot = self.world.robot_pose()
        if robot is None:
            return self._hand_back("without a robot pose")
        age = getattr(self.world, "odometry_age", lambda: None)()
        if age is not None and age > self.STALE_ODOMETRY:
            return self._hand_back(f"on stale odometry ({age:.1f} s old)")
        if not self.driving:
            if self._blocked_ahead(robot):
                return self._hand_back("blocked by an obstacle")
            self.nav.cancel()                  # the lane end's goal: the arc replaces its stop
            m.nav_goal = None
            m.state = "turning"
            self.driving = True
        elif m.now() - self.checked >= self.CHECK_PERIOD:
            self.checked = m.now()
            if self._blocked_ahead(robot):
                return self._hand_back("blocked by an obstacle")
        if m.now() - self.started > 3.0 * math.pi / m.config.arc_rate:
            return self._hand_back("timed out")
        v, w, state = self.tracker.command(robot)
        if state == "lost":
            return self._hand_back("lost (the robot is off its circle)")
        if state == "done":
            # No stop: straight on at the arc's speed until the navigation's first command
            # (the yaw rate ramps down meanwhile: finish_angle allows for that turn), and
            # the next lane's start counts as reached (DrivePose: m.arc_landed).
            self.nav.nudge(self.last_v, 0.0)
            self.driving = False
            m.arc_landed = m.pose_index
            m.arcs_driven += 1
            return Status.SUCCESS
        self.last_v = v
        self.nav.nudge(v, w)
        return Status.RUNNING

    def _stop(self) -> None:
        if self.driving:
            self.nav.nudge(0.0, 0.0)
        self.driving = False

    def terminate(self, new_status: Status) -> None:
        if new_status != Status.SUCCESS:
            self._stop()
