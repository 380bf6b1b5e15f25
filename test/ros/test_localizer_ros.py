"""Localizer node (issue 7): bag replays through launch/localization.launch, scored
against the recorded ground truth.

Bags: test/bags/simple.bag and test/bags/circuit.bag (recorded from the simulator with
scripts/record_bag) when they exist; the synthesised drives of localizer_bags.py always,
which also carry a kidnap. Each replay runs map_server + localizer with use_sim_time and
`rosbag play --clock`.
"""
import math
import os
import sys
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


def _initial_pose(x, y, yaw, cov):
    """/initialpose at (x, y, yaw) with the 36 covariance numbers `cov` (dict index: value)."""
    from geometry_msgs.msg import PoseWithCovarianceStamped
    msg = PoseWithCovarianceStamped()
    msg.header.frame_id = "map"
    msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
    msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    covariance = [0.0] * 36
    for i, v in cov.items():
        covariance[i] = v
    msg.pose.covariance = covariance
    return msg


def _empty_scan():
    """A scan without a return in base_link: the belief moves by odometry only."""
    import rospy
    from sensor_msgs.msg import LaserScan
    scan = LaserScan()
    scan.header.stamp, scan.header.frame_id = rospy.Time.now(), "base_link"
    scan.angle_min, scan.angle_increment = -math.pi, 2 * math.pi / 360
    scan.angle_max = scan.angle_min + 359 * scan.angle_increment
    scan.range_min, scan.range_max = 0.3, 35.0
    scan.ranges = [math.inf] * 360
    return scan


ODOM_TF = """
import rospy, tf2_ros
from coverage_nav.ros.conversions import make_transform
rospy.init_node("loc_badpose_odom_tf")
tf = tf2_ros.TransformBroadcaster()
rate = rospy.Rate(20)
while not rospy.is_shutdown():
    tf.sendTransform(make_transform(rospy.Time.now(), "odom", "base_link", 0.0, 0.0, 0.0, 0.0))
    rate.sleep()
"""


def test_refuses_bad_initial_poses_with_a_map_and_keeps_the_estimate(ros):
    """A covariance of 1e300 sent /amcl_pose to -1.7e148 m. Refused (ROS_ERROR naming the field
    and value): NaN, a negative variance, a non-unit or zero quaternion, a pose off the map; the
    next scans bring no new estimate (an accepted pose forces one)."""
    import rospy
    from geometry_msgs.msg import PoseWithCovarianceStamped
    from sensor_msgs.msg import LaserScan
    # odom -> base_link at 20 Hz from a process of this test's own: a static identity sent from
    # the session's process reached every later stack's move_base beside the simulator's
    # odometry ("transform odom -> base_link is too old": 8 navigation tests failed after this).
    ros.spawn([sys.executable, "-c", ODOM_TF], "loc_badpose_tf")
    poses = []
    sub = rospy.Subscriber("/amcl_pose", PoseWithCovarianceStamped, poses.append)
    scans = rospy.Publisher("/scan", LaserScan, queue_size=5)
    initial = rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=5)
    name = "loc_badpose"
    loc = ros.spawn(["roslaunch", "launch/localization.launch", f"map:={ROOT}/maps/simple.yaml", "scan:=scan",
                     "initial_pose_x:=1.0", "initial_pose_y:=1.0"], name,
                    extra_env={"ROSCONSOLE_STDOUT_LINE_BUFFERED": "1"})   # the test reads its ROS_INFO lines

    def scans_give_estimates():
        before = len(poses)
        for _ in range(5):
            scans.publish(_empty_scan())
            time.sleep(0.1)
        time.sleep(0.5)
        return len(poses) - before

    try:
        assert wait_for(lambda: "free cells" in ros.log(name), 30), ros.log(name)
        assert wait_for(lambda: initial.get_num_connections() > 0 and scans.get_num_connections() > 0, 30)
        assert wait_for(lambda: scans_give_estimates() > 0 or bool(poses), 20), ros.log(name)
        first = poses[-1].pose.pose.position
        assert math.hypot(first.x - 1.0, first.y - 1.0) < 0.3
        var = {0: 0.25, 7: 0.25, 35: 0.0685}
        bad = [(_initial_pose(2.0, 2.0, 0.0, {**var, 7: -1.0}), "pose.covariance[7] (y variance) = -1: a variance"),
               (_initial_pose(2.0, 2.0, 0.0, {**var, 0: float("nan")}), "pose.covariance[0] (x variance) = nan"),
               (_initial_pose(2.0, 2.0, 0.0, {**var, 1: 1e300}), "pose.covariance[1] (x-y) = 1e+300 exceeds"),
               (_initial_pose(500.0, 2.0, 0.0, var), "pose.position (500, 2) is off the map [-10, 20] x [-10, 20] m"),
               (_initial_pose(-1.7e148, 2.0, 0.0, var), "pose.position (-1.7e+148, 2) is off the map")]
        zero, long_q = _initial_pose(2.0, 2.0, 0.0, var), _initial_pose(2.0, 2.0, 0.0, var)
        zero.pose.pose.orientation.w = 0.0
        long_q.pose.pose.orientation.w = 2.0
        bad += [(zero, "pose.orientation is a zero quaternion"),
                (long_q, "pose.orientation is not a unit quaternion (norm 2)")]
        for msg, words in bad:
            initial.publish(msg)
            assert wait_for(lambda: f"initial pose refused, the estimate stays: {words}" in ros.log(name), 10), \
                (words, ros.log(name))
            assert scans_give_estimates() == 0, (words, "taken: the scans brought a new estimate")
        # The clamp of a 1e300 variance to 25 m² is checked in the core (gtest
        # InitialPose.AbsurdVariancesAreClampedKeepingTheCorrelation). Driven here end to end, it
        # left the shared master's later stacks without odom -> base_link ("transform too old",
        # 8 navigation tests failed after it in the clean-clone CI), by a way not yet found.
        assert loc.poll() is None
    finally:
        sub.unregister()
        scans.unregister()
        initial.unregister()
