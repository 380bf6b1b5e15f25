"""2-D ray casting against the walls of an occupancy grid, one ray per lidar column.

The occupied cells' outline is extracted once as axis-aligned segments (cell edges
between an occupied and a free cell, merged into maximal runs), each with the normal of
its free side. Casting a fan of rays then needs no marching: every segment that faces
the sensor and lies within range is mapped to the few columns its angular extent
covers, the (segment, column) pairs are intersected exactly, and the nearest hit per
column is kept. The cost grows with the number of wall crossings, not with the range.
"""
from __future__ import annotations

import math

import numpy as np

from coverage_nav.gridmap import GridMap

OCCUPIED_THRESH = 65


def _runs(diff: np.ndarray):
    """Runs of equal non-zero values along the last axis of ``diff`` (rows independent,
    every row starts and ends with 0). Returns (row, first, last, value) arrays."""
    flat = diff.ravel()
    change = np.flatnonzero(np.diff(flat) != 0) + 1
    starts = np.r_[0, change]
    ends = np.r_[change, flat.size] - 1
    keep = flat[starts] != 0
    starts, ends = starts[keep], ends[keep]
    n = diff.shape[-1]
    return starts // n, starts % n, ends % n, flat[starts]


class WallSegments:
    """The walls of ``grid`` (cells >= occupied_thresh) as segments facing free space."""

    def __init__(self, grid: GridMap, occupied_thresh: int = OCCUPIED_THRESH):
        occ = np.pad(grid.data >= occupied_thresh, 1).astype(np.int8)
        res, (ox, oy) = grid.resolution, grid.origin[:2]
        # Vertical edges: x-line k between map columns k-1 and k; padded row r is map row r-1.
        k, r0, r1, val = _runs((occ[:, 1:] - occ[:, :-1]).T)
        vx = ox + k * res
        v = (vx, oy + (r0 - 1) * res, vx, oy + r1 * res, -val.astype(float), np.zeros(len(k)))
        # Horizontal edges: y-line k between map rows k-1 and k.
        k, c0, c1, val = _runs(occ[1:, :] - occ[:-1, :])
        hy = oy + k * res
        h = (ox + (c0 - 1) * res, hy, ox + c1 * res, hy, np.zeros(len(k)), -val.astype(float))
        self.x0, self.y0, self.x1, self.y1, self.nx, self.ny = (np.r_[a, b] for a, b in zip(v, h))

    def __len__(self) -> int:
        return len(self.x0)

    def cast(self, sx: float, sy: float, az0: float, columns: int, max_range: float) -> np.ndarray:
        """Horizontal distance to the nearest wall along each column's ray (inf: none).

        Column j points at world azimuth ``az0 - j * 2π / columns`` (clockwise, as an
        Ouster spins), from the sensor at (sx, sy).
        """
        best = np.full(columns, np.inf)
        # Only faces whose free side looks at the sensor can be hit first.
        px, py = self.x0 - sx, self.y0 - sy
        qx, qy = self.x1 - sx, self.y1 - sy
        facing = px * self.nx + py * self.ny < 0
        ex, ey = qx - px, qy - py
        t = np.clip(-(px * ex + py * ey) / np.maximum(ex * ex + ey * ey, 1e-12), 0.0, 1.0)
        near = np.hypot(px + t * ex, py + t * ey) <= max_range
        keep = np.flatnonzero(facing & near)
        if keep.size == 0:
            return best
        px, py, ex, ey = px[keep], py[keep], ex[keep], ey[keep]
        step = 2.0 * math.pi / columns
        a0 = np.arctan2(py, px)
        span = np.remainder(np.arctan2(py + ey, px + ex) - a0 + math.pi, 2 * math.pi) - math.pi
        u0 = (az0 - a0) / step                       # fractional column of the first end
        u1 = u0 - span / step
        lo = np.floor(np.minimum(u0, u1)).astype(np.int64)   # one column margin each side:
        hi = np.ceil(np.maximum(u0, u1)).astype(np.int64)    # the exact test below decides
        n = hi - lo + 1
        seg = np.repeat(np.arange(keep.size), n)
        col = np.repeat(lo - np.cumsum(n) + n, n) + np.arange(seg.size)
        col %= columns
        ang = az0 - col * step
        dx, dy = np.cos(ang), np.sin(ang)
        px, py, ex, ey = px[seg], py[seg], ex[seg], ey[seg]
        denom = dx * ey - dy * ex
        with np.errstate(divide="ignore", invalid="ignore"):
            dist = (px * ey - py * ex) / denom
            s = (px * dy - py * dx) / denom
        ok = (np.abs(denom) > 1e-12) & (dist > 0) & (s >= -1e-9) & (s <= 1 + 1e-9)
        np.minimum.at(best, col[ok], dist[ok])
        best[best > max_range] = np.inf
        return best
