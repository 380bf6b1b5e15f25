"""Bags for the localizer's replay tests: synthesised ones, and replay + scoring helpers.

`synthesize_bag` writes what the recorded bags hold (/scan in base_link, /odom, /tf
odom->base_link, /ground_truth/odom in map) for a loop round a world's area: the truth
follows a pure-pursuit drive with turns in place, the odometry drifts with the biases and
random walks of config/sim.yaml, and scans are ray-cast on the truth map. It stands in until
test/bags/*.bag are recorded from the simulator, and adds a kidnap the simulator's bags
cannot have.
"""
from __future__ import annotations

import math

import numpy as np

from coverage_nav.scripted_route import PurePursuit, loop
from coverage_nav.sim.settings import load_sim_config
from coverage_nav.world import load_world

DT = 0.02          # s, truth / odometry / TF step (50 Hz)
SCAN_EVERY = 5     # 10 Hz scans
BEAMS = 512
RANGE_MIN, RANGE_MAX = 0.3, 35.0


MARCH = 96         # samples per step of the ray march (1.6 m at 0.05 m / 3)


def raycast(occupied: np.ndarray, res: float, origin, pose, beams=BEAMS) -> np.ndarray:
    """Ranges (m) of `beams` rays over 360 deg from pose; RANGE_MAX + 1 where nothing is hit.

    The rays march in steps of MARCH samples and a ray stops at its first hit: the same
    samples and the same first hit as testing every sample of every ray at once, but most
    rays end within a few metres, so a bag is written in a fraction of the time."""
    h, w = occupied.shape
    reach = min(RANGE_MAX, math.hypot(w, h) * res)
    r = np.arange(RANGE_MIN, reach, res / 3.0)
    a = pose[2] - math.pi + np.arange(beams) * (2 * math.pi / beams)
    cos, sin = np.cos(a), np.sin(a)
    ranges = np.full(beams, RANGE_MAX + 1.0)
    live = np.arange(beams)
    for first in range(0, len(r), MARCH):
        step = r[first:first + MARCH]
        hit = _hits(occupied, res, origin, pose[0] + np.outer(cos[live], step),
                    pose[1] + np.outer(sin[live], step))
        ended = hit.any(axis=1)
        ranges[live[ended]] = step[np.argmax(hit[ended], axis=1)]
        live = live[~ended]
        if not len(live):
            break
    return ranges


def _hits(occupied: np.ndarray, res: float, origin, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Whether each sample (x, y) lies in an occupied cell; False off the map."""
    h, w = occupied.shape
    ix = np.floor((xs - origin[0]) / res).astype(int)
    iy = np.floor((ys - origin[1]) / res).astype(int)
    inside = (ix >= 0) & (iy >= 0) & (ix < w) & (iy < h)
    hit = np.zeros_like(inside)
    hit[inside] = occupied[iy[inside], ix[inside]]
    return hit


class DriftingOdometry:
    """Wheel odometry of a skid-steer base: scale and yaw biases plus random walks."""

    def __init__(self, noise, rng):
        self.n, self.rng = noise, rng
        self.pose = np.zeros(3)

    def step(self, ds: float, dyaw: float) -> None:
        n = self.n
        ds_o = ds * (1 + n.scale_error) + n.trans_noise * math.sqrt(abs(ds)) * self.rng.normal()
        dyaw_o = (dyaw * (1 + n.yaw_scale_error) + n.yaw_drift_per_m * abs(ds)
                  + n.yaw_noise * math.sqrt(abs(dyaw)) * self.rng.normal())
        x, y, t = self.pose
        self.pose = np.array([x + ds_o * math.cos(t + dyaw_o / 2), y + ds_o * math.sin(t + dyaw_o / 2),
                              math.atan2(math.sin(t + dyaw_o), math.cos(t + dyaw_o))])


def _quat(yaw):
    from geometry_msgs.msg import Quaternion
    return Quaternion(0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def _messages(stamp, truth, odom, twist, scan_ranges):
    """(topic, msg) pairs of one step."""
    from geometry_msgs.msg import TransformStamped
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import LaserScan
    from tf2_msgs.msg import TFMessage
    out = []
    for topic, frame, child, p in (("/odom", "odom", "base_link", odom),
                                   ("/ground_truth/odom", "map", "base_link", truth)):
        m = Odometry()
        m.header.stamp, m.header.frame_id, m.child_frame_id = stamp, frame, child
        m.pose.pose.position.x, m.pose.pose.position.y = p[0], p[1]
        m.pose.pose.orientation = _quat(p[2])
        m.twist.twist.linear.x, m.twist.twist.angular.z = twist
        out.append((topic, m))
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, "odom", "base_link"
    t.transform.translation.x, t.transform.translation.y = odom[0], odom[1]
    t.transform.rotation = _quat(odom[2])
    out.append(("/tf", TFMessage([t])))
    if scan_ranges is not None:
        s = LaserScan()
        s.header.stamp, s.header.frame_id = stamp, "base_link"
        s.angle_min, s.angle_increment = -math.pi, 2 * math.pi / BEAMS
        s.angle_max = s.angle_min + (BEAMS - 1) * s.angle_increment
        s.scan_time, s.range_min, s.range_max = 0.1, RANGE_MIN, RANGE_MAX
        s.ranges = scan_ranges.astype(np.float32).tolist()
        out.append(("/scan", s))
    return out


def synthesize_bag(world_path: str, out: str, laps: int = 1, seed: int = 0,
                   kidnap_at: float | None = None, kidnap_to=None, max_time: float = 200.0):
    """Writes a bag of one drive round the world's area; returns the world.

    kidnap_at / kidnap_to: at that sim time the truth jumps to (x, y, yaw); odometry does
    not see it (as /sim/teleport does to the robot)."""
    import rosbag
    import rospy
    world = load_world(world_path)
    noise = load_sim_config().odometry
    rng = np.random.default_rng(seed)
    occ = world.truth_map.data >= 65
    res, origin = world.truth_map.resolution, world.truth_map.origin
    sigma = load_sim_config().lidar.range_noise_sigma
    route = PurePursuit(loop(world.area, 1.0, laps))
    truth = np.array(world.start, float)
    odom = DriftingOdometry(noise, rng)
    t0 = 1.0
    with rosbag.Bag(out, "w") as bag:
        for k in range(int(max_time / DT)):
            if route.done:
                break
            t = t0 + k * DT
            if kidnap_at is not None and abs(t - t0 - kidnap_at) < DT / 2:
                truth = np.array(kidnap_to, float)
                # Drive on along the loop from the waypoint nearest the new place.
                near = np.argmin(np.hypot(*(route.waypoints - truth[:2]).T))
                route.index = max(route.index, int(near) + 1)
            v, w = route.command(*truth)
            ds, dyaw = v * DT, w * DT
            truth = truth + [ds * math.cos(truth[2] + dyaw / 2), ds * math.sin(truth[2] + dyaw / 2), dyaw]
            truth[2] = math.atan2(math.sin(truth[2]), math.cos(truth[2]))
            odom.step(ds, dyaw)
            ranges = None
            if k % SCAN_EVERY == 0:
                ranges = raycast(occ, res, origin, truth)
                ranges = np.where(ranges <= RANGE_MAX, ranges + rng.normal(0, sigma, ranges.shape), ranges)
            stamp = rospy.Time.from_sec(t)
            for topic, msg in _messages(stamp, truth, odom.pose, (v, w), ranges):
                bag.write(topic, msg, stamp)
    return world


def read_bag_series(path: str):
    """(ground truth, odometry) arrays of rows (t, x, y, yaw) from a bag."""
    import rosbag
    series = {"/ground_truth/odom": [], "/odom": []}
    with rosbag.Bag(path) as bag:
        for topic, msg, _ in bag.read_messages(topics=list(series)):
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            series[topic].append((msg.header.stamp.to_sec(), p.x, p.y, yaw_of(q)))
    return np.array(series["/ground_truth/odom"]), np.array(series["/odom"])


def yaw_of(q) -> float:
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def errors_against_truth(poses: np.ndarray, truth: np.ndarray):
    """Position (m) and |yaw| (rad) errors of rows (t, x, y, yaw) against the truth,
    interpolated at the poses' stamps."""
    t = poses[:, 0]
    gx = np.interp(t, truth[:, 0], truth[:, 1])
    gy = np.interp(t, truth[:, 0], truth[:, 2])
    gyaw = truth[:, 3][np.clip(np.searchsorted(truth[:, 0], t), 0, len(truth) - 1)]
    return np.hypot(poses[:, 1] - gx, poses[:, 2] - gy), np.abs(wrap(poses[:, 3] - gyaw))


def odometry_end_error(truth: np.ndarray, odom: np.ndarray) -> float:
    """Position error at the end of the drive of odometry anchored at the true start."""
    x0, y0, a0 = truth[0, 1:]
    ox, oy, oa = odom[0, 1:]
    # Anchor: truth_start * inverse(odom_start) maps odometry into the map frame.
    c, s = math.cos(a0 - oa), math.sin(a0 - oa)
    ex, ey = odom[-1, 1] - ox, odom[-1, 2] - oy
    x = x0 + c * ex - s * ey
    y = y0 + s * ex + c * ey
    return float(math.hypot(x - truth[-1, 1], y - truth[-1, 2]))
