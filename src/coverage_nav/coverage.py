"""Coverage footprints on a grid (docs/architecture.md §7): stamp at poses, sweep along a trajectory.

Shared by the planners' metrics (a-priori coverage), the simulator's ground-truth
recorder and the coverage monitor (real coverage), so the three agree by construction.
A footprint is either a disc of ``coverage_radius`` or the robot's polygon
(``footprint``: list of (x, y) in base_link), rasterised with OpenCV in the grid's cells.
"""
from __future__ import annotations

import math

import cv2
import numpy as np
from shapely.geometry import Polygon

from coverage_nav.gridmap import GridMap

_SHIFT = 4                      # OpenCV sub-pixel bits for drawing
_SCALE = 1 << _SHIFT


class CoverageFootprint:
    """Disc (``radius``) or polygon (``polygon``, base_link coordinates) footprint.

    OpenCV fills every pixel its outline touches; drawing the shape half a cell smaller
    makes the filled cells those whose centres lie inside the true shape.
    """

    def __init__(self, radius: float | None = None, polygon=None):
        if (radius is None) == (polygon is None):
            raise ValueError("CoverageFootprint: give exactly one of radius or polygon")
        if radius is not None and not (radius > 0 and math.isfinite(radius)):
            raise ValueError(f"CoverageFootprint: radius must be > 0, got {radius}")
        self.radius = radius
        self.polygon = None if polygon is None else np.asarray(polygon, dtype=float).reshape(-1, 2)
        if self.polygon is not None and len(self.polygon) < 3:
            raise ValueError("CoverageFootprint: polygon needs at least 3 points")
        self._shrunk = {}

    def drawn_radius_px(self, resolution: float) -> float:
        """Radius in cells to hand OpenCV so that the fill samples cell centres."""
        return max(self.radius / resolution - 0.5, 0.0)

    def drawn_polygon(self, resolution: float) -> np.ndarray:
        """The polygon shrunk by half a cell (mitred), cached per resolution."""
        if resolution not in self._shrunk:
            shrunk = Polygon(self.polygon).buffer(-0.5 * resolution, join_style=2)
            pts = self.polygon if shrunk.is_empty else np.asarray(shrunk.exterior.coords)[:-1]
            self._shrunk[resolution] = pts
        return self._shrunk[resolution]

    def outline(self, x: float, y: float, yaw: float, resolution: float | None = None) -> np.ndarray:
        """Footprint polygon in the map frame at pose (x, y, yaw); with ``resolution``,
        the half-cell-smaller one that is drawn."""
        if self.polygon is None:
            r = self.radius if resolution is None else self.drawn_radius_px(resolution) * resolution
            t = np.linspace(0, 2 * math.pi, 32, endpoint=False)
            return np.c_[x + r * np.cos(t), y + r * np.sin(t)]
        c, s = math.cos(yaw), math.sin(yaw)
        p = self.polygon if resolution is None else self.drawn_polygon(resolution)
        return np.c_[x + c * p[:, 0] - s * p[:, 1], y + s * p[:, 0] + c * p[:, 1]]


def _to_px(grid: GridMap, pts: np.ndarray) -> np.ndarray:
    """Map-frame points to fixed-point pixel coordinates (x right, y = row index)."""
    px = (np.asarray(pts, dtype=float) - np.array(grid.origin[:2])) / grid.resolution - 0.5
    return np.round(px * _SCALE).astype(np.int32)


def stamp(mask: np.ndarray, grid: GridMap, fp: CoverageFootprint, x: float, y: float,
          yaw: float = 0.0) -> None:
    """Mark (set to 1) the cells of uint8 ``mask`` whose centres the footprint covers."""
    if fp.polygon is None:
        _disc(mask, grid, fp, x, y)
    else:
        cv2.fillPoly(mask, [_to_px(grid, fp.outline(x, y, yaw, grid.resolution))], 1,
                     cv2.LINE_8, _SHIFT)


def _disc(mask, grid, fp, x, y):
    c = _to_px(grid, [[x, y]])[0]
    r = int(round(fp.drawn_radius_px(grid.resolution) * _SCALE))
    cv2.circle(mask, (int(c[0]), int(c[1])), r, 1, -1, cv2.LINE_8, _SHIFT)


def _capsule_body(mask, grid, fp, p, q):
    """The rectangle between two disc centres (the caps are stamped separately)."""
    d = np.array([q[0] - p[0], q[1] - p[1]])
    length = float(np.hypot(*d))
    if length < 1e-9:
        return
    n = np.array([-d[1], d[0]]) / length * fp.drawn_radius_px(grid.resolution) * grid.resolution
    a, b = np.asarray(p[:2]), np.asarray(q[:2])
    cv2.fillConvexPoly(mask, _to_px(grid, np.array([a + n, b + n, b - n, a - n])), 1,
                       cv2.LINE_8, _SHIFT)


def sweep(mask: np.ndarray, grid: GridMap, fp: CoverageFootprint, poses) -> None:
    """Mark what the footprint covers moving continuously through ``poses`` (N×3 x, y, yaw).

    Discs: a thick line (capsule) per segment. Polygons: the convex hull of the footprint
    at consecutive sub-sampled poses, so translation is exact and rotation is sampled
    every 2°.
    """
    poses = np.asarray(poses, dtype=float).reshape(-1, 3)
    if len(poses) == 0:
        return
    if fp.polygon is None:
        _disc(mask, grid, fp, *poses[0, :2])
        for p, q in zip(poses[:-1], poses[1:]):
            _capsule_body(mask, grid, fp, p, q)
            _disc(mask, grid, fp, *q[:2])
        return
    stamp(mask, grid, fp, *poses[0])
    for p, q in zip(poses[:-1], poses[1:]):
        dyaw = math.atan2(math.sin(q[2] - p[2]), math.cos(q[2] - p[2]))
        # The hull of two footprints is exact for translation; rotation is sampled.
        n = max(1, int(math.ceil(abs(dyaw) / math.radians(2.0))))
        prev = fp.outline(*p, grid.resolution)
        for k in range(1, n + 1):
            t = k / n
            cur = fp.outline(p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * dyaw,
                             grid.resolution)
            hull = cv2.convexHull(_to_px(grid, np.vstack([prev, cur])))
            cv2.fillConvexPoly(mask, hull, 1, cv2.LINE_8, _SHIFT)
            prev = cur


class CoverageGrid:
    """Accumulates covered cells over a grid's geometry, restricted to an area mask.

    Args:
        grid: the map whose geometry the coverage uses.
        area_mask: bool (H, W) cells that count (the target area's free cells).
        footprint: CoverageFootprint.
    """

    def __init__(self, grid: GridMap, area_mask: np.ndarray, footprint: CoverageFootprint):
        self.grid = grid
        self.area_mask = np.asarray(area_mask, dtype=bool)
        self.footprint = footprint
        self.covered = np.zeros(grid.data.shape, dtype=np.uint8)
        self._last = None

    def reset(self) -> None:
        self.covered[:] = 0
        self._last = None

    def add_pose(self, x: float, y: float, yaw: float = 0.0) -> None:
        """Extend the swept trajectory to (x, y, yaw)."""
        cur = (x, y, yaw)
        sweep(self.covered, self.grid, self.footprint, [cur] if self._last is None else [self._last, cur])
        self._last = cur

    def break_trajectory(self) -> None:
        """The next pose starts a new stroke (e.g. after a teleport)."""
        self._last = None

    def percent(self) -> float:
        total = int(self.area_mask.sum())
        if total == 0:
            return 0.0
        return 100.0 * int((self.covered.astype(bool) & self.area_mask).sum()) / total

    def as_occupancy(self) -> np.ndarray:
        """int8 grid: 100 covered area cell, 0 uncovered area cell, -1 outside the area."""
        out = np.full(self.covered.shape, -1, dtype=np.int8)
        out[self.area_mask] = 0
        out[self.area_mask & self.covered.astype(bool)] = 100
        return out
