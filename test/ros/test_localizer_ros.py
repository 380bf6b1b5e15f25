"""Localizer node (issue 7): bag replays through launch/localization.launch, scored
against the recorded ground truth.

Bags: test/bags/simple.bag and test/bags/circuit.bag (recorded from the simulator with
scripts/record_bag) when they exist; the synthesised drives of localizer_bags.py always,
which also carry a kidnap. Each replay runs map_server + localizer with use_sim_time and
`rosbag play --clock`.
"""
import math
import os
import time

import numpy as np
import pytest

import localizer_bags as lb
from rosutil import wait_for

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RATE = 4.0  # replay speed (x sim time); the filter needs ~1 ms per update
KIDNAP_AT = 35.0  # s into the synthesised circuit drive



@pytest.fixture(scope="module")
def synth_bags(tmp_path_factory):
    d = tmp_path_factory.mktemp("loc_bags")
    simple = str(d / "simple.bag")
    lb.synthesize_bag(os.path.join(ROOT, "maps/simple.world.yaml"), simple, laps=2, seed=1)
    kidnap = str(d / "circuit_kidnap.bag")
    lb.synthesize_bag(os.path.join(ROOT, "maps/circuit.world.yaml"), kidnap, laps=2, seed=2,
                      kidnap_at=KIDNAP_AT, kidnap_to=(16.0, 13.5, math.pi))
    return {"simple": simple, "kidnap": kidnap}


def replay(ros, bag, world, initial=None, global_localization=False, extra_args=()):
    """Plays `bag` through the localizer; returns /amcl_pose rows (t, x, y, yaw)."""
    import rospy
    from geometry_msgs.msg import PoseWithCovarianceStamped
    from std_srvs.srv import Empty
    rospy.set_param("/use_sim_time", True)
    # The bags' /scan was binned from /points_2d, as the localizer's /scan_cells is now.
    args = [f"map:={ROOT}/maps/{world}.yaml", "scan:=scan"]
    if initial is not None:
        args += [f"initial_pose_x:={initial[0]}", f"initial_pose_y:={initial[1]}",
                 f"initial_pose_a:={initial[2]}"]
    poses = []

    def on_pose(m):
        p, q = m.pose.pose.position, m.pose.pose.orientation
        poses.append((m.header.stamp.to_sec(), p.x, p.y, lb.yaw_of(q)))

    sub = rospy.Subscriber("/amcl_pose", PoseWithCovarianceStamped, on_pose)
    try:
        loc = ros.spawn(["roslaunch", "launch/localization.launch", *args, *extra_args], "localizer")
        rospy.wait_for_service("/global_localization", timeout=30)
        if global_localization:
            rospy.ServiceProxy("/global_localization", Empty)()
        play = ros.spawn(["rosbag", "play", "--clock", "-q", "-r", str(RATE), "-d", "1", bag], "rosbag")
        assert play.wait(240) == 0, ros.log("rosbag")
        time.sleep(1.0)
        assert loc.poll() is None, ros.log("localizer")
    finally:
        sub.unregister()
        rospy.set_param("/use_sim_time", False)
    assert len(poses) > 50, ros.log("localizer")
    rows = np.array(poses)
    assert np.isfinite(rows).all()
    return rows


def settle_time(rows, truth, max_pos, max_yaw):
    """Bag time (s from the first pose) after which the error stays within bounds."""
    pos, yaw = lb.errors_against_truth(rows, truth)
    ok = (pos <= max_pos) & (yaw <= max_yaw)
    bad = np.nonzero(~ok)[0]
    if len(bad) == len(ok):
        return math.inf
    first = bad[-1] + 1 if len(bad) else 0
    return rows[first, 0] - truth[0, 0] if first < len(rows) else math.inf


def check_tracking(rows, bag):
    truth, odom = lb.read_bag_series(bag)
    pos, yaw = lb.errors_against_truth(rows, truth)
    report = (f"mean {pos.mean():.3f} m, yaw {np.degrees(yaw.mean()):.2f} deg, max {pos.max():.3f} m, "
              f"end {pos[-1]:.3f} m vs odometry {lb.odometry_end_error(truth, odom):.3f} m")
    print(report)
    assert pos.mean() <= 0.05, report
    assert np.degrees(yaw.mean()) <= 1.0, report
    assert pos.max() <= 0.20, report
    assert lb.odometry_end_error(truth, odom) >= 5 * pos[-1], report


def initial_of(bag):
    truth, _ = lb.read_bag_series(bag)
    return truth[0, 1:]


def test_tracks_a_synthesised_drive_in_simple(ros, synth_bags):
    bag = synth_bags["simple"]
    check_tracking(replay(ros, bag, "simple", initial=initial_of(bag)), bag)


def test_recovers_from_a_kidnap_within_30_s(ros, synth_bags):
    bag = synth_bags["kidnap"]
    rows = replay(ros, bag, "circuit", initial=initial_of(bag))
    truth, _ = lb.read_bag_series(bag)
    pos, _ = lb.errors_against_truth(rows, truth)
    assert pos.max() > 1.0  # the kidnap did throw it off
    after = rows[:, 0] >= truth[0, 0] + KIDNAP_AT
    settle = settle_time(rows[after], truth, 0.25, 0.25)
    assert settle - KIDNAP_AT <= 30.0, f"recovered {settle - KIDNAP_AT:.1f} s after the kidnap"


@pytest.mark.parametrize("world", ["simple", "circuit"])
def test_tracks_the_recorded_bag(ros, world):
    bag = os.path.join(ROOT, "test", "bags", world + ".bag")
    assert os.path.exists(bag), f"{bag} is missing (make bags)"
    check_tracking(replay(ros, bag, world, initial=initial_of(bag)), bag)


def test_global_localization_converges_in_circuit_within_30_s(ros):
    bag = os.path.join(ROOT, "test", "bags", "circuit.bag")
    assert os.path.exists(bag), f"{bag} is missing (make bags)"
    rows = replay(ros, bag, "circuit", global_localization=True)
    truth, _ = lb.read_bag_series(bag)
    settle = settle_time(rows, truth, 0.25, 0.25)
    pos, yaw = lb.errors_against_truth(rows, truth)
    trace = " ".join(f"{t - truth[0, 0]:.0f}s:{p:.2f}/{a:.2f}" for t, p, a in
                     zip(rows[::10, 0], pos[::10], yaw[::10]))
    assert settle <= 30.0, f"settled after {settle:.1f} s; error m/rad: {trace}"


def test_refuses_bad_initial_poses_without_a_map(ros):
    import rospy
    from geometry_msgs.msg import PoseWithCovarianceStamped
    loc = ros.spawn(["rosrun", "coverage_nav", "localizer", "__name:=loc_bad"], "loc_bad")
    pub = rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=2)
    assert wait_for(lambda: pub.get_num_connections() > 0, 30), ros.log("loc_bad")
    wrong_frame = PoseWithCovarianceStamped()
    wrong_frame.header.frame_id = "odom"
    wrong_frame.pose.pose.orientation.w = 1.0
    nan_pose = PoseWithCovarianceStamped()
    nan_pose.header.frame_id = "map"
    nan_pose.pose.pose.position.x = float("nan")
    poses = []
    sub = rospy.Subscriber("/amcl_pose", PoseWithCovarianceStamped, poses.append)
    pub.publish(wrong_frame)
    assert wait_for(lambda: "frame 'odom'" in ros.log("loc_bad"), 10), ros.log("loc_bad")
    pub.publish(nan_pose)
    assert wait_for(lambda: "NaN" in ros.log("loc_bad"), 10), ros.log("loc_bad")
    time.sleep(0.5)
    assert loc.poll() is None
    assert not poses  # no map yet: nothing is published
    sub.unregister()
    pub.unregister()
