"""mission.bag holds what rviz/coverage.rviz displays, so that `rosbag play` beside it shows the
mission: every topic a display of the config subscribes to is recorded (ros/mission_bag.py),
but the costmaps (map-sized grids at 1 Hz each, left out to keep the bag small) and the tool
topics rviz publishes itself; and the recording stays a robot's (relative names, TF global)."""
import os

import yaml

from coverage_nav.ros.mission_bag import MISSION_TOPICS, record_command, robot_topics

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
NOT_RECORDED = {"/move_base/global_costmap/costmap", "/move_base/local_costmap/costmap"}


def _display_topics():
    with open(os.path.join(ROOT, "rviz", "coverage.rviz")) as f:
        doc = yaml.safe_load(f)
    displays = doc["Visualization Manager"]["Displays"]
    return {d.get("Topic") or d.get("Marker Topic") for d in displays} - {None}


def test_every_topic_rviz_displays_is_in_the_mission_bag_but_the_costmaps():
    recorded = set(robot_topics("/"))
    shown = _display_topics()
    assert len(shown) >= 8, shown
    assert shown - NOT_RECORDED <= recorded, sorted(shown - NOT_RECORDED - recorded)
    assert {"/tf", "/tf_static", "/scan", "/points_2d", "/odom", "/map", "/coverage/grid"} <= recorded


def test_a_robot_namespace_moves_its_topics_but_not_tf():
    topics = robot_topics("/robot1/")
    assert "/robot1/scan" in topics and "/robot1/coverage_mission/plan" in topics
    assert "/tf" in topics and "/tf_static" in topics and "/robot1/tf" not in topics
    assert len(topics) == len(set(topics)) == len(MISSION_TOPICS)


def test_the_recorder_writes_lz4_to_the_given_path_as_the_given_node():
    argv = record_command("/usr/lib/rosbag/record", "/tmp/m.bag", "coordinator_record", "/", ["/tf", "/scan"])
    assert argv[:5] == ["/usr/lib/rosbag/record", "-q", "-O", "/tmp/m.bag", "--lz4"]
    assert "__name:=coordinator_record" in argv and "__ns:=/" in argv and argv[-2:] == ["/tf", "/scan"]
