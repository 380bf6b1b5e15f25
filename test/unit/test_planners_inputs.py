"""Bad inputs of the coverage planners: errors that say what is wrong, and the hard
cases the paper's planners missed (start in an obstacle, a target smaller than the robot)."""
import importlib.util

import numpy as np
import pytest

from coverage_nav.evaluation.metrics import check_plan, covered_by
from coverage_nav.coverage import CoverageFootprint
from coverage_nav.planners import ALGORITHMS, PlanningError, get_planner, plan
from coverage_nav.planners.base import CoverageProblem
from coverage_nav.planners.common import prepare
from planner_rooms import ROOMS, START

AVAILABLE = [n for n in ALGORITHMS if importlib.util.find_spec(f"coverage_nav.planners.{n}")]


def test_unknown_algorithm_error_lists_the_six_names():
    with pytest.raises(PlanningError) as err:
        plan(CoverageProblem(grid=ROOMS["rectangle"]()), "spiral")
    for name in ALGORITHMS:
        assert name in str(err.value)


@pytest.mark.parametrize("area, words", [
    ([], "empty"),
    ([[1.0, 1.0], [3.0, 3.0], [3.0, 1.0], [1.0, 3.0]], "not a simple polygon"),
    ([[1.0, 1.0], [2.0, 2.0]], "at least 3 points"),
    ([[50.0, 50.0], [60.0, 50.0], [60.0, 60.0]], "outside the map"),
])
@pytest.mark.parametrize("algorithm", AVAILABLE)
def test_bad_area_polygon_raises_planning_error(algorithm, area, words):
    problem = CoverageProblem(grid=ROOMS["rectangle"](), area=area, start=START)
    with pytest.raises(PlanningError, match=words):
        get_planner(algorithm)(problem)


def test_area_without_free_cell_raises_planning_error():
    grid = ROOMS["pillar"]()
    pillar = [[2.15, 1.65], [2.85, 1.65], [2.85, 2.35], [2.15, 2.35]]   # inside the pillar
    with pytest.raises(PlanningError, match="no free cell"):
        prepare(CoverageProblem(grid=grid, area=pillar, start=START))


def test_area_narrower_than_the_robot_raises_planning_error():
    grid = ROOMS["rectangle"]()
    strip = [[1.0, 1.0], [4.0, 1.0], [4.0, 1.3], [1.0, 1.3]]            # 0.3 m wide
    with pytest.raises(PlanningError, match="too narrow"):
        prepare(CoverageProblem(grid=grid, area=strip, start=START, robot_radius=0.3))


def test_bad_radius_raises_planning_error():
    with pytest.raises(PlanningError, match="robot_radius"):
        prepare(CoverageProblem(grid=ROOMS["rectangle"](), robot_radius=-1.0))


@pytest.mark.parametrize("algorithm", AVAILABLE)
def test_start_in_obstacle_plans_from_nearest_free_start_with_warning(algorithm):
    grid = ROOMS["pillar"]()
    problem = CoverageProblem(grid=grid, start=(2.5, 2.0, 0.0))        # pillar centre
    result = get_planner(algorithm)(problem)
    warnings = result.diagnostics["warnings"]
    assert any("inside an obstacle" in w and "nearest free start" in w for w in warnings)
    x, y = result.diagnostics["start_used"]
    assert np.hypot(x - 2.5, y - 2.0) < 1.0            # just outside the 0.8 m pillar + robot
    assert check_plan(problem, result.poses)["outside"] == []


@pytest.mark.parametrize("algorithm", AVAILABLE)
def test_target_smaller_than_robot_still_gets_a_covering_plan(algorithm):
    grid = ROOMS["rectangle"]()
    target = np.zeros(grid.data.shape, bool)
    target[6:9, 50:53] = True                          # 15 cm square against the wall
    problem = CoverageProblem(grid=grid, target=target, start=START)
    result = get_planner(algorithm)(problem)
    covered = covered_by(grid, result.poses, CoverageFootprint(radius=problem.coverage_radius))
    assert covered[target].all()
    assert check_plan(problem, result.poses)["disconnected"] == []
