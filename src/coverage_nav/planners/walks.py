"""Pieces shared by the walk-based planners (``neural_network``, ``energy_functional``,
``contour_lines``): 8-neighbour walks over the coarse WorkingGrid, greedy extra poses for
what a walk leaves (wall passes, inner points), and cheap collision-free links.

    graph = CellGraph(prep, WorkingGrid(prep))
    graph.neighbours[i]        -> (8,) cell indices or -1, in DIRECTIONS order
    graph.escape(i, todo)      -> cells to drive through to the nearest todo cell
    seq, n = add_covering_poses(prep, seq, goal, clear, inner=False)
    vias = via_points(prep, a, b, doors)       -> up to two doors that link a to b
    seq = link_all(prep, seq)                  -> via points (CoarseRouter) on cut segments
    segments_free(mask, a, b, clear)           -> vectorised common.line_of_sight

Why the extra poses: one pose per cell leaves scallops along walls (a disc whose centre
is r_c from a wall touches it in one point) and at convex corners; the coverable pixels
there are reachable only from the outline of the configuration space, so candidates on
that outline (``finish.boundary_poses``) cover them with a few poses.
"""
from __future__ import annotations

import heapq
import math

import cv2
import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.spatial import cKDTree
from skimage.graph import MCP_Geometric
from scipy.sparse.csgraph import dijkstra

from coverage_nav.planners import common, finish
from coverage_nav.planners.masks import clearance, segments_free  # noqa: F401 (walks' API)

# (d_row, d_col) lattice steps, counter-clockwise from +x; rows grow with y, so the
# heading of a step is atan2(d_row, d_col) in the map frame too
DIRECTIONS = np.array([(0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1), (-1, 0), (-1, 1)])
HEADINGS = np.arctan2(DIRECTIONS[:, 0], DIRECTIONS[:, 1])
WALL_SPACING = 0.5          # × r_c between wall-pass candidates
WALL_GOAL = 0.99            # fraction of coverable pixels the wall passes aim at (the gap
                            # filling then goes on to fill_goal with fewer, fuller poses)


def wrap_angle(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi


def nearest_visible(prep: common.PreparedArea, pts, clear=None) -> int:
    """Index of the point of ``pts`` ((N, 2) reachable pixels) nearest to the start among
    those seen from it in a straight line; the geodesically nearest when none is."""
    pts = np.asarray(pts).reshape(-1, 2)
    start = np.asarray(prep.start_rc)
    d = np.hypot(*(pts - start).T)
    order = np.argsort(d, kind="stable")
    # nearest first, a chunk at a time: the first one seen is usually among the nearest
    for chunk in np.array_split(order, max(1, len(order) // 16)):
        seen = segments_free(prep.reachable, np.repeat(start[None], len(chunk), 0), pts[chunk],
                             clear)
        if seen.any():
            return int(chunk[np.argmax(seen)])
    geo = common.geodesic_distance(prep, [prep.start_rc])
    return int(np.argmin(geo[pts[:, 0], pts[:, 1]]))


class CellGraph:
    """The WorkingGrid's cells as a lattice with collision-free 8-neighbour moves.

    Attributes:
        grid: the WorkingGrid (``poses`` (N, 2) pixels, ``cells`` (N, 2) lattice indices).
        shape: (rows, cols) of the cell lattice.
        index: (rows, cols) int, the cell index at each lattice position, -1 where none.
        neighbours: (N, 8) int, the neighbour in each of DIRECTIONS when the straight
            segment between the two poses is collision-free, else -1.
        lattice: (N, 8) int, the cell at each lattice position around, -1 where none.
        clear: a lower bound of the clearance (px) of the reachable space.
    """

    def __init__(self, prep: common.PreparedArea, grid: common.WorkingGrid):
        self.prep, self.grid = prep, grid
        s = grid.cell_px
        self.shape = (-(-prep.target.shape[0] // s), -(-prep.target.shape[1] // s))
        n = len(grid.poses)
        self.index = np.full(self.shape, -1, int)
        self.index[grid.cells[:, 0], grid.cells[:, 1]] = np.arange(n)
        self.clear = prep.clear_bound      # enough for segment tests, no new transform
        self.neighbours = self._neighbours()
        self._graph = self._csr()
        self.router = None

    def lattice_neighbours(self, i: int) -> np.ndarray:
        """The cells at the 8 lattice positions around cell i (connected or not)."""
        nb = self.lattice[i]
        return nb[nb >= 0]

    def _neighbours(self) -> np.ndarray:
        n = len(self.grid.poses)
        nb = np.full((n, 8), -1, int)
        lat = self.grid.cells[:, None, :] + DIRECTIONS[None, :, :]            # (N, 8, 2)
        ok = ((lat >= 0) & (lat < self.shape)).all(axis=2)
        nb[ok] = self.index[lat[ok][:, 0], lat[ok][:, 1]]
        self.lattice = nb.copy()        # (N, 8) every lattice neighbour, connected or not
        # the segment test once per pair (i < j), mirrored onto j's opposite direction
        i, d = np.nonzero(nb > np.arange(n)[:, None])
        j = nb[i, d]
        free = segments_free(self.prep.reachable, self.grid.poses[i], self.grid.poses[j],
                             self.clear)
        nb[:] = -1
        nb[i[free], d[free]] = j[free]
        nb[j[free], (d[free] + 4) % 8] = i[free]
        return nb

    def _csr(self):
        i, d = np.nonzero(self.neighbours >= 0)
        j = self.neighbours[i, d]
        length = np.hypot(*(self.grid.poses[i] - self.grid.poses[j]).T) + 1e-9
        n = len(self.grid.poses)
        return coo_matrix((length, (i, j)), shape=(n, n)).tocsr()

    def start_cell(self) -> int:
        """The cell whose pose is nearest to the start (in sight of it if possible)."""
        return nearest_visible(self.prep, self.grid.poses, self.clear)

    def escape(self, i: int, todo: np.ndarray) -> list:
        """Cells to drive through, ending at the nearest cell with ``todo[j]`` (bool (N,)):
        shortest path on the cell graph, or one geodesic jump where the graph is cut.
        Empty when no todo cell is left."""
        if not todo.any():
            return []
        dist, pred = dijkstra(self._graph, indices=i, return_predecessors=True)
        cost = np.where(todo, dist, np.inf)
        j = int(np.argmin(cost))
        if not np.isfinite(cost[j]):
            # cut graph: the poses still share the reachable space; jump to the todo cell
            # nearest on the coarse router (link_all() adds the via points)
            self.router = self.router or CoarseRouter(self.prep, self.clear)
            poses = self.grid.poses
            geo = np.where(todo, self.router.distances(poses[i], poses), np.inf)
            if not np.isfinite(geo).any():      # the coarse copy closed a narrow passage
                exact = common.geodesic_distance(self.prep, [poses[i]])
                geo = np.where(todo, exact[poses[:, 0], poses[:, 1]], np.inf)
            if not np.isfinite(geo).any():
                raise common.PlanningError("a working-grid cell is cut off from the start")
            return [int(np.argmin(geo))]
        path = [j]
        while pred[path[-1]] != i:
            path.append(int(pred[path[-1]]))
        return path[::-1]


# --- extra covering poses ------------------------------------------------------------------

def _window(shape, p, k):
    """Slices of the (2k+1)^2 window around p clipped to ``shape``, and the kernel's."""
    r, c = int(p[0]), int(p[1])
    r0, r1 = max(r - k, 0), min(r + k + 1, shape[0])
    c0, c1 = max(c - k, 0), min(c + k + 1, shape[1])
    return ((slice(r0, r1), slice(c0, c1)),
            (slice(r0 - r + k, r1 - r + k), slice(c0 - c + k, c1 - c + k)))


def insert_all(prep, seq: np.ndarray, added, clear=None, tries: int = 4) -> np.ndarray:
    """``seq`` with each pose of ``added`` inserted where it lengthens the open path least
    (cheapest insertion against the original path, all poses at once), among the ``tries``
    cheapest places the first whose two new segments are collision-free; poses that share
    a place go in the order of their distance from the place's start."""
    seq = np.reshape(np.asarray(seq, int), (-1, 2))
    added = np.reshape(np.asarray(added, int), (-1, 2))
    if len(added) == 0 or len(seq) == 0:
        return np.vstack([seq, added])
    n = len(seq)
    to = np.hypot(*(added[:, None, :] - seq[None, :, :]).transpose(2, 0, 1)).astype(float)
    step = np.hypot(*np.diff(seq, axis=0).T)
    # place k: between seq[k-1] and seq[k]; 0 = before the first, n = after the last
    extra = np.c_[to[:, :1], to[:, :-1] + to[:, 1:] - step[None, :], to[:, -1:]]
    top = np.argsort(extra, axis=1, kind="stable")[:, :tries]              # (A, T)
    a_idx = np.repeat(np.arange(len(added)), top.shape[1])
    prev, nxt = np.clip(top.ravel() - 1, 0, n - 1), np.clip(top.ravel(), 0, n - 1)
    ok = (segments_free(prep.reachable, added[a_idx], seq[prev], clear)
          & segments_free(prep.reachable, added[a_idx], seq[nxt], clear)).reshape(top.shape)
    first_ok = np.where(ok.any(axis=1), ok.argmax(axis=1), 0)
    place = top[np.arange(len(added)), first_ok]
    start = seq[np.clip(place - 1, 0, n - 1)]
    along = np.hypot(*(added - start).T)
    order = np.lexsort((along, place))
    return np.insert(seq, place[order], added[order], axis=0)


def add_covering_poses(prep: common.PreparedArea, seq, goal: float, clear=None,
                       inner: bool = False, min_gain: int = 1) -> tuple:
    """Greedy (lazy) set cover: add the candidate poses that cover the most coverable
    pixels ``seq`` misses, until ``goal`` (fraction of the coverable pixels) is covered or
    no candidate adds ``min_gain`` pixels; each goes where the path grows least.
    Candidates: the wall outline (``wall_candidates``), and with ``inner`` the uncovered
    reachable pixels on a lattice r_c/4 apart (a region's ridge, open corners).

    Returns (sequence (M, 2), number added)."""
    seq = np.reshape(np.asarray(seq, int), (-1, 2))
    left = prep.coverable & ~common.covered_mask(prep, seq)
    allowed = int((1.0 - goal) * prep.coverable.sum())
    missing = int(left.sum())
    if missing <= allowed:
        return seq, 0
    ker = common.disc_kernel(prep.rc_px).astype(bool)
    k = ker.shape[0] // 2

    def gain(p):
        win, kw = _window(left.shape, p, k)
        return int(np.count_nonzero(left[win] & ker[kw]))

    # round 1: sparse wall (and inner) candidates; round 2: every outline pixel near what
    # is left (a few wall pixels are coverable from one or two outline pixels only)
    added = []
    for round_ in (1, 2):
        if missing <= allowed:
            break
        cand = _candidates(prep, left, inner) if round_ == 1 else _outline_near(prep, left)
        heap = [(-g, i) for i, g in enumerate(map(gain, cand)) if g >= min_gain]
        heapq.heapify(heap)
        while heap and missing > allowed:
            _, i = heapq.heappop(heap)
            g = gain(cand[i])               # gains only shrink: re-check the top one
            if g < min_gain:
                continue
            if heap and g < -heap[0][0]:
                heapq.heappush(heap, (-g, i))
                continue
            win, kw = _window(left.shape, cand[i], k)
            left[win] &= ~ker[kw]
            missing -= g
            added.append(cand[i])
    return insert_all(prep, seq, added, clear), len(added)


def _candidates(prep, left, inner: bool) -> np.ndarray:
    cand = [wall_candidates(prep)]
    if inner:
        s = max(1, int(0.25 * prep.rc_px))
        rr, cc = np.nonzero((left & prep.reachable)[::s, ::s])
        cand.append(np.c_[rr * s, cc * s])
    return np.unique(np.vstack(cand), axis=0)


def _outline_near(prep, left) -> np.ndarray:
    """Outline pixels of the reachable space within r_c + 1 px of an uncovered pixel."""
    outline = np.vstack(finish.boundary_poses(prep, 1.0))
    todo = np.argwhere(left)
    if len(todo) == 0:
        return outline[:0]
    near, _ = cKDTree(todo).query(outline, distance_upper_bound=prep.rc_px + 1.0)
    return outline[np.isfinite(near)]


def wall_candidates(prep: common.PreparedArea) -> np.ndarray:
    """Poses along the outline of the reachable space, WALL_SPACING·r_c apart (param
    ``wall_spacing``)."""
    spacing = max(1.0, prep.param("wall_spacing", WALL_SPACING) * prep.rc_px)
    return np.vstack(finish.boundary_poses(prep, spacing))



def via_points(prep: common.PreparedArea, a, b, vias, clear=None) -> list | None:
    """The shortest detour a -> [v1 [, v2]] -> b through at most two of ``vias`` (doors,
    say) whose every leg is a straight collision-free segment: [] when a -> b is free
    already, None when no such detour exists (finish.connect then plans one)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    mask = prep.reachable
    if segments_free(mask, [a], [b], clear)[0]:
        return []
    v = np.reshape(np.asarray(vias, float), (-1, 2))
    if len(v) == 0:
        return None
    n = len(v)
    from_a = segments_free(mask, np.repeat(a[None], n, 0), v, clear)
    to_b = segments_free(mask, v, np.repeat(b[None], n, 0), clear)
    da, db = np.hypot(*(v - a).T), np.hypot(*(v - b).T)
    one = np.where(from_a & to_b, da + db, np.inf)
    i, j = np.nonzero(from_a[:, None] & to_b[None, :] & ~np.eye(n, dtype=bool))
    two = np.full(len(i), np.inf)
    if len(i):
        mid = segments_free(mask, v[i], v[j], clear)
        two = np.where(mid, da[i] + np.hypot(*(v[i] - v[j]).T) + db[j], np.inf)
    best_one = float(one.min())
    best_two = float(two.min()) if len(two) else np.inf
    if not np.isfinite(min(best_one, best_two)):
        return None
    if best_one <= best_two:
        return [v[int(np.argmin(one))].astype(int)]
    k = int(np.argmin(two))
    return [v[i[k]].astype(int), v[j[k]].astype(int)]


class CoarseRouter:
    """Collision-free links on a coarse copy of the reachable space, cheaper than an MCP
    over the full-resolution map: blocks of ``f`` px (~r_c/4) count as free only when all
    their pixels are reachable, so straight steps between neighbouring free blocks' centres
    stay free; the coarse path is then shortened to the poses that see each other."""

    def __init__(self, prep: common.PreparedArea, clear=None):
        self.prep, self.clear = prep, clear
        self.f = f = max(1, int(round(prep.rc_px / 4)))
        h, w = prep.reachable.shape
        blocks = np.zeros((-(-h // f) * f, -(-w // f) * f), bool)
        blocks[:h, :w] = prep.reachable
        self.free = blocks.reshape(-(-h // f), f, -(-w // f), f).all(axis=(1, 3))
        self.centres = np.argwhere(self.free) * f + (f - 1) // 2
        self._mcp = MCP_Geometric(np.where(self.free, 1.0, np.inf), fully_connected=True)

    def _entry(self, p):
        """A free block whose centre sees pixel p (the nearest of a few)."""
        if len(self.centres) == 0:
            return None
        d = np.hypot(*(self.centres - np.asarray(p)).T)
        near = np.argsort(d)[:16]
        seen = segments_free(self.prep.reachable, np.repeat(np.asarray(p)[None], len(near), 0),
                             self.centres[near], self.clear)
        return tuple(self.centres[near[np.argmax(seen)]] // self.f) if seen.any() else None

    def distances(self, a, pts) -> np.ndarray:
        """Coarse geodesic distance (px) from pixel a to each of ``pts`` (inf if cut off);
        a point in a block that is not free takes its best free neighbour block's."""
        ea = self._entry(a)
        if ea is None:
            return np.full(len(pts), np.inf)
        cost, _ = self._mcp.find_costs([ea])
        cost = ndimage.minimum_filter(np.where(self.free, cost, np.inf), size=3, mode="nearest")
        blk = np.asarray(pts) // self.f
        return cost[blk[:, 0], blk[:, 1]] * self.f

    def route(self, a, b) -> list | None:
        """Via pixels for a -> b ([] when the straight segment is free; None if not found)."""
        if segments_free(self.prep.reachable, [a], [b], self.clear)[0]:
            return []
        ea, eb = self._entry(a), self._entry(b)
        if ea is None or eb is None:
            return None
        cost, _ = self._mcp.find_costs([ea], [eb], find_all_ends=True)
        if not np.isfinite(cost[eb]):
            return None
        path = np.asarray(self._mcp.traceback(eb)) * self.f + (self.f - 1) // 2
        pts = np.vstack([np.asarray(a)[None], path, np.asarray(b)[None]]).astype(int)
        return list(common.simplify_path(self.prep.reachable, pts)[1:-1])


def link_all(prep: common.PreparedArea, seq, clear=None) -> np.ndarray:
    """``seq`` with via points (CoarseRouter) wherever the straight segment between two
    consecutive poses is cut; what the router cannot link is left to finish.connect."""
    seq = np.reshape(np.asarray(seq, int), (-1, 2))
    if len(seq) < 2:
        return seq
    bad = np.nonzero(~segments_free(prep.reachable, seq[:-1], seq[1:], clear))[0]
    if len(bad) == 0:
        return seq
    router = CoarseRouter(prep, clear)
    out, last = [], 0
    for i in bad:
        out.extend(seq[last:i + 1])
        out.extend(router.route(seq[i], seq[i + 1]) or [])
        last = i + 1
    out.extend(seq[last:])
    return np.asarray(out, int).reshape(-1, 2)


def cell_lattice(prep: common.PreparedArea) -> tuple:
    """(WorkingGrid, CellGraph) of the grid-walk planners; ``cell_size`` (m) overrides
    the working grid's default cell."""
    cell = prep.param("cell_size", None)
    grid = common.WorkingGrid(prep, None if cell is None else max(1, int(cell / prep.resolution)))
    return grid, CellGraph(prep, grid)


def finish_walk(prep: common.PreparedArea, grid, graph: CellGraph, order, name: str,
                t0: float):
    """A cell walk's plan: with ``finish`` = ``gaps``, wall passes for the scallops one pose
    per cell leaves; links around obstacles, then common finishing (gap fill, yaw, timing)."""
    seq, wall = grid.poses[order], 0
    if prep.finish == "gaps":       # ours, not the published walk: the wall passes
        seq, wall = finish.timed_finish(prep, add_covering_poses, seq,
                                        prep.param("wall_goal", WALL_GOAL), graph.clear)
    diag = {"cells": int(len(grid.cells)), "cell_px": grid.cell_px,
            "revisits": int(len(order) - len(set(order))), "wall_poses": wall}
    return finish.finish_plan(prep, link_all(prep, seq, graph.clear), name, t0, diag)
