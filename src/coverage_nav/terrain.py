"""The ground's shape (docs/architecture.md §6): an optional elevation grid plus analytic
shapes, summed into one height field z(x, y) in the map frame (m, up).

Shapes are laid out in their own frame: origin (x, y), axis u along ``yaw`` (the uphill
direction of a plane or ramp, the outward direction of a crest edge), v across it.

    Plane   z = z0 + u tan(slope)                             (a uniform grade)
    Ramp    z = rise clip(u / length, 0, 1)                   (bench, grade, bench)
    Berm    z = height max(0, 1 - 2 d / width)                (a ridge with a triangular
            d: distance to the berm's polyline                 section, round ends)
    Crest   z = -min(drop, max(u, 0) tan(face))               (an edge, a face, a toe)

``HeightGrid`` is an elevation grid with heights at cell centres, read bilinearly and
clamped to its edge values outside; it serves both the world's heightmap and the raster
the simulator samples (``Terrain.raster``: every part summed once, then cheap lookups).
Every shape's ``elevation(x, y)`` is its height contribution, vectorised over arrays of
points; nothing here knows about ROS.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

RASTER_RESOLUTION = 0.1    # m, the simulator's raster (bilinear: exact on planes; faces smear a cell)
RASTER_MARGIN = 10.0       # m beyond the map the raster reaches (farther: its edge values)


def _local(x, y, ox: float, oy: float, yaw: float):
    """(u, v) of map points in a shape's frame."""
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = np.asarray(x, float) - ox, np.asarray(y, float) - oy
    return c * dx + s * dy, -s * dx + c * dy


@dataclass
class Plane:
    x: float
    y: float
    yaw: float            # rad, the uphill direction
    slope_deg: float      # grade angle, in (-90, 90)
    z: float = 0.0        # m, height at (x, y)
    type: str = "plane"

    def elevation(self, x, y):
        u, _ = _local(x, y, self.x, self.y, self.yaw)
        return self.z + u * math.tan(math.radians(self.slope_deg))


@dataclass
class Ramp:
    x: float              # foot of the ramp (u = 0)
    y: float
    yaw: float            # rad, the uphill direction
    length: float         # m, horizontal length of the grade, > 0
    rise: float           # m, height of the upper bench over the lower one
    type: str = "ramp"

    def elevation(self, x, y):
        u, _ = _local(x, y, self.x, self.y, self.yaw)
        return self.rise * np.clip(u / self.length, 0.0, 1.0)


@dataclass
class Berm:
    points: np.ndarray    # (N, 2) polyline of the ridge
    height: float         # m, > 0
    width: float          # m, base width, > 0
    type: str = "berm"

    def elevation(self, x, y):
        d = polyline_distance(self.points, x, y)
        return self.height * np.maximum(0.0, 1.0 - 2.0 * d / self.width)


@dataclass
class Crest:
    x: float              # a point on the edge
    y: float
    yaw: float            # rad, pointing out over the drop
    drop: float           # m, > 0, edge to toe
    face_deg: float = 90.0   # face angle, (0, 90]; 90: a vertical face
    type: str = "crest"

    def elevation(self, x, y):
        u, _ = _local(x, y, self.x, self.y, self.yaw)
        u = np.maximum(u, 0.0)
        if self.face_deg >= 90.0:
            return np.where(u > 0.0, -self.drop, 0.0)
        return -np.minimum(self.drop, u * math.tan(math.radians(self.face_deg)))


def polyline_distance(points: np.ndarray, x, y) -> np.ndarray:
    """Distance of map points to the polyline (N >= 2 points)."""
    px, py = np.asarray(x, float)[..., None], np.asarray(y, float)[..., None]
    a, b = points[:-1], points[1:]
    e = b - a
    t = ((px - a[:, 0]) * e[:, 0] + (py - a[:, 1]) * e[:, 1]) / np.maximum((e * e).sum(1), 1e-12)
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(px - a[:, 0] - t * e[:, 0], py - a[:, 1] - t * e[:, 1]).min(-1)


@dataclass
class HeightGrid:
    """Heights (m) at cell centres; ``z[iy, ix]`` is the cell whose lower-left corner is
    ``origin + (ix, iy) * resolution`` (row 0 at the bottom, as GridMap.data)."""

    z: np.ndarray
    resolution: float
    origin: tuple          # (x, y) of cell (0, 0)'s lower-left corner

    def __post_init__(self):
        z = np.asarray(self.z, dtype=np.float64)
        if z.ndim != 2 or z.size == 0:
            raise ValueError(f"HeightGrid.z must be a non-empty 2-D array, got shape {z.shape}")
        # At least 2 x 2 (a single row or column repeated): every lookup reads 4 cells.
        self.z = np.pad(z, ((0, max(0, 2 - z.shape[0])), (0, max(0, 2 - z.shape[1]))), mode="edge")
        self._flat = self.z.astype(np.float32).ravel()   # half the memory traffic of lookups
        self.origin = (float(self.origin[0]), float(self.origin[1]))

    def _cells(self, x, y):
        """Flat index of the lower-left of the 4 cells around each point, and the
        fractions between them; points outside read the edge values."""
        h, w = self.z.shape
        inv = 1.0 / self.resolution
        fx = np.array(x, dtype=float)          # copies: the steps below work in place
        fy = np.array(y, dtype=float)
        fx -= self.origin[0] + 0.5 * self.resolution
        fy -= self.origin[1] + 0.5 * self.resolution
        fx *= inv
        fy *= inv
        # In place: this runs on every ray sample of every scan.
        np.minimum(np.maximum(fx, 0.0, out=fx), w - 1.0, out=fx)
        np.minimum(np.maximum(fy, 0.0, out=fy), h - 1.0, out=fy)
        ix = np.minimum(fx.astype(np.intp), w - 2)
        iy = np.minimum(fy.astype(np.intp), h - 2)
        fx -= ix
        fy -= iy
        iy *= w
        iy += ix
        return iy, fx, fy

    def _corners(self, i):
        # 1-D takes: far cheaper than 2-D fancy indexing on a large raster.
        w, z = self.z.shape[1], self._flat
        return z.take(i), z.take(i + 1), z.take(i + w), z.take(i + w + 1)

    def height(self, x, y):
        i, tx, ty = self._cells(x, y)
        z00, z10, z01, z11 = self._corners(i)
        bottom = z00 + tx * (z10 - z00)
        return bottom + ty * (z01 + tx * (z11 - z01) - bottom)

    def height_and_gradient(self, x, y):
        """Heights and the surface's gradient (dz/dx, dz/dy) at map points (bilinear)."""
        i, tx, ty = self._cells(x, y)
        z00, z10, z01, z11 = self._corners(i)
        bottom, top = z00 + tx * (z10 - z00), z01 + tx * (z11 - z01)
        gx = ((z10 - z00) + ty * ((z11 - z01) - (z10 - z00))) / self.resolution
        gy = (top - bottom) / self.resolution
        return bottom + ty * (top - bottom), gx, gy

    @property
    def extent(self) -> tuple:
        h, w = self.z.shape
        return (self.origin[0], self.origin[0] + w * self.resolution,
                self.origin[1], self.origin[1] + h * self.resolution)


@dataclass
class Terrain:
    """The world's ground: ``heightmap`` (HeightGrid or None) plus ``shapes``."""

    heightmap: HeightGrid | None = None
    shapes: list = field(default_factory=list)

    def height(self, x, y):
        """Exact height (m) at map points: the heightmap's plus every shape's."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        z = self.heightmap.height(x, y) if self.heightmap is not None else np.zeros(np.broadcast(x, y).shape)
        for s in self.shapes:
            z = z + s.elevation(x, y)
        return z

    def raster(self, extent, resolution: float = RASTER_RESOLUTION,
               margin: float = RASTER_MARGIN) -> HeightGrid:
        """The height field sampled on a grid over ``extent`` (x0, x1, y0, y1) plus
        ``margin``: what the simulator rides and casts rays against."""
        x0, x1, y0, y1 = extent[0] - margin, extent[1] + margin, extent[2] - margin, extent[3] + margin
        w, h = int(math.ceil((x1 - x0) / resolution)), int(math.ceil((y1 - y0) / resolution))
        xs = x0 + (np.arange(w) + 0.5) * resolution
        ys = y0 + (np.arange(h) + 0.5) * resolution
        rows = [self.height(xs, np.full(w, yv)) for yv in ys]   # a row at a time: bounded memory
        return HeightGrid(np.asarray(rows, dtype=np.float64), resolution, (x0, y0))
