"""Mission parameters (config/coordinator.yaml) and the mission's state, shared by the
behaviours of the tree (one object instead of a global blackboard, so tests make their own).
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np
import yaml

from coverage_nav.coordinator.subareas import split_area
from coverage_nav.geometry import PolygonError, rasterize_polygon, validate_polygon
from coverage_nav.gridmap import GridMap
from coverage_nav.planners.base import ALGORITHMS


@dataclass
class MissionConfig:
    """Coordinator parameters; each is declared once here (units in the comments)."""

    algorithm: str = "boustrophedon"        # default planner when the goal leaves it empty
    navigation: str = "move_base"           # default MoveBase server kind: move_base | rl
    navigation_servers: dict = field(default_factory=lambda: {"move_base": "/move_base",
                                                              "rl": "/rl_controller"})
    subarea_size: float = 5.0               # m, side of the sub-area tiles (0 in a goal: this)
    sliver_fraction: float = 0.3            # 1, tiles smaller than this x size² join a neighbour
    max_replans: int = 3                    # plans per sub-area after the first
    blocked_wait: float = 5.0               # s (sim), wait before retrying a pose that failed
    pose_timeout: float = 60.0              # s (sim), a pose not reached by then fails
    pass_distance: float = 0.35             # m, a pose on a straight run counts once this near
    corner_angle: float = 0.5               # rad, turns sharper than this are driven to exactly
    skip_new_fraction: float = 0.03         # 1, a pose adding less of its disc is skipped
    min_gap_cells: int = 12                 # cells, smaller uncovered crumbs are not re-planned
    exclude_after_failures: int = 2         # failed poses over a cell before it is dropped
    robot_radius: float = 0.42              # m, for the planner (configuration space)
    coverage_radius: float = 0.58           # m, r_c (DESIGN §4)
    planner_timeout: float = 120.0          # s (wall), a /plan_coverage call taking longer fails
    server_timeout: float = 10.0            # s (wall), wait for the navigation server

    @classmethod
    def from_dict(cls, doc: dict | None) -> "MissionConfig":
        """Unknown keys are refused by name (a typo must not fall back to a default)."""
        doc = dict(doc or {})
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(doc) - names)
        if unknown:
            raise ValueError(f"coordinator config: unknown parameter(s) {unknown}")
        return cls(**doc)

    @classmethod
    def load(cls, path: str) -> "MissionConfig":
        with open(path, encoding="utf-8") as f:
            return cls.from_dict(yaml.safe_load(f))


@dataclass
class MissionGoal:
    area: np.ndarray            # (N, 2) polygon in the map frame
    algorithm: str
    navigation: str
    subarea_size: float


class MissionError(ValueError):
    """A goal that cannot be run; the message is the result's reason."""


def check_goal(goal: MissionGoal, grid: GridMap, config: MissionConfig) -> np.ndarray:
    """Validate a goal against the map; returns the area's free-cell mask or raises
    MissionError with the reason."""
    if goal.algorithm not in ALGORITHMS:
        raise MissionError(f"unknown algorithm '{goal.algorithm}' (one of {', '.join(ALGORITHMS)})")
    if goal.navigation not in config.navigation_servers:
        raise MissionError(f"unknown navigation '{goal.navigation}' "
                           f"(one of {', '.join(sorted(config.navigation_servers))})")
    try:
        area = validate_polygon(goal.area, "goal.area")
    except PolygonError as exc:
        raise MissionError(str(exc)) from None
    xmin, xmax, ymin, ymax = grid.extent
    if (area[:, 0].min() < xmin or area[:, 0].max() > xmax
            or area[:, 1].min() < ymin or area[:, 1].max() > ymax):
        raise MissionError(f"goal.area reaches outside the map (x {xmin:.2f}..{xmax:.2f}, "
                           f"y {ymin:.2f}..{ymax:.2f} m)")
    mask = rasterize_polygon(grid, area) & grid.free_mask()
    # The robot must fit: some free cell of the area at least robot_radius from its edge.
    width = 2.0 * _inscribed_radius(mask) * grid.resolution
    if width < 2.0 * config.robot_radius:
        raise MissionError(f"goal.area is smaller than the robot: its free part is at most "
                           f"{width:.2f} m wide, the robot needs {2 * config.robot_radius:.2f} m")
    return mask


def _inscribed_radius(mask: np.ndarray) -> float:
    from scipy import ndimage
    if not mask.any():
        return 0.0
    return float(ndimage.distance_transform_edt(np.pad(mask, 1)).max())


@dataclass
class MissionState:
    """Everything the behaviours read and write during one mission."""

    goal: MissionGoal
    grid: GridMap
    config: MissionConfig
    area_mask: np.ndarray | None = None          # bool, the area's free cells
    subareas: list = field(default_factory=list)  # [SubArea]
    subarea_masks: list = field(default_factory=list)
    subarea_index: int = 0
    replans_here: int = 0                         # plans made in this sub-area so far
    replans: int = 0                              # plans after the first, all sub-areas
    target: np.ndarray | None = None              # bool, cells the next plan must cover
    poses: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    corners: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    pose_index: int = 0
    poses_reached: int = 0
    poses_skipped_covered: int = 0
    poses_skipped_failed: int = 0
    failures: np.ndarray | None = None            # uint8, failed poses over each cell
    plans: list = field(default_factory=list)     # one dict per plan, for the report
    events: list = field(default_factory=list)    # (time, text)
    abort_reason: str | None = None
    state: str = "starting"
    started_at: float | None = None
    clock: object = None                          # () -> seconds (sim time in ROS)

    def now(self) -> float:
        return float(self.clock()) if self.clock else 0.0

    def log(self, text: str) -> None:
        self.events.append((self.now(), text))

    def abort(self, reason: str) -> None:
        if self.abort_reason is None:
            self.abort_reason = reason
            self.log("abort: " + reason)

    def split(self, start=None) -> None:
        """Cut the area into sub-areas; each keeps the area's free cells inside its tile."""
        size = self.goal.subarea_size if self.goal.subarea_size > 0 else self.config.subarea_size
        self.subareas = split_area(self.goal.area, size, self.config.sliver_fraction, start)
        self.subarea_masks = [rasterize_polygon(self.grid, s.polygon) & self.area_mask
                              for s in self.subareas]
        # Cells on a tile border may belong to two rasterised tiles or to none: give every
        # area cell to exactly one sub-area (the first that claims it, else the nearest).
        claimed = np.zeros_like(self.area_mask)
        for m in self.subarea_masks:
            m &= ~claimed
            claimed |= m
        left = self.area_mask & ~claimed
        if left.any() and self.subarea_masks:
            self.subarea_masks[-1] |= left
        self.failures = np.zeros(self.grid.data.shape, np.uint8)

    @property
    def subarea_count(self) -> int:
        return len(self.subareas)

    @property
    def poses_skipped(self) -> int:
        return self.poses_skipped_covered + self.poses_skipped_failed

    def set_plan(self, poses) -> None:
        self.poses = np.asarray(poses, float).reshape(-1, 3)
        self.corners = corner_flags(self.poses, self.config.corner_angle)
        self.pose_index = 0

    def execution_time(self) -> float:
        return 0.0 if self.started_at is None else self.now() - self.started_at


def corner_flags(poses: np.ndarray, corner_angle: float) -> np.ndarray:
    """Bool per pose: the robot must stop there exactly (the path turns sharply, the pose's
    heading differs from the way on, or it is the last one); the others may be passed."""
    n = len(poses)
    flags = np.ones(n, bool)
    if n < 3:
        return flags
    d = np.diff(poses[:, :2], axis=0)
    heading = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs(np.angle(np.exp(1j * np.diff(heading))))
    off = np.abs(np.angle(np.exp(1j * (poses[1:-1, 2] - heading[1:]))))
    flags[1:-1] = (turn > corner_angle) | (off > corner_angle)
    return flags
