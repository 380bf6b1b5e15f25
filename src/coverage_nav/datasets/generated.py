"""Raster map sets made by a generator function, and the SLAM-like noise they share.

A generator is ``generate(index, seed) -> GridMap``, deterministic in (seed, index); a
``GeneratedDataset`` names its maps ``<kind>-<index>`` (``<kind>-s<seed>-<index>`` for a
seed other than 0) and offers ``ids()`` and ``grid(map_id)`` as the layout datasets do,
without ``layout``: these maps are rasters from the start (noise, rotation and unknown
cells have no polygon form).

The noise imitates what a lidar SLAM map shows of a clean plan: wall faces that wander
by a pixel (``ragged_faces``), stray returns in open space (``speckle``), and cells never
seen (``UNKNOWN``) where the generators leave them.
"""
from __future__ import annotations

import cv2
import numpy as np

from coverage_nav.gridmap import FREE, OCCUPIED, UNKNOWN

_CROSS = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))


def ragged_faces(img: np.ndarray, rng, grow_p: float, pit_p: float) -> None:
    """Wall faces one pixel rough, in place: free cells touching a wall turn occupied
    with ``grow_p`` (returns in front of the face), wall cells touching free space turn
    free with ``pit_p`` where the wall stays at least two cells thick behind them (no
    hole right through a thin wall)."""
    occ = (img == OCCUPIED).astype(np.uint8)
    free = img == FREE
    front = free & (cv2.dilate(occ, _CROSS) > 0)
    img[front & (rng.random(img.shape) < grow_p)] = OCCUPIED
    # a face cell may open when the wall behind it is thick: the eroded wall still covers
    # a neighbour of the cell, so the face moves one cell back rather than breaking through
    solid = cv2.erode(occ, _CROSS)
    backed = cv2.dilate(solid, _CROSS) > 0
    face = (occ > 0) & (solid == 0) & backed & (cv2.dilate(free.astype(np.uint8), _CROSS) > 0)
    img[face & (rng.random(img.shape) < pit_p)] = FREE


def speckle(img: np.ndarray, rng, per_m2: float, resolution: float,
            size_px: tuple = (1, 2)) -> int:
    """Stray occupied dots of ``size_px`` cells' side on the free space, ``per_m2`` per
    square metre of it, in place; returns how many were drawn."""
    rows, cols = np.nonzero(img == FREE)
    if len(rows) == 0:
        return 0
    n = int(rng.poisson(per_m2 * len(rows) * resolution ** 2))
    pick = rng.integers(0, len(rows), n)
    sides = rng.integers(size_px[0], size_px[1] + 1, n)
    for r, c, s in zip(rows[pick], cols[pick], sides):
        img[r:r + s, c:c + s] = OCCUPIED
    return n


def outline_only(img: np.ndarray, mask: np.ndarray, thickness_px: int) -> None:
    """Draw ``mask`` as a lidar sees a solid object, in place: its rim occupied and its
    inside unknown (no beam gets in)."""
    m = mask.astype(np.uint8)
    inner = cv2.erode(m, np.ones((2 * thickness_px + 1,) * 2, np.uint8)) > 0
    img[mask & ~inner] = OCCUPIED
    img[inner] = UNKNOWN


def rotate(img: np.ndarray, degrees: float) -> tuple:
    """``img`` turned by ``degrees`` about its centre, nearest-neighbour (the stair-step
    walls of a map whose axes are not the building's), unknown where nothing maps; and
    the 2x3 affine that takes (col, row) of ``img`` to the result."""
    h, w = img.shape
    m = cv2.getRotationMatrix2D((w / 2.0, h / 2.0), degrees, 1.0)
    # int8 has no warpAffine; shift to uint8 (unknown -1 -> 0, free 0 -> 1, occupied -> 101)
    out = cv2.warpAffine((img.astype(np.int16) + 1).astype(np.uint8), m, (w, h),
                         flags=cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    return (out.astype(np.int16) - 1).astype(np.int8), m


def area_m2(img: np.ndarray, resolution: float) -> float:
    """Free area in square metres."""
    return float((img == FREE).sum()) * resolution ** 2


class GeneratedDataset:
    """``n`` maps of ``generate(index, seed)``: ids() and grid(map_id)."""

    def __init__(self, kind: str, generate, n: int, seed: int = 0):
        if n < 1:
            raise ValueError(f"{kind}: the number of maps must be >= 1, got {n}")
        self.kind, self._generate, self.n, self.seed = kind, generate, int(n), int(seed)
        self._index = {self.map_id(i): i for i in range(self.n)}

    def map_id(self, index: int) -> str:
        return (f"{self.kind}-{index:04d}" if self.seed == 0
                else f"{self.kind}-s{self.seed}-{index:04d}")

    @property
    def spec(self) -> str:
        return f"{self.kind}:{self.n}" + (f":{self.seed}" if self.seed else "")

    def ids(self) -> list:
        return list(self._index)

    def grid(self, map_id: str):
        from coverage_nav.datasets.houseexpo import LayoutError
        if map_id not in self._index:
            raise LayoutError(f"{map_id}: not in {self.spec}")
        grid = self._generate(self._index[map_id], self.seed)
        grid.meta["id"] = map_id
        return grid
