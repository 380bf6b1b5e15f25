"""rviz/coverage.rviz is a whole rviz config (rviz itself stays out of the tests and CI: it
is parsed, not run): fixed frame map, the displays a coverage mission needs, and every topic
it names is one the stack publishes (docs/architecture.md §5), the markers' namespaces the
coordinator's (coordinator.markers)."""
import os
import re

import numpy as np
import yaml

from coverage_nav.coordinator import markers

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RVIZ = os.path.join(ROOT, "rviz", "coverage.rviz")
DOC = yaml.safe_load(open(RVIZ))
DISPLAYS = DOC["Visualization Manager"]["Displays"]
# What a coverage mission shows: topic -> display class.
NEEDED = {
    "/map": "rviz/Map",
    "/move_base/global_costmap/costmap": "rviz/Map",
    "/move_base/local_costmap/costmap": "rviz/Map",
    "/coverage/grid": "rviz/Map",
    "/move_base/NavfnROS/plan": "rviz/Path",
    "/coverage_mission/plan": "rviz/Path",
    "/points_2d": "rviz/PointCloud2",
    "/scan": "rviz/LaserScan",
    "/particlecloud": "rviz/PoseArray",
    "/coverage_mission/markers": "rviz/MarkerArray",
}
# rviz's default plugins this config may use (a typo in a class would be a dead display).
KNOWN = {"rviz/Grid", "rviz/Map", "rviz/Path", "rviz/RobotModel", "rviz/TF", "rviz/PointCloud2",
         "rviz/LaserScan", "rviz/PoseArray", "rviz/MarkerArray"}


def documented_names():
    """Every /name in docs/architecture.md §5, `{a,b}` spelled out."""
    text = open(os.path.join(ROOT, "docs", "architecture.md"), encoding="utf-8").read()
    section = text[text.index("## 5."):text.index("## 6.")]
    names = set()
    for token in re.findall(r"`(/[^`\s]*)`", section):
        m = re.search(r"\{([^}]*)\}", token)
        parts = [token.replace(m.group(0), alt) for alt in m.group(1).split(",")] if m else [token]
        names.update(parts)
    return names


def display_topics():
    return {d.get("Topic") or d.get("Marker Topic"): d for d in DISPLAYS if d.get("Topic") or d.get("Marker Topic")}


def test_it_is_a_whole_rviz_config_with_the_map_fixed():
    assert set(DOC) >= {"Panels", "Visualization Manager", "Window Geometry"}
    vm = DOC["Visualization Manager"]
    assert vm["Global Options"]["Fixed Frame"] == "map"
    assert vm["Views"]["Current"]["Class"] == "rviz/TopDownOrtho"
    names = [d["Name"] for d in DISPLAYS]
    assert len(names) == len(set(names))
    for d in DISPLAYS:
        assert d["Class"] in KNOWN and isinstance(d["Enabled"], bool), d


def test_it_shows_what_a_mission_needs():
    topics = display_topics()
    for topic, cls in NEEDED.items():
        assert topic in topics and topics[topic]["Class"] == cls, topic
        assert topics[topic]["Enabled"], topic
    (model,) = [d for d in DISPLAYS if d["Class"] == "rviz/RobotModel"]
    assert model["Robot Description"] == "robot_description" and model["Enabled"]


def test_every_topic_it_names_is_the_stacks():
    names = documented_names()
    displayed = set(display_topics())
    tools = {t["Topic"] for t in DOC["Visualization Manager"]["Tools"] if "Topic" in t}
    assert displayed and tools
    assert displayed | tools <= names, sorted((displayed | tools) - names)
    assert "/robot_description" in names


def test_marker_namespaces_are_the_coordinators():
    area = [[0, 0], [4, 0], [4, 4], [0, 4]]
    poses = np.array([[1.0, 1.0, 0.0], [2.0, 1.0, 0.0]])
    drawn = {s.ns for s in markers.static_markers(area, [area], 0, poses, area)
             + markers.progress_markers(area, poses, 0, "driving", 0, 1)}
    (shown,) = [d for d in DISPLAYS if d["Class"] == "rviz/MarkerArray"]
    assert set(shown["Namespaces"]) == drawn and all(shown["Namespaces"].values())
