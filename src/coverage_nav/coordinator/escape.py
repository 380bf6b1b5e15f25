"""Escape headings for GiveWay (ROS-free): which way to drive off a track's path line.

Straight across the line is the shortest way off it, but a robot facing along the line
must first turn a quarter turn (1.6 s at 1 rad/s) before it moves sideways at all; with
a person 2 m away that is too slow. Running ahead of the person (along its velocity)
while veering off buys the time. ``best_heading`` rolls out a unicycle with the
robot's limits towards a few headings between "straight across" and "straight ahead of
the person" and keeps the one that stays farthest from the track's predicted path.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class Limits:
    v: float = 0.7            # m/s, escape speed
    w: float = 1.0            # rad/s
    acc: float = 1.0          # m/s², speed change per second
    dt: float = 0.1           # s, rollout step
    duration: float = 3.0     # s, rollout length


def _wrap(a: float) -> float:
    return math.remainder(a, 2.0 * math.pi)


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
    whether the robot may be there; where it may not, it stops; it stops too once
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
        if not fits((nx, ny), nyaw):
            stopped, v = True, 0.0
        else:
            x, y, yaw = nx, ny, nyaw
        p = tp + tv * k * lim.dt
        least = min(least, math.hypot(x - p[0], y - p[1]))
    return least, (x, y, yaw)


def best_heading(pose, v0: float, side_normal, track_p, track_v, lim: Limits, fits,
                 angles=(0.0, 0.35, 0.7, 1.05), arrived=None) -> tuple:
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
