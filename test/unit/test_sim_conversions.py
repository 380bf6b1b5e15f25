"""PointCloud2 packing with numpy keeps the ouster-ros layout and round-trips exactly."""
import numpy as np
import pytest

pytest.importorskip("sensor_msgs")
import rospy  # noqa: E402

from coverage_nav.ros.conversions import (array_to_pointcloud2, make_odometry,  # noqa: E402
                                          pointcloud2_to_array, quaternion_to_yaw)
from sim_helpers import make_sim  # noqa: E402


def test_ouster_cloud_round_trips_through_pointcloud2(tmp_path):
    sim = make_sim(tmp_path)
    rec = sim.lidar.scan(sim.pose, 1.5).to_records(with_label=True)
    msg = array_to_pointcloud2(rec, rospy.Time.from_sec(1.5), "os_sensor")
    assert (msg.height, msg.width, msg.point_step, msg.row_step) == (32, 512, 48, 48 * 512)
    assert [(f.name, f.offset, f.datatype) for f in msg.fields][-2:] == [("range", 32, 6), ("label", 36, 2)]
    assert len(msg.data) == 32 * 512 * 48 and msg.header.stamp.to_sec() == 1.5
    back = pointcloud2_to_array(msg)
    assert back.shape == rec.shape and back.tobytes() == rec.tobytes()


def test_unorganised_cloud_packs_as_one_row():
    pts = np.zeros(10, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("i", "<u2")])
    pts["x"] = np.arange(10)
    back = pointcloud2_to_array(array_to_pointcloud2(pts, rospy.Time(0), "base_link"))
    assert back.shape == (1, 10) and np.array_equal(back["x"][0], pts["x"])


def test_odometry_message_carries_pose_and_twist():
    msg = make_odometry(rospy.Time(2), "odom", "base_link", (1.0, 2.0, 3.0), (0.5, -0.2))
    assert quaternion_to_yaw(msg.pose.pose.orientation) == pytest.approx(3.0)
    assert (msg.twist.twist.linear.x, msg.twist.twist.angular.z) == (0.5, -0.2)
