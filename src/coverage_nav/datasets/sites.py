"""Hectare outdoor sites as a lidar SLAM run maps them, deterministic from (seed, index).

100 m x 100 m at 0.05 m/px (2000 x 2000 px) of open ground, fenced, with scattered
obstacles; each drawn as a lidar sees a solid (rim occupied, inside unknown):

  - stockpiles: 2-6 blobs of 4-12 m radius with a lumpy outline (gravel, soil);
  - machines: 4-12 boxes of 2-7 m x 1.5-3 m at any heading (excavators, trucks), some
    with an arm or boom sticking out;
  - containers and site huts: 1-4 boxes of 6 or 12 m x 2.4 m;
  - boulders: 20-60 lumpy stones of 0.3-1.5 m radius;
  - stray returns (speckle) on the ground and a few unknown patches (puddles, dips).

Obstacles keep 2 m apart and 2 m from the fence (bounding circles), so the Panther
(0.84 m wide) can reach all of the ground around them.
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from coverage_nav.datasets import generated
from coverage_nav.gridmap import FREE, OCCUPIED, UNKNOWN, GridMap

RESOLUTION = 0.05          # m per px
SIDE_PX = 2000             # 100 m
FENCE_PX = 2               # 0.1 m fence along the edge
GAP_M = 2.0                # between obstacles' bounding circles, and to the fence
STOCKPILES = (2, 7)        # counts, [lo, hi)
STOCKPILE_M = (4.0, 12.0)
MACHINES = (4, 13)
MACHINE_M = ((2.0, 7.0), (1.5, 3.0))
CONTAINERS = (1, 5)
CONTAINER_M = ((6.0, 12.0), 2.4)
BOULDERS = (20, 61)
BOULDER_M = (0.3, 1.5)
PUDDLES = (0, 6)           # unknown patches on the ground
PUDDLE_M = (0.5, 2.0)
SPECKLE_PER_M2 = 0.01
PLACE_TRIES = 40


def _lumpy(rng, cx, cy, radius, lumps: float, n: int = 48) -> np.ndarray:
    """Outline (N, 2) px of a blob: the radius varied smoothly by +-``lumps``."""
    t = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    r = np.ones(n)
    for k in (2, 3, 5):
        r += lumps / k * math.sqrt(k) * np.cos(k * t + rng.uniform(0, 2 * math.pi))
    r = radius * np.clip(r, 0.5, 1.6)
    return np.c_[cx + r * np.cos(t), cy + r * np.sin(t)]


def _box(cx, cy, length, width, heading) -> np.ndarray:
    c, s = math.cos(heading), math.sin(heading)
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [length / 2, width / 2]
    return corners @ np.array([[c, s], [-s, c]]) + [cx, cy]


class _Site:
    """Obstacle placement with bounding circles, drawn onto a 2000 x 2000 px image."""

    def __init__(self, rng):
        self.rng = rng
        self.img = np.full((SIDE_PX, SIDE_PX), FREE, np.int8)
        self.img[:FENCE_PX, :] = self.img[-FENCE_PX:, :] = OCCUPIED
        self.img[:, :FENCE_PX] = self.img[:, -FENCE_PX:] = OCCUPIED
        self.circles = []                   # (x, y, radius) px
        self.counts = {}

    def spot(self, radius_px: float) -> tuple | None:
        """A centre whose circle of ``radius_px`` keeps GAP_M from everything placed."""
        gap = GAP_M / RESOLUTION
        lo, hi = radius_px + gap + FENCE_PX, SIDE_PX - radius_px - gap - FENCE_PX
        for _ in range(PLACE_TRIES):
            x, y = self.rng.uniform(lo, hi, 2)
            if all(math.hypot(x - a, y - b) >= radius_px + r + gap for a, b, r in self.circles):
                self.circles.append((x, y, radius_px))
                return float(x), float(y)
        return None

    def solid(self, polygons, kind: str) -> None:
        """Polygons (px) as one solid obstacle: rim occupied, inside unknown."""
        window, mask = _window_mask(self.img.shape, polygons)
        generated.outline_only(self.img[window], mask, 1)
        self.counts[kind] = self.counts.get(kind, 0) + 1


def _window_mask(shape, polygons) -> tuple:
    """(slices, bool mask) of the polygons over their bounding box plus a margin: the
    drawing then costs the obstacle's size, not the whole site's."""
    pts = np.vstack(polygons)
    r0, c0 = (max(int(v) - 3, 0) for v in pts.min(axis=0)[::-1])
    r1, c1 = (min(int(v) + 4, n) for v, n in zip(pts.max(axis=0)[::-1], shape))
    mask = np.zeros((r1 - r0, c1 - c0), np.uint8)
    for poly in polygons:
        local = np.rint(np.asarray(poly) - [c0, r0]).astype(np.int32)
        cv2.fillPoly(mask, [local.reshape(-1, 1, 2)], 1)
    return (slice(r0, r1), slice(c0, c1)), mask > 0


def _blob_outlines(site: _Site, counts: tuple, radius_m: tuple, lumps: float,
                   points: int) -> list:
    """Outlines (px) of ``counts`` lumpy blobs of ``radius_m``, each placed clear of the
    rest (a blob that finds no room is left out)."""
    rng, out = site.rng, []
    for _ in range(int(rng.integers(*counts))):
        r = rng.uniform(*radius_m) / RESOLUTION
        at = site.spot(1.6 * r)                 # 1.6: the lumps reach out that far
        if at:
            out.append(_lumpy(rng, *at, r, lumps, n=points))
    return out


def _machines(site: _Site) -> None:
    rng = site.rng
    for _ in range(int(rng.integers(*MACHINES))):
        length = rng.uniform(*MACHINE_M[0]) / RESOLUTION
        width = rng.uniform(*MACHINE_M[1]) / RESOLUTION
        heading = rng.uniform(0, math.pi)
        arm = rng.random() < 0.4
        reach = length / 2 + (0.6 * length if arm else 0.0)
        at = site.spot(math.hypot(reach, width / 2))
        if not at:
            continue
        parts = [_box(*at, length, width, heading)]
        if arm:                             # a boom out of the front, 0.4 m thick
            c, s = math.cos(heading), math.sin(heading)
            tip = (at[0] + c * (length / 2 + 0.3 * length), at[1] + s * (length / 2 + 0.3 * length))
            parts.append(_box(*tip, 0.6 * length, 0.4 / RESOLUTION, heading))
        site.solid(parts, "machine")


def _containers(site: _Site) -> None:
    rng = site.rng
    for _ in range(int(rng.integers(*CONTAINERS))):
        length = float(rng.choice(CONTAINER_M[0])) / RESOLUTION
        width = CONTAINER_M[1] / RESOLUTION
        heading = float(rng.choice([0.0, math.pi / 2])) + rng.normal(0.0, 0.05)
        at = site.spot(math.hypot(length, width) / 2)
        if at:
            site.solid([_box(*at, length, width, heading)], "container")


def generate(index: int, seed: int = 0) -> GridMap:
    """Site number ``index`` of set ``seed`` (the same on every machine)."""
    rng = np.random.default_rng([seed, index, 0x517E])
    site = _Site(rng)
    # largest first: the small ones fill the gaps the big ones leave
    for poly in _blob_outlines(site, STOCKPILES, STOCKPILE_M, 0.25, 48):
        site.solid([poly], "stockpile")
    _containers(site)
    _machines(site)
    for poly in _blob_outlines(site, BOULDERS, BOULDER_M, 0.2, 16):
        site.solid([poly], "boulder")
    # puddles: unknown patches on open ground (no return from water or a dip)
    for poly in _blob_outlines(site, PUDDLES, PUDDLE_M, 0.3, 16):
        window, mask = _window_mask(site.img.shape, [poly])
        site.img[window][mask] = UNKNOWN
        site.counts["puddle"] = site.counts.get("puddle", 0) + 1
    generated.speckle(site.img, rng, SPECKLE_PER_M2, RESOLUTION)
    return GridMap(site.img, RESOLUTION, (0.0, 0.0, 0.0),
                   meta={"kind": "site", "obstacles": dict(site.counts),
                         "free_area_m2": round(generated.area_m2(site.img, RESOLUTION), 1)})


def dataset(n: int, seed: int = 0) -> generated.GeneratedDataset:
    return generated.GeneratedDataset("sites", generate, n, seed)
