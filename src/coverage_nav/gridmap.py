"""Occupancy grid in the ROS ``nav_msgs/OccupancyGrid`` convention, without ROS.

``data[iy, ix]`` is the cell whose lower-left corner is ``origin + (ix, iy) * resolution``
(row 0 is the lowest y, as in the message; images are flipped on load and save).
Values: -1 unknown, 0 free, 100 occupied, 1..99 in between (``scale`` mode).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

UNKNOWN = -1
FREE = 0
OCCUPIED = 100


@dataclass
class GridMap:
    """A 2-D occupancy grid with its geometry.

    Attributes:
        data: int8 array (height, width), ROS occupancy values.
        resolution: metres per cell.
        origin: (x, y, yaw) of cell (0, 0)'s lower-left corner in the map frame.
            Only yaw = 0 is supported by the geometry helpers (as map_server's users do).
    """

    data: np.ndarray
    resolution: float
    origin: tuple = (0.0, 0.0, 0.0)
    frame_id: str = "map"
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        self.data = np.asarray(self.data, dtype=np.int8)
        if self.data.ndim != 2:
            raise ValueError(f"GridMap.data must be 2-D, got shape {self.data.shape}")
        if not (self.resolution > 0 and np.isfinite(self.resolution)):
            raise ValueError(f"GridMap.resolution must be a positive number, got {self.resolution}")
        self.origin = tuple(float(v) for v in self.origin)
        if len(self.origin) == 2:
            self.origin = (self.origin[0], self.origin[1], 0.0)

    @property
    def height(self) -> int:
        return self.data.shape[0]

    @property
    def width(self) -> int:
        return self.data.shape[1]

    @property
    def extent(self) -> tuple:
        """(xmin, xmax, ymin, ymax) in metres, for plotting with ``imshow(origin='lower')``."""
        x0, y0, _ = self.origin
        return (x0, x0 + self.width * self.resolution, y0, y0 + self.height * self.resolution)

    def free_mask(self, free_thresh: int = 0) -> np.ndarray:
        """Cells known to be free (0 <= value <= free_thresh)."""
        return (self.data >= 0) & (self.data <= free_thresh)

    def occupied_mask(self, occupied_thresh: int = 65) -> np.ndarray:
        return self.data >= occupied_thresh

    def world_to_cell(self, x, y):
        """Metric coordinates to (ix, iy) integer cell indices (may be out of bounds)."""
        ix = np.floor((np.asarray(x) - self.origin[0]) / self.resolution).astype(int)
        iy = np.floor((np.asarray(y) - self.origin[1]) / self.resolution).astype(int)
        return ix, iy

    def cell_to_world(self, ix, iy):
        """Cell indices to the metric coordinates of the cell centre."""
        x = self.origin[0] + (np.asarray(ix) + 0.5) * self.resolution
        y = self.origin[1] + (np.asarray(iy) + 0.5) * self.resolution
        return x, y

    def in_bounds(self, ix, iy):
        ix, iy = np.asarray(ix), np.asarray(iy)
        return (ix >= 0) & (iy >= 0) & (ix < self.width) & (iy < self.height)

    def same_geometry(self, other: "GridMap") -> bool:
        return (self.data.shape == other.data.shape
                and abs(self.resolution - other.resolution) < 1e-9
                and np.allclose(self.origin, other.origin, atol=1e-9))

    def crop(self, ix0: int, iy0: int, ix1: int, iy1: int) -> "GridMap":
        """The cells [iy0:iy1, ix0:ix1] (clipped to the grid) as a grid of their own, its
        origin moved so every cell keeps its place in the map frame."""
        ix0, iy0 = max(0, int(ix0)), max(0, int(iy0))
        ix1, iy1 = min(self.width, int(ix1)), min(self.height, int(iy1))
        if ix0 >= ix1 or iy0 >= iy1:
            raise ValueError(f"GridMap.crop: empty window [{ix0}:{ix1}] x [{iy0}:{iy1}]")
        x0, y0, yaw = self.origin
        return GridMap(data=self.data[iy0:iy1, ix0:ix1].copy(), resolution=self.resolution,
                       origin=(x0 + ix0 * self.resolution, y0 + iy0 * self.resolution, yaw),
                       frame_id=self.frame_id)

    def like(self, data: np.ndarray) -> "GridMap":
        """A grid with this geometry and other values."""
        return GridMap(data=data, resolution=self.resolution, origin=self.origin,
                       frame_id=self.frame_id)
