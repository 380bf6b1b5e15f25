"""Polygons on grids: validation and rasterisation (shared by sim, planners, coordinator)."""
from __future__ import annotations

import cv2
import numpy as np
from shapely.geometry import Polygon
from shapely.validation import explain_validity

from coverage_nav.gridmap import GridMap


class PolygonError(ValueError):
    """An area polygon that cannot be used; the message says why."""


def validate_polygon(points, name: str = "area") -> np.ndarray:
    """Return the polygon as an (N, 2) float array, or raise PolygonError naming ``name``."""
    try:
        pts = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise PolygonError(f"{name}: must be a list of [x, y] points, got {points!r}") from None
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise PolygonError(f"{name}: must be a list of [x, y] points, got shape {pts.shape}")
    if len(pts) > 1 and np.allclose(pts[0], pts[-1]):
        pts = pts[:-1]
    if len(pts) < 3:
        raise PolygonError(f"{name}: needs at least 3 points, got {len(pts)}")
    if not np.all(np.isfinite(pts)):
        raise PolygonError(f"{name}: has NaN or infinite coordinates")
    poly = Polygon(pts)
    if not poly.is_valid:
        raise PolygonError(f"{name}: is not a simple polygon ({explain_validity(poly)})")
    if poly.area <= 0:
        raise PolygonError(f"{name}: has zero area")
    return pts


def rasterize_polygon(grid: GridMap, points) -> np.ndarray:
    """Bool (H, W) mask of the cells whose centres lie inside the polygon (map frame)."""
    pts = np.asarray(points, dtype=float)
    px = (pts - np.array(grid.origin[:2])) / grid.resolution - 0.5
    mask = np.zeros(grid.data.shape, dtype=np.uint8)
    cv2.fillPoly(mask, [np.round(px * 16).astype(np.int32)], 1, cv2.LINE_8, 4)
    return mask.astype(bool)


def se2_compose(a, b) -> tuple:
    """Pose ``b`` (x, y, yaw) given in frame ``a``, expressed in a's parent frame."""
    c, s = np.cos(a[2]), np.sin(a[2])
    return (float(a[0] + c * b[0] - s * b[1]), float(a[1] + s * b[0] + c * b[1]),
            float(np.remainder(a[2] + b[2] + np.pi, 2 * np.pi) - np.pi))


def se2_inverse(a) -> tuple:
    """The inverse transform of pose ``a`` (x, y, yaw)."""
    c, s = np.cos(a[2]), np.sin(a[2])
    return (float(-c * a[0] - s * a[1]), float(s * a[0] - c * a[1]), float(-a[2]))
