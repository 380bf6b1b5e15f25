"""Ouster OS0-like lidar: a 2.5-D scene resolved per azimuth column, then per channel.

Step I, per column (2-D): the nearest wall of the truth map (WallSegments), and analytic
entry/exit distances of every box, cylinder and actor, each with its top height.
Step II, per channel (elevation e, sensor at height z_s above flat ground): a beam meets
a shape at horizontal distance d_in if its height there, z_s + d_in tan e, is below the
top h; a downward beam that passes over the top meets the top face at
(h - z_s) / tan e if that lies before d_out; the ground at z_s / tan(-e). The nearest of
these is the return. Walls share one height, so only the nearest wall counts.
Step III: beams aimed into the robot's body (fixed in the sensor frame, precomputed) are
blocked; a few return from inside the body box (self-hits); dust returns appear at
random beams; Gaussian noise perturbs every range; out-of-range beams report range 0.
Simplification: the scan is taken at one pose (no motion skew within the 0.1 s sweep).

On terrain (a world with ``terrain``), the sensor rides the tilted base: every beam is
rotated into the map, binned by its world azimuth into the columns' 2-D candidates, and
meets the shapes at its own world elevation; the ground is the height field
(sim.terrain_ray), and shapes and walls stand on it (their tops are their heights above
the ground under them). Ground too steep to climb (max_climb_deg) is labelled obstacle.
"""
from __future__ import annotations

import math

import numpy as np

from coverage_nav.sim import cloud as C
from coverage_nav.sim.raycast2d import ray_boxes, ray_discs
from coverage_nav.sim.terrain_ray import TerrainCaster, rotation
from coverage_nav.sim.walls import WallSegments

# Calibrated reflectivity (0..255) a surface of each label returns.
_REFLECTIVITY = np.array([0, 12, 60, 40, 25, 90, 5], dtype=np.uint16)
MAX_CANDIDATES = 4   # nearest shapes per column kept for the per-channel step


class BeamModel:
    """Beam directions of a channels x columns sensor and the body's shadow in them.

    Column j looks at sensor azimuth π - 2πj/W (column 0 faces backwards, the sweep is
    clockwise, as an Ouster's); channel i at elevation high - i (high - low)/(H - 1).
    """

    def __init__(self, lidar_cfg, body_box_sensor):
        h, w = lidar_cfg.channels, lidar_cfg.columns
        low, high = (math.radians(v) for v in lidar_cfg.vertical_fov)
        self.channels, self.columns = h, w
        self.az0 = math.pi
        self.azimuth = self.az0 - 2 * math.pi * np.arange(w) / w
        self.elevation = np.linspace(high, low, h)
        self.tan_e = np.tan(self.elevation)
        self.cos_e = np.cos(self.elevation)
        ce, se = self.cos_e[:, None], np.sin(self.elevation)[:, None]
        self.dirs = np.stack([ce * np.cos(self.azimuth), ce * np.sin(self.azimuth),
                              np.broadcast_to(se, (h, w))], -1).astype(np.float32)
        self.body_in, self.body_out = _ray_aabb(self.dirs.astype(float), body_box_sensor)
        self.body_blocked = np.isfinite(self.body_in)
        self.body_beams = np.flatnonzero(self.body_blocked)


def _first_shape(tan, d_in, d_out, top, label) -> tuple:
    """Horizontal distance and label (H, W) of each beam's nearest shape among C candidates.

    ``tan``: elevation tangents broadcastable to (H, 1, W); ``d_in``, ``d_out``, ``top``
    (top height relative to the sensor) and ``label``: broadcastable to (H, C, W).
    """
    z_in = tan * d_in
    d_hit = np.where(z_in <= top, d_in, np.inf)
    if np.any(top < 0):
        # Low shapes: a downward beam passing over the top meets the top face.
        with np.errstate(divide="ignore", invalid="ignore"):
            d_top = np.where(tan < 0, top / tan, np.inf)
        over = (z_in > top) & (d_top <= d_out)
        d_hit = np.where(over & (top < 0), d_top, d_hit)
    idx = np.argmin(d_hit, axis=1)[:, None]
    d_obj = np.take_along_axis(d_hit, idx, 1)[:, 0]
    return d_obj, np.take_along_axis(np.broadcast_to(label, d_hit.shape), idx, 1)[:, 0]


def _ray_aabb(dirs: np.ndarray, box) -> tuple:
    """Entry/exit ranges (H, W) of rays from the origin through an axis-aligned box."""
    lo = np.array(box[0::2])
    hi = np.array(box[1::2])
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = lo / dirs, hi / dirs
    t_in = np.nanmax(np.minimum(t1, t2), axis=-1)
    t_out = np.nanmin(np.maximum(t1, t2), axis=-1)
    hit = (t_out >= t_in) & (t_out > 0)
    return np.where(hit, np.maximum(t_in, 0.0), np.inf), np.where(hit, t_out, np.inf)


class Lidar:
    """Makes clouds of a world.

    Args:
        world: coverage_nav.world.World (truth map, obstacles).
        robot: RobotConfig (lidar profile, mount, body box).
        noise: sim.settings.LidarNoise.
        wall_height: m, height the truth map's walls are extruded to.
        rng: numpy Generator.
        ground: terrain.HeightGrid the robot rides, or None (flat ground at z = 0).
    """

    def __init__(self, world, robot, noise, wall_height: float, rng: np.random.Generator,
                 ground=None):
        self.cfg = robot.lidar
        self.noise = noise
        self.rng = rng
        self.mount = np.asarray(self.cfg.mount, dtype=float)
        bx = robot.body_box
        m = self.mount
        body = (bx[0] - m[0], bx[1] - m[0], bx[2] - m[1], bx[3] - m[1], bx[4] - m[2], bx[5] - m[2])
        self.beams = BeamModel(self.cfg, body)
        self.walls = WallSegments(world.truth_map)
        self.wall_height = wall_height
        self.wall_depth = world.truth_map.resolution
        self.boxes = [o for o in world.obstacles if o.type == "box"]
        self.cylinders = [o for o in world.obstacles if o.type == "cylinder"]
        b = self.beams
        self.ambient = rng.integers(50, 400, size=(b.channels, b.columns)).astype(np.uint16)
        self.t_ns = (np.arange(b.columns) * (1e9 / self.cfg.rate / b.columns)).astype(np.uint32)
        self.ground = ground
        self.caster = TerrainCaster(ground, b.columns, self.cfg.max_range) if ground is not None else None
        self._dirs64 = b.dirs.astype(float) if ground is not None else None
        self.max_climb = math.radians(robot.max_climb_deg)

    def sensor_pose(self, pose) -> tuple:
        c, s = math.cos(pose[2]), math.sin(pose[2])
        m = self.mount
        return pose[0] + c * m[0] - s * m[1], pose[1] + s * m[0] + c * m[1], pose[2]

    def _candidates(self, sx, sy, syaw, actors, sz=None):
        """Per-column hits: d_in, d_out (C, W), top height rel. to the sensor (C, 1) (on
        terrain, with the sensor at height ``sz``: (C, W)), label (C, 1) or (C, W)."""
        b = self.beams
        ang = syaw + b.azimuth
        dx, dy = np.cos(ang), np.sin(ang)
        d_wall = self.walls.cast(sx, sy, syaw + b.az0, b.columns, self.cfg.max_range)
        d_in, d_out = [d_wall[None]], [(d_wall + self.wall_depth)[None]]
        top, label, centres = [self.wall_height], [C.STATIC], []
        if self.boxes:
            bx = np.array([[o.x, o.y, o.yaw, o.size[0] / 2, o.size[1] / 2] for o in self.boxes]).T
            i, o = ray_boxes(sx, sy, dx, dy, *bx)
            d_in.append(i), d_out.append(o)
            top += [o_.size[2] for o_ in self.boxes]
            label += [C.OBSTACLE] * len(self.boxes)
            centres += [(o_.x, o_.y) for o_ in self.boxes]
        discs = [(o.x, o.y, o.radius, o.height, C.OBSTACLE) for o in self.cylinders]
        discs += [(x, y, r, h, C.ACTOR) for x, y, r, h in actors]
        if discs:
            arr = np.array(discs, dtype=float).T
            i, o = ray_discs(sx, sy, dx, dy, arr[0], arr[1], arr[2])
            d_in.append(i), d_out.append(o)
            top += list(arr[3])
            label += [int(v) for v in arr[4]]
            centres += list(zip(arr[0], arr[1]))
        d_in, d_out = np.vstack(d_in), np.vstack(d_out)
        if sz is None:
            top = np.asarray(top) - self.mount[2]
        else:   # each shape stands on the ground under it; a wall on the ground where it is hit
            reach = np.where(np.isfinite(d_wall), d_wall, 0.0)
            base = [self.ground.height(sx + reach * dx, sy + reach * dy)[None]]
            if centres:
                under = self.ground.height(*np.array(centres).T)
                base.append(np.broadcast_to(under[:, None], (len(centres), b.columns)))
            top = np.asarray(top)[:, None] + np.vstack(base) - sz
        label = np.asarray(label, dtype=np.uint8)
        if len(top) > MAX_CANDIDATES:
            # Farther shapes are almost always hidden; keep the nearest few per column.
            k = np.argpartition(d_in, MAX_CANDIDATES - 1, axis=0)[:MAX_CANDIDATES]
            d_in = np.take_along_axis(d_in, k, 0)
            d_out = np.take_along_axis(d_out, k, 0)
            return d_in, d_out, top[k] if top.ndim == 1 else np.take_along_axis(top, k, 0), label[k]
        return d_in, d_out, top[:, None] if top.ndim == 1 else top, label[:, None]

    def _resolve(self, d_in, d_out, top, label):
        """Horizontal distance (H, W) and label of each beam's first return (flat ground)."""
        b = self.beams
        d_obj, lab = _first_shape(b.tan_e[:, None, None], d_in[None], d_out[None], top[None], label[None])
        z_s = self.mount[2]
        with np.errstate(divide="ignore"):
            d_ground = np.where(b.tan_e < 0, -z_s / b.tan_e, np.inf)[:, None]
        ground = d_ground < d_obj
        return np.where(ground, d_ground, d_obj), np.where(ground, C.GROUND, lab).astype(np.uint8)

    def _terrain_scan(self, pose, attitude, actors) -> tuple:
        """Sensor pose (x, y, yaw), ranges (H, W) and labels of a scan from the tilted base."""
        b = self.beams
        rot = rotation(pose[2], attitude.pitch, attitude.roll)
        sx, sy, sz = np.array([pose[0], pose[1], attitude.z]) + rot @ self.mount
        world = self._dirs64 @ rot.T                                # (H, W, 3) in the map
        horiz = np.hypot(world[..., 0], world[..., 1])
        tan = world[..., 2] / horiz
        az = np.arctan2(world[..., 1], world[..., 0])
        step = 2.0 * math.pi / b.columns
        bins = np.rint((pose[2] + b.az0 - az) / step).astype(np.int64) % b.columns
        d_in, d_out, top, label = self._candidates(sx, sy, pose[2], actors, sz)
        # Each beam meets the 2-D candidates of its own azimuth bin, at its own elevation.
        take = lambda arr: np.moveaxis(np.broadcast_to(arr, d_in.shape)[:, bins], 0, 1)  # noqa: E731
        d_obj, lab = _first_shape(tan[:, None, :], take(d_in), take(d_out), take(top), take(label))
        d_ground, slope = self.caster.cast((sx, sy, sz), pose[2] + b.azimuth, bins, az, tan)
        ground = d_ground < d_obj
        steep = np.where(slope > self.max_climb, C.OBSTACLE, C.GROUND)
        label = np.where(ground, steep, lab).astype(np.uint8)
        return (sx, sy, pose[2]), np.where(ground, d_ground, d_obj) / horiz, label

    def scan(self, pose, stamp: float = 0.0, actors=(), attitude=None) -> C.Cloud:
        """A cloud from the robot at true ``pose`` (x, y, yaw); ``actors``: (x, y, r, h);
        ``attitude``: sim.terrain_ride.Attitude of the base on terrain (None: flat)."""
        b, cfg, n = self.beams, self.cfg, self.noise
        if self.caster is None or attitude is None:
            sx, sy, syaw = self.sensor_pose(pose)
            d_h, label = self._resolve(*self._candidates(sx, sy, syaw, actors))
            rng = np.divide(d_h, b.cos_e[:, None])
        else:
            (sx, sy, syaw), rng, label = self._terrain_scan(pose, attitude, actors)
        label[b.body_blocked] = C.SELF          # the body shadows what lies behind it
        rng[b.body_blocked] = np.inf
        flat_r, flat_l = rng.reshape(-1), label.reshape(-1)
        self._add_self_hits(flat_r, flat_l)
        ok = np.flatnonzero((flat_r >= cfg.min_range) & (flat_r <= cfg.max_range) & (flat_l != C.SELF))
        if n.range_noise_sigma > 0:
            flat_r[ok] += n.range_noise_sigma * self.rng.standard_normal(ok.size)
        self._add_dust(flat_r, flat_l)
        valid = (flat_r >= cfg.min_range) & (flat_r <= cfg.max_range)
        valid |= (flat_l == C.SELF) & np.isfinite(flat_r)
        flat_r[~valid] = 0.0
        flat_l[~valid] = C.NONE
        rng = rng.astype(np.float32)
        refl = _REFLECTIVITY[label]
        with np.errstate(divide="ignore"):
            intensity = np.where(rng > 0, refl * 400.0 / np.maximum(rng, 1.0) ** 2, 0.0)
        return C.Cloud(stamp=stamp, xyz=rng[..., None] * b.dirs, range=rng, label=label,
                       intensity=intensity.astype(np.float32), reflectivity=refl,
                       ambient=self.ambient, t=self.t_ns, pose=(sx, sy, syaw))

    def _add_self_hits(self, flat_r, flat_l) -> None:
        """A few body-blocked beams return from just inside the body's surface."""
        beams = self.beams.body_beams
        k = self.rng.binomial(beams.size, self.noise.self_hit_rate) if beams.size else 0
        if k == 0:
            return
        pick = self.rng.choice(beams, size=k, replace=False)
        r_in = self.beams.body_in.reshape(-1)[pick]
        depth = np.minimum(0.05, self.beams.body_out.reshape(-1)[pick] - r_in)
        flat_r[pick] = r_in + self.rng.random(k) * depth
        flat_l[pick] = C.SELF

    def _add_dust(self, flat_r, flat_l) -> None:
        """Spurious returns from dust: random beams, in front of what they would hit."""
        n, cfg = self.noise, self.cfg
        k = self.rng.binomial(flat_r.size, n.dust_rate) if n.dust_rate > 0 else 0
        if k == 0:
            return
        pick = self.rng.choice(flat_r.size, size=k, replace=False)
        pick = pick[flat_l[pick] != C.SELF]   # the body hides what lies beyond it
        far = np.minimum(n.dust_max_range, np.where(np.isfinite(flat_r[pick]) & (flat_r[pick] > 0),
                                                    flat_r[pick], cfg.max_range))
        far = np.maximum(far, cfg.min_range)
        flat_r[pick] = cfg.min_range + self.rng.random(pick.size) * (far - cfg.min_range)
        flat_l[pick] = C.OUTLIER
