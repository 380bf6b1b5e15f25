"""The robot riding the terrain: its height, pitch and roll from the ground under its
footprint, the speed a grade allows, tipping over, and drop-offs under the footprint.

Attitude: the ground is sampled at the footprint's (convex hull's) corners, the middles
of its edges and base_link; the least-squares plane z = a + b x + c y through them (x, y
in base_link) is the plane the tracks rest on. With the rotation R = Rz(yaw) Ry(pitch)
Rx(roll) (REP-103: positive pitch is nose down, positive roll the left side up), the
plane's normal (-b, -c, 1) is the body's z axis, so

    pitch = -atan(b),   roll = asin(c / sqrt(1 + b² + c²)),   tilt = atan(hypot(b, c)).

Grades: up to ``full_speed_grade_deg`` the base holds max_vel_x; steeper, its motors'
power limits it (constant power: v sin θ stays that of full speed at the full-speed grade);
uphill past ``max_climb_deg`` the tracks slip and the base stalls (it may still back off).
Past ``tip_over_pitch_deg`` or ``tip_over_roll_deg`` the base tips over and the run fails.

A drop-off under the footprint, a fall of DROP_HEIGHT or more that the tracks cannot follow:
a sample point whose ground lies DROP_HEIGHT or more below the ground under base_link (a
step or a cliff), or one lower than base_link on a face steeper than max_climb_deg where
the ground, a climb-limit's run (DROP_HEIGHT / tan(max_climb)) further down the face, lies
DROP_HEIGHT or more below the highest ground under the footprint (a sloping crest edge). A
robot nosing into a berm is not over a drop: the face there is higher than base_link. A
crossing is each time the footprint comes over a drop-off.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from coverage_nav.sim.collision import convex_footprint, transform

DROP_HEIGHT = 0.5    # m, a fall this deep under the footprint is a drop-off (a negative obstacle)


@dataclass
class Attitude:
    z: float          # m, height of base_link (the resting plane under it)
    pitch: float      # rad, REP-103 (positive: nose down)
    roll: float       # rad, REP-103 (positive: left side up)
    tilt: float       # rad, body z axis to the vertical
    drop: float       # m, deepest ground below the ground under base_link, over the footprint


def footprint_samples(footprint) -> np.ndarray:
    """base_link points (N, 2) where the ground is read: hull corners, edge middles, origin."""
    hull = convex_footprint(footprint)
    mids = 0.5 * (hull + np.roll(hull, -1, axis=0))
    return np.vstack([hull, mids, [[0.0, 0.0]]])


def grade_speed_limit(climb: float, max_vel: float, full_speed_grade: float, max_climb: float) -> float:
    """m/s the base can hold on a grade ``climb`` (rad along its travel, > 0 uphill)."""
    grade = abs(climb)
    if climb > max_climb:
        return 0.0                      # the tracks slip: it cannot climb this
    if grade <= full_speed_grade:
        return max_vel
    return max_vel * math.sin(full_speed_grade) / math.sin(grade)


class TerrainRide:
    """Attitude of the robot on a HeightGrid, and the run's terrain figures.

    Args:
        grid: terrain.HeightGrid (the raster the lidar sees too).
        robot: RobotConfig (footprint, grade and tip-over limits).
    """

    def __init__(self, grid, robot):
        self.grid = grid
        self.robot = robot
        self.samples = footprint_samples(robot.footprint)
        design = np.c_[np.ones(len(self.samples)), self.samples]
        self._fit = np.linalg.pinv(design)          # (3, N): plane coefficients from heights
        self.full_speed_grade = math.radians(robot.full_speed_grade_deg)
        self.max_climb = math.radians(robot.max_climb_deg)
        self.max_tilt = 0.0                          # rad, over the run
        self.dropoff_crossings = 0
        self.tipped_over = None                      # dict once it tipped
        self._over_drop = False

    def attitude(self, pose) -> Attitude:
        pts = transform(self.samples, pose)
        z, gx, gy = self.grid.height_and_gradient(pts[:, 0], pts[:, 1])
        a, b, c = self._fit @ z
        norm = math.sqrt(1.0 + b * b + c * c)
        return Attitude(z=float(a), pitch=-math.atan(b), roll=math.asin(c / norm),
                        tilt=math.atan(math.hypot(b, c)), drop=self._drop(pts, z, gx, gy))

    def _drop(self, pts, z, gx, gy) -> float:
        """m, the deepest fall under the footprint (see the module's docstring)."""
        step = float(z[-1] - z.min())
        grade = np.hypot(gx, gy)
        face = (grade > math.tan(self.max_climb)) & (z < z[-1])
        if not face.any():
            return step
        run = DROP_HEIGHT / math.tan(self.max_climb) / grade[face]     # along -gradient
        below = self.grid.height(pts[face, 0] - run * gx[face], pts[face, 1] - run * gy[face])
        return max(step, float(z.max() - below.min()))

    def speed_limits(self, att: Attitude) -> tuple:
        """(forward, reverse) m/s limits on the grade under the robot (both >= 0)."""
        r = self.robot
        climb_fwd = -att.pitch          # nose up (pitch < 0) climbs going forwards
        return (grade_speed_limit(climb_fwd, r.max_vel_x, self.full_speed_grade, self.max_climb),
                grade_speed_limit(-climb_fwd, r.max_vel_x, self.full_speed_grade, self.max_climb))

    def observe(self, time: float, pose, att: Attitude) -> bool:
        """Record the attitude at sim ``time``; True on the step the robot tips over."""
        self.max_tilt = max(self.max_tilt, att.tilt)
        over = att.drop >= DROP_HEIGHT
        if over and not self._over_drop:
            self.dropoff_crossings += 1
        self._over_drop = over
        r = self.robot
        tipped = abs(att.pitch) > math.radians(r.tip_over_pitch_deg) or \
            abs(att.roll) > math.radians(r.tip_over_roll_deg)
        if tipped and self.tipped_over is None:
            self.tipped_over = {"time": time, "x": pose[0], "y": pose[1],
                                "pitch_deg": math.degrees(att.pitch), "roll_deg": math.degrees(att.roll)}
            return True
        return False

    def figures(self) -> dict:
        """The report's terrain fields."""
        return {"max_tilt_deg": math.degrees(self.max_tilt), "dropoff_crossings": self.dropoff_crossings,
                "tipped_over": self.tipped_over}
