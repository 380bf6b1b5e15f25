"""Integration: cloud_filter and virtual_boundary (launch/perception.launch) on clouds of the
simulator's lidar, published from the test, scored against the simulator's labels.

Figures asserted (issue 5): obstacle and wall returns kept >= 99 %; ground, self and
spurious points in /points_2d <= 0.5 % of its points, also with the clouds tilted 10 deg
about x and y; /scan equals a reference binning of /points_2d within 1 cm; virtual walls of
a square area at a known pose give the analytic ranges within 1 cm; bad input and missing
TF give no crash and nothing on the bounded topics. Until test/bags/*.bag exist, the clouds
come from coverage_nav.sim's Lidar (the same code the sim node publishes with).
"""
import functools
import json
import math
import os
import subprocess
import threading
import time

import numpy as np
import pytest
import yaml

rospy = pytest.importorskip("rospy")
import tf2_ros  # noqa: E402
from geometry_msgs.msg import Point32, PolygonStamped  # noqa: E402
from sensor_msgs.msg import LaserScan, PointCloud2  # noqa: E402
from tf2_msgs.msg import TFMessage  # noqa: E402

from coverage_nav.ros.conversions import array_to_pointcloud2, make_transform, pointcloud2_to_array  # noqa: E402
from coverage_nav.sim import cloud as C  # noqa: E402
from rosutil import wait_for

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CONFIG = yaml.safe_load(open(os.path.join(ROOT, "config", "cloud_filter.yaml")))
CF = CONFIG["cloud_filter"]
ROBOT_YAML = os.path.join(ROOT, "config", "robot.yaml")
ROBOT = yaml.safe_load(open(ROBOT_YAML))   # the node reads its body box's x/y and range band here
BODY_X = max(abs(p[0]) for p in ROBOT["footprint"])   # m, the footprint's reach along x (0.40)
BODY_Y = max(abs(p[1]) for p in ROBOT["footprint"])   # m, ... along y (0.42)
RANGE_MIN, RANGE_MAX = ROBOT["lidar"]["min_range"], ROBOT["lidar"]["max_range"]
MOUNT_Z = ROBOT["lidar"]["mount"][2]   # m, os_sensor above base_link
KEEP_LABELS = (C.STATIC, C.OBSTACLE, C.ACTOR)
LEAK_LABELS = (C.GROUND, C.SELF, C.OUTLIER)
_static_tf = None



def set_static_tf(*transforms):
    """Replaces the latched /tf_static of the test process by exactly these transforms."""
    global _static_tf
    if _static_tf is None:
        _static_tf = tf2_ros.StaticTransformBroadcaster()
    _static_tf.sendTransform(list(transforms))


class Inbox:
    """Messages of one topic, by header stamp."""

    def __init__(self, topic, cls):
        self.by_stamp, self.lock = {}, threading.Lock()
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=20)

    def _cb(self, msg):
        with self.lock:
            self.by_stamp[msg.header.stamp.to_nsec()] = msg

    def get(self, stamp):
        with self.lock:
            return self.by_stamp.get(stamp.to_nsec())

    def count(self):
        with self.lock:
            return len(self.by_stamp)

    def close(self):
        self.sub.unregister()


@functools.lru_cache(maxsize=1)
def sim_clouds():
    """(records, true height above ground) of a few scans in the 'dynamic' and 'obstacle'
    worlds (boxes, walls, a walking person, dust, self-hits), with the project's configs."""
    from coverage_nav.robot_config import load_robot_config
    from coverage_nav.sim.simulator import Simulator
    from coverage_nav.world import load_world
    robot = load_robot_config()
    out = []
    for name, poses in (("dynamic", [(1.0, 1.0, 0.0), (5.0, 4.0, 1.2), (8.5, 8.0, -2.5)]),
                        ("obstacle", [(2.0, 2.0, 0.6), (7.5, 3.0, 2.0), (3.0, 8.0, -0.8)])):
        world = load_world(os.path.join(ROOT, "maps", f"{name}.world.yaml"), robot.footprint)
        sim = Simulator(world, robot, seed=3)
        for k, pose in enumerate(poses):
            t = 4.0 + k  # the person walks from t = 2 s
            cloud = sim.lidar.scan(pose, t, sim.actor_states(t))
            out.append((cloud.to_records(with_label=True), cloud.xyz[..., 2] + MOUNT_Z))
    return out


@functools.lru_cache(maxsize=2)
def bag_clouds(name, limit=6):
    """(records, true height) of up to `limit` labelled clouds of test/bags/<name>.bag (flat
    worlds: the true height is z in os_sensor + the mount height)."""
    import rosbag
    path = os.path.join(ROOT, "test", "bags", f"{name}.bag")
    assert os.path.exists(path), f"{path} is missing (make bags)"
    out = []
    with rosbag.Bag(path) as bag:
        msgs = [m for _, m, _ in bag.read_messages(topics=["/sim/points_labeled"])]
    for msg in msgs[:: max(1, len(msgs) // limit)][:limit]:
        rec = pointcloud2_to_array(msg)
        out.append((rec, rec["z"].astype(float) + MOUNT_Z))
    assert out, f"{path} holds no /sim/points_labeled"
    return out


def clouds(source):
    return sim_clouds() if source == "sim" else bag_clouds(source)


def tilt(records, deg_x, deg_y):
    """The cloud rotated about the sensor origin (the robot on a slope)."""
    ax, ay = math.radians(deg_x), math.radians(deg_y)
    rx = np.array([[1, 0, 0], [0, math.cos(ax), -math.sin(ax)], [0, math.sin(ax), math.cos(ax)]])
    ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    rec = records.copy()
    xyz = np.stack([rec["x"], rec["y"], rec["z"]], -1) @ (ry @ rx).T
    rec["x"], rec["y"], rec["z"] = xyz[..., 0], xyz[..., 1], xyz[..., 2]
    return rec


def xyz_of(msg):
    a = pointcloud2_to_array(msg).reshape(-1)
    return np.stack([a["x"], a["y"], a["z"]], -1).astype(float)


def score(records, height, obstacles, flat):
    """kept (fraction of obstacle/wall returns in the height band represented in /points_2d)
    and leak (fraction of /points_2d points that came from ground/self/outlier returns)."""
    from scipy.spatial import cKDTree
    rec = records.reshape(-1)
    valid = rec["range"] > 0
    base = np.stack([rec["x"], rec["y"], rec["z"] + MOUNT_Z], -1)[valid].astype(float)
    label, h = rec["label"][valid], height.reshape(-1)[valid]
    # Output points are real input points: find each one's label by position.
    d, idx = cKDTree(base).query(obstacles)
    assert d.max() < 1e-3, "an output point matches no input point"
    d2, j = cKDTree(obstacles[:, :2]).query(flat[:, :2])
    assert d2.max() < 1e-4, "a /points_2d point matches no /points_obstacles point"
    leak = np.isin(label[idx[j]], LEAK_LABELS).mean()
    pad = CF["footprint_padding"]
    in_body = (np.abs(base[:, 0]) <= BODY_X + pad) & (np.abs(base[:, 1]) <= BODY_Y + pad)
    wanted = np.isin(label, KEEP_LABELS) & ~in_body & (h >= CF["min_obstacle_height"] + 0.05) & \
        (h <= CF["max_obstacle_height"] - 0.05)
    reach = CF["voxel_size"] * math.sqrt(2) + 1e-3
    dk, _ = cKDTree(flat[:, :2]).query(base[wanted, :2])
    return float((dk <= reach).mean()), float(leak), int(wanted.sum())


def reference_scan(flat, n):
    """The binning of /points_2d (/scan's bound): each return in the beam nearest its bearing
    (beam i at angle_min + i * increment; the full circle wraps), computed here with the
    configured geometry (the message's float32 angles would shift bin edges by 1e-7 rad)."""
    a0, inc = CF["angle_min"], CF["angle_increment"]
    ref = np.full(n, np.inf)
    r = np.hypot(flat[:, 0], flat[:, 1])
    a = np.arctan2(flat[:, 1], flat[:, 0])
    b = np.round((a - a0) / inc).astype(int) % n
    ok = (r >= RANGE_MIN) & (r <= RANGE_MAX)
    np.minimum.at(ref, b[ok], r[ok])
    return ref


def launch_perception(ros, name, **args):
    cmd = ["roslaunch", "coverage_nav", "perception.launch"] + [f"{k}:={v}" for k, v in args.items()]
    return ros.spawn(cmd, name, extra_env={"ROSCONSOLE_STDOUT_LINE_BUFFERED": "1"})


def publish_until(pub, msg, inbox, timeout=15.0):
    """Publishes msg, re-stamped now each time (re-sending while the nodes connect), until
    inbox has an answer of that stamp, which stays in msg.header.stamp."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        msg.header.stamp = rospy.Time.now()
        pub.publish(msg)
        if wait_for(lambda: inbox.get(msg.header.stamp) is not None, 0.5):
            return inbox.get(msg.header.stamp)
    return None


def run_filter(pub, inboxes, clouds_, tilt_deg):
    """Publishes each cloud (tilted) and scores the answers: (kept per cloud, leak fraction,
    /points_2d points); also checks /scan against the reference binning."""
    kept, leaked, n_flat = [], 0.0, 0
    for records, height in clouds_:
        rec = tilt(records, tilt_deg, tilt_deg) if tilt_deg else records
        msg = array_to_pointcloud2(rec, rospy.Time.now(), "os_sensor")
        assert publish_until(pub, msg, inboxes["/points_obstacles"])
        assert wait_for(lambda: inboxes["/scan"].get(msg.header.stamp) and
                        inboxes["/scan_cells"].get(msg.header.stamp) and
                        inboxes["/points_2d"].get(msg.header.stamp))
        obstacles = xyz_of(inboxes["/points_obstacles"].get(msg.header.stamp))
        flat = xyz_of(inboxes["/points_2d"].get(msg.header.stamp))
        scan = inboxes["/scan"].get(msg.header.stamp)
        assert scan.header.frame_id == "base_link" and np.all(flat[:, 2] == 0.0)
        k, lk, _ = score(rec, height, obstacles, flat)
        kept.append(k)
        leaked += lk * len(flat)
        n_flat += len(flat)
        ranges = np.asarray(scan.ranges)
        assert len(ranges) == 360
        # /scan is binned from the band's returns before the voxel grid: every bin that
        # /points_2d fills is filled, never farther; mostly the same return (a 5 cm cell keeps
        # its nearest point, which may lie in the next bin: then this one's may be a far
        # return behind the near one, metres on; that bin read wrongly "far" before).
        ref = reference_scan(flat, len(ranges))
        fin = np.isfinite(ref)
        assert fin.sum() > 100 and np.all(np.isfinite(ranges[fin]))
        gap = ref[fin] - ranges[fin]
        assert gap.min() >= -1e-3 and np.median(gap) <= 0.01 and np.mean(gap <= 0.1) >= 0.9, \
            (gap.min(), np.median(gap), np.mean(gap <= 0.1))
        # /scan_cells (the localizer's) is /points_2d binned, as pointcloud_to_laserscan would.
        cells = np.asarray(inboxes["/scan_cells"].get(msg.header.stamp).ranges)
        assert np.array_equal(np.isinf(cells), np.isinf(ref))
        assert np.abs(cells[fin] - ref[fin]).max() <= 0.01
    return kept, leaked / n_flat, n_flat


@pytest.mark.parametrize("source", ["sim", "simple", "circuit"])
def test_cloud_filter_keeps_obstacles_and_drops_ground_self_and_dust(ros, source):
    """Flat, then tilted by 10 deg about x and y (a slope, or the robot pitching)."""
    clouds_ = clouds(source)
    set_static_tf(make_transform(rospy.Time(0), "base_link", "os_sensor", 0.0, 0.0, 0.0, MOUNT_Z))
    inboxes = {t: Inbox(t, c) for t, c in (("/points_obstacles", PointCloud2), ("/points_2d", PointCloud2),
                                            ("/scan", LaserScan), ("/scan_cells", LaserScan))}
    stage = Inbox("/cloud_filter/debug/obstacles", PointCloud2)   # debug: each stage's cloud
    pub = rospy.Publisher("/ouster/points", PointCloud2, queue_size=5)
    proc = launch_perception(ros, f"perception_filter_{source}", virtual_boundary="false", debug="true")
    try:
        for tilt_deg in (0.0, 10.0):
            kept, leak, n_flat = run_filter(pub, inboxes, clouds_, tilt_deg)
            print(f"{source}, tilt {tilt_deg} deg: kept min {min(kept):.4f} mean {np.mean(kept):.4f}, "
                  f"leak {leak:.5f} of {n_flat} points")
            # the figure is over the clouds; no single cloud may fall far below it
            assert np.mean(kept) >= 0.99 and min(kept) >= 0.985, (tilt_deg, kept)
            assert leak <= 0.005, (tilt_deg, leak, n_flat)
        assert stage.count() > 0
        assert proc.poll() is None, ros.log(proc.cn_name)
    finally:
        for box in list(inboxes.values()) + [stage]:
            box.close()
        pub.unregister()


def test_cloud_filter_survives_bad_input(ros):
    set_static_tf(make_transform(rospy.Time(0), "base_link", "os_sensor", 0.0, 0.0, 0.0, MOUNT_Z))
    out = Inbox("/points_2d", PointCloud2)
    pub = rospy.Publisher("/ouster/points", PointCloud2, queue_size=10)
    proc = launch_perception(ros, "perception_bad", virtual_boundary="false")
    try:
        records, _ = sim_clouds()[0]
        good = lambda: array_to_pointcloud2(records, rospy.Time.now(), "os_sensor")  # noqa: E731
        assert publish_until(pub, good(), out), ros.log(proc.cn_name)
        nan = records.copy()
        nan["x"][::3] = np.nan
        no_z = np.zeros(10, dtype=[("x", "<f4"), ("y", "<f4")])
        bad = [array_to_pointcloud2(nan, rospy.Time.now(), "os_sensor"),            # NaNs: filtered
               array_to_pointcloud2(records[:0], rospy.Time.now(), "os_sensor"),    # empty
               array_to_pointcloud2(no_z, rospy.Time.now(), "os_sensor"),           # missing field
               array_to_pointcloud2(records, rospy.Time.now(), "nowhere"),          # unknown frame
               array_to_pointcloud2(records, rospy.Time.now() - rospy.Duration(30), "os_sensor")]  # old
        for msg in bad:
            pub.publish(msg)
            time.sleep(0.3)   # the node's queue is short, as a lidar's should be
        time.sleep(1.0)
        assert proc.poll() is None, ros.log(proc.cn_name)
        assert out.get(bad[2].header.stamp) is None and out.get(bad[3].header.stamp) is None
        assert out.get(bad[4].header.stamp) is None
        words = ("lacks FLOAT32 fields", "nowhere", "old")
        assert wait_for(lambda: all(w in ros.log(proc.cn_name) for w in words), 20.0), \
            ros.log(proc.cn_name)
        assert publish_until(pub, good(), out), ros.log(proc.cn_name)   # still working
    finally:
        out.close()
        pub.unregister()


def test_cloud_filter_publishes_nothing_for_a_blind_cloud(ros):
    """All-NaN, all-too-near and empty clouds (0x0, 1x0, 0xW points): binned, each was a /scan
    of +inf that cleared every costmap ray. Nothing comes out for them (the scan goes
    stale and the robot stops), and the error names the topic and the cause, once a second."""
    set_static_tf(make_transform(rospy.Time(0), "base_link", "os_sensor", 0.0, 0.0, 0.0, MOUNT_Z))
    outputs = {t: Inbox(t, c) for t, c in (("/scan", LaserScan), ("/scan_cells", LaserScan),
                                           ("/points_2d", PointCloud2), ("/points_obstacles", PointCloud2))}
    pub = rospy.Publisher("/ouster/points", PointCloud2, queue_size=10)
    proc = launch_perception(ros, "perception_blind", virtual_boundary="false")
    try:
        records, _ = sim_clouds()[0]
        assert records.ndim == 2, "an organized cloud"
        good = lambda: array_to_pointcloud2(records, rospy.Time.now(), "os_sensor")  # noqa: E731
        assert publish_until(pub, good(), outputs["/scan"]), ros.log(proc.cn_name)
        nan, near = records.copy(), records.copy()
        for f in ("x", "y", "z"):
            nan[f] = np.nan
        near["x"], near["y"], near["z"], near["range"] = 0.05, 0.0, 0.0, 50   # a covered lidar (range in mm)
        n = records.size
        # (cloud, cause logged); each kind five times in 0.5 s, the kinds 1.2 s apart: the
        # error is throttled to one a second, so each kind is logged exactly once.
        kinds = [(nan, f"no finite return in {n} points"), (near, f"none of {n} finite returns within"),
                 (records[:0, :0], "empty cloud (0 x 0 points)"), (records[:1, :0], "empty cloud (0 x 1 points)"),
                 (records[:0], f"empty cloud ({records.shape[1]} x 0 points)")]
        stamps = []
        for rec, _ in kinds:
            for _ in range(5):
                msg = array_to_pointcloud2(rec, rospy.Time.now(), "os_sensor")
                stamps.append(msg.header.stamp)
                pub.publish(msg)
                time.sleep(0.1)
            time.sleep(0.7)
        assert proc.poll() is None, ros.log(proc.cn_name)
        for topic, box in outputs.items():
            assert not [t for t in stamps if box.get(t) is not None], f"{topic} answered a blind cloud"
        log = ros.log(proc.cn_name)
        for _, cause in kinds:
            assert log.count(f"blind sensor on /ouster/points: {cause}") == 1, (cause, log)
        assert publish_until(pub, good(), outputs["/scan"]), ros.log(proc.cn_name)   # sees again
    finally:
        for box in outputs.values():
            box.close()
        pub.unregister()


def spawn_boundary(ros, name):
    # Line-buffered stdout: the test reads the node's ROS_INFO lines while it runs.
    return ros.spawn(["rosrun", "coverage_nav", "virtual_boundary", "__name:=virtual_boundary"], name,
                     extra_env={"ROSCONSOLE_STDOUT_LINE_BUFFERED": "1"})


def square_area(h, frame="map"):
    msg = PolygonStamped()
    msg.header.frame_id = frame
    msg.polygon.points = [Point32(x=x, y=y) for x, y in ((-h, -h), (h, -h), (h, h), (-h, h))]
    return msg


def inside_distance(h, x, y, phi):
    c, s = math.cos(phi), math.sin(phi)
    t = [((h if c > 0 else -h) - x) / c] if abs(c) > 1e-12 else []
    t += [((h if s > 0 else -h) - y) / s] if abs(s) > 1e-12 else []
    return min(t)


def make_scan(stamp, n=360):
    msg = LaserScan()
    msg.header.stamp, msg.header.frame_id = stamp, "base_link"
    msg.angle_min, msg.angle_increment = -math.pi, 2 * math.pi / n
    msg.angle_max = msg.angle_min + (n - 1) * msg.angle_increment
    msg.range_min, msg.range_max = 0.3, 35.0
    msg.ranges = [math.inf] * n
    return msg


def test_virtual_boundary_walls_of_a_square_area(ros):
    pose = (1.0, 2.0, 0.3)
    set_static_tf(make_transform(rospy.Time(0), "map", "base_link", *pose))
    bounded = Inbox("/scan_bounded", LaserScan)
    cloud_out = Inbox("/points_2d_bounded", PointCloud2)
    scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=5)
    cloud_pub = rospy.Publisher("/points_2d", PointCloud2, queue_size=5)
    area_pub = rospy.Publisher("/coverage_area", PolygonStamped, queue_size=1, latch=True)
    proc = spawn_boundary(ros, "vb_square")
    try:
        first = make_scan(rospy.Time.now())
        got = publish_until(scan_pub, first, bounded)   # no area yet: passes through
        assert got is not None and all(math.isinf(r) for r in got.ranges), ros.log("vb_square")
        area_pub.publish(square_area(5.0))
        assert wait_for(lambda: "4 vertices" in ros.log("vb_square")), ros.log("vb_square")
        bow = PolygonStamped()
        bow.header.frame_id = "map"
        bow.polygon.points = [Point32(x=x, y=y) for x, y in ((0, 0), (4, 3), (4, 0), (0, 1))]
        area_pub.publish(bow)   # refused: the square stays
        assert wait_for(lambda: "refused" in ros.log("vb_square")), ros.log("vb_square")
        scan = make_scan(rospy.Time.now())
        got = publish_until(scan_pub, scan, bounded)
        assert got is not None
        phis = pose[2] + scan.angle_min + np.arange(len(scan.ranges)) * scan.angle_increment
        # The walls lie wall_offset (the node's default, as config/cloud_filter.yaml; 0) beyond
        # the edge along each beam.
        offset = CONFIG["virtual_boundary"]["wall_offset"]
        expect = np.array([inside_distance(5.0, pose[0], pose[1], p) for p in phis]) + offset
        assert np.abs(np.asarray(got.ranges) - expect).max() <= 0.01
        flat = array_to_pointcloud2(np.zeros(1, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4")]),
                                    rospy.Time.now(), "base_link")
        msg = publish_until(cloud_pub, flat, cloud_out)
        pts = xyz_of(msg)
        c, s = math.cos(pose[2]), math.sin(pose[2])
        mx, my = pose[0] + c * pts[:, 0] - s * pts[:, 1], pose[1] + s * pts[:, 0] + c * pts[:, 1]
        on_edge = np.abs(np.maximum(np.abs(mx), np.abs(my)) - 5.0) <= 0.01
        assert on_edge.sum() >= 700 and (~on_edge).sum() <= 1   # plus the one measured point
        assert proc.poll() is None
    finally:
        for x in (bounded, cloud_out):
            x.close()
        for p in (scan_pub, cloud_pub, area_pub):
            p.unregister()


def _scans_give_no_bounded_scan(ros, proc, scan_pub, bounded, warning):
    """Ten scans in: nothing on /scan_bounded, the node alive and saying ``warning``."""
    for _ in range(10):
        scan_pub.publish(make_scan(rospy.Time.now()))
        time.sleep(0.1)
    time.sleep(0.5)
    assert bounded.count() == 0
    assert proc.poll() is None
    assert wait_for(lambda: warning in ros.log(proc.cn_name), 20.0), ros.log(proc.cn_name)


def test_virtual_boundary_publishes_nothing_without_tf_or_with_a_stale_one(ros):
    set_static_tf(make_transform(rospy.Time(0), "base_link", "os_sensor", 0.0, 0.0, 0.0, MOUNT_Z))
    bounded = Inbox("/scan_bounded", LaserScan)
    scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=5)
    area_pub = rospy.Publisher("/coverage_area", PolygonStamped, queue_size=1, latch=True)
    area_pub.publish(square_area(5.0))
    proc = spawn_boundary(ros, "vb_notf")
    try:
        assert wait_for(lambda: "4 vertices" in ros.log("vb_notf")), ros.log("vb_notf")
        assert wait_for(lambda: scan_pub.get_num_connections() > 0)
        _scans_give_no_bounded_scan(ros, proc, scan_pub, bounded, "no TF")
        # A stale TF (5 s older than the scans) is no better than none.
        tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=5)
        assert wait_for(lambda: tf_pub.get_num_connections() > 0)
        old = rospy.Time.now() - rospy.Duration(5.0)
        tf_pub.publish(TFMessage([make_transform(old, "map", "base_link", 1.0, 2.0, 0.3)]))
        time.sleep(0.3)
        _scans_give_no_bounded_scan(ros, proc, scan_pub, bounded, "off the input's stamp")
        tf_pub.unregister()
    finally:
        bounded.close()
        scan_pub.unregister()
        area_pub.unregister()


@pytest.mark.parametrize("node", ["cloud_filter", "virtual_boundary"])
def test_config_yaml_equals_the_compiled_defaults(node):
    out = subprocess.run(["rosrun", "coverage_nav", node, "--print-defaults"], capture_output=True,
                         text=True, timeout=30)
    assert out.returncode == 0, out.stderr
    compiled = yaml.safe_load(out.stdout)
    assert set(compiled) == set(CONFIG[node])
    for key, value in compiled.items():
        assert CONFIG[node][key] == pytest.approx(value, rel=1e-6), key


def test_bench_cloud_filter_prints_its_figures_within_reach_of_the_targets():
    out = subprocess.run([os.path.join(ROOT, "scripts", "bench_cloud_filter"), "--json", "--iterations", "20"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    figures = json.loads(out.stdout.strip().splitlines()[-1])
    # Targets 3 / 10 / 0.5 ms; 3x headroom here, as test machines are shared and loaded.
    for key, target in (("filter_ms_32x512", 3.0), ("filter_ms_64x1024", 10.0), ("boundary_ms", 0.5)):
        assert 0.0 < figures[key] <= 3 * target, figures


def test_body_box_takes_the_robot_description_and_spans_the_body_in_z():
    from coverage_nav.robot_config import load_robot_config
    robot = load_robot_config()
    # x/y, the range band and the scan period are read from /robot, never restated here.
    assert not set(CF) & {"body_min_x", "body_max_x", "body_min_y", "body_max_y", "min_range",
                          "max_range", "range_min", "range_max", "scan_time"}
    assert CF["body_max_z"] > robot.lidar.mount[2] > robot.body_height and CF["body_min_z"] < 0.0


@pytest.mark.parametrize("node,param", [("cloud_filter", "_voxel_size:=-1.0"), ("cloud_filter", "_angle_increment:=0.0"),
                                        ("cloud_filter", "_drop_min_depth:=0.0"),
                                        ("virtual_boundary", "_virtual_point_spacing:=0.0")])
def test_nodes_refuse_unusable_parameters_with_a_message(ros, node, param):
    key = param.split(":=")[0].lstrip("_")
    name = f"{node}_bad_{key}"   # private parameters outlive the node on the master: one name each
    subprocess.run(["rosparam", "load", ROBOT_YAML, "/robot"], env=ros.env, check=True)
    proc = ros.spawn(["rosrun", "coverage_nav", node, f"__name:={name}", param], name)
    assert proc.wait(60) == 1
    assert key in ros.log(name), ros.log(name)
