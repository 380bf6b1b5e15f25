"""Skid-steer base as a unicycle with velocity and acceleration limits.

The base tracks the commanded (v, w) at most ``acc_lim_x`` / ``acc_lim_theta`` per second
and never exceeds ``max_vel_x`` / ``max_vel_theta``. Commands are sanitised first: a NaN
or infinite value makes the whole command void (the base keeps its previous target and
the watchdog stops it if nothing valid follows); out-of-limit values are clamped. Both
are reported so the node can log them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass
class Limits:
    max_vel_x: float = 1.0       # m/s
    max_vel_theta: float = 1.0   # rad/s
    acc_lim_x: float = 1.0       # m/s^2
    acc_lim_theta: float = 2.0   # rad/s^2

    @classmethod
    def from_robot(cls, robot) -> "Limits":
        return cls(robot.max_vel_x, robot.max_vel_theta, robot.acc_lim_x, robot.acc_lim_theta)


@dataclass
class CommandReport:
    """What sanitising did to a command: ``accepted`` False means it was ignored."""

    accepted: bool
    v: float
    w: float
    message: str = ""   # empty when the command was used as given


def sanitize_command(v, w, limits: Limits) -> CommandReport:
    """Check a (v, w) command: reject non-finite values, clamp out-of-limit ones."""
    try:
        v, w = float(v), float(w)
    except (TypeError, ValueError):
        return CommandReport(False, 0.0, 0.0, f"cmd_vel ignored: not numbers ({v!r}, {w!r})")
    if not (math.isfinite(v) and math.isfinite(w)):
        return CommandReport(False, 0.0, 0.0, f"cmd_vel ignored: non-finite (v={v}, w={w})")
    cv = min(max(v, -limits.max_vel_x), limits.max_vel_x)
    cw = min(max(w, -limits.max_vel_theta), limits.max_vel_theta)
    msg = ""
    if (cv, cw) != (v, w):
        msg = f"cmd_vel clamped: (v={v:.3f}, w={w:.3f}) -> (v={cv:.3f}, w={cw:.3f})"
    return CommandReport(True, cv, cw, msg)


def _approach(current: float, target: float, max_step: float) -> float:
    return current + min(max(target - current, -max_step), max_step)


def integrate_pose(pose, v: float, w: float, dt: float) -> tuple:
    """Exact unicycle motion over dt at constant (v, w): an arc, or a line when w ~ 0."""
    x, y, yaw = pose
    if abs(w) < 1e-9:
        return x + v * dt * math.cos(yaw), y + v * dt * math.sin(yaw), yaw
    yaw2 = yaw + w * dt
    r = v / w
    return (x + r * (math.sin(yaw2) - math.sin(yaw)), y - r * (math.cos(yaw2) - math.cos(yaw)),
            math.remainder(yaw2, 2 * math.pi))


class SkidSteer:
    """Velocity state of the base: ``step(target_v, target_w, dt)`` -> new (v, w)."""

    def __init__(self, limits: Limits):
        self.limits = limits
        self.v = 0.0
        self.w = 0.0

    def step(self, target_v: float, target_w: float, dt: float) -> tuple:
        lim = self.limits
        target_v = min(max(target_v, -lim.max_vel_x), lim.max_vel_x)
        target_w = min(max(target_w, -lim.max_vel_theta), lim.max_vel_theta)
        self.v = _approach(self.v, target_v, lim.acc_lim_x * dt)
        self.w = _approach(self.w, target_w, lim.acc_lim_theta * dt)
        return self.v, self.w

    def stop(self) -> None:
        """Halt at once (a collision: the bumper stops the base)."""
        self.v = 0.0
        self.w = 0.0
