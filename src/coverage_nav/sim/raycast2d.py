"""Analytic 2-D ray hits with rotated rectangles and discs, vectorised over shapes x rays.

All functions take the ray origin (ox, oy) and unit directions dx, dy (W,), and return
(d_in, d_out) arrays of shape (N, W): the horizontal distances where each ray enters and
leaves each shape, inf where it misses (or the shape lies behind the sensor).
"""
from __future__ import annotations

import numpy as np


def ray_boxes(ox: float, oy: float, dx: np.ndarray, dy: np.ndarray, cx, cy, yaw, hx, hy):
    """Slab test in each box's own frame. cx, cy, yaw, hx (half length), hy: (N,)."""
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    # Ray origin and directions expressed in each box frame.
    lx = c[:, 0] * (ox - cx) + s[:, 0] * (oy - cy)
    ly = -s[:, 0] * (ox - cx) + c[:, 0] * (oy - cy)
    ldx = c * dx + s * dy
    ldy = -s * dx + c * dy
    with np.errstate(divide="ignore", invalid="ignore"):
        ix, iy = 1.0 / ldx, 1.0 / ldy
        t1 = (-hx[:, None] - lx[:, None]) * ix
        t2 = (hx[:, None] - lx[:, None]) * ix
        t3 = (-hy[:, None] - ly[:, None]) * iy
        t4 = (hy[:, None] - ly[:, None]) * iy
    t_in = np.maximum(np.minimum(t1, t2), np.minimum(t3, t4))
    t_out = np.minimum(np.maximum(t1, t2), np.maximum(t3, t4))
    hit = (t_out >= t_in) & (t_in > 0)
    return np.where(hit, t_in, np.inf), np.where(hit, t_out, np.inf)


def ray_discs(ox: float, oy: float, dx: np.ndarray, dy: np.ndarray, cx, cy, r):
    """Ray–circle roots. cx, cy, r: (N,)."""
    mx, my = (ox - cx)[:, None], (oy - cy)[:, None]
    b = mx * dx + my * dy
    disc = b * b - (mx * mx + my * my - (r * r)[:, None])
    root = np.sqrt(np.maximum(disc, 0.0))
    t_in, t_out = -b - root, -b + root
    hit = (disc >= 0) & (t_in > 0)
    return np.where(hit, t_in, np.inf), np.where(hit, t_out, np.inf)
