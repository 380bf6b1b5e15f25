"""Coverage gain: how much of what is still to cover (``todo``, a bool grid) a pose, the
drive between two poses, or the best pose anywhere would add. The pose loop skips poses
that add too little; a re-plan is not asked for when no pose would add enough.
"""
from __future__ import annotations

import cv2
import numpy as np


def disc(radius_px: float) -> np.ndarray:
    """uint8 disc structuring element of the given radius in cells."""
    r = max(0, int(np.floor(radius_px)))
    yy, xx = np.mgrid[-r:r + 1, -r:r + 1]
    return (xx * xx + yy * yy <= radius_px * radius_px + 1e-9).astype(np.uint8)


def pose_new_cells(grid_shape, resolution: float, origin, pose, radius: float,
                   todo: np.ndarray) -> tuple:
    """(cells of ``todo`` under the disc of ``radius`` at ``pose``, cells of the disc
    inside the grid): how much a pose would still add."""
    return sweep_new_cells(grid_shape, resolution, origin, pose, pose, radius, todo)


def sweep_new_cells(grid_shape, resolution: float, origin, a, b, radius: float,
                    todo: np.ndarray, end_radius: float = 0.0) -> tuple:
    """(cells of ``todo`` within ``radius`` of the segment from ``a`` to ``b``, cells of that
    band inside the grid): how much the drive from a to b would still add; less the discs
    of ``end_radius`` round its ends: what the way between two poses adds."""
    h, w = grid_shape
    r = radius / resolution
    pa = np.array([(a[0] - origin[0]) / resolution - 0.5, (a[1] - origin[1]) / resolution - 0.5])
    pb = np.array([(b[0] - origin[0]) / resolution - 0.5, (b[1] - origin[1]) / resolution - 0.5])
    lo, hi = np.minimum(pa, pb) - r, np.maximum(pa, pb) + r
    x0, x1 = max(0, int(np.floor(lo[0]))), min(w, int(np.ceil(hi[0])) + 1)
    y0, y1 = max(0, int(np.floor(lo[1]))), min(h, int(np.ceil(hi[1])) + 1)
    if x0 >= x1 or y0 >= y1:
        return 0, 0
    yy, xx = np.mgrid[y0:y1, x0:x1]
    d = pb - pa
    t = np.clip(((xx - pa[0]) * d[0] + (yy - pa[1]) * d[1]) / max(float(d @ d), 1e-12), 0.0, 1.0)
    inside = (xx - pa[0] - t * d[0]) ** 2 + (yy - pa[1] - t * d[1]) ** 2 <= r * r
    re = end_radius / resolution
    if re > 0:
        for p in (pa, pb):
            inside &= (xx - p[0]) ** 2 + (yy - p[1]) ** 2 > re * re
    return int((todo[y0:y1, x0:x1] & inside).sum()), int(inside.sum())


def best_disc_gain(todo: np.ndarray, radius_px: float, centres: np.ndarray | None = None) -> float:
    """The largest fraction of a disc of ``radius_px`` cells (centred on any cell of
    ``centres``, default all; the part inside the grid) that ``todo`` fills: no pose there
    adds more than this (what ``pose_new_cells`` measures for one pose, for all at once)."""
    kernel = disc(radius_px).astype(np.float32)
    hits = cv2.filter2D(todo.astype(np.float32), -1, kernel, borderType=cv2.BORDER_CONSTANT)
    cells = cv2.filter2D(np.ones(todo.shape, np.float32), -1, kernel, borderType=cv2.BORDER_CONSTANT)
    gain = hits / np.maximum(cells, 1.0)
    if centres is not None:
        gain = np.where(centres, gain, 0.0)
    return float(gain.max()) if todo.any() else 0.0
