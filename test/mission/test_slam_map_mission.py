"""A mission on a map the robot made: `simple` planned and localized (amcl) on the slam
node's map of a lawnmower drive (test/worlds/simple_slam/, written by
`scripts/map_site --world simple --route lawnmower --out test/worlds/simple_slam`), while
the simulator keeps the true world. Issue 22 asks C_R within 1 point of the same
mission on the ground-truth map; the bound is the ground-truth mission's (test_mission_ros)."""
import os

import pytest

from test_mission_ros import MIN_TRUE_COVERAGE, MISSION_WALL_S, ROOT, run_mission

SLAM_MAP = os.path.join(ROOT, "test", "worlds", "simple_slam", "map.yaml")


@pytest.mark.timeout(MISSION_WALL_S + 150)
def test_simple_on_the_map_the_slam_node_built(tmp_path):
    report, summary = run_mission(tmp_path, "simple", MISSION_WALL_S, extra=("--map", SLAM_MAP))
    assert report["map"] == SLAM_MAP, summary
    assert report["mission_state"] == "SUCCEEDED", summary
    assert report["true_coverage_percent"] >= MIN_TRUE_COVERAGE, summary
