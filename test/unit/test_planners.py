"""Contract of the six coverage planners: one checker, every algorithm, every room."""
import importlib.util

import numpy as np
import pytest

from coverage_nav.evaluation.metrics import check_plan, evaluate_plan
from coverage_nav.planners import ALGORITHMS, get_planner
from coverage_nav.planners.base import CoveragePlan, CoverageProblem
from coverage_nav.planners.common import prepare
from planner_rooms import ROOMS, START

MIN_COVERABLE = 98.0    # percent, issue 3


def _algorithms():
    """All six names; a planner whose module has not landed yet is an expected failure."""
    out = []
    for name in ALGORITHMS:
        if importlib.util.find_spec(f"coverage_nav.planners.{name}") is None:
            out.append(pytest.param(name, marks=pytest.mark.xfail(
                reason=f"planners/{name}.py has not landed yet", strict=True)))
        else:
            out.append(name)
    return out


def check_coverage_path(planner, problem: CoverageProblem, min_coverable=MIN_COVERABLE) -> dict:
    """Assert what every planner must give: (N, 3) finite poses, each in the reachable free
    configuration space, consecutive poses joined by collision-free paths, and C%
    (coverable) ≥ min_coverable. Returns the metrics."""
    plan = planner(problem)
    assert isinstance(plan, CoveragePlan)
    poses = np.asarray(plan.poses)
    assert poses.ndim == 2 and poses.shape[1] == 3 and len(poses) > 0
    assert np.isfinite(poses).all()
    assert plan.planning_time > 0
    prep = prepare(problem)
    checks = check_plan(problem, poses, prep=prep)
    assert checks["outside"] == [], f"poses outside the free configuration space: {checks['outside'][:10]}"
    assert checks["disconnected"] == [], f"steps without a collision-free path: {checks['disconnected'][:10]}"
    metrics = evaluate_plan(problem, poses, plan.planning_time, prep=prep)
    assert metrics["coverage_coverable"] >= min_coverable, metrics
    assert metrics["coverage_free"] <= metrics["coverage_coverable"] + 1e-9
    return metrics


@pytest.mark.parametrize("room", sorted(ROOMS))
@pytest.mark.parametrize("algorithm", _algorithms())
def test_plan_covers_room_without_collisions(algorithm, room):
    problem = CoverageProblem(grid=ROOMS[room](), start=START)
    metrics = check_coverage_path(get_planner(algorithm), problem)
    assert metrics["n_poses"] > 10


@pytest.mark.parametrize("algorithm", _algorithms())
def test_plan_is_deterministic_for_a_fixed_seed(algorithm):
    problem = CoverageProblem(grid=ROOMS["pillar"](), start=START, seed=3)
    first = get_planner(algorithm)(problem).poses
    second = get_planner(algorithm)(CoverageProblem(grid=ROOMS["pillar"](), start=START, seed=3)).poses
    np.testing.assert_array_equal(first, second)


@pytest.mark.parametrize("algorithm", _algorithms())
def test_plan_stays_inside_a_polygon_area(algorithm):
    grid = ROOMS["rectangle"]()
    area = [[1.0, 1.0], [3.5, 1.0], [3.5, 3.0], [1.0, 3.0]]
    problem = CoverageProblem(grid=grid, area=area, start=(1.5, 1.5, 0.0))
    check_coverage_path(get_planner(algorithm), problem)
    poses = get_planner(algorithm)(problem).poses
    assert (poses[:, 0] >= 1.0).all() and (poses[:, 0] <= 3.5).all()
    assert (poses[:, 1] >= 1.0).all() and (poses[:, 1] <= 3.0).all()
