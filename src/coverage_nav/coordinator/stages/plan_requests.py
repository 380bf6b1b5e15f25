"""Planner requests for a target: the re-plan policy.

A planner that sweeps the whole polygon it gets (boustrophedon) would sweep the hull of
scattered leftovers, i.e. the whole sub-area again. So a target is cut into parts
(``target_parts``: its connected pieces; in a re-plan each further cut into squares), each
part asked for on its own around its own hull (``plan_polygon``) on the map cut to that
hull, the parts visited nearest first and their plans joined (``ReplanPolicy.plan``).

ROS-free: the planner is a callable ``call(PlanPart) -> PlanAnswer``
(``ros.mission_io.RosPlanner`` makes it a /plan_coverage call).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from coverage_nav.coordinator.interfaces import PlanAnswer
from coverage_nav.gridmap import GridMap


def plan_polygon(target: np.ndarray, grid, area, margin: float):
    """The polygon to hand the planner with ``target``: the convex hull of the target cells
    grown by ``margin`` (m), clipped to the mission area. Planners that sweep their whole
    area (boustrophedon) then sweep only around what is left, and lanes may still reach
    a tile's border. Returns an (N, 2) array, or None when nothing is left."""
    from shapely.geometry import MultiPoint, Polygon
    rows, cols = np.nonzero(target)
    if len(rows) == 0:
        return None
    xs, ys = grid.cell_to_world(cols, rows)
    h = 0.5 * grid.resolution
    corners = np.r_[np.c_[xs - h, ys - h], np.c_[xs + h, ys + h], np.c_[xs - h, ys + h], np.c_[xs + h, ys - h]]
    shape = MultiPoint(corners).convex_hull.buffer(margin, join_style=2).intersection(Polygon(area))
    if shape.is_empty or shape.geom_type != "Polygon":
        return np.asarray(area, float)
    return np.asarray(shape.exterior.coords)[:-1]


def target_parts(target, max_parts: int, tile_px: int = 0) -> list:
    """The target's 8-connected parts (bool masks), each cut further into ``tile_px``
    squares when that is > 0 (an L of leftovers along two walls would otherwise span the
    whole sub-area's hull), largest first; parts past ``max_parts`` join the last one."""
    labels, n = ndimage.label(target, structure=np.ones((3, 3)))
    if n == 0:
        return [target]
    if tile_px > 0:
        rows, cols = np.indices(target.shape)
        tiles = (rows // tile_px) * (target.shape[1] // tile_px + 1) + cols // tile_px
        keyed = np.where(target, labels.astype(np.int64) * (int(tiles.max()) + 1) + tiles, 0)
        _, inverse = np.unique(keyed, return_inverse=True)
        labels = inverse.reshape(target.shape)
        n = int(labels.max())
    if n <= 1:
        return [target]
    sizes = ndimage.sum(target, labels, np.arange(1, n + 1))
    order = np.argsort(-sizes) + 1
    parts = [labels == k for k in order[:max_parts]]
    for k in order[max_parts:]:
        parts[-1] |= labels == k
    return parts


def planning_grid(grid: GridMap, obstacles) -> GridMap:
    """``grid`` with the unmapped ``obstacles`` (bool, may be None) marked occupied: the map
    the planner plans on."""
    if obstacles is None:
        return grid
    data = grid.data.copy()
    data[obstacles] = 100
    return grid.like(data)


@dataclass
class PlanPart:
    """One planner request: sweep ``area`` covering ``target`` on ``grid`` from ``start``."""

    grid: GridMap              # the planning map, cut to the area and crop_margin round it
    target: np.ndarray         # bool, the part's cells on that grid
    area: np.ndarray           # (N, 2) polygon in the map frame
    start: tuple               # (x, y, yaw) where the robot will be


@dataclass
class ReplanPolicy:
    """How a target becomes planner requests (see the module's docstring)."""

    max_parts: int = 8         # requests per re-plan at most (the rest joins the last)
    part_size: float = 2.5     # m, leftovers are cut into squares this big, each its own request
    crop_margin: float = 1.0   # m, a request's map reaches this far past its area polygon

    def parts(self, target: np.ndarray, resolution: float, replan: bool) -> list:
        """The target's parts: the first plan of a sub-area sweeps it whole (its connected
        pieces); re-plans cut what is left into ``part_size`` squares."""
        tile_px = int(round(self.part_size / resolution)) if replan else 0
        return target_parts(target, self.max_parts, tile_px)

    def request(self, grid: GridMap, target: np.ndarray, area, margin: float, start) -> PlanPart:
        """The request for ``target``: around its hull grown by ``margin`` within the mission
        ``area``, on the map cut to that polygon (a 2.5 m leftover's request carried the whole
        600 x 600 map twice, map and target, and the planner prepared all of it; cut, it
        plans ~9x faster, and the robot stands still for less of a re-plan)."""
        polygon = plan_polygon(target, grid, area, margin)
        if polygon is None:
            return PlanPart(grid, target, np.asarray(area), start)
        grid, target = self.cropped(grid, target, polygon)
        return PlanPart(grid, target, polygon, start)

    def cropped(self, grid: GridMap, target: np.ndarray, polygon) -> tuple:
        """(grid, target) cut to ``polygon``'s bounding box and ``crop_margin`` round it."""
        lo = np.min(polygon, axis=0) - self.crop_margin
        hi = np.max(polygon, axis=0) + self.crop_margin
        (ix0, ix1), (iy0, iy1) = grid.world_to_cell(np.array([lo[0], hi[0]]), np.array([lo[1], hi[1]]))
        ix0, iy0 = max(0, ix0), max(0, iy0)
        ix1, iy1 = min(grid.width, ix1 + 1), min(grid.height, iy1 + 1)
        return grid.crop(ix0, iy0, ix1, iy1), target[iy0:iy1, ix0:ix1]

    def plan(self, grid: GridMap, parts: list, start, area, margin: float, call) -> PlanAnswer:
        """One plan over ``parts``: each asked for (``call(PlanPart) -> PlanAnswer``) from where
        the plan so far ends, the part whose nearest cell is nearest to there first; the
        answers joined. None answering: the union of the parts asked for at once."""
        answers, left = [], list(parts)
        pos = np.asarray(start, float)
        while left:
            part = left.pop(_nearest_part(grid, left, pos))
            answer = call(self.request(grid, part, area, margin, pos))
            if answer.success and len(answer.poses):
                answers.append(answer)
                pos = np.asarray(answer.poses[-1], float)
        if not answers:
            if not parts:
                return PlanAnswer(False, np.zeros((0, 3)), "nothing to plan")
            return call(self.request(grid, np.logical_or.reduce(parts), area, margin, start))
        return PlanAnswer(True, np.vstack([a.poses for a in answers]),
                          "; ".join(a.message for a in answers),
                          sum(a.planning_time for a in answers),
                          float(np.mean([a.expected_coverage for a in answers])))


def _nearest_part(grid: GridMap, parts: list, pos: np.ndarray) -> int:
    """Index of the part whose nearest cell is nearest to ``pos`` (x, y, ...)."""
    return int(np.argmin([np.min(np.hypot(*(grid.cell_to_world(c, r) - pos[:2, None]))) for r, c in
                          (np.nonzero(p) for p in parts)]))
