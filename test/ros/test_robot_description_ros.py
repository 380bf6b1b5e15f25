"""A real robot's bring-up TF: robot_state_publisher on the URDF that scripts/robot_urdf makes
of config/robot.yaml (as launch/coverage.launch loads it on /robot_description) publishes the
static transform base_link -> os_sensor at the lidar mount, the one the simulator publishes."""
import os
import time

import pytest
import yaml

from coverage_nav.robot_config import load_robot_config
from coverage_nav.robot_description import robot_urdf

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
ROBOT_YAML = os.path.join(ROOT, "config", "robot.yaml")


@pytest.mark.timeout(90)
def test_robot_state_publisher_publishes_the_lidar_mount(ros):
    import rospy
    import tf2_ros
    from tf2_msgs.msg import TFMessage

    doc = yaml.safe_load(open(ROBOT_YAML))
    frame, mount = doc["lidar"]["frame_id"], doc["lidar"]["mount"]
    rospy.set_param("/robot_description", robot_urdf(load_robot_config(ROBOT_YAML)))
    static = []
    sub = rospy.Subscriber("/tf_static", TFMessage, static.append)
    try:
        ros.spawn(["rosrun", "robot_state_publisher", "robot_state_publisher"], "robot_state_publisher")
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        deadline, t = time.time() + 30.0, None
        while t is None and time.time() < deadline:
            try:
                t = buf.lookup_transform("base_link", frame, rospy.Time(0), rospy.Duration(1.0))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
                time.sleep(0.2)
        assert t is not None, ros.log("robot_state_publisher")
        tr, q = t.transform.translation, t.transform.rotation
        assert (tr.x, tr.y, tr.z) == pytest.approx(mount, abs=1e-9)
        assert (q.x, q.y, q.z, q.w) == pytest.approx((0.0, 0.0, 0.0, 1.0), abs=1e-9)
        # A fixed joint: latched on /tf_static, as the simulator's (one transform, one publisher each).
        deadline = time.time() + 10.0
        while time.time() < deadline and not static:
            time.sleep(0.1)
        pairs = {(s.header.frame_id, s.child_frame_id) for m in static for s in m.transforms}
        assert ("base_link", frame) in pairs
    finally:
        sub.unregister()
        rospy.delete_param("/robot_description")


def _free_map(size=10.0, res=0.1):
    import rospy
    from nav_msgs.msg import OccupancyGrid
    n = int(round(size / res))
    msg = OccupancyGrid()
    msg.header.frame_id, msg.header.stamp = "map", rospy.Time.now()
    msg.info.resolution, msg.info.width, msg.info.height = res, n, n
    msg.info.origin.orientation.w = 1.0
    msg.data = [0] * (n * n)
    return msg


@pytest.mark.timeout(120)
def test_coordinator_draws_a_refused_goal_and_reports_under_ros_home(ros):
    """The coordinator alone (no planner, monitor or navigation): a goal outside the map is
    refused; its markers (area, state) are latched on /coverage_mission/markers, and the
    relative report_dir is a folder under $ROS_HOME, said in the log."""
    import actionlib
    import rospy
    from nav_msgs.msg import OccupancyGrid
    from visualization_msgs.msg import Marker, MarkerArray

    from coverage_nav.msg import CoverageMissionAction, CoverageMissionGoal
    from coverage_nav.ros.mission_io import polygon_msg

    rospy.set_param("/robot", yaml.safe_load(open(ROBOT_YAML)))
    rospy.set_param("/coordinator_markers", yaml.safe_load(open(os.path.join(ROOT, "config", "coordinator.yaml"))))
    map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
    map_pub.publish(_free_map())
    ros.spawn(["rosrun", "coverage_nav", "coordinator", "__name:=coordinator_markers",
               "_report_dir:=reports/refused", "_record:=false", "_obstacle_topic:=",
               "_localization_watch/topic:="], "coordinator_markers")
    try:
        client = actionlib.SimpleActionClient("/coverage_mission", CoverageMissionAction)
        assert client.wait_for_server(rospy.Duration(60)), ros.log("coordinator_markers")
        area = [[100.0, 100.0], [110.0, 100.0], [110.0, 110.0]]
        client.send_goal(CoverageMissionGoal(area=polygon_msg(area, "map"), algorithm="boustrophedon"))
        assert client.wait_for_result(rospy.Duration(60))
        result = client.get_result()
        assert result.report_dir == os.path.join(ros.home, "reports", "refused")
        assert os.path.isfile(os.path.join(result.report_dir, "report.json"))
        assert f"reports go to {result.report_dir}" in ros.log("coordinator_markers")
        msg = rospy.wait_for_message("/coverage_mission/markers", MarkerArray, timeout=10)
        assert msg.markers[0].action == Marker.DELETEALL
        drawn = {m.ns: m for m in msg.markers[1:]}
        assert {"coverage_area", "state", "footprint"} <= set(drawn), sorted(drawn)
        assert [(p.x, p.y) for p in drawn["coverage_area"].points] == [tuple(p) for p in area + area[:1]]
        assert drawn["state"].text.startswith("aborted: ") and "outside the map" in drawn["state"].text
        assert drawn["footprint"].header.frame_id == "base_link" and drawn["coverage_area"].header.frame_id == "map"
    finally:
        map_pub.unregister()
        for name in ("/robot", "/coordinator_markers"):
            rospy.delete_param(name)
