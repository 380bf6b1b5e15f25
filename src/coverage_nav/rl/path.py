"""Geodesic path on an occupancy grid: the "next plan pose" the policy steers by.

The RL planner has no costmap and no global planner of its own, but a goal behind a wall
cannot be reached by steering at it. So, once per goal, a minimum-cost field is grown from
the goal over the static map (``skimage.graph.MCP_Geometric``, 8-connected, diagonal steps
cost sqrt 2). A cell's step cost grows as its clearance c (distance to the nearest occupied
cell) shrinks, so paths keep to the middle of passages:

    cost(c) = inf                                   c < hard_clearance  (in the wall)
            = blocked_cost                          c < min_clearance   (the body would touch)
            = 1 + soft_gain (soft - c)/(soft - min) c < soft_clearance
            = 1                                     otherwise

Cells a body cannot take stay finite (``blocked_cost``) so that a robot standing near a
wall, or a goal beside one, still has a path. The field is also the progress measure of
the training reward (cost-to-go, in metres where the cost is 1).
"""
from __future__ import annotations

import math

import cv2
import numpy as np
from skimage.graph import MCP_Geometric


class GeodesicField:
    """Cost-to-go to ``goal_xy`` over a grid.

    Args:
        occupied: (H, W) bool, row 0 at the lowest y (ROS grid convention).
        resolution: m per cell; origin: (x, y) of cell (0, 0)'s lower-left corner.
        unknown: optional (H, W) bool of unknown cells (passable at ``unknown_cost``).
    """

    def __init__(self, occupied, resolution: float, origin, goal_xy, min_clearance=0.45,
                 soft_clearance=1.0, hard_clearance=0.1, blocked_cost=30.0, soft_gain=3.0,
                 unknown=None, unknown_cost=2.0):
        occ = np.asarray(occupied, dtype=bool)
        self.resolution = float(resolution)
        self.origin = (float(origin[0]), float(origin[1]))
        free = (~occ).astype(np.uint8)
        clearance = cv2.distanceTransform(free, cv2.DIST_L2, 5) * self.resolution if occ.any() \
            else np.full(occ.shape, np.inf, dtype=np.float32)
        self.clearance = clearance
        span = max(soft_clearance - min_clearance, 1e-6)
        cost = 1.0 + soft_gain * np.clip((soft_clearance - clearance) / span, 0.0, 1.0)
        cost = np.where(clearance < min_clearance, blocked_cost, cost)
        if unknown is not None:
            cost = np.where(np.asarray(unknown, dtype=bool), np.maximum(cost, unknown_cost), cost)
        cost = np.where(clearance < hard_clearance, np.inf, cost)
        self.shape = cost.shape
        self._mcp = MCP_Geometric(cost, fully_connected=True)
        self.goal_cell = self.cell(goal_xy)
        self.goal_xy = (float(goal_xy[0]), float(goal_xy[1]))
        self.ok = self._inside(*self.goal_cell) and np.isfinite(cost[self.goal_cell[1], self.goal_cell[0]])
        self.cost_to_go = self._mcp.find_costs([(self.goal_cell[1], self.goal_cell[0])])[0] * self.resolution \
            if self.ok else np.full(occ.shape, np.inf)

    def cell(self, xy) -> tuple:
        return (int(math.floor((xy[0] - self.origin[0]) / self.resolution)),
                int(math.floor((xy[1] - self.origin[1]) / self.resolution)))

    def _inside(self, ix, iy) -> bool:
        h, w = self.shape
        return 0 <= ix < w and 0 <= iy < h

    def value(self, xy) -> np.ndarray:
        """Cost-to-go (m) at map points (B, 2); inf off the grid or where unreachable."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        ix = np.floor((xy[:, 0] - self.origin[0]) / self.resolution).astype(np.int64)
        iy = np.floor((xy[:, 1] - self.origin[1]) / self.resolution).astype(np.int64)
        h, w = self.cost_to_go.shape
        inside = (ix >= 0) & (ix < w) & (iy >= 0) & (iy < h)
        out = np.full(len(xy), np.inf)
        out[inside] = self.cost_to_go[iy[inside], ix[inside]]
        return out

    def path_from(self, xy) -> np.ndarray:
        """Cell-centre waypoints (M, 2) from ``xy`` to the goal; empty when unreachable."""
        ix, iy = self.cell(xy)
        if not self._inside(ix, iy) or not np.isfinite(self.cost_to_go[iy, ix]):
            return np.zeros((0, 2))
        cells = np.asarray(self._mcp.traceback((iy, ix)), dtype=float)[::-1]   # start -> goal
        pts = (cells[:, ::-1] + 0.5) * self.resolution + self.origin
        pts[-1] = self.goal_xy
        return pts


class PathFollower:
    """The carrot: the path point ``lookahead`` m beyond the robot's nearest path point.

    The nearest point is searched forward of the last one only (a path doubling back does
    not pull the carrot back); a robot more than ``replan_distance`` off the path gets a new
    path from where it stands.
    """

    def __init__(self, field: GeodesicField, start_xy, lookahead=1.5, replan_distance=1.0):
        self.field = field
        self.lookahead = float(lookahead)
        self.replan_distance = float(replan_distance)
        self.replans = 0
        self._set_path(start_xy)

    def _set_path(self, xy) -> None:
        path = self.field.path_from(xy)
        self.path = path if len(path) else np.asarray([self.field.goal_xy], dtype=float)
        seg = np.hypot(*np.diff(self.path, axis=0).T) if len(self.path) > 1 else np.zeros(0)
        self.s = np.concatenate([[0.0], np.cumsum(seg)])
        self.index = 0

    def carrot(self, xy) -> np.ndarray:
        xy = np.asarray(xy[:2], dtype=float)
        window = self.path[self.index:self.index + 60]
        d = np.hypot(*(window - xy).T)
        k = int(np.argmin(d))
        if d[k] > self.replan_distance:
            self._set_path(xy)
            self.replans += 1
            return self.carrot(xy) if len(self.path) > 1 else self.path[-1]
        self.index += k
        target = self.s[self.index] + self.lookahead
        j = int(np.searchsorted(self.s, target))
        return self.path[min(j, len(self.path) - 1)]
