"""Robot-shaped move_base configurations of a ROS user (issue 28, item 6; test/configs/): the
Husky-like (plugin-style, TrajectoryPlannerROS and DWA side by side, a front/scan source), the
Jackal-like (plugins beside old-style keys, TrajectoryPlannerROS only, a sensor_frame) and the
TurtleBot3-like (pre-Hydro) files load into our move_base with nothing renamed, with the real
stack's warnings and exactly the expected ignored names; scripts/bench_navigation --nav-params
drives two goals on the Husky-like files and prints move_base's refusal of a configuration
whose local planner is not implemented."""
import json
import os
import subprocess

import pytest
import yaml
from user_configs import TURTLEBOT3_IGNORED, nav_params_args, specs

from coverage_nav.robot_config import load_robot_config
from coverage_nav.ros.user_nav_params import footprint_notes, for_simulator, load_files, load_robot, start_up

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def _delete(ros, ns):
    subprocess.run(["rosparam", "delete", ns], env=ros.env, capture_output=True)


def _trajectory_planner_names(robot, name):
    """TrajectoryPlannerROS's section of a file: move_base runs DWA, so every name is ignored."""
    with open(dict((os.path.basename(p), p) for _, p in specs(robot))[name]) as f:
        return {f"TrajectoryPlannerROS/{k}" for k in yaml.safe_load(f)["TrajectoryPlannerROS"]}


def _deprecated(pairs):
    return [f"WARN: Parameter {old} is deprecated. Please use the name {new} instead." for old, new in pairs]


def _pre_hydro_unused():
    return [f'WARN: {cm}: Pre-Hydro parameter "{name}" unused since "plugins" is provided'
            for cm in ("global_costmap", "local_costmap") for name in ("static_map", "map_type")]


ROBOT_FOOTPRINT = "[0.42, 0.44] [-0.42, 0.44] [-0.42, -0.44] [0.42, -0.44]"   # /robot's, padded 0.02
# Per robot-shaped configuration: move_base's warnings but the ignored list, the ignored names,
# the effective values that show nothing was renamed, and what the simulator supplies.
USER_CONFIGS = {
    "husky_like": (
        _deprecated([("max_trans_vel", "max_vel_trans"), ("max_rot_vel", "max_vel_theta"),
                     ("min_rot_vel", "min_vel_theta"), ("min_trans_vel", "min_vel_trans")]),
        lambda: _trajectory_planner_names("husky_like", "planner.yaml") | {
            "DWAPlannerROS/acc_lim_th", "DWAPlannerROS/min_trans_vel", "recovery_behaviour_enabled",
            "global_costmap/static/subscribe_to_updates", "local_costmap/static/map_topic",
            "local_costmap/static/subscribe_to_updates"},
        {"global_costmap/footprint": ROBOT_FOOTPRINT, "local_costmap/footprint": ROBOT_FOOTPRINT,
         "local_costmap/obstacles_laser/laser/topic": "front/scan", "DWAPlannerROS/max_vel_theta": "1",
         "DWAPlannerROS/min_vel_theta": "0.3", "DWAPlannerROS/max_vel_x": "0.8",
         "local_costmap/plugins": "obstacles_laser costmap_2d::ObstacleLayer, inflation costmap_2d::InflationLayer",
         "NavfnROS/default_tolerance": "0.1"},
        (["front/scan:=/scan_bounded"], [])),
    "jackal_like": (
        _pre_hydro_unused(),
        lambda: _trajectory_planner_names("jackal_like", "base_local_planner_params.yaml") | {
            "cost_factor", "neutral_cost", "lethal_cost"} | {
            f"{cm}/{n}" for cm in ("global_costmap", "local_costmap") for n in (
                "meter_scoring", "obstacle_range", "origin_z", "publish_voxel_map", "raytrace_range",
                "z_resolution", "z_voxels")},
        {"global_costmap/footprint": "[-0.3, -0.25] [-0.3, 0.25] [0.3, 0.25] [0.3, -0.25]",
         "local_costmap/obstacles_layer/scan/topic": "front/scan",
         "local_costmap/obstacles_layer/scan/sensor_frame": "front_laser",
         "global_costmap/plugins": "static_layer costmap_2d::StaticLayer, obstacles_layer costmap_2d::ObstacleLayer, "
                                   "inflater_layer costmap_2d::InflationLayer",
         "local_costmap/inflater_layer/inflation_radius": "0.3"},
        (["front/scan:=/scan_bounded"], ["front_laser"])),
    "turtlebot3_like": (
        ['WARN: global_costmap: Parameter "plugins" not provided, loading pre-Hydro parameters',
         'WARN: local_costmap: Parameter "plugins" not provided, loading pre-Hydro parameters',
         *_deprecated([("rot_stopped_vel", "theta_stopped_vel")])],
        lambda: {entry.split(" (")[0] for entry in TURTLEBOT3_IGNORED},
        {"global_costmap/footprint": "[-0.21, -0.16] [-0.21, 0.16] [0.09, 0.16] [0.09, -0.16]",
         "local_costmap/obstacle_layer/scan/topic": "scan", "local_costmap/robot_base_frame": "base_footprint"},
        (["scan:=/scan_bounded"], ["base_footprint", "base_scan"])),
}


@pytest.mark.parametrize("robot", sorted(USER_CONFIGS))
def test_robot_shaped_configs_load_with_nothing_renamed(ros, robot):
    """Each robot's files as its move_base.launch loads them (the DWA choice of its launch file's
    <param>s in a file of its own): move_base takes them, warns as the real stack does, lists
    in one warning exactly what it does not use, and reads the files' own names and values."""
    import rospy
    ns = f"/user_{robot}"
    warnings, ignored, values, (remaps, frames) = USER_CONFIGS[robot]
    try:
        load_robot(ros.env)
        load_files(ros.env, specs(robot), ns)
        if robot == "turtlebot3_like":  # its launch file's <param>, as the test above sets it
            subprocess.run(["rosparam", "set", f"{ns}/move_base/base_local_planner",
                            "dwa_local_planner/DWAPlannerROS"], env=ros.env, check=True)
        verdict = start_up(ros.env, ns)
        assert not verdict.refused, verdict.messages
        listed = [m for m in verdict.messages if "ignored parameters" in m]
        assert len(listed) == 1, verdict.messages
        assert [m for m in verdict.messages if m not in listed] == warnings
        names = [entry.split(" (")[0] for entry in listed[0].split("node): ", 1)[1].split(", ")]
        assert len(names) == len(set(names)) and set(names) == ignored(), sorted(set(names) ^ ignored())
        assert {k: verdict.values.get(k) for k in values} == values
        user = for_simulator(rospy.get_param(f"{ns}/move_base"), ns)
        assert user.remaps == [f"{ns}/{r}" for r in remaps] and user.frames == frames and not user.unserved
        # The Jackal's and TurtleBot3's own footprints are smaller than the body the simulator drives.
        notes = footprint_notes(verdict.values, load_robot_config().footprint)
        assert len(notes) == (0 if robot == "husky_like" else 2), notes
    finally:
        _delete(ros, ns)


def _bench(args, timeout):
    return subprocess.run([os.environ.get("PYTHON", "python3"), os.path.join(ROOT, "scripts", "bench_navigation"),
                           *args], cwd=ROOT, capture_output=True, text=True, timeout=timeout)


@pytest.mark.timeout(300)
def test_bench_navigation_drives_two_goals_on_a_husky_like_config():
    """bench_navigation --nav-params: the Husky-like files in place of config/navigation/, the
    front/scan source remapped onto the simulator's scan, two goals in circuit (32 s wall here)."""
    out = _bench([*nav_params_args("husky_like"), "--goals", "2", "--json"], 280)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    assert "WARN: Parameter max_rot_vel is deprecated. Please use the name max_vel_theta instead." in out.stdout
    assert "remapped for the simulator: /front/scan:=/scan_bounded" in out.stdout
    figures = json.loads(out.stdout.strip().splitlines()[-1])
    assert figures["goals"] == 2 and figures["success_rate"] >= 0.5, figures
    assert figures["collisions"] == 0 and figures["time_to_goal_ratio"] < 3.0, figures
    assert len(figures["nav_params"]) == len(specs("husky_like")), figures


@pytest.mark.timeout(200)
def test_bench_navigation_prints_the_refusal_and_drives_nothing():
    """The Jackal-like files without the DWA choice: move_base's default local planner,
    TrajectoryPlannerROS, is refused before the simulator starts; the bench says so and exits 1."""
    out = _bench([*nav_params_args("jackal_like", leave_out=("planners.yaml",)), "--goals", "2", "--json"], 180)
    assert out.returncode == 1, out.stdout[-3000:] + out.stderr[-3000:]
    fatal = [line for line in out.stdout.splitlines() if line.strip().startswith("FATAL: ")]
    assert len(fatal) == 1, out.stdout
    assert "move_base: refusing to start: /move_base/base_local_planner: " in fatal[0], fatal
    assert "'base_local_planner/TrajectoryPlannerROS' is not implemented here" in fatal[0], fatal
    assert "bench_navigation: move_base refuses this configuration" in out.stderr
    assert "success_rate" not in out.stdout
