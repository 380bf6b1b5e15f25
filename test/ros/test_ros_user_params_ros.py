"""A ROS user's parameters (issue 28, item 1): move_base started with a configuration in the
shape of a TurtleBot3-like robot's navigation package (test/configs/turtlebot3_like: a
plugin-less costmap_common and DWA, loaded as its move_base.launch loads them; written for
the tests, not copied) comes up, saying in one
warning which parameters it does not use and in the real stack's words which names are
deprecated; one with a local planner that is not implemented refuses to start, naming it; and
our own launch files' parameters keep the effective values they had before the parameters took
ros-planning/navigation's names and defaults (move_base / localizer --print-params)."""
import os
import subprocess
import time

import pytest
import yaml
from user_configs import TURTLEBOT3_IGNORED as IGNORED, specs

from coverage_nav.ros.user_nav_params import load_files

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def _load(ros, ns, files, tmp_path):
    """rosparam load FILE NS for each (file name, content, NS below `ns`), as move_base.launch does."""
    for name, content, sub in files:
        path = tmp_path / name
        path.write_text(yaml.safe_dump(content))
        subprocess.run(["rosparam", "load", str(path), f"{ns}/{sub}".rstrip("/") or "/"], env=ros.env, check=True)


def _user_config(ros, ns, local_planner):
    """The TurtleBot3-like files of test/configs/turtlebot3_like (a plugin-less costmap_common,
    global/local costmap files with static_map, DWA with lateral limits at 0) as its
    move_base.launch loads them, and its launch file's local planner <param>."""
    load_files(ros.env, specs("turtlebot3_like"), ns)
    subprocess.run(["rosparam", "set", f"{ns}/move_base/base_local_planner", local_planner], env=ros.env, check=True)


def _full_log(ros, name):
    with open(os.path.join(ros.home, name + ".log")) as f:
        return f.read()


def _wait_for(predicate, timeout):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return True
        time.sleep(0.2)
    return False


def _delete(ros, ns):
    subprocess.run(["rosparam", "delete", ns], env=ros.env, capture_output=True)


def test_turtlebot3_like_config_comes_up_and_lists_what_it_ignores(ros):
    # In a namespace of its own (as <group ns>): its action and topics cannot meet other tests'.
    ns = "/user_tb3"
    _user_config(ros, ns, "dwa_local_planner/DWAPlannerROS")
    try:
        import actionlib
        import rospy
        from move_base_msgs.msg import MoveBaseAction
        proc = ros.spawn(["rosrun", "coverage_nav", "move_base"], "tb3_move_base",
                         {"ROS_NAMESPACE": ns, "ROSCONSOLE_STDOUT_LINE_BUFFERED": "1"})
        # It comes up: its action server where the namespace puts it.
        client = actionlib.SimpleActionClient(f"{ns}/move_base", MoveBaseAction)
        assert client.wait_for_server(rospy.Duration(60)), _full_log(ros, "tb3_move_base")
        assert _wait_for(lambda: "move_base: ready" in _full_log(ros, "tb3_move_base"), 10)
        assert proc.poll() is None
        log = _full_log(ros, "tb3_move_base")
        # One warning lists the unused parameters, each once.
        lines = [line for line in log.splitlines() if "ignored parameters" in line]
        assert len(lines) == 1, log
        assert f"{ns}/move_base: ignored parameters (set, but not used by this node): " in lines[0]
        for name in IGNORED:
            assert lines[0].count(name) == 1, (name, lines[0])
        listed = lines[0].split("node): ", 1)[1]
        assert listed.count(", ") + 1 == len(IGNORED), lines[0]
        # The real stack's own words: the pre-Hydro costmaps, a deprecated DWA name.
        assert 'global_costmap: Parameter "plugins" not provided, loading pre-Hydro parameters' in log
        assert 'local_costmap: Parameter "plugins" not provided, loading pre-Hydro parameters' in log
        assert "Parameter rot_stopped_vel is deprecated. Please use the name theta_stopped_vel instead." in log
        # What it read: the TurtleBot3-like values, not ours.
        out = subprocess.run(["rosrun", "coverage_nav", "move_base", "--print-params"], env=dict(ros.env, ROS_NAMESPACE=ns),
                             capture_output=True, text=True, timeout=30)
        values = dict(line.split(": ", 1) for line in out.stdout.splitlines() if ": " in line)
        assert values["global_costmap/plugins"] == ("static_layer costmap_2d::StaticLayer, obstacle_layer "
                                                   "costmap_2d::ObstacleLayer, inflation_layer costmap_2d::InflationLayer")
        assert values["local_costmap/obstacle_layer/scan/obstacle_range"] == "2.5"
        assert values["local_costmap/obstacle_layer/scan/sensor_frame"] == "base_scan"
        assert values["global_costmap/inflation_layer/inflation_radius"] == "0.8"
        assert values["DWAPlannerROS/max_vel_x"] == "0.2" and values["DWAPlannerROS/min_vel_theta"] == "1.2"
        assert values["DWAPlannerROS/sim_period"] == "0.1"
    finally:
        _delete(ros, ns)


def test_a_local_planner_that_is_not_implemented_is_refused(ros):
    ns = "/user_teb"
    _user_config(ros, ns, "teb_local_planner/TebLocalPlannerROS")
    try:
        out = subprocess.run(["rosrun", "coverage_nav", "move_base"], env=dict(ros.env, ROS_NAMESPACE=ns),
                             capture_output=True, text=True, timeout=30)
        assert out.returncode != 0
        assert "[FATAL]" in out.stdout + out.stderr
        assert (f"move_base: refusing to start: {ns}/move_base/base_local_planner: "
                "'teb_local_planner/TebLocalPlannerROS' is not implemented here (only dwa_local_planner/DWAPlannerROS)"
                ) in out.stderr, out.stderr
    finally:
        _delete(ros, ns)


@pytest.mark.parametrize("param,value", [("odom_model_type", "omni"), ("laser_model_type", "beam")])
def test_the_localizer_as_amcl_refuses_models_it_does_not_implement(ros, param, value):
    out = subprocess.run(["rosrun", "coverage_nav", "localizer", "__name:=amcl_refuses", f"_{param}:={value}"],
                         env=ros.env, capture_output=True, text=True, timeout=30)
    try:
        assert out.returncode != 0
        assert "[FATAL]" in out.stdout + out.stderr
        assert f"/amcl_refuses: refusing to start: /amcl_refuses/{param}: '{value}' is not implemented" in out.stderr, \
            out.stderr
    finally:
        _delete(ros, "/amcl_refuses")


PC2_TF = """
import rospy, tf2_ros
from coverage_nav.ros.conversions import make_transform
rospy.init_node("pc2_odom_tf")
tf = tf2_ros.TransformBroadcaster()
rate = rospy.Rate(20)
while not rospy.is_shutdown():
    tf.sendTransform(make_transform(rospy.Time.now(), "pc2_odom", "pc2_base", 0.0, 0.0, 0.0, 0.0))
    rate.sleep()
"""


def test_pointcloud2_sources_mark_between_their_obstacle_heights(ros, tmp_path):
    """A PointCloud2 source: points between its min/max_obstacle_height mark, higher than the
    layer's max_obstacle_height they only clear, outside the band they are dropped."""
    import actionlib
    import rospy
    from move_base_msgs.msg import MoveBaseAction
    from nav_msgs.msg import OccupancyGrid
    from sensor_msgs import point_cloud2
    from sensor_msgs.msg import PointCloud2
    from std_msgs.msg import Header
    ns = "/user_pc2"  # frames of its own too: pc2_odom -> pc2_base
    config = {"move_base": {
        "base_local_planner": "dwa_local_planner/DWAPlannerROS",
        "footprint": [[0.2, 0.2], [-0.2, 0.2], [-0.2, -0.2], [0.2, -0.2]],
        "DWAPlannerROS": {"max_vel_x": 0.5, "max_vel_theta": 1.0, "acc_lim_x": 1.0, "acc_lim_theta": 2.0},
        "global_costmap": {"global_frame": "pc2_odom", "robot_base_frame": "pc2_base", "plugins": [],
                           "width": 4.0, "height": 4.0, "origin_x": -2.0, "origin_y": -2.0},
        "local_costmap": {
            "global_frame": "pc2_odom", "robot_base_frame": "pc2_base", "rolling_window": True,
            "width": 4.0, "height": 4.0, "update_frequency": 5.0, "publish_frequency": 5.0,
            "plugins": [{"name": "obstacles", "type": "costmap_2d::ObstacleLayer"}],
            "obstacles": {"observation_sources": "points", "max_obstacle_height": 1.2,
                          "points": {"data_type": "PointCloud2", "topic": "points", "marking": True,
                                     "clearing": True, "min_obstacle_height": 0.1, "max_obstacle_height": 1.5,
                                     "obstacle_range": 3.0, "raytrace_range": 3.5}}}}}
    _load(ros, ns, [("pc2.yaml", config, "")], tmp_path)
    grids = []
    try:
        ros.spawn([os.environ.get("PYTHON", "/usr/bin/python3"), "-c", PC2_TF], "pc2_tf")
        proc = ros.spawn(["rosrun", "coverage_nav", "move_base"], "pc2_move_base", {"ROS_NAMESPACE": ns})
        client = actionlib.SimpleActionClient(f"{ns}/move_base", MoveBaseAction)
        assert client.wait_for_server(rospy.Duration(60)), _full_log(ros, "pc2_move_base")
        sub = rospy.Subscriber(f"{ns}/move_base/local_costmap/costmap", OccupancyGrid, grids.append)
        pub = rospy.Publisher(f"{ns}/points", PointCloud2, queue_size=2)
        assert _wait_for(lambda: pub.get_num_connections() > 0, 20)

        def occupied(grid, x, y):  # the cell of (x, y) or a neighbour (the point may lie on an edge)
            i = round((x - grid.info.origin.position.x) / grid.info.resolution)
            j = round((y - grid.info.origin.position.y) / grid.info.resolution)
            return any(grid.data[(j + dj) * grid.info.width + i + di] == 100 for di in (-1, 0) for dj in (-1, 0))

        def until(points, check):
            def once():
                pub.publish(point_cloud2.create_cloud_xyz32(Header(stamp=rospy.Time.now(), frame_id="pc2_base"), points))
                time.sleep(0.3)
                return bool(grids) and check(grids[-1])
            return _wait_for(once, 20)

        nan = float("nan")
        first = [(1.0, 0.0, 0.5), (0.0, -0.8, 0.5), (nan, 0.0, 0.5)]
        assert until(first, lambda g: occupied(g, 1.0, 0.0) and occupied(g, 0.0, -0.8)), _full_log(ros, "pc2_move_base")
        # Below the band, above it, above the layer's max (clears the ray through (0, -0.8)).
        second = [(1.0, 0.0, 0.5), (0.0, 1.0, 0.05), (-1.0, 0.0, 1.8), (0.0, -1.5, 1.3), (1.0, 1.0, 1.0)]
        assert until(second, lambda g: not occupied(g, 0.0, -0.8) and occupied(g, 1.0, 1.0)), _full_log(ros, "pc2_move_base")
        g = grids[-1]
        assert occupied(g, 1.0, 0.0) and occupied(g, 1.0, 1.0)
        assert not any(occupied(g, x, y) for x, y in ((0.0, 1.0), (-1.0, 0.0), (0.0, -1.5)))
        assert proc.poll() is None and "ignored parameters" not in _full_log(ros, "pc2_move_base")
        sub.unregister()
        pub.unregister()
    finally:
        _delete(ros, ns)


def _launch_params(ros, launch, args, node, ns, tmp_path):
    """The parameters `roslaunch launch args` would set, `node`'s and /robot, loaded with
    node's moved below `ns` (the session's /move_base stays untouched)."""
    dump = subprocess.run(["roslaunch", "--dump-params", os.path.join(ROOT, "launch", launch), *args],
                          env=ros.env, capture_output=True, text=True, check=True).stdout
    params = yaml.safe_load(dump)
    moved = {k.replace(f"/{node}/", f"{ns}/{node}/", 1): v for k, v in params.items() if k.startswith(f"/{node}/")}
    assert moved, dump
    moved.update({k: v for k, v in params.items() if k.startswith("/robot/")})
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(moved))
    subprocess.run(["rosparam", "load", str(path), "/"], env=ros.env, check=True)


def _effective(ros, exe, ns, node):
    out = subprocess.run(["rosrun", "coverage_nav", exe, f"__name:={node}", "--print-params"],
                         env=dict(ros.env, ROS_NAMESPACE=ns), capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "ignored parameters" not in out.stdout + out.stderr, out.stdout + out.stderr
    return dict(line.split(": ", 1) for line in out.stdout.splitlines() if ": " in line and not line.startswith("\x1b"))


def _golden(text):
    return dict(line.split(": ", 1) for line in text.strip("\n").splitlines())


# The effective values of our launch files before the parameters took ros-planning/navigation's
# names and defaults (commit d7277c3's --print-params), under the names used now
# (DWAPlannerROS/min_vel_theta was min_in_place_vel_theta, theta_stopped_vel rot_stopped_vel, and
# odom_topic sat in move_base's namespace). One value differs on purpose:
# global_costmap/track_unknown_space was 1; costmap_2d would copy it into the obstacle layer, so
# the file leaves it unset and the costs stay the same (gtest
# NavParams.TheGlobalMastersTrackUnknownSpaceLeavesItsCostsAlone). The local costmap's
# people_layer came later (moving tracks' predicted paths; gtest PeopleLayer.*).
NAVIGATION_LAUNCH = """
planner_frequency: 1
controller_frequency: 10
planner_patience: 5
controller_patience: 3
oscillation_timeout: 10
oscillation_distance: 0.5
max_planning_retries: -1
recovery_behavior_enabled: 1
recovery_behaviors[0]: conservative_reset clear reset_distance=3.000000
recovery_behaviors[1]: aggressive_reset clear reset_distance=2.320000
recovery_behaviors[2]: rotate_recovery rotate max_vel_theta=1.000000 acc_lim_theta=2.000000
recovery_behaviors[3]: backup_recovery backup backup_distance=0.500000 backup_speed=0.200000
global_costmap/global_frame: map
global_costmap/robot_base_frame: base_link
global_costmap/transform_tolerance: 0.5
global_costmap/update_frequency: 5
global_costmap/publish_frequency: 1
global_costmap/rolling_window: 0
global_costmap/track_unknown_space: 0
global_costmap/resolution: 0.05
global_costmap/footprint: [0.42, 0.44] [-0.42, 0.44] [-0.42, -0.44] [0.42, -0.44]
global_costmap/plugins: static_layer costmap_2d::StaticLayer, obstacle_layer costmap_2d::ObstacleLayer, keepout_layer coverage_nav::KeepOutLayer, inflation_layer costmap_2d::InflationLayer
global_costmap/static_layer/map_topic: /map
global_costmap/static_layer/track_unknown_space: 1
global_costmap/static_layer/lethal_cost_threshold: 100
global_costmap/static_layer/unknown_cost_value: -1
global_costmap/static_layer/trinary_costmap: 1
global_costmap/obstacle_layer/track_unknown_space: 0
global_costmap/obstacle_layer/observation_sources: scan
global_costmap/obstacle_layer/scan/topic: /scan_bounded
global_costmap/obstacle_layer/scan/data_type: LaserScan
global_costmap/obstacle_layer/scan/obstacle_range: 5
global_costmap/obstacle_layer/scan/raytrace_range: 6
global_costmap/obstacle_layer/scan/inf_is_valid: 1
global_costmap/obstacle_layer/scan/marking: 1
global_costmap/obstacle_layer/scan/clearing: 1
global_costmap/obstacle_layer/scan/expected_update_rate: 0.25
global_costmap/keepout_layer/topic: /coverage_area
global_costmap/inflation_layer/inflation_radius: 1
global_costmap/inflation_layer/cost_scaling_factor: 3
global_costmap/inflation_layer/inflate_unknown: 0
global_costmap/inflation_layer/inscribed_radius: 0.42
local_costmap/global_frame: odom
local_costmap/robot_base_frame: base_link
local_costmap/transform_tolerance: 0.5
local_costmap/update_frequency: 10
local_costmap/publish_frequency: 1
local_costmap/rolling_window: 1
local_costmap/track_unknown_space: 0
local_costmap/resolution: 0.05
local_costmap/width: 8
local_costmap/height: 8
local_costmap/origin_x: 0
local_costmap/origin_y: 0
local_costmap/footprint: [0.42, 0.44] [-0.42, 0.44] [-0.42, -0.44] [0.42, -0.44]
local_costmap/plugins: static_layer costmap_2d::StaticLayer, obstacle_layer costmap_2d::ObstacleLayer, keepout_layer coverage_nav::KeepOutLayer, people_layer coverage_nav::PeopleLayer, inflation_layer costmap_2d::InflationLayer
local_costmap/static_layer/map_topic: /map
local_costmap/static_layer/track_unknown_space: 0
local_costmap/static_layer/lethal_cost_threshold: 100
local_costmap/static_layer/unknown_cost_value: -1
local_costmap/static_layer/trinary_costmap: 1
local_costmap/obstacle_layer/track_unknown_space: 0
local_costmap/obstacle_layer/observation_sources: scan
local_costmap/obstacle_layer/scan/topic: /scan_bounded
local_costmap/obstacle_layer/scan/data_type: LaserScan
local_costmap/obstacle_layer/scan/obstacle_range: 5
local_costmap/obstacle_layer/scan/raytrace_range: 6
local_costmap/obstacle_layer/scan/inf_is_valid: 1
local_costmap/obstacle_layer/scan/marking: 1
local_costmap/obstacle_layer/scan/clearing: 1
local_costmap/obstacle_layer/scan/expected_update_rate: 0.25
local_costmap/keepout_layer/topic: /coverage_area
local_costmap/people_layer/topic: people/tracks
local_costmap/people_layer/horizon: 2
local_costmap/people_layer/stale_after: 0.5
local_costmap/people_layer/margin: 0.1
local_costmap/people_layer/max_speed: 3
local_costmap/inflation_layer/inflation_radius: 1
local_costmap/inflation_layer/cost_scaling_factor: 3
local_costmap/inflation_layer/inflate_unknown: 0
local_costmap/inflation_layer/inscribed_radius: 0.42
NavfnROS/allow_unknown: 1
NavfnROS/default_tolerance: 0
NavfnROS/use_dijkstra: 1
NavfnROS/neutral_cost: 50
NavfnROS/cost_factor: 3
NavfnROS/escape_distance: 0.5
DWAPlannerROS/odom_topic: /odom
DWAPlannerROS/max_vel_x: 1
DWAPlannerROS/min_vel_x: -0.3
DWAPlannerROS/max_vel_theta: 1
DWAPlannerROS/min_vel_theta: 0.2
DWAPlannerROS/acc_lim_x: 1
DWAPlannerROS/acc_lim_theta: 2
DWAPlannerROS/sim_time: 1.7
DWAPlannerROS/sim_granularity: 0.025
DWAPlannerROS/angular_sim_granularity: 0.1
DWAPlannerROS/vx_samples: 6
DWAPlannerROS/vth_samples: 20
DWAPlannerROS/sim_period: 0.1
DWAPlannerROS/path_distance_bias: 32
DWAPlannerROS/goal_distance_bias: 24
DWAPlannerROS/occdist_scale: 0.01
DWAPlannerROS/forward_point_distance: 0.325
DWAPlannerROS/reverse_penalty: 20
DWAPlannerROS/reverse_only_when_blocked: 1
DWAPlannerROS/rotate_to_heading_min_angle: 1
DWAPlannerROS/oscillation_reset_dist: 0.05
DWAPlannerROS/oscillation_reset_angle: 0.2
DWAPlannerROS/xy_goal_tolerance: 0.15
DWAPlannerROS/yaw_goal_tolerance: 0.1
DWAPlannerROS/latch_xy_goal_tolerance: 1
DWAPlannerROS/trans_stopped_vel: 0.1
DWAPlannerROS/theta_stopped_vel: 0.1
"""
# coverage.launch loads config/navigation_mission.yaml over them.
MISSION_OVERLAY = {
    "recovery_behaviors[0]": "backup_recovery backup backup_distance=0.300000 backup_speed=0.200000",
    "recovery_behaviors[1]": "conservative_reset clear reset_distance=3.000000",
    "recovery_behaviors[3]": "aggressive_reset clear reset_distance=2.320000",
    "global_costmap/inflation_layer/inflation_radius": "0.5",
    "global_costmap/inflation_layer/cost_scaling_factor": "10",
    "DWAPlannerROS/xy_goal_tolerance": "0.1",
}
LOCALIZATION_LAUNCH = """
min_particles: 500
max_particles: 5000
kld_err: 0.01
kld_z: 0.99
recovery_alpha_slow: 0.001
recovery_alpha_fast: 0.1
min_effective_fraction: 0.05
odom_model_type: diff-corrected
odom_alpha1: 0.02
odom_alpha2: 0.005
odom_alpha3: 0.01
odom_alpha4: 0.005
laser_model_type: likelihood_field
laser_z_hit: 0.8
laser_z_rand: 0.2
laser_sigma_hit: 0.1
laser_max_beams: 60
laser_min_range: -1
laser_max_range: -1
laser_likelihood_max_dist: 2
update_min_d: 0.1
update_min_a: 0.1
resample_interval: 1
recovery_candidates: 10
seed: 0
global_frame_id: map
odom_frame_id: odom
base_frame_id: base_link
transform_tolerance: 0.1
tf_broadcast: 1
initial_pose_x: 0
initial_pose_y: 0
initial_pose_a: 0
initial_cov_xx: 0.25
initial_cov_yy: 0.25
initial_cov_aa: 0.0685
"""


@pytest.mark.parametrize("launch,args,golden", [
    ("navigation.launch", [], _golden(NAVIGATION_LAUNCH)),
    ("coverage_sim.launch", ["localization:=amcl"], dict(_golden(NAVIGATION_LAUNCH), **MISSION_OVERLAY)),
], ids=["navigation", "coverage_sim"])
def test_our_move_base_parameters_keep_their_effective_values(ros, tmp_path, launch, args, golden):
    ns = "/effective_nav"
    try:
        _launch_params(ros, launch, args, "move_base", ns, tmp_path)
        values = _effective(ros, "move_base", ns, "move_base")
        assert {k: values.get(k) for k in golden} == golden
    finally:
        _delete(ros, ns)


@pytest.mark.parametrize("launch,args", [("localization.launch", []), ("coverage_sim.launch", ["localization:=amcl"])],
                         ids=["localization", "coverage_sim"])
def test_our_localizer_parameters_keep_their_effective_values_as_amcl(ros, tmp_path, launch, args):
    ns = "/effective_loc"
    try:
        _launch_params(ros, launch, args, "amcl", ns, tmp_path)  # launch/localization.launch names it amcl
        values = _effective(ros, "localizer", ns, "amcl")
        golden = _golden(LOCALIZATION_LAUNCH)
        assert {k: values.get(k) for k in golden} == golden
    finally:
        _delete(ros, ns)
