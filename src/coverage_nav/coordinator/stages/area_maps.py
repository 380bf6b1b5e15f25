"""The mission area over its map, as the stages look at it: how far a point is from the
area's edge (``edge_distance``) and the rasters several stages read (``AreaMaps``): the
area a little eroded, where an unmapped obstacle counts, each cell's distance to the map's
obstacles, the map's free space the headland rings follow.
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from coverage_nav.coordinator.stages.headland import map_free_space
from coverage_nav.geometry import rasterize_polygon


def edge_distance(area, xy) -> tuple:
    """(distance from ``xy`` to the boundary of polygon ``area``, unit inward normal of the
    nearest edge); (inf, (0, 0)) for a degenerate area."""
    ring = np.asarray(area, float).reshape(-1, 2)
    best, normal = math.inf, np.zeros(2)
    ccw = _signed_area(ring) > 0
    for a, b in zip(ring, np.roll(ring, -1, axis=0)):
        d = b - a
        length = math.hypot(*d)
        if length < 1e-9:
            continue
        u = d / length
        t = min(max(float(np.dot(np.asarray(xy, float) - a, u)), 0.0), length)
        dist = math.hypot(*(np.asarray(xy, float) - (a + t * u)))
        if dist < best:
            best = dist
            normal = np.array([-u[1], u[0]]) if ccw else np.array([u[1], -u[0]])
    return best, normal


def _signed_area(ring: np.ndarray) -> float:
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


class AreaMaps:
    """Rasters of the ``area`` polygon over ``grid``, each computed on first use and kept
    (a mission's grid and area do not change)."""

    def __init__(self, grid, area, config):
        self.grid, self.area, self.config = grid, area, config
        self._inner = self._obstacle_area = self._free_distance = self._headland_free = None

    def inner_area(self) -> np.ndarray:
        """bool grid: cells inside the area polygon two cells or more from its edge (nearer,
        the costmap marks the virtual walls' scan hits)."""
        if self._inner is None:
            self._inner = self._area_eroded(2)
        return self._inner

    def obstacle_area(self) -> np.ndarray:
        """bool grid: cells inside the area polygon ``edge_obstacle_band`` or more from its edge
        and from the map's obstacles: where an unmapped obstacle is one for the planner and
        the pose checks. Nearer a map obstacle it is that obstacle seen a few cm off (the
        localizer's error: 680 cells round circuit's fountain dropped every early plan)."""
        if self._obstacle_area is None:
            band = self.config.edge_obstacle_band
            self._obstacle_area = self._area_eroded(int(math.ceil(band / self.grid.resolution)))
            if band > 0:
                self._obstacle_area &= self.map_distance() >= band
        return self._obstacle_area

    def _area_eroded(self, cells: int) -> np.ndarray:
        """bool grid: cells inside the area polygon at least ``cells`` cells (square
        neighbourhood) from its edge."""
        inside = rasterize_polygon(self.grid, self.area).astype(np.uint8)
        if cells <= 0:
            return inside.astype(bool)
        return cv2.erode(inside, np.ones((2 * cells + 1, 2 * cells + 1), np.uint8)).astype(bool)

    def clear_of_map_obstacles(self, xy, distance: float) -> np.ndarray:
        """Bool per point: at least ``distance`` m from every occupied or unknown map cell
        (and on the map)."""
        xy = np.asarray(xy, float).reshape(-1, 2)
        ix, iy = self.grid.world_to_cell(xy[:, 0], xy[:, 1])
        h, w = self.map_distance().shape
        inside = (ix >= 0) & (iy >= 0) & (ix < w) & (iy < h)
        ok = np.zeros(len(xy), bool)
        ok[inside] = self.map_distance()[iy[inside], ix[inside]] >= distance
        return ok

    def map_distance(self) -> np.ndarray:
        """m, map cell -> its centre's distance to the nearest occupied or unknown cell's."""
        from scipy import ndimage
        if self._free_distance is None:
            self._free_distance = ndimage.distance_transform_edt(self.grid.free_mask()) * self.grid.resolution
        return self._free_distance

    def headland_free(self):
        """The map's free space over the area, whose outline the headland rings follow too
        (``headland.map_free_space``); None: the area's outline (headland_map_obstacles off)."""
        c = self.config
        if not c.headland_map_obstacles:
            return None
        if self._headland_free is None:
            self._headland_free = map_free_space(self.grid, self.area, c.headland_obstacle_min_area)
        return self._headland_free
