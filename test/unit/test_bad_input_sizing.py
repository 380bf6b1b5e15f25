"""Issue 24: a coverage request is sized before it is computed (planners/sizing.py) and
refused, naming the parameter, the estimate and the limit, in the ROS-free core that the
CLI, the /plan_coverage service and the benchmark share."""
import time

import numpy as np
import pytest

from coverage_nav.gridmap import GridMap
from coverage_nav.mapio import save_map
from coverage_nav.planners import PlanningError, plan
from coverage_nav.planners.base import CoverageProblem
from coverage_nav.planners.common import prepare
from test_bad_input_args import tool


def room(w_px, h_px, res=0.05):
    """A walled room of w_px x h_px cells."""
    data = np.zeros((h_px, w_px), np.int8)
    data[[0, -1], :] = 100
    data[:, [0, -1]] = 100
    return GridMap(data=data, resolution=res)


def problem(grid, **kw):
    return CoverageProblem(grid=grid, start=(0.5, 0.5, 0.0), **kw)


def test_a_radius_larger_than_the_map_is_refused_naming_it_and_the_diagonal():
    # 3 m x 3 m room: a 10 m disc covers it from anywhere, a unit slip; the old code planned it
    for name in ("coverage_radius", "robot_radius"):
        words = rf"{name} 10 m is larger than the map's diagonal \(4.24 m\)"
        with pytest.raises(PlanningError, match=words):
            prepare(problem(room(60, 60), **{name: 10.0}))


@pytest.mark.parametrize("value", [float("nan"), float("inf"), 0.0, -0.3])
def test_a_radius_that_is_not_a_positive_number_is_refused(value):
    with pytest.raises(PlanningError, match="coverage_radius must be a positive number"):
        prepare(problem(room(60, 60), coverage_radius=value))


def test_the_dilation_work_is_estimated_and_refused_over_the_work_budget():
    # 1 m disc (1257 cells) over the 3600 cells: 4.5e6 operations, over a budget of 1e6
    with pytest.raises(PlanningError) as err:
        prepare(problem(room(60, 60), coverage_radius=1.0, params={"work_budget": 1e6}))
    msg = str(err.value)
    assert "coverage_radius 1 m" in msg and "3600 cells" in msg
    assert "4.52e+06 cell operations" in msg and "1e+06 (params work_budget)" in msg


def test_a_disc_that_would_hang_the_planner_is_refused_at_once():
    # 100 m x 100 m at 0.05 m and a 50 m disc: 1.26e13 operations, minutes of OpenCV that
    # Ctrl-C cannot stop
    t0 = time.perf_counter()
    words = (r"coverage_radius 50 m: dilating the map's 4000000 cells by a disc of 3.14e\+06 "
             r"cells is 1.26e\+13 cell operations, over the limit of 1e\+12 \(params work_budget\)")
    with pytest.raises(PlanningError, match=words):
        prepare(problem(room(2000, 2000), coverage_radius=50.0))
    assert time.perf_counter() - t0 < 1.0


def test_grid_tsp_sizes_its_distance_matrix_against_the_memory_budget():
    # 10 m x 10 m at 0.05 m: 842 cells of 7 px -> an 842 x 842 matrix (and the TSP's copies)
    with pytest.raises(PlanningError) as err:
        plan(problem(room(200, 200), params={"memory_budget_mb": 5}), "grid_tsp")
    msg = str(err.value)
    assert "distance matrix of 842 grid cells (842 x 842)" in msg
    assert "27 MiB, over the memory budget of 5 MiB (params memory_budget_mb)" in msg


def test_grid_tsp_on_a_large_map_is_refused_before_it_allocates():
    # 1000 x 1000 cells: 20450 grid cells, a 15.6 GiB matrix (the old code asked numpy for
    # 6.2 GB at once; on the user's 4000 x 4000 cells for 1.5 TiB)
    t0 = time.perf_counter()
    words = r"20450 grid cells .* about 15.6 GiB, over the memory budget of 2 GiB"
    with pytest.raises(PlanningError, match=words):
        plan(problem(room(1000, 1000)), "grid_tsp")
    assert time.perf_counter() - t0 < 20.0


def test_the_map_itself_is_sized():
    with pytest.raises(PlanningError, match=r"the map \(400 x 320 cells\) needs about 7.81 MiB, "
                                            r"over the memory budget of 1 MiB"):
        prepare(problem(room(400, 320), params={"memory_budget_mb": 1}))


def test_a_non_finite_start_is_refused_in_the_core():
    with pytest.raises(PlanningError, match="start must be finite numbers"):
        prepare(CoverageProblem(grid=room(60, 60), start=(float("nan"), 0.5, 0.0)))


def test_the_service_answers_an_absurd_radius_with_an_error():
    srv = pytest.importorskip("coverage_nav.srv")
    from coverage_nav.ros.planner_service import handle
    defaults = {"algorithm": "grid_tsp", "robot_radius": 0.3, "coverage_radius": 0.3, "params": {}}
    req = srv.PlanCoverageRequest(coverage_radius=10.0)      # a 6 m x 4 m map
    req.start.x = req.start.y = 1.0
    resp = handle(req, room(120, 80), defaults, None, srv.PlanCoverageResponse)
    assert not resp.success
    assert "coverage_radius 10 m is larger than the map's diagonal" in resp.message


def test_plan_coverage_cli_refuses_a_100_m_radius_at_once(tmp_path):
    yml, _ = save_map(room(400, 320), str(tmp_path / "big"))
    t0 = time.perf_counter()
    proc = tool("plan_coverage", ["--map", yml, "--start", "1,1,0", "--coverage-radius", "100",
                                  "--algorithm", "all", "--no-png", "--out", str(tmp_path / "out")],
                tmp_path)
    assert proc.returncode == 1
    assert proc.stdout.count("coverage_radius 100 m is larger than the map's diagonal") == 6
    assert "Traceback" not in proc.stderr
    assert time.perf_counter() - t0 < 30.0
