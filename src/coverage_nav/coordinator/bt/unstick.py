"""Unstick: the leaf that drives the robot out of the virtual walls' inscribed zone (the
drive's command: ``motion.drive_off``)."""
from __future__ import annotations

import math

from py_trees.common import Status

from coverage_nav.coordinator.bt.leaf import MissionBehaviour
from coverage_nav.coordinator.motion.drive_off import drive_off_command
from coverage_nav.coordinator.stages.area_maps import edge_distance
from coverage_nav.coordinator.stages.clearance import square_blocked


class Unstick(MissionBehaviour):
    """Drives the robot straight out of the virtual walls' inscribed zone (nearer the area's
    edge than ``unstick_distance``), where move_base finds no valid command and stays for
    good: forward or backward, whichever leads off the edge, at ``unstick_speed`` for at
    most ``unstick_time``. SUCCESS at once when the robot is not there (or the navigation
    cannot be driven directly); the retry follows."""

    def initialise(self) -> None:
        self.since = self.mission.now()
        self.driving = False

    def update(self) -> Status:
        m, c = self.mission, self.mission.config
        pose = self.world.robot_pose()
        nudge = getattr(self.nav, "nudge", None)
        if pose is None or nudge is None or c.unstick_distance <= 0:
            return Status.SUCCESS
        dist, inward = edge_distance(m.goal.area, pose[:2])
        limit = c.unstick_distance + (0.05 if self.driving else 0.0)
        if dist >= limit or m.now() - self.since > c.unstick_time:
            self._stop()
            return Status.SUCCESS
        if not self.driving:
            m.log(f"pose {m.pose_index}: robot {dist:.2f} m from the edge, driving it off")
            m.state = "unsticking"
        v, w = drive_off_command(pose[2], inward, c.unstick_speed)
        if self._obstacle_ahead(pose, v):
            # Off the virtual wall into a real one (the fountain beside circuit's area edge):
            # the drive is blind to the costmap, so it checks the map and unmapped obstacles.
            m.log(f"pose {m.pose_index}: an obstacle {'ahead' if v > 0 else 'behind'}, not driving off")
            self._stop()
            return Status.SUCCESS
        nudge(v, w)
        self.driving = True
        return Status.RUNNING

    def _obstacle_ahead(self, pose, v: float) -> bool:
        """The footprint (``unstick_half`` square) moved ``unstick_look`` along the drive
        covers a map or unmapped obstacle cell inside the area, two cells or more from its
        edge: nearer are the virtual walls the drive leaves (the costmap marks their scan
        hits in the cells the edge runs through; counted, they kept a robot stuck parallel
        to a wall from driving off it for good)."""
        m, c = self.mission, self.mission.config
        obstacles = getattr(self.world, "obstacles", None)
        if c.unstick_half <= 0 or m.grid is None or obstacles is None:
            return False
        blocked = m.unmapped.blocked_cells(obstacles()) & m.maps.inner_area()
        d = math.copysign(c.unstick_look, v)
        return square_blocked(pose[0] + d * math.cos(pose[2]), pose[1] + d * math.sin(pose[2]),
                              pose[2], c.unstick_half, blocked, m.grid)

    def _stop(self) -> None:
        if self.driving and getattr(self.nav, "nudge", None) is not None:
            self.nav.nudge(0.0, 0.0)
        self.driving = False

    def terminate(self, new_status: Status) -> None:
        self._stop()
