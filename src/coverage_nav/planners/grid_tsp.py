"""Grid TSP coverage planner: a uniform grid of cells small enough that entering a cell
covers it, visited in the order of a travelling-salesman path over geodesic distances.

Reference: the "grid-based TSP" explorator of ipa_coverage_planning, Bormann et al.,
"Indoor coverage path planning: survey, implementation, analysis" (ICRA 2018); the
paper's "Problema del vendedor viajero usando grillas".

Steps:
    I.   prepare the area (masks, configuration space, start) - common.prepare
    II.  grid cells of side floor(sqrt(2)·(r_c - 1 px)): the drawn coverage disc at the
         cell centre covers the whole cell; one pose per cell with coverable pixels,
         the reachable pixel nearest the centre - common.WorkingGrid
    III. (``finish`` = ``gaps`` only) wall passes: poses along the border of the reachable space, which cover the
         strips that cells cut by walls leave - finish.boundary_poses
    IV.  geodesic distance matrix (A*-like, on the configuration space) between the start
         and all poses; TSP path from the start: nearest neighbour + 2-opt + Or-opt
    V.   gap filling, via points around obstacles, yaw - finish.finish_plan

Parameters (problem.params): ``cell_size`` (m, default from r_c), ``wall_spacing``
(× r_c between wall-pass poses, default 0.5), ``tsp_time_limit`` (s, default 1.0), and
common's ``finish``, ``pose_spacing`` (finish.finish_plan).
"""
from __future__ import annotations

import time

import numpy as np

from coverage_nav.planners import common, finish, sizing, tsp
from coverage_nav.planners.base import CoveragePlan, CoverageProblem

NAME = "grid_tsp"
WALL_SPACING = 0.5      # × r_c, pose spacing of the wall passes


def grid_poses(prep: common.PreparedArea) -> tuple:
    """Cell poses plus wall-pass poses (duplicates removed), and the cell side in px."""
    size = prep.param("cell_size", None)
    cell_px = (common.WorkingGrid.default_cell_px(prep) if size is None
               else max(1, int(size / prep.resolution)))
    # size the tour's distance matrix (one node per used cell) before placing the cells
    _, used = common.used_blocks(prep.coverable, cell_px)
    sizing.check_matrix(prep.problem, int(used.sum()) + 1, "grid cells")
    grid = common.WorkingGrid(prep, cell_px)
    # the wall passes are ours (the published planner visits the cells only)
    walls = (finish.boundary_poses(prep, prep.param("wall_spacing", WALL_SPACING) * prep.rc_px)
             if prep.finish == "gaps" else [])
    pts = np.vstack([grid.poses] + walls)
    return np.unique(pts, axis=0), grid.cell_px


def plan(problem: CoverageProblem) -> CoveragePlan:
    t0 = time.perf_counter()
    prep = common.prepare(problem)
    poses, cell_px = grid_poses(prep)
    # the start is node 0 of the tour; a pose on the start cell is dropped
    poses = poses[np.any(poses != np.asarray(prep.start_rc), axis=1)]
    nodes = np.vstack([np.asarray(prep.start_rc)[None, :], poses])
    dist = common.pairwise_geodesic(prep, nodes, neighbour_px=1.5 * cell_px + 1)
    order, info = tsp.solve_path(dist, 0, prep.param("tsp_time_limit", tsp.TIME_LIMIT))
    res = prep.resolution
    diag = {"cells": int(len(poses)), "cell_size_m": cell_px * res,
            "tour_length_m": info["length"] * res, "nn_tour_length_m": info["nn_length"] * res,
            "tsp_passes": info["passes"]}
    return finish.finish_plan(prep, nodes[order], NAME, t0, diag)
