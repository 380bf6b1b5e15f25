"""Boustrophedon cell decomposition coverage planner.

Reference: H. Choset and P. Pignon, "Coverage path planning: the boustrophedon cellular
decomposition" (FSR 1998); as in ipa_coverage_planning (Bormann et al., ICRA 2018), the
paper's "Descomposición Boustrophedon".

Steps:
    I.   prepare the area - common.prepare. Lanes are paths of the robot's centre, so the
         decomposition runs on the reachable configuration space: a lane on its border
         runs robot_radius from the wall and its disc reaches the wall.
    II.  rotate the map so that the dominant edge direction is the lane (+col) direction
         - common.dominant_direction, common.RotatedFrame
    III. sweep a line across the rows: each row splits into free segments; a cell goes on
         while its segment overlaps exactly one segment of the next row and that one
         only it; everywhere else (a critical point: the line's connectivity changes)
         cells close and open.
    IV.  visit order of the cells: TSP over their geodesic distances - tsp.solve_path;
         each cell is entered at the corner nearest the robot.
    V.   zig-zag lanes in each cell, spaced d ≤ 2·r_c, from the cell's first row to its
         last (so they reach the cell borders), and on every row where a wall runs along
         the sweep line inside the cell (a segment end jumps); along a lane poses every s with
         (d/2)² + (s/2)² ≤ r², r the drawn disc radius less one pixel; between two lanes the
         robot follows the cell's side border (edge pass), so slanted walls are covered;
         on the border lanes and passes poses are closer, so the scallops between discs
         stay within WALL_DEPTH of the wall.
    VI.  back to the map frame, gap filling, via points around obstacles between cells,
         yaw - finish.finish_plan

Parameters (problem.params): ``lane_spacing`` (× r_c, default 1.4), ``angle`` (rad, lane
direction; default from the map).
"""
from __future__ import annotations

import math
import time

import numpy as np
from coverage_nav.planners import common, finish, tsp
from coverage_nav.planners.base import CoveragePlan, CoverageProblem

NAME = "boustrophedon"
LANE_SPACING = 1.4      # × r_c between lanes (must be < 2)
WALL_DEPTH = 1.5        # px, deepest scallop left between poses along a wall


def row_segments(row: np.ndarray) -> list:
    """[(start, end)] inclusive column runs of True in a bool row."""
    d = np.diff(np.r_[0, row.astype(np.int8), 0])
    return list(zip(np.nonzero(d == 1)[0], np.nonzero(d == -1)[0] - 1))


def _overlap(a, b) -> bool:
    return a[0] <= b[1] and b[0] <= a[1]


def decompose(mask: np.ndarray) -> list:
    """Boustrophedon cells of a bool mask swept row by row: each cell is a list of
    (row, start, end) slices, one per row, in row order."""
    cells, open_cells, prev = [], [], []      # open_cells[k] continues prev[k]
    for r in range(mask.shape[0]):
        segs = row_segments(mask[r])
        links = [[j for j, s in enumerate(segs) if _overlap(p, s)] for p in prev]
        back = [[i for i, p in enumerate(prev) if _overlap(p, s)] for s in segs]
        new_open = []
        for j, s in enumerate(segs):
            # one-to-one overlap: the same cell goes on; otherwise a critical point
            if len(back[j]) == 1 and len(links[back[j][0]]) == 1:
                cell = open_cells[back[j][0]]
            else:
                cell = []
                cells.append(cell)
            cell.append((r, int(s[0]), int(s[1])))
            new_open.append(cell)
        open_cells, prev = new_open, segs
    return cells


def wall_rows(cell: list, jump: float) -> list:
    """Rows of a cell that must carry a lane because a wall runs along them: where a
    segment end jumps by more than ``jump`` from one row to the next (the cell widens
    past a wall below, or narrows under a wall above), no critical point splits the cell,
    and evenly spaced lanes would miss the wall."""
    rows = []
    for (r0, s0, e0), (r1, s1, e1) in zip(cell[:-1], cell[1:]):
        if s0 - s1 > jump or e1 - e0 > jump:     # widens: a wall below row r1
            rows.append(r1)
        if s1 - s0 > jump or e0 - e1 > jump:     # narrows: a wall above row r0
            rows.append(r0)
    return rows


def lane_rows(r0: int, r1: int, spacing: float, required=()) -> np.ndarray:
    """Lane rows from r0 to r1 inclusive through the ``required`` rows, with gaps of at
    most ``spacing`` between them (evenly spaced within each gap)."""
    fixed = sorted({r0, r1, *required})
    rows = [fixed[0]]
    for a, b in zip(fixed[:-1], fixed[1:]):
        n = int(math.ceil((b - a) / spacing)) + 1 if b > a else 1
        rows.extend(np.round(np.linspace(a, b, n)).astype(int)[1:])
    return np.unique(rows)


def along(a: float, b: float, step: float) -> np.ndarray:
    """Points from a to b (both included) at most ``step`` apart."""
    n = int(math.ceil(abs(b - a) / step)) + 1 if b != a else 1
    return np.linspace(a, b, n)


def cell_path(cell: list, spacing: float, step: float, wall_step: float, from_top: bool,
              from_right: bool) -> list:
    """Zig-zag through one cell in the rotated frame: (row, col) float points. The first
    and last lanes and the side passes run along walls, with poses ``wall_step`` apart."""
    slices = {r: (s, e) for r, s, e in cell}
    rows = lane_rows(cell[0][0], cell[-1][0], spacing, wall_rows(cell, wall_step))
    rows = rows[::-1] if from_top else rows
    pts, right = [], from_right
    for k, r in enumerate(rows):
        s, e = slices[r]
        gap = wall_step if k in (0, len(rows) - 1) else step
        cols = along(e, s, gap) if right else along(s, e, gap)
        pts.extend((r, c) for c in cols)
        if k + 1 < len(rows):
            # edge pass: follow the cell's side border to the next lane
            side = 0 if right else 1
            nxt = rows[k + 1]
            between = range(r, nxt, 1 if nxt > r else -1)
            border = [(rr, slices[rr][side]) for rr in between][1:]
            pts.extend(border[int(wall_step) // 2::max(1, int(wall_step))])
        right = not right
    return pts


def _corners(cell: list) -> list:
    """The four ways into a cell: (from_top, from_right, entry point)."""
    (rb, sb, eb), (rt, st, et) = cell[0], cell[-1]
    return [(False, False, (rb, sb)), (False, True, (rb, eb)),
            (True, False, (rt, st)), (True, True, (rt, et))]


def cell_order(prep, frame, cells) -> np.ndarray:
    """TSP order of the cells (by geodesic distance between their middle points)."""
    mids = []
    for cell in cells:
        r, s, e = cell[len(cell) // 2]
        mids.append((r, (s + e) / 2.0))
    pts = common.snap_to_reachable(prep, frame.from_rotated(np.asarray(mids, float)))
    nodes = np.vstack([np.asarray(prep.start_rc)[None, :], pts])
    span = max(prep.reachable.shape)
    dist = common.pairwise_geodesic(prep, nodes, neighbour_px=span)
    order, _ = tsp.solve_path(dist, 0, prep.param("tsp_time_limit", tsp.TIME_LIMIT))
    return order[1:] - 1


def plan(problem: CoverageProblem) -> CoveragePlan:
    t0 = time.perf_counter()
    prep = common.prepare(problem)
    angle = prep.param("angle", None)
    angle = common.dominant_direction(prep.useful) if angle is None else float(angle)
    frame = common.RotatedFrame(prep.useful.shape, angle)
    cells = decompose(frame.mask(prep.useful))
    r_draw = max(prep.rc_px - 1.0, 1.0)        # disc radius that is surely drawn
    spacing = min(prep.param("lane_spacing", LANE_SPACING) * prep.rc_px, 1.9 * r_draw)
    step = max(2.0 * math.sqrt(max(r_draw ** 2 - (spacing / 2.0) ** 2, 0.25)), 1.0)
    # along a wall the disc must reach within WALL_DEPTH of it between two poses
    wall_step = min(step, 2.0 * math.sqrt(max(r_draw ** 2 - (r_draw - WALL_DEPTH) ** 2, 0.25)))
    pos = frame.to_rotated([prep.start_rc])[0]
    seq = [np.asarray(prep.start_rc)[None, :]]
    for k in cell_order(prep, frame, cells):
        # enter at the corner nearest to where the robot is (in the rotated frame)
        top, right, _ = min(_corners(cells[k]), key=lambda c: math.dist(c[2], pos))
        pts = np.asarray(cell_path(cells[k], spacing, step, wall_step, top, right), float)
        pos = pts[-1]
        seq.append(common.snap_to_reachable(prep, frame.from_rotated(pts)))
    rc = np.vstack(seq)
    keep = np.r_[True, np.any(np.diff(rc, axis=0) != 0, axis=1)]   # drop repeated points
    diag = {"cells": len(cells), "angle_deg": math.degrees(angle),
            "lane_spacing_m": spacing * prep.resolution, "pose_step_m": step * prep.resolution}
    return finish.finish_plan(prep, rc[keep], NAME, t0, diag)
