"""A-priori figures of a coverage plan, as docs/architecture.md §7 defines them.

    figures = evaluate_plan(problem, poses, planning_time)
    # {"coverage_free", "coverage_coverable", "planning_time", "path_length",
    #  "rotation", "pose_separation", "n_poses"}

- ``coverage_free`` / ``coverage_coverable`` (percent): target-area pixels under the
  coverage footprint at some pose (disc of coverage_radius by default, the robot polygon
  in footprint mode; drawn by ``coverage.stamp``) over the free pixels of the target area,
  and over its coverable pixels (those some collision-free reachable placement covers,
  ``common.prepare``).
- ``path_length`` (m): Σ shortest collision-free distance between consecutive poses; the
  straight distance when the segment is free, else the 8-connected geodesic on the
  configuration space (skimage MCP_Geometric, the grid's A* distance).
- ``rotation`` (rad): Σ |wrapped heading change| between consecutive poses.
- ``pose_separation`` (λ_path): mean Euclidean step ÷ (2·r_c).
- ``n_poses``, ``planning_time`` (s, passed through).

``check_plan`` lists the poses outside the free configuration space and the consecutive
pairs that no collision-free path joins.
"""
from __future__ import annotations

import math

import cv2
import numpy as np
from skimage.graph import MCP_Geometric

from coverage_nav.coverage import CoverageFootprint, stamp
from coverage_nav.gridmap import GridMap
from coverage_nav.planners import common
from coverage_nav.planners.base import CoverageProblem

FIGURES = ("coverage_free", "coverage_coverable", "planning_time", "path_length",
           "rotation", "pose_separation", "n_poses")
FOOTPRINT_YAWS = 16     # yaw samples for the footprint-mode coverable mask


def _as_poses(poses) -> np.ndarray:
    poses = np.asarray(poses, float)
    if poses.size == 0:
        return np.zeros((0, 3))
    poses = poses.reshape(len(poses), -1)
    if poses.shape[1] == 2:
        poses = np.c_[poses, np.zeros(len(poses))]
    return poses[:, :3]


def _footprint(problem: CoverageProblem, mode: str) -> CoverageFootprint:
    if mode == "footprint":
        if problem.footprint is None:
            raise ValueError("footprint mode needs problem.footprint")
        return CoverageFootprint(polygon=problem.footprint)
    if mode != "disc":
        raise ValueError(f"coverage mode must be 'disc' or 'footprint', got {mode!r}")
    return CoverageFootprint(radius=problem.coverage_radius)


def covered_by(grid: GridMap, poses, fp: CoverageFootprint) -> np.ndarray:
    """Bool mask of the cells under ``fp`` at some pose (x, y, yaw)."""
    mask = np.zeros(grid.data.shape, np.uint8)
    for x, y, yaw in _as_poses(poses):
        stamp(mask, grid, fp, x, y, yaw)
    return mask.astype(bool)


def _footprint_coverable(prep: common.PreparedArea, fp: CoverageFootprint) -> np.ndarray:
    """Coverable cells for a polygon footprint: reachable positions, any sampled yaw."""
    res = prep.resolution
    reach_r = max(np.hypot(*np.asarray(fp.polygon).T).max() / res, 1.0)
    k = int(math.ceil(reach_r)) + 2
    size = 2 * k + 1
    canvas = GridMap(np.zeros((size, size), np.int8), res)
    ker = np.zeros((size, size), np.uint8)
    centre = (k + 0.5) * res
    for yaw in np.linspace(0.0, 2 * math.pi, FOOTPRINT_YAWS, endpoint=False):
        stamp(ker, canvas, fp, centre, centre, float(yaw))
    reach = cv2.dilate(prep.reachable.astype(np.uint8), ker[::-1, ::-1].copy())
    return prep.target & reach.astype(bool)


def coverage_figures(problem: CoverageProblem, poses, mode: str = "disc",
                     prep: common.PreparedArea | None = None) -> tuple:
    """(coverage_free, coverage_coverable) in percent."""
    prep = prep or common.prepare(problem)
    fp = _footprint(problem, mode)
    covered = covered_by(problem.grid, poses, fp)
    coverable = prep.coverable if mode == "disc" else _footprint_coverable(prep, fp)
    free = 100.0 * (covered & prep.target).sum() / max(int(prep.target.sum()), 1)
    cov = 100.0 * (covered & coverable).sum() / max(int(coverable.sum()), 1)
    return float(free), float(cov)


def _pixels(prep, poses) -> np.ndarray:
    return prep.to_pixel(_as_poses(poses)[:, :2]) if len(poses) else np.zeros((0, 2), int)


def _inside(mask: np.ndarray, rc) -> bool:
    h, w = mask.shape
    return 0 <= rc[0] < h and 0 <= rc[1] < w and bool(mask[rc[0], rc[1]])


def step_distances(prep: common.PreparedArea, poses) -> np.ndarray:
    """Collision-free distance (m) of each step; inf where no path joins the two poses."""
    poses = _as_poses(poses)
    rc = _pixels(prep, poses)
    out = np.full(max(len(poses) - 1, 0), np.inf)
    mcp = None
    for i in range(len(out)):
        a, b = tuple(rc[i]), tuple(rc[i + 1])
        if not (_inside(prep.reachable, a) and _inside(prep.reachable, b)):
            continue
        if common.line_of_sight(prep.reachable, a, b):
            out[i] = math.hypot(*(poses[i + 1, :2] - poses[i, :2]))
            continue
        mcp = mcp or MCP_Geometric(np.where(prep.reachable, 1.0, np.inf), fully_connected=True)
        cost, _ = mcp.find_costs([a], [b], find_all_ends=True)
        out[i] = cost[b] * prep.resolution
    return out


def check_plan(problem: CoverageProblem, poses, prep: common.PreparedArea | None = None) -> dict:
    """{"outside": pose indices not in the reachable free configuration space,
        "disconnected": step indices i (pose i -> i+1) that no collision-free path joins}."""
    prep = prep or common.prepare(problem)
    rc = _pixels(prep, poses)
    outside = [i for i, p in enumerate(rc) if not _inside(prep.reachable, tuple(p))]
    steps = step_distances(prep, poses)
    return {"outside": outside, "disconnected": [int(i) for i in np.nonzero(~np.isfinite(steps))[0]]}


def rotation(poses) -> float:
    """Σ |wrapped heading change| between consecutive poses (rad)."""
    yaw = _as_poses(poses)[:, 2]
    d = np.diff(yaw)
    return float(np.abs(np.arctan2(np.sin(d), np.cos(d))).sum())


def pose_separation(poses, coverage_radius: float) -> float:
    """λ_path: mean Euclidean step ÷ (2·r_c); 0 for fewer than two poses."""
    xy = _as_poses(poses)[:, :2]
    if len(xy) < 2:
        return 0.0
    return float(np.hypot(*np.diff(xy, axis=0).T).mean() / (2.0 * coverage_radius))


def path_length(prep: common.PreparedArea, poses) -> float:
    """P_len (m); a step with no collision-free path counts its straight length."""
    poses = _as_poses(poses)
    steps = step_distances(prep, poses)
    straight = np.hypot(*np.diff(poses[:, :2], axis=0).T) if len(poses) > 1 else np.zeros(0)
    return float(np.where(np.isfinite(steps), steps, straight).sum())


def evaluate_plan(problem: CoverageProblem, poses, planning_time: float = 0.0,
                  mode: str = "disc", prep: common.PreparedArea | None = None) -> dict:
    """The seven plan figures of docs/architecture.md §8, by their names."""
    prep = prep or common.prepare(problem)
    free, cov = coverage_figures(problem, poses, mode, prep)
    return {"coverage_free": free, "coverage_coverable": cov,
            "planning_time": float(planning_time), "path_length": path_length(prep, poses),
            "rotation": rotation(poses),
            "pose_separation": pose_separation(poses, problem.coverage_radius),
            "n_poses": int(len(_as_poses(poses)))}
