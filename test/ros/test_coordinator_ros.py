"""coordinator + coverage_monitor + planner + sim on the test roscore, with no navigation
server (navigation:=rl with start_navigation:=false: the rl_controller node is not
started). Bad goals abort with a reason, the report is still written, the robot is not
driven, and the nodes survive to take the next goal."""
import json
import os
import time

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SQUARE = [[0, 0], [10, 0], [10, 10], [0, 10]]


@pytest.fixture(scope="module")
def stack(ros_master, rospy_node, tmp_path_factory):
    out = str(tmp_path_factory.mktemp("mission"))
    proc = ros_master.spawn(["roslaunch", "coverage_nav", "coverage_sim.launch", "world:=simple",
                             "rtf:=3", "navigation:=rl", "start_navigation:=false", "localization:=fake",
                             f"report_dir:={out}"], "mission_stack")
    import actionlib
    from coverage_nav.msg import CoverageMissionAction
    client = actionlib.SimpleActionClient("/coverage_mission", CoverageMissionAction)
    assert client.wait_for_server(rospy_node.Duration(90)), ros_master.log("mission_stack")
    yield client, out
    ros_master.stop(proc)


def _run(client, area, algorithm="boustrophedon", navigation="", timeout=60):
    import rospy
    from coverage_nav.msg import CoverageMissionGoal
    from coverage_nav.ros.mission_io import polygon_msg
    client.send_goal(CoverageMissionGoal(area=polygon_msg(area, "map"), algorithm=algorithm,
                                         navigation=navigation))
    assert client.wait_for_result(rospy.Duration(timeout))
    return client.get_state(), client.get_goal_status_text(), client.get_result()


def _truth():
    import rospy
    from nav_msgs.msg import Odometry
    m = rospy.wait_for_message("/ground_truth/odom", Odometry, timeout=20)
    return m.pose.pose.position.x, m.pose.pose.position.y


ABORTED = 4


def test_no_navigation_server_aborts_with_reason_and_report(stack):
    client, out = stack
    start = _truth()
    state, text, result = _run(client, SQUARE)
    assert state == ABORTED and "no navigation action server for 'rl'" in text
    with open(os.path.join(out, "report.json")) as f:
        report = json.load(f)
    assert report["status"] == "aborted" and "rl" in report["reason"]
    assert result.report_dir == out and result.poses_reached == 0
    end = _truth()
    assert abs(end[0] - start[0]) + abs(end[1] - start[1]) < 0.05


@pytest.mark.parametrize("area, algorithm, words", [
    (SQUARE, "dijkstra", "unknown algorithm"),
    ([[100, 100], [110, 100], [110, 110]], "boustrophedon", "outside the map"),
    ([[1, 1], [1.4, 1], [1.4, 1.4], [1, 1.4]], "boustrophedon", "smaller than the robot"),
    ([[0, 0], [1, 1]], "boustrophedon", "at least 3 points"),
])
def test_bad_goals_abort_with_a_reason(stack, area, algorithm, words):
    client, out = stack
    t0 = time.time()
    state, text, _ = _run(client, area, algorithm)
    assert state == ABORTED and words in text, text
    assert time.time() - t0 < 30


def test_monitor_publishes_the_area_coverage(stack):
    import rospy
    from nav_msgs.msg import OccupancyGrid
    from std_msgs.msg import Float32
    grid = rospy.wait_for_message("/coverage/grid", OccupancyGrid, timeout=20)
    pct = rospy.wait_for_message("/coverage/percent", Float32, timeout=20).data
    data = grid.data
    to_cover = sum(1 for v in data if v >= 0)
    covered = sum(1 for v in data if v == 100)
    assert to_cover == 40401, "the 10 x 10 m area at 5 cm"
    assert 0.5 < 100.0 * covered / to_cover < 5.0, "the disc around the start only"
    assert abs(pct - 100.0 * covered / to_cover) < 0.5


def test_spread_localization_aborts_the_mission_with_the_figures(stack):
    # A localizer whose estimate spread to 1.5 m (it lost the robot): the mission must not
    # start driving; it aborts with the figures, the report written, the robot where it was.
    import rospy
    from geometry_msgs.msg import PoseWithCovarianceStamped
    client, out = stack
    pub = rospy.Publisher("/amcl_pose", PoseWithCovarianceStamped, queue_size=1, latch=True)
    msg = PoseWithCovarianceStamped()
    msg.header.frame_id = "map"
    cov = [0.0] * 36
    cov[0], cov[7], cov[35] = 1.5 ** 2, 0.2 ** 2, 0.1 ** 2
    msg.pose.covariance = cov
    start = _truth()
    try:
        for _ in range(40):  # 4 s wall at rtf 3: over lost_time (3 s sim) in a row
            msg.header.stamp = rospy.Time.now()
            pub.publish(msg)
            time.sleep(0.1)
        state, text, _ = _run(client, SQUARE, navigation="move_base")
        assert state == ABORTED and "localization lost" in text and "1.50 m" in text, text
        with open(os.path.join(out, "report.json")) as f:
            assert "localization lost" in json.load(f)["reason"]
        end = _truth()
        assert abs(end[0] - start[0]) + abs(end[1] - start[1]) < 0.05
    finally:
        cov[0] = 0.05 ** 2  # converged again: later goals run
        msg.pose.covariance = cov
        msg.header.stamp = rospy.Time.now()
        pub.publish(msg)
        time.sleep(0.3)
        pub.unregister()
