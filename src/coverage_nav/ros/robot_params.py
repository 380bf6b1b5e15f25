"""The robot description on the parameter server: /robot, which launch/robot.launch loads
from config/robot.yaml (docs/architecture.md §4). Nodes read the robot from here, once, so
that no node's own config restates its footprint, lidar or limits."""
from __future__ import annotations

import rospy

from coverage_nav.robot_config import RobotConfig, RobotConfigError, robot_config_from_dict

ROBOT_NS = "/robot"


def robot_from_params(ns: str = ROBOT_NS) -> RobotConfig:
    """The checked robot description; RobotConfigError when it is missing or unusable."""
    if not rospy.has_param(ns):
        raise RobotConfigError(f"{ns}: not set (load config/robot.yaml onto {ns}: launch/robot.launch)")
    return robot_config_from_dict(rospy.get_param(ns), ns)
