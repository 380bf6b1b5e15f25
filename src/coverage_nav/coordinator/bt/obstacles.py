"""Leaves that keep the pose clear of what blocks it now (``stages.clearance``): the pose
moved off an obstacle or refused (``ClearOfObstacles``, again before a retry with more
turn room), and the wait for an obstacle to move (``BlockedWait``)."""
from __future__ import annotations

import numpy as np
from py_trees.common import Status

from coverage_nav.coordinator.bt.leaf import MissionBehaviour
from coverage_nav.coordinator.stages.clearance import blocked_for_long, clearance_needed, cleared_pose
from coverage_nav.coordinator.stages.turn_room import keep_turn_room


class ClearOfObstacles(MissionBehaviour):
    """Checks the current pose against what blocks the robot now (the map and the
    costmap's obstacles the map lacks, ``stages.clearance``): a pose too near one is
    moved off it (the turn room where the robot turns in place, ``obstacle_clearance``
    elsewhere); FAILURE when it cannot be (inside an unmapped box, under a person): the
    retry waits for a moving obstacle, then the pose is skipped. Without this, move_base
    spends a minute of recoveries on each such pose."""

    retry = False

    def update(self) -> Status:
        m, c = self.mission, self.mission.config
        pose = m.poses[m.pose_index]
        if self.retry and m.corners[m.pose_index] and c.turn_clearance > 0 and c.retry_room > 0:
            # The first try ended stuck or refused: the robot stops near the pose, often too
            # near the walls to turn there; the retry's turn pose leaves it more room.
            pose = keep_turn_room(pose.reshape(1, 3), np.ones(1, bool), m.goal.area,
                                  c.turn_clearance + c.retry_room, c.corner_turn_clearance + c.retry_room)[0]
        if c.obstacle_clearance <= 0:
            m.poses[m.pose_index] = pose
            return Status.SUCCESS
        m.note_blocked(m.unmapped.blocked_cells(self.world.obstacles()))
        moved = cleared_pose(m, m.pose_index, pose)
        m.static_block = moved is None and blocked_for_long(m, pose[:2], clearance_needed(m, m.pose_index) + 0.05)
        if moved is None:
            kind = "an obstacle there for a while: skipped" if m.static_block else "an obstacle"
            m.log(f"pose {m.pose_index} at ({pose[0]:.2f}, {pose[1]:.2f}): blocked by {kind}")
            return Status.FAILURE
        m.poses[m.pose_index] = moved
        return Status.SUCCESS


class ClearOfObstaclesAgain(ClearOfObstacles):
    """ClearOfObstacles before a retry: a turn pose also gets ``retry_room`` more room."""

    retry = True

class BlockedWait(MissionBehaviour):
    """Waits ``blocked_wait`` s (a person or machine may move off the pose); FAILURE at
    once (the pose is skipped) when what blocks it has been there that long already,
    SUCCESS at once after a stall (the robot stood still for stall_time already)."""

    def initialise(self) -> None:
        self.mission.state = "waiting"
        self.since = self.mission.now()

    def update(self) -> Status:
        m = self.mission
        if m.static_block:
            m.static_block = False
            return Status.FAILURE
        if m.retry_now:
            m.retry_now = False
            return Status.SUCCESS
        return Status.SUCCESS if m.now() - self.since >= m.config.blocked_wait else Status.RUNNING
