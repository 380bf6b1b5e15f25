"""The robot's URDF (coverage_nav.robot_description, scripts/robot_urdf) is config/robot.yaml's:
base_link's body box is the footprint's bounds up to body_height, the lidar frame sits at the
lidar mount on a fixed joint (the transform the simulator publishes), and the launch files start
robot_state_publisher on a real robot only (the simulator publishes that TF itself)."""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import yaml

from coverage_nav.robot_config import load_robot_config
from coverage_nav.robot_description import BASE_FRAME, robot_urdf

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "scripts", "robot_urdf")
ROBOT_YAML = os.path.join(ROOT, "config", "robot.yaml")
DOC = yaml.safe_load(open(ROBOT_YAML))


def numbers(text):
    return [float(v) for v in text.split()]


def parse(text):
    root = ET.fromstring(text.split("\n", 2)[2] if text.startswith("<?xml") else text)
    links = {link.get("name"): link for link in root.findall("link")}
    joints = {j.get("name"): j for j in root.findall("joint")}
    return root, links, joints


def check(text, doc):
    root, links, joints = parse(text)
    frame = doc["lidar"]["frame_id"]
    assert root.tag == "robot" and set(links) == {"base_link", frame}
    (joint,) = joints.values()
    assert joint.get("type") == "fixed"
    assert joint.find("parent").get("link") == "base_link" and joint.find("child").get("link") == frame
    assert numbers(joint.find("origin").get("xyz")) == pytest.approx(doc["lidar"]["mount"], abs=1e-12)
    assert numbers(joint.find("origin").get("rpy")) == [0.0, 0.0, 0.0]
    fp = np.asarray(doc["footprint"], float)
    lo, hi = fp.min(axis=0), fp.max(axis=0)
    for tag in ("visual", "collision"):
        el = links["base_link"].find(tag)
        assert numbers(el.find("geometry/box").get("size")) == pytest.approx(
            [*(hi - lo), doc["body_height"]], abs=1e-12)
        assert numbers(el.find("origin").get("xyz")) == pytest.approx(
            [*((hi + lo) / 2), doc["body_height"] / 2], abs=1e-12)
    # Every link a visual references exists; every joint's links exist (the tree is whole).
    for j in joints.values():
        assert j.find("parent").get("link") in links and j.find("child").get("link") in links


def test_urdf_is_config_robot_yaml():
    check(robot_urdf(load_robot_config(ROBOT_YAML)), DOC)


def test_frames_are_the_ones_the_simulator_publishes():
    # sim_node.py: static TF "base_link" -> robot.lidar.frame_id at lidar.mount (x, y, z), no rotation.
    src = open(os.path.join(ROOT, "src", "coverage_nav", "ros", "sim_node.py")).read()
    assert 'make_transform(rospy.Time(0), "base_link", self.frame, m[0], m[1], 0.0, m[2])' in src
    assert "self.frame = self.sim.robot.lidar.frame_id" in src
    assert BASE_FRAME == "base_link" and DOC["lidar"]["frame_id"] == "os_sensor"


def test_another_robot_gives_its_own_figures(tmp_path):
    doc = yaml.safe_load(open(ROBOT_YAML))
    doc["footprint"] = [[0.7, 0.3], [-0.2, 0.3], [-0.2, -0.35], [0.7, -0.35]]   # off-centre
    doc["body_height"] = 0.6
    doc["lidar"].update(frame_id="lidar_link", mount=[0.25, -0.05, 0.9])
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(doc))
    check(robot_urdf(load_robot_config(str(path))), doc)


def test_script_prints_and_writes_it(tmp_path):
    out = subprocess.run([sys.executable, SCRIPT], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and out.stdout == robot_urdf(load_robot_config(ROBOT_YAML))
    target = tmp_path / "robot.urdf"
    out = subprocess.run([sys.executable, SCRIPT, "--robot", ROBOT_YAML, "--out", str(target)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and out.stdout == "" and target.read_text() == robot_urdf()
    bad = tmp_path / "bad.yaml"
    bad.write_text("footprint: [[0, 0], [1, 0]]\n")
    out = subprocess.run([sys.executable, SCRIPT, "--robot", str(bad)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 1 and out.stdout == "" and "footprint" in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


def roslaunch_nodes(launch, *args):
    return subprocess.run(["roslaunch", "--nodes", os.path.join(ROOT, "launch", launch), *args],
                          capture_output=True, text=True, timeout=60)


def test_real_robot_launch_publishes_the_tf_and_the_sim_does_not():
    out = roslaunch_nodes("coverage.launch", "map:=/nowhere/site.yaml")
    assert out.returncode == 0 and "/robot_state_publisher" in out.stdout.split(), out.stdout + out.stderr
    out = roslaunch_nodes("coverage.launch", "map:=/nowhere/site.yaml", "robot_description:=false")
    assert out.returncode == 0 and "/robot_state_publisher" not in out.stdout.split()
    out = roslaunch_nodes("coverage_sim.launch")
    assert out.returncode == 0 and "/sim" in out.stdout.split(), out.stdout + out.stderr
    assert "/robot_state_publisher" not in out.stdout.split()   # the sim publishes base_link->os_sensor


def test_real_robot_launch_requires_a_map():
    out = roslaunch_nodes("coverage.launch")
    assert out.returncode != 0 and "requires the 'map' arg to be set" in out.stdout + out.stderr


def test_launch_loads_the_generated_urdf_on_robot_description():
    out = subprocess.run(["roslaunch", "--dump-params", os.path.join(ROOT, "launch", "coverage_sim.launch")],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    # In the sim too: rviz draws the robot model from it (no robot_state_publisher there).
    assert yaml.safe_load(out.stdout)["/robot_description"] == robot_urdf(load_robot_config(ROBOT_YAML))
