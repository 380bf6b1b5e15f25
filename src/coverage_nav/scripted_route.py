"""Scripted routes for recordings and demos: lawnmower and loop waypoints over an area,
and a pure-pursuit follower that turns in place when the heading error is large (so the
recordings include the fast turns that make skid-steer odometry drift).
"""
from __future__ import annotations

import math

import numpy as np
from shapely.geometry import LineString, Polygon


def lawnmower(area, spacing: float, margin: float) -> np.ndarray:
    """Waypoints of back-and-forth lanes along x, ``spacing`` apart, ``margin`` inside."""
    inner = Polygon(area).buffer(-margin, join_style=2)
    if inner.is_empty:
        raise ValueError(f"lawnmower: the area is narrower than twice the margin {margin} m")
    xmin, ymin, xmax, ymax = inner.bounds
    points, forward = [], True
    for y in np.arange(ymin, ymax + 1e-9, spacing):
        lane = inner.intersection(LineString([(xmin - 1, y), (xmax + 1, y)]))
        if lane.is_empty or lane.length < 1e-6:
            continue
        # The lane's extent: a non-convex area's lane may span a gap (demo routes only).
        x0, _, x1, _ = lane.bounds
        a, b = (x0, x1) if forward else (x1, x0)
        points += [(a, y), (b, y)]
        forward = not forward
    return np.asarray(points, float)


def loop(area, margin: float, laps: int = 1) -> np.ndarray:
    """Waypoints round the area's outline ``margin`` inside it, ``laps`` times."""
    inner = Polygon(area).buffer(-margin, join_style=2)
    if inner.is_empty:
        raise ValueError(f"loop: the area is narrower than twice the margin {margin} m")
    ring = np.asarray(inner.exterior.coords)[:-1]
    return np.vstack([ring] * laps + [ring[:1]])


ROUTES = ("lawnmower", "loop")


def route(kind: str, area, spacing: float = 2.0, margin: float = 1.0, laps: int = 1) -> np.ndarray:
    """The waypoints of the route named ``kind`` (one of ROUTES) over ``area``."""
    if kind == "loop":
        return loop(area, margin, laps)
    if kind == "lawnmower":
        return lawnmower(area, spacing, margin)
    raise ValueError(f"route: unknown route {kind!r}; choose from {', '.join(ROUTES)}")


class PurePursuit:
    """Follow waypoints with (v, w) commands.

    The carrot runs ahead along straight stretches up to ``lookahead`` but stops at corners
    (heading change > ``corner``), where the robot slows down and, beyond
    ``turn_in_place``, turns on the spot. Waypoints passed within ``lookahead`` on a
    straight stretch count as reached.
    """

    def __init__(self, waypoints, max_v: float = 1.0, max_w: float = 1.0,
                 lookahead: float = 0.6, tolerance: float = 0.15,
                 turn_in_place: float = math.radians(45), corner: float = math.radians(30)):
        self.waypoints = np.asarray(waypoints, float).reshape(-1, 2)
        self.max_v, self.max_w = max_v, max_w
        self.lookahead, self.tolerance, self.turn_in_place = lookahead, tolerance, turn_in_place
        self.index = 0
        self.corners = self._corners(corner)

    def _corners(self, corner: float) -> np.ndarray:
        """Bool per waypoint: the path turns there by more than ``corner`` (ends included)."""
        wp = self.waypoints
        flags = np.ones(len(wp), bool)
        if len(wp) > 2:
            d = np.diff(wp, axis=0)
            heading = np.arctan2(d[:, 1], d[:, 0])
            turn = np.abs(np.angle(np.exp(1j * np.diff(heading))))
            flags[1:-1] = turn > corner
        return flags

    @property
    def done(self) -> bool:
        return self.index >= len(self.waypoints)

    def _dist(self, i: int, x: float, y: float) -> float:
        return math.hypot(self.waypoints[i, 0] - x, self.waypoints[i, 1] - y)

    def _advance(self, x: float, y: float) -> None:
        while not self.done and (self._dist(self.index, x, y) < self.tolerance or (
                not self.corners[self.index] and self._dist(self.index, x, y) < self.lookahead)):
            self.index += 1

    def command(self, x: float, y: float, yaw: float) -> tuple:
        """(v, w) towards the carrot; advances past reached waypoints."""
        self._advance(x, y)
        if self.done:
            return 0.0, 0.0
        stop = self.index
        while not self.corners[stop]:
            stop += 1                       # the next corner bounds the carrot and the speed
        gx, gy = self.waypoints[self.index]
        err = math.atan2(gy - y, gx - x) - yaw
        err = math.atan2(math.sin(err), math.cos(err))
        w = float(np.clip(2.0 * err, -self.max_w, self.max_w))
        if abs(err) > self.turn_in_place:
            return 0.0, w
        to_corner = self._dist(stop, x, y)
        v = self.max_v * math.cos(err) * min(1.0, 0.3 + to_corner / (2.0 * self.lookahead))
        return float(min(v, self.max_v)), w
