"""Escape headings for GiveWay (ROS-free): which way to drive off a track's path line.

Straight across the line is the shortest way off it, but a robot facing along the line
must first turn a quarter turn (1.6 s at 1 rad/s) before it moves sideways at all; with
a person 2 m away that is too slow. Running ahead of the person (along its velocity)
while veering off buys the time. ``best_heading`` rolls out a unicycle with the
robot's limits towards a few headings between "straight across" and "straight ahead of
the person" and keeps the one that stays farthest from the track's predicted path;
``stopping_speed`` caps the drive to what still stops in the room ahead, and ``Room`` says
where the robot may drive.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage


@dataclass
class Limits:
    v: float = 0.7            # m/s, escape speed
    w: float = 1.0            # rad/s
    acc: float = 1.0          # m/s², speed change per second
    dt: float = 0.1           # s, rollout step
    duration: float = 3.0     # s, rollout length


ESCAPE_ANGLES = (0.0, 0.35, 0.7, 1.05)   # rad, headings tried: straight across, turned towards the track's way


def _wrap(a: float) -> float:
    return math.remainder(a, 2.0 * math.pi)


def stopping_speed(free: float, brake: float, latency: float) -> float:
    """m/s, the largest speed that, held for ``latency`` s and then braked at ``brake`` m/s²,
    stops the robot within ``free`` m: v L + v^2 / 2a <= free."""
    return -brake * latency + math.sqrt((brake * latency) ** 2 + 2.0 * brake * free)


def command(yaw: float, heading: float, reverse: bool, lim: Limits) -> tuple:
    """(v target, w) that turn the robot (backwards when ``reverse``) onto ``heading``
    and drive: speed falls with the heading error, none beyond a radian."""
    err = _wrap(heading + (math.pi if reverse else 0.0) - yaw)
    w = float(np.clip(2.0 * err, -lim.w, lim.w))
    v = lim.v * max(0.0, math.cos(err)) ** 2 if abs(err) < 1.0 else 0.0
    return (-v if reverse else v), w


def rollout(pose, v0: float, heading: float, reverse: bool, track_p, track_v, lim: Limits, fits,
            arrived=None) -> tuple:
    """(least distance to the track over the rollout, final pose). ``fits(xy, yaw)``:
    whether the robot may be there; where it may not go on, it turns in place (as the
    controller does), else it stops; it stops too once
    ``arrived(xy)`` (far enough off the line), as the controller does."""
    x, y, yaw = (float(c) for c in pose)
    v = float(v0)
    tp, tv = np.asarray(track_p, float), np.asarray(track_v, float)
    least = math.hypot(x - tp[0], y - tp[1])
    stopped = False
    for k in range(1, int(round(lim.duration / lim.dt)) + 1):
        if arrived is not None and not stopped and arrived((x, y)):
            stopped = True
        vt, w = (0.0, 0.0) if stopped else command(yaw, heading, reverse, lim)
        v += float(np.clip(vt - v, -lim.acc * lim.dt, lim.acc * lim.dt))
        nyaw = yaw + w * lim.dt
        nx, ny = x + v * lim.dt * math.cos(nyaw), y + v * lim.dt * math.sin(nyaw)
        if fits((nx, ny), nyaw):
            x, y, yaw = nx, ny, nyaw
        elif fits((x, y), nyaw):
            yaw, v = nyaw, 0.0
        else:
            stopped, v = True, 0.0
        p = tp + tv * k * lim.dt
        least = min(least, math.hypot(x - p[0], y - p[1]))
    return least, (x, y, yaw)


def best_heading(pose, v0: float, side_normal, track_p, track_v, lim: Limits, fits,
                 angles=ESCAPE_ANGLES, arrived=None) -> tuple:
    """(heading, reverse) among headings from ``side_normal`` (straight across, to the
    robot's side) turned by ``angles`` (rad) towards the track's velocity; each driven
    forwards or backwards, whichever turns less. Best: the largest least distance to the
    track, over a rollout long enough that running ahead of a faster track does not pay;
    ties (within 5 cm) go to the heading more across the line."""
    n = np.asarray(side_normal, float)
    u = np.asarray(track_v, float) / max(float(np.hypot(*track_v)), 1e-9)
    best, best_key = None, None
    for i, a in enumerate(angles):
        d = math.cos(a) * n + math.sin(a) * u
        heading = math.atan2(d[1], d[0])
        reverse = abs(_wrap(heading - pose[2])) > math.pi / 2
        least, _ = rollout(pose, v0, heading, reverse, track_p, track_v, lim, fits, arrived)
        key = round(least / 0.05)
        if best_key is None or key > best_key:
            best, best_key = (heading, reverse), key
    return best


# --- where the robot may drive -----------------------------------------------------------
def footprint_corners(x: float, y: float, yaw: float, half_length: float, half_width: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[half_length, half_width], [-half_length, half_width],
                      [-half_length, -half_width], [half_length, -half_width]])
    return local @ np.array([[c, s], [-s, c]]) + (x, y)


class AreaCheck:
    """How far a footprint pokes out of the area polygon (0 inside); numpy, so that the
    escape rollouts can ask it hundreds of times a tick."""

    def __init__(self, area):
        ring = np.asarray(area, float).reshape(-1, 2)
        self.a, self.b = ring, np.roll(ring, -1, axis=0)

    def outside_by(self, corners) -> float:
        p = np.asarray(corners, float).reshape(-1, 1, 2)
        a, b = self.a[None], self.b[None]
        # Crossing number: a point is inside when a ray to +x crosses the ring an odd number of times.
        dy = b[..., 1] - a[..., 1]
        straddle = (a[..., 1] > p[..., 1]) != (b[..., 1] > p[..., 1])
        x_cross = a[..., 0] + (p[..., 1] - a[..., 1]) * (b[..., 0] - a[..., 0]) / np.where(dy == 0, 1.0, dy)
        inside = (straddle & (p[..., 0] < x_cross)).sum(axis=1) % 2 == 1
        if inside.all():
            return 0.0
        e = b - a
        t = np.clip(((p - a) * e).sum(-1) / np.maximum((e * e).sum(-1), 1e-12), 0.0, 1.0)
        dist = np.hypot(*(a + t[..., None] * e - p).transpose(2, 0, 1)).min(axis=1)
        return float(dist[~inside].max())

    def depth(self, xy) -> float:
        """Distance of the point ``xy`` from the ring, negative outside."""
        p = np.asarray(xy, float).reshape(1, 2)
        e = self.b - self.a
        t = np.clip(((p - self.a) * e).sum(-1) / np.maximum((e * e).sum(-1), 1e-12), 0.0, 1.0)
        d = float(np.hypot(*(self.a + t[:, None] * e - p).T).min())
        return -d if self.outside_by(p) > 0.0 else d


class ObstacleField:
    """Distance (m) from each cell of ``grid`` to the nearest cell that is not free or is
    in ``obstacles`` (bool, the grid's shape: the costmap's lethal cells); 0 off the map."""

    def __init__(self, grid, obstacles=None):
        free = grid.free_mask()
        if obstacles is not None:
            free = free & ~np.asarray(obstacles, bool)
        self.grid = grid
        self.dist = ndimage.distance_transform_edt(free) * grid.resolution

    def distance(self, xy) -> float:
        ix, iy = self.grid.world_to_cell(float(xy[0]), float(xy[1]))
        ix, iy = int(ix), int(iy)
        h, w = self.dist.shape
        return float(self.dist[iy, ix]) if 0 <= ix < w and 0 <= iy < h else 0.0


@dataclass
class Bounds:
    """Least allowed: footprint excursion (m out), centre depth in the area, obstacle distance."""
    out: float
    depth: float
    clear: float


class Room:
    """Poses the escape may drive through (see the module's docstring)."""

    def __init__(self, area, half_length: float, half_width: float, edge_limit: float,
                 edge_clearance: float, obstacle_clearance: float, field: ObstacleField | None = None):
        self.area = AreaCheck(area)
        self.half = (half_length, half_width)
        self.edge_limit, self.edge_clearance = edge_limit, edge_clearance
        self.obstacle_clearance, self.field = obstacle_clearance, field

    def outside(self, xy, yaw: float) -> float:
        return self.area.outside_by(footprint_corners(xy[0], xy[1], yaw, *self.half))

    def _clear(self, xy) -> float:
        return math.inf if self.field is None else self.field.distance(xy)

    def bounds(self, xy, yaw: float) -> Bounds:
        """The limits, or what the pose ``(xy, yaw)`` already has where that is worse."""
        return Bounds(max(self.edge_limit, self.outside(xy, yaw) + 1e-6),
                      min(self.edge_clearance, self.area.depth(xy) - 1e-6),
                      min(self.obstacle_clearance, self._clear(xy) - 1e-6))

    def fits(self, xy, yaw: float, b: Bounds) -> bool:
        return (self._clear(xy) >= b.clear and self.area.depth(xy) >= b.depth
                and self.outside(xy, yaw) <= b.out)
