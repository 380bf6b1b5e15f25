"""Wheel odometry of a skid-steer base, with seedable, realistic error.

Skid-steer bases slip their tracks when they turn, so the rotation they report is off by
a fraction of what they turned (``yaw_scale_error``) plus a random walk that grows with
the square root of the rotation (``yaw_noise``); driving straight, a small slip bias turns
the heading (``yaw_drift_per_m``). Distance carries a scale bias (``scale_error``: wheel
radius or tyre wear) and its own random walk (``trans_noise``). Per step of true motion
(ds, dθ):
    ds_odom = ds (1 + scale_error) + N(0, trans_noise² |ds|)
    dθ_odom = dθ (1 + yaw_scale_error) + yaw_drift_per_m |ds| + N(0, yaw_noise² |dθ|)
so over a closed loop the expected heading error is
    yaw_scale_error Σ dθ + yaw_drift_per_m Σ |ds|  (±3 yaw_noise sqrt(Σ |dθ|)).
On terrain (pitch p, roll r of the base) ds is the distance along the surface, the tracks
slip on the grade and the base creeps downhill on a side slope:
    ds_odom += slope_slip |sin p| ds,    dθ_odom += side_slope_yaw_drift r |ds|
(the simulator moves the robot ds cos p over the map, so odometry over-reads a grade even
without slip).
"""
from __future__ import annotations

import math

import numpy as np

from coverage_nav.sim.kinematics import integrate_pose


class Odometry:
    """Integrates the measured motion into the odom-frame pose.

    Args:
        noise: sim.settings.OdometryNoise.
        rng: numpy Generator (seeded by the simulator).
        pose: initial odom pose (x, y, yaw), (0, 0, 0) by default as real bases start.
    """

    def __init__(self, noise, rng: np.random.Generator, pose=(0.0, 0.0, 0.0)):
        self.noise = noise
        self.rng = rng
        self.pose = tuple(float(v) for v in pose)
        self.v = 0.0
        self.w = 0.0

    def update(self, v: float, w: float, dt: float, pitch: float = 0.0, roll: float = 0.0) -> tuple:
        """Advance by the true body velocities (v, w) over dt, the base at ``pitch`` and
        ``roll`` (rad, on terrain); returns the odom pose."""
        n = self.noise
        ds, dth = v * dt, w * dt
        z = self.rng.standard_normal(2) if (ds or dth) else (0.0, 0.0)
        ds_o = ds * (1.0 + n.scale_error) + n.trans_noise * math.sqrt(abs(ds)) * z[0]
        dth_o = (dth * (1.0 + n.yaw_scale_error) + n.yaw_drift_per_m * abs(ds)
                 + n.yaw_noise * math.sqrt(abs(dth)) * z[1])
        if pitch or roll:     # only on terrain: flat runs keep their exact arithmetic
            ds_o += n.slope_slip * abs(math.sin(pitch)) * ds
            dth_o += n.side_slope_yaw_drift * roll * abs(ds)
        self.v, self.w = ds_o / dt, dth_o / dt
        self.pose = integrate_pose(self.pose, self.v, self.w, dt)
        return self.pose

    def expected_yaw_error(self, turned: float, driven: float) -> float:
        """Mean heading error (rad) after turning ``turned`` rad (signed) and driving
        ``driven`` m in all."""
        return self.noise.yaw_scale_error * turned + self.noise.yaw_drift_per_m * driven
