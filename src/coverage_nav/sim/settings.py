"""Simulator parameters (``config/sim.yaml``): what the simulator adds to the world."""
from __future__ import annotations

import os
from dataclasses import dataclass, field, fields

from coverage_nav.config_fields import FieldReader
from coverage_nav.paths import config_path

DEFAULT_PATH = config_path("sim.yaml")


class SimConfigError(ValueError):
    """A simulator config that cannot be used; the message names the file and the field."""


@dataclass
class OdometryNoise:
    scale_error: float = 0.01        # 1, distance bias (odometry reads (1 + e) x driven)
    yaw_scale_error: float = 0.03    # 1, rotation bias (odometry reads (1 + e) x turned)
    yaw_drift_per_m: float = 0.002   # rad/m, yaw bias per metre driven
    trans_noise: float = 0.005       # m/sqrt(m)
    yaw_noise: float = 0.005         # rad/sqrt(rad)
    slope_slip: float = 0.2          # 1, extra distance read per |sin pitch| (slip on grades)
    side_slope_yaw_drift: float = 0.05   # rad/m per rad of roll (creeping downhill)


@dataclass
class LidarNoise:
    range_noise_sigma: float = 0.015  # m
    dust_rate: float = 0.002          # per beam
    dust_max_range: float = 4.0       # m
    self_hit_rate: float = 0.005      # per beam aimed into the body


@dataclass
class SimConfig:
    rtf: float = 1.0                 # real-time factor of the node (0: as fast as possible)
    dt: float = 0.02
    seed: int = 0
    watchdog_timeout: float = 0.5
    wall_height: float = 2.0
    odometry: OdometryNoise = field(default_factory=OdometryNoise)
    lidar: LidarNoise = field(default_factory=LidarNoise)


# Fields that may be zero (noise off) versus those that must be strictly positive.
_POSITIVE = {"dt", "watchdog_timeout", "wall_height", "dust_max_range"}
_SIGNED = {"scale_error", "yaw_scale_error", "yaw_drift_per_m", "side_slope_yaw_drift"}
_FRACTIONS = {"dust_rate", "self_hit_rate"}


def _read_group(r: FieldReader, doc: dict, cls, prefix: str):
    values = {}
    for f in fields(cls):
        if f.name in ("odometry", "lidar", "seed"):
            continue
        name = prefix + f.name
        v = r.get(doc, f.name, name, f.default, required=False)
        lo = None if f.name in _SIGNED else 0.0
        hi = 1.0 if f.name in _FRACTIONS else None
        values[f.name] = r.number(v, name, lo, hi, lo_open=f.name in _POSITIVE)
    return values


def load_sim_config(path: str | None = None) -> SimConfig:
    """Read ``config/sim.yaml`` (or ``path``); raises SimConfigError naming the field."""
    path = os.path.normpath(path or DEFAULT_PATH)
    r = FieldReader(path, SimConfigError)
    doc = r.load()
    top = _read_group(r, doc, SimConfig, "")
    seed = r.get(doc, "seed", "seed", 0, required=False)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        r.fail("seed", f"must be a non-negative integer, got {seed!r}")
    groups = {}
    for key, cls in (("odometry", OdometryNoise), ("lidar", LidarNoise)):
        sub = r.get(doc, key, key, {}, required=False)
        if not isinstance(sub, dict):
            r.fail(key, "must be a mapping")
        groups[key] = cls(**_read_group(r, sub, cls, key + "."))
    return SimConfig(seed=seed, **top, **groups)
