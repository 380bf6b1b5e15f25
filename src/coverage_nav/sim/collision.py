"""Footprint collision checks against the truth map, 2.5-D obstacles and actors.

The footprint is treated as its convex hull. Walls: the occupied cells of the truth map,
tested by sampling the footprint's area at half a cell (a precomputed distance transform
skips the test when the nearest wall is farther than the footprint reaches). Boxes:
separating-axis test of two convex polygons. Cylinders and actors: polygon vs disc.
"""
from __future__ import annotations

import math

import cv2
import numpy as np
from scipy.ndimage import distance_transform_edt

from coverage_nav.gridmap import GridMap

OCCUPIED_THRESH = 65  # occupancy value from which a truth-map cell is a wall


def box_corners(x: float, y: float, yaw: float, sx: float, sy: float) -> np.ndarray:
    """Corners (4, 2) of an sx x sy rectangle centred at (x, y), rotated by yaw."""
    c, s = math.cos(yaw), math.sin(yaw)
    hx, hy = sx / 2.0, sy / 2.0
    local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    return local @ np.array([[c, s], [-s, c]]) + (x, y)


def transform(points: np.ndarray, pose) -> np.ndarray:
    """base_link points (N, 2) to the map at pose (x, y, yaw)."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return points @ np.array([[c, s], [-s, c]]) + (pose[0], pose[1])


def convex_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """True when convex polygons a and b (N, 2) overlap (separating-axis theorem)."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        axes = np.c_[-edges[:, 1], edges[:, 0]]
        pa, pb = a @ axes.T, b @ axes.T
        if np.any((pa.max(0) < pb.min(0)) | (pb.max(0) < pa.min(0))):
            return False
    return True


def convex_footprint(footprint) -> np.ndarray:
    """The footprint's convex hull (N, 2), counter-clockwise."""
    hull = cv2.convexHull(np.asarray(footprint, dtype=np.float32)).reshape(-1, 2).astype(float)
    return hull[::-1].copy() if _signed_area(hull) < 0 else hull


def polygon_disc_overlap(poly: np.ndarray, cx: float, cy: float, r: float) -> bool:
    """True when the convex polygon (N, 2, counter-clockwise) and the disc overlap."""
    p = poly
    q = np.roll(poly, -1, axis=0)
    e = q - p
    w = np.array([cx, cy]) - p
    if np.all(e[:, 0] * w[:, 1] - e[:, 1] * w[:, 0] >= 0):   # centre inside
        return True
    t = np.clip((w * e).sum(1) / np.maximum((e * e).sum(1), 1e-12), 0.0, 1.0)
    d2 = ((p + t[:, None] * e - (cx, cy)) ** 2).sum(1)
    return bool(d2.min() < r * r)


class CollisionChecker:
    """Answers "does the footprint at this pose touch anything?" with what it touched.

    Args:
        truth: the real static world (occupied cells are walls).
        footprint: (N, 2) polygon in base_link.
        obstacles: world.Box / world.Cylinder list (static).
    """

    def __init__(self, truth: GridMap, footprint, obstacles=()):
        self.footprint = convex_footprint(footprint)
        self.reach = float(np.hypot(*self.footprint.T).max())
        self.truth = truth
        self._occ = truth.data >= OCCUPIED_THRESH
        # Distance (m) from each cell centre to the nearest wall cell centre.
        self._edt = distance_transform_edt(~self._occ) * truth.resolution if self._occ.any() \
            else np.full(self._occ.shape, np.inf)
        self._samples = _area_samples(self.footprint, truth.resolution / 2.0)
        self.obstacles = list(obstacles)
        self._obs_shapes = [_obstacle_shape(o) for o in self.obstacles]

    def hits_wall(self, pose) -> bool:
        ix, iy = self.truth.world_to_cell(pose[0], pose[1])
        if self.truth.in_bounds(ix, iy):
            # A wall farther than the footprint's reach plus a cell diagonal cannot touch it.
            if self._edt[iy, ix] > self.reach + 1.5 * self.truth.resolution:
                return False
        pts = transform(self._samples, pose)
        ix, iy = self.truth.world_to_cell(pts[:, 0], pts[:, 1])
        inside = self.truth.in_bounds(ix, iy)
        return bool(self._occ[iy[inside], ix[inside]].any())

    def check(self, pose, actors=()) -> str | None:
        """Name of what the footprint at ``pose`` touches ('wall', 'obstacles[i]',
        'actors[i]'), or None. ``actors``: iterable of (x, y, radius)."""
        if self.hits_wall(pose):
            return "wall"
        poly = None
        for i, (kind, data, radius) in enumerate(self._obs_shapes):
            if math.hypot(data[0] - pose[0], data[1] - pose[1]) > self.reach + radius:
                continue
            poly = transform(self.footprint, pose) if poly is None else poly
            hit = convex_overlap(poly, data[2]) if kind == "box" else \
                polygon_disc_overlap(poly, data[0], data[1], radius)
            if hit:
                return f"obstacles[{i}]"
        for i, (ax, ay, ar) in enumerate(actors):
            if math.hypot(ax - pose[0], ay - pose[1]) > self.reach + ar:
                continue
            poly = transform(self.footprint, pose) if poly is None else poly
            if polygon_disc_overlap(poly, ax, ay, ar):
                return f"actors[{i}]"
        return None


def _signed_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _area_samples(poly: np.ndarray, step: float) -> np.ndarray:
    """Points on a ``step`` lattice inside the polygon plus its outline, in base_link."""
    lo, hi = poly.min(0), poly.max(0)
    gx = np.linspace(lo[0], hi[0], max(2, int(math.ceil((hi[0] - lo[0]) / step)) + 1))
    gy = np.linspace(lo[1], hi[1], max(2, int(math.ceil((hi[1] - lo[1]) / step)) + 1))
    pts = np.stack(np.meshgrid(gx, gy), -1).reshape(-1, 2)
    path = cv2.pointPolygonTest
    contour = poly.astype(np.float32).reshape(-1, 1, 2)
    inside = np.array([path(contour, (float(px), float(py)), False) >= 0 for px, py in pts])
    return pts[inside]


def _obstacle_shape(obs):
    """('box', (x, y, corners), bounding radius) or ('cylinder', (x, y), radius)."""
    if obs.type == "box":
        corners = box_corners(obs.x, obs.y, obs.yaw, obs.size[0], obs.size[1])
        return "box", (obs.x, obs.y, corners), 0.5 * math.hypot(obs.size[0], obs.size[1])
    return "cylinder", (obs.x, obs.y), obs.radius
