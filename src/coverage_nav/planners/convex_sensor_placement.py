"""Convex sensor placement coverage planner: the fewest poses whose coverage disc covers
every target cell (an art-gallery / set-cover problem), visited in TSP order.

Reference: M. A. Arain, M. Cirillo, V. Hernandez Bennetts, E. Schaffernicht, M. Trincavelli
and A. J. Lilienthal, "Efficient measurement planning for remote gas sensing with mobile
robots" (ICRA 2015); as in ipa_coverage_planning (Bormann et al., ICRA 2018), the paper's
"Planificación mediante colocación de sensores convexos". The sensor's field of view is
the coverage disc of radius r_c (DESIGN §7).

Steps:
    I.   prepare the area - common.prepare
    II.  target cells: the coverable pixels grouped in small square blocks (side ~ r_c/4);
         a pose covers a block when its disc covers every coverable pixel of it
    III. candidate poses: reachable pixels on a lattice (spacing ~ r_c/2) plus poses along
         the walls of the reachable space - common.boundary_poses
    IV.  set cover as an integer programme:  min Σ x_j  s.t.  A x ≥ 1,  x ∈ {0, 1}
         (A[i, j] = 1 when candidate j covers block i), solved by HiGHS through
         scipy.optimize.milp with a time limit; the greedy cover when that is smaller
    V.   visit order: TSP path from the start over geodesic distances - tsp.solve_path
    VI.  gap filling, via points around obstacles, yaw - common.finish_plan

Parameters (problem.params): ``block_size`` (× r_c, default 0.25), ``candidate_spacing``
(× r_c, default 0.5), ``milp_time_limit`` (s, default 1.5).
"""
from __future__ import annotations

import time

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp
from scipy.sparse import csr_matrix

from coverage_nav.planners import common, tsp
from coverage_nav.planners.base import CoveragePlan, CoverageProblem

NAME = "convex_sensor_placement"
BLOCK_SIZE = 0.25           # × r_c, side of a target block (at least 2 px)
CANDIDATE_SPACING = 0.5     # × r_c, lattice spacing of the candidate poses
MILP_TIME_LIMIT = 1.5       # s


def candidates(prep: common.PreparedArea, spacing: float) -> np.ndarray:
    """Reachable lattice pixels plus wall-pass poses, (M, 2) (row, col)."""
    step = max(1, int(round(spacing)))
    lattice = np.zeros_like(prep.reachable)
    lattice[step // 2::step, step // 2::step] = True
    pts = [np.argwhere(lattice & prep.reachable)] + common.boundary_poses(prep, step)
    return np.unique(np.vstack(pts), axis=0)


def coverage_matrix(prep: common.PreparedArea, cand: np.ndarray, block: int) -> tuple:
    """Sparse A (blocks × candidates): 1 where the candidate's disc covers every coverable
    pixel of the block; and the number of blocks. Blocks that no candidate covers whole
    are left out (gap filling takes them)."""
    h, w = prep.coverable.shape
    nbx = -(-w // block)
    block_id = (np.arange(h)[:, None] // block) * nbx + np.arange(w)[None, :] // block
    need = np.bincount(block_id[prep.coverable], minlength=int(block_id.max()) + 1)
    ker = common.disc_kernel(prep.rc_px)
    offsets = np.argwhere(ker) - ker.shape[0] // 2          # q - p for the cells p covers
    q = (cand[:, None, :] + offsets[None, :, :]).reshape(-1, 2)
    j = np.repeat(np.arange(len(cand)), len(offsets))
    ok = (q[:, 0] >= 0) & (q[:, 0] < h) & (q[:, 1] >= 0) & (q[:, 1] < w)
    q, j = q[ok], j[ok]
    hit = prep.coverable[q[:, 0], q[:, 1]]
    q, j = q[hit], j[hit]
    # count, per (candidate, block), the block's coverable pixels the disc covers
    keys, counts = np.unique(j.astype(np.int64) * len(need) + block_id[q[:, 0], q[:, 1]],
                             return_counts=True)
    cj, cb = keys // len(need), keys % len(need)
    whole = counts == need[cb]
    used, rows = np.unique(cb[whole], return_inverse=True)
    a = csr_matrix((np.ones(len(rows)), (rows, cj[whole])), shape=(len(used), len(cand)))
    return a, int((need > 0).sum())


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


def set_cover(a: csr_matrix, time_limit: float) -> tuple:
    """Minimum set cover by MILP (HiGHS). A MILP stopped by its time limit may hold a
    poor incumbent, so the greedy cover is computed too and the smaller one is kept."""
    n = a.shape[1]
    greedy = greedy_cover(a)
    res = milp(c=np.ones(n), constraints=LinearConstraint(a, lb=1.0, ub=np.inf),
               integrality=np.ones(n), bounds=Bounds(0.0, 1.0),
               options={"time_limit": time_limit, "mip_rel_gap": 0.02})
    if res.x is not None and (res.x > 0.5).sum() <= len(greedy):
        return np.nonzero(res.x > 0.5)[0], f"milp: {res.message.strip()}"
    return greedy, f"greedy ({len(greedy)} poses; milp: {res.message.strip()})"


def plan(problem: CoverageProblem) -> CoveragePlan:
    t0 = time.perf_counter()
    prep = common.prepare(problem)
    block = max(2, int(round(prep.param("block_size", BLOCK_SIZE) * prep.rc_px)))
    cand = candidates(prep, prep.param("candidate_spacing", CANDIDATE_SPACING) * prep.rc_px)
    a, n_blocks = coverage_matrix(prep, cand, block)
    chosen, how = set_cover(a, prep.param("milp_time_limit", MILP_TIME_LIMIT))
    poses = cand[chosen]
    poses = poses[np.any(poses != np.asarray(prep.start_rc), axis=1)]
    nodes = np.vstack([np.asarray(prep.start_rc)[None, :], poses])
    dist = common.pairwise_geodesic(prep, nodes, neighbour_px=2.5 * prep.rc_px)
    order, info = tsp.solve_path(dist, 0, prep.param("tsp_time_limit", tsp.TIME_LIMIT))
    res = prep.resolution
    diag = {"candidates": int(len(cand)), "blocks": n_blocks, "blocks_in_ilp": int(a.shape[0]),
            "placements": int(len(chosen)), "solver": how,
            "tour_length_m": info["length"] * res, "nn_tour_length_m": info["nn_length"] * res}
    return common.finish_plan(prep, nodes[order], NAME, t0, diag)
