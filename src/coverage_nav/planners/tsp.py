"""Open-path travelling-salesman solver for the coverage planners (grid_tsp,
boustrophedon, convex_sensor_placement).

The path starts at a fixed node (the robot) and ends anywhere. ``solve_path`` is what the
planners call; it uses ``DEFAULT_SOLVER`` when that imports here, else our own search,
``local_search_path``: construction by nearest neighbour, improvement by 2-opt and Or-opt
(segments of 1-3 nodes moved, either way round) restricted to each node's K nearest
neighbours, as in Johnson & McGeoch, "The travelling salesman problem: a case study in
local optimization" (1997). Distances are a dense (N, N) matrix, e.g. geodesic
distances from ``common.pairwise_geodesic``. The maintained solvers (LKH-3, OR-Tools) are
wrapped in ``tsp_solvers``; scripts/bench_tsp compares them on the planners' tours.
"""
from __future__ import annotations

import logging
import math
import time

import numpy as np

from coverage_nav.planners import tsp_solvers

NEIGHBOURS = 10         # candidate list size for 2-opt / Or-opt moves
MAX_PASSES = 20         # improvement passes at most (it converges in 5-8 on 1200 nodes)
TIME_LIMIT = None       # s of wall time, or None: a wall-clock cap makes plans load-dependent
# solve_path's solver (tsp_solvers.SOLVERS): LKH-3 where elkai is installed, measured
# 2-3 % shorter and faster than ours on the grid_tsp and convex_sensor_placement tours
# (docs/results/tsp_solvers.md); ours, which needs nothing installed, is the fallback
DEFAULT_SOLVER = "lkh"
EPS = 1e-9


def path_length(dist: np.ndarray, order) -> float:
    order = np.asarray(order, int)
    return float(dist[order[:-1], order[1:]].sum()) if len(order) > 1 else 0.0


def nearest_neighbour(dist: np.ndarray, start: int = 0) -> np.ndarray:
    """Greedy path: always go to the closest node not yet visited."""
    n = len(dist)
    visited = np.zeros(n, bool)
    order = np.empty(n, int)
    cur = start
    for k in range(n):
        order[k] = cur
        visited[cur] = True
        if k < n - 1:
            cur = int(np.argmin(np.where(visited, np.inf, dist[cur])))
    return order


def _neighbour_lists(dist: np.ndarray, k: int) -> np.ndarray:
    k = min(k, len(dist) - 1)
    near = np.argpartition(dist, k, axis=1)[:, :k + 1]
    keyed = np.take_along_axis(dist, near, axis=1)
    near = np.take_along_axis(near, np.argsort(keyed, axis=1), axis=1)
    return near[:, 1:] if k > 0 else near[:, :0]


def _two_opt_pass(dist, order, pos, neigh) -> bool:
    """One sweep of 2-opt moves (first improvement); order[0] stays first."""
    n, improved = len(order), False
    for i in range(n - 1):
        a, b = order[i], order[i + 1]
        d_ab = dist[a, b]
        for c in neigh[a]:
            if dist[a, c] >= d_ab - EPS:
                break                       # sorted: no later neighbour can gain
            j = pos[c]
            if j <= i + 1:
                continue
            # replace (a,b),(c,d) by (a,c),(b,d); at the open end there is no (c,d)
            delta = dist[a, c] - d_ab
            if j < n - 1:
                d = order[j + 1]
                delta += dist[b, d] - dist[c, d]
            if delta < -EPS:
                order[i + 1:j + 1] = order[i + 1:j + 1][::-1].copy()
                pos[order[i + 1:j + 1]] = np.arange(i + 1, j + 1)
                improved = True
                break
    return improved


def _or_opt_move(dist, order, pos, i, length, neigh):
    """Best relocation of order[i:i+length] next to a neighbour of its ends, or None."""
    n = len(order)
    seg = order[i:i + length]
    p = order[i - 1]
    q = order[i + length] if i + length < n else -1
    removed = dist[p, seg[0]] + (dist[seg[-1], q] - dist[p, q] if q >= 0 else 0.0)
    best, best_gain = None, EPS
    inside = set(seg.tolist())
    for end in (seg[0], seg[-1]):
        for u in neigh[end]:
            if u in inside:
                continue
            k = int(pos[u])
            for kk in (k - 1, k):           # gap (order[kk], order[kk+1])
                if kk < 0 or i - 1 <= kk <= i + length - 1:
                    continue
                x = order[kk]
                y = order[kk + 1] if kk + 1 < n else -1
                base = dist[x, y] if y >= 0 else 0.0
                for s0, s1, flip in ((seg[0], seg[-1], False), (seg[-1], seg[0], True)):
                    added = dist[x, s0] + (dist[s1, y] if y >= 0 else 0.0) - base
                    if removed - added > best_gain:
                        best_gain, best = removed - added, (kk, flip)
    return best


def _or_opt_pass(dist, order, neigh) -> tuple:
    improved = False
    pos = np.empty(len(order), int)
    pos[order] = np.arange(len(order))
    i = 1
    while i < len(order):
        moved = False
        for length in (1, 2, 3):
            if i + length > len(order):
                break
            move = _or_opt_move(dist, order, pos, i, length, neigh)
            if move is None:
                continue
            kk, flip = move
            seg = order[i:i + length][::-1] if flip else order[i:i + length]
            rest = np.r_[order[:i], order[i + length:]]
            at = kk + 1 if kk < i else kk + 1 - length
            order = np.r_[rest[:at], seg, rest[at:]]
            pos[order] = np.arange(len(order))
            improved = moved = True
            break
        if not moved:
            i += 1
    return order, improved


def local_search_path(dist: np.ndarray, start: int = 0, time_limit: float | None = TIME_LIMIT,
                      neighbours: int = NEIGHBOURS, max_passes: int = MAX_PASSES) -> tuple:
    """Short open path through every node, starting at ``start``.

    Improves until no 2-opt / Or-opt move helps or ``max_passes`` passes, so the result
    does not depend on the machine's load; ``time_limit`` (s) is an optional extra cap.
    Returns (order, info) with info = {"nn_length", "length", "passes"}: the nearest-
    neighbour construction's length and the improved one (same units as ``dist``).
    """
    dist = np.asarray(dist, float)
    n = len(dist)
    if n <= 2:
        order = np.r_[start, [k for k in range(n) if k != start]].astype(int)
        return order, {"nn_length": path_length(dist, order), "length": path_length(dist, order),
                       "passes": 0}
    order = nearest_neighbour(dist, start)
    info = {"nn_length": path_length(dist, order)}
    neigh = _neighbour_lists(dist, neighbours)
    t_end = math.inf if time_limit is None else time.perf_counter() + time_limit
    passes, improved = 0, True
    while improved and passes < max_passes and time.perf_counter() < t_end:
        pos = np.empty(n, int)
        pos[order] = np.arange(n)
        improved = _two_opt_pass(dist, order, pos, neigh)
        order, moved = _or_opt_pass(dist, order, neigh)
        improved |= moved
        passes += 1
    info.update(length=path_length(dist, order), passes=passes)
    return order, info


_log = logging.getLogger(__name__)
_announced = set()


def solver_in_use(size: int) -> str:
    """The solver ``solve_path`` uses for ``size`` nodes: DEFAULT_SOLVER where it is
    installed and takes that size, else ours; logged once per process and choice."""
    name = DEFAULT_SOLVER
    if name != "ours" and name not in tsp_solvers.available():
        name, why = "ours", f"{DEFAULT_SOLVER} is not installed"
    elif name == "lkh" and size > tsp_solvers.LKH_MAX_NODES:
        name, why = "ours", f"{size} nodes is over lkh's {tsp_solvers.LKH_MAX_NODES}"
    else:
        why = "the default"
    if (name, why) not in _announced:
        _announced.add((name, why))
        _log.info("tsp: solver %s (%s)", name, why)
    return name


def solve_path(dist: np.ndarray, start: int = 0, time_limit: float | None = TIME_LIMIT,
               neighbours: int = NEIGHBOURS, max_passes: int = MAX_PASSES) -> tuple:
    """Short open path through every node from ``start``: (order, info) with info =
    {"nn_length", "length", "passes", "solver"} (the nearest-neighbour construction's
    length, the result's, our search's passes (0 for another solver), its name)."""
    dist = np.asarray(dist, float)
    name = solver_in_use(len(dist)) if len(dist) > 3 else "ours"
    if name == "ours":
        order, info = local_search_path(dist, start, time_limit, neighbours, max_passes)
        return order, dict(info, solver="ours")
    order, _ = tsp_solvers.solve(name, dist, start, time_limit)
    return order, {"nn_length": path_length(dist, nearest_neighbour(dist, start)),
                   "length": path_length(dist, order), "passes": 0, "solver": name}
