"""Coverage footprints on a grid (DESIGN §7): stamp at poses, sweep along a trajectory.

Shared by the planners' metrics (a-priori coverage), the simulator's ground-truth
recorder and the coverage monitor (real coverage), so the three agree by construction.
A footprint is either a disc of ``coverage_radius`` or the robot's polygon
(``footprint``: list of (x, y) in base_link), rasterised with OpenCV in the grid's cells.
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from coverage_nav.gridmap import GridMap

_SHIFT = 4                      # OpenCV sub-pixel bits for drawing
_SCALE = 1 << _SHIFT


class CoverageFootprint:
    """Disc (``radius``) or polygon (``polygon``, base_link coordinates) footprint."""

    def __init__(self, radius: float | None = None, polygon=None):
        if (radius is None) == (polygon is None):
            raise ValueError("CoverageFootprint: give exactly one of radius or polygon")
        if radius is not None and not (radius > 0 and math.isfinite(radius)):
            raise ValueError(f"CoverageFootprint: radius must be > 0, got {radius}")
        self.radius = radius
        self.polygon = None if polygon is None else np.asarray(polygon, dtype=float).reshape(-1, 2)
        if self.polygon is not None and len(self.polygon) < 3:
            raise ValueError("CoverageFootprint: polygon needs at least 3 points")

    def outline(self, x: float, y: float, yaw: float) -> np.ndarray:
        """Footprint polygon in the map frame at pose (x, y, yaw)."""
        if self.polygon is None:
            t = np.linspace(0, 2 * math.pi, 32, endpoint=False)
            return np.c_[x + self.radius * np.cos(t), y + self.radius * np.sin(t)]
        c, s = math.cos(yaw), math.sin(yaw)
        p = self.polygon
        return np.c_[x + c * p[:, 0] - s * p[:, 1], y + s * p[:, 0] + c * p[:, 1]]


def _to_px(grid: GridMap, pts: np.ndarray) -> np.ndarray:
    """Map-frame points to fixed-point pixel coordinates (x right, y = row index)."""
    px = (np.asarray(pts, dtype=float) - np.array(grid.origin[:2])) / grid.resolution - 0.5
    return np.round(px * _SCALE).astype(np.int32)


def stamp(mask: np.ndarray, grid: GridMap, fp: CoverageFootprint, x: float, y: float,
          yaw: float = 0.0) -> None:
    """Mark (set to 1) the cells of uint8 ``mask`` whose centres the footprint covers."""
    if fp.polygon is None:
        c = _to_px(grid, [[x, y]])[0]
        r = int(round(fp.radius / grid.resolution * _SCALE))
        cv2.circle(mask, (int(c[0]), int(c[1])), r, 1, -1, cv2.LINE_8, _SHIFT)
    else:
        cv2.fillPoly(mask, [_to_px(grid, fp.outline(x, y, yaw))], 1, cv2.LINE_8, _SHIFT)


def sweep(mask: np.ndarray, grid: GridMap, fp: CoverageFootprint, poses) -> None:
    """Mark what the footprint covers moving continuously through ``poses`` (N×3 x, y, yaw).

    Discs: a thick line (capsule) per segment. Polygons: the convex hull of the footprint
    at consecutive sub-sampled poses, so translation is exact and rotation is sampled
    every ~2° or half a cell.
    """
    poses = np.asarray(poses, dtype=float).reshape(-1, 3)
    if len(poses) == 0:
        return
    if fp.polygon is None:
        stamp(mask, grid, fp, *poses[0])
        pts = _to_px(grid, poses[:, :2])
        thick = max(1, int(round(2 * fp.radius / grid.resolution)))
        for a, b in zip(pts[:-1], pts[1:]):
            if np.any(a != b):
                cv2.line(mask, tuple(int(v) for v in a), tuple(int(v) for v in b), 1,
                         thick, cv2.LINE_8, _SHIFT)
                cv2.circle(mask, (int(b[0]), int(b[1])),
                           int(round(fp.radius / grid.resolution * _SCALE)), 1, -1,
                           cv2.LINE_8, _SHIFT)
        return
    stamp(mask, grid, fp, *poses[0])
    for p, q in zip(poses[:-1], poses[1:]):
        dyaw = math.atan2(math.sin(q[2] - p[2]), math.cos(q[2] - p[2]))
        dist = math.hypot(q[0] - p[0], q[1] - p[1])
        n = max(1, int(math.ceil(max(abs(dyaw) / math.radians(2.0), dist / (0.5 * grid.resolution)
                                     if abs(dyaw) > 1e-9 else 1))))
        prev = fp.outline(*p)
        for k in range(1, n + 1):
            t = k / n
            cur = fp.outline(p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * dyaw)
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
