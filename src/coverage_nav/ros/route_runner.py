"""Drive a scripted route in the live simulator, optionally recording a bag.

Used by ``scripts/record_bag`` (regression bags for the filter and the localizer) and by
``scripts/run_demo``. The caller starts the stack; this module only talks ROS:
  - follows the route with PurePursuit on /ground_truth/odom, publishing /cmd_vel;
  - writes the chosen topics to a bag (clouds thinned to one in ``cloud_every``).
"""
from __future__ import annotations

import math
import sys
import threading
import time

import rosbag
import rospy
from geometry_msgs.msg import Twist, Vector3
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan, PointCloud2
from std_msgs.msg import Float32, UInt32
from tf2_msgs.msg import TFMessage

from coverage_nav.ros.grid_msgs import quaternion_to_yaw
from coverage_nav.scripted_route import PurePursuit

# topic -> type of everything a recording may hold
RECORDABLE = {
    "/tf": TFMessage, "/tf_static": TFMessage, "/odom": Odometry,
    "/ground_truth/odom": Odometry, "/scan": LaserScan,
    "/sim/points_labeled": PointCloud2, "/ouster/points": PointCloud2,
}
CLOUD_TOPICS = ("/sim/points_labeled", "/ouster/points")


class BagRecorder:
    """Writes messages of the given topics to a bag; thins cloud topics."""

    def __init__(self, path: str, topics, cloud_every: int = 10, compression: str = "bz2"):
        unknown = set(topics) - set(RECORDABLE)
        if unknown:
            raise ValueError(f"cannot record {sorted(unknown)}; choose from {sorted(RECORDABLE)}")
        self.bag = rosbag.Bag(path, "w", compression=compression)
        self.lock = threading.Lock()
        self.counts = {t: 0 for t in topics}
        self.cloud_every = max(1, int(cloud_every))
        self.subs = [rospy.Subscriber(t, RECORDABLE[t], self._write, callback_args=t,
                                      queue_size=50) for t in topics]

    def _write(self, msg, topic):
        n = self.counts[topic]
        self.counts[topic] = n + 1
        if topic in CLOUD_TOPICS and n % self.cloud_every:
            return
        stamp = rospy.Time.now()
        if hasattr(msg, "header") and not msg.header.stamp.is_zero():
            stamp = msg.header.stamp
        elif topic in ("/tf", "/tf_static") and msg.transforms:
            stamp = msg.transforms[0].header.stamp
        with self.lock:
            if self.bag is not None:
                self.bag.write(topic, msg, stamp)

    def close(self):
        for s in self.subs:
            s.unregister()
        with self.lock:
            self.bag.close()
            self.bag = None


class RouteDriver:
    """Follows waypoints on the ground-truth pose; reports sim time and coverage."""

    def __init__(self, waypoints, max_v: float, max_w: float, rate_hz: float = 20.0):
        self.follower = PurePursuit(waypoints, max_v=max_v, max_w=max_w)
        self.pose = None
        self.coverage = float("nan")
        self.collisions = 0
        self.rate_hz = rate_hz
        self.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        self.subs = [rospy.Subscriber("/ground_truth/odom", Odometry, self._on_pose, queue_size=1),
                     rospy.Subscriber("/ground_truth/coverage_percent", Float32, self._on_cov),
                     rospy.Subscriber("/sim/collisions", UInt32, self._on_collisions)]

    def _on_pose(self, msg):
        p = msg.pose.pose
        self.pose = (p.position.x, p.position.y, quaternion_to_yaw(p.orientation))

    def _on_cov(self, msg):
        self.coverage = float(msg.data)

    def _on_collisions(self, msg):
        self.collisions = int(msg.data)

    def wait_ready(self, timeout: float = 60.0) -> None:
        """Wait (wall time: the sim clock may not run yet) for the first pose."""
        end = time.time() + timeout
        while self.pose is None and time.time() < end and not rospy.is_shutdown():
            time.sleep(0.05)
        if self.pose is None:
            raise RuntimeError(f"no /ground_truth/odom from the simulator within {timeout:.0f} s")

    def drive(self, timeout_sim: float, progress=None, stall_s: float | None = None) -> dict:
        """Drive to the end of the route (or ``timeout_sim`` s of sim time, or ``stall_s`` s
        of sim time without reaching the next waypoint: a route through an obstacle)."""
        rate = rospy.Rate(self.rate_hz)
        t0 = rospy.get_rostime().to_sec()
        total = len(self.follower.waypoints)
        next_report = 0.0
        last_index, last_progress = self.follower.index, 0.0
        while not self.follower.done and not rospy.is_shutdown():
            elapsed = rospy.get_rostime().to_sec() - t0
            if self.follower.index != last_index:
                last_index, last_progress = self.follower.index, elapsed
            if elapsed > timeout_sim or (stall_s is not None and elapsed - last_progress > stall_s):
                break
            v, w = self.follower.command(*self.pose)
            self.cmd.publish(Twist(linear=Vector3(x=v), angular=Vector3(z=w)))
            if progress and elapsed >= next_report:
                progress(self.follower.index, total, elapsed, self.coverage)
                next_report = elapsed + 2.0
            rate.sleep()
        self.cmd.publish(Twist())
        return {"sim_time_s": rospy.get_rostime().to_sec() - t0,
                "waypoints_reached": self.follower.index, "waypoints": total,
                "route_completed": self.follower.done,
                "true_coverage_percent": self.coverage, "collisions": self.collisions}

    def close(self):
        for s in self.subs:
            s.unregister()


def route_length(waypoints) -> float:
    return float(sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(waypoints[:-1], waypoints[1:])))


def start_sim(ros, world_path: str, rtf: float, lidar: str, perception: bool,
              fake_localization: bool = False, map_server: bool = True) -> None:
    """Start the simulator and optionally the cloud filter on ``ros`` (a RosProcesses);
    sets /use_sim_time first so every node starts on the sim clock. Recordings leave
    fake_localization off: a map->odom in the bag would fight the localizer's on replay.
    ``map_server`` False: no world map on /map (a SLAM node publishes its own)."""
    rospy.set_param("/use_sim_time", True)
    ros.spawn(["roslaunch", "coverage_nav", "sim.launch", f"world:={world_path}",
               f"rtf:={rtf}", f"fake_localization:={str(fake_localization).lower()}",
               f"lidar:={lidar}", f"map_server:={str(map_server).lower()}"], "sim")
    if perception:
        ros.spawn(["roslaunch", "coverage_nav", "perception.launch"], "perception")


def print_progress(index: int, total: int, elapsed: float, coverage: float) -> None:
    """One-line progress display for route drives."""
    end = "\n" if not sys.stdout.isatty() else ""
    sys.stdout.write(f"\r  waypoint {index}/{total}  sim {elapsed:6.1f} s  coverage {coverage:5.1f}%{end}")
    sys.stdout.flush()
