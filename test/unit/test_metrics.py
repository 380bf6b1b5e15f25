"""Plan metrics (docs/architecture.md §7) against values worked out by hand on tiny maps."""
import math

import numpy as np
import pytest

from coverage_nav.coverage import CoverageFootprint, stamp
from coverage_nav.evaluation.metrics import (FIGURES, check_plan, evaluate_plan, path_length,
                                             pose_separation, rotation)
from coverage_nav.gridmap import GridMap
from coverage_nav.planners.base import CoverageProblem
from coverage_nav.planners.common import prepare


def open_map(n=20, res=0.1):
    return GridMap(np.zeros((n, n), np.int8), res)


def test_figures_on_an_open_map_match_hand_values():
    # three poses 1 m apart on a 2 m × 2 m free map: an L with two quarter turns
    grid = open_map()
    problem = CoverageProblem(grid=grid, robot_radius=0.1, coverage_radius=0.3, start=(0.55, 0.55, 0))
    poses = [[0.55, 0.55, 0.0], [1.55, 0.55, math.pi / 2], [1.55, 1.55, math.pi]]
    m = evaluate_plan(problem, poses, planning_time=0.25)
    assert set(m) == set(FIGURES)
    assert m["path_length"] == pytest.approx(2.0)
    assert m["rotation"] == pytest.approx(math.pi)
    assert m["pose_separation"] == pytest.approx(1.0 / 0.6)
    assert m["n_poses"] == 3 and m["planning_time"] == 0.25
    # the discs are 10 cells apart and radius 3: disjoint, each the cells of one stamp
    one = np.zeros(grid.data.shape, np.uint8)
    stamp(one, grid, CoverageFootprint(radius=0.3), 1.05, 1.05)
    k = int(one.sum())
    assert math.pi * 2.5 ** 2 <= k <= math.pi * 3.5 ** 2
    # every cell is free; robot 1 cell: poses fit 1..18, and discs from there reach all 400
    assert m["coverage_free"] == pytest.approx(100.0 * 3 * k / 400)
    assert m["coverage_coverable"] == pytest.approx(100.0 * 3 * k / 400)


def test_rotation_wraps_heading_changes():
    poses = [[0, 0, math.radians(170)], [1, 0, math.radians(-170)], [2, 0, math.radians(170)]]
    assert rotation(poses) == pytest.approx(math.radians(40))


def test_pose_separation_of_a_single_pose_is_zero():
    assert pose_separation([[0, 0, 0]], 0.3) == 0.0


def wall_map():
    """4 m × 4 m at 0.1 m/px, a wall at column 20 from the bottom to row 29 (gap above)."""
    data = np.zeros((40, 40), np.int8)
    data[:30, 20] = 100
    return GridMap(data, 0.1)


def test_path_length_goes_around_a_wall():
    grid = wall_map()
    problem = CoverageProblem(grid=grid, robot_radius=0.1, coverage_radius=0.3, start=(1.05, 0.55, 0))
    prep = prepare(problem)
    a, b = (1.05, 0.55), (3.05, 0.55)          # cells (5, 10) and (5, 30)
    # the robot centre must pass the wall end at least 1.5 cells away: row ≥ 31.5, so the
    # shortest path is at least two straight legs to (31.5, 20.5): 2 * hypot(26.5, 10) cells
    lower = 2 * math.hypot(26.5, 10.0) * 0.1
    length = path_length(prep, [[*a, 0], [*b, 0]])
    assert lower <= length <= lower * 1.09     # 8-connected grid paths are at most ~8% longer
    assert check_plan(problem, [[*a, 0], [*b, 0]]) == {"outside": [], "disconnected": []}


def test_check_plan_flags_poses_in_obstacles_and_unreachable_steps():
    data = np.zeros((40, 40), np.int8)
    data[:, 20] = 100                          # the wall now closes the map in two halves
    grid = GridMap(data, 0.1)
    problem = CoverageProblem(grid=grid, robot_radius=0.1, coverage_radius=0.3, start=(1.05, 0.55, 0))
    poses = [[1.05, 0.55, 0], [2.05, 1.05, 0], [3.05, 0.55, 0]]   # in the wall, across it
    checks = check_plan(problem, poses)
    assert checks == {"outside": [1, 2], "disconnected": [0, 1]}


def test_footprint_mode_counts_the_robot_polygon():
    grid = open_map(40)
    square = [[0.2, 0.2], [-0.2, 0.2], [-0.2, -0.2], [0.2, -0.2]]
    problem = CoverageProblem(grid=grid, robot_radius=0.1, coverage_radius=0.3, footprint=square,
                              start=(2.05, 2.05, 0))
    m = evaluate_plan(problem, [[2.0, 2.0, 0.0]], mode="footprint")
    # a 0.4 m square covers 4 × 4 cells of 0.1 m out of 1600
    assert m["coverage_free"] == pytest.approx(100.0 * 16 / 1600)
