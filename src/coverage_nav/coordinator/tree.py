"""The coverage-mission behaviour tree (the paper's Figure fig:bt-logic), built in one
function so that the node ticks it, the tests tick it and ``--render`` prints it.

    CoverageMission (sequence)
      CheckGoal -> SplitArea -> UntilAborted (eternal guard: no abort reason)
        SubAreaLoop (selector)
          AllSubAreasDone?                           -> the mission succeeds
          NextRound (success is running: loop)
            CoverSubArea (selector)
              HeadlandFirst (sequence): PlanHeadland -> DrivePlan   (once per sub-area)
              PlanAndDrive (sequence)
                ReplansLeft? -> ComputeTarget -> PlanWatching -> DrivePlan
              NextSubArea                            (nothing left, no plan, no re-plans left)
    DrivePlan (selector, no memory: re-evaluated from its first child every tick)
      GiveWay          RUNNING while a moving person or machine would reach the robot: goal
                       cancelled, robot off the person's path, waiting until it has passed
      AllPosesDone?
      loop over VisitPose:
        DriveArc         the U-turn from the last lane's end as a half circle, when DrivePose
                         handed one over (SUCCESS at once otherwise, and when it gives up)
        ReachOrSkip (selector): PoseCovered? | (ClearOfObstacles -> DrivePose)
                                | (BlockedWait -> Unstick -> ClearOfObstacles -> DrivePose) | SkipPose
        then NextPose

    PlanWatching (parallel, done when PlanCoverage is): PlanCoverage || GiveWay (never fails)

A RUNNING GiveWay pre-empts the pose being driven (DrivePose.terminate cancels its goal);
when it fails again (no threat) VisitPose starts over: the same pose is driven again,
or the next one once this one was pre-empted ``give_way_max_preempts`` times.
While the planner works the robot stands, often at the end of a lane; the GiveWay
beside PlanCoverage gets it out of a person's way meanwhile.

Read it as the paper does (with a headland pass first, our fix for its uncovered edges):
plan a sub-area, drive it, look at what is still uncovered and
re-plan that; when the planner has nothing more to plan, go to the next sub-area.
"""
from __future__ import annotations

import py_trees
from py_trees.common import ParallelPolicy
from py_trees.composites import Parallel, Selector, Sequence
from py_trees.decorators import EternalGuard, FailureIsRunning, SuccessIsRunning

from coverage_nav.coordinator import behaviours as b
from coverage_nav.coordinator import planning as p
from coverage_nav.coordinator.drive_arc import DriveArc
from coverage_nav.coordinator.give_way import GiveWay
from coverage_nav.coordinator.mission import MissionState


def _drive_plan(leaf) -> py_trees.behaviour.Behaviour:
    reach_or_skip = Selector("ReachOrSkip", memory=True, children=[
        leaf(b.PoseCovered, "PoseCovered?"),
        Sequence("DriveIfClear", memory=True, children=[
            leaf(b.ClearOfObstacles, "ClearOfObstacles"),
            leaf(b.DrivePose, "DrivePose")]),
        Sequence("RetryWhenBlocked", memory=True, children=[
            leaf(b.BlockedWait, "BlockedWait"),
            leaf(b.Unstick, "Unstick"),
            leaf(b.ClearOfObstaclesAgain, "ClearOfObstaclesAgain"),
            leaf(b.DrivePose, "DrivePoseAgain")]),
        leaf(b.SkipPose, "SkipPose")])
    visit = Sequence("VisitPose", memory=True, children=[
        leaf(DriveArc, "DriveArc"), reach_or_skip, leaf(b.NextPose, "NextPose")])
    return Selector("DrivePlan", memory=False, children=[
        leaf(GiveWay, "GiveWay"),
        leaf(b.AllPosesDone, "AllPosesDone?"),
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
                and self.nav is not None and self.nav.status() == b.NAV_ACTIVE:
            self.nav.cancel()
            m.nav_goal = None


def create_root(mission: MissionState, planner, nav, world) -> py_trees.behaviour.Behaviour:
    """The mission tree over ``mission`` with its collaborators (see ``behaviours``).

    Ticking returns RUNNING while the mission goes on, SUCCESS when every sub-area is done
    and FAILURE when it aborted (``mission.abort_reason`` says why). Stopping the root
    (``root.stop(Status.INVALID)``) cancels whatever navigation goal is active.
    """
    def leaf(cls, name):
        return cls(name, mission, planner=planner, nav=nav, world=world)

    plan_and_drive = Sequence("PlanAndDrive", memory=True, children=[
        leaf(p.ReplansLeft, "ReplansLeft?"),
        leaf(p.ComputeTarget, "ComputeTarget"),
        _watching(leaf, "PlanWatching", leaf(p.PlanCoverage, "PlanCoverage")),
        _drive_plan(leaf)])
    headland_first = Sequence("HeadlandFirst", memory=True, children=[
        leaf(p.PlanHeadland, "PlanHeadland"), _drive_plan(leaf)])
    cover_subarea = Selector("CoverSubArea", memory=True, children=[
        headland_first, plan_and_drive, leaf(p.NextSubArea, "NextSubArea")])
    loop = Selector("SubAreaLoop", memory=False, children=[
        leaf(b.AllSubAreasDone, "AllSubAreasDone?"),
        SuccessIsRunning("NextRound", cover_subarea)])
    guard = EternalGuard("UntilAborted", loop, condition=lambda: mission.abort_reason is None)
    return _MissionSequence("CoverageMission", mission, nav, children=[
        leaf(b.CheckGoal, "CheckGoal"),
        leaf(b.SplitArea, "SplitArea"),
        guard])
