"""Time the robot stands still between plans: a sub-area's first plan asked for while its
headland is driven (bt.planning.EarlyPlan), and covered poses skipped in one tick
(PoseCovered). Fake planner, navigation and world (coordinator_fakes), no ROS."""
import numpy as np
from py_trees.common import Status

from coordinator_fakes import free_grid
from coverage_nav.coordinator.bt.pose_loop import PoseCovered
from test_coordinator_tree import DT, make, run


def _headland_mission(**kw):
    return make(subarea_size=0.0, headland=True, headland_offset=0.45, headland_step=1.0,
                world_kw={"start": (0.5, 0.5, 0.0)}, **kw)


def _ticks_until(root, world, clock, until, max_ticks=5000):
    for k in range(max_ticks):
        root.tick_once()
        if until():
            return k
        world.step(DT)
        clock.t += DT
    raise AssertionError("never happened")


def test_the_first_plan_is_asked_for_with_the_headland_and_taken_without_a_second_request():
    root, mission, world, planner, clock = _headland_mission()
    _ticks_until(root, world, clock, lambda: bool(mission.plans))
    assert len(planner.requests) == 1, "asked for when the headland was planned"
    assert run(root, world, clock) == Status.SUCCESS, mission.events
    first = [p for p in mission.plans if p.get("kind") != "headland"][0]
    assert first["success"] and len(first["poses"]) > 5
    # One request per coverage plan: the early one was taken, not asked for again.
    assert len(planner.requests) == len([p for p in mission.plans if p.get("kind") != "headland"])
    assert world.coverage.percent() >= 95.0
    assert any("(asked for at the headland)" in t for _, t in mission.events), mission.events


def test_an_unmapped_obstacle_seen_on_the_headland_sends_the_first_plan_again():
    root, mission, world, planner, clock = _headland_mission()
    _ticks_until(root, world, clock, lambda: bool(mission.plans))
    grid = free_grid()
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    world.unmapped = (np.abs(xs - 2.0) < 0.3) & (np.abs(ys - 2.0) < 0.3)   # a box, seen now
    assert run(root, world, clock) == Status.SUCCESS, mission.events
    coverage_plans = [p for p in mission.plans if p.get("kind") != "headland"]
    assert len(planner.requests) == len(coverage_plans) + 1      # the early one was dropped
    assert not planner.requests[1][world.unmapped].any(), "the box is out of the new target"
    assert any("dropped: the unmapped obstacles changed" in t for _, t in mission.events), mission.events


def test_the_early_plan_can_be_turned_off():
    root, mission, world, planner, clock = _headland_mission(early_plan=False)
    _ticks_until(root, world, clock, lambda: bool(mission.plans))
    assert len(planner.requests) == 0


def test_covered_poses_in_a_row_are_skipped_in_one_tick():
    root, mission, world, planner, clock = make(subarea_size=0.0)
    poses = np.array([[0.5 + 0.4 * k, 1.0, 0.0] for k in range(6)] + [[3.3, 1.0, 0.0]])
    for x, y, _ in poses[:6]:
        world.coverage.add_pose(x, y, 0.0)
    _ticks_until(root, world, clock, lambda: bool(mission.plans))   # goal checked, area split
    mission.target = mission.subarea_masks[0].copy()
    mission.set_plan(poses)
    mission.poses_skipped_covered = 0
    leaf = PoseCovered("PoseCovered?", mission, world=world)
    leaf.tick_once()
    assert leaf.status == Status.SUCCESS
    assert mission.pose_index == 5 and mission.poses_skipped_covered == 6   # NextPose moves on to 6
    mission.pose_index = 6
    leaf.tick_once()
    assert leaf.status == Status.FAILURE and mission.pose_index == 6        # uncovered: driven


def test_a_speck_seen_on_the_headland_keeps_the_first_plan():
    # A few cells (a wall's speck the localizer's error made) differ: no second request.
    root, mission, world, planner, clock = _headland_mission()
    _ticks_until(root, world, clock, lambda: bool(mission.plans))
    grid = free_grid()
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    world.unmapped = (np.abs(xs - 2.0) < 0.1) & (np.abs(ys - 2.0) < 0.1)   # 4 x 4 cells
    assert 0 < world.unmapped.sum() <= mission.config.early_plan_tolerance_cells
    assert run(root, world, clock) == Status.SUCCESS, mission.events
    assert any("(asked for at the headland)" in t for _, t in mission.events), mission.events


def test_a_speck_gone_since_the_request_sends_the_first_plan_again():
    # Seen when the plan was asked for, gone when it is taken: the plan went round nothing.
    root, mission, world, planner, clock = _headland_mission()
    grid = free_grid()
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    world.unmapped = (np.abs(xs - 2.0) < 0.1) & (np.abs(ys - 2.0) < 0.1)
    _ticks_until(root, world, clock, lambda: bool(mission.plans))
    world.unmapped = None
    assert run(root, world, clock) == Status.SUCCESS, mission.events
    assert any("dropped: the unmapped obstacles changed (0 cells new, 16 gone)" in t for _, t in mission.events), \
        mission.events
