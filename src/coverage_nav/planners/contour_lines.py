"""Contour-line coverage planner: equidistant contours of the distance transform, traversed
cell by cell — the paper's "planificación basada en líneas de contorno" (METODOLOGÍA,
equation contour), after the ipa_coverage_planning explorator (Bormann et al., "Indoor
coverage path planning: survey, implementation, analysis", ICRA 2018).

Steps:
    I.   prepare the area (masks, configuration space, start) - common.prepare
    II.  distance transform d of the reachable configuration space (its outline is the
         first contour, where the robot disc touches the walls)
    III. cells: the wide parts of the area (d >= narrow·r_c) are the sites of a generalised
         Voronoi diagram of the free space; every reachable pixel joins its nearest site,
         so the cell borders cross the narrow passages (doors), and the critical point of
         a passage is its widest border pixel (where the Voronoi skeleton crosses it)
    IV.  contour levels per cell, from the distance d_c to the cell's border:
             c_i = r_c + i·ω (robot centre r_c from the wall, i.e. d_c = i·ω)
         with ω = 2·r_c·(1 - overlap); overlap = 0 is the paper's c_i = r_c + 2·i·r_c,
         whose neighbouring discs only touch and leave slivers between poses. Per cell,
         ω shrinks just enough that the innermost contour lies r_c·(1 - overlap) from
         the cell's ridge: no strip is left at the centre
    V.   each contour (OpenCV findContours of d_c > i·ω, holes included) becomes poses
         ``contour_step``·r_c apart, its corners kept; a cell's contours are driven from
         the outermost inwards, each from the point nearest the robot, and cells follow
         each other through their doors (the critical point as a via pose)
    VI.  (``finish`` = ``gaps`` only) what the contours miss - the ridge left at a cell's centre, the corners the
         outer contour cannot reach, the scallops between poses - gets extra poses from
         the wall outline and the uncovered pixels (walks.add_covering_poses); then
         finish.finish_plan (gap filling, via points, yaw)

The paper's version covered 62.7 %: its poses were too sparse and it had no step VI.

Parameters (problem.params):
    contour_overlap (fraction of ω_c = 2·r_c, default 0.1): overlap of adjacent contours.
    contour_step (× r_c, default 0.7): pose spacing along a contour (<= 2·sqrt(1 -
        (1 - overlap)^2) keeps the strip between two contours covered); common's
        ``pose_spacing`` thins the finished plan afterwards.
    narrow_passage (× r_c, default 1.0): clearance below which a passage separates cells.
    plus common's ``finish``, ``pose_spacing``, ``keep_inside_area``, ``fill_gaps``,
    ``fill_goal``, ``connect`` and walks' ``wall_spacing``.
"""
from __future__ import annotations

import time

import cv2
import numpy as np
from scipy import ndimage

from coverage_nav.planners import common, finish, walks
from coverage_nav.planners.base import CoveragePlan, CoverageProblem

NAME = "contour_lines"

OVERLAP = 0.1
CONTOUR_STEP = 0.7
NARROW_PASSAGE = 1.0
POLY_EPS_PX = 0.7        # approxPolyDP tolerance: keeps straight runs straight, corners sharp


def voronoi_cells(reachable: np.ndarray, dist: np.ndarray, narrow_px: float) -> tuple:
    """Cells of the reachable space: (labels (H, W) int, 0 outside, 1..n cells; n).

    Sites are the connected wide parts (dist >= narrow_px); each reachable pixel takes the
    label of its nearest site (distanceTransformWithLabels over the non-site pixels)."""
    sites = reachable & (dist >= narrow_px)
    if not sites.any():
        return reachable.astype(np.int32), 1
    # zero pixels are the sites; CCOMP labels each pixel by its nearest site component
    _, labels = cv2.distanceTransformWithLabels((~sites).astype(np.uint8), cv2.DIST_L2,
                                                cv2.DIST_MASK_5, labelType=cv2.DIST_LABEL_CCOMP)
    labels = np.where(reachable, labels, 0).astype(np.int32)
    return labels, int(labels.max())


def cell_borders(labels: np.ndarray) -> np.ndarray:
    """Pixels with a 4-neighbour in another cell (both inside the reachable space)."""
    border = np.zeros(labels.shape, bool)
    for a, b in ((np.s_[:, :-1], np.s_[:, 1:]), (np.s_[:-1, :], np.s_[1:, :])):
        diff = (labels[a] != labels[b]) & (labels[a] > 0) & (labels[b] > 0)
        border[a] |= diff
        border[b] |= diff
    return border


def critical_points(labels: np.ndarray, dist: np.ndarray) -> dict:
    """{(cell_a, cell_b): (row, col)}: the widest pixel (largest clearance) of the border
    between each pair of adjacent cells, where the skeleton crosses the passage."""
    rows, cols, keys = [], [], []
    for a, b in ((np.s_[:, :-1], np.s_[:, 1:]), (np.s_[:-1, :], np.s_[1:, :])):
        la, lb = labels[a], labels[b]
        rr, cc = np.nonzero((la != lb) & (la > 0) & (lb > 0))
        lo, hi = np.minimum(la[rr, cc], lb[rr, cc]), np.maximum(la[rr, cc], lb[rr, cc])
        rows.append(rr), cols.append(cc), keys.append(lo.astype(np.int64) << 32 | hi)
    rr, cc, key = np.concatenate(rows), np.concatenate(cols), np.concatenate(keys)
    if len(key) == 0:
        return {}
    order = np.lexsort((dist[rr, cc], key))            # by pair, widest last
    last = np.r_[key[order][1:] != key[order][:-1], True]
    return {(int(k >> 32), int(k & 0xFFFFFFFF)): (int(r), int(c))
            for k, r, c in zip(key[order][last], rr[order][last], cc[order][last])}


def resample_loop(contour: np.ndarray, spacing: float, mask: np.ndarray) -> np.ndarray:
    """(K, 2) (row, col) poses along a closed pixel contour (findContours, no
    approximation): the corners of its polygon approximation, and between corners chain
    pixels at most ``spacing`` apart by arc length (chain pixels lie inside the region);
    where a chord leaves ``mask`` (around a convex obstacle) chain pixels are added."""
    chain = contour.reshape(-1, 2)
    if len(chain) < 3:
        return chain[:, ::-1].astype(int)
    corners = cv2.approxPolyDP(contour, POLY_EPS_PX, True).reshape(-1, 2)
    # approxPolyDP returns chain points: find their positions along the chain (the last
    # one where the chain passes a pixel twice), by a sorted search of pixel keys
    key = chain[:, 0].astype(np.int64) << 32 | chain[:, 1]
    by_key = np.argsort(key, kind="stable")
    pos = np.searchsorted(key[by_key], corners[:, 0].astype(np.int64) << 32 | corners[:, 1],
                          side="right") - 1
    cut = sorted(set(by_key[pos].tolist())) + [len(chain)]
    closed = np.vstack([chain, chain[:1]]).astype(float)
    arc = np.r_[0.0, np.cumsum(np.hypot(*np.diff(closed, axis=0).T))]
    keep = []
    for i, j in zip(cut[:-1], cut[1:]):
        n = max(1, int(np.ceil((arc[j] - arc[i]) / spacing)))
        keep.extend(np.searchsorted(arc, arc[i] + (arc[j] - arc[i]) * np.arange(n) / n))
    keep = np.unique(np.clip(keep, 0, len(chain) - 1))
    pts = chain[:, ::-1]
    while len(keep) > 1:
        bad = ~walks.segments_free(mask, pts[keep[:-1]], pts[keep[1:]])
        # neighbouring chain pixels always see each other, so halving the gap ends
        bad &= np.diff(keep) > 1
        if not bad.any():
            break
        keep = np.union1d(keep, (keep[:-1][bad] + keep[1:][bad]) // 2)
    return pts[keep].astype(int)


def cell_levels(cell_dist: np.ndarray, labels: np.ndarray, n_cells: int, omega: float,
                reach: float) -> np.ndarray:
    """Contour spacing per cell (index = cell label, (n_cells + 1,)): at most ``omega``,
    spread so that the innermost contour lies ``reach`` (the half-width a contour covers)
    from the cell's ridge, which leaves no strip uncovered at the centre."""
    depth = np.zeros(n_cells + 1)
    # per cell over its bounding box (ndimage.maximum sorts the whole map by label)
    for lab, box in enumerate(ndimage.find_objects(labels, n_cells), start=1):
        if box is not None:
            depth[lab] = cell_dist[box][labels[box] == lab].max()
    n = np.maximum(np.ceil((depth - reach) / omega), 1.0)
    return np.maximum((depth - reach) / n, 1.0) if omega > 0 else depth


def contour_loops(cell_dist: np.ndarray, labels: np.ndarray, omega, spacing: float,
                  mask: np.ndarray) -> dict:
    """{cell: [(level, poses (K, 2)), ...]} the contour loops of every cell, level by
    level: level i is the outline of cell_dist > i·omega (omega: a number, or one per
    cell label)."""
    omega_px = np.asarray(omega, float)[labels] if np.ndim(omega) else float(omega)
    loops = {}
    level = 0
    while True:
        inside = (cell_dist > level * omega_px).astype(np.uint8)
        if not inside.any():
            return loops
        contours, _ = cv2.findContours(inside, cv2.RETR_LIST, cv2.CHAIN_APPROX_NONE)
        for cnt in contours:
            pts = resample_loop(cnt, spacing, mask)
            cell = int(labels[pts[0, 0], pts[0, 1]])
            loops.setdefault(cell, []).append((level, pts))
        level += 1


def _rotate_to_nearest(loop: np.ndarray, p) -> np.ndarray:
    k = int(np.argmin(np.hypot(*(loop - np.asarray(p)).T)))
    return np.roll(loop, -k, axis=0)


def cell_route(loops: list, here) -> list:
    """A cell's loops from the outermost inwards (nearest first within a level), each
    rotated to start at its point nearest the robot."""
    route, todo = [], sorted(loops, key=lambda lp: lp[0])
    while todo:
        level = todo[0][0]
        same = [i for i, lp in enumerate(todo) if lp[0] == level]
        i = min(same, key=lambda i: np.hypot(*(todo[i][1] - np.asarray(here)).T).min())
        loop = _rotate_to_nearest(todo.pop(i)[1], here)
        route.append(loop)
        here = loop[-1]
    return route


def cell_order(doors: dict, first: int, cells) -> list:
    """Depth-first order of ``cells`` over the door graph from ``first``, nearest door
    first; returns [(cell, tree path from ``first`` to it)] (a cell with no door to the
    visited ones starts a new tree)."""
    adj = {c: [] for c in cells}
    for a, b in sorted(doors):
        if a in adj and b in adj:
            adj[a].append(b), adj[b].append(a)
    order, seen, stack = [], set(), [first]
    remaining = sorted(cells)
    while True:
        if not stack:
            left = [c for c in remaining if c not in seen]
            if not left:
                return order
            stack = [left[0]]
        c = stack[-1]
        if c not in seen:
            seen.add(c)
            order.append((c, list(stack)))
        nxt = [b for b in adj[c] if b not in seen]
        if nxt:
            door = doors[(min(c, nxt[0]), max(c, nxt[0]))]
            stack.append(min(nxt, key=lambda b: np.hypot(*np.subtract(
                doors[(min(c, b), max(c, b))], door))))
        else:
            stack.pop()


def via_doors(doors: dict, path_from: list, path_to: list) -> list:
    """Door points from the end of one tree path to the end of another (up to their
    common ancestor, then down)."""
    k = 0
    while k < min(len(path_from), len(path_to)) and path_from[k] == path_to[k]:
        k += 1
    cells = path_from[::-1][:len(path_from) - k + 1] + path_to[k:]
    return [doors[(min(a, b), max(a, b))] for a, b in zip(cells[:-1], cells[1:])
            if (min(a, b), max(a, b)) in doors]


def plan(problem: CoverageProblem) -> CoveragePlan:
    t0 = time.perf_counter()
    prep = common.prepare(problem)
    rc = prep.rc_px
    overlap = float(prep.param("contour_overlap", OVERLAP))
    omega = max(1.0, 2.0 * rc * (1.0 - overlap))
    spacing = max(1.0, float(prep.param("contour_step", CONTOUR_STEP)) * rc)

    # the reachable space's clearance, shared with the finish, unless a target narrows it
    dist = prep.clearance if prep.problem.target is None else walks.clearance(prep.useful)
    labels, n_cells = voronoi_cells(prep.useful, dist,
                                    float(prep.param("narrow_passage", NARROW_PASSAGE)) * rc)
    doors = critical_points(labels, dist)
    # distance to the cell's own border: walls, and the Voronoi borders to other cells
    cell_dist = walks.clearance(prep.useful & ~cell_borders(labels))
    omega_cell = cell_levels(cell_dist, labels, n_cells, omega, rc * (1.0 - overlap))
    loops = contour_loops(cell_dist, labels, omega_cell, spacing, prep.useful)

    start_cell = int(labels[prep.start_rc])
    first = start_cell if start_cell in loops else min(loops)
    seq, path_prev = [], None
    door_pts = np.asarray(list(doors.values()), int).reshape(-1, 2)
    router = None                                # built on the first link that needs it
    for cell, path in cell_order(doors, first, loops):
        here = seq[-1] if seq else np.asarray(prep.start_rc)
        vias = via_doors(doors, path_prev, path) if path_prev else []
        for loop in cell_route(loops[cell], vias[-1] if vias else here):
            if seq:
                # doors (critical points) as via poses wherever the straight link is cut
                links = walks.via_points(prep, seq[-1], loop[0], door_pts, dist)
                if links is None:
                    router = router or walks.CoarseRouter(prep, dist)
                    links = router.route(seq[-1], loop[0])
                seq.extend(links or [])
            seq.extend(loop)
        path_prev = path
    seq = np.asarray(seq, int).reshape(-1, 2)
    n_contour = len(seq)

    extra = 0
    if prep.finish == "gaps":       # step VI is ours: the published planner stops at V
        seq, extra = finish.timed_finish(prep, walks.add_covering_poses, seq,
                                         prep.param("wall_goal", walks.WALL_GOAL), dist,
                                         inner=True)
    diag = {"cells": n_cells, "doors": len(doors), "contour_poses": n_contour,
            "levels": int(max((lv for ls in loops.values() for lv, _ in ls), default=-1) + 1),
            "extra_poses": extra,
            "omega_m": [round(float(w) * prep.resolution, 3) for w in omega_cell[1:]]}
    return finish.finish_plan(prep, walks.link_all(prep, seq, dist), NAME, t0, diag)
