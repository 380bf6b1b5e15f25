"""The policy's observation, one definition for training and for the robot.

    obs = [ sector ranges (n_sectors)  r_i / max_range, the nearest return in sector i,
            goal    (3)  min(d, goal_scale) / goal_scale, cos b, sin b   (robot frame)
            carrot  (3)  the same for the path point ``lookahead`` ahead, carrot_scale
            v, w    (2)  the base's velocity / its limits ]

Sector i spans the robot-frame bearings [-pi + i*2pi/n, -pi + (i+1)*2pi/n). Returns that
lie inside the footprint (self-hits, dust on the body) are dropped: an obstacle there would
already be a collision. An empty sector reads max_range: the caller must refuse a blind or
stale cloud before it gets here (rl_controller does), since "no return" reads "free".
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np


@dataclass(frozen=True)
class ObservationConfig:
    n_sectors: int = 72          # 5 deg sectors round the robot
    max_range: float = 6.0       # m, farther returns read as max_range
    goal_scale: float = 6.0      # m, goal distances saturate here
    carrot_scale: float = 3.0    # m
    lookahead: float = 1.5       # m along the path from the robot's nearest path point
    footprint_margin: float = 0.02  # m, returns this near inside the footprint are the body

    @property
    def size(self) -> int:
        return self.n_sectors + 8

    def to_dict(self) -> dict:
        return asdict(self)


def sector_index(bearing: np.ndarray, n_sectors: int) -> np.ndarray:
    """Sector of each robot-frame bearing (rad)."""
    k = np.floor((np.asarray(bearing) + math.pi) * (n_sectors / (2 * math.pi))).astype(np.int64)
    return np.clip(k, 0, n_sectors - 1)


def sector_ranges(points_xy: np.ndarray, cfg: ObservationConfig, half_extent) -> np.ndarray:
    """Nearest return per sector (n_sectors,) of robot-frame points (N, 2).

    ``half_extent``: (hx, hy) of the footprint rectangle; points inside it are dropped.
    Non-finite points are dropped too.
    """
    out = np.full(cfg.n_sectors, cfg.max_range, dtype=np.float32)
    pts = np.asarray(points_xy, dtype=np.float64).reshape(-1, 2)
    pts = pts[np.isfinite(pts).all(1)]
    hx, hy = half_extent[0] + cfg.footprint_margin, half_extent[1] + cfg.footprint_margin
    pts = pts[(np.abs(pts[:, 0]) > hx) | (np.abs(pts[:, 1]) > hy)]
    if len(pts):
        r = np.hypot(pts[:, 0], pts[:, 1])
        k = sector_index(np.arctan2(pts[:, 1], pts[:, 0]), cfg.n_sectors)
        np.minimum.at(out, k, np.minimum(r, cfg.max_range).astype(np.float32))
    return out


def relative(target_xy, pose) -> tuple:
    """(distance, bearing) of map points (..., 2) seen from robot poses (..., 3)."""
    t, p = np.asarray(target_xy, dtype=float), np.asarray(pose, dtype=float)
    dx, dy = t[..., 0] - p[..., 0], t[..., 1] - p[..., 1]
    return np.hypot(dx, dy), np.arctan2(dy, dx) - p[..., 2]


def encode(ranges, goal_rel, carrot_rel, vel, cfg: ObservationConfig, limits) -> np.ndarray:
    """Observation batch (B, size) from ranges (B, n), goal/carrot (distance, bearing) pairs
    of arrays (B,), and vel (B, 2) = (v, w)."""
    ranges = np.atleast_2d(np.asarray(ranges, dtype=np.float32))
    b = ranges.shape[0]
    out = np.empty((b, cfg.size), dtype=np.float32)
    n = cfg.n_sectors
    out[:, :n] = np.minimum(ranges, cfg.max_range) / cfg.max_range
    for col, (d, brg), scale in ((n, goal_rel, cfg.goal_scale), (n + 3, carrot_rel, cfg.carrot_scale)):
        out[:, col] = np.minimum(np.asarray(d, dtype=float), scale) / scale
        out[:, col + 1] = np.cos(brg)
        out[:, col + 2] = np.sin(brg)
    vel = np.atleast_2d(np.asarray(vel, dtype=np.float32))
    out[:, n + 6] = vel[:, 0] / limits.max_vel_x
    out[:, n + 7] = vel[:, 1] / limits.max_vel_theta
    return out


def decode_action(action, limits) -> tuple:
    """Policy action in [-1, 1]^2 -> body (v, w) within the robot's limits (reverse allowed)."""
    a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
    return a[..., 0] * limits.max_vel_x, a[..., 1] * limits.max_vel_theta
