"""mission.bag: a mission recorded by rosbag's own recorder (the C++ `rosbag record` that
Debian's python3-rosbag / librosbag ship), so that `rosbag play --clock mission.bag` beside
rviz/coverage.rviz shows the mission, and scripts/rescore_bag can re-score it.

The recorder runs as a child of the coordinator, one per mission, in the coordinator's
process group: a SIGINT to the coordinator's group (roslaunch's shutdown, Ctrl-C) reaches it
too, and it closes the bag cleanly whatever happens to the mission.
"""
from __future__ import annotations

import os
import signal
import subprocess
import time

import rosgraph
import roslib.packages
import rospy

# What a replay needs: the TF tree (map -> odom -> base_link -> os_sensor), the 2-D sensor
# data (the 3-D cloud is left out: ~1 MB a scan), the map, the plans, the coverage grid,
# the coordinator's markers, the localizer's estimate, and what rescore_bag scores.
# Relative names are the robot's (the coordinator's namespace); TF is global in ROS.
MISSION_TOPICS = (
    "/tf", "/tf_static", "scan", "points_2d", "odom", "map", "coverage_area",
    "coverage_mission/plan", "coverage_mission/markers", "move_base/NavfnROS/plan",
    "coverage/grid", "coverage/percent", "amcl_pose", "particlecloud", "cmd_vel",
    "ground_truth/odom", "ground_truth/coverage_percent", "sim/collisions", "sim/people",
)


def robot_topics(namespace: str, topics=MISSION_TOPICS) -> list:
    """The topics under ``namespace`` ("/" or "/robot1/"), without the node's remappings:
    a coordinator remapped to /cmd_vel/mission still records the base's /cmd_vel."""
    return [rosgraph.names.ns_join(namespace, t) if not t.startswith("/") else t for t in topics]


def record_command(recorder: str, path: str, node: str, namespace: str, topics) -> list:
    """argv of rosbag's recorder writing ``topics`` to ``path`` (lz4 chunks: 8x smaller than
    raw in a mission of simple) as node ``namespace``/``node``, quiet (no line per topic in
    the coordinator's output)."""
    return [recorder, "-q", "-O", path, "--lz4", f"__name:={node}", f"__ns:={namespace}", *topics]


class MissionBag:
    """One mission's bag: started with the mission, closed (SIGINT, then waited for) at its end."""

    def __init__(self, path: str, subscribe_timeout: float = 10.0):
        recorder = roslib.packages.find_node("rosbag", "record")
        if not recorder:
            raise RuntimeError("rosbag's recorder (rosbag/record) is not installed (Debian: python3-rosbag)")
        self.path = path
        namespace = rospy.get_namespace()
        self.node = rosgraph.names.ns_join(namespace, rospy.get_name().rsplit("/", 1)[-1] + "_record")
        self.topics = robot_topics(namespace)
        self.proc = subprocess.Popen(record_command(recorder[0], path, self.node.rsplit("/", 1)[-1],
                                                    namespace, self.topics))
        rospy.on_shutdown(self.close)
        if not self._wait_subscribed(subscribe_timeout):
            rospy.logwarn("mission bag: %s not subscribed within %.0f s; its first messages may be missing",
                          self.node, subscribe_timeout)

    def _wait_subscribed(self, timeout: float) -> bool:
        """Wall time: the recorder has subscribed to every one of its topics."""
        master = rosgraph.Master(rospy.get_name())
        end = time.time() + timeout
        while time.time() < end and self.proc.poll() is None:
            try:
                _, subscribers, _ = master.getSystemState()
            except Exception:  # noqa: BLE001 - the master busy: ask again
                subscribers = []
            if set(self.topics) <= {t for t, nodes in subscribers if self.node in nodes}:
                return True
            time.sleep(0.1)
        return False

    def close(self, timeout: float = 15.0) -> None:
        """SIGINT: the recorder writes its index and renames mission.bag.active; SIGKILL
        only if it does not end in ``timeout`` s (the bag then needs `rosbag reindex`)."""
        if self.proc is None:
            return
        proc, self.proc = self.proc, None
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(5)
                rospy.logerr("mission bag: the recorder did not end; %s.active needs `rosbag reindex`", self.path)
        if proc.returncode not in (0, -signal.SIGINT) and not os.path.exists(self.path):
            rospy.logerr("mission bag: the recorder ended with %s and wrote no %s", proc.returncode, self.path)
