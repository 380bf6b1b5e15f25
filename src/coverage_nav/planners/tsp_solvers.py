"""Open-path TSP through maintained solvers: LKH-3 (the ``elkai`` package) and Google
OR-Tools' routing library, beside our own (``tsp.local_search_path``).

Both libraries solve closed tours or routes, and both want integer costs, so:
  - costs are the distances times INT_SCALE, rounded (0.01 px on the coverage grids);
  - LKH (its own C entry, with LKH_PARAMETERS): a dummy node D at distance 0 from every node closes the path into a tour, and a
    penalty P on every edge of the start except (start, D) makes the best tour put the
    start beside D (P > 2 x the longest edge: moving the start next to D then always
    pays), so the tour read from D is the open path from the start;
  - OR-Tools: one vehicle from the start to D (again 0 from every node), first solution
    by the cheapest arc, then local search to its optimum (``GREEDY_DESCENT``: no wall-
    clock limit, so the result does not depend on the machine's load), or guided local
    search for ``time_limit`` seconds when one is given.

``available()`` lists the solvers that import here; ``solve(name, dist, start)`` returns
(order, seconds) for one of them. Neither library is needed by the planners: without
them ``tsp.solve_path`` uses its own search (``tsp.DEFAULT_SOLVER``).
"""
from __future__ import annotations

import importlib
import time

import numpy as np

INT_SCALE = 100.0        # integer costs: distances (px) in units of 0.01 px
LKH_RUNS = 1             # LKH restarts: one run is already within ~1 % on these graphs
# LKH's search, sized for coverage tours: 30 trials per run (default: one per node),
# a short subgradient ascent and 5 candidate edges per node; on the grid_tsp tours
# of synthetic maps as short as LKH's defaults at a quarter of the time (scripts/bench_tsp)
LKH_PARAMETERS = "MAX_TRIALS = 30\nINITIAL_PERIOD = 30\nMAX_CANDIDATES = 5\n"
# larger tours use ours: LKH is faster than ours on the planners' 200-600-node tours
# (bench_tsp), but on 3000 random points it took 5.5 s CPU against our 3.3 s (4.5 % shorter)
LKH_MAX_NODES = 2000
SOLVERS = ("ours", "lkh", "ortools")


_MODULES = {"lkh": "elkai", "ortools": "ortools.constraint_solver.pywrapcp"}


def _importable(module: str) -> bool:
    try:
        importlib.import_module(module)
        return True
    except ImportError:      # not installed (or built for another numpy: same answer)
        return False


def available() -> list:
    """The solver names usable on this machine, ours first."""
    return ["ours"] + [s for s in SOLVERS[1:] if _importable(_MODULES[s])]


def _longest_finite(dist: np.ndarray) -> float:
    """The longest finite distance, row by row (no full-size temporary)."""
    top = 0.0
    for row in dist:
        finite = row[np.isfinite(row)]
        top = max(top, float(finite.max()) if len(finite) else 0.0)
    return top or 1.0


def _int_row(row: np.ndarray, top: float) -> np.ndarray:
    """One row of distances as int64 costs; unreachable (inf) pairs get 10 x the longest
    finite one, so a solver avoids them when it can and still returns a tour when not."""
    return np.rint(np.where(np.isfinite(row), row, 10.0 * top) * INT_SCALE).astype(np.int64)


def integer_costs(dist: np.ndarray) -> np.ndarray:
    """The whole matrix as int64 costs, with a last row and column of zeros: the dummy
    node D (OR-Tools' end; LKH builds its rows one by one, ``_lkh_rows``)."""
    d = np.asarray(dist, float)
    n, top = len(d), _longest_finite(d)
    out = np.zeros((n + 1, n + 1), np.int64)
    for i in range(n):
        out[i, :n] = _int_row(d[i], top)
    return out


def _lkh_rows(dist: np.ndarray, start: int):
    """The rows of LKH's closed problem, one at a time (a 5000-node matrix is never
    copied whole): the costs, D last at 0 from everyone, and PENALTY on the start's edges
    except (start, D) and (start, start)."""
    n, top = len(dist), _longest_finite(dist)
    penalty = 2 * int(round(10.0 * top * INT_SCALE)) + 1
    for i in range(n):
        row = np.append(_int_row(dist[i], top), 0)
        row[start] += penalty
        if i == start:
            row[:n] += penalty
            row[start] = 0
        yield row
    yield np.zeros(n + 1, np.int64)


def _lkh_problem(dist: np.ndarray, start: int) -> str:
    """TSPLIB text of the closed problem (elkai's reader takes FULL_MATRIX only)."""
    rows = (" ".join(map(str, row.tolist())) for row in _lkh_rows(dist, start))
    return (f"TYPE : TSP\nDIMENSION : {len(dist) + 1}\nEDGE_WEIGHT_TYPE : EXPLICIT\n"
            f"EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n" + "\n".join(rows) + "\n")


def _lkh_tour(dist: np.ndarray, start: int) -> list:
    """LKH's tour (0-based, each node and D once). elkai's C entry takes LKH's own
    parameters, so the search is sized for these tours (LKH_PARAMETERS); an elkai
    without it gets the public call (LKH's defaults, several times slower)."""
    import elkai
    entry = getattr(getattr(elkai, "_elkai", None), "solve_problem", None)
    if entry is None:
        rows = [row.tolist() for row in _lkh_rows(dist, start)]
        return elkai.DistanceMatrix(rows).solve_tsp(runs=LKH_RUNS)[:-1]
    params = f"RUNS = {LKH_RUNS}\n{LKH_PARAMETERS}PROBLEM_FILE = :stdin:\n"
    return [i - 1 for i in entry(params, _lkh_problem(dist, start))]


def lkh_path(dist: np.ndarray, start: int = 0) -> np.ndarray:
    """Open path from ``start`` by LKH-3 (elkai); ValueError above LKH_MAX_NODES."""
    dist = np.asarray(dist, float)
    n = len(dist)
    if n > LKH_MAX_NODES:
        raise ValueError(f"lkh: {n} nodes, over LKH_MAX_NODES = {LKH_MAX_NODES}")
    tour = _lkh_tour(dist, start)
    k = tour.index(n)
    path = tour[k + 1:] + tour[:k]                  # the tour read from D, D left out
    if path[0] != start:
        path = path[::-1]
    return np.asarray(path, int)


def ortools_path(dist: np.ndarray, start: int = 0, time_limit: float | None = None) -> np.ndarray:
    """Open path from ``start`` by OR-Tools' routing solver."""
    from ortools.constraint_solver import pywrapcp, routing_enums_pb2
    n = len(dist)
    cost = integer_costs(dist)
    manager = pywrapcp.RoutingIndexManager(n + 1, 1, [start], [n])
    routing = pywrapcp.RoutingModel(manager)
    # the matrix itself, not a Python callback: the search then never calls back into Python
    routing.SetArcCostEvaluatorOfAllVehicles(routing.RegisterTransitMatrix(cost.tolist()))
    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PATH_CHEAPEST_ARC
    if time_limit:
        params.local_search_metaheuristic = (
            routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH)
        params.time_limit.FromMilliseconds(int(1000 * time_limit))
    else:
        params.local_search_metaheuristic = routing_enums_pb2.LocalSearchMetaheuristic.GREEDY_DESCENT
    solution = routing.SolveWithParameters(params)
    if solution is None:
        raise RuntimeError(f"ortools: no route through {n} nodes")
    order, index = [], routing.Start(0)
    while not routing.IsEnd(index):
        order.append(manager.IndexToNode(index))
        index = solution.Value(routing.NextVar(index))
    return np.asarray(order, int)


def solve(name: str, dist: np.ndarray, start: int = 0, time_limit: float | None = None) -> tuple:
    """(order, seconds) of solver ``name`` on ``dist`` from ``start``."""
    from coverage_nav.planners import tsp
    if name not in SOLVERS:
        raise ValueError(f"tsp solver {name!r}: choose from {', '.join(SOLVERS)}")
    t0 = time.perf_counter()
    if name == "ours":
        order, _ = tsp.local_search_path(dist, start, time_limit)
    elif name == "lkh":
        order = lkh_path(dist, start)
    else:
        order = ortools_path(dist, start, time_limit)
    return order, time.perf_counter() - t0
