"""Batched 2-D geometry of the training env: rays and footprints against segments and discs.

Shapes: N envs, R rays, S segments, C discs (padded with NaN rows that never hit).
"""
from __future__ import annotations

import numpy as np


def cast(ox, oy, ang, segs, discs, max_range: float) -> np.ndarray:
    """Ranges (N, R) of rays from (ox, oy) (N,) at world angles ang (N, R).

    segs (N, S, 4), discs (N, C, 3); a ray that meets nothing reads max_range.
    """
    dx, dy = np.cos(ang)[:, :, None], np.sin(ang)[:, :, None]
    out = np.full(ang.shape, max_range, dtype=ang.dtype)
    with np.errstate(invalid="ignore", divide="ignore"):
        if segs.shape[1]:
            px, py = (segs[:, None, :, 0] - ox[:, None, None]), (segs[:, None, :, 1] - oy[:, None, None])
            ex, ey = segs[:, None, :, 2] - segs[:, None, :, 0], segs[:, None, :, 3] - segs[:, None, :, 1]
            den = dx * ey - dy * ex
            t = (px * ey - py * ex) / den
            u = (px * dy - py * dx) / den
            t = np.where((t > 0) & (u >= 0) & (u <= 1), t, np.inf)
            out = np.minimum(out, np.nanmin(np.where(np.isnan(t), np.inf, t), axis=2))
        if discs.shape[1]:
            mx, my = (ox[:, None] - discs[:, :, 0])[:, None], (oy[:, None] - discs[:, :, 1])[:, None]
            b = mx * dx + my * dy
            disc = b * b - (mx * mx + my * my - (discs[:, None, :, 2] ** 2))
            t = -b - np.sqrt(np.maximum(disc, 0.0))
            t = np.where((disc >= 0) & (t > 0), t, np.inf)
            out = np.minimum(out, np.min(np.where(np.isnan(t), np.inf, t), axis=2))
    return out


def footprint_hits(x, y, yaw, hx: float, hy: float, segs, discs) -> np.ndarray:
    """(N,) True where the hx x hy half-extent rectangle at (x, y, yaw) touches a segment
    (Liang-Barsky clip of each segment against the rectangle) or a disc."""
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    hit = np.zeros(len(x), dtype=bool)
    with np.errstate(invalid="ignore", divide="ignore"):
        if segs.shape[1]:
            def local(px, py):
                rx, ry = px - x[:, None], py - y[:, None]
                return c * rx + s * ry, -s * rx + c * ry
            ax, ay = local(segs[:, :, 0], segs[:, :, 1])
            bx, by = local(segs[:, :, 2], segs[:, :, 3])
            t0, t1 = np.zeros_like(ax), np.ones_like(ax)
            for p, d, h in ((ax, bx - ax, hx), (ay, by - ay, hy)):
                lo, hi = (-h - p) / d, (h - p) / d
                enter, leave = np.minimum(lo, hi), np.maximum(lo, hi)
                parallel = d == 0
                inside = np.abs(p) <= h
                enter = np.where(parallel, np.where(inside, -np.inf, np.inf), enter)
                leave = np.where(parallel, np.where(inside, np.inf, -np.inf), leave)
                t0, t1 = np.maximum(t0, enter), np.minimum(t1, leave)
            hit |= np.any((t0 <= t1) & ~np.isnan(ax), axis=1)
        if discs.shape[1]:
            rx, ry = discs[:, :, 0] - x[:, None], discs[:, :, 1] - y[:, None]
            lx, ly = c * rx + s * ry, -s * rx + c * ry
            qx, qy = np.clip(lx, -hx, hx), np.clip(ly, -hy, hy)
            hit |= np.any((lx - qx) ** 2 + (ly - qy) ** 2 < discs[:, :, 2] ** 2, axis=1)
    return hit


def body_extent(bearings: np.ndarray, hx: float, hy: float) -> np.ndarray:
    """Distance from the centre to the hx x hy rectangle's edge along each bearing."""
    c, s = np.abs(np.cos(bearings)), np.abs(np.sin(bearings))
    with np.errstate(divide="ignore"):
        return np.minimum(np.where(c > 0, hx / c, np.inf), np.where(s > 0, hy / s, np.inf))
