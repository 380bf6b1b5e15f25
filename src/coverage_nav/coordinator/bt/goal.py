"""The mission's first leaves: the goal checked against the map (``CheckGoal``) and its
area cut into sub-areas (``SplitArea``, ``stages.subareas``)."""
from __future__ import annotations

import numpy as np
from py_trees.common import Status

from coverage_nav.coordinator.bt.leaf import MissionBehaviour
from coverage_nav.coordinator.stages.area_check import MissionError, check_goal
from coverage_nav.coordinator.stages.subareas import split_goal


class CheckGoal(MissionBehaviour):
    """Refuses a goal that cannot run (bad area, unknown algorithm, no navigation server);
    SUCCESS: the area mask is set and the mission clock starts."""

    def update(self) -> Status:
        m = self.mission
        m.state = "checking"
        try:
            m.area_mask = check_goal(m.goal, m.grid, m.config)
        except MissionError as exc:
            m.abort(str(exc))
            return Status.FAILURE
        if not self.nav.available():
            m.abort(f"no navigation action server for '{m.goal.navigation}'")
            return Status.FAILURE
        m.started_at = m.now()
        return Status.SUCCESS


class SplitArea(MissionBehaviour):
    """Cuts the area into sub-areas, the snake starting near the robot."""

    def update(self) -> Status:
        m = self.mission
        pose = self.world.robot_pose()
        m.subareas, m.subarea_masks = split_goal(m.goal, m.grid, m.area_mask, m.config,
                                                 start=None if pose is None else pose[:2])
        m.failures = np.zeros(m.grid.data.shape, np.uint8)
        m.log(f"{m.subarea_count} sub-areas")
        return Status.SUCCESS
