"""The maintained TSP solvers behind tsp.solve_path (tsp_solvers) and the fallback to ours."""
import logging
import sys

import numpy as np
import pytest

from coverage_nav.planners import tsp, tsp_solvers


def euclidean(n, seed):
    p = np.random.default_rng(seed).random((n, 2)) * 40.0
    return np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))


def installed(name):
    if name not in tsp_solvers.available():
        pytest.skip(f"{name} is not installed here")


def is_open_path(order, n, start):
    return sorted(np.asarray(order).tolist()) == list(range(n)) and order[0] == start


@pytest.mark.parametrize("name", ["lkh", "ortools"])
@pytest.mark.parametrize("n, seed, start", [(12, 1, 0), (40, 2, 7), (90, 3, 89)])
def test_wrappers_give_open_paths_no_longer_than_ours(name, n, seed, start):
    installed(name)
    dist = euclidean(n, seed)
    order, _ = tsp_solvers.solve(name, dist, start)
    ours, _ = tsp_solvers.solve("ours", dist, start)
    assert is_open_path(order, n, start)
    # integer costs round to 0.01 px per edge: allow that much
    assert tsp.path_length(dist, order) <= tsp.path_length(dist, ours) + 0.01 * n


def test_lkh_finds_the_obvious_path_along_a_line():
    installed("lkh")
    x = np.random.default_rng(4).permutation(30).astype(float)   # 30 points on a line, shuffled
    dist = np.abs(x[:, None] - x[None])
    start = int(np.argmin(x))                                     # from one end
    order = tsp_solvers.lkh_path(dist, start)
    assert np.array_equal(x[order], np.arange(30.0))


def test_lkh_refuses_a_matrix_over_its_size_limit(monkeypatch):
    installed("lkh")
    monkeypatch.setattr(tsp_solvers, "LKH_MAX_NODES", 10)
    with pytest.raises(ValueError, match="over LKH_MAX_NODES"):
        tsp_solvers.lkh_path(euclidean(11, 5), 0)
    # and solve_path then takes ours rather than fail the plan
    monkeypatch.setattr(tsp, "DEFAULT_SOLVER", "lkh")
    assert tsp.solver_in_use(11) == "ours"


def test_unreachable_pairs_are_avoided_where_a_path_exists():
    installed("lkh")
    dist = euclidean(20, 6)
    dist[0, 5] = dist[5, 0] = np.inf
    order = tsp_solvers.lkh_path(dist, 0)
    assert is_open_path(order, 20, 0) and np.isfinite(tsp.path_length(dist, order))


def test_solve_path_uses_the_default_solver_and_says_so(monkeypatch, caplog):
    installed("lkh")
    monkeypatch.setattr(tsp, "DEFAULT_SOLVER", "lkh")
    monkeypatch.setattr(tsp, "_announced", set())
    dist = euclidean(60, 7)
    with caplog.at_level(logging.INFO, logger="coverage_nav.planners.tsp"):
        order, info = tsp.solve_path(dist, 3)
    assert info["solver"] == "lkh" and is_open_path(order, 60, 3)
    assert info["length"] == pytest.approx(tsp.path_length(dist, order))
    assert info["length"] < info["nn_length"]
    assert "tsp: solver lkh" in caplog.text


def test_without_the_library_solve_path_falls_back_to_ours(monkeypatch, caplog):
    monkeypatch.setitem(sys.modules, "elkai", None)       # import elkai now raises ImportError
    monkeypatch.setattr(tsp, "DEFAULT_SOLVER", "lkh")
    monkeypatch.setattr(tsp, "_announced", set())
    assert "lkh" not in tsp_solvers.available()
    dist = euclidean(50, 8)
    with caplog.at_level(logging.INFO, logger="coverage_nav.planners.tsp"):
        order, info = tsp.solve_path(dist, 0)
    assert info["solver"] == "ours" and is_open_path(order, 50, 0) and info["passes"] >= 1
    assert "tsp: solver ours (lkh is not installed)" in caplog.text
    assert np.array_equal(order, tsp.local_search_path(dist, 0)[0])


def test_unknown_solver_is_refused_by_name():
    with pytest.raises(ValueError, match="tsp solver 'lkh3': choose from ours, lkh, ortools"):
        tsp_solvers.solve("lkh3", euclidean(5, 9), 0)


def test_bench_tsp_refuses_an_unknown_solver_by_name(tmp_path):
    from test_bad_input_args import tool
    proc = tool("bench_tsp", ["--solvers", "ours,concorde"], tmp_path, timeout=120)
    assert proc.returncode == 2
    assert "--solvers 'ours,concorde': choose from ours, lkh, ortools" in proc.stderr


def test_bench_tsp_solves_a_planners_own_tour_with_each_solver(tmp_path):
    import json
    from test_bad_input_args import tool
    proc = tool("bench_tsp", ["--dataset", "synthetic:1", "--algorithms", "convex_sensor_placement",
                              "--solvers", "ours,lkh", "--json"], tmp_path, timeout=300)
    assert proc.returncode == 0, proc.stderr
    rows = {r["solver"]: r for r in json.loads(proc.stdout.strip().splitlines()[-1])["rows"]}
    assert rows["ours"]["tours"] == 1 and float(rows["ours"]["length / ours (mean)"]) == 1.0
    assert int(rows["ours"]["nodes"].split("-")[0]) > 50           # a real tour, not a toy
    if "lkh" in tsp_solvers.available():
        assert float(rows["lkh"]["length / ours (worst)"]) <= 1.0 + 1e-3
