"""The arc primitive: a U-turn driven as a half circle, the end of one lane to the start of
the next, without stopping.

A boustrophedon's lane change is two corners: the lane's end A (heading h) and the next
lane's start B, a lane width 2r to the side, where the robot drives back (heading h + pi).
Stopping at A, turning a quarter, driving 2r, stopping and turning another quarter takes
about 6.5 s on a 0.9 m lane width; the half circle of radius r through A and B, driven at
the largest yaw rate (v = r * w_max), takes about pi / w_max = 3.1 s and never stops.

``UTurn`` is the half circle; ``ArcTracker`` the control law the coordinator's ``DriveArc``
behaviour runs (commands straight to the base, like its Unstick drive). Which U-turns of a
plan become arcs, and how far their lane ends move back for room: ``stages.u_turns``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class UTurn:
    """A half circle from the end of one lane (``start``) to the start of the next (``end``)."""

    start: np.ndarray     # (x, y) of A, where the arc begins
    end: np.ndarray       # (x, y) where it ends, on B's lane line
    centre: np.ndarray    # (x, y)
    radius: float         # m, half the lane width
    heading: float        # rad, h: the robot's heading along A's lane
    side: float           # +1: the arc turns left (counter-clockwise), -1: right

    def poses(self, step: float = 0.1) -> np.ndarray:
        """(N, 3) poses along the arc, A to the end, headings along it."""
        n = max(4, int(math.ceil(math.pi * self.radius / step)) + 1)
        a0 = self.heading - self.side * math.pi / 2          # angle of A seen from the centre
        phi = np.linspace(0.0, math.pi, n)
        ang = a0 + self.side * phi
        x = self.centre[0] + self.radius * np.cos(ang)
        y = self.centre[1] + self.radius * np.sin(ang)
        return np.column_stack([x, y, self.heading + self.side * phi])

    def swept(self, robot) -> float:
        """rad, how far round the arc the robot (x, y) has got (0 at A, pi at the end)."""
        a0 = self.heading - self.side * math.pi / 2
        a = math.atan2(robot[1] - self.centre[1], robot[0] - self.centre[0])
        phi = self.side * math.remainder(a - a0, 2 * math.pi)
        return phi if phi > -math.pi / 2 else phi + 2 * math.pi


@dataclass
class ArcTracker:
    """Drives a ``UTurn`` at the largest yaw rate: the commanded curvature is the circle's
    1/r plus feedback of the heading error (to the circle's tangent) and of the radius
    error, and the speed is what that curvature allows at ``max_rate`` (v = w / kappa,
    at most ``max_speed``).

    ``command(robot)`` -> (v, w, state) with state "driving", "done" (round to within
    ``finish_angle`` of the way back: the navigation takes the next lane over) or "lost"
    (more than ``max_radius_error`` off the circle: stop, hand back)."""

    turn: UTurn
    max_rate: float = 1.0            # rad/s
    max_speed: float = 0.8           # m/s
    heading_gain: float = 2.0        # 1/m of curvature per rad of heading error
    radius_gain: float = 4.0         # 1/m of curvature per m of radius error
    finish_angle: float = 0.25       # rad (the yaw rate's ramp down to 0 turns ~0.25 more)
    max_radius_error: float = 0.25   # m

    def command(self, robot) -> tuple:
        t = self.turn
        rel = np.asarray(robot[:2], float) - t.centre
        rho = math.hypot(*rel)
        if abs(rho - t.radius) > self.max_radius_error:
            return 0.0, 0.0, "lost"
        swept = t.swept(robot)
        back = t.heading + math.pi
        if swept >= math.pi - self.finish_angle or (
                swept > math.pi / 2 and abs(math.remainder(robot[2] - back, 2 * math.pi)) < self.finish_angle):
            return 0.0, 0.0, "done"
        tangent = math.atan2(rel[1], rel[0]) + t.side * math.pi / 2
        heading_error = math.remainder(tangent - robot[2], 2 * math.pi)
        # Signed curvature (left > 0); outside the circle (rho > r) it turns harder.
        kappa = t.side / t.radius + self.heading_gain * heading_error \
            + t.side * self.radius_gain * (rho - t.radius)
        if abs(kappa) < 1e-6:
            return self.max_speed, 0.0, "driving"
        v = min(self.max_speed, self.max_rate / abs(kappa))
        return v, kappa * v, "driving"
