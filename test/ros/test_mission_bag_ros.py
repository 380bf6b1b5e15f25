"""mission.bag as a ROS user replays it: the coordinator's recorder (ros/mission_bag.py, rosbag's
own `record`) records a few seconds of the simulator and the cloud filter; `rosbag play --clock`
of that bag on a fresh roscore gives a resolvable map -> odom -> base_link -> os_sensor TF tree,
/scan, /points_2d, /odom, the plan, and a /map that a late subscriber still gets (latched), as
rviz/coverage.rviz beside the replay needs."""
import json
import os
import subprocess
import sys
import time

import pytest
from nav_stack import world_path
from rosutil import RosProcesses, wait_for

RECORD_WALL_S = 6.0
RTF = 2.0
# /scan and /odom come at 10 Hz and 20 Hz of sim time; the recorder may start late by a few
# hundred ms and the machine is shared: half the nominal count is the floor.
MIN_SCAN_HZ, MIN_ODOM_HZ = 5.0, 10.0
# lz4, measured: 7.0 MB per sim minute over these 11.5 s (the map once is a fifth of it); a
# mission of simple, with /coverage/grid at 2 Hz, 6.9 MB per sim minute. A 3-D cloud would
# add ~60 MB a minute.
MAX_MB_PER_SIM_MINUTE = 15.0

CHECK_REPLAY = r"""
import json, sys, time
import rospy, tf2_ros
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from sensor_msgs.msg import LaserScan, PointCloud2
rospy.init_node("replay_check")
got = {}
def seen(topic):
    return lambda msg: got.setdefault(topic, msg)
subs = [rospy.Subscriber(t, c, seen(t)) for t, c in (("/scan", LaserScan), ("/points_2d", PointCloud2),
        ("/odom", Odometry), ("/coverage_mission/plan", Path))]
buf = tf2_ros.Buffer()
tf2_ros.TransformListener(buf)
out = {"chain": False}
end = time.time() + float(sys.argv[1])
while time.time() < end and not (out["chain"] and len(got) == len(subs)):
    out["chain"] = buf.can_transform("map", "os_sensor", rospy.Time(0))
    time.sleep(0.1)
out["topics"] = sorted(got)
out["scan_frame"] = got["/scan"].header.frame_id if "/scan" in got else None
time.sleep(1.0)          # rosbag play published /map at its start: a late subscriber
late = []
rospy.Subscriber("/map", OccupancyGrid, late.append)
end = time.time() + 5.0
while time.time() < end and not late:
    time.sleep(0.05)
out["late_map"] = [late[0].info.width, late[0].info.height] if late else None
print("REPLAY " + json.dumps(out), flush=True)
"""


def _publish_plan(rospy):
    """A latched /coverage_mission/plan, as the coordinator's, before the recorder starts."""
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path
    pub = rospy.Publisher("/coverage_mission/plan", Path, queue_size=1, latch=True)
    path = Path()
    path.header.frame_id = "map"
    path.poses = [PoseStamped() for _ in range(3)]
    for i, p in enumerate(path.poses):
        p.header.frame_id, p.pose.position.x, p.pose.orientation.w = "map", float(i), 1.0
    pub.publish(path)
    return pub


def _record(ros, tmp_path):
    """A few seconds of the simulator (fake localization: map -> odom) and the cloud filter."""
    import rospy
    from sensor_msgs.msg import LaserScan
    from coverage_nav.ros.mission_bag import MissionBag
    from coverage_nav.ros.route_runner import start_sim
    start_sim(ros, world_path("simple"), RTF, "32x512", perception=True, fake_localization=True)
    rospy.wait_for_message("/scan", LaserScan, timeout=90)
    plan_pub = _publish_plan(rospy)
    path = str(tmp_path / "mission.bag")
    bag = MissionBag(path)
    time.sleep(RECORD_WALL_S)
    bag.close()
    plan_pub.unregister()
    return path


def _summary(path):
    import rosbag
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info().topics
        return ({t: v.message_count for t, v in info.items()}, bag.get_end_time() - bag.get_start_time())


def _replay(path):
    """rosbag play --clock on a roscore of its own; the checker's JSON."""
    fresh = RosProcesses()
    try:
        subprocess.run(["rosparam", "set", "/use_sim_time", "true"], env=fresh.env, check=True)
        check = fresh.spawn([sys.executable, "-c", CHECK_REPLAY, "40"], "replay_check")
        time.sleep(2.0)                  # the checker subscribed before the first message
        fresh.spawn(["rosbag", "play", "--clock", "-q", path], "rosbag_play")
        check.wait(60)
        line = [ln for ln in fresh.log("replay_check").splitlines() if ln.startswith("REPLAY ")]
        assert line, fresh.log("replay_check") + fresh.log("rosbag_play")
        return json.loads(line[-1][len("REPLAY "):])
    finally:
        fresh.close()


@pytest.mark.timeout(180)
def test_a_recorded_mission_bag_replays_with_tf_sensors_and_a_latched_map(ros, tmp_path):
    path = _record(ros, tmp_path)
    assert os.path.isfile(path) and not os.path.exists(path + ".active")
    counts, span_s = _summary(path)
    for topic in ("/tf", "/tf_static", "/scan", "/points_2d", "/odom", "/map", "/coverage_mission/plan",
                  "/ground_truth/odom"):
        assert counts.get(topic, 0) >= 1, (topic, counts)
    assert counts["/map"] == 1 and counts["/tf_static"] >= 1, counts
    assert 0.5 * RECORD_WALL_S * RTF < span_s < 2.0 * RECORD_WALL_S * RTF, span_s
    assert counts["/scan"] >= MIN_SCAN_HZ * (span_s - 1.0), (counts, span_s)
    assert counts["/odom"] >= MIN_ODOM_HZ * (span_s - 1.0), (counts, span_s)
    mb_per_min = os.path.getsize(path) / 1e6 / (span_s / 60.0)
    assert mb_per_min < MAX_MB_PER_SIM_MINUTE, (mb_per_min, counts)
    print(f"mission bag: {os.path.getsize(path) / 1e6:.2f} MB over {span_s:.1f} s sim "
          f"({mb_per_min:.1f} MB per sim minute), {counts}")

    replay = _replay(path)
    assert replay["chain"], replay          # map -> odom -> base_link -> os_sensor
    assert replay["topics"] == ["/coverage_mission/plan", "/odom", "/points_2d", "/scan"], replay
    assert replay["scan_frame"] == "base_link", replay
    assert replay["late_map"] is not None and min(replay["late_map"]) > 10, replay


def test_the_recorder_is_subscribed_before_the_mission_goes_on(ros, tmp_path):
    """MissionBag returns once rosbag's recorder has subscribed to all its topics (the first
    messages of a mission are not lost), and close() leaves a finished bag."""
    import rosgraph
    import rospy
    from coverage_nav.ros.mission_bag import MissionBag
    path = str(tmp_path / "mission.bag")
    bag = MissionBag(path)
    try:
        _, subscribers, _ = rosgraph.Master(rospy.get_name()).getSystemState()
        recorded = {t for t, nodes in subscribers if bag.node in nodes}
        assert recorded == set(bag.topics), sorted(set(bag.topics) ^ recorded)
    finally:
        bag.close()
    assert wait_for(lambda: os.path.isfile(path), 5.0)
    assert not os.path.exists(path + ".active")


def test_without_rosbags_recorder_the_error_names_the_package(monkeypatch, tmp_path):
    """The coordinator logs this and runs the mission without its bag (Coordinator._start_bag)."""
    import roslib.packages
    from coverage_nav.ros import mission_bag
    monkeypatch.setattr(roslib.packages, "find_node", lambda pkg, node: [])
    with pytest.raises(RuntimeError, match=r"rosbag's recorder \(rosbag/record\) is not installed "
                                           r"\(Debian: python3-rosbag\)"):
        mission_bag.MissionBag(str(tmp_path / "mission.bag"))
    assert not (tmp_path / "mission.bag").exists()
