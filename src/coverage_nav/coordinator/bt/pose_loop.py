"""Leaves of the loop over a plan's poses: done with the plan (``AllPosesDone``), a pose
that would add too little skipped (``PoseCovered``), one that failed given up
(``SkipPose``), on to the next (``NextPose``)."""
from __future__ import annotations

import math

import cv2
import numpy as np
from py_trees.common import Status

from coverage_nav.coordinator.bt.leaf import MissionBehaviour
from coverage_nav.coordinator.mission import MissionState
from coverage_nav.coordinator.stages.coverage_gain import pose_new_cells, sweep_new_cells


class AllPosesDone(MissionBehaviour):
    def update(self) -> Status:
        m = self.mission
        return Status.SUCCESS if m.pose_index >= len(m.poses) else Status.FAILURE


class PoseCovered(MissionBehaviour):
    """SUCCESS (the pose is skipped) when it would add less than ``skip_new_fraction`` of
    its coverage disc to what is still to cover, and so would the plan's way to it and on
    from it (a lane whose two ends a headland covered is still driven: circuit's lanes
    that end at the ring round its fountain were skipped, their middles left for the
    re-plans); ``transit_new_fraction`` when it is farther than ``transit_distance`` from
    the robot (the drive there covers nothing: a planner's gap poses along an edge the
    headland nearly covered, joined by diagonals across the area, cost long transits for
    slivers; a re-plan takes what is left)."""

    def update(self) -> Status:
        m = self.mission
        covered = self.world.covered()
        if covered is None or m.target is None:
            return Status.FAILURE
        todo = m.target & ~covered
        if not self._skippable(m, m.pose_index, todo):
            return Status.FAILURE
        m.poses_skipped_covered += 1
        # The covered poses after it go in the same tick: one a tick, the robot stood ~0.3 s
        # (sim, rtf 4) per pose at the end of a plan whose rest the headland had covered.
        while m.pose_index + 1 < len(m.poses) and self._skippable(m, m.pose_index + 1, todo):
            m.pose_index += 1
            m.poses_skipped_covered += 1
        return Status.SUCCESS

    def _skippable(self, m: MissionState, index: int, todo) -> bool:
        c = m.config
        if self._lane_end_of_an_arc(m, index):
            return False
        pose = m.poses[index]
        new, total = pose_new_cells(todo.shape, m.grid.resolution, m.grid.origin,
                                    pose, c.coverage_radius, todo)
        fraction = c.skip_new_fraction
        if c.transit_new_fraction > fraction:        # off by default: no TF lookup every tick
            robot = self.world.robot_pose()
            if robot is not None and math.hypot(pose[0] - robot[0], pose[1] - robot[1]) > c.transit_distance:
                fraction = c.transit_new_fraction
        if not total or new >= fraction * total:
            return False
        # The plan's segments to and from the pose (to the first: from the robot), between
        # their ends' discs, as many cells as the disc's share; their band two cells narrower
        # than the sweep (its edge cells, rasterised otherwise, stay uncovered where a lane
        # was driven). A pose before an uncovered one is skipped; one before a lane is not.
        before = m.poses[index - 1] if index > 0 else self.world.robot_pose()
        after = m.poses[index + 1] if index + 1 < len(m.poses) else None
        band = c.coverage_radius - 2.0 * m.grid.resolution
        for a, b in ((before, pose), (pose, after)):
            if a is not None and b is not None:
                seg, _ = sweep_new_cells(todo.shape, m.grid.resolution, m.grid.origin, a, b, band, todo,
                                         end_radius=c.coverage_radius)
                if seg >= fraction * total:
                    return False
        return True

    ARC_KEEP_AHEAD = 2.0    # m, a covered lane end this near ahead is driven for its arc

    def _lane_end_of_an_arc(self, m: MissionState, index: int) -> bool:
        """The pose is a lane's end with an arc to the next lane, and the robot drives that
        lane towards it, at most ARC_KEEP_AHEAD short of it: skipped (its cells covered by
        the headland), the robot stopped where it was and turned twice to reach the next
        lane (simple: 8 of 15 arcs lost so); driven, the rest of the lane costs less."""
        turn = m.arcs.get(index)
        robot = self.world.robot_pose() if turn is not None else None
        if robot is None:
            return False
        c, s = math.cos(turn.heading), math.sin(turn.heading)
        dx, dy = turn.start[0] - robot[0], turn.start[1] - robot[1]
        ahead, side = dx * c + dy * s, -dx * s + dy * c
        return (0.0 < ahead <= self.ARC_KEEP_AHEAD and abs(side) < 0.35
                and abs(math.remainder(robot[2] - turn.heading, 2.0 * math.pi)) < 0.5)

class SkipPose(MissionBehaviour):
    """Gives the pose up; its disc counts one more failure (cells failed often enough
    leave later targets: an unmapped obstacle is not planned for forever)."""

    def update(self) -> Status:
        m = self.mission
        m.poses_skipped_failed += 1
        x, y = m.poses[m.pose_index][:2]
        stamp = np.zeros_like(m.failures)
        ix, iy = m.grid.world_to_cell(x, y)
        r = m.config.coverage_radius / m.grid.resolution
        cv2.circle(stamp, (int(ix), int(iy)), int(round(r)), 1, -1)
        m.failures = np.minimum(m.failures.astype(np.int16) + stamp, 255).astype(np.uint8)
        return Status.SUCCESS


class NextPose(MissionBehaviour):
    def update(self) -> Status:
        self.mission.pose_index += 1
        return Status.SUCCESS
