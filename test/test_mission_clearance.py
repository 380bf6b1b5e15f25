"""Poses kept clear of obstacles the plan did not know (coordinator.clearance and the
tree's ClearOfObstacles): pushed off an obstacle beside them, refused inside one, and in
the tree never sent to move_base when blocked."""
import math
import os
import sys

import numpy as np
from py_trees.common import Status

sys.path.insert(0, os.path.dirname(__file__))
from coordinator_fakes import free_grid  # noqa: E402
from test_coordinator_tree import make, patch, run  # noqa: E402

from coverage_nav.coordinator import clearance  # noqa: E402

BOX = patch(2.0, 2.0, half=0.5)          # a 1 m unmapped box in the middle of the 4 m area


def _box_distance(xy):
    """m from ``xy`` to the 1 m box round (2, 2)."""
    dx, dy = max(abs(xy[0] - 2.0) - 0.5, 0.0), max(abs(xy[1] - 2.0) - 0.5, 0.0)
    return math.hypot(dx, dy)


def test_nearest_blocked_cell_and_off_grid_cells_count_as_blocked():
    grid = free_grid()
    d, cell = clearance.nearest_blocked((2.0, 3.0), BOX, grid, 1.0)
    assert abs(d - 0.5) <= grid.resolution and abs(cell[0] - 2.0) <= 0.05
    assert clearance.nearest_blocked((2.0, 3.6), BOX, grid, 0.5) == (math.inf, None)
    # The map ends at 4.5 m: a pose 0.2 m from its end has an obstacle 0.2 m away.
    d, _ = clearance.nearest_blocked((4.3, 1.0), np.zeros_like(BOX), grid, 0.5)
    assert d < 0.25


def test_pose_beside_the_box_is_pushed_to_the_clearance_and_keeps_its_heading():
    grid = free_grid()
    moved = clearance.clear_pose((2.0, 2.8, 1.0), BOX, grid, need=0.66, max_shift=0.5)
    assert moved is not None and moved[2] == 1.0
    assert 0.66 <= _box_distance(moved[:2]) <= 0.66 + 2 * grid.resolution
    assert abs(moved[0] - 2.0) < 0.05, "straight away from the box"


def test_pose_already_clear_is_unchanged():
    grid = free_grid()
    pose = (0.6, 0.6, 0.3)
    assert np.allclose(clearance.clear_pose(pose, BOX, grid, 0.66, 0.5), pose)


def test_pose_inside_the_box_or_too_deep_to_push_is_blocked():
    grid = free_grid()
    assert clearance.clear_pose((2.0, 2.0, 0.0), BOX, grid, 0.46, 0.5) is None
    assert clearance.clear_pose((2.0, 2.45, 0.0), BOX, grid, 0.66, 0.5) is None   # 0.7 m needed
    # A 1 m gap between two boxes has no room for a 0.66 m clearance on both sides.
    gap = patch(1.0, 2.0, 0.5) | patch(3.0, 2.0, 0.5)
    assert clearance.clear_pose((2.0, 2.0, 0.0), gap, grid, 0.66, 0.5) is None


def test_blocked_cells_are_the_map_obstacles_and_the_unmapped_ones():
    grid = free_grid()
    data = grid.data.copy()
    data[0:5, :] = 100
    grid = grid.like(data)
    blocked = clearance.blocked_cells(grid, BOX)
    assert blocked[0:5].all() and blocked[BOX].all()
    assert blocked.sum() == BOX.sum() + 5 * grid.width
    assert clearance.blocked_cells(grid, None).sum() == 5 * grid.width


def test_the_tree_never_sends_a_pose_inside_an_unmapped_box_and_covers_round_it():
    root, mission, world, planner, clock = make(world_kw={"unmapped": BOX})
    assert run(root, world, clock) == Status.SUCCESS
    # Every goal sent kept the driving clearance from the box (less a cell: the push
    # measures from the box cells' centres).
    nearest = min(_box_distance(g) for g in world.sent)
    assert nearest >= mission.config.obstacle_clearance - 0.05, nearest
    assert mission.poses_skipped_failed > 0
    assert any("blocked by an obstacle" in text for _, text in mission.events)
    # Poses beside the box were moved, not dropped: the ring round the box is covered.
    around = patch(2.0, 2.0, half=1.1) & ~patch(2.0, 2.0, half=0.55)
    cov = world.covered()
    assert cov[around].mean() > 0.95, cov[around].mean()
    assert world.coverage.percent() > 90.0


def test_clearance_off_sends_poses_into_the_box():
    root, mission, world, planner, clock = make(world_kw={"unmapped": BOX}, obstacle_clearance=0.0)
    assert run(root, world, clock) == Status.SUCCESS
    assert min(_box_distance(g) for g in world.sent) < 0.1
