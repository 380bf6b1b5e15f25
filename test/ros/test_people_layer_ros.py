"""people/tracks end to end: move_base's local costmap with the people layer of
config/navigation/local_costmap.yaml gets lethal cells along a published track's predicted
path (moved from the tracks' map frame into the costmap's odom frame), none behind it, and
clears after stale_after; bad tracks and frames are named in its log and the node lives on.
The coordinator's moving-obstacle feed publishes one TrackArray per cloud, a walker's track
in it, a static box's never."""
import math
import os
import subprocess
import time

import numpy as np
import pytest
import yaml
from rosutil import wait_for

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
NS = "/ppl"                                  # move_base's namespace: people/tracks is /ppl/people/tracks
MAP_IN_ODOM = (1.0, -0.5, 0.3)               # x, y, yaw of ppl_map in ppl_odom (the robot at odom's origin)

TF_NODE = """
import rospy, tf2_ros
from coverage_nav.ros.conversions import make_transform
rospy.init_node("ppl_tf")
tf = tf2_ros.TransformBroadcaster()
rate = rospy.Rate(20)
while not rospy.is_shutdown():
    now = rospy.Time.now()
    tf.sendTransform([make_transform(now, "ppl_odom", "ppl_map", %r, %r, %r),
                      make_transform(now, "ppl_odom", "ppl_base", 0.0, 0.0, 0.0)])
    rate.sleep()
""" % MAP_IN_ODOM


def _people_config():
    """move_base's parameters: the local costmap's people and inflation layers as
    config/navigation/local_costmap.yaml and costmap_common.yaml set them, in frames of our own."""
    with open(os.path.join(ROOT, "config", "navigation", "local_costmap.yaml")) as f:
        local = yaml.safe_load(f)["local_costmap"]
    with open(os.path.join(ROOT, "config", "navigation", "costmap_common.yaml")) as f:
        common = yaml.safe_load(f)
    layers = [p for p in local["plugins"] if p["name"] in ("people_layer", "inflation_layer")]
    assert [p["type"] for p in layers] == ["coverage_nav::PeopleLayer", "costmap_2d::InflationLayer"]
    frames = {"global_frame": "ppl_odom", "robot_base_frame": "ppl_base"}
    return {"base_local_planner": "dwa_local_planner/DWAPlannerROS",
            "footprint": [[0.4, 0.42], [-0.4, 0.42], [-0.4, -0.42], [0.4, -0.42]],
            "DWAPlannerROS": {"max_vel_x": 0.5, "max_vel_theta": 1.0, "acc_lim_x": 1.0, "acc_lim_theta": 2.0},
            "global_costmap": dict(frames, plugins=[], width=4.0, height=4.0, origin_x=-2.0, origin_y=-2.0),
            "local_costmap": dict(frames, rolling_window=True, width=6.0, height=6.0, resolution=0.05,
                                  update_frequency=10.0, publish_frequency=10.0, plugins=layers,
                                  people_layer=local["people_layer"], inflation_layer=common["inflation_layer"])}


def _to_map(x, y):
    """A point of ppl_odom in ppl_map (the inverse of MAP_IN_ODOM)."""
    tx, ty, yaw = MAP_IN_ODOM
    c, s = math.cos(yaw), math.sin(yaw)
    return c * (x - tx) + s * (y - ty), -s * (x - tx) + c * (y - ty)


def _tracks(stamp, frame, tracks):
    from coverage_nav.msg import Track, TrackArray
    from geometry_msgs.msg import Point, Vector3
    msg = TrackArray()
    msg.header.stamp, msg.header.frame_id = stamp, frame
    msg.tracks = [Track(id=i, position=Point(x=x, y=y), velocity=Vector3(x=vx, y=vy), radius=r)
                  for i, (x, y, vx, vy, r) in enumerate(tracks)]
    return msg


def _cost(grid, x, y):
    i = int((x - grid.info.origin.position.x) / grid.info.resolution)
    j = int((y - grid.info.origin.position.y) / grid.info.resolution)
    return grid.data[j * grid.info.width + i]


def test_the_local_costmap_keeps_a_tracks_predicted_path_lethal_until_it_goes_stale(ros, tmp_path):
    import rospy
    from coverage_nav.msg import TrackArray
    from nav_msgs.msg import OccupancyGrid
    path = tmp_path / "people.yaml"
    config = _people_config()
    path.write_text(yaml.safe_dump({"move_base": config}))
    subprocess.run(["rosparam", "load", str(path), NS], env=ros.env, check=True)
    stale_after = config["local_costmap"]["people_layer"]["stale_after"]
    grids = []
    try:
        ros.spawn([os.environ.get("PYTHON", "/usr/bin/python3"), "-c", TF_NODE], "ppl_tf")
        proc = ros.spawn(["rosrun", "coverage_nav", "move_base"], "ppl_move_base", {"ROS_NAMESPACE": NS})
        sub = rospy.Subscriber(f"{NS}/move_base/local_costmap/costmap", OccupancyGrid, grids.append)
        pub = rospy.Publisher(f"{NS}/people/tracks", TrackArray, queue_size=2)
        assert wait_for(lambda: pub.get_num_connections() > 0 and grids, 60), ros.log("ppl_move_base")
        # In odom: a walker at (-2, 1.2) going +x at 1 m/s, radius 0.3; sent in the map frame.
        x, y = _to_map(-2.0, 1.2)
        yaw = MAP_IN_ODOM[2]
        vx, vy = math.cos(-yaw), math.sin(-yaw)
        last = None
        for _ in range(20):                       # 2 s at the cloud's 10 Hz
            last = rospy.Time.now()
            pub.publish(_tracks(last, "ppl_map", [(x, y, vx, vy, 0.3)]))
            time.sleep(0.1)
        g = grids[-1]
        assert [_cost(g, px, 1.2) for px in (-1.8, -1.0, 0.0)] == [100, 100, 100], ros.log("ppl_move_base")
        assert _cost(g, -2.9, 1.2) < 100 and _cost(g, -1.0, 2.0) < 100      # behind it, beside it
        assert _cost(g, 1.2, 1.2) < 100                                        # past the 2 s horizon
        assert _cost(g, -1.0, 1.9) >= 99                                       # inflated: the robot keeps off
        lethal = sum(v == 100 for v in g.data)
        assert 700 <= lethal <= 1100, lethal    # ~2 m x 0.85 m plus the disc: ~900 cells of 5 cm
        # Stopped: cleared once the last track is older than stale_after, not before.
        n = len(grids)
        assert wait_for(lambda: any(100 not in gr.data for gr in grids[n:]), 5.0)
        first_clear = next(gr for gr in grids[n:] if 100 not in gr.data)
        assert (first_clear.header.stamp - last).to_sec() >= stale_after
        # Bad tracks and frames: named in the log, the good track still painted, the node alive.
        nan = float("nan")
        pub.publish(_tracks(rospy.Time.now(), "nowhere", [(x, y, vx, vy, 0.3)]))
        for _ in range(5):
            pub.publish(_tracks(rospy.Time.now(), "ppl_map", [(x, y, nan, vy, 0.3), (x, y, vx, vy, -1.0),
                                                             (x, y, vx, vy, 0.3)]))
            time.sleep(0.1)
        m = len(grids)
        assert wait_for(lambda: any(_cost(gr, -1.0, 1.2) == 100 for gr in grids[m:]), 3.0)
        log = ros.log("ppl_move_base")
        assert "header.frame_id 'nowhere': no transform to ppl_odom" in log, log
        assert "2 of 3 tracks ignored: track 0: velocity.x is nan" in log, log
        assert proc.poll() is None and "ignored parameters" not in log
        sub.unregister()
        pub.unregister()
    finally:
        subprocess.run(["rosparam", "delete", NS], env=ros.env, capture_output=True)


def test_the_feed_publishes_each_clouds_moving_tracks(ros):
    """The coordinator's feed (ros/moving_obstacles.py), in this process: one TrackArray per
    cloud at its stamp in the map frame; the walker's track in it once its motion held, the box's never."""
    import rospy
    import tf2_ros
    from coverage_nav.msg import TrackArray
    from coverage_nav.ros.conversions import make_transform
    from coverage_nav.ros.moving_obstacles import feed_from_dict
    from sensor_msgs import point_cloud2
    from std_msgs.msg import Header
    from test_mission_tracks import box_points, person_points
    tf = tf2_ros.Buffer()
    # The robot at (4, 1) in map, turned 90 deg: a cloud point (x, y) is (4 - y, 1 + x) in map.
    tf.set_transform_static(make_transform(rospy.Time(0), "map", "ppl_feed_base", 4.0, 1.0, math.pi / 2), "test")
    feed = feed_from_dict(tf, "map", {"topic": "/ppl_feed/points", "tracks_topic": "/ppl_feed/tracks"})
    got = []
    sub = rospy.Subscriber("/ppl_feed/tracks", TrackArray, got.append)
    try:
        assert wait_for(lambda: feed.tracks_out.pub.get_num_connections() > 0, 10)
        rng = np.random.default_rng(2)
        sensor = np.array([4.0, 1.0])
        start, vel = np.array([-1.0, 5.0]), np.array([1.0, 0.0])
        stamps = []
        for k in range(40):
            t = k * 0.1
            world = np.vstack([person_points(start + vel * t, sensor=sensor, rng=rng),
                               box_points((6.0, 6.0), sensor=sensor, rng=rng)])
            local = np.c_[world[:, 1] - 1.0, 4.0 - world[:, 0], np.zeros(len(world))]
            stamps.append(rospy.Time(100, k * 100_000_000))
            feed._on_cloud(point_cloud2.create_cloud_xyz32(Header(stamp=stamps[-1], frame_id="ppl_feed_base"),
                                                          local.tolist()))
        assert wait_for(lambda: len(got) == 40, 10), len(got)
        assert [m.header.stamp for m in got] == stamps and {m.header.frame_id for m in got} == {"map"}
        assert got[0].tracks == []                # not moving yet: nothing, but an array all the same
        assert all(len(m.tracks) <= 1 for m in got)
        last = got[-1].tracks
        assert len(last) == 1
        truth = start + vel * 3.9
        assert math.hypot(last[0].position.x - truth[0], last[0].position.y - truth[1]) < 0.3
        assert math.hypot(last[0].velocity.x - vel[0], last[0].velocity.y - vel[1]) < 0.15
        first = next(k for k, m in enumerate(got) if m.tracks)
        assert first <= 20                         # moving within 2 s of walking
        assert all(m.tracks for m in got[first:])
    finally:
        sub.unregister()
        feed.close()


@pytest.fixture(autouse=True)
def _helpers_on_path():
    """test_mission_tracks (test/unit) lends its synthetic lidar returns."""
    import sys
    unit = os.path.join(ROOT, "test", "unit")
    if unit not in sys.path:
        sys.path.insert(0, unit)
    yield
