"""Tracks predicted against the robot (ROS-free): a track (``perception.tracks``) walks on at
constant velocity; when does it first come within a distance of the robot, standing or
going on (``first_contact``, ``going_contact``), and on which side of its path line is the
robot (``lateral_offset``, along ``walk_direction``). GiveWay decides on these.
"""
from __future__ import annotations

import math

import numpy as np


def first_contact(rel_p, rel_v, distance: float, horizon: float) -> float | None:
    """Earliest t in [0, horizon] with |rel_p + rel_v t| <= distance, else None. Already
    that near but moving apart is no contact: the threat is over."""
    rel_p, rel_v = np.asarray(rel_p, float), np.asarray(rel_v, float)
    c = float(rel_p @ rel_p) - distance * distance
    a, b = float(rel_v @ rel_v), 2.0 * float(rel_p @ rel_v)
    if c <= 0.0:
        return 0.0 if b < 0.0 or a < 1e-12 else None
    disc = b * b - 4.0 * a * c
    if a < 1e-12 or b >= 0.0 or disc < 0.0:
        return None                                      # never nearer, or moving apart
    t = (-b - math.sqrt(disc)) / (2.0 * a)
    return t if t <= horizon else None


def going_contact(rel_p, track_v, robot_v, t_go: float, distance: float, horizon: float) -> float | None:
    """First contact with a robot that goes on at ``robot_v`` for ``t_go`` s, then stands."""
    rel_p, track_v, robot_v = (np.asarray(a, float) for a in (rel_p, track_v, robot_v))
    t_go = min(t_go, horizon)
    t = first_contact(rel_p, track_v - robot_v, distance, t_go)
    if t is not None or t_go >= horizon:
        return t
    t = first_contact(rel_p + (track_v - robot_v) * t_go, track_v, distance, horizon - t_go)
    return None if t is None else t_go + t


def lateral_offset(robot_xy, track_pos, track_vel) -> tuple:
    """(signed distance of the robot from the track's path line, left positive; the
    line's unit left normal)."""
    v = np.asarray(track_vel, float)
    u = v / max(float(np.hypot(*v)), 1e-9)
    n = np.array([-u[1], u[0]])
    return float((np.asarray(robot_xy, float) - track_pos) @ n), n


def walk_direction(track) -> np.ndarray:
    """The way the track walks: (tracker tracks) the direction of its last settled
    velocity, which holds while it turns round; else its velocity."""
    last = getattr(track, "direction", None)
    if last is not None and np.hypot(*last) > 0.5:
        return np.asarray(last, float)
    return np.asarray(track.velocity, float)
