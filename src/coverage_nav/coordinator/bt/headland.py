"""PlanHeadland: the sub-area's piece of the area's outline driven first, as its own plan
(``stages.headland``); meanwhile the sub-area's first coverage plan is asked for."""
from __future__ import annotations

from py_trees.common import Status

from coverage_nav.coordinator.bt.leaf import MissionBehaviour
from coverage_nav.coordinator.bt.planning import EarlyPlan
from coverage_nav.coordinator.stages.headland import headland_pieces, order_pieces
from coverage_nav.coordinator.stages.replan_targets import coverage_target
from coverage_nav.coordinator.stages.turn_room import drivable_poses


class PlanHeadland(MissionBehaviour):
    """The sub-area's piece of the area's outline, ``headland_offset`` inside it, as the
    plan (``stages.headland``); FAILURE (the planner's turn) when headlands are off,
    this sub-area had its headland, or no piece of it runs here."""

    def update(self) -> Status:
        m, c = self.mission, self.mission.config
        if not c.headland or m.subarea_index in m.headland_done:
            return Status.FAILURE
        m.headland_done.add(m.subarea_index)
        pose = self.world.robot_pose() or (0.0, 0.0, 0.0)
        pieces = headland_pieces(m.goal.area, m.subareas[m.subarea_index].polygon,
                                 c.headland_offset, c.headland_step, free=m.maps.headland_free())
        poses = order_pieces(pieces, pose)
        if len(poses):
            poses = poses[m.maps.clear_of_map_obstacles(poses[:, :2], c.headland_offset - 0.05)]
        if len(poses) == 0:
            return Status.FAILURE
        poses = drivable_poses(m, poses)
        self._ask_early(poses[-1])
        m.plans.append({"subarea": m.subarea_index, "replan": 0, "kind": "headland", "success": True,
                        "message": f"{len(pieces)} headland piece(s)", "poses": poses.tolist(),
                        "planning_time": 0.0, "expected_coverage": 0.0})
        m.target = m.subarea_masks[m.subarea_index].copy()
        m.set_plan(poses)
        m.state = "headland"
        return Status.SUCCESS

    def _ask_early(self, end) -> None:
        """The sub-area's first plan does not depend on what the headland covers (it sweeps
        all of the sub-area): asked for now, from where the headland ends, it is computed
        while the robot drives the headland (on simple the robot stood 4 s for it)."""
        m = self.mission
        m.early_request = None
        if not m.config.early_plan or self.planner is None:
            return
        solid = m.unmapped.planning(self.world.obstacles())
        target, todo, _ = coverage_target(m, None, solid)
        if int((target & todo).sum()) < m.config.min_gap_cells:
            return
        start = tuple(float(v) for v in end)
        m.early_request = EarlyPlan(m.subarea_index, target, solid, start,
                                 self.planner.request(target, start, solid))
