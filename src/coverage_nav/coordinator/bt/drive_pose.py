"""DrivePose: the leaf that drives the plan's current pose through the navigation (the
straight runs it drives through: ``stages.runs``; the stop before a pose near the edge:
``stages.turn_room.approach_pose``)."""
from __future__ import annotations

import math

import numpy as np
from py_trees.common import Status

from coverage_nav.coordinator.bt.leaf import MissionBehaviour
from coverage_nav.coordinator.interfaces import NAV_ACTIVE, NAV_FAILED, NAV_LOST, NAV_SUCCEEDED
from coverage_nav.coordinator.stages import runs
from coverage_nav.coordinator.stages.clearance import clearance_needed, cleared_pose, is_clear
from coverage_nav.coordinator.stages.turn_room import approach_pose


class DrivePose(MissionBehaviour):
    """Drives to the current pose. A pose on a straight run counts as reached once the
    robot is within ``pass_distance`` (the next goal then preempts this one without a
    stop); a corner pose needs the server's SUCCEEDED. FAILURE: aborted, timed out."""

    def initialise(self) -> None:
        m = self.mission
        m.state = "driving"
        self.pose = m.poses[m.pose_index]
        self.corner = bool(m.corners[m.pose_index])
        m.note_driven()
        # A pose near the area's edge reached from afar (after skipped poses, or a new
        # plan) is approached through a stop turn_clearance off the edge with the pose's
        # heading: arriving at speed and at an angle, the robot would end in the walls'
        # inscribed zone, where move_base finds no command out.
        robot = self.world.robot_pose()
        # An arc (DriveArc) just brought the robot here, moving: on along the lane.
        self.landed, m.arc_landed = m.arc_landed == m.pose_index, None
        self.approach = None if self.landed else approach_pose(m, self.pose, robot)
        goal = self.pose if self.approach is None else self.approach
        # Off the line of the run this pose starts, the robot first joins it at the pose.
        # So is a pose where the path bends a little (a run's end): driven to, not cut.
        self.joining = not self.corner and self.approach is None and not self.landed and (
            runs.off_run(m, m.pose_index, robot) or runs.bends_at(m, m.pose_index))
        if not self.corner and self.approach is None and not self.joining:
            # On a straight run the goal is the run's end (the next corner): the robot
            # drives the run at speed instead of slowing for every pose on it; the poses
            # on the way still count as each is passed.
            goal = runs.run_end(m, m.pose_index, robot)
        self.sent_at = self.checked_at = self.moved_at = m.now()
        self.moved_from = robot
        # Landed: reached already; the next pose's goal follows at once (no goal here:
        # its stop would be what the arc saved).
        self.active = not self.landed
        if self.active:
            self._send(goal)

    def _stalled(self) -> bool:
        """The robot has neither moved ``stall_distance`` nor turned ``stall_angle`` for
        ``stall_time``: stuck (a turn the walls leave no room for, a goal behind an
        obstacle). Failing now spares move_base's minute of oscillation recoveries; the
        retry drives the robot off the edge and gives a turn more room."""
        m, c = self.mission, self.mission.config
        robot = self.world.robot_pose()
        if c.stall_time <= 0 or robot is None:
            return False
        last = self.moved_from
        if (last is None or math.hypot(robot[0] - last[0], robot[1] - last[1]) >= c.stall_distance
                or abs(math.remainder(robot[2] - last[2], 2 * math.pi)) >= c.stall_angle):
            self.moved_from, self.moved_at = robot, m.now()
            return False
        return m.now() - self.moved_at > c.stall_time

    def _became_blocked(self) -> bool:
        """An obstacle seen on the way now sits on the pose and it cannot be moved off it
        (checked once a second, with a little slack so that costmap noise does not undo
        ClearOfObstacles' push). A pose that can be moved is, and re-sent when it was the
        goal: an obstacle's outline grows as the robot sees more of it."""
        m, c = self.mission, self.mission.config
        if c.obstacle_clearance <= 0 or m.now() - self.checked_at < 1.0:
            return False
        self.checked_at = m.now()
        m.note_blocked(m.unmapped.blocked_cells(self.world.obstacles()))
        need = clearance_needed(m, m.pose_index) - 0.05
        if is_clear(self.pose[:2], m.blocked, m.grid, need):
            return False
        moved = cleared_pose(m, m.pose_index, self.pose)
        if moved is None:
            return True
        was_goal = m.nav_goal is not None and np.allclose(m.nav_goal, self.pose, atol=1e-6)
        self.pose = m.poses[m.pose_index] = moved
        if was_goal:
            self._send(moved)
        return False

    def _send(self, goal) -> None:
        m = self.mission
        goal = np.asarray(goal, float)
        same = m.nav_goal is not None and np.allclose(goal, m.nav_goal, atol=1e-6)
        if not (same and self.nav.status() == NAV_ACTIVE):
            self.nav.send(goal)
        m.nav_goal = goal

    def _passed(self) -> bool:
        if self.approach is not None:
            return False
        pose = self.world.robot_pose()
        if pose is None:
            return False
        m = self.mission
        if self.landed or self._at_arc(pose):
            return True
        if self.corner:
            return False
        if self.joining:
            return runs.joined_run(m, m.pose_index, pose)
        return math.hypot(pose[0] - self.pose[0], pose[1] - self.pose[1]) <= m.config.pass_distance

    def _at_arc(self, pose) -> bool:
        """The pose is a lane's end whose U-turn is an arc and the robot is within
        ``arc_entry`` of it, still heading along the lane: DriveArc takes over from here
        (the goal is not cancelled, so the robot does not stop: DriveArc cancels it)."""
        m = self.mission
        turn = m.arcs.get(m.pose_index)
        if turn is None or getattr(self.nav, "nudge", None) is None \
                or not np.allclose(self.pose[:2], turn.start, atol=1e-6):
            return False
        if abs(math.remainder(pose[2] - turn.heading, 2 * math.pi)) > 0.35:
            return False
        along = (pose[0] - turn.start[0]) * math.cos(turn.heading) + (pose[1] - turn.start[1]) * math.sin(turn.heading)
        if math.hypot(pose[0] - turn.start[0], pose[1] - turn.start[1]) > m.config.arc_entry and along < 0:
            return False
        m.arc_pending = turn
        return True

    def update(self) -> Status:
        m = self.mission
        status = self.nav.status()
        if status == NAV_LOST:
            m.abort(f"navigation server lost: {self.nav.text()}")
            return Status.FAILURE
        if status == NAV_SUCCEEDED and self.approach is not None:
            self.approach = None                     # at the approach stop: now the pose
            # The stop is turn_clearance off the edge: a run along the edge starts with
            # joining its line, not with passing the pose at pass_distance from 0.2 m away.
            self.joining = not self.corner and runs.off_run(m, m.pose_index, self.world.robot_pose())
            self._send(self.pose)
            return Status.RUNNING
        if status == NAV_SUCCEEDED or self._passed():
            if status == NAV_SUCCEEDED and m.pose_index in m.arcs and m.arc_pending is None:
                m.log(f"pose {m.pose_index}: stopped at the lane's end, not on its arc")
            self.active = False
            m.poses_reached += 1
            return Status.SUCCESS
        if status == NAV_FAILED:
            self.active = False
            m.log(f"pose {m.pose_index}: {self.nav.text()}")
            return Status.FAILURE
        if m.now() - self.sent_at > m.config.pose_timeout:
            m.log(f"pose {m.pose_index}: not reached in {m.config.pose_timeout:.0f} s")
            return Status.FAILURE
        if self._became_blocked():
            m.log(f"pose {m.pose_index}: an obstacle appeared on it")
            return Status.FAILURE
        if self._stalled():
            m.log(f"pose {m.pose_index}: no progress in {m.config.stall_time:.0f} s")
            m.retry_now = True          # it stood still that long already: no blocked_wait
            return Status.FAILURE
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        # Only a goal still being driven to (timed out, or the tree interrupted) is
        # cancelled. A passed pose hands its goal over (active = False) so the next goal
        # replaces it without a stop; composites resetting finished leaves (INVALID) then
        # cancel nothing.
        if getattr(self, "active", False) and new_status != Status.SUCCESS:
            self.nav.cancel()
            self.mission.nav_goal = None
            self.active = False
