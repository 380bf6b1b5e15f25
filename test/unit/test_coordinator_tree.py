"""The mission tree ticked tick by tick with scripted stand-ins (no ROS): sub-areas one
after the other, re-planning what was missed, waiting for and skipping blocked poses,
skipping covered poses, max_replans, pose timeout, cancel, bad goals."""
import math
import os
import sys

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

sys.path.insert(0, os.path.dirname(__file__))
from coordinator_fakes import AREA, Clock, FakePlanner, FakeWorld, free_grid, lanes  # noqa: E402

from coverage_nav.coordinator.bt.tree import create_root  # noqa: E402
from coverage_nav.coordinator.config import MissionConfig  # noqa: E402
from coverage_nav.coordinator.interfaces import PlanAnswer  # noqa: E402
from coverage_nav.coordinator.mission import MissionGoal, MissionState  # noqa: E402

DT = 0.1


def make(area=AREA, algorithm="boustrophedon", subarea_size=2.0, world_kw=None,
         planner_answer=None, **config):
    grid = free_grid()
    clock = Clock()
    # The tree's branches on an ideal robot: poses stay where the planner put them (the
    # turn room a real robot's in-place turns need is tested in test_mission_cores).
    cfg = MissionConfig(**{"blocked_wait": 2.0, "pose_timeout": 20.0, "lane_offset": 0.42,
                           "pass_distance": 0.35, "drive_runs": False,
                           "turn_clearance": 0.0, "headland": False, **config})
    mission = MissionState(MissionGoal(np.asarray(area, float), algorithm, "move_base", subarea_size),
                           grid, cfg, clock=clock)
    world = FakeWorld(grid, **(world_kw or {}))
    planner = FakePlanner(grid, planner_answer)
    root = create_root(mission, planner, world, world)
    return root, mission, world, planner, clock


def patch(x, y, half=0.4):
    """Cells of a square around (x, y) (a parked machine's)."""
    grid = free_grid()
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    return (np.abs(xs - x) < half) & (np.abs(ys - y) < half)


def run(root, world, clock, max_ticks=20000, until=None):
    for _ in range(max_ticks):
        root.tick_once()
        if root.status != Status.RUNNING or (until and until()):
            return root.status
        world.step(DT)
        clock.t += DT
    raise AssertionError("the mission did not end")


def test_tree_is_named_and_renders():
    root, *_ = make()
    text = py_trees.display.ascii_tree(root)
    for name in ("CoverageMission", "SubAreaLoop", "ReplansLeft?", "ComputeTarget", "PlanCoverage",
                 "DrivePose", "BlockedWait", "SkipPose", "NextSubArea"):
        assert name in text


def test_every_subarea_is_planned_driven_and_left_when_covered():
    root, mission, world, planner, clock = make()
    assert run(root, world, clock) == Status.SUCCESS
    assert mission.subarea_count == 4 and mission.subarea_index == 4
    assert world.coverage.percent() > 99.0
    # One plan per sub-area, each target inside its own tile: nothing left to re-plan.
    assert len(planner.requests) == 4 and mission.replans == 0
    for target, sub in zip(planner.requests, mission.subarea_masks):
        assert (target & ~sub).sum() <= (target.sum() * 0.5)    # grown crumbs may cross
        assert (target & sub).sum() > 0.5 * sub.sum()
    assert mission.poses_skipped_failed == 0 and mission.poses_reached > 0


def test_each_subarea_drives_its_headland_before_the_planner_plans_the_rest():
    root, mission, world, planner, clock = make(headland=True, headland_offset=0.5)
    assert run(root, world, clock) == Status.SUCCESS
    kinds = [(p["subarea"], p.get("kind", "planner")) for p in mission.plans]
    # Every sub-area of the 4 m square touches the outline: its headland comes first.
    firsts = {}
    for sub, kind in kinds:
        firsts.setdefault(sub, kind)
    assert firsts == {0: "headland", 1: "headland", 2: "headland", 3: "headland"}
    heads = np.vstack([np.asarray(p["poses"]) for p in mission.plans if p.get("kind") == "headland"])
    edge = np.minimum.reduce([heads[:, 0], heads[:, 1], 4.0 - heads[:, 0], 4.0 - heads[:, 1]])
    assert np.all((edge >= 0.49) & (edge <= 0.51 + 1e-9))   # turn room is off in these tests
    assert world.coverage.percent() > 99.0
    # In 2 m tiles the headlands (discs reach 1.08 m in) leave the planner crumbs: at most
    # one plan and a re-plan of them per sub-area.
    assert len(planner.requests) <= 8 and mission.replans <= 4


def test_what_an_obstacle_made_the_robot_miss_is_replanned():
    # The first two attempts at any pose near (1, 1) fail (a machine parked there),
    # afterwards it has gone: the re-plan covers the gap.
    near = lambda p: abs(p[0] - 1.0) < 0.6 and abs(p[1] - 1.0) < 0.6  # noqa: E731
    state = {"gone": False}

    def fail(pose, attempt):
        return near(pose) and not state["gone"]

    parked = patch(1.0, 1.0)
    root, mission, world, planner, clock = make(world_kw={"fail": fail, "parked": parked},
                                                exclude_after_failures=255)
    run(root, world, clock, until=lambda: len(planner.requests) >= 2)
    state["gone"] = True
    world.parked = None
    missed = planner.requests[1]
    x, y = mission.grid.world_to_cell(1.0, 1.0)
    assert missed[y, x], "the re-plan targets the missed cells"
    assert missed.sum() < 0.5 * mission.subarea_masks[0].sum(), "only what was missed"
    assert missed.sum() > parked.sum(), "the parked patch grown to the footprint's width"
    assert run(root, world, clock) == Status.SUCCESS
    assert mission.replans >= 1 and mission.poses_skipped_failed >= 1
    assert world.coverage.percent() > 99.0


def test_blocked_pose_waits_blocked_wait_then_is_reached():
    first = {}

    def fail(pose, attempt):
        return attempt == 1 and abs(pose[0] - 1.3) < 0.26 and abs(pose[1] - 0.3) < 0.1

    root, mission, world, planner, clock = make(world_kw={"fail": fail}, blocked_wait=3.0)
    status = run(root, world, clock)
    assert status == Status.SUCCESS
    times = [t for t, text in mission.events if "goal in an obstacle" in text]
    assert times, "one pose failed once"
    retried = [p for p, n in world.attempts.items() if n >= 2]
    assert retried and mission.poses_skipped_failed == 0
    del first


def test_pose_failing_after_the_wait_is_skipped_and_counted():
    always = lambda p, a: abs(p[0] - 1.3) < 0.26 and abs(p[1] - 0.3) < 0.1  # noqa: E731
    root, mission, world, planner, clock = make(world_kw={"fail": always}, blocked_wait=1.5,
                                                max_replans=0)
    t_before = []
    assert run(root, world, clock) == Status.SUCCESS
    assert mission.poses_skipped_failed >= 1
    assert all(n == 2 for p, n in world.attempts.items() if always(p, 1)), "tried twice, not more"
    del t_before


def test_wait_lasts_blocked_wait_in_mission_time():
    sends = []

    def fail(pose, attempt):
        sends.append((clock.t, attempt))
        return abs(pose[0] - 1.3) < 0.26 and abs(pose[1] - 0.3) < 0.1 and attempt == 1

    root, mission, world, planner, clock = make(world_kw={"fail": fail}, blocked_wait=2.5)
    run(root, world, clock)
    firsts = [i for i, (_, a) in enumerate(sends) if a == 2]
    assert firsts
    k = firsts[0]
    t_retry = sends[k][0]
    t_first = max(t for t, a in sends[:k] if a == 1)
    assert 2.5 <= t_retry - t_first <= 2.5 + 3 * DT


def test_poses_already_covered_are_not_driven_to():
    def twice(target, n):
        poses = lanes(target, free_grid())
        return PlanAnswer(True, np.vstack([poses, poses]), "twice")

    root, mission, world, planner, clock = make(planner_answer=twice, subarea_size=0.0)
    assert run(root, world, clock) == Status.SUCCESS
    half = len(planner.requests) and len(mission.plans[0]["poses"]) // 2
    assert mission.poses_skipped_covered >= 0.9 * half
    assert len(world.sent) <= 1.1 * half
    # The physical limit is taken over the driven poses: the skipped second copy is not in.
    assert mission.poses_reached <= len(mission.driven) <= 1.1 * half


def test_replans_stop_at_max_replans():
    # Navigation never reaches anything near (2, 2): the planner keeps planning it.
    never = lambda p, a: abs(p[0] - 2.0) < 0.7 and abs(p[1] - 2.0) < 0.7  # noqa: E731
    root, mission, world, planner, clock = make(world_kw={"fail": never, "parked": patch(2.0, 2.0)},
                                                subarea_size=0.0, max_replans=2, exclude_after_failures=255,
                                                blocked_wait=0.2)
    assert run(root, world, clock) == Status.SUCCESS
    assert len(planner.requests) == 3 and mission.replans == 2
    assert mission.subarea_index == 1


def test_a_replan_that_drives_no_pose_is_the_last():
    # The first plan leaves the area's upper part uncovered; every re-plan offers only
    # poses over the covered lower part (each adds nothing): the same plan would come back
    # until max_replans. One such re-plan ends the sub-area.
    def lower_half(target, n):
        poses = lanes(np.ones_like(target), free_grid())
        low = poses[poses[:, 1] < 2.0]
        return PlanAnswer(True, low, "lower half")

    root, mission, world, planner, clock = make(planner_answer=lower_half, subarea_size=0.0, max_replans=5)
    assert run(root, world, clock) == Status.SUCCESS
    assert len(planner.requests) == 2, [t for t, e in mission.events]
    assert mission.poses_skipped_covered >= len(mission.plans[1]["poses"]) - 1
    assert any("drove no pose" in e for _, e in mission.events)


def test_failed_cells_leave_the_target_after_exclude_after_failures():
    never = lambda p, a: abs(p[0] - 2.0) < 0.7 and abs(p[1] - 2.0) < 0.7  # noqa: E731
    root, mission, world, planner, clock = make(world_kw={"fail": never, "parked": patch(2.0, 2.0)},
                                                subarea_size=0.0, max_replans=5, exclude_after_failures=1,
                                                blocked_wait=0.2)
    assert run(root, world, clock) == Status.SUCCESS
    assert len(planner.requests) < 6, "the unreachable patch stops being re-planned"


def test_no_plan_moves_on_to_the_next_subarea():
    def second_fails(target, n):
        if n == 1:
            return PlanAnswer(False, np.zeros((0, 3)), "no target cell can be covered")
        return PlanAnswer(True, lanes(target, free_grid()), "lanes")

    root, mission, world, planner, clock = make(planner_answer=second_fails)
    assert run(root, world, clock) == Status.SUCCESS
    assert mission.subarea_index == 4
    assert not mission.plans[1]["success"] and "no plan" in " ".join(t for _, t in mission.events)
    assert 70.0 < world.coverage.percent() < 90.0, "one sub-area of four left uncovered"


def test_planner_exception_is_a_failed_plan_not_a_crash():
    def boom(target, n):
        raise RuntimeError("service died")

    root, mission, world, planner, clock = make(planner_answer=boom)
    assert run(root, world, clock) == Status.SUCCESS
    assert all(not p["success"] and "service died" in p["message"] for p in mission.plans)


def test_pose_timeout_fails_a_pose_that_is_never_reached():
    stuck = lambda g: abs(g[0] - 1.3) < 0.26 and abs(g[1] - 0.3) < 0.1  # noqa: E731
    root, mission, world, planner, clock = make(world_kw={"stuck": stuck}, pose_timeout=4.0,
                                                blocked_wait=1.0, max_replans=0)
    assert run(root, world, clock) == Status.SUCCESS
    assert mission.poses_skipped_failed >= 1 and world.cancels >= 2
    assert any("not reached in 4 s" in t for _, t in mission.events)


def test_cancel_stops_the_active_goal():
    root, mission, world, planner, clock = make()
    run(root, world, clock, until=lambda: mission.poses_reached >= 3 and world.state == "active")
    root.stop(Status.INVALID)
    assert world.cancels == 1 and world.goal is None


@pytest.mark.parametrize("change, words", [
    ({"algorithm": "dijkstra"}, "unknown algorithm"),
    ({"area": [[10, 10], [20, 10], [20, 20]]}, "outside the map"),
    ({"area": [[1, 1], [1.5, 1], [1.5, 1.5], [1, 1.5]]}, "smaller than the robot"),
    ({"area": [[0, 0], [1, 1], [1, 0], [0, 1]]}, "not a simple polygon"),
])
def test_bad_goals_abort_with_a_reason_and_no_drive(change, words):
    root, mission, world, planner, clock = make(**change)
    assert run(root, world, clock) == Status.FAILURE
    assert words in mission.abort_reason
    assert world.sent == [] and planner.requests == []


def test_missing_navigation_server_aborts():
    root, mission, world, planner, clock = make()
    world.server_up = False
    assert run(root, world, clock) == Status.FAILURE
    assert "no navigation action server" in mission.abort_reason


def test_lost_navigation_aborts_mid_mission():
    root, mission, world, planner, clock = make()
    run(root, world, clock, until=lambda: mission.poses_reached >= 2)
    world.lost = True
    assert run(root, world, clock) == Status.FAILURE
    assert "lost" in mission.abort_reason
    assert world.cancels >= 1, "the guard's stop cancels the active goal"


def test_straight_run_poses_are_passed_without_waiting_for_the_goal():
    root, mission, world, planner, clock = make(subarea_size=0.0, pass_distance=0.3)
    run(root, world, clock, until=lambda: mission.poses_reached >= 4)
    # Goals on the straight first lane were replaced before the robot stopped at them.
    assert world.state == "active" and len(world.sent) == 4
    goal = world.sent[-1]
    assert 0.0 < np.hypot(goal[0] - world.pose[0], goal[1] - world.pose[1]) <= 0.3


def test_real_boustrophedon_planner_through_the_tree_covers_the_area():
    from coverage_nav.planners import plan
    from coverage_nav.planners.base import CoverageProblem
    grid = free_grid()

    def real(target, n):
        problem = CoverageProblem(grid=grid, area=AREA, target=target, start=(0.5, 0.5, 0.0),
                                  robot_radius=0.42, coverage_radius=0.58)
        try:
            result = plan(problem, "boustrophedon")
        except ValueError as exc:
            return PlanAnswer(False, np.zeros((0, 3)), str(exc))
        return PlanAnswer(True, result.poses, "boustrophedon")

    root, mission, world, planner, clock = make(planner_answer=real)
    assert run(root, world, clock) == Status.SUCCESS
    assert world.coverage.percent() >= 99.0


def test_a_plan_starting_where_the_robot_stands_is_not_driven_to_that_start():
    # Planners begin a plan at the start they were given: that pose is the robot itself (a
    # turn in place, often where it has no room). It is dropped; the rest is driven.
    def from_the_start(target, n):
        if n:
            return PlanAnswer(True, np.zeros((0, 3)), "nothing left")
        return PlanAnswer(True, np.array([[0.52, 0.48, 2.0], [2.0, 0.5, 0.0], [3.0, 0.5, 0.0]]), "from the start")

    root, mission, world, planner, clock = make(planner_answer=from_the_start, subarea_size=0.0)
    assert run(root, world, clock) == Status.SUCCESS
    assert len(mission.plans[0]["poses"]) == 2
    assert world.sent and all(math.hypot(g[0] - 0.5, g[1] - 0.5) > 0.3 for g in world.sent), world.sent


def test_a_lane_whose_two_ends_are_covered_is_still_driven():
    # A headland (or a ring round an obstacle) covered both ends of every lane: each end
    # pose adds nothing, but the lane between them does. Skipped, the ends had left the
    # middles to the re-plans (circuit: 85 % after the first plan, 95 % before).
    ys = [0.6, 1.5, 2.4, 3.3]
    ends = np.array([p for k, y in enumerate(ys)
                     for p in ([(0.6, y, 0.0), (3.4, y, 0.0)] if k % 2 == 0 else [(3.4, y, math.pi), (0.6, y, math.pi)])])
    root, mission, world, planner, clock = make(subarea_size=10.0, max_replans=0,
                                                planner_answer=lambda target, n: PlanAnswer(True, ends, "lanes"))
    for x in (0.6, 3.4):                                  # both ends' strips covered beforehand
        world.coverage.break_trajectory()
        for y in np.arange(-0.5, 4.5, 0.1):
            world.coverage.add_pose(x, y, 0.0)
    world.coverage.break_trajectory()
    world.pose = [0.6, 0.6, 0.0]
    assert run(root, world, clock) == Status.SUCCESS
    assert mission.replans == 0
    grid = world.grid
    xs, ys_ = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    middle = (xs > 1.5) & (xs < 2.5) & (ys_ > 0.2) & (ys_ < 3.8)
    assert world.coverage.covered[middle].mean() > 0.97
    assert mission.poses_reached >= 6
