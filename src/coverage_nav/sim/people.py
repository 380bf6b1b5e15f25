"""A run beside people and machines (issue 20), ROS-free: the contacts with actors (all,
and those while the robot itself moved), the nearest the robot's footprint came to an
actor's disc while it moved, and the time it stood with an actor near.

    PeopleWatch(footprint)    fed by the simulator at every step (``sample``: sim time, true
                              pose and speed, the actors' discs) and at each new contact with
                              an actor (``contact``); ``figures()`` -> the report's fields
    people_figures(trajectory, actors, footprint, contacts)
                              the same figures from a recorded run: the ground-truth
                              trajectory (t, x, y, yaw rows), read every RESAMPLE_DT s, and
                              the actors' known motion (``world.Actor.position``) at those times

"Moving" is the robot's own speed above MOVING_SPEED; "standing for people" is standing
(not moving) with some actor's disc within NEAR_DISTANCE of the footprint.
"""
from __future__ import annotations

import math

import numpy as np

from coverage_nav.sim.collision import convex_footprint, transform

MOVING_SPEED = 0.05      # m/s, the robot moves when faster (issue 20: "while the robot's own speed > 0.05")
NEAR_DISTANCE = 2.5      # m, an actor this near a standing robot's footprint: it stands for people
RESAMPLE_DT = 0.05       # s, a recorded trajectory is read this often (people walk 5 cm meanwhile)
ROW_SPACING = 0.025      # m, the simulator writes a trajectory row each time the robot moved this far
FIELDS = ("contacts_total", "contacts_moving", "min_distance_to_people_m", "time_stopped_for_people_s")


def polygon_distance(poly: np.ndarray, xy) -> float:
    """Distance from ``xy`` to the convex counter-clockwise polygon (0 inside)."""
    p, q = poly, np.roll(poly, -1, axis=0)
    e, w = q - p, np.asarray(xy, float) - p
    if np.all(e[:, 0] * w[:, 1] - e[:, 1] * w[:, 0] >= 0.0):
        return 0.0
    t = np.clip((w * e).sum(1) / np.maximum((e * e).sum(1), 1e-12), 0.0, 1.0)
    return float(np.sqrt(((p + t[:, None] * e - xy) ** 2).sum(1).min()))


class PeopleWatch:
    """The people figures of a run, sample by sample (see the module's docstring)."""

    def __init__(self, footprint, moving_speed: float = MOVING_SPEED, near: float = NEAR_DISTANCE):
        self.footprint = convex_footprint(footprint)
        self.reach = float(np.hypot(*self.footprint.T).max())
        self.moving_speed, self.near = moving_speed, near
        self.contacts = []                # (t, what, robot speed m/s)
        self.min_distance = math.inf      # m, footprint to disc, while moving
        self.stopped_near = 0.0           # s
        self._last_t = None

    def _gaps(self, pose, discs: np.ndarray, candidates: np.ndarray) -> np.ndarray:
        """Footprint-to-disc distances (0 when touching) of the discs picked by ``candidates``."""
        poly = transform(self.footprint, pose)
        return np.array([max(0.0, polygon_distance(poly, d[:2]) - d[2]) for d in discs[candidates]])

    def sample(self, t: float, pose, speed: float, discs) -> None:
        """The robot at true ``pose`` (x, y, yaw) with speed ``speed`` at sim time ``t``;
        ``discs``: (x, y, radius) of every actor then. The time since the last sample
        counts as this sample's state."""
        dt = 0.0 if self._last_t is None else max(0.0, t - self._last_t)
        self._last_t = t
        discs = np.asarray(discs, float).reshape(-1, 3)
        if len(discs) == 0:
            return
        # Bounds of each distance (the centre's, less the reach): the exact one only where it may matter.
        upper = np.hypot(discs[:, 0] - pose[0], discs[:, 1] - pose[1]) - discs[:, 2]
        lower = upper - self.reach
        if abs(speed) > self.moving_speed:
            pick = lower < self.min_distance
            if pick.any():
                self.min_distance = min(self.min_distance, float(self._gaps(pose, discs, pick).min()))
        elif dt > 0.0:
            pick = lower <= self.near
            if (upper <= self.near).any() or (pick.any() and float(self._gaps(pose, discs, pick).min()) <= self.near):
                self.stopped_near += dt

    def contact(self, t: float, what: str, speed: float) -> None:
        """A new contact with an actor (``what``: 'actors[i]'), the robot at ``speed`` (moving:
        the distance while moving was 0 then)."""
        self.contacts.append((float(t), str(what), abs(float(speed))))
        if abs(speed) > self.moving_speed:
            self.min_distance = 0.0

    def figures(self) -> dict:
        moving = sum(1 for _, _, v in self.contacts if v > self.moving_speed)
        return {"contacts_total": len(self.contacts), "contacts_moving": moving,
                "min_distance_to_people_m": None if math.isinf(self.min_distance) else self.min_distance,
                "time_stopped_for_people_s": self.stopped_near}


def segment_speeds(t: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """m/s of each step of a trajectory (len - 1), from its positions."""
    dt = np.maximum(np.diff(t), 1e-9)
    return np.hypot(*np.diff(xy, axis=0).T) / dt


def people_figures(trajectory, actors, footprint, contacts=(), dt: float = RESAMPLE_DT,
                   moving_speed: float = MOVING_SPEED, near: float = NEAR_DISTANCE) -> dict:
    """The PeopleWatch figures of a recorded run.

    Args:
        trajectory: (N, >= 4) rows t, x, y, yaw of the ground truth, time-ordered (rows with
            NaN, a teleport's break, are left out). Between rows the robot is taken to move
            straight at the speed of that step: the simulator writes a row every 2.5 cm, so a
            long step is the robot standing (or turning on the spot).
        actors: objects with ``position(t) -> (x, y)`` and ``radius`` (world.Actor).
        contacts: (t, what) or (t, what, speed) per contact with an actor; without the speed,
            that of the trajectory's last step before, if it ended within the time a row
            takes at MOVING_SPEED (else the robot stood).
    """
    traj = np.asarray(trajectory, float)
    traj = traj.reshape(-1, traj.shape[-1]) if traj.size else np.zeros((0, 4))
    traj = traj[np.isfinite(traj[:, :4]).all(axis=1)]
    watch = PeopleWatch(footprint, moving_speed, near)
    if len(traj) >= 2:
        t, xy, yaw = traj[:, 0], traj[:, 1:3], np.unwrap(traj[:, 3])
        speeds = segment_speeds(t, xy)
        times = np.append(np.arange(t[0], t[-1], dt), t[-1])
        seg = np.clip(np.searchsorted(t, times, side="right") - 1, 0, len(speeds) - 1)
        xs, ys, yaws = (np.interp(times, t, v) for v in (xy[:, 0], xy[:, 1], yaw))
        for k, tk in enumerate(times):
            discs = [(*a.position(tk), a.radius) for a in actors]
            watch.sample(tk, (xs[k], ys[k], yaws[k]), speeds[seg[k]], discs)
    for c in contacts:
        watch.contact(c[0], c[1], c[2] if len(c) > 2 else _speed_before(traj, c[0], moving_speed))
    return watch.figures()


def _speed_before(traj: np.ndarray, t: float, moving_speed: float) -> float:
    """The robot's speed just before ``t``: its last step's, when that ended recently
    enough for a robot still moving at ``moving_speed`` to have written no row since."""
    i = int(np.searchsorted(traj[:, 0], t, side="right")) - 1 if len(traj) else -1
    if i < 1 or t - traj[i, 0] > ROW_SPACING / moving_speed:
        return 0.0
    return float(segment_speeds(traj[i - 1:i + 1, 0], traj[i - 1:i + 1, 1:3])[0])
