"""Is the localizer still sure where the robot is? A mission must not drive on a pose
nobody believes: when the estimate's spread (the covariance of /amcl_pose) stays above its
bounds for ``lost_time``, the mission aborts, the robot stopped, with the figures in the
reason. ROS-free: the node feeds it the covariance and the clock.

Only a spread shows here: a filter converged on a wrong pose (kidnapped, or starved of CPU
and left behind) can look confident. The bounds are loose on purpose: on `simple` with
amcl (2685 estimates of one mission) our localizer's position spread had a median of
0.013 m and a maximum of 0.28 m, its yaw spread a maximum of 0.09 rad, while its error to
the ground truth stayed under 0.21 m; a spread of half a metre means it has lost the robot.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from coverage_nav.config_fields import dataclass_from_dict


@dataclass
class LocalizationWatchConfig:
    """config/coordinator.yaml ``localization_watch:``; each parameter declared once here."""

    topic: str = "/amcl_pose"          # PoseWithCovarianceStamped; "" = no watch
    max_position_std: float = 0.5      # m, largest standard deviation along any direction
    max_yaw_std: float = 0.35          # rad (20 deg)
    lost_time: float = 3.0             # s (sim), that long above a bound in a row: lost

    @classmethod
    def from_dict(cls, doc: dict | None) -> "LocalizationWatchConfig":
        config = dataclass_from_dict(cls, doc, "localization_watch config")
        for name in ("max_position_std", "max_yaw_std", "lost_time"):
            value = getattr(config, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"localization_watch config: {name} must be a positive number, got {value!r}")
        return config


def spread(covariance) -> tuple[float, float]:
    """(position std along the worst direction in m, yaw std in rad) of a row-major 6 x 6
    pose covariance (x, y, z, roll, pitch, yaw), as in PoseWithCovariance. NaN or a
    negative variance counts as infinitely spread."""
    c = np.asarray(covariance, float).reshape(6, 6)
    xy = c[:2, :2]
    if not np.all(np.isfinite(xy)) or not math.isfinite(c[5, 5]) or c[5, 5] < 0:
        return math.inf, math.inf
    worst = float(np.linalg.eigvalsh(0.5 * (xy + xy.T)).max())
    return math.sqrt(max(worst, 0.0)), math.sqrt(c[5, 5])


class LocalizationWatch:
    """Feed it every estimate (``update``); ``lost(now)`` gives the abort reason or None."""

    def __init__(self, config: LocalizationWatchConfig):
        self.config = config
        self.bad_since: float | None = None
        self.last: tuple[float, float] | None = None

    def update(self, covariance, now: float) -> None:
        pos, yaw = spread(covariance)
        self.last = (pos, yaw)
        bad = pos > self.config.max_position_std or yaw > self.config.max_yaw_std
        if not bad:
            self.bad_since = None
        elif self.bad_since is None:
            self.bad_since = now

    def lost(self, now: float) -> str | None:
        if self.bad_since is None or now - self.bad_since < self.config.lost_time:
            return None
        pos, yaw = self.last
        return (f"localization lost: {self.config.topic} spread {pos:.2f} m / {yaw:.2f} rad "
                f"(bounds {self.config.max_position_std:.2f} m / {self.config.max_yaw_std:.2f} rad) "
                f"for {now - self.bad_since:.1f} s")
