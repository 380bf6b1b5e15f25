"""scripts/rescore_bag: a bag written with rosbag (no master needed) is re-scored with
rosbags (no ROS) to the same figures as the live report code computes directly."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

rosbag = pytest.importorskip("rosbag")

from coverage_nav.evaluation.mission_report import boundary_violation, swept_coverage  # noqa: E402
from coverage_nav.evaluation.rescore import rescore  # noqa: E402
from coverage_nav.gridmap import GridMap  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
FOOT = [[0.4, 0.42], [-0.4, 0.42], [-0.4, -0.42], [0.4, -0.42]]
AREA = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)


def _write_bag(path, traj):
    import rospy
    from geometry_msgs.msg import Point32, PolygonStamped
    from nav_msgs.msg import Odometry
    from std_msgs.msg import UInt32

    from coverage_nav.ros.grid_msgs import gridmap_to_msg, yaw_to_quaternion
    grid = GridMap(np.zeros((100, 100), np.int8), 0.05, (-0.5, -0.5))
    with rosbag.Bag(path, "w") as bag:
        t0 = rospy.Time(10)
        bag.write("/map", gridmap_to_msg(grid, t0), t0)
        area = PolygonStamped()
        area.header.frame_id = "map"
        area.polygon.points = [Point32(x=x, y=y) for x, y in AREA]
        bag.write("/coverage_area", area, t0)
        for k, (x, y, yaw) in enumerate(traj):
            o = Odometry()
            o.header.stamp = rospy.Time(10 + 0.1 * k)
            o.pose.pose.position.x, o.pose.pose.position.y = x, y
            o.pose.pose.orientation = yaw_to_quaternion(yaw)
            bag.write("/ground_truth/odom", o, o.header.stamp)
        bag.write("/sim/collisions", UInt32(2), rospy.Time(20))
    return grid


def test_rescored_figures_match_the_live_computation(tmp_path):
    xs = np.arange(0.45, 3.56, 0.1)
    traj = [(x, 0.45, 0.0) for x in xs] + [(x, 1.55, math.pi) for x in xs[::-1]]
    bag = str(tmp_path / "mission.bag")
    grid = _write_bag(bag, traj)
    got = rescore(bag, FOOT, 0.58)
    direct = swept_coverage(grid, AREA, traj, 0.58).percent()
    assert 40.0 < got["true_coverage_percent"] < 60.0
    assert abs(got["true_coverage_percent"] - direct) < 0.3   # only the jump between lanes differs
    assert got["boundary_violation_max_m"] == pytest.approx(boundary_violation(AREA, traj, FOOT))
    assert got["collisions"] == 2
    assert got["execution_time_min"] == pytest.approx(0.1 * (len(traj) - 1) / 60.0, rel=1e-6)


def test_rescore_bag_script_prints_json_and_refuses_a_bag_without_map(tmp_path):
    bag = str(tmp_path / "m.bag")
    _write_bag(bag, [(1.0, 1.0, 0.0), (2.0, 1.0, 0.0)])
    out = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "rescore_bag"), "--json", bag],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    import json
    assert json.loads(out.stdout.strip().splitlines()[-1])["collisions"] == 2
    empty = str(tmp_path / "empty.bag")
    rosbag.Bag(empty, "w").close()
    out = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "rescore_bag"), empty],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 1 and "no /map" in out.stderr
