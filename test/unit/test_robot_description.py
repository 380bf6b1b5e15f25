"""config/robot.yaml is the only place that holds the robot's physical facts: no other config or
launch file restates one (by its name, or by one of its distinctive figures), every launch file
that starts a node reading the robot includes launch/robot.launch, and the loaders derive the
figures the nodes use (half sizes, circumradius, coverage radius) from it."""
import glob
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import yaml

from coverage_nav.coordinator.config import MissionConfig, give_way_config
from coverage_nav.robot_config import RobotConfigError, load_robot_config, robot_config_from_dict

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
ROBOT_YAML = os.path.join(ROOT, "config", "robot.yaml")
ROBOT_DOC = yaml.safe_load(open(ROBOT_YAML))
ROBOT = load_robot_config(ROBOT_YAML)
# Nodes that read /robot: a launch file starting one must load the robot description.
ROBOT_READERS = {"cloud_filter", "move_base", "safety_limiter", "sim", "rl_controller",
                 "coordinator", "coverage_monitor", "coverage_planner"}


def config_files():
    files = glob.glob(os.path.join(ROOT, "config", "*.yaml")) + \
        glob.glob(os.path.join(ROOT, "config", "navigation", "*.yaml"))
    return sorted(f for f in files if os.path.abspath(f) != ROBOT_YAML)


def launch_files():
    return sorted(glob.glob(os.path.join(ROOT, "launch", "*.launch")))


def leaves(doc, path=()):
    """(key path, value) of every mapping entry, lists of scalars kept whole."""
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield (*path, str(k)), v
            yield from leaves(v, (*path, str(k)))
    elif isinstance(doc, list):
        for v in doc:
            yield from leaves(v, path)


def launch_leaves(path):
    """(key path, value) of a launch file: <param>, <arg> defaults/values and inline <rosparam>."""
    for el in ET.parse(path).iter():
        name = el.get("name")
        if el.tag == "param" and name is not None and "$(" not in el.get("value", "$("):
            yield tuple(name.split("/")), yaml.safe_load(el.get("value"))
        elif el.tag == "arg" and name is not None:
            for attr in ("default", "value"):
                if el.get(attr) is not None and "$(" not in el.get(attr):
                    yield (name,), yaml.safe_load(el.get(attr))
        elif el.tag == "rosparam" and (el.text or "").strip():
            yield from leaves(yaml.safe_load(el.text))


def distinctive_figures():
    """The robot's figures (and those derived from its footprint) that are no round number:
    one of them anywhere else is a restatement, whatever its name."""
    r = ROBOT
    figures = [r.half_length, r.half_width, r.circumradius, r.coverage_radius, r.body_height,
               2 * r.half_length, 2 * r.half_width] + [abs(v) for v in r.footprint.ravel()]
    return sorted({round(f, 6) for f in figures if abs(f * 10 - round(f * 10)) > 1e-6})


def lidar_band():
    """The lidar's range band under its own and pointcloud_to_laserscan's names."""
    lidar = ROBOT_DOC["lidar"]
    return {"min_range": lidar["min_range"], "max_range": lidar["max_range"],
            "range_min": lidar["min_range"], "range_max": lidar["max_range"]}


def restatements(items):
    """Entries that restate the robot: a robot.yaml key's name (top level, or under `lidar`),
    the lidar's range band or frame, a distinctive figure, or the footprint itself."""
    top = set(ROBOT_DOC) - {"lidar"}
    lidar, band = set(ROBOT_DOC["lidar"]), lidar_band()
    figures = distinctive_figures()
    for key, value in items:
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if key[-1] in top or (len(key) > 1 and key[-2] == "lidar" and key[-1] in lidar):
            yield "/".join(key), value
        elif number and (round(abs(value), 6) in figures or band.get(key[-1]) == value):
            yield "/".join(key), value
        elif value == ROBOT_DOC["footprint"] or value == ROBOT_DOC["lidar"]["frame_id"]:
            yield "/".join(key), value


def test_the_distinctive_figures_are_the_footprints_and_the_coverage_radius():
    # 0.80 x 0.84 m footprint: 0.42 half width, 0.84 width, 0.58 circumradius = r_c; 0.37 body.
    assert distinctive_figures() == pytest.approx([0.37, 0.42, 0.58, 0.84], abs=1e-9)


@pytest.mark.parametrize("path", config_files(), ids=os.path.basename)
def test_no_config_file_restates_the_robot(path):
    doc = yaml.safe_load(open(path)) or {}
    assert list(restatements(leaves(doc))) == [], f"{path} restates config/robot.yaml"


@pytest.mark.parametrize("path", launch_files(), ids=os.path.basename)
def test_no_launch_file_restates_the_robot(path):
    assert list(restatements(launch_leaves(path))) == [], f"{path} restates config/robot.yaml"


def test_restatements_are_caught_by_name_and_by_figure():
    # The check itself: a footprint copy, a limit under its name, r_c under another name.
    fake = {"footprint": ROBOT_DOC["footprint"], "DWAPlannerROS": {"max_vel_x": 1.0},
            "mission": {"disc_radius": 0.58, "lidar": {"rate": 10.0}}, "turn_clearance": 0.66,
            "filter": {"body_min_y": -0.42, "range_max": 35.0, "max_range": 15.0, "sensor": "os_sensor"}}
    found = dict(restatements(leaves(fake)))
    assert set(found) == {"footprint", "DWAPlannerROS/max_vel_x", "mission/disc_radius", "mission/lidar/rate",
                          "filter/body_min_y", "filter/range_max", "filter/sensor"}


@pytest.mark.parametrize("path", launch_files(), ids=os.path.basename)
def test_launch_files_that_start_a_robot_reader_include_robot_launch(path):
    root = ET.parse(path).getroot()
    readers = {n.get("type") for n in root.iter("node")} & ROBOT_READERS
    includes = {os.path.basename(i.get("file", "")) for i in root.iter("include")}
    if readers:
        assert "robot.launch" in includes, f"{path} starts {sorted(readers)} without launch/robot.launch"
    loads = [r for r in root.iter("rosparam") if r.get("file", "").endswith("robot.yaml")]
    if os.path.basename(path) != "robot.launch":
        assert loads == [], f"{path} loads config/robot.yaml itself: include launch/robot.launch"


def test_robot_launch_loads_robot_yaml_onto_slash_robot():
    root = ET.parse(os.path.join(ROOT, "launch", "robot.launch")).getroot()
    (load,) = list(root.iter("rosparam"))
    assert load.get("ns") == "/robot" and load.get("file").endswith("config/robot.yaml")


def test_the_parameter_server_form_reads_as_the_file():
    from_params = robot_config_from_dict(yaml.safe_load(open(ROBOT_YAML)))
    assert np.array_equal(from_params.footprint, ROBOT.footprint)
    assert from_params.lidar == ROBOT.lidar and from_params.max_vel_x == ROBOT.max_vel_x
    with pytest.raises(RobotConfigError, match="/robot: field 'max_vel_x'"):
        robot_config_from_dict({**ROBOT_DOC, "max_vel_x": -1.0})
    with pytest.raises(RobotConfigError, match="launch/robot.launch"):
        robot_config_from_dict(None)


def test_derived_figures_follow_the_footprint():
    assert (ROBOT.half_length, ROBOT.half_width) == pytest.approx((0.40, 0.42), abs=1e-12)
    assert ROBOT.circumradius == pytest.approx(0.58, abs=1e-12)
    # A wider robot: every derived figure of the coordinator follows, nothing is restated.
    wide = robot_config_from_dict({**ROBOT_DOC, "footprint": [[0.5, 0.6], [-0.5, 0.6], [-0.5, -0.6], [0.5, -0.6]]})
    cfg = MissionConfig.from_dict({}, wide)
    assert (cfg.robot_half_length, cfg.robot_half_width) == pytest.approx((0.5, 0.6), abs=1e-12)
    assert cfg.robot_circumradius == pytest.approx(np.hypot(0.5, 0.6), abs=1e-12)
    gw = give_way_config({}, wide)
    assert gw.give_way_edge_clearance == pytest.approx(0.6, abs=1e-12) and gw.robot_half_width == 0.6


def test_robot_keys_and_the_old_name_are_refused_in_the_coordinator_config():
    with pytest.raises(ValueError, match="coverage_radius.*robot description"):
        MissionConfig.from_dict({"coverage_radius": 0.58})
    with pytest.raises(ValueError, match="robot_radius.*lane_offset"):
        MissionConfig.from_dict({"robot_radius": 0.53})
    with pytest.raises(ValueError, match="give_way_edge_clearance"):
        give_way_config({"give_way_edge_clearance": 0.42})


def test_clearances_and_rates_in_other_configs_fit_the_robot():
    """Values chosen as the robot plus a margin, or at most its limits: a new robot.yaml that
    outgrows them fails here instead of on a mission."""
    load = lambda *p: yaml.safe_load(open(os.path.join(ROOT, "config", *p)))  # noqa: E731
    coord, rl = load("coordinator.yaml"), load("rl_controller.yaml")
    m, gw = coord["mission"], coord["give_way"]
    r = ROBOT
    assert r.circumradius < m["turn_clearance"] <= m["corner_turn_clearance"] <= r.circumradius + 0.2
    for key in ("lane_offset", "headland_offset", "obstacle_clearance", "unstick_half"):
        assert r.half_width < m[key] <= r.half_width + 0.15, key
    assert r.half_width < gw["give_way_obstacle_clearance"] <= r.half_width + 0.15
    assert m["arc_rate"] <= r.max_vel_theta and gw["give_way_turn_speed"] <= r.max_vel_theta
    assert gw["give_way_speed"] <= r.max_vel_x and gw["give_way_brake"] <= r.acc_lim_x
    assert rl["min_rotate_vel"] < rl["max_rotate_vel"] <= r.max_vel_theta
    dwa = load("navigation", "dwa.yaml")["DWAPlannerROS"]
    assert -r.max_vel_x <= dwa["min_vel_x"] <= 0.0 and dwa["min_vel_theta"] < r.max_vel_theta
    # move_base's rule for the aggressive reset: 4 x the circumradius.
    reset = load("navigation", "move_base.yaml")["aggressive_reset"]["reset_distance"]
    assert reset == pytest.approx(4 * r.circumradius, abs=0.01)
    # The mission's global inflation stops short of the lanes: they are driven on their line.
    inflation = load("navigation_mission.yaml")["global_costmap"]["inflation_layer"]["inflation_radius"]
    assert r.half_width < inflation < m["lane_offset"]
