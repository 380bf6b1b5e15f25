"""The loop over sub-areas: the mission is done when every sub-area is
(``AllSubAreasDone``); one is left for the next when nothing more is planned there
(``NextSubArea``)."""
from __future__ import annotations

import numpy as np
from py_trees.common import Status

from coverage_nav.coordinator.bt.leaf import MissionBehaviour


class AllSubAreasDone(MissionBehaviour):
    def update(self) -> Status:
        done = self.mission.subarea_index >= self.mission.subarea_count
        if done:
            self.mission.state = "done"
        return Status.SUCCESS if done else Status.FAILURE


class NextSubArea(MissionBehaviour):
    def update(self) -> Status:
        m = self.mission
        m.log(f"sub-area {m.subarea_index} done after {m.replans_here} plan(s)")
        m.subarea_index += 1
        m.replans_here = 0
        m.target = None
        m.set_plan(np.zeros((0, 3)))
        return Status.SUCCESS
