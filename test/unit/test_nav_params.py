"""A user's own move_base configuration (coverage_nav.nav_params, bench_navigation --nav-params):
bad NS=FILE arguments are refused in one line naming them before any roscore starts, and the
observation sources, remaps and missing frames are read from the parameter tree as costmap_2d
reads it (plugin-style and pre-Hydro costmaps)."""
import pytest
import yaml
from test_bad_input_args import tool
from user_configs import specs

from coverage_nav.nav_params import (NavParamsError, body_outside, footprint_points, missing_frames,
                                     observation_sources, parse_nav_params, sensor_remaps)


@pytest.mark.parametrize("content,arg,message", [
    (None, "move_base", "'move_base': expected NS=FILE (e.g. move_base=planner.yaml)"),
    (None, "move_base=missing.yaml", "'move_base=missing.yaml': missing.yaml: no such file"),
    ("a: [1, 2\n", "move_base=f.yaml", "'move_base=f.yaml': f.yaml: not YAML at line 2"),
    ("- 1\n- 2\n", "move_base=f.yaml", "f.yaml: the top level must be a mapping of parameter names, not list"),
    ("a: 1\n", "move base=f.yaml", "namespace 'move base' is not a ROS name"),
    ("DWAPlannerROS:\n  1: 0.5\n", "move_base=f.yaml", "f.yaml: DWAPlannerROS/1: parameter names must be strings"),
    ("a: 1\n", "=f.yaml", "namespace '' is not a ROS name"),
])
def test_bench_navigation_refuses_a_bad_nav_params_argument_in_one_line(tmp_path, content, arg, message):
    if content is not None:
        (tmp_path / "f.yaml").write_text(content)
    proc = tool("bench_navigation", ["--nav-params", arg, "--goals", "1"], tmp_path, timeout=60)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert lines[-1].startswith("bench_navigation: error: argument --nav-params: "), proc.stderr
    assert message in lines[-1], proc.stderr
    assert "Traceback" not in proc.stderr


def test_bench_navigation_refuses_nav_params_without_the_simulator(tmp_path):
    (tmp_path / "f.yaml").write_text("a: 1\n")
    for extra in (["--no-sim"], ["--controller", "rl"]):
        proc = tool("bench_navigation", ["--nav-params", "move_base=f.yaml", *extra], tmp_path)
        assert proc.returncode == 2 and "--nav-params configures move_base on the simulator" in proc.stderr


def test_rosparam_angle_tags_are_yaml_here_too(tmp_path):
    path = tmp_path / "angles.yaml"
    path.write_text("yaw_goal_tolerance: !degrees 10\nmax_vel_theta: rad(1.0)\n")
    assert parse_nav_params(f"move_base/DWAPlannerROS={path}") == ("move_base/DWAPlannerROS", str(path))


def _tree(robot):
    """The move_base tree that `rosparam load FILE NS` of each of ``robot``'s files gives:
    dictionaries merge key by key, later values win."""
    tree = {"move_base": {}}
    for ns, path in specs(robot):
        node = tree
        for part in filter(None, ns.split("/")):
            node = node.setdefault(part, {})
        with open(path) as f:
            _merge(node, yaml.safe_load(f))
    return tree["move_base"]


def _merge(into, new):
    for k, v in new.items():
        if isinstance(v, dict) and isinstance(into.get(k), dict):
            _merge(into[k], v)
        else:
            into[k] = v


SIM = {"LaserScan": "/scan_bounded", "PointCloud2": "/points_2d_bounded"}


def test_plugin_style_sources_are_found_in_their_layers_and_remapped():
    tree = _tree("husky_like")
    sources = observation_sources(tree)
    assert [s.params for s in sources] == ["global_costmap/obstacles_laser/laser", "local_costmap/obstacles_laser/laser"]
    assert {(s.topic, s.data_type, s.sensor_frame) for s in sources} == {("front/scan", "LaserScan", "")}
    assert sensor_remaps(sources, SIM) == (["/front/scan:=/scan_bounded"], [])
    assert sensor_remaps(sources, SIM, "/robot1/") == (["/robot1/front/scan:=/scan_bounded"], [])
    assert missing_frames(tree, sources, ("map", "odom", "base_link")) == []


def test_pre_hydro_sources_sit_at_the_costmap_level_and_name_their_frames():
    tree = _tree("turtlebot3_like")
    sources = observation_sources(tree)
    assert [s.params for s in sources] == ["global_costmap/scan", "local_costmap/scan"]
    assert sensor_remaps(sources, SIM) == (["/scan:=/scan_bounded"], [])
    assert missing_frames(tree, sources, ("map", "odom", "base_link")) == ["base_footprint", "base_scan"]


def test_a_source_without_a_simulated_type_is_left_unserved_and_defaults_follow_costmap_2d():
    tree = {"local_costmap": {"plugins": [{"name": "obs", "type": "costmap_2d::VoxelLayer"},
                                          {"name": "inf", "type": "costmap_2d::InflationLayer"}],
                              "obs": {"observation_sources": "bump cloud",
                                      "cloud": {"data_type": "PointCloud2", "topic": "/points"}}}}
    sources = observation_sources(tree)
    assert [(s.topic, s.data_type) for s in sources] == [("bump", "PointCloud"), ("/points", "PointCloud2")]
    remaps, unserved = sensor_remaps(sources, SIM)
    assert remaps == ["/points:=/points_2d_bounded"] and [s.topic for s in unserved] == ["bump"]


def test_nav_params_error_is_a_value_error_naming_the_argument():
    with pytest.raises(NavParamsError, match="'x=y': y: no such file"):
        parse_nav_params("x=y")


def test_a_footprint_smaller_than_the_simulated_body_is_measured_side_by_side():
    body = [(0.40, 0.42), (-0.40, 0.42), (-0.40, -0.42), (0.40, -0.42)]
    small = footprint_points("[-0.3, -0.25] [-0.3, 0.25] [0.3, 0.25] [0.3, -0.25]")
    assert small == [(-0.3, -0.25), (-0.3, 0.25), (0.3, 0.25), (0.3, -0.25)]
    assert body_outside(small, body) == {"front": 0.1, "back": 0.1, "left": 0.17, "right": 0.17}
    assert body_outside(footprint_points("[0.42, 0.44] [-0.42, 0.44] [-0.42, -0.44] [0.42, -0.44]"), body) == {}
    # within the centimetre of tolerance at the front, 2 cm short on the left
    assert body_outside([(0.395, 0.40), (-0.5, 0.40), (-0.5, -0.42), (0.395, -0.42)], body) == {"left": 0.02}
