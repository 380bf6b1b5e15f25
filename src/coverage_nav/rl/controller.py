"""The RL local planner's control loop, ROS-free: one MoveBase-like goal at a time.

Per control cycle (``RLController.step``), from the latest flat cloud (base_link), the
pose estimate (map), the base's velocity (odom) and the goal's geodesic field:

  stale   no cloud, pose or odometry newer than ``sensor_timeout``, or a blind cloud (no
          return outside the body: "no return" would read "free" to the policy): command
          (0, 0), keep the goal; stale for ``stale_abort_time`` in a row: abort.
  DRIVE   the policy: observation.sector_ranges + goal + carrot (path.PathFollower on the
          field) + velocity -> Policy.act -> (v, w), through the safety clamp; until the
          robot is within ``xy_goal_tolerance`` of the goal. The geodesic cost-to-go must
          drop by ``progress_distance`` within every ``progress_timeout``, else abort.
  ROTATE  latched (as base_local_planner's latch_xy_goal_tolerance: no return to DRIVE):
          turn in place, w proportional to the yaw error with a floor, until the error is
          below ``yaw_goal_tolerance``; brake to a stop (``trans_stopped_vel``,
          ``rot_stopped_vel``) -> SUCCEEDED (turn on if the stop overshot). The turn goes
          the short way round unless the footprint swept over it would come within
          ``rotate_margin`` of a return, then the long way; both blocked aborts the goal
          with the reason: declaring it reached with the wrong heading would
          mislead the caller (the coordinator retries such poses farther off the edges).

There is no fallback to another planner. ``field_grid`` turns an occupancy grid into the
field's inputs (downsampled to ``field_resolution``, occupied max-pooled); the field is
built once per goal (``make_field``).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from enum import Enum

import cv2
import numpy as np

from coverage_nav.config_fields import dataclass_from_dict
from coverage_nav.rl import observation as O
from coverage_nav.rl.path import GeodesicField, PathFollower
from coverage_nav.sim.kinematics import Limits


@dataclass
class RLControllerConfig:
    """Parameters of the control loop (config/rl_controller.yaml; units in the comments)."""

    xy_goal_tolerance: float = 0.15     # m, DRIVE ends this near the goal (the policy was trained to 0.15)
    yaw_goal_tolerance: float = 0.1     # rad, ROTATE ends this near the goal's yaw (dwa.yaml's)
    rotate_gain: float = 1.5            # rad/s per rad of yaw error while turning in place
    min_rotate_vel: float = 0.3         # rad/s, the turn is never slower (min_in_place_vel_theta) ...
    max_rotate_vel: float = 1.0         # rad/s, ... nor faster (max_vel_theta)
    rotate_margin: float = 0.03         # m, the footprint swept by the turn keeps this off every return
    turn_shift_max: float = 0.15        # m, no room to turn: the robot may creep this far along its heading first ...
    turn_shift_speed: float = 0.1       # m/s, ... at this speed
    rotate_timeout: float = 15.0        # s, a turn in place taking longer aborts
    trans_stopped_vel: float = 0.1      # m/s, success waits for the base to be this slow ...
    rot_stopped_vel: float = 0.1        # rad/s, ... and this (dwa_local_planner's names)
    sensor_timeout: float = 0.5         # s, older cloud, pose or odometry: stale, command zero
    stale_abort_time: float = 5.0       # s, stale this long in a row: abort the goal
    progress_distance: float = 0.3      # m, the cost-to-go must drop this much ...
    progress_timeout: float = 15.0      # s, ... within this long, else abort ("no progress")
    clamp_distance: float = 0.03        # m, the clamp keeps the footprint this far from returns; 0: off
    clamp_horizon: float = 0.2          # s, ... over the command's arc this far ahead ...
    clamp_braking: bool = True          # ... and then its braking distance at acc_lim_x
    area_wall_step: float = 0.05        # m, the area polygon's edges become points this far apart
    path_soft_clearance: float = 0.6    # m, the carrot's path keeps off the map's walls up to this (training: 1.0)
    stall_time: float = 4.0             # s standing still in DRIVE (policy near-zero) -> a scripted turn to the carrot; 0: off
    stall_distance: float = 0.05        # m, ... still = moved less than this ...
    stall_angle: float = 0.1            # rad, ... and turned less than this
    stall_turn_time: float = 1.5        # s, the turn lasts this long (at 0.6 max_rotate_vel)
    near_memory_time: float = 2.0       # s, returns near the body are remembered this long (odom frame) ...
    near_memory_distance: float = 0.5   # m, ... those within this of the footprint; 0: no memory
    occupied_threshold: int = 65        # map cells >= this are occupied (map_server's occupied_thresh 0.65)
    field_resolution: float = 0.1       # m, finer maps are downsampled to this for the field (the training grid)

    @classmethod
    def from_dict(cls, doc: dict | None) -> "RLControllerConfig":
        """Unknown keys are refused by name (a typo must not fall back to a default)."""
        return dataclass_from_dict(cls, doc, "rl_controller")


class Phase(str, Enum):
    IDLE = "idle"
    DRIVE = "drive"
    ROTATE = "rotate"
    SUCCEEDED = "succeeded"
    ABORTED = "aborted"


STALE = "stale"   # Command.status of a cycle without fresh data (the phase goes on)


class GoalError(ValueError):
    """A goal that cannot run; the message is the reason for the action result."""


@dataclass
class Sensors:
    """The latest inputs and their stamps (s, the controller's clock); None: none yet."""

    points: np.ndarray | None = None    # (N, 2) flat cloud in base_link
    cloud_stamp: float | None = None
    pose: tuple | None = None           # (x, y, yaw) in map
    pose_stamp: float | None = None
    vel: tuple | None = None            # (v, w) of the base (odom)
    odom_stamp: float | None = None
    area: np.ndarray | None = None      # (K, 2) the coverage area polygon in map (its edges are walls)
    odom_pose: tuple | None = None      # (x, y, yaw) of the base in odom, latest ...
    cloud_odom_pose: tuple | None = None  # ... and when the cloud came (for the near-field memory)


@dataclass
class Command:
    v: float
    w: float
    status: str                          # a Phase value, or STALE
    reason: str = ""                     # why (stale, aborted) or how (succeeded)


class RunningStats:
    """Mean and max of a stream of numbers (inference ms)."""

    def __init__(self):
        self.count, self.total, self.max = 0, 0.0, 0.0

    def add(self, x: float) -> None:
        self.count += 1
        self.total += x
        self.max = max(self.max, x)

    @property
    def mean(self) -> float:
        return self.total / self.count if self.count else 0.0


# --- goals and the field ------------------------------------------------------------------
def goal_from_pose(position, orientation) -> tuple:
    """(x, y, yaw) of a goal pose: position (x, y, z), quaternion (x, y, z, w). Raises
    GoalError on a non-finite value or a quaternion that is not of unit length (NaN too)."""
    p, q = np.asarray(position, float), np.asarray(orientation, float)
    if not np.isfinite(p).all():
        raise GoalError(f"goal position is not finite ({', '.join(f'{v:g}' for v in p)})")
    norm2 = float(np.dot(q, q))
    if not math.isfinite(norm2) or abs(norm2 - 1.0) > 0.01:   # move_base's bound
        raise GoalError(f"goal orientation is not a unit quaternion (|q|^2 = {norm2:g})")
    x, y, z, w = q
    return float(p[0]), float(p[1]), math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def field_grid(data, resolution: float, origin, occupied_threshold: int = 65,
               target_resolution: float = 0.1) -> tuple:
    """(occupied, unknown, resolution, origin) for GeodesicField from ROS occupancy values
    (H, W) (row 0 at the lowest y). Finer grids are pooled k x k to about
    ``target_resolution``: a block is occupied when any cell is, unknown when any cell is
    unknown (-1) and none occupied. The grid is padded (unknown) to whole blocks."""
    data = np.asarray(data)
    k = int(round(target_resolution / resolution)) if resolution < 0.99 * target_resolution else 1
    if k > 1:
        h, w = -(-data.shape[0] // k) * k, -(-data.shape[1] // k) * k
        padded = np.full((h, w), -1, dtype=data.dtype)
        padded[:data.shape[0], :data.shape[1]] = data
        blocks = padded.reshape(h // k, k, w // k, k)
        occupied = (blocks >= occupied_threshold).any(axis=(1, 3))
        unknown = (blocks < 0).any(axis=(1, 3)) & ~occupied
    else:
        occupied, unknown = data >= occupied_threshold, data < 0
    return occupied, unknown, resolution * k, (float(origin[0]), float(origin[1]))


def make_field(grid: tuple, goal_xy, soft_clearance: float = 1.0, area=None) -> GeodesicField:
    """The goal's geodesic field over ``field_grid``'s output, or GoalError with the reason
    (goal off the map, or in an obstacle). ``soft_clearance``: the path's cost grows nearer
    than this to the map's obstacles (path.GeodesicField). ``area`` (K, 2): outside this
    polygon is a wall, as outside the training worlds' outline is (a goal outside it is
    left its own cells)."""
    occupied, unknown, res, origin = grid
    if area is not None and len(area) >= 3:
        inside = np.zeros(occupied.shape, dtype=np.uint8)
        px = np.round((np.asarray(area, float) - origin) / res - 0.5).astype(np.int32)
        cv2.fillPoly(inside, [px.reshape(-1, 1, 2)], 1)
        gx, gy = int((goal_xy[0] - origin[0]) // res), int((goal_xy[1] - origin[1]) // res)
        if 0 <= gy < inside.shape[0] and 0 <= gx < inside.shape[1] and inside[gy, gx]:
            occupied = occupied | (inside == 0)
    field = GeodesicField(occupied, res, origin, goal_xy, unknown=unknown,
                          soft_clearance=max(soft_clearance, 0.46))
    if not field.ok:
        ix, iy = field.cell(goal_xy)
        where = f"goal ({goal_xy[0]:.2f}, {goal_xy[1]:.2f})"
        if not (0 <= ix < occupied.shape[1] and 0 <= iy < occupied.shape[0]):
            raise GoalError(f"{where} is outside the map")
        raise GoalError(f"{where} is in an obstacle on the map "
                        f"(clearance {float(field.clearance[iy, ix]):.2f} m)")
    return field


def check_policy(policy, expected: O.ObservationConfig | None = None) -> None:
    """ValueError unless the policy was trained on this code's observation definition."""
    expected = expected or O.ObservationConfig()
    if policy.obs_cfg != expected:
        raise ValueError(f"the policy's observation config {policy.obs_cfg.to_dict()} is not "
                         f"this code's {expected.to_dict()}")


# --- geometry -------------------------------------------------------------------------------
def outside_body(points, hx: float, hy: float, margin: float) -> np.ndarray:
    """Finite points (N, 2) outside the footprint rectangle grown by ``margin`` (the rest
    are the body or dust on it, as observation.sector_ranges drops them)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    pts = pts[np.isfinite(pts).all(axis=1)]
    return pts[(np.abs(pts[:, 0]) > hx + margin) | (np.abs(pts[:, 1]) > hy + margin)]


def sample_edges(polygon, step: float) -> np.ndarray:
    """A closed polygon's edges (K, 2) as points every ``step`` m, in its own frame."""
    poly = np.asarray(polygon, dtype=float).reshape(-1, 2)
    a, b = poly, np.roll(poly, -1, axis=0)
    n = np.maximum(1, np.ceil(np.hypot(*(b - a).T) / step).astype(int))
    return np.concatenate([a[i] + np.linspace(0.0, 1.0, n[i], endpoint=False)[:, None] * (b[i] - a[i])
                           for i in range(len(a))])


def area_wall_points(polygon, pose, step: float, reach: float, edges=None) -> np.ndarray:
    """The area polygon's edges (map) as points every ``step`` m, in base_link, within
    ``reach`` of the robot (``edges``: sample_edges' output, when the caller keeps it).
    virtual_boundary puts the same walls into the cloud, but the cloud filter drops
    returns within 0.1 m of the body: a wall the robot drives along at 0.11 m would
    flicker out of sight there, and the policy was trained seeing it."""
    local = _to_frame(sample_edges(polygon, step) if edges is None else edges, pose, inverse=True)
    return local[np.hypot(local[:, 0], local[:, 1]) < reach]


def _to_frame(points, pose, inverse: bool = False) -> np.ndarray:
    """Points (N, 2) from the frame of ``pose`` to its parent (inverse: the other way)."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    if inverse:
        d = p - np.asarray(pose[:2], dtype=float)
        return np.c_[c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]]
    return np.c_[c * p[:, 0] - s * p[:, 1] + pose[0], s * p[:, 0] + c * p[:, 1] + pose[1]]


def footprint_clearance_each(points, hx: float, hy: float) -> np.ndarray:
    """(N,) distance of each base_link point to the footprint rectangle (0 inside)."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return np.hypot(np.maximum(np.abs(p[:, 0]) - hx, 0.0), np.maximum(np.abs(p[:, 1]) - hy, 0.0))


def _arc_poses(v: float, w: float, times: np.ndarray) -> np.ndarray:
    """(T, 3) poses of the unicycle arc from the origin at the times given."""
    th = w * times
    if abs(w) < 1e-9:
        return np.c_[v * times, np.zeros_like(times), th]
    return np.c_[v / w * np.sin(th), v / w * (1.0 - np.cos(th)), th]


def footprint_clearance(points, poses, hx: float, hy: float) -> np.ndarray:
    """(T,) distance from the footprint rectangle at each pose (T, 3) to the nearest point
    (N, 2) (0 inside it; inf without points)."""
    if not len(points):
        return np.full(len(poses), np.inf)
    dx = points[None, :, 0] - poses[:, None, 0]
    dy = points[None, :, 1] - poses[:, None, 1]
    c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    lx, ly = np.abs(c * dx + s * dy) - hx, np.abs(-s * dx + c * dy) - hy
    return np.hypot(np.maximum(lx, 0.0), np.maximum(ly, 0.0)).min(axis=1)


def clamp_command(points, v: float, w: float, hx: float, hy: float, distance: float,
                  horizon: float, decel: float = 0.0) -> tuple:
    """(v, w, intervened): the fastest of the command and its slower variants whose arc
    does not bring the footprint nearer than ``distance`` to a return, and nearer than it
    is now (moving away, or along a wall at the same distance, stays allowed). The arc
    runs ``horizon`` s at the command, then as far again as braking from it at ``decel``
    m/s^2 takes (v^2 / 2 decel; 0: no braking allowance): a policy that drives at a
    virtual wall at 0.8 m/s and only then brakes slid 0.3 m on, a corner 0.13 m through
    it. The variants, in order: the same arc slower (3/4, 1/2, 1/4), the turn alone (a
    corner swinging into a wall beside the robot), the linear part alone (full, 1/2,
    1/4), else stop."""
    if distance <= 0 or (v == 0.0 and w == 0.0) or not len(points):
        return v, w, False
    reach = math.hypot(hx, hy) + abs(v) * (horizon + _braking_time(v, decel)) + distance
    near = points[np.hypot(points[:, 0], points[:, 1]) < reach]
    if not len(near):
        return v, w, False
    now = footprint_clearance(near, np.zeros((1, 3)), hx, hy)[0]

    def closes_in(v_, w_) -> bool:
        ahead = footprint_clearance(near, _arc_poses(v_, w_, _clamp_times(v_, w_, horizon, decel)), hx, hy).min()
        # Within ``distance`` no motion may come nearer at all (1 mm of numerical slack):
        # a centimetre allowed per cycle added up to a corner 0.14 m through a virtual wall.
        return ahead < distance and ahead < now - 0.001

    if not closes_in(v, w):
        return v, w, False
    variants = [(k * v, k * w) for k in (0.75, 0.5, 0.25)] + [(0.0, w)] + [(k * v, 0.0) for k in (1.0, 0.5, 0.25)]
    for v_, w_ in variants:
        if (v_ or w_) and not closes_in(v_, w_):
            return v_, w_, True
    return 0.0, 0.0, True


def _braking_time(v: float, decel: float) -> float:
    """s at speed |v| that cover its braking distance v^2 / 2 decel (0 without decel)."""
    return abs(v) / (2.0 * decel) if decel > 0 else 0.0


def _clamp_times(v: float, w: float, horizon: float, decel: float) -> np.ndarray:
    """Sample times along the clamp's arc: at least 6, one per 5 cm or 0.1 rad."""
    t_end = horizon + _braking_time(v, decel)
    n = int(min(24, max(6, math.ceil(max(abs(v) * t_end / 0.05, abs(w) * t_end / 0.1)))))
    return np.linspace(t_end / n, t_end, n)


def _wrap(a: float) -> float:
    return math.remainder(a, 2.0 * math.pi)


# --- the controller -----------------------------------------------------------------------------
class RLController:
    """One goal at a time: ``start(goal, field, now)``, then ``step(sensors, now)`` every
    cycle until the returned status is succeeded or aborted; ``cancel()`` at any time."""

    def __init__(self, policy, robot, config: RLControllerConfig | None = None):
        self.policy, self.config = policy, config or RLControllerConfig()
        self.obs_cfg = policy.obs_cfg
        self.limits = Limits.from_robot(robot)
        fp = np.asarray(robot.footprint, dtype=float)
        self.hx, self.hy = float(np.abs(fp[:, 0]).max()), float(np.abs(fp[:, 1]).max())
        self.circumradius = float(np.hypot(fp[:, 0], fp[:, 1]).max())
        self.phase, self.reason = Phase.IDLE, ""
        self._memory, self._memory_stamp = [], None   # near-field returns: [(stamp, odom points)]
        self._edges = None                    # (area array, its sampled edges in map)
        self.inference = RunningStats()       # all goals of this controller
        self._reset_goal_stats()

    def _reset_goal_stats(self) -> None:
        self.goal_inference = RunningStats()  # this goal's, wall ms (preemption on a busy CPU included) ...
        self.goal_inference_cpu = RunningStats()  # ... and this thread's CPU ms
        self.clamp_interventions = 0
        self.turn_shifts = 0                 # cycles spent creeping to room for the final turn
        self.stall_turns = 0                 # scripted turns out of a standstill (_stall_turn)
        self.rotate_time = 0.0

    # --- goal lifecycle ---------------------------------------------------------------
    def start(self, goal, field: GeodesicField, now: float) -> None:
        """A new goal (x, y, yaw) in map with its field (make_field); replaces any other."""
        if not np.isfinite(np.asarray(goal, float)).all():
            raise GoalError("goal is not finite")
        self.goal = tuple(float(v) for v in goal)
        self.field, self.follower = field, None
        self.phase, self.reason = Phase.DRIVE, ""
        self.stale_since = self.rotate_started = None
        self.progress_ref = None              # (cost-to-go, time) of the last progress
        self._still_ref, self._stall_until, self._stall_w = None, None, 0.0
        self._reset_goal_stats()

    def cancel(self) -> None:
        self.phase, self.reason = Phase.IDLE, "canceled"

    @property
    def active(self) -> bool:
        return self.phase in (Phase.DRIVE, Phase.ROTATE)

    def summary(self) -> str:
        """The goal's counts, for the action result's text."""
        g = self.goal_inference
        return (f"clamp_interventions {self.clamp_interventions}; inference_ms mean {g.mean:.3f} "
                f"max {g.max:.3f} (cpu {self.goal_inference_cpu.mean:.3f}; {g.count} steps); "
                f"rotate_s {self.rotate_time:.1f}; turn_shift_cycles {self.turn_shifts}; "
                f"stall_turns {self.stall_turns}")

    # --- one cycle ----------------------------------------------------------------------
    def step(self, s: Sensors, now: float) -> Command:
        if not self.active:
            return Command(0.0, 0.0, self.phase.value, self.reason)
        points, stale = self._fresh_points(s, now)
        if stale:
            return self._stale(stale, now)
        if self.stale_since is not None:      # data back: the stop was not a lack of progress
            self.stale_since = None
            if self.progress_ref is not None:
                self.progress_ref = (self.progress_ref[0], now)
        if self.phase is Phase.DRIVE:
            return self._drive(s, points, now)
        return self._rotate(s.pose, s.vel, points, now)

    def _fresh_points(self, s: Sensors, now: float) -> tuple:
        """(points outside the body, None) or (None, why the data are stale)."""
        limit = self.config.sensor_timeout
        for what, value, stamp in (("cloud", s.points, s.cloud_stamp), ("odometry", s.vel, s.odom_stamp),
                                   ("pose (map -> base_link)", s.pose, s.pose_stamp)):
            if value is None or stamp is None:
                return None, f"no {what} yet"
            if now - stamp > limit:
                return None, f"no {what} for {now - stamp:.2f} s (sensor_timeout {limit:g} s)"
        points = outside_body(s.points, self.hx, self.hy, self.obs_cfg.footprint_margin)
        if not len(points):
            return None, "blind cloud (no return outside the body)"
        points = self._with_near_memory(points, s, now)
        if s.area is not None and len(s.area) >= 3:
            if self._edges is None or self._edges[0] is not s.area:     # sampled once per polygon
                self._edges = (s.area, sample_edges(s.area, self.config.area_wall_step))
            walls = area_wall_points(s.area, s.pose, self.config.area_wall_step, self.obs_cfg.max_range + 1.0,
                                     edges=self._edges[1])
            points = np.concatenate([points, outside_body(walls, self.hx, self.hy, self.obs_cfg.footprint_margin)])
        return points, None

    def _with_near_memory(self, points, s: Sensors, now: float) -> np.ndarray:
        """The cloud plus the returns seen near the body in the last ``near_memory_time`` s,
        carried along by odometry. The cloud filter drops returns within 0.1 m of the body:
        a wall the robot edged up to would vanish from the policy's and the clamp's sight
        just before contact (the house benchmark's three collisions)."""
        c = self.config
        if c.near_memory_distance <= 0 or s.odom_pose is None or s.cloud_odom_pose is None:
            return points
        if s.cloud_stamp != self._memory_stamp:           # a new cloud: remember its near returns
            self._memory_stamp = s.cloud_stamp
            near = points[footprint_clearance_each(points, self.hx, self.hy) < c.near_memory_distance]
            self._memory.append((s.cloud_stamp, _to_frame(near, s.cloud_odom_pose)))
        self._memory = [(t, p) for t, p in self._memory if now - t <= c.near_memory_time]
        if len(self._memory) <= 1:
            return points
        old = np.concatenate([p for _, p in self._memory[:-1]])
        return np.concatenate([points, outside_body(_to_frame(old, s.odom_pose, inverse=True), self.hx, self.hy,
                                                    self.obs_cfg.footprint_margin)])

    def _stale(self, why: str, now: float) -> Command:
        if self.stale_since is None:
            self.stale_since = now
        if now - self.stale_since >= self.config.stale_abort_time:
            return self._abort(f"stale data for {now - self.stale_since:.1f} s: {why}")
        return Command(0.0, 0.0, STALE, why)

    def _abort(self, why: str) -> Command:
        self.phase, self.reason = Phase.ABORTED, why
        return Command(0.0, 0.0, Phase.ABORTED.value, why)

    # --- DRIVE ------------------------------------------------------------------------------
    def _drive(self, s: Sensors, points, now: float) -> Command:
        pose, c = s.pose, self.config
        if self.follower is None:             # the goal's first fresh pose
            g = float(self.field.value([pose[:2]])[0])
            if not math.isfinite(g):
                return self._abort(f"the goal cannot be reached from the robot at ({pose[0]:.2f}, "
                                   f"{pose[1]:.2f}) on the map")
            self.follower = PathFollower(self.field, pose[:2], self.obs_cfg.lookahead)
            self.progress_ref = (g, now)
        if math.hypot(self.goal[0] - pose[0], self.goal[1] - pose[1]) <= c.xy_goal_tolerance:
            self.phase, self.rotate_started = Phase.ROTATE, now
            return self._rotate(pose, s.vel, points, now)
        stuck = self._no_progress(pose, now)
        if stuck:
            return self._abort(stuck)
        turn = self._stall_turn(pose, points, now)
        if turn is not None:
            return turn
        v, w = self._policy_command(s, points)
        v, w, clamped = clamp_command(points, v, w, self.hx, self.hy, c.clamp_distance, c.clamp_horizon,
                                      self.limits.acc_lim_x if c.clamp_braking else 0.0)
        self.clamp_interventions += clamped
        return Command(v, w, Phase.DRIVE.value, "clamped" if clamped else "")

    def _stall_turn(self, pose, points, now: float):
        """A counted, scripted turn towards the carrot when the robot has stood still for
        ``stall_time`` (neither ``stall_distance`` moved nor ``stall_angle`` turned): a
        deterministic policy can sit in a symmetric state (the carrot straight behind, a
        wall straight ahead) with a near-zero action. The turn lasts ``stall_turn_time``,
        only where the footprint's sweep is clear; None: the policy drives."""
        c = self.config
        if c.stall_time <= 0:
            return None
        ref = self._still_ref
        if ref is None or math.hypot(pose[0] - ref[0], pose[1] - ref[1]) > c.stall_distance \
                or abs(_wrap(pose[2] - ref[2])) > c.stall_angle:
            self._still_ref = (pose[0], pose[1], pose[2], now)
            return None
        if self._stall_until is None and now - ref[3] >= c.stall_time:
            carrot = self.follower.carrot(np.asarray(pose[:2], float))
            bearing = _wrap(math.atan2(carrot[1] - pose[1], carrot[0] - pose[0]) - pose[2])
            turn = self._turn_direction(points, bearing if abs(bearing) > 0.3 else math.copysign(1.0, bearing or 1.0))
            if turn is None:
                return None
            self._stall_until, self._stall_w = now + c.stall_turn_time, math.copysign(c.max_rotate_vel * 0.6, turn)
            self.stall_turns += 1
        if self._stall_until is not None:
            if now < self._stall_until:
                return Command(0.0, self._stall_w, Phase.DRIVE.value, "stall turn")
            self._stall_until = None
            self._still_ref = (pose[0], pose[1], pose[2], now)
        return None

    def _no_progress(self, pose, now: float) -> str:
        """Why the goal is given up for lack of progress, or ''."""
        g = float(self.field.value([pose[:2]])[0])
        ref, since = self.progress_ref
        # A goal nearer than progress_distance needs only to be reached.
        needed = min(self.config.progress_distance, max(ref - self.config.xy_goal_tolerance, 0.05))
        if math.isfinite(g) and g <= ref - needed:
            self.progress_ref = (g, now)
            return ""
        if now - since > self.config.progress_timeout:
            return (f"no progress: the cost-to-go ({g:.2f} m) did not drop by "
                    f"{self.config.progress_distance:g} m in {self.config.progress_timeout:g} s")
        return ""

    def _policy_command(self, s: Sensors, points) -> tuple:
        cfg, pose = self.obs_cfg, np.asarray(s.pose, float)
        ranges = O.sector_ranges(points, cfg, (self.hx, self.hy))
        carrot = self.follower.carrot(pose[:2])
        obs = O.encode(ranges[None], O.relative(self.goal[:2], pose), O.relative(carrot, pose),
                       np.asarray([s.vel], float), cfg, self.limits)
        t0, c0 = time.perf_counter(), time.thread_time()
        action = self.policy.act(obs[0])
        ms = (time.perf_counter() - t0) * 1e3
        self.inference.add(ms)
        self.goal_inference.add(ms)
        self.goal_inference_cpu.add((time.thread_time() - c0) * 1e3)
        v, w = O.decode_action(action, self.limits)
        return float(v), float(w)

    # --- ROTATE -----------------------------------------------------------------------------
    def _turn_direction(self, points, err: float, shift: float = 0.0):
        """The signed turn to make from ``shift`` m ahead (behind if < 0): the short way if
        the footprint swept over it (sampled every 5 deg) keeps ``rotate_margin`` off every
        return, else the long way, else None. A rectangle turning a quarter sweeps far less
        than its circumscribed circle, so a lane-end pose 0.11 m off a wall can still turn
        where a circle test would refuse."""
        margin = self.config.rotate_margin
        for turn in (err, err - math.copysign(2 * math.pi, err)):
            yaws = np.linspace(0.0, turn, max(2, int(abs(turn) / math.radians(5)) + 2))
            poses = np.c_[np.full_like(yaws, shift), np.zeros_like(yaws), yaws]
            if footprint_clearance(points, poses, self.hx, self.hy).min() > margin:
                return turn
        return None

    def _room_to_turn(self, pose, points, err: float):
        """The nearest shift along the heading (m, within ``turn_shift_max`` and the goal's
        tolerance + turn_shift_max) from where the turn is free and to which the straight
        drive is too; None if there is none."""
        c = self.config
        gx, gy = self.goal[0] - pose[0], self.goal[1] - pose[1]
        for shift in sorted(np.arange(-c.turn_shift_max, c.turn_shift_max + 1e-9, 0.02), key=abs):
            if abs(shift) < 1e-9:
                continue
            off = math.hypot(gx - shift * math.cos(pose[2]), gy - shift * math.sin(pose[2]))
            if off > c.xy_goal_tolerance + c.turn_shift_max:
                continue
            path = np.c_[np.linspace(0.0, shift, 5), np.zeros(5), np.zeros(5)]
            if footprint_clearance(points, path, self.hx, self.hy).min() <= c.rotate_margin:
                continue
            if self._turn_direction(points, err, shift) is not None:
                return float(shift)
        return None

    def _rotate(self, pose, vel, points, now: float) -> Command:
        c = self.config
        self.rotate_time = now - self.rotate_started
        err = _wrap(self.goal[2] - pose[2])
        if abs(err) < c.yaw_goal_tolerance:
            if abs(vel[0]) > c.trans_stopped_vel or abs(vel[1]) > c.rot_stopped_vel:
                return Command(0.0, 0.0, Phase.ROTATE.value, "braking")
            d = math.hypot(self.goal[0] - pose[0], self.goal[1] - pose[1])
            self.phase, self.reason = Phase.SUCCEEDED, f"goal reached ({d:.3f} m, {abs(err):.3f} rad off)"
            return Command(0.0, 0.0, Phase.SUCCEEDED.value, self.reason)
        if self.rotate_time > c.rotate_timeout:
            return self._abort(f"no progress: the turn in place took over {c.rotate_timeout:g} s "
                               f"({abs(err):.2f} rad to go)")
        turn = self._turn_direction(points, err)
        if turn is not None:
            w = math.copysign(min(max(c.rotate_gain * abs(turn), c.min_rotate_vel), c.max_rotate_vel), turn)
            return Command(0.0, w, Phase.ROTATE.value)
        # No room to turn here: creep along the heading to where there is (a pose a few cm
        # too near a wall for the sweep of its corners), as a driver would before turning.
        shift = self._room_to_turn(pose, points, err)
        if shift is None:
            return self._abort("cannot turn in place: the footprint would sweep within "
                               f"{c.rotate_margin:g} m of a return either way round, here and "
                               f"within {c.turn_shift_max:g} m ahead or behind")
        self.turn_shifts += 1
        return Command(math.copysign(c.turn_shift_speed, shift), 0.0, Phase.ROTATE.value, "making room to turn")
