"""Issue 24 on a live node: /plan_coverage answers a request too big to plan (a 100 m
coverage radius hung the node, Ctrl-C ignored) with an error at once, and still plans the
next request."""
import time

import numpy as np

from coverage_nav.gridmap import GridMap
from coverage_nav.mapio import save_map


def test_plan_coverage_service_refuses_a_100_m_radius_and_goes_on(ros, tmp_path):
    import rospy
    from coverage_nav.srv import PlanCoverage, PlanCoverageRequest

    data = np.zeros((320, 400), np.int8)        # the user's 20 m x 16 m at 0.05 m
    data[[0, -1], :] = 100
    data[:, [0, -1]] = 100
    yml, _ = save_map(GridMap(data=data, resolution=0.05), str(tmp_path / "big"))
    ros.spawn(["scripts/map_server", yml, "__name:=ms_bad_input"], "map_server_bad_input")
    ros.spawn(["scripts/coverage_planner", "__name:=cp_bad_input", "_algorithm:=grid_tsp",
               "_robot_radius:=0.3", "_coverage_radius:=0.3"], "coverage_planner_bad_input")
    rospy.wait_for_service("/plan_coverage", timeout=30)
    call = rospy.ServiceProxy("/plan_coverage", PlanCoverage)
    req = PlanCoverageRequest(coverage_radius=100.0)
    req.start.x, req.start.y = 1.0, 1.0
    deadline = time.monotonic() + 20.0
    resp = call(req)
    while "no /map" in resp.message and time.monotonic() < deadline:
        rospy.sleep(0.2)
        resp = call(req)
    t0 = time.monotonic()
    resp = call(req)
    assert not resp.success and time.monotonic() - t0 < 5.0
    assert "coverage_radius 100 m is larger than the map's diagonal (25.61 m)" in resp.message
    ok = call(PlanCoverageRequest(coverage_radius=2.0, start=req.start))
    assert ok.success, ok.message + ros.log("coverage_planner_bad_input")
