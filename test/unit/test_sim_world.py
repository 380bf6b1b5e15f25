"""World files, robot and simulator configs: every shipped file loads, bad ones are refused
with the file and the field named, and the YAML agrees with the declared defaults."""
import dataclasses
import filecmp
import glob
import os
import subprocess

import numpy as np
import pytest
import yaml

from coverage_nav.robot_config import RobotConfig, RobotConfigError, load_robot_config
from coverage_nav.sim.settings import SimConfig, SimConfigError, load_sim_config
from coverage_nav.world import WorldFormatError, load_world
from sim_helpers import ROOT, write_world

WORLDS = sorted(glob.glob(os.path.join(ROOT, "maps", "*.world.yaml")))


def test_scenario_worlds_exist():
    names = {os.path.basename(p).split(".")[0] for p in WORLDS}
    assert {"simple", "obstacle", "circuit", "dynamic"} <= names


@pytest.mark.parametrize("path", WORLDS, ids=os.path.basename)
def test_every_world_in_maps_loads_with_a_free_start_inside_the_area(path):
    robot = load_robot_config()
    world = load_world(path, robot.footprint)
    x0, x1, y0, y1 = world.map.extent
    assert (world.area[:, 0].min() >= x0 and world.area[:, 0].max() <= x1
            and world.area[:, 1].min() >= y0 and world.area[:, 1].max() <= y1)
    from matplotlib.path import Path
    assert Path(world.area).contains_point(world.start[:2])
    assert os.path.getsize(world.map.meta["image"]) < 400_000


def test_scenario_maps_are_regenerated_identically(tmp_path):
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "make_scenario_maps"),
                    "--out", str(tmp_path)], check=True, capture_output=True)
    made = sorted(os.listdir(tmp_path))
    assert len(made) == 12
    for name in made:
        assert filecmp.cmp(tmp_path / name, os.path.join(ROOT, "maps", name), shallow=False), name


def test_circuit_area_is_a_ring_around_the_mapped_fountain():
    world = load_world(os.path.join(ROOT, "maps", "circuit.world.yaml"))
    ix, iy = world.map.world_to_cell(10.0, 8.0)
    assert world.map.data[iy, ix] == 100           # the fountain is on the map
    assert world.map.height * 0.05 == pytest.approx(16.0) and world.map.width * 0.05 == pytest.approx(20.0)


def test_obstacle_world_box_is_not_on_the_map():
    world = load_world(os.path.join(ROOT, "maps", "obstacle.world.yaml"))
    box = world.obstacles[0]
    assert box.size == (1.5, 1.5, 1.5)
    ix, iy = world.map.world_to_cell(box.x, box.y)
    assert world.map.data[iy, ix] == 0


GOOD = {"robot": {"start": [0.0, 0.0, 0.0]}, "area": [[-2, -2], [2, -2], [2, 2], [-2, 2]]}
BAD = [
    ({"map": "nothere.yaml"}, "field 'map'"),
    ({"map": 3}, "field 'map'"),
    ({"robot": {"start": "abc"}}, "field 'robot.start'"),
    ({"robot": {"start": [0.0, 0.0]}}, "field 'robot.start' must be 3 numbers"),
    ({"robot": [1, 2, 3]}, "field 'robot' must be a mapping"),
    ({"area": []}, "field 'area'"),
    ({"area": [[0, 0], [2, 2], [2, 0], [0, 2]]}, "field 'area' is not a simple polygon"),
    ({"area": [[0, 0], [1, 1], [2, 2]]}, "field 'area'"),
    ({"area": [[0, 0], [30, 0], [30, 1]]}, "field 'area' reaches outside the map"),
    ({"robot": {"start": [5.0, 5.0, 0.0]}}, "field 'robot.start'"),            # in a wall
    ({"robot": {"start": [50.0, 0.0, 0.0]}}, "outside the map"),
    ({"obstacles": [{"type": "box", "x": 0.3, "y": 0, "size": [1, 1, 1]}]},
     "field 'robot.start' [0.0, 0.0, 0.0] puts the robot inside obstacles[0]"),
    ({"obstacles": [{"type": "pyramid", "x": 9, "y": 9}]}, "field 'obstacles[0].type'"),
    ({"obstacles": [{"type": "cylinder", "x": 9, "y": 9, "radius": 1, "height": 1},
                    {"type": "box", "x": 5, "y": 9, "size": [1, 2]}]}, "field 'obstacles[1].size' must be 3"),
    ({"obstacles": [{"type": "cylinder", "x": 9, "y": 9, "radius": -1, "height": 1}]},
     "field 'obstacles[0].radius'"),
    ({"obstacles": {"type": "box"}}, "field 'obstacles' must be a list"),
    ({"actors": [{"waypoints": [[1, 1]]}]}, "field 'actors[0].waypoints'"),
    ({"actors": [{"waypoints": [[1, 1], [1, 1]]}]}, "field 'actors[0].waypoints' must hold"),
    ({"actors": [{"waypoints": [[1, 1], ["a", 2]]}]}, "field 'actors[0].waypoints[1]'"),
    ({"actors": [{"waypoints": [[1, 1], [2, 2]], "speed": float("nan")}]}, "field 'actors[0].speed'"),
    ({"actors": [{"waypoints": [[1, 1], [2, 2]], "loop": "yes"}]}, "field 'actors[0].loop'"),
    ({"actors": [{"waypoints": [[1, 1], [2, 2]], "wait": [60]}]}, "field 'actors[0].wait' must be 2 numbers"),
    ({"actors": [{"waypoints": [[1, 1], [2, 2]], "wait": [1, -2]}]}, "field 'actors[0].wait' must be seconds >= 0"),
    ({"actors": [{"waypoints": [[1, 1], [2, 2]], "once": 1}]}, "field 'actors[0].once'"),
]


@pytest.mark.parametrize("fields,expected", BAD, ids=[b[1] for b in BAD])
def test_malformed_world_files_are_refused_naming_the_field(tmp_path, fields, expected):
    path = write_world(tmp_path, walls=[(4.0, 4.0, 6.0, 6.0)], **{**GOOD, **fields})
    robot = load_robot_config()
    with pytest.raises(WorldFormatError) as err:
        load_world(path, robot.footprint)
    assert str(err.value).startswith(path + ": ")
    assert expected in str(err.value)


def test_missing_and_non_mapping_world_files_are_refused(tmp_path):
    with pytest.raises(WorldFormatError, match="file not found"):
        load_world(str(tmp_path / "none.world.yaml"))
    (tmp_path / "list.world.yaml").write_text("[1, 2]\n")
    with pytest.raises(WorldFormatError, match="list.world.yaml: expected a mapping"):
        load_world(str(tmp_path / "list.world.yaml"))


def test_start_whose_footprint_touches_a_wall_is_refused_only_with_the_footprint(tmp_path):
    path = write_world(tmp_path, walls=[(0.3, -1.0, 1.0, 1.0)], **GOOD)
    load_world(path)                                    # the start point itself is free
    with pytest.raises(WorldFormatError, match="robot.start.*wall"):
        load_world(path, load_robot_config().footprint)


def _yaml_defaults_match(loaded, declared, prefix=""):
    for f in dataclasses.fields(declared):
        a, b = getattr(loaded, f.name), getattr(declared, f.name)
        if dataclasses.is_dataclass(b):
            _yaml_defaults_match(a, b, prefix + f.name + ".")
        elif isinstance(b, np.ndarray):
            assert np.allclose(a, b), prefix + f.name
        else:
            assert a == b, prefix + f.name


def test_config_yaml_files_agree_with_the_declared_defaults():
    _yaml_defaults_match(load_robot_config(), RobotConfig())
    _yaml_defaults_match(load_sim_config(), SimConfig())


def test_robot_config_holds_the_design_values():
    rc = load_robot_config()
    fp = rc.footprint
    assert np.ptp(fp[:, 0]) == pytest.approx(0.80) and np.ptp(fp[:, 1]) == pytest.approx(0.84)
    assert (rc.max_vel_x, rc.max_vel_theta, rc.acc_lim_x, rc.acc_lim_theta) == (1.0, 1.0, 1.0, 2.0)
    assert rc.coverage_radius == pytest.approx(rc.circumradius, abs=0.005)
    assert (rc.lidar.channels, rc.lidar.columns, rc.lidar.rate) == (32, 512, 10.0)
    assert rc.lidar.with_profile("128x2048").channels == 128
    assert (rc.lidar.min_range, rc.lidar.max_range, rc.lidar.vertical_fov) == (0.3, 35.0, (-45.0, 45.0))
    assert rc.lidar.mount[2] == 0.5


@pytest.mark.parametrize("text,field", [
    ("max_vel_x: -1.0\n", "field 'max_vel_x' must be > 0"),
    ("acc_lim_theta: fast\n", "field 'acc_lim_theta'"),
    ("lidar: {profile: 16x256}\n", "field 'lidar.profile'"),
    ("lidar: {vertical_fov: [10, -10]}\n", "field 'lidar.vertical_fov'"),
    ("footprint: [[0, 0], [1, 1], [1, 0], [0, 1]]\n", "field 'footprint'"),
    ("lidar: {mount: [0, 0, 0.1]}\n", "field 'lidar.mount'"),
])
def test_bad_robot_config_is_refused_naming_the_field(tmp_path, text, field):
    (tmp_path / "robot.yaml").write_text(text)
    with pytest.raises(RobotConfigError, match=field.replace("[", r"\[")):
        load_robot_config(str(tmp_path / "robot.yaml"))


@pytest.mark.parametrize("text,field", [
    ("dt: 0\n", "field 'dt' must be > 0"),
    ("seed: -3\n", "field 'seed'"),
    ("lidar: {dust_rate: 2}\n", "field 'lidar.dust_rate' must be <= 1"),
    ("odometry: {trans_noise: -0.1}\n", "field 'odometry.trans_noise'"),
    ("odometry: 3\n", "field 'odometry' must be a mapping"),
])
def test_bad_sim_config_is_refused_naming_the_field(tmp_path, text, field):
    (tmp_path / "sim.yaml").write_text(text)
    with pytest.raises(SimConfigError, match=field):
        load_sim_config(str(tmp_path / "sim.yaml"))


def test_world_yaml_round_trips_the_documented_example(tmp_path):
    doc = yaml.safe_load("""
obstacles:
  - {type: box, x: 5.0, y: 3.0, yaw: 0.0, size: [1.0, 1.0, 1.2]}
  - {type: cylinder, x: 2.0, y: 7.0, radius: 0.4, height: 1.5}
actors:
  - {type: person, radius: 0.3, height: 1.8, speed: 1.0, loop: true, start_time: 0.0,
     waypoints: [[1, 1], [9, 9]]}
robot: {start: [1.0, 1.0, 0.0]}
area: [[0.5, 0.5], [9.5, 0.5], [9.5, 9.5], [0.5, 9.5]]
""")
    world = load_world(write_world(tmp_path, **doc), load_robot_config().footprint)
    assert [o.type for o in world.obstacles] == ["box", "cylinder"]
    assert world.obstacles[0].size == (1.0, 1.0, 1.2) and world.obstacles[1].radius == 0.4
    assert world.actors[0].position(0.0) == (1.0, 1.0)
    assert world.truth_map is world.map


def _actor(**kw):
    from coverage_nav.world import Actor
    args = dict(type="person", radius=0.3, height=1.8, speed=1.0, loop=False, start_time=0.0,
                waypoints=np.array([[0.0, 0.0], [4.0, 0.0]]))
    return Actor(**{**args, **kw})


def test_an_actor_without_waits_walks_back_and_forth_and_round_its_loop():
    a = _actor()
    assert a.position(2.5) == pytest.approx((2.5, 0.0)) and a.position(6.0) == pytest.approx((2.0, 0.0))
    assert a.position(8.0 + 1.0) == pytest.approx((1.0, 0.0))              # an 8 s lap
    sq = _actor(loop=True, waypoints=np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float))
    assert sq.position(3.0) == pytest.approx((2.0, 1.0)) and sq.position(7.5) == pytest.approx((0.0, 0.5))


def test_an_actor_waits_at_its_waypoints_every_lap():
    a = _actor(wait=np.array([2.0, 60.0]), start_time=10.0)
    assert a.position(11.5) == (0.0, 0.0)                                  # waits 2 s at the first
    assert a.position(14.0) == pytest.approx((2.0, 0.0))
    for t in (16.0, 40.0, 75.9):
        assert a.position(t) == pytest.approx((4.0, 0.0))                 # stands 60 s at the second
    assert a.position(78.0) == pytest.approx((2.0, 0.0))                   # then walks back
    assert a.position(80.0 + 1.0) == (0.0, 0.0)                            # the next lap's first wait
    assert a.position(80.0 + 2.0 + 1.0) == pytest.approx((1.0, 0.0))


def test_an_actor_walking_once_stays_at_its_last_waypoint():
    a = _actor(once=True, loop=True, waypoints=np.array([[0, 0], [0, 3], [5, 3]], float), wait=np.array([0, 60, 0]))
    assert a.position(2.0) == pytest.approx((0.0, 2.0))
    assert a.position(62.9) == pytest.approx((0.0, 3.0))
    assert a.position(65.0) == pytest.approx((2.0, 3.0))
    assert a.position(1e6) == pytest.approx((5.0, 3.0))                    # and never comes back


def test_wait_and_once_load_from_a_world_file(tmp_path):
    path = write_world(tmp_path, walls=[(4.0, 4.0, 6.0, 6.0)], **GOOD, actors=[
        {"type": "machine", "radius": 1.1, "speed": 1.5, "once": True, "wait": [0, 30],
         "waypoints": [[-8, -8], [-8, 7]]}])
    a = load_world(path, load_robot_config().footprint).actors[0]
    assert (a.type, a.radius, a.once, list(a.wait)) == ("machine", 1.1, True, [0.0, 30.0])
    assert a.position(5.0) == pytest.approx((-8.0, -0.5)) and a.position(1e4) == pytest.approx((-8.0, 7.0))
