"""Shared by the three tiers (test/unit, test/ros, test/mission; see pytest.ini): the
helpers' folder on sys.path, a tier marker per test from its folder, and the ROS fixtures.
ROS integration tests share one private roscore per session and init rospy once in the
test process (rospy cannot re-init); each test ends its nodes."""
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
TIERS = ("unit", "ros", "mission")
# The helpers (rosutil, sim_helpers, nav_stack, ...) are plain modules that every tier imports
# by name; one path entry here keeps the test modules free of path juggling.
sys.path.insert(0, os.path.join(HERE, "helpers"))

from coverage_nav.ros.processes import RosProcesses


def pytest_collection_modifyitems(items):
    """Marks each test with its tier (the folder under test/), so `-m "not mission"` works
    across folders."""
    for item in items:
        parts = os.path.relpath(str(item.fspath), HERE).split(os.sep)
        if parts[0] in TIERS:
            item.add_marker(parts[0])


@pytest.fixture(scope="session")
def ros_master():
    ros = RosProcesses()
    os.environ.update({k: ros.env[k] for k in ("ROS_MASTER_URI", "ROS_HOME", "ROS_IP")})
    yield ros
    ros.close()


@pytest.fixture(scope="session")
def rospy_node(ros_master):
    import rospy
    rospy.init_node("cn_test", anonymous=True, disable_signals=True)
    yield rospy
    rospy.signal_shutdown("tests done")


def _wall_clock(rospy):
    """Tests that run the simulator set /use_sim_time on the shared master; a node started
    later by another test would then wait for a /clock that never comes."""
    if rospy.has_param("/use_sim_time"):
        rospy.delete_param("/use_sim_time")


@pytest.fixture
def ros(ros_master, rospy_node):
    """The session's master; processes spawned through it in this test end with the test,
    and the master is back on wall time."""
    _wall_clock(rospy_node)
    before = len(ros_master.procs)
    yield ros_master
    for proc in ros_master.procs[before:]:
        ros_master.stop(proc)
    del ros_master.procs[before:]
    _wall_clock(rospy_node)
