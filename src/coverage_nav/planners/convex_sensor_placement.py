"""Convex sensor placement coverage planner: the fewest poses whose coverage disc covers
every target cell (an art-gallery / set-cover problem), visited in TSP order.

Reference: M. A. Arain, M. Cirillo, V. Hernandez Bennetts, E. Schaffernicht, M. Trincavelli
and A. J. Lilienthal, "Efficient measurement planning for remote gas sensing with mobile
robots" (ICRA 2015); as in ipa_coverage_planning (Bormann et al., ICRA 2018), the paper's
"Planificación mediante colocación de sensores convexos". The sensor's field of view is
the coverage disc of radius r_c (docs/architecture.md §7).

Steps:
    I.   prepare the area - common.prepare
    II.  target cells: the coverable pixels grouped in small square blocks (side ~ r_c/4);
         a pose covers a block when its disc covers every coverable pixel of it
    III. candidate poses: reachable pixels on a lattice (spacing ~ r_c/2) plus poses along
         the walls of the reachable space - finish.boundary_poses
    IV.  set cover as an integer programme:  min Σ x_j  s.t.  A x ≥ 1,  x ∈ {0, 1}
         (A[i, j] = 1 when candidate j covers block i): exactly by HiGHS
         (scipy.optimize.milp) for small problems (re-planning leftovers); for whole rooms,
         where branch and bound takes minutes, the LP relaxation (HiGHS interior point)
         rounded by an LP-weighted greedy; the plain greedy cover beyond 3000 candidates,
         and never worse than it
    V.   visit order: TSP path from the start over geodesic distances - tsp.solve_path
    VI.  gap filling, via points around obstacles, yaw - finish.finish_plan

Parameters (problem.params): ``block_size`` (× r_c, default 0.25), ``candidate_spacing``
(× r_c, default 0.5), ``milp_max_candidates`` (default 300), ``lp_max_candidates`` (default 3000),
``milp_node_limit`` (branch-and-bound nodes, default 200).
"""
from __future__ import annotations

import time

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, linprog, milp
from scipy.sparse import csr_matrix

from coverage_nav.planners import common, finish, sizing, tsp
from coverage_nav.planners.base import CoveragePlan, CoverageProblem

NAME = "convex_sensor_placement"
BLOCK_SIZE = 0.25           # × r_c, side of a target block (at least 2 px)
CANDIDATE_SPACING = 0.5     # × r_c, lattice spacing of the candidate poses
MILP_MAX_CANDIDATES = 300   # larger problems use the LP relaxation
MILP_NODE_LIMIT = 200       # branch-and-bound nodes (a count, not seconds: plans must not
                            # depend on the machine's load)
LP_MAX_CANDIDATES = 3000    # beyond this the LP costs more than the greedy cover saves
LP_WEIGHT_FLOOR = 0.1       # candidates with LP value 0 still get this weight


def candidates(prep: common.PreparedArea, spacing: float) -> np.ndarray:
    """Reachable lattice pixels plus wall-pass poses, (M, 2) (row, col)."""
    step = max(1, int(round(spacing)))
    lattice = np.zeros_like(prep.reachable)
    lattice[step // 2::step, step // 2::step] = True
    pts = [np.argwhere(lattice & prep.reachable)] + finish.boundary_poses(prep, step)
    return np.unique(np.vstack(pts), axis=0)


def block_boxes(mask: np.ndarray, block: int) -> tuple:
    """Blocks of ``block``² pixels holding coverable pixels: (B, 4) bounding boxes
    (r0, c0, r1, c1) of their coverable pixels, and their (block_row, block_col) index."""
    h, w = mask.shape
    nby, nbx = -(-h // block), -(-w // block)
    pad = np.zeros((nby * block, nbx * block), bool)
    pad[:h, :w] = mask
    cube = pad.reshape(nby, block, nbx, block)
    rows_any, cols_any = cube.any(axis=3), cube.any(axis=1)       # (nby, b, nbx), (nby, nbx, b)
    has = rows_any.any(axis=1)
    first = lambda m, ax: np.argmax(m, axis=ax)                     # noqa: E731
    last = lambda m, ax: m.shape[ax] - 1 - np.argmax(np.flip(m, axis=ax), axis=ax)  # noqa: E731
    by, bx = np.nonzero(has)
    r0 = by * block + first(rows_any, 1)[by, bx]
    r1 = by * block + last(rows_any, 1)[by, bx]
    c0 = bx * block + first(cols_any, 2)[by, bx]
    c1 = bx * block + last(cols_any, 2)[by, bx]
    return np.c_[r0, c0, r1, c1], np.c_[by, bx]


def coverage_matrix(prep: common.PreparedArea, cand: np.ndarray, block: int) -> tuple:
    """Sparse A (blocks × candidates): 1 where the candidate's disc holds the bounding box
    of the block's coverable pixels (its four corners suffice: a drawn disc is convex
    along rows and columns); and the number of blocks. Blocks that no candidate covers
    are left out (gap filling takes them)."""
    boxes, index = block_boxes(prep.coverable, block)
    lookup = -np.ones(index.max(axis=0) + 1, int)
    lookup[index[:, 0], index[:, 1]] = np.arange(len(index))
    ker = common.disc_kernel(prep.rc_px).astype(bool)
    k = ker.shape[0] // 2
    m = k // block + 2                                  # blocks a disc can reach
    d = np.arange(-m, m + 1)
    near = np.stack(np.meshgrid(d, d, indexing="ij"), -1).reshape(-1, 2)
    cb = (cand // block)[:, None, :] + near[None, :, :]            # (M, n, 2) block index
    j = np.repeat(np.arange(len(cand)), len(near))
    cb = cb.reshape(-1, 2)
    ok = (cb >= 0).all(axis=1) & (cb[:, 0] < lookup.shape[0]) & (cb[:, 1] < lookup.shape[1])
    i = np.full(len(cb), -1)
    i[ok] = lookup[cb[ok, 0], cb[ok, 1]]
    j, i = j[i >= 0], i[i >= 0]
    inside = np.ones(len(i), bool)
    for rr, cc in ((0, 1), (0, 3), (2, 1), (2, 3)):    # the four box corners
        o = boxes[i][:, [rr, cc]] - cand[j] + k         # q - p, as a kernel index
        fits = (o >= 0).all(axis=1) & (o <= 2 * k).all(axis=1)
        inside &= fits
        inside[fits] &= ker[o[fits, 0], o[fits, 1]]
    used, rows = np.unique(i[inside], return_inverse=True)
    a = csr_matrix((np.ones(len(rows)), (rows, j[inside])), shape=(len(used), len(cand)))
    return a, len(boxes)


def greedy_cover(a: csr_matrix) -> np.ndarray:
    """Classic greedy set cover: take the candidate that covers most uncovered blocks."""
    a = a.tocsc()
    left = np.ones(a.shape[0], bool)
    chosen = []
    while left.any():
        gain = a.T @ left.astype(float)
        j = int(np.argmax(gain))
        if gain[j] <= 0:
            break
        chosen.append(j)
        left[a[:, j].nonzero()[0]] = False
    return drop_redundant(a, chosen)


def drop_redundant(a, chosen) -> np.ndarray:
    """Remove chosen candidates whose blocks all stay covered by the others (the greedy
    picks of the start are often made redundant by later ones)."""
    a = a.tocsc()
    keep = list(chosen)
    count = np.asarray(a[:, keep].sum(axis=1)).ravel()
    for j in list(chosen):
        rows = a[:, j].nonzero()[0]
        if np.all(count[rows] >= 2):
            count[rows] -= 1
            keep.remove(j)
    return np.asarray(keep, int)


def lp_rounding(a: csr_matrix, x: np.ndarray) -> np.ndarray:
    """Greedy set cover whose gains are weighted by the LP relaxation's values x_j."""
    a = a.tocsc()
    left = np.ones(a.shape[0], bool)
    chosen = []
    weight = x + LP_WEIGHT_FLOOR
    while left.any():
        j = int(np.argmax((a.T @ left.astype(float)) * weight))
        chosen.append(j)
        left[a[:, j].nonzero()[0]] = False
    return drop_redundant(a, chosen)


def set_cover(a: csr_matrix, prep: common.PreparedArea) -> tuple:
    """Set cover  min Σ x_j  s.t.  A x ≥ 1,  x ∈ {0, 1}.

    Small problems: the integer programme itself (scipy.optimize.milp, HiGHS branch and
    bound). Larger ones, where HiGHS needs minutes: its LP relaxation (HiGHS interior
    point) rounded by an LP-weighted greedy; the plain greedy cover beyond
    ``lp_max_candidates``. The smallest cover found is kept. Returns (chosen, how)."""
    n = a.shape[1]
    best, how = greedy_cover(a), "greedy"
    if n <= prep.param("milp_max_candidates", MILP_MAX_CANDIDATES):
        res = milp(c=np.ones(n), constraints=LinearConstraint(a, lb=1.0, ub=np.inf),
                   integrality=np.ones(n), bounds=Bounds(0.0, 1.0),
                   options={"node_limit": prep.param("milp_node_limit", MILP_NODE_LIMIT)})
        if res.x is not None and (res.x > 0.5).sum() <= len(best):
            return np.nonzero(res.x > 0.5)[0], f"milp: {res.message.strip()}"
        return best, how
    if n > prep.param("lp_max_candidates", LP_MAX_CANDIDATES):
        return best, how + " (too many candidates for the LP)"
    lp = linprog(np.ones(n), A_ub=-a, b_ub=-np.ones(a.shape[0]), bounds=(0.0, 1.0),
                 method="highs-ipm")
    if lp.status == 0:
        rounded = lp_rounding(a, lp.x)
        if len(rounded) < len(best):
            best, how = rounded, "lp rounding"
        how += f" (lp bound {lp.fun:.1f})"
    return best, how


def plan(problem: CoverageProblem) -> CoveragePlan:
    t0 = time.perf_counter()
    prep = common.prepare(problem)
    # a tour that cannot fit even at its fewest poses is refused now, not after the set cover
    sizing.check_placement_tour(problem, int(prep.coverable.sum()), prep.rc_px)
    block = max(2, int(round(prep.param("block_size", BLOCK_SIZE) * prep.rc_px)))
    cand = candidates(prep, prep.param("candidate_spacing", CANDIDATE_SPACING) * prep.rc_px)
    a, n_blocks = coverage_matrix(prep, cand, block)
    chosen, how = set_cover(a, prep)
    poses = cand[chosen]
    poses = poses[np.any(poses != np.asarray(prep.start_rc), axis=1)]
    nodes = np.vstack([np.asarray(prep.start_rc)[None, :], poses])
    dist = common.pairwise_geodesic(prep, nodes, neighbour_px=2.5 * prep.rc_px)
    order, info = tsp.solve_path(dist, 0, prep.param("tsp_time_limit", tsp.TIME_LIMIT))
    res = prep.resolution
    diag = {"candidates": int(len(cand)), "blocks": n_blocks, "blocks_in_ilp": int(a.shape[0]),
            "placements": int(len(chosen)), "solver": how,
            "tour_length_m": info["length"] * res, "nn_tour_length_m": info["nn_length"] * res}
    return finish.finish_plan(prep, nodes[order], NAME, t0, diag)
