"""/plan_coverage: request conversion (no master) and the live service over map_server."""
import numpy as np
import pytest
from geometry_msgs.msg import Point32

from coverage_nav.gridmap import GridMap
from coverage_nav.mapio import save_map
from coverage_nav.planners import PlanningError
from coverage_nav.ros.grid_msgs import gridmap_to_msg, quaternion_to_yaw
from coverage_nav.ros.planner_service import handle, problem_from_request
from coverage_nav.srv import PlanCoverageRequest, PlanCoverageResponse

DEFAULTS = {"algorithm": "grid_tsp", "robot_radius": 0.3, "coverage_radius": 0.3, "params": {}}


def room(w=6.0, h=4.0, res=0.05):
    data = np.zeros((int(h / res), int(w / res)), np.int8)
    data[[0, -1], :] = 100
    data[:, [0, -1]] = 100
    return GridMap(data=data, resolution=res, origin=(0.0, 0.0, 0.0))


def square(req, x0, y0, x1, y1):
    req.area.header.frame_id = "map"
    req.area.polygon.points = [Point32(x=x, y=y) for x, y in
                               [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]]


def test_request_defaults_and_target_mask():
    grid = room()
    req = PlanCoverageRequest()
    square(req, 1, 1, 3, 3)
    target = np.zeros_like(grid.data)
    target[30:40, 30:40] = 100
    req.target = gridmap_to_msg(grid.like(target))
    problem = problem_from_request(req, grid, DEFAULTS)
    assert problem.robot_radius == 0.3 and problem.coverage_radius == 0.3
    assert problem.target.sum() == 100 and len(problem.area) == 4


@pytest.mark.parametrize("mutate, words", [
    (lambda r: setattr(r.area.header, "frame_id", "odom"), "frame 'odom'"),
    (lambda r: setattr(r, "robot_radius", -1.0), "robot_radius"),
    (lambda r: setattr(r.start, "x", float("nan")), "start"),
    (lambda r: setattr(r.area.polygon, "points", r.area.polygon.points[:2]), "at least 3"),
])
def test_bad_requests_name_the_field(mutate, words):
    req = PlanCoverageRequest()
    square(req, 1, 1, 3, 3)
    mutate(req)
    with pytest.raises(PlanningError, match=words):
        problem_from_request(req, room(), DEFAULTS)


def test_the_node_finish_goes_into_the_problem_and_a_bad_one_is_named():
    req = PlanCoverageRequest()
    square(req, 1, 1, 3, 3)
    assert "finish" not in problem_from_request(req, room(), DEFAULTS).params  # planners' gaps
    none = problem_from_request(req, room(), dict(DEFAULTS, finish="none"))
    assert none.params["finish"] == "none"
    resp = handle(req, room(), dict(DEFAULTS, finish="most"), None, PlanCoverageResponse)
    assert not resp.success and resp.message.startswith("finish: expected one of none, gaps")


def test_handle_never_raises_and_lists_algorithms():
    req = PlanCoverageRequest(algorithm="spiral")
    resp = handle(req, room(), DEFAULTS, None, PlanCoverageResponse)
    assert not resp.success and "boustrophedon" in resp.message and "energy_functional" in resp.message
    resp = handle(PlanCoverageRequest(), None, DEFAULTS, None, PlanCoverageResponse)
    assert not resp.success and "no /map" in resp.message


def test_live_service_plans_over_the_served_map(ros, tmp_path):
    import rospy
    from coverage_nav.srv import PlanCoverage

    yml, _ = save_map(room(), str(tmp_path / "room"))
    ros.spawn(["scripts/map_server", yml, "__name:=ms_cp"], "map_server_cp")
    ros.spawn(["scripts/coverage_planner", "__name:=cp", "_algorithm:=grid_tsp",
               "_robot_radius:=0.3", "_coverage_radius:=0.3"], "coverage_planner")
    rospy.wait_for_service("/plan_coverage", timeout=30)
    call = rospy.ServiceProxy("/plan_coverage", PlanCoverage)
    req = PlanCoverageRequest()
    square(req, 0.5, 0.5, 5.5, 3.5)
    req.start.x, req.start.y = 1.0, 1.0
    deadline = rospy.Time.now() + rospy.Duration(20)
    resp = call(req)
    while not resp.success and "no /map" in resp.message and rospy.Time.now() < deadline:
        rospy.sleep(0.2)
        resp = call(req)
    assert resp.success, resp.message + ros.log("coverage_planner")
    assert resp.expected_coverage >= 98.0
    assert len(resp.path.poses) >= 10 and resp.path.header.frame_id == "map"
    xy = np.array([[p.pose.position.x, p.pose.position.y] for p in resp.path.poses])
    assert (xy[:, 0] > 0.3).all() and (xy[:, 0] < 5.7).all()
    assert np.isfinite([quaternion_to_yaw(p.pose.orientation) for p in resp.path.poses]).all()


def test_a_re_plan_request_carries_the_map_cut_round_its_polygon():
    """The policy cuts the part (test_replan_policy); the adapter's message carries that cut."""
    import numpy as np
    from types import SimpleNamespace
    from coverage_nav.coordinator.stages.plan_requests import ReplanPolicy
    from coverage_nav.gridmap import GridMap
    from coverage_nav.ros.mission_io import RosPlanner
    g = GridMap(np.zeros((600, 600), np.int8), 0.05, (-10.0, -10.0, 0.0), "map")
    target = np.zeros((600, 600), bool)
    target[320:340, 330:360] = True                      # ~(6.5-8, 6-7) m
    area = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    mission = SimpleNamespace(goal=SimpleNamespace(area=area, algorithm="boustrophedon"),
                              config=SimpleNamespace(robot_radius=0.53, coverage_radius=0.58))
    import rospy
    rospy.rostime.set_rostime_initialized(True)      # Time.now() without a node: wall time
    planner = RosPlanner.__new__(RosPlanner)
    planner.mission = mission
    req = planner._request_msg(ReplanPolicy().request(g, target, area, 0.53, (1.0, 1.0, 0.0)))
    info = req.map.info
    assert info.width < 150 and info.height < 150                     # not 600 x 600
    assert (req.target.info.width, req.target.info.height) == (info.width, info.height)
    assert int(np.sum(np.asarray(req.target.data) == 100)) == int(target.sum())
    assert (req.start.x, req.start.y, req.algorithm) == (1.0, 1.0, "boustrophedon")
    assert (req.robot_radius, req.coverage_radius) == (0.53, 0.58)
    # The request's polygon lies inside its map.
    xs = [p.x for p in req.area.polygon.points]
    ys = [p.y for p in req.area.polygon.points]
    x0, y0 = info.origin.position.x, info.origin.position.y
    assert x0 <= min(xs) and max(xs) <= x0 + info.width * 0.05
    assert y0 <= min(ys) and max(ys) <= y0 + info.height * 0.05
