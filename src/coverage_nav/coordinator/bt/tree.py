"""The coverage-mission behaviour tree (the paper's Figure fig:bt-logic), built in one
function so that the node ticks it, the tests tick it and ``--render`` prints it.

Read it as the paper does (with a headland pass first, our fix for its uncovered edges):
plan a sub-area, drive it, look at what is still uncovered and re-plan that; when the
planner has nothing more to plan, go to the next sub-area. The stages, top to bottom
(leaves: ``bt.<file>``; the geometry they ask for: ``stages.<module>``):

  1. CheckGoal        the goal can run on this map                 bt.goal, stages.area_check
  2. SplitArea        the area cut into sub-areas                  bt.goal, stages.subareas
  3. SubAreaLoop      until every sub-area is done or the mission aborted (UntilAborted):
                      AllSubAreasDone? | CoverSubArea, again        bt.subarea_loop
     3a. HeadlandFirst   its piece of the area's outline, once     bt.headland, stages.headland
     3b. PlanAndDrive    ReplansLeft? -> ComputeTarget ->          bt.planning, stages.replan_targets,
                         PlanWatching (PlanCoverage || GiveWay)      stages.plan_requests,
                         -> DrivePlan                                stages.turn_room, stages.u_turns
     3c. NextSubArea     nothing left, no plan, no re-plans left   bt.subarea_loop
  4. DrivePlan        (after 3a and 3b) the plan, pose by pose; no memory: re-evaluated
                      from its first child every tick
     4a. GiveWay         RUNNING while a moving person or machine  bt.give_way, perception.prediction,
                         would reach the robot: goal cancelled,      motion.escape
                         robot off its path, waiting until it passed
     4b. AllPosesDone?                                             bt.pose_loop
     4c. VisitPose, for every pose:
           DriveArc      the U-turn from the last lane's end as a  bt.drive_arc, motion.arc
                         half circle, when DrivePose handed one over
           ReachOrSkip   PoseCovered?                              bt.pose_loop, stages.coverage_gain
                         | ClearOfObstacles -> DrivePose           bt.obstacles, bt.drive_pose, stages.runs
                         | BlockedWait -> Unstick ->               bt.unstick, motion.drive_off
                           ClearOfObstaclesAgain -> DrivePoseAgain
                         | SkipPose
           NextPose

A RUNNING GiveWay pre-empts the pose being driven (DrivePose.terminate cancels its goal);
when it fails again (no threat) VisitPose starts over: the same pose is driven again,
or the next one once this one was pre-empted ``give_way_max_preempts`` times.
While the planner works the robot stands, often at the end of a lane; the GiveWay
beside PlanCoverage gets it out of a person's way meanwhile.
"""
from __future__ import annotations

import py_trees
from py_trees.common import ParallelPolicy
from py_trees.composites import Parallel, Selector, Sequence
from py_trees.decorators import EternalGuard, FailureIsRunning, SuccessIsRunning

from coverage_nav.coordinator.bt.drive_arc import DriveArc
from coverage_nav.coordinator.bt.drive_pose import DrivePose
from coverage_nav.coordinator.bt.give_way import GiveWay
from coverage_nav.coordinator.bt.goal import CheckGoal, SplitArea
from coverage_nav.coordinator.bt.headland import PlanHeadland
from coverage_nav.coordinator.bt.obstacles import BlockedWait, ClearOfObstacles, ClearOfObstaclesAgain
from coverage_nav.coordinator.bt.planning import ComputeTarget, PlanCoverage, ReplansLeft
from coverage_nav.coordinator.bt.pose_loop import AllPosesDone, NextPose, PoseCovered, SkipPose
from coverage_nav.coordinator.bt.subarea_loop import AllSubAreasDone, NextSubArea
from coverage_nav.coordinator.bt.unstick import Unstick
from coverage_nav.coordinator.interfaces import NAV_ACTIVE
from coverage_nav.coordinator.mission import MissionState


def create_root(mission: MissionState, planner, nav, world) -> py_trees.behaviour.Behaviour:
    """The mission tree over ``mission`` with its collaborators (``coordinator.interfaces``).

    Ticking returns RUNNING while the mission goes on, SUCCESS when every sub-area is done
    and FAILURE when it aborted (``mission.abort_reason`` says why). Stopping the root
    (``root.stop(Status.INVALID)``) cancels whatever navigation goal is active.
    """
    def leaf(cls, name):
        return cls(name, mission, planner=planner, nav=nav, world=world)

    # 3. Sub-area by sub-area, until all are done or the mission aborted.
    loop = Selector("SubAreaLoop", memory=False, children=[
        leaf(AllSubAreasDone, "AllSubAreasDone?"),
        SuccessIsRunning("NextRound", _cover_subarea(leaf))])
    guard = EternalGuard("UntilAborted", loop, condition=lambda: mission.abort_reason is None)
    return _MissionSequence("CoverageMission", mission, nav, children=[
        leaf(CheckGoal, "CheckGoal"),             # 1.
        leaf(SplitArea, "SplitArea"),             # 2.
        guard])


def _cover_subarea(leaf) -> py_trees.behaviour.Behaviour:
    """3a-3c: the headland once, then plan and drive what is left while re-plans are left;
    then the next sub-area."""
    headland_first = Sequence("HeadlandFirst", memory=True, children=[
        leaf(PlanHeadland, "PlanHeadland"), _drive_plan(leaf)])
    plan_and_drive = Sequence("PlanAndDrive", memory=True, children=[
        leaf(ReplansLeft, "ReplansLeft?"),
        leaf(ComputeTarget, "ComputeTarget"),
        _watching(leaf, "PlanWatching", leaf(PlanCoverage, "PlanCoverage")),
        _drive_plan(leaf)])
    return Selector("CoverSubArea", memory=True, children=[
        headland_first, plan_and_drive, leaf(NextSubArea, "NextSubArea")])


def _drive_plan(leaf) -> py_trees.behaviour.Behaviour:
    """4: the plan pose by pose, a GiveWay before every tick of it."""
    reach_or_skip = Selector("ReachOrSkip", memory=True, children=[
        leaf(PoseCovered, "PoseCovered?"),
        Sequence("DriveIfClear", memory=True, children=[
            leaf(ClearOfObstacles, "ClearOfObstacles"),
            leaf(DrivePose, "DrivePose")]),
        Sequence("RetryWhenBlocked", memory=True, children=[
            leaf(BlockedWait, "BlockedWait"),
            leaf(Unstick, "Unstick"),
            leaf(ClearOfObstaclesAgain, "ClearOfObstaclesAgain"),
            leaf(DrivePose, "DrivePoseAgain")]),
        leaf(SkipPose, "SkipPose")])
    visit = Sequence("VisitPose", memory=True, children=[
        leaf(DriveArc, "DriveArc"), reach_or_skip, leaf(NextPose, "NextPose")])
    return Selector("DrivePlan", memory=False, children=[
        leaf(GiveWay, "GiveWay"),
        leaf(AllPosesDone, "AllPosesDone?"),
        SuccessIsRunning("EveryPose", visit)])


def _watching(leaf, name: str, work) -> py_trees.behaviour.Behaviour:
    """``work`` (a slow leaf: the planner call) with a GiveWay beside it: the robot stands
    still meanwhile, often at a lane's end, and must still get out of a person's way.
    Ends when ``work`` ends, with its status; the GiveWay never fails it."""
    watch = FailureIsRunning(name + "Watch", leaf(GiveWay, "GiveWay"))
    return Parallel(name, policy=ParallelPolicy.SuccessOnSelected([work], synchronise=False),
                    children=[work, watch])


class _MissionSequence(Sequence):
    """The root: stopped (a cancelled mission), it also cancels a navigation goal no leaf
    owns any more, one a passed pose handed over to the next that was not sent yet."""

    def __init__(self, name, mission, nav, children):
        super().__init__(name, memory=True, children=children)
        self.mission, self.nav = mission, nav

    def terminate(self, new_status) -> None:
        super().terminate(new_status)
        m = self.mission
        if new_status == py_trees.common.Status.INVALID and m.nav_goal is not None \
                and self.nav is not None and self.nav.status() == NAV_ACTIVE:
            self.nav.cancel()
            m.nav_goal = None
