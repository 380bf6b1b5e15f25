"""Planner parameters finish (none | gaps) and pose_spacing, on every algorithm.

none is the algorithm's own plan, gaps our gap-filling finish on top of it: gaps must reach
the 99.9 % goal, none must cover less and book no finishing cost; pose_spacing must make
the waypoints sparser (λ_path up) at almost the same coverage; bad values are refused
by name."""
import subprocess
import sys

import numpy as np
import pytest

from coverage_nav.evaluation.benchmark import finish_variants, parse_finishes, resolve_planner
from coverage_nav.evaluation.metrics import check_plan, evaluate_plan
from coverage_nav.paths import package_root
from coverage_nav.planners import ALGORITHMS, PlanningError, get_planner
from coverage_nav.planners.base import CoverageProblem
from coverage_nav.planners.common import FILL_GOAL, prepare
from planner_rooms import ROOMS, START


def _problem(room="two_rooms", **params):
    return CoverageProblem(grid=ROOMS[room](), start=START, params=params)


def _figures(problem, algorithm):
    plan = get_planner(algorithm)(problem)
    prep = prepare(problem)
    checks = check_plan(problem, plan.poses, prep=prep)
    assert checks["outside"] == [] and checks["disconnected"] == [], checks
    return evaluate_plan(problem, plan.poses, plan.planning_time, prep=prep), plan.diagnostics


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_gaps_reaches_the_goal_and_none_covers_less(algorithm):
    none, d_none = _figures(_problem(finish="none"), algorithm)
    gaps, d_gaps = _figures(_problem(), algorithm)          # gaps is the default
    assert FILL_GOAL == 0.999
    assert gaps["coverage_coverable"] >= 99.9, gaps
    assert none["coverage_coverable"] < gaps["coverage_coverable"], (none, gaps)
    assert none["coverage_coverable"] > 80.0, none              # still a coverage plan
    assert d_none["finish"] == "none" and d_gaps["finish"] == "gaps"
    assert d_none["finish_poses"] == 0 and d_none["finish_time_s"] == 0.0
    assert d_gaps["finish_poses"] > 0 and 0.0 < d_gaps["finish_time_s"] < 60.0
    assert none["n_poses"] < gaps["n_poses"]


@pytest.mark.parametrize("algorithm", ["boustrophedon", "contour_lines", "neural_network"])
def test_pose_spacing_makes_waypoints_sparser_at_almost_the_same_coverage(algorithm):
    dense, _ = _figures(_problem("rectangle", finish="none"), algorithm)
    sparse, diag = _figures(_problem("rectangle", finish="none", pose_spacing=2.0), algorithm)
    assert diag["thinned_poses"] > 0
    assert sparse["n_poses"] < dense["n_poses"]
    assert sparse["pose_separation"] > 1.1 * dense["pose_separation"], (dense, sparse)
    # a dropped pose alone covered < 1 % of a disc: the loss stays small
    assert sparse["coverage_coverable"] >= dense["coverage_coverable"] - 2.0, (dense, sparse)


def test_pose_spacing_zero_keeps_every_pose():
    a = get_planner("boustrophedon")(_problem("rectangle", finish="none"))
    b = get_planner("boustrophedon")(_problem("rectangle", finish="none", pose_spacing=0.0))
    assert np.array_equal(a.poses, b.poses) and b.diagnostics["thinned_poses"] == 0


@pytest.mark.parametrize("params, name", [
    ({"finish": "all"}, "finish"), ({"finish": None}, "finish"),
    ({"pose_spacing": -1.0}, "pose_spacing"), ({"pose_spacing": "wide"}, "pose_spacing"),
    ({"pose_spacing": float("inf")}, "pose_spacing"), ({"fill_goal": 1.5}, "fill_goal"),
    ({"fill_goal": True}, "fill_goal")])
def test_bad_finish_parameters_are_refused_by_name(params, name):
    with pytest.raises(PlanningError, match=rf"^{name}: expected"):
        get_planner("grid_tsp")(_problem("rectangle", **params))


def test_benchmark_finish_rows_and_bad_values():
    assert parse_finishes("none,gaps") == ["none", "gaps"]
    assert finish_variants(["grid_tsp"], ["none", "gaps"]) == ["grid_tsp@none", "grid_tsp@gaps"]
    assert finish_variants(["grid_tsp"], None) == ["grid_tsp"]
    for bad in ("", "none,none", "gap", "none,all"):
        with pytest.raises(ValueError, match="--finish"):
            parse_finishes(bad)
    with pytest.raises(PlanningError, match="finish 'some'"):
        resolve_planner("grid_tsp@some")
    plan = resolve_planner("energy_functional@none")(_problem("rectangle"))
    assert plan.diagnostics["finish"] == "none"


@pytest.mark.parametrize("args, says", [
    (["--finish", "most"], "--finish"), (["--pose-spacing", "-2"], "--pose-spacing")])
def test_scripts_refuse_bad_finish_arguments_by_name(args, says):
    for script in ("plan_coverage", "benchmark"):
        base = (["--world", "maps/simple.world.yaml"] if script == "plan_coverage"
                else ["--dataset", "synthetic:1"])
        res = subprocess.run([sys.executable, f"scripts/{script}", *base, *args],
                             cwd=package_root(), capture_output=True, text=True, timeout=60)
        assert res.returncode == 2 and says in res.stderr, (script, res.stderr)
