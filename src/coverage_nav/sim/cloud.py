"""A lidar scan as arrays, and its ouster-ros point layout.

The cloud is organised as the ouster-ros driver publishes it: ``channels`` rows (row 0 =
highest beam, ``ring`` = row) x ``columns``; a beam without a return has range 0 and
x = y = z = 0. Points are in the sensor frame (``os_sensor``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Per-point ground-truth labels of /sim/points_labeled.
NONE, GROUND, STATIC, OBSTACLE, ACTOR, SELF, OUTLIER = range(7)
LABEL_NAMES = ("none", "ground", "static", "obstacle", "actor", "self", "outlier")

# ouster-ros' original point type (PCL_ADD_POINT4D + fields, 16-byte aligned: 48 bytes).
OUSTER_FIELDS = (("x", "<f4", 0), ("y", "<f4", 4), ("z", "<f4", 8), ("intensity", "<f4", 16),
                 ("t", "<u4", 20), ("reflectivity", "<u2", 24), ("ring", "<u2", 26),
                 ("ambient", "<u2", 28), ("range", "<u4", 32))
LABEL_FIELD = ("label", "u1", 36)   # sim only: in the padding, same point size
POINT_STEP = 48


def ouster_dtype(with_label: bool = False) -> np.dtype:
    fields = OUSTER_FIELDS + ((LABEL_FIELD,) if with_label else ())
    return np.dtype({"names": [f[0] for f in fields], "formats": [f[1] for f in fields],
                     "offsets": [f[2] for f in fields], "itemsize": POINT_STEP})


@dataclass
class Cloud:
    """One scan; every array is (channels, columns).

    Attributes:
        stamp: sim time (s) of the first column, as the driver stamps scans.
        xyz: float32 (H, W, 3) in the sensor frame, 0 where no return.
        range: float32 metres, 0 where no return.
        label: uint8, one of the label constants above.
        intensity, reflectivity, ambient, t (ns since stamp): as the driver fills them.
        pose: true (x, y, yaw) of the sensor in the map when the scan was taken.
    """

    stamp: float
    xyz: np.ndarray
    range: np.ndarray
    label: np.ndarray
    intensity: np.ndarray
    reflectivity: np.ndarray
    ambient: np.ndarray
    t: np.ndarray
    pose: tuple

    @property
    def shape(self) -> tuple:
        return self.range.shape

    def valid(self) -> np.ndarray:
        return self.range > 0

    def to_records(self, with_label: bool = False) -> np.ndarray:
        """(H, W) structured array in the ouster-ros layout (plus ``label`` if asked)."""
        h, w = self.shape
        rec = np.zeros((h, w), dtype=ouster_dtype(with_label))
        rec["x"], rec["y"], rec["z"] = self.xyz[..., 0], self.xyz[..., 1], self.xyz[..., 2]
        rec["intensity"] = self.intensity
        rec["t"] = self.t[None, :]
        rec["reflectivity"] = self.reflectivity
        rec["ring"] = np.arange(h, dtype=np.uint16)[:, None]
        rec["ambient"] = self.ambient
        rec["range"] = np.round(self.range * 1000.0).astype(np.uint32)   # mm, as the driver
        if with_label:
            rec["label"] = self.label
        return rec
