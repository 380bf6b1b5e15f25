"""Moving-obstacle tracker (ROS-free): obstacle points in the map frame in, tracks of
people and machines with position, velocity and radius out.

Each ``update(points, stamp)``:
  1. drops points on (or next to) occupied cells of the map: walls are not people;
  2. clusters the rest on a fine grid (8-connected cells, a DBSCAN with eps ~ one cell
     diagonal and min_samples 1, in linear time);
  3. associates clusters to tracks, nearest predicted position first, inside a gate that
     grows with the time since the track was last seen (a person hidden for a moment);
  4. filters each track with a constant-velocity Kalman filter (x, y, vx, vy);
  5. starts tracks from unmatched clusters and drops tracks not seen for ``max_age`` s.

Moving is told from static by sustained motion, never by the Kalman velocity alone: the
centroid of a static obstacle the map lacks (a box) wanders as the robot drives past and
other faces come into view, smoothly or in jumps, by up to about the size of the body, and
the filter's velocity follows it. A track is moving (``moving()``) while, within the last
``moving_memory`` s, ``sustained_motion`` held for its trail of cluster centroids: over
some span of ``motion_window`` to ``motion_max_window`` s, seen in every update but
``motion_max_missed``, the centroids walked a straight line at about one speed (their RMS
about it at most ``motion_max_residual`` of its length: a jump is not a walk) at least
``motion_distance`` long and at least ``motion_size_factor`` x the largest distance of the
cluster's points from its centroid (the wander a body of that size shows). A person turning
round stays moving for ``moving_memory`` s.

``StaticEvidence`` keeps, per cell, how long points were seen there (leaky, time constant
``static_memory``); a cluster mostly on cells seen for ``static_dwell`` s is static and its
track is not moving (a walker's cells are each seen for about half a second per pass; a
person who stood still for a minute is moving again once it leaves its cells).

People and machines are tracked alike; a machine is larger (``max_extent``, ``max_radius``).
The lidar sees only the near half of a body, so a cluster's centroid lies a little towards
the sensor; the bias barely changes from scan to scan, so the velocity stays right.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage
from scipy.optimize import linear_sum_assignment

from coverage_nav.gridmap import GridMap


@dataclass
class TrackerConfig:
    """Tracker parameters (units in the comments)."""

    cell: float = 0.15              # m, clustering grid; points in 8-connected cells join
    min_points: int = 3             # points, smaller clusters are noise
    max_extent: float = 3.0         # m, larger clusters (unmapped walls) are not tracked (a 1.1 m machine is 2.2 m)
    map_clearance: float = 0.15     # m, points this near an occupied map cell are the map's
    gate: float = 0.6               # m, a cluster farther than this from a track's prediction
    gate_speed: float = 2.0         # m/s, ... plus this times the time since it was last seen
    merge_margin: float = 0.2       # m, a track predicted this near a cluster's extent is in it
    max_age: float = 0.6            # s, tracks not seen for longer are dropped
    min_hits: int = 4               # updates before a track is reported (velocity settled)
    min_speed: float = 0.25         # m/s, a velocity this fast gives the track's direction
    moving_memory: float = 3.0      # s, a track is moving this long after its motion last held (a person turning
    #   round slows through zero: it is still the person who walks there)
    accel_noise: float = 3.0        # m/s², process noise of the constant-velocity model
    meas_noise: float = 0.05        # m, std of a cluster centroid
    init_speed_std: float = 1.5     # m/s, a new track's velocity uncertainty
    path_window: float = 4.0        # s, a track's direction is the axis of where it walked this long
    path_min_length: float = 1.0    # m, ... once that spreads this far along the axis (a person
    #   turning round at the end of a walk stays on it: the velocity's direction then swung ~30 deg
    #   and the robot, picking its side of that line, drove into the person: dynamic_part)
    motion_window: float = 1.0      # s, motion holds over at least this long (a 0.5 m/s walker: 0.5 m)
    motion_max_window: float = 3.0  # s, ... or any span up to this (a slow machine, a large body)
    motion_distance: float = 0.4    # m, ... the track getting this far (a box's centroid moved <= 0.34 m
    #   in 1 s as the robot drove past it 1.5 m off at 1 m/s; a standing person's jitters a few cm) ...
    motion_size_factor: float = 1.0  # 1, ... and this x its cluster's radius (a static body's centroid
    #   wanders within it: driving past 0.5 m off a 1.2 x 0.8 m box, it crept 0.9 x that steadily in 3 s)
    motion_max_residual: float = 0.12  # 1, ... walking on along a straight line at about one speed: the
    #   centroids' RMS about that walk at most this x its length (a face coming into view makes a jump: >= 1/6) ...
    motion_spread_ratio: float = 2.0  # 1, ... its clusters' radii (at least min_radius) within this ratio (one
    #   body all along: a box's track went from a fragment of 0.27 m to the whole box, 1.25 m, and back) ...
    motion_min_spread: float = 0.08  # m, ... and none smaller than this: one lidar column's returns (a person
    #   15 m off still spans 3 columns, 0.2 m); far along a box's face such a fragment slid at the robot's speed ...
    motion_consistency: float = 0.5  # 1, ... each third of the span (mean position) this share of its step
    #   on (a walker: all of it; a box's track moved from a fragment's to the whole cluster's centroid, then stood) ...
    motion_max_gap: float = 0.5     # s, ... seen at least this often along it (a track coasting, unseen, and
    #   seen again elsewhere made a straight walk of a box's faces) ...
    motion_max_missed: int = 1      # updates, ... and missing at most this many in a row (far off, a box's
    #   sparse returns made fragments, the track hopped between them over 0.4 s: "a walk")
    static_dwell: float = 2.5       # s, a cell seen occupied this long (leaky sum) is static
    static_memory: float = 20.0     # s, time constant of that sum's leak (a walker passing the same
    #   cells every 13 s sums to ~1 s; a box face in view, to static_dwell in 2.5 s)
    static_fraction: float = 0.3    # 1, a cluster with this share of its points on static cells is static
    #   (a walker has none; a box turning a new face to the robot keeps an old one in view)
    static_window: float = 100.0    # m, side of the evidence grid round the map (or the first points)
    min_radius: float = 0.15        # m, a track's radius is at least this
    max_radius: float = 1.5         # m, ... and at most this (a machine of 1.1 m seen by its near half: ~1.3)


@dataclass
class Track:
    id: int
    x: np.ndarray                   # state (x, y, vx, vy) in the map frame
    P: np.ndarray                   # 4 x 4 covariance
    radius: float
    stamp: float                    # s, last update
    hits: int = 1
    born: float = 0.0
    moved_at: float = -math.inf     # s, last update faster than min_speed
    sustained_at: float = -math.inf  # s, last update at which its motion held (sustained_motion)
    direction: np.ndarray = field(default_factory=lambda: np.zeros(2))   # unit, of the last such update
    peak_speed: float = 0.0         # m/s, fastest since it last stopped moving
    static: bool = False            # its last cluster lay on static cells
    path: list = field(default_factory=list)   # [(stamp, x, y)] of the last path_window s
    trail: list = field(default_factory=list)  # [(stamp, centroid x, y, spread)] of its clusters, motion_max_window s
    seen_update: int = 0            # the tracker's update count when it was last corrected

    @property
    def position(self) -> np.ndarray:
        return self.x[:2].copy()

    @property
    def velocity(self) -> np.ndarray:
        return self.x[2:].copy()

    @property
    def speed(self) -> float:
        return float(math.hypot(self.x[2], self.x[3]))


@dataclass
class Cluster:
    centroid: np.ndarray
    radius: float
    n: int
    static: bool = False            # mostly on cells seen occupied for static_dwell s
    spread: float = 0.0             # m, largest distance of a point from the centroid (radius, unclipped)


class StaticEvidence:
    """Per cell of a square grid (``cell`` m, ``window`` m a side, centred on ``centre``):
    seconds that obstacle points were seen there, leaking with time constant ``memory``
    s (applied lazily, per cell, when it is read or hit)."""

    def __init__(self, cell: float, memory: float, centre, window: float):
        self.cell, self.memory = cell, memory
        self.n = int(math.ceil(window / cell))
        self.lo = np.floor(np.asarray(centre, float) / cell).astype(np.int64) - self.n // 2
        self.score = np.zeros((self.n, self.n), np.float32)
        self.last = np.zeros((self.n, self.n), np.float32)

    def _cells(self, points: np.ndarray):
        c = np.floor(points / self.cell).astype(np.int64) - self.lo
        inside = ((c >= 0) & (c < self.n)).all(axis=1)
        return c, inside

    def _decayed(self, ix, iy, stamp: float) -> np.ndarray:
        return self.score[ix, iy] * np.exp(-(stamp - self.last[ix, iy]) / self.memory)

    def dwell(self, points: np.ndarray, stamp: float) -> np.ndarray:
        """Seconds seen, per point (0 off the grid)."""
        c, inside = self._cells(points)
        out = np.zeros(len(points))
        out[inside] = self._decayed(c[inside, 0], c[inside, 1], stamp)
        return out

    def add(self, points: np.ndarray, stamp: float, dt: float) -> None:
        """Each cell with a point gets ``dt`` s more."""
        c, inside = self._cells(points)
        if not inside.any():
            return
        ix, iy = np.unique(c[inside], axis=0).T
        self.score[ix, iy] = self._decayed(ix, iy, stamp) + dt
        self.last[ix, iy] = stamp


def _cv_matrices(dt: float, q: float):
    """Transition and process noise of the constant-velocity model over ``dt``."""
    F = np.eye(4)
    F[0, 2] = F[1, 3] = dt
    # Piecewise-constant white acceleration: the standard discrete CV noise.
    g = np.array([0.5 * dt * dt, dt])
    q1 = q * q * np.outer(g, g)
    Q = np.zeros((4, 4))
    Q[np.ix_([0, 2], [0, 2])] = q1
    Q[np.ix_([1, 3], [1, 3])] = q1
    return F, Q


_H = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0]])


@dataclass
class Tracker:
    config: TrackerConfig = field(default_factory=TrackerConfig)
    tracks: list = field(default_factory=list)
    stamp: float | None = None
    _next_id: int = 0
    _updates: int = 0               # update() calls so far
    _map_mask: np.ndarray | None = None
    _map: GridMap | None = None
    _evidence: StaticEvidence | None = None

    # --- the map -----------------------------------------------------------------------
    def set_map(self, grid: GridMap | None) -> None:
        """Points near the map's occupied cells are ignored from now on (None: none are)."""
        self._map = grid
        if grid is not None:
            ext = np.reshape(grid.extent, (2, 2))
            self._evidence = self._new_evidence(ext.mean(axis=1), np.ptp(ext, axis=1).max() + 10.0)
        if grid is None:
            self._map_mask = None
            return
        occupied = grid.occupied_mask()
        r = int(math.ceil(self.config.map_clearance / grid.resolution))
        self._map_mask = ndimage.binary_dilation(occupied, iterations=r) if r > 0 and occupied.any() else occupied

    def _off_map(self, points: np.ndarray) -> np.ndarray:
        if self._map is None or len(points) == 0:
            return points
        g = self._map
        ix, iy = g.world_to_cell(points[:, 0], points[:, 1])
        ix, iy = np.asarray(ix), np.asarray(iy)
        h, w = self._map_mask.shape
        inside = (ix >= 0) & (iy >= 0) & (ix < w) & (iy < h)
        mapped = np.zeros(len(points), bool)
        mapped[inside] = self._map_mask[iy[inside], ix[inside]]
        return points[~mapped]

    def _new_evidence(self, centre, window: float = 0.0) -> StaticEvidence:
        c = self.config
        return StaticEvidence(c.cell, c.static_memory, centre, max(window, c.static_window))

    def _static_points(self, points: np.ndarray, stamp: float) -> np.ndarray:
        """Bool per point: on a cell seen for static_dwell s; then this scan is added."""
        if len(points) == 0:
            return np.zeros(0, bool)
        if self._evidence is None:
            self._evidence = self._new_evidence(points.mean(axis=0))
        static = self._evidence.dwell(points, stamp) >= self.config.static_dwell
        dt = 0.0 if self.stamp is None else float(np.clip(stamp - self.stamp, 0.0, 0.5))
        self._evidence.add(points, stamp, dt)
        return static

    # --- clusters ----------------------------------------------------------------------
    def clusters(self, points: np.ndarray, static: np.ndarray | None = None) -> list:
        """Clusters of ``points`` (N, 2): 8-connected cells of a ``cell`` grid; ``static``
        (bool per point) marks the points on static cells."""
        c = self.config
        if len(points) == 0:
            return []
        if static is None:
            static = np.zeros(len(points), bool)
        cells = np.floor(points / c.cell).astype(np.int64)
        lo = cells.min(axis=0)
        cells -= lo
        shape = tuple(cells.max(axis=0) + 1)
        if shape[0] * shape[1] > 4_000_000:          # scattered far returns: keep the near ones
            near = np.hypot(*(points - points.mean(0)).T) < 150 * c.cell
            return self.clusters(points[near], static[near])
        occ = np.zeros(shape, bool)
        occ[cells[:, 0], cells[:, 1]] = True
        labels, n = ndimage.label(occ, structure=np.ones((3, 3), bool))
        lab = labels[cells[:, 0], cells[:, 1]] - 1
        out = []
        order = np.argsort(lab, kind="stable")
        splits = np.flatnonzero(np.diff(lab[order])) + 1
        for idx in np.split(order, splits):
            pts = points[idx]
            if len(pts) < c.min_points:
                continue
            extent = np.ptp(pts, axis=0)
            if max(extent) > c.max_extent:
                continue
            centroid = pts.mean(axis=0)
            radius = float(np.max(np.hypot(*(pts - centroid).T)))
            out.append(Cluster(centroid, float(np.clip(radius, c.min_radius, c.max_radius)), len(pts),
                               bool(static[idx].mean() >= c.static_fraction), radius))
        return out

    # --- one scan ----------------------------------------------------------------------
    def update(self, points, stamp: float) -> None:
        """Feed obstacle points (N, 2 or more; x, y in the map frame) seen at ``stamp`` s."""
        pts = np.asarray(points, float)
        pts = np.zeros((0, 2)) if pts.size == 0 else pts.reshape(len(pts), -1)[:, :2]
        pts = pts[np.isfinite(pts).all(axis=1)]
        pts = self._off_map(pts)
        self._updates += 1
        clusters = self.clusters(pts, self._static_points(pts, stamp))
        self._predict(stamp)
        matched = self._associate(clusters, stamp)
        for k, cl in enumerate(clusters):
            if k not in matched:
                self._start(cl, stamp)
        self.tracks = [t for t in self.tracks if stamp - t.stamp <= self.config.max_age]
        self.stamp = stamp

    def _predict(self, stamp: float) -> None:
        if self.stamp is None:
            return
        dt = stamp - self.stamp
        if dt <= 0:
            return
        F, Q = _cv_matrices(dt, self.config.accel_noise)
        for t in self.tracks:
            t.x = F @ t.x
            t.P = F @ t.P @ F.T + Q

    def _associate(self, clusters: list, stamp: float) -> set:
        """Kalman-updates tracks with their clusters; returns the matched cluster indices."""
        c = self.config
        if not clusters or not self.tracks:
            return set()
        pred = np.array([t.x[:2] for t in self.tracks])
        cent = np.array([cl.centroid for cl in clusters])
        cost = np.hypot(*(pred[:, None, :] - cent[None, :, :]).transpose(2, 0, 1))
        gate = np.array([c.gate + c.gate_speed * max(stamp - t.stamp, 0.0) for t in self.tracks])
        big = 1e6
        rows, cols = linear_sum_assignment(np.where(cost <= gate[:, None], cost, big))
        # Two people close together make one cluster: every confirmed track predicted inside
        # it coasts on its own velocity (kept alive, not corrected) until they part again;
        # the merged centroid would drag both to the middle. (A track started beside a
        # confirmed one, a machine's cluster jumping, is no second person: counted, the
        # two coasted inside the machine's large cluster, never corrected again.)
        confirmed = np.array([t.hits >= c.min_hits for t in self.tracks])
        inside = (cost <= np.array([cl.radius for cl in clusters])[None, :] + c.merge_margin) & confirmed[:, None]
        shared = inside.sum(axis=0) >= 2
        matched = set()
        for r, k in zip(rows, cols):
            if cost[r, k] > gate[r]:
                continue
            matched.add(int(k))
            if not shared[k]:
                self._correct(self.tracks[r], clusters[k], stamp)
        for r, t in enumerate(self.tracks):
            mine = [k for k in np.flatnonzero(inside[r]) if shared[k]]
            if mine:
                t.stamp = stamp
                if t.seen_update != self._updates:       # the pair's motion is each one's (abreast)
                    self._note_trail(t, clusters[mine[0]], stamp)
        return matched

    def _correct(self, t: Track, cl: Cluster, stamp: float) -> None:
        R = (self.config.meas_noise ** 2) * np.eye(2)
        S = _H @ t.P @ _H.T + R
        K = t.P @ _H.T @ np.linalg.inv(S)
        t.x = t.x + K @ (cl.centroid - _H @ t.x)
        t.P = (np.eye(4) - K @ _H) @ t.P
        # The radius follows the cluster slowly (a half-seen person shows a varying arc).
        t.radius = 0.7 * t.radius + 0.3 * cl.radius
        t.stamp = stamp
        t.hits += 1
        t.static = cl.static
        self._note_trail(t, cl, stamp)
        self._note_motion(t, stamp)

    def _note_trail(self, t: Track, cl: Cluster, stamp: float) -> None:
        """The cluster joins the track's trail (begun afresh after more than
        ``motion_max_missed`` updates without it); its motion holds now or not."""
        c = self.config
        if self._updates - t.seen_update > c.motion_max_missed + 1:
            t.trail = []
        t.seen_update = self._updates
        t.trail = [p for p in t.trail if stamp - p[0] <= c.motion_max_window + 1e-6] + \
            [(stamp, *cl.centroid, cl.spread)]
        if sustained_motion(np.asarray(t.trail, float), self.config):
            t.sustained_at = stamp

    def _note_motion(self, t: Track, stamp: float) -> None:
        if t.hits < self.config.min_hits:
            return
        if t.speed > self.config.min_speed:
            if stamp - t.moved_at > self.config.moving_memory:
                t.peak_speed = 0.0
            t.moved_at = stamp
            t.peak_speed = max(t.peak_speed, t.speed)
            # Only a settled velocity gives the direction: turning round, the velocity
            # swings through every direction at low speed (a bogus path line).
            if t.speed >= 0.6 * t.peak_speed:
                t.direction = t.velocity / t.speed
        self._path_direction(t, stamp)

    def _path_direction(self, t: Track, stamp: float) -> None:
        """The direction along the principal axis of the track's last positions, pointed
        the way it walks (kept while it stands or turns round), where they spread along a
        line: walking back and forth, the axis holds through the turn; the velocity's
        direction does not."""
        c = self.config
        t.path = [p for p in t.path if stamp - p[0] <= c.path_window] + [(stamp, t.x[0], t.x[1])]
        if len(t.path) < 5:
            return
        pts = np.asarray([p[1:] for p in t.path])
        pts = pts - pts.mean(axis=0)
        w, v = np.linalg.eigh(pts.T @ pts / len(pts))
        axis = v[:, 1]
        spread = float(np.ptp(pts @ axis))
        if spread < c.path_min_length or w[0] > 0.1 * w[1]:
            return                            # too short, or not along a line (a turn, a curve)
        way = t.velocity if t.speed > c.min_speed else t.direction
        t.direction = -axis if float(axis @ way) < 0.0 else axis

    def _start(self, cl: Cluster, stamp: float) -> None:
        c = self.config
        P = np.diag([c.meas_noise ** 2, c.meas_noise ** 2, c.init_speed_std ** 2, c.init_speed_std ** 2])
        self.tracks.append(Track(self._next_id, np.r_[cl.centroid, 0.0, 0.0], P, cl.radius, stamp, born=stamp,
                                 static=cl.static, trail=[(stamp, *cl.centroid, cl.spread)],
                                 seen_update=self._updates))
        self._next_id += 1

    # --- answers -----------------------------------------------------------------------
    def confirmed(self) -> list:
        return [t for t in self.tracks if t.hits >= self.config.min_hits]

    def moving(self) -> list:
        """Confirmed tracks off static cells whose motion held within the last
        ``moving_memory`` s (``direction`` and ``peak_speed`` say how they moved)."""
        now = self.stamp if self.stamp is not None else 0.0
        return [t for t in self.confirmed()
                if not t.static and now - t.sustained_at <= self.config.moving_memory]


def sustained_motion(trail: np.ndarray, c: TrackerConfig) -> bool:
    """Whether a track moved, over its ``trail`` (N x 4 rows: stamp, centroid x, y,
    spread; oldest first): for some start ``motion_window`` to ``motion_max_window`` s
    before the last row, the straight constant-speed walk fitted (least squares) to the
    centroids since got at least ``motion_distance`` and ``motion_size_factor`` x the
    largest spread since, with the centroids' RMS about it at most ``motion_max_residual``
    of that length (a jump as a face comes into view gives >= 1/6, a walker ~1/20) and no
    gap between rows longer than ``motion_max_gap``."""
    if len(trail) < 5:
        return False
    t, x, y, spread = (trail[:, k] for k in range(4))
    t = t - t[-1]                                                   # s, <= 0
    gaps = np.flatnonzero(np.diff(t) > c.motion_max_gap + 1e-6)     # no span over a gap: unseen there
    first = gaps[-1] + 1 if len(gaps) else 0
    starts = np.flatnonzero((-t >= c.motion_window - 1e-6) & (-t <= c.motion_max_window + 1e-6))
    starts = starts[starts >= first]
    if len(starts) == 0:
        return False
    # Least squares of x(t), y(t) over rows i.. for every i at once, from suffix sums.
    suffix = lambda v: np.cumsum(v[::-1])[::-1][starts]                        # noqa: E731
    n = suffix(np.ones_like(t))
    mt, mx, my = suffix(t) / n, suffix(x) / n, suffix(y) / n
    var_t = np.maximum(suffix(t * t) / n - mt * mt, 1e-12)
    bx, by = (suffix(t * x) / n - mt * mx) / var_t, (suffix(t * y) / n - mt * my) / var_t
    resid = (suffix(x * x) / n - mx * mx - bx * bx * var_t) + (suffix(y * y) / n - my * my - by * by * var_t)
    length = np.hypot(bx, by) * -t[starts]
    tiniest = np.minimum.accumulate(spread[::-1])[::-1][starts]     # the smallest spread since each start
    spread = np.maximum(spread, c.min_radius)
    largest = np.maximum.accumulate(spread[::-1])[::-1][starts]     # the largest ...
    smallest = np.maximum(tiniest, c.min_radius)
    far = (length >= np.maximum(c.motion_distance, c.motion_size_factor * largest)) & \
        (largest <= c.motion_spread_ratio * smallest) & (tiniest >= c.motion_min_spread)
    steady = np.sqrt(np.maximum(resid, 0.0)) <= c.motion_max_residual * length
    for i in starts[far & steady & (n >= 5)]:
        if _walks_on(t[i:], np.c_[x[i:], y[i:]], c.motion_consistency):
            return True
    return False


def _walks_on(t: np.ndarray, p: np.ndarray, share: float) -> bool:
    """Whether the mean positions of the span's thirds (by time) step along its way from
    first to last by at least ``share`` of a third of the way each (a walker: a third
    each; a centroid that crept, then jumped, then stood: a step of ~0)."""
    third = np.minimum((3.0 * (t - t[0]) / max(t[-1] - t[0], 1e-9)).astype(int), 2)
    if len(np.unique(third)) < 3:
        return False
    means = np.array([p[third == k].mean(axis=0) for k in range(3)])
    way = means[2] - means[0]
    n = float(np.hypot(*way))
    legs = np.diff(means, axis=0) @ (way / max(n, 1e-9))
    return bool(legs.min() >= share * n / 2.0)
