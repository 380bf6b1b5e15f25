"""Planning leaves of the coverage-mission tree: per sub-area, what is still to cover
(``ComputeTarget``), the headland (``PlanHeadland``), the planner's answer (``PlanCoverage``),
whether re-plans are left, and the move to the next sub-area. The driving leaves are in
``coordinator.behaviours``; the tree in ``coordinator.tree``.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import cv2
import numpy as np
from py_trees.common import Status

from coverage_nav.coordinator import edges, gaps
from coverage_nav.coordinator.behaviours import MissionBehaviour, PlanAnswer


class ReplansLeft(MissionBehaviour):
    """FAILURE once the sub-area had its first plan and ``max_replans`` re-plans, or when
    its last plan drove no pose and gave none up: the same target would bring the same
    plan back (simple's runs stood 4-20 s at a time re-planning thus)."""

    def update(self) -> Status:
        m = self.mission
        if m.replans_here > 0 and m.plan_mark == m.progress():
            m.log(f"sub-area {m.subarea_index}: its last plan drove no pose (each would add "
                  "too little): no re-plan")
            return Status.FAILURE
        return Status.SUCCESS if m.replans_here <= m.config.max_replans else Status.FAILURE


def coverage_target(m, covered, solid) -> tuple:
    """(target, todo, excluded) of the current sub-area: what is uncovered (``covered``:
    None = nothing yet), less the cells ``excluded`` (under unmapped obstacles, ``solid``,
    or failed too often), thin gaps grown to a plannable size."""
    c = m.config
    region = m.subarea_masks[m.subarea_index]
    covered = np.zeros_like(region) if covered is None else covered
    # Cells under obstacles the map lacks (filled: a box's inside too) leave the target;
    # the planner gets them in its map and leaves out what it cannot reach beside them.
    excluded = m.failures >= c.exclude_after_failures
    if solid is not None and solid.shape == excluded.shape:
        excluded = excluded | solid
    todo = gaps.uncovered(region, covered, excluded)
    if m.replans_here == 0 and todo.any():
        # The first plan of a sub-area covers all of it: the headland's ragged inner
        # border (its discs' scallops) as the target's edge tilted the lanes and cut
        # rows of jogs into them. Poses the headland covered are skipped as driven.
        todo = region & ~excluded
    rc_px = c.coverage_radius / m.grid.resolution
    return gaps.grow_gaps(todo, m.area_mask & ~excluded, 2.0 * rc_px, c.min_gap_cells), todo, excluded


class ComputeTarget(MissionBehaviour):
    """What of this sub-area is still uncovered, thin gaps grown; FAILURE: nothing left."""

    def update(self) -> Status:
        m, c = self.mission, self.mission.config
        covered = self.world.covered()
        target, todo, excluded = coverage_target(m, covered, m.planning_obstacles(self.world.obstacles()))
        if int((target & todo).sum()) < c.min_gap_cells:
            m.target = None
            return Status.FAILURE
        if m.replans_here > 0:
            # Every pose of a plan for this would be skipped as adding too little (PoseCovered):
            # asking the planner cost the robot ~10 s standing at the end of simple. Poses'
            # centres keep robot_radius inside the area and off what is excluded.
            centres = cv2.erode((m.area_mask & ~excluded).astype(np.uint8),
                                gaps.disc(c.robot_radius / m.grid.resolution)).astype(bool)
            covered = np.zeros_like(target) if covered is None else covered
            gain = gaps.best_disc_gain(target & ~covered, c.coverage_radius / m.grid.resolution, centres)
            if gain < 0.9 * c.skip_new_fraction:
                m.log(f"sub-area {m.subarea_index}: no pose would add more than {100 * gain:.1f} % of its "
                      f"disc: no re-plan")
                m.target = None
                return Status.FAILURE
        m.target = target
        return Status.SUCCESS


class PlanHeadland(MissionBehaviour):
    """The sub-area's piece of the area's outline, ``headland_offset`` inside it, as the
    plan (``coordinator.edges``); FAILURE (the planner's turn) when headlands are off,
    this sub-area had its headland, or no piece of it runs here."""

    def update(self) -> Status:
        m, c = self.mission, self.mission.config
        if not c.headland or m.subarea_index in m.headland_done:
            return Status.FAILURE
        m.headland_done.add(m.subarea_index)
        pose = self.world.robot_pose() or (0.0, 0.0, 0.0)
        pieces = edges.headland_pieces(m.goal.area, m.subareas[m.subarea_index].polygon,
                                       c.headland_offset, c.headland_step, free=m.headland_free())
        poses = edges.order_pieces(pieces, pose)
        poses = poses[m.clear_of_map_obstacles(poses[:, :2], c.headland_offset - 0.05)] if len(poses) else poses
        if len(poses) == 0:
            return Status.FAILURE
        poses = m.turn_room(poses)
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
        solid = m.planning_obstacles(self.world.obstacles())
        target, todo, _ = coverage_target(m, None, solid)
        if int((target & todo).sum()) < m.config.min_gap_cells:
            return
        start = tuple(float(v) for v in end)
        m.early_request = EarlyPlan(m.subarea_index, target, solid, start,
                                 self.planner.request(target, start, solid))


@dataclass
class EarlyPlan:
    """A sub-area's first plan, asked for while its headland is driven (PlanHeadland);
    PlanCoverage takes it when nothing it was asked for has changed since."""
    subarea: int
    target: np.ndarray
    solid: np.ndarray | None
    start: tuple
    future: object

    START_TOLERANCE = 1.0   # m, the robot this near the headland's end: the plan's start holds

    def changed(self, m, target, solid, pose) -> str:
        """What changed since it was asked for ("" when nothing did: it is taken)."""
        if self.subarea != m.subarea_index or m.replans_here != 0:
            return "another plan's turn"
        # A few new obstacle cells (a speck the localizer's error made of a wall) do not make
        # another plan: the poses are checked against the obstacles as they are driven. Any
        # gone do (the plan went round a speck seen at the start: simple, two detours).
        tolerance = m.config.early_plan_tolerance_cells
        new, gone = _cells_only_in(solid, self.solid), _cells_only_in(self.solid, solid)
        if gone or new > tolerance:
            return f"the unmapped obstacles changed ({new} cells new, {gone} gone)"
        if target is None:
            return "no target"
        new, gone = _cells_only_in(target, self.target), _cells_only_in(self.target, target)
        if new or gone > tolerance:
            return f"the target changed ({new} cells new, {gone} gone)"
        if math.hypot(pose[0] - self.start[0], pose[1] - self.start[1]) > self.START_TOLERANCE:
            return "the robot is not where the headland ends"
        return ""


def _cells_only_in(a, b) -> int:
    """Cells set in mask ``a`` and not in ``b`` (None: none set)."""
    if a is None:
        return 0
    if b is None:
        return int(np.count_nonzero(a))
    return int(np.count_nonzero(a & ~b)) if a.shape == b.shape else int(a.size)


START_ECHO = 0.3    # m, a plan's first pose this near the robot's pose at the request is its start


class PlanCoverage(MissionBehaviour):
    """Asks the planner for the target; FAILURE when it has no plan (the sub-area is as
    covered as it gets) or does not answer within ``planner_timeout``."""

    def initialise(self) -> None:
        m = self.mission
        m.state = "planning"
        pose = self.world.robot_pose() or (0.0, 0.0, 0.0)
        solid = m.planning_obstacles(self.world.obstacles())
        early, m.early_request = m.early_request, None
        self.sent_at, self.sent_wall = m.now(), time.monotonic()
        self.early = False
        if early is not None:
            why = early.changed(m, m.target, solid, pose)
            if not why:
                self.start, self.future, self.early = early.start, early.future, True
                return
            early.future.cancel()
            m.log(f"sub-area {m.subarea_index}: the plan asked for at the headland is dropped: {why}")
        self.start = pose
        self.future = self.planner.request(m.target, pose, solid)

    def update(self) -> Status:
        m = self.mission
        if not self.future.done():
            if m.now() - self.sent_at > m.config.planner_timeout:
                m.log("planner timed out")
                return Status.FAILURE
            return Status.RUNNING
        try:
            answer = self.future.result()
        except Exception as exc:  # noqa: BLE001 - a failed call is a failed plan, never a crash
            answer = PlanAnswer(False, np.zeros((0, 3)), f"planner call failed: {exc}")
        answered_wall = time.monotonic()
        poses = np.asarray(answer.poses, float).reshape(-1, 3)
        if answer.success and len(poses) > 1 and math.hypot(*(poses[0, :2] - np.asarray(self.start[:2]))) < START_ECHO:
            # The plan's first pose is the start it was given (planners begin at it, or at the
            # nearest free cell): driving "to" it is a turn in place where the robot stands,
            # often in a wall's band at a headland's end, where it stalled 8 s (6 of 11 runs).
            poses = poses[1:]
        # Where the robot turns in place it needs its circumscribed circle inside the walls.
        poses = m.turn_room(poses) if answer.success else poses
        # Its U-turns become arcs where they fit (the lane ends moved back for room).
        poses, arcs = m.arc_turns(poses) if answer.success else (poses, {})
        m.plans.append({"subarea": m.subarea_index, "replan": m.replans_here,
                        "success": bool(answer.success), "message": answer.message,
                        "poses": np.asarray(poses).reshape(-1, 3).tolist(),
                        "planning_time": answer.planning_time,
                        "expected_coverage": answer.expected_coverage})
        if not answer.success or len(poses) == 0:
            m.log(f"sub-area {m.subarea_index}: no plan ({answer.message})")
            return Status.FAILURE
        # Wall time, not sim: at rtf 4 every second of it is 4 s the robot stands still.
        asked = " (asked for at the headland)" if self.early else ""
        m.log(f"plan {m.replans_here}: {len(poses)} poses, {len(arcs)} arcs; planner answered in "
              f"{answered_wall - self.sent_wall:.2f} s{asked}, turn room and arcs "
              f"{time.monotonic() - answered_wall:.2f} s (wall)")
        if m.replans_here > 0:
            m.replans += 1
        m.replans_here += 1
        m.plan_mark = m.progress()
        m.set_plan(poses, arcs)
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        # A cancelled mission must not wait for a planner answer it will not use.
        future = getattr(self, "future", None)
        if new_status == Status.INVALID and future is not None:
            future.cancel()


class NextSubArea(MissionBehaviour):
    def update(self) -> Status:
        m = self.mission
        m.log(f"sub-area {m.subarea_index} done after {m.replans_here} plan(s)")
        m.subarea_index += 1
        m.replans_here = 0
        m.target = None
        m.set_plan(np.zeros((0, 3)))
        return Status.SUCCESS
