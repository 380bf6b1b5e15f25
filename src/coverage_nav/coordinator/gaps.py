"""Re-plan targets: what of a sub-area is still uncovered, with small gaps grown.

A grid planner whose cells are the size of the coverage footprint cannot place a pose for
a gap thinner than that footprint (the paper's sub-robot gaps, which it left uncovered).
Growing such gaps to a plannable size (dilating each until it is the footprint's width,
clipped to the cells that may be covered) makes the planner place a pose over them; the extra
target cells are already covered, so driving there costs little.
"""
from __future__ import annotations

import cv2
import numpy as np
from scipy import ndimage


def disc(radius_px: float) -> np.ndarray:
    """uint8 disc structuring element of the given radius in cells."""
    r = max(0, int(np.floor(radius_px)))
    yy, xx = np.mgrid[-r:r + 1, -r:r + 1]
    return (xx * xx + yy * yy <= radius_px * radius_px + 1e-9).astype(np.uint8)


def uncovered(region: np.ndarray, covered: np.ndarray, excluded: np.ndarray | None = None) -> np.ndarray:
    """Cells of ``region`` not ``covered`` nor ``excluded`` (all bool (H, W))."""
    out = region & ~covered
    if excluded is not None:
        out &= ~excluded
    return out


def grow_gaps(gaps: np.ndarray, allowed: np.ndarray, min_width_px: float,
              min_cells: int = 1) -> np.ndarray:
    """Grow gaps thinner than the footprint to a plannable size.

    Args:
        gaps: bool (H, W) uncovered cells.
        allowed: bool (H, W) cells a target may hold (the area's free cells).
        min_width_px: the width, in cells, a gap needs to be plannable (2 r_c); a thinner
            gap (twice its largest inscribed radius) is dilated by the half difference.
        min_cells: gaps with fewer cells are dropped (rasterisation crumbs).
    Returns:
        bool (H, W) target: the wide gaps as they are plus the thin ones grown.
    """
    labels, n = ndimage.label(gaps, structure=np.ones((3, 3)))
    out = np.zeros_like(gaps, dtype=bool)
    if n == 0:
        return out
    index = np.arange(1, n + 1)
    sizes = ndimage.sum(gaps, labels, index)
    # Largest inscribed radius of each gap: the peak of its distance transform.
    widths = 2.0 * ndimage.maximum(ndimage.distance_transform_edt(gaps), labels, index)
    grow = np.where(sizes >= min_cells, np.ceil(np.maximum(min_width_px - widths, 0.0) / 2.0), -1)
    # One dilation per distinct growth radius (a handful), not one per gap.
    for radius in np.unique(grow[grow >= 0]):
        members = np.zeros(n + 1, bool)
        members[1:] = grow == radius
        mask = members[labels]
        if radius > 0:
            mask = cv2.dilate(mask.astype(np.uint8), disc(radius)).astype(bool)
        out |= mask
    return out & allowed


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
