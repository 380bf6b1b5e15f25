"""Fast exact mask operations the planners' preparation needs at every call.

    disc_dilate(mask, kernel)
        cv2.dilate(mask, kernel) for a disc-like kernel, from one exact distance transform:
        a large disc kernel costs cv2.dilate O(kernel pixels) per pixel, this O(1) plus a
        check of the few rim offsets on the pixels whose distance lies on the rim.
    clearance(mask), segments_free(mask, a, b, clear)
        distance to the outside of a mask; vectorised straight-segment tests.
    NearestPixel(mask)
        nearest True pixel of ``mask`` to any pixels (a KD-tree over the mask's outline),
        for the few hundred points a planner snaps, instead of a whole-map feature
        transform.
"""
from __future__ import annotations

import cv2
import numpy as np
from scipy.spatial import cKDTree

RIM_TOLERANCE = 1e-3     # px: float32 distances of sqrt(integer) are far more precise


def _rim(kernel: np.ndarray) -> tuple:
    """(lo, hi, rim offsets): every offset shorter than lo is in the kernel, none is longer
    than hi, and the kernel's offsets of length >= lo ((M, 2) (d_row, d_col))."""
    k0, k1 = kernel.shape[0] // 2, kernel.shape[1] // 2
    dr, dc = np.mgrid[-k0:kernel.shape[0] - k0, -k1:kernel.shape[1] - k1]
    length = np.hypot(dr, dc)
    inside = kernel != 0
    # offsets past the kernel's box are outside it too: the box's half side + 1 bounds them
    lo = min(float(length[~inside].min()) if (~inside).any() else np.inf, min(k0, k1) + 1.0)
    hi = float(length[inside].max()) if inside.any() else -1.0
    rim = inside & (length >= lo - RIM_TOLERANCE)
    return lo, hi, np.c_[dr[rim], dc[rim]]


def disc_dilate(mask: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """Bool ``cv2.dilate(mask, kernel)`` (centre anchor, zero border): out[q] when
    mask[q + e] for some kernel offset e. Exact for any kernel; fast when the kernel is
    close to a disc (few offsets between its inner and outer radius)."""
    src = np.asarray(mask, bool)
    if not src.any():
        return np.zeros(src.shape, bool)
    lo, hi, rim = _rim(kernel)
    # distance from each pixel to the nearest True pixel (the kernel is applied as offsets
    # from q, so the distance of the reflected offset is the same)
    dist = cv2.distanceTransform((~src).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    out = dist < lo - RIM_TOLERANCE
    todo = np.argwhere((dist >= lo - RIM_TOLERANCE) & (dist <= hi + RIM_TOLERANCE))
    if len(todo) and len(rim):
        h, w = src.shape
        hit = np.zeros(len(todo), bool)
        for dr, dc in rim:
            r, c = todo[:, 0] + dr, todo[:, 1] + dc
            ok = (r >= 0) & (r < h) & (c >= 0) & (c < w)
            hit[ok] |= src[r[ok], c[ok]]
        out[todo[hit, 0], todo[hit, 1]] = True
    return out


class NearestPixel:
    """Nearest True pixel of a bool mask: the nearest True pixel to a pixel outside the
    mask always has a 4-neighbour outside it (a step towards the query would be closer),
    so a KD-tree over those outline pixels answers exactly (ties may pick another pixel
    at the same distance)."""

    def __init__(self, mask: np.ndarray):
        self.mask = np.asarray(mask, bool)
        inner = cv2.erode(self.mask.astype(np.uint8), cv2.getStructuringElement(
            cv2.MORPH_CROSS, (3, 3)), borderType=cv2.BORDER_CONSTANT, borderValue=0)
        self.outline = np.argwhere(self.mask & ~inner.astype(bool))
        self._tree = cKDTree(self.outline) if len(self.outline) else None

    def query(self, rc) -> tuple:
        """((N, 2) int nearest True pixels, (N,) distances in px) for (N, 2) (row, col)
        pixels inside the map; a pixel in the mask is its own nearest."""
        rc = np.asarray(rc, int).reshape(-1, 2)
        out, dist = rc.copy(), np.zeros(len(rc))
        if self._tree is None or len(rc) == 0:
            return out, np.full(len(rc), np.inf) if self._tree is None else dist
        off = ~self.mask[rc[:, 0], rc[:, 1]]
        if off.any():
            d, i = self._tree.query(rc[off])
            out[off], dist[off] = self.outline[i], d
        return out, dist


def clearance(mask: np.ndarray) -> np.ndarray:
    """Distance (px) from each cell centre to the nearest cell centre outside ``mask``."""
    return cv2.distanceTransform(np.pad(mask.astype(np.uint8), 1), cv2.DIST_L2,
                                 cv2.DIST_MASK_PRECISE)[1:-1, 1:-1]


def segments_free(mask: np.ndarray, a, b, clear: np.ndarray | None = None) -> np.ndarray:
    """Vectorised ``common.line_of_sight`` for M segments a[m] -> b[m] ((row, col)).

    With ``clear`` (``clearance(mask)``) a segment that lies in the union of its end
    points' clearance discs is accepted without sampling (most segments in open space)."""
    a, b = np.asarray(a, float).reshape(-1, 2), np.asarray(b, float).reshape(-1, 2)
    out = np.zeros(len(a), bool)
    todo = np.arange(len(a))
    if clear is not None and len(a):
        ia, ib = a.astype(int), b.astype(int)
        # every rounded sample lies within t + 0.71 px of its end point
        easy = (np.hypot(*(b - a).T) <= clear[ia[:, 0], ia[:, 1]] + clear[ib[:, 0], ib[:, 1]] - 1.5)
        out[easy] = True
        todo = todo[~easy]
    if len(todo) == 0:
        return out
    a, b = a[todo], b[todo]
    # the same samples as line_of_sight: k/n for n = ceil(2 * chebyshev length) + 1
    n = np.ceil(2 * np.abs(b - a).max(axis=1)).astype(int) + 1
    # segments of like length together: one long segment must not pad all to its length
    order = np.argsort(n, kind="stable")
    lo = 0
    while lo < len(order):
        hi = int(np.searchsorted(n[order], 2 * n[order[lo]], side="right"))
        idx = order[lo:hi]
        out[todo[idx]] = _sampled_free(mask, a[idx], b[idx], n[idx])
        lo = hi
    return out


def _sampled_free(mask, a, b, n) -> np.ndarray:
    k = np.arange(int(n.max()) + 1)[None, :]
    t = (np.minimum(k, n[:, None]) / n[:, None])[:, :, None]
    pts = np.rint(a[:, None, :] + t * (b - a)[:, None, :]).astype(int)
    h, w = mask.shape
    inside = ((pts >= 0) & (pts < (h, w))).all(axis=(1, 2))
    pts = np.clip(pts, 0, (h - 1, w - 1))
    return inside & mask[pts[..., 0], pts[..., 1]].all(axis=1)
