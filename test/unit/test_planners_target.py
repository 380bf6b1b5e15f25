"""Re-planning what was missed: with a ``target`` mask every planner plans near it only."""
import numpy as np
import pytest
from planner_rooms import RES, two_rooms

from coverage_nav.evaluation.metrics import coverage_figures
from coverage_nav.planners import ALGORITHMS, plan
from coverage_nav.planners.base import CoverageProblem

R = 0.3


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_small_target_gets_a_small_plan_next_to_it(algorithm):
    grid = two_rooms()
    target = np.zeros(grid.data.shape, bool)
    rows, cols = slice(30, 50), slice(20, 40)            # a 1 m x 1 m square in room one
    target[rows, cols] = True
    full = plan(CoverageProblem(grid=grid, start=(0.6, 0.6, 0.0), robot_radius=R,
                                coverage_radius=R), algorithm)
    problem = CoverageProblem(grid=grid, target=target, start=(0.6, 0.6, 0.0),
                              robot_radius=R, coverage_radius=R)
    result = plan(problem, algorithm)
    assert coverage_figures(problem, result.poses)[1] >= 98.0
    assert len(result.poses) <= 0.5 * len(full.poses)
    # poses that can cover the square stand within r_c of it (the first one is the start)
    x0, x1 = cols.start * RES - R, cols.stop * RES + R
    y0, y1 = rows.start * RES - R, rows.stop * RES + R
    xy = result.poses[1:, :2]
    near = (xy[:, 0] >= x0 - RES) & (xy[:, 0] <= x1 + RES) & (xy[:, 1] >= y0 - RES) & (xy[:, 1] <= y1 + RES)
    assert near.mean() >= 0.8, f"{near.mean():.2f} of the poses near the target"
