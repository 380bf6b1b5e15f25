"""Integration: the sim node, headless against a private roscore, publishes every topic of
docs/architecture.md §5 it owns, executes /cmd_vel, teleports, and writes its report on request and on
shutdown. Every process is ended by the fixtures."""
import math
import os
import subprocess
import threading
import time

import pytest

from sim_helpers import ROOT

rospy = pytest.importorskip("rospy")
from geometry_msgs.msg import Twist  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import PointCloud2  # noqa: E402
from std_msgs.msg import Float32, UInt32  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402
from tf2_msgs.msg import TFMessage  # noqa: E402

from coverage_nav.ros.conversions import pointcloud2_to_array, quaternion_to_yaw  # noqa: E402

TOPICS = {"/clock": Clock, "/odom": Odometry, "/ground_truth/odom": Odometry,
          "/ouster/points": PointCloud2, "/sim/points_labeled": PointCloud2,
          "/sim/collisions": UInt32, "/ground_truth/coverage_percent": Float32,
          "/tf": TFMessage, "/tf_static": TFMessage}


class Inbox:
    """Last message and count per topic, and the TF frame pairs seen."""

    def __init__(self):
        self.last, self.count, self.frames = {}, {}, set()
        self.lock = threading.Lock()
        self.subs = [rospy.Subscriber(t, cls, self._cb, callback_args=t, queue_size=5)
                     for t, cls in TOPICS.items()]

    def _cb(self, msg, topic):
        with self.lock:
            self.last[topic] = msg
            self.count[topic] = self.count.get(topic, 0) + 1
            if isinstance(msg, TFMessage):
                self.frames |= {(t.header.frame_id, t.child_frame_id) for t in msg.transforms}

    def wait(self, cond, timeout=20.0):
        end = time.time() + timeout
        while time.time() < end:
            with self.lock:
                if cond(self):
                    return True
            time.sleep(0.05)
        return False

    def close(self):
        for s in self.subs:
            s.unregister()


def _load_robot(ros):
    """The robot description on /robot, as launch/robot.launch loads it (the sim reads it there)."""
    subprocess.run(["rosparam", "load", os.path.join(ROOT, "config", "robot.yaml"), "/robot"],
                   env=ros.env, check=True)


def _teleport(x, y, yaw):
    from coverage_nav.srv import Teleport        # built by make setup (catkin workspace)
    from geometry_msgs.msg import Pose2D
    rospy.wait_for_service("/sim/teleport", 10)
    return rospy.ServiceProxy("/sim/teleport", Teleport)(pose=Pose2D(x=x, y=y, theta=yaw))


def test_sim_node_publishes_every_topic_drives_teleports_and_reports(ros, tmp_path):
    report = tmp_path / "report"
    env = {"PYTHONPATH": os.path.join(ROOT, "src") + os.pathsep + os.environ.get("PYTHONPATH", "")}
    inbox = Inbox()
    _load_robot(ros)
    proc = ros.spawn(["/usr/bin/python3", os.path.join(ROOT, "scripts", "sim"),
                      "__name:=sim", "_world:=" + os.path.join(ROOT, "maps", "dynamic.world.yaml"),
                      "_rtf:=2.0", "_fake_localization:=true", "_report_dir:=" + str(report)],
                     "sim", env)
    try:
        assert inbox.wait(lambda b: all(b.count.get(t, 0) >= 2 for t in TOPICS
                                        if t not in ("/tf_static", "/sim/collisions"))
                          and "/tf_static" in b.count and "/sim/collisions" in b.count), \
            f"missing: {set(TOPICS) - set(inbox.count)}\n" + ros.log("sim")
        assert {("odom", "base_link"), ("map", "odom"), ("base_link", "os_sensor")} <= inbox.frames

        cloud = inbox.last["/ouster/points"]
        assert (cloud.height, cloud.width, cloud.point_step, cloud.header.frame_id) == (32, 512, 48, "os_sensor")
        assert [f.name for f in cloud.fields] == ["x", "y", "z", "intensity", "t", "reflectivity",
                                                  "ring", "ambient", "range"]
        labeled = pointcloud2_to_array(inbox.last["/sim/points_labeled"])
        assert labeled.shape == (32, 512) and {1, 2} <= set(labeled["label"].ravel().tolist())

        # Drive: commands faster than the watchdog move the robot forward in the map.
        x0 = inbox.last["/ground_truth/odom"].pose.pose.position.x
        pub = rospy.Publisher("/cmd_vel", Twist, queue_size=5)
        for _ in range(30):
            pub.publish(Twist(linear=type(Twist().linear)(x=0.5)))
            time.sleep(0.05)
        assert inbox.wait(lambda b: b.last["/ground_truth/odom"].pose.pose.position.x > x0 + 0.2, 5)
        assert inbox.last["/odom"].twist.twist.linear.x >= 0.0

        res = _teleport(5.0, 8.0, math.pi / 2)
        assert res.success, res.message
        assert inbox.wait(lambda b: abs(b.last["/ground_truth/odom"].pose.pose.position.y - 8.0) < 0.05, 5)
        yaw = quaternion_to_yaw(inbox.last["/ground_truth/odom"].pose.pose.orientation)
        assert yaw == pytest.approx(math.pi / 2, abs=0.05)
        assert not _teleport(-10.0, -10.0, 0.0).success              # into the perimeter wall

        rospy.wait_for_service("/sim/save_report", 5)
        out = rospy.ServiceProxy("/sim/save_report", Trigger)()
        assert out.success and os.path.isfile(os.path.join(out.message, "coverage.png"))
        assert inbox.last["/ground_truth/coverage_percent"].data > 1.0
        clock = inbox.last["/clock"].clock.to_sec()
        assert clock > 1.0
    finally:
        inbox.close()
        ros.stop(proc)
    assert proc.returncode is not None
    for name in ("coverage.png", "trajectory.png", "summary.json"):
        assert os.path.isfile(report / name), ros.log("sim")


def test_sim_node_refuses_a_bad_world_and_exits(ros, tmp_path):
    bad = tmp_path / "bad.world.yaml"
    bad.write_text("map: nothere.yaml\nrobot: {start: [0, 0, 0]}\narea: [[0, 0], [1, 0], [1, 1]]\n")
    _load_robot(ros)
    proc = ros.spawn(["/usr/bin/python3", os.path.join(ROOT, "scripts", "sim"), "__name:=sim_bad",
                      "_world:=" + str(bad)], "sim_bad",
                     {"PYTHONPATH": os.path.join(ROOT, "src") + os.pathsep + os.environ.get("PYTHONPATH", "")})
    assert proc.wait(30) == 1
    assert "field 'map'" in ros.log("sim_bad")


def _rospack_finds_the_package(env) -> bool:
    import subprocess
    try:
        return subprocess.run(["rospack", "find", "coverage_nav"], env=env, capture_output=True,
                              timeout=20).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


def test_sim_launch_starts_headless_with_its_own_master_and_publishes(ros):
    """roslaunch coverage_nav sim.launch (use_sim_time true), on a master of its own so
    that /use_sim_time does not leak into the other tests' master."""
    import subprocess
    from coverage_nav.ros.processes import free_port
    port = free_port()
    env = dict(ros.env, ROS_MASTER_URI=f"http://127.0.0.1:{port}")
    assert _rospack_finds_the_package(env), "coverage_nav is not on ROS_PACKAGE_PATH (source env.sh)"
    ros.spawn(["roslaunch", "-p", str(port), "coverage_nav", "sim.launch", "world:=circuit",
               "rtf:=0", "fake_localization:=true", "map_server:=false"], "sim_launch",
              {"ROS_MASTER_URI": env["ROS_MASTER_URI"]})
    wanted = {"/clock", "/odom", "/ground_truth/odom", "/ouster/points", "/sim/points_labeled",
              "/sim/collisions", "/ground_truth/coverage_percent", "/tf", "/tf_static"}
    topics, end = set(), time.time() + 40
    while time.time() < end and not wanted <= topics:
        out = subprocess.run(["rostopic", "list"], env=env, capture_output=True, text=True, timeout=20)
        topics = set(out.stdout.split())
        time.sleep(0.5)
    assert wanted <= topics, f"missing {wanted - topics}\n" + ros.log("sim_launch")
    out = subprocess.run(["rosparam", "get", "/use_sim_time"], env=env, capture_output=True,
                         text=True, timeout=20)
    assert out.stdout.strip() == "true"
    out = subprocess.run(["rostopic", "echo", "-n", "1", "/sim/collisions"], env=env,
                         capture_output=True, text=True, timeout=30)
    assert "data: 0" in out.stdout, out.stdout + out.stderr


def test_sim_node_on_terrain_publishes_the_tilt_and_the_terrain_figures(ros):
    import json
    from sensor_msgs.msg import Imu
    from std_msgs.msg import String
    env = {"PYTHONPATH": os.path.join(ROOT, "src") + os.pathsep + os.environ.get("PYTHONPATH", "")}
    got, lock = {}, threading.Lock()

    def keep(msg, topic):
        with lock:
            got[topic] = msg
    subs = [rospy.Subscriber("/imu/data", Imu, keep, callback_args="imu", queue_size=5),
            rospy.Subscriber("/sim/terrain", String, keep, callback_args="terrain", queue_size=5)]
    _load_robot(ros)
    proc = ros.spawn(["/usr/bin/python3", os.path.join(ROOT, "scripts", "sim"), "__name:=sim",
                      "_world:=" + os.path.join(ROOT, "maps", "ramp.world.yaml"), "_rtf:=2.0"], "sim", env)
    try:
        assert _teleport(20.0, 8.0, 0.0).success            # halfway up the 9.46 deg ramp, facing up
        climb = math.atan(2.0 / 12.0)

        def level_pitch():
            with lock:
                q = got.get("imu")
                if q is None:
                    return None
                o = q.orientation                     # pitch of a yaw-0 quaternion
                return math.asin(max(-1.0, min(1.0, 2 * (o.w * o.y - o.z * o.x))))
        end = time.time() + 20
        while time.time() < end and (level_pitch() is None or abs(level_pitch() + climb) > 1e-3):
            time.sleep(0.05)
        assert level_pitch() == pytest.approx(-climb, abs=1e-3), ros.log("sim")
        acc = got["imu"].linear_acceleration
        assert acc.x == pytest.approx(9.80665 * math.sin(climb), abs=1e-3)    # gravity, nose up
        end = time.time() + 10
        while time.time() < end and json.loads(got.get("terrain", String("{}")).data or "{}").get(
                "max_tilt_deg", 0.0) < 9.0:
            time.sleep(0.05)
        figures = json.loads(got["terrain"].data)
        assert figures["max_tilt_deg"] == pytest.approx(math.degrees(climb), abs=0.01)
        assert figures["dropoff_crossings"] == 0 and figures["tipped_over"] is None
    finally:
        for s in subs:
            s.unregister()
        ros.stop(proc)
