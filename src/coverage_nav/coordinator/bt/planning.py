"""Planning leaves of the coverage-mission tree, per sub-area: whether re-plans are left
(``ReplansLeft``), what is still to cover (``ComputeTarget``, ``stages.replan_targets``) and
the planner's answer for it (``PlanCoverage``), which may be the plan asked for while the
headland was driven (``EarlyPlan``)."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from py_trees.common import Status

from coverage_nav.coordinator.bt.leaf import MissionBehaviour
from coverage_nav.coordinator.interfaces import PlanAnswer
from coverage_nav.coordinator.stages.replan_targets import best_pose_gain, coverage_target
from coverage_nav.coordinator.stages.turn_room import drivable_poses
from coverage_nav.coordinator.stages.u_turns import arc_turns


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

class ComputeTarget(MissionBehaviour):
    """What of this sub-area is still uncovered, thin gaps grown; FAILURE: nothing left."""

    def update(self) -> Status:
        m, c = self.mission, self.mission.config
        covered = self.world.covered()
        target, todo, excluded = coverage_target(m, covered, m.unmapped.planning(self.world.obstacles()))
        if int((target & todo).sum()) < c.min_gap_cells:
            m.target = None
            return Status.FAILURE
        if m.replans_here > 0:
            # Every pose of a plan for this would be skipped as adding too little (PoseCovered):
            # asking the planner cost the robot ~10 s standing at the end of simple.
            gain = best_pose_gain(m, target, covered, excluded)
            if gain < 0.9 * c.skip_new_fraction:
                m.log(f"sub-area {m.subarea_index}: no pose would add more than {100 * gain:.1f} % of its "
                      f"disc: no re-plan")
                m.target = None
                return Status.FAILURE
        m.target = target
        return Status.SUCCESS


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
        solid = m.unmapped.planning(self.world.obstacles())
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
        poses = drivable_poses(m, poses) if answer.success else poses
        # Its U-turns become arcs where they fit (the lane ends moved back for room).
        poses, arcs = arc_turns(m, poses) if answer.success else (poses, {})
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
