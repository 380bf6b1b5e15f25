"""Scripted stand-ins for the coordinator's collaborators (test doubles, no ROS):
a clock, a planner answering from a script, and a kinematic navigation + world that
moves the robot towards each goal and sweeps the real CoverageGrid behind it, with
optional walking people (coverage_nav.world.Actor) that avoid nothing, as in the sim."""
from __future__ import annotations

import math
from concurrent.futures import Future
from types import SimpleNamespace

import numpy as np

from coverage_nav.coordinator.interfaces import (NAV_ACTIVE, NAV_FAILED, NAV_LOST,
                                                 NAV_SUCCEEDED, PlanAnswer)
from coverage_nav.coverage import CoverageFootprint, CoverageGrid
from coverage_nav.geometry import rasterize_polygon
from coverage_nav.sim.collision import box_corners, polygon_disc_overlap
from coverage_nav.gridmap import GridMap

RES = 0.05
AREA = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]


def free_grid(size_m: float = 5.0, origin=(-0.5, -0.5)) -> GridMap:
    n = int(round(size_m / RES))
    return GridMap(np.zeros((n, n), np.int8), RES, origin)


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def lanes(target: np.ndarray, grid: GridMap, spacing: float = 0.9, step: float = 0.5) -> np.ndarray:
    """Back-and-forth lanes over the target's cells (the poses a simple planner gives)."""
    rows, cols = np.nonzero(target)
    if len(rows) == 0:
        return np.zeros((0, 3))
    xs, ys = grid.cell_to_world(cols, rows)
    poses, forward = [], True
    for y in np.arange(ys.min() + 0.3, ys.max() + spacing / 2, spacing):
        y = min(y, ys.max())
        band = np.abs(ys - y) <= spacing / 2
        if not band.any():
            continue
        x0, x1 = xs[band].min(), xs[band].max()
        line = np.arange(x0, x1 + 1e-9, step) if forward else np.arange(x1, x0 - 1e-9, -step)
        yaw = 0.0 if forward else math.pi
        poses += [(x, y, yaw) for x in line]
        forward = not forward
    return np.asarray(poses, float)


class FakePlanner:
    """Answers each request with ``answer(target, n)`` (default: lanes over the target);
    records every request. ``delay_ticks`` keeps a future pending that many polls."""

    def __init__(self, grid: GridMap, answer=None):
        self.grid = grid
        self.answer = answer or (lambda target, n: PlanAnswer(True, lanes(target, grid), "lanes"))
        self.requests = []

    def request(self, target, start, obstacles):
        self.requests.append(np.array(target, copy=True))
        f = Future()
        try:
            f.set_result(self.answer(target, len(self.requests) - 1))
        except Exception as exc:  # noqa: BLE001 - a failing service, as the node sees it
            f.set_exception(exc)
        return f


class FakeWorld:
    """Robot, navigation and coverage in one: ``step(dt)`` drives toward the goal.

    ``fail(pose, attempt) -> bool`` scripts goals the navigation aborts at once;
    ``stuck(pose) -> bool`` goals it never reaches (the robot stays put);
    ``parked``: bool grid of cells a parked machine keeps from being covered;
    ``unmapped``: bool grid of obstacles the map lacks (``obstacles()`` reports them);
    ``actors``: walking people (``coverage_nav.world.Actor``); ``moving_obstacles()``
    reports them as a tracker would, ``collisions`` counts new contacts with the
    0.80 x 0.84 m footprint; ``nudge(v, w)`` drives the robot directly (0.5 s watchdog),
    only when ``drivable`` (default: when there are actors)."""

    def __init__(self, grid: GridMap, area=AREA, start=(0.5, 0.5, 0.0), speed=1.0,
                 fail=None, stuck=None, parked=None, actors=(), drivable=None, unmapped=None):
        self.grid = grid
        mask = rasterize_polygon(grid, area) & grid.free_mask()
        self.coverage = CoverageGrid(grid, mask, CoverageFootprint(radius=0.58))
        self.pose = list(start)
        self.coverage.add_pose(*self.pose)
        self.speed, self.fail, self.stuck = speed, fail, stuck
        self.goal, self.state, self.msg = None, NAV_SUCCEEDED, ""
        self.sent, self.cancels, self.attempts = [], 0, {}
        self.server_up, self.lost = True, False
        self.parked = parked
        self.unmapped = unmapped            # bool grid: obstacles the costmap sees, the map lacks
        self.actors, self.t = list(actors), 0.0
        self.collisions, self.collision_log, self._contact = 0, [], False
        self.cmd, self.cmd_t, self.nudges = (0.0, 0.0), -1.0, 0
        if not (bool(actors) if drivable is None else drivable):
            # A navigation that cannot be driven directly (Unstick and GiveWay then do
            # nothing): the tree tests of the other branches stay as they were.
            self.nudge = None
        self.min_clearance = math.inf       # m, nearest footprint-to-person distance seen

    # nav
    def available(self) -> bool:
        return self.server_up

    def send(self, pose) -> None:
        key = (round(float(pose[0]), 3), round(float(pose[1]), 3))
        self.attempts[key] = self.attempts.get(key, 0) + 1
        self.sent.append(tuple(float(v) for v in pose))
        self.goal, self.state = tuple(float(v) for v in pose), NAV_ACTIVE
        if self.fail and self.fail(pose, self.attempts[key]):
            self.goal, self.state, self.msg = None, NAV_FAILED, "goal in an obstacle"

    def status(self) -> str:
        return NAV_LOST if self.lost else self.state

    def text(self) -> str:
        return self.msg

    def cancel(self) -> None:
        self.cancels += 1
        self.goal, self.state = None, NAV_FAILED

    # world
    def robot_pose(self):
        return tuple(self.pose)

    def covered(self):
        return self.coverage.covered.astype(bool)

    def obstacles(self):
        return self.unmapped

    def nudge(self, v: float, w: float) -> None:
        self.cmd, self.cmd_t = (float(v), float(w)), self.t
        self.nudges += bool(v or w)

    def moving_obstacles(self):
        out = []
        for i, a in enumerate(self.actors):
            p0, p1 = np.array(a.position(self.t - 0.05)), np.array(a.position(self.t + 0.05))
            out.append(SimpleNamespace(id=i, position=np.array(a.position(self.t)),
                                       velocity=(p1 - p0) / 0.1, radius=a.radius))
        return [o for o in out if math.hypot(*o.velocity) > 0.25]

    def step(self, dt: float) -> None:
        self.t += dt
        self._drive(dt)
        self._check_contacts()

    def _check_contacts(self) -> None:
        poly = box_corners(self.pose[0], self.pose[1], self.pose[2], 0.80, 0.84)   # ccw
        touching = False
        for a in self.actors:
            x, y = a.position(self.t)
            touching |= polygon_disc_overlap(poly, x, y, a.radius)
            gap = _polygon_distance(poly, (x, y)) - a.radius
            self.min_clearance = min(self.min_clearance, gap)
        if touching and not self._contact:
            self.collisions += 1
            self.collision_log.append((self.t, *self.pose))
        self._contact = touching

    def _drive(self, dt: float) -> None:
        if (self.goal is None or self.state != NAV_ACTIVE) and self.t - self.cmd_t <= 0.5:
            v, w = self.cmd
            self.pose[2] += w * dt
            self.pose[0] += v * dt * math.cos(self.pose[2])
            self.pose[1] += v * dt * math.sin(self.pose[2])
            self.coverage.add_pose(*self.pose)
            return
        if self.goal is None or self.state != NAV_ACTIVE or (self.stuck and self.stuck(self.goal)):
            return
        dx, dy = self.goal[0] - self.pose[0], self.goal[1] - self.pose[1]
        d = math.hypot(dx, dy)
        move = min(d, self.speed * dt)
        if d > 1e-9:
            self.pose[0] += dx / d * move
            self.pose[1] += dy / d * move
            self.pose[2] = math.atan2(dy, dx)
        self.coverage.add_pose(*self.pose)
        if self.parked is not None:
            self.coverage.covered[self.parked] = 0
        if d - move < 1e-6:
            self.pose[2] = self.goal[2]
            self.state = NAV_SUCCEEDED


def _polygon_distance(poly: np.ndarray, xy) -> float:
    """Distance from ``xy`` to the convex polygon's boundary (0 inside)."""
    p, q = poly, np.roll(poly, -1, axis=0)
    e, w = q - p, np.asarray(xy, float) - p
    if np.all(e[:, 0] * w[:, 1] - e[:, 1] * w[:, 0] >= 0):
        return 0.0
    t = np.clip((w * e).sum(1) / (e * e).sum(1), 0.0, 1.0)
    return float(np.sqrt(((p + t[:, None] * e - xy) ** 2).sum(1).min()))
