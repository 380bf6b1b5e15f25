"""The mission's goal and state, shared by the behaviours of the tree (one object instead
of a global blackboard, so tests make their own); its parameters are ``MissionConfig``
(coordinator.config, config/coordinator.yaml). What the state is computed from lives in
the mission stages (``coordinator.stages``); the state only keeps it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from coverage_nav.coordinator.config import MissionConfig
from coverage_nav.coordinator.stages.area_maps import AreaMaps
from coverage_nav.coordinator.stages.clearance import UnmappedObstacles
from coverage_nav.coordinator.stages.turn_room import corner_flags
from coverage_nav.gridmap import GridMap


@dataclass
class MissionGoal:
    area: np.ndarray            # (N, 2) polygon in the map frame
    algorithm: str
    navigation: str
    subarea_size: float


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
    poses_skipped_give_way: int = 0               # pre-empted by GiveWay give_way_max_preempts times
    give_way_preempts: dict = field(default_factory=dict)  # (x, y) of a pose -> times GiveWay pre-empted it
    failures: np.ndarray | None = None            # uint8, failed poses over each cell
    plans: list = field(default_factory=list)     # one dict per plan, for the report
    events: list = field(default_factory=list)    # (time, text)
    abort_reason: str | None = None
    state: str = "starting"
    started_at: float | None = None
    clock: object = None                          # () -> seconds (sim time in ROS)
    give_way_config: object = None                # bt.give_way.GiveWayConfig; None: its defaults
    nav_goal: np.ndarray | None = None            # the goal the navigation was last sent
    driven: list = field(default_factory=list)    # [(x, y, yaw)] poses the robot was sent to,
    #   in order, each once (the physical limit counts these, not the skipped ones)
    _driven_key: tuple | None = None
    headland_done: set = field(default_factory=set)   # sub-areas whose headland was planned
    early_request: object = None                  # bt.planning.EarlyPlan: the first plan, asked for at the headland
    _maps: AreaMaps | None = None                 # the area's rasters over the map (lazy)
    _unmapped: UnmappedObstacles | None = None    # the costmap's obstacles as the stages get them (lazy)
    blocked: np.ndarray | None = None             # bool, cells blocked when last looked at
    #   (map and costmap obstacles, stages.clearance); runs end before a blocked pose
    blocked_since: np.ndarray | None = None       # s, since when each blocked cell has been
    retry_now: bool = False                       # the last try stalled: retry without the wait
    static_block: bool = False                    # the current pose is blocked by cells blocked
    #   for blocked_wait already (a box, not a passer-by): skipped without the wait
    plan_mark: tuple | None = None                # progress() when the current coverage plan came
    arcs: dict = field(default_factory=dict)      # pose index of a lane's end -> motion.arc.UTurn to the next
    arc_pending: object = None                    # the UTurn DrivePose handed to DriveArc (its lane's
    #   end passed at arc_entry, the robot still moving)
    arcs_planned: int = 0                         # U-turns the plans got as arcs, all plans
    arcs_driven: int = 0                          # ... and those driven round to the end
    arc_landed: int | None = None                 # pose index an arc ended at (the next lane's start):
    #   DrivePose counts it reached and drives on to the lane's end without stopping there

    def now(self) -> float:
        return float(self.clock()) if self.clock else 0.0

    def log(self, text: str) -> None:
        self.events.append((self.now(), text))

    def abort(self, reason: str) -> None:
        if self.abort_reason is None:
            self.abort_reason = reason
            self.log("abort: " + reason)

    @property
    def subarea_count(self) -> int:
        return len(self.subareas)

    @property
    def poses_skipped(self) -> int:
        return self.poses_skipped_covered + self.poses_skipped_failed + self.poses_skipped_give_way

    def progress(self) -> tuple:
        """What a plan's driving can change for the next target: poses driven, poses given
        up (their cells count a failure more). A plan that changed neither (every pose
        added too little to be driven) would be planned again, and again."""
        return (len(self.driven), self.poses_skipped_failed, self.poses_skipped_give_way)

    def note_driven(self) -> None:
        """Records the current pose as driven (once, retries included)."""
        key = (len(self.plans), self.pose_index)
        if key != self._driven_key:
            self._driven_key = key
            self.driven.append(tuple(float(v) for v in self.poses[self.pose_index]))

    def set_plan(self, poses, arcs=None) -> None:
        self.poses = np.asarray(poses, float).reshape(-1, 3)
        self.corners = corner_flags(self.poses, self.config.corner_angle)
        self.pose_index = 0
        self.arcs = dict(arcs or {})
        self.arcs_planned += len(self.arcs)
        self.arc_pending = self.arc_landed = None

    def note_blocked(self, blocked: np.ndarray) -> None:
        """The cells blocked now; keeps since when each has been blocked."""
        now = self.now()
        if self.blocked_since is None or self.blocked_since.shape != blocked.shape:
            self.blocked_since = np.where(blocked, now, np.inf).astype(np.float32)
        else:
            self.blocked_since = np.where(blocked, np.minimum(self.blocked_since, now), np.inf).astype(np.float32)
        self.blocked = blocked

    @property
    def maps(self) -> AreaMaps:
        """The area's rasters over the map, each computed once (the grid and the area are
        fixed for a mission)."""
        if self._maps is None:
            self._maps = AreaMaps(self.grid, self.goal.area, self.config)
        return self._maps

    @property
    def unmapped(self) -> UnmappedObstacles:
        """The costmap's obstacles the map lacks as the planner and the pose checks get them."""
        if self._unmapped is None:
            self._unmapped = UnmappedObstacles(self.grid, self.maps.obstacle_area, self.config, self.now)
        return self._unmapped

    def execution_time(self) -> float:
        return 0.0 if self.started_at is None else self.now() - self.started_at
