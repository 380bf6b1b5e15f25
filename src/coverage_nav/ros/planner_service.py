"""/plan_coverage: coverage_nav/PlanCoverage requests to CoverageProblem and back.

The conversion is kept apart from the node so it can be tested without a master.
"""
from __future__ import annotations

import math
import time

import numpy as np
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path

from coverage_nav.evaluation.metrics import coverage_figures
from coverage_nav.geometry import PolygonError, validate_polygon
from coverage_nav.planners import PlanningError, plan
from coverage_nav.planners.base import CoverageProblem
from coverage_nav.ros.grid_msgs import msg_to_gridmap, yaw_to_quaternion


def problem_from_request(req, default_map, defaults: dict) -> CoverageProblem:
    """Build the problem; raises PlanningError with a message for any bad field."""
    if req.map.info.width > 0:
        try:
            grid = msg_to_gridmap(req.map)
        except ValueError as exc:
            raise PlanningError(f"request.map: {exc}") from None
    elif default_map is not None:
        grid = default_map
    else:
        raise PlanningError("request.map is empty and no /map has been received yet")
    area = None
    if req.area.polygon.points:
        frame = req.area.header.frame_id
        if frame and frame != grid.frame_id:
            raise PlanningError(f"request.area is in frame '{frame}', expected '{grid.frame_id}'")
        try:
            area = validate_polygon([[p.x, p.y] for p in req.area.polygon.points], "request.area")
        except PolygonError as exc:
            raise PlanningError(str(exc)) from None
    target = None
    if req.target.info.width > 0:
        try:
            tgrid = msg_to_gridmap(req.target)
        except ValueError as exc:
            raise PlanningError(f"request.target: {exc}") from None
        if not tgrid.same_geometry(grid):
            raise PlanningError("request.target must have the map's size, resolution and origin")
        target = tgrid.data == 100
    start = (req.start.x, req.start.y, req.start.theta)
    if not all(math.isfinite(v) for v in start):
        raise PlanningError(f"request.start has a non-finite value: {start}")
    radii = {}
    for name in ("robot_radius", "coverage_radius"):
        value = getattr(req, name)
        if not math.isfinite(value) or value < 0:
            raise PlanningError(f"request.{name} must be >= 0 (0 = default), got {value}")
        radii[name] = value if value > 0 else defaults[name]
    params = dict(defaults.get("params", {}))
    if "finish" in defaults:        # the node's ~finish (config/coverage_planner.yaml)
        params["finish"] = defaults["finish"]
    return CoverageProblem(grid=grid, area=None if area is None else area.tolist(),
                           target=target, start=start, params=params, **radii)


def poses_to_path(poses, frame_id: str, stamp) -> Path:
    path = Path()
    path.header.frame_id = frame_id
    path.header.stamp = stamp
    for x, y, yaw in np.asarray(poses, float).reshape(-1, 3):
        ps = PoseStamped()
        ps.header = path.header
        ps.pose.position.x, ps.pose.position.y = float(x), float(y)
        ps.pose.orientation = yaw_to_quaternion(float(yaw))
        path.poses.append(ps)
    return path


def handle(req, default_map, defaults: dict, stamp, response_cls):
    """Answer one request; never raises (errors become success = false)."""
    t0 = time.perf_counter()
    try:
        problem = problem_from_request(req, default_map, defaults)
        result = plan(problem, req.algorithm or defaults["algorithm"])
        _, expected = coverage_figures(problem, result.poses)
    except PlanningError as exc:
        return response_cls(success=False, message=str(exc), planning_time=time.perf_counter() - t0)
    message = f"{result.algorithm}: {len(result.poses)} poses, {expected:.1f}% of the coverable target"
    warnings = result.diagnostics.get("warnings") if isinstance(result.diagnostics, dict) else None
    if warnings:
        message += "; " + "; ".join(str(w) for w in warnings)
    return response_cls(success=len(result.poses) > 0, message=message,
                        path=poses_to_path(result.poses, problem.grid.frame_id, stamp),
                        planning_time=result.planning_time, expected_coverage=expected)
