"""The mission's goal and state, shared by the behaviours of the tree (one object instead
of a global blackboard, so tests make their own); its parameters are ``MissionConfig``
(coordinator.config, config/coordinator.yaml).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from coverage_nav.coordinator.arcs import plan_u_turns
from coverage_nav.coordinator.config import MissionConfig  # noqa: F401 - its users import it from here
from coverage_nav.coordinator.clearance import (StaticMemory, blocked_cells, clear_pose, is_clear,
                                                 nearest_blocked, solid_obstacles)
from coverage_nav.coordinator.subareas import split_area
from coverage_nav.coordinator.turn_room import corner_flags, heading_to_next, keep_turn_room, rejoin_lanes, simplify
from coverage_nav.geometry import PolygonError, rasterize_polygon, validate_polygon
from coverage_nav.gridmap import GridMap
from coverage_nav.planners.base import ALGORITHMS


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
    poses_skipped_give_way: int = 0               # pre-empted by GiveWay give_way_max_preempts times
    give_way_preempts: dict = field(default_factory=dict)  # (x, y) of a pose -> times GiveWay pre-empted it
    failures: np.ndarray | None = None            # uint8, failed poses over each cell
    plans: list = field(default_factory=list)     # one dict per plan, for the report
    events: list = field(default_factory=list)    # (time, text)
    abort_reason: str | None = None
    state: str = "starting"
    started_at: float | None = None
    clock: object = None                          # () -> seconds (sim time in ROS)
    give_way_config: object = None                # coordinator.give_way.GiveWayConfig; None: its defaults
    nav_goal: np.ndarray | None = None            # the goal the navigation was last sent
    driven: list = field(default_factory=list)    # [(x, y, yaw)] poses the robot was sent to,
    #   in order, each once (the physical limit counts these, not the skipped ones)
    _driven_key: tuple | None = None
    headland_done: set = field(default_factory=set)   # sub-areas whose headland was planned
    early_request: object = None                  # planning.EarlyPlan: the first plan, asked for at the headland
    _free_distance: np.ndarray | None = None      # m, map cell -> nearest non-free cell (lazy)
    _headland_free: object = None                 # shapely geometry: the area's free part (lazy)
    blocked: np.ndarray | None = None             # bool, cells blocked when last looked at
    #   (map and costmap obstacles, coordinator.clearance); runs end before a blocked pose
    _inner: np.ndarray | None = None              # bool, inner_area() (lazy)
    _obstacle_area: np.ndarray | None = None      # bool, obstacle_area() (lazy)
    _solid: tuple | None = None                   # (obstacles, solid_obstacles(obstacles)): the last one
    _memory: object = None                        # StaticMemory of planning_obstacles() (lazy)
    blocked_since: np.ndarray | None = None       # s, since when each blocked cell has been
    retry_now: bool = False                       # the last try stalled: retry without the wait
    static_block: bool = False                    # the current pose is blocked by cells blocked
    #   for blocked_wait already (a box, not a passer-by): skipped without the wait
    plan_mark: tuple | None = None                # progress() when the current coverage plan came
    arcs: dict = field(default_factory=dict)      # pose index of a lane's end -> arcs.UTurn to the next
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

    def arc_turns(self, poses) -> tuple:
        """(poses, {index: UTurn}): the plan's U-turns that fit as arcs (coordinator.arcs),
        their lane ends moved back for room where the area's edge is near (a headland runs
        there) and not elsewhere (by an obstacle nothing would cover what they left)."""
        c = self.config
        poses = np.asarray(poses, float).reshape(-1, 3)
        if not c.u_turn_arcs or len(poses) < 4 or self.grid is None:
            return poses, {}
        need = c.robot_circumradius + c.arc_margin

        blocked = None if self.blocked is None else self.blocked & self.inner_area()

        def clear(xy):
            ok = self.clear_of_map_obstacles(xy, need)
            if blocked is not None:
                ok &= np.array([is_clear(p, blocked, self.grid, need) for p in xy], bool)
            return ok

        near_edge = c.headland_offset + c.coverage_radius + c.arc_max_width / 2
        pull = c.arc_pull_back if c.headland else 0.0
        return plan_u_turns(poses, self.goal.area, clear, min_width=c.arc_min_width,
                            max_width=c.arc_max_width, half_length=c.robot_half_length,
                            half_width=c.robot_half_width, margin=c.arc_margin,
                            max_pull_back=lambda xy: pull if self.edge_distance(xy)[0] <= near_edge else 0.0)

    def note_blocked(self, blocked: np.ndarray) -> None:
        """The cells blocked now; keeps since when each has been blocked."""
        now = self.now()
        if self.blocked_since is None or self.blocked_since.shape != blocked.shape:
            self.blocked_since = np.where(blocked, now, np.inf).astype(np.float32)
        else:
            self.blocked_since = np.where(blocked, np.minimum(self.blocked_since, now), np.inf).astype(np.float32)
        self.blocked = blocked

    def blocked_for_long(self, xy, radius: float) -> bool:
        """The nearest blocked cell within ``radius`` of ``xy`` has been blocked for
        ``blocked_wait`` or longer (waiting for it to move is pointless)."""
        if self.blocked is None or self.blocked_since is None:
            return False
        _, cell = nearest_blocked(xy, self.blocked, self.grid, radius)
        if cell is None:
            return False
        ix, iy = self.grid.world_to_cell(*cell)
        if not self.grid.in_bounds(ix, iy):
            return True                                 # off the map: never moves
        return self.now() - float(self.blocked_since[iy, ix]) >= self.config.blocked_wait

    def inner_area(self) -> np.ndarray:
        """bool grid: cells inside the area polygon two cells or more from its edge (lazy;
        nearer, the costmap marks the virtual walls' scan hits)."""
        if self._inner is None:
            self._inner = self._area_eroded(2)
        return self._inner

    def obstacle_area(self) -> np.ndarray:
        """bool grid: cells inside the area polygon ``edge_obstacle_band`` or more from its edge
        and from the map's obstacles (lazy): where an unmapped obstacle is one for the planner
        and the pose checks. Nearer a map obstacle it is that obstacle seen a few cm off (the
        localizer's error: 680 cells round circuit's fountain dropped every early plan)."""
        if self._obstacle_area is None:
            band = self.config.edge_obstacle_band
            self._obstacle_area = self._area_eroded(int(math.ceil(band / self.grid.resolution)))
            if band > 0:
                self._obstacle_area &= self._map_distance() >= band
        return self._obstacle_area

    def _area_eroded(self, cells: int) -> np.ndarray:
        """bool grid: cells inside the area polygon at least ``cells`` cells (square
        neighbourhood) from its edge."""
        inside = rasterize_polygon(self.grid, self.goal.area).astype(np.uint8)
        if cells <= 0:
            return inside.astype(bool)
        return cv2.erode(inside, np.ones((2 * cells + 1, 2 * cells + 1), np.uint8)).astype(bool)

    def solid_obstacles(self, obstacles):
        """The costmap's unmapped obstacles inside the area (``obstacle_area``) with compact
        objects filled (``clearance.solid_obstacles``): what the planner and the pose checks
        get. The cells at the area's edge and outside it are the virtual walls, whose scan
        hits the costmap smears a few cm inwards while the robot turns (with amcl a corner
        pose 0.74 m off both edges read "blocked": 5 s of blocked_wait at a mission's start);
        the edges are kept by the poses' edge clearances instead. Computed once per grid."""
        if obstacles is None:
            return None
        if self._solid is not None and self._solid[0] is obstacles:
            return self._solid[1]
        inside = obstacles & self.obstacle_area() if obstacles.shape == self.grid.data.shape else obstacles
        solid = solid_obstacles(inside, self.grid, self.config.solid_extent)
        self._solid = (obstacles, solid)
        self.memory.observe(solid, self.now())   # each new grid, as the leaves ask (~1 Hz)
        return solid

    def planning_obstacles(self, obstacles):
        """``solid_obstacles`` and the static ones seen before (``StaticMemory``): what the
        targets and the planner get. move_base's costmap reset forgets obstacles farther
        than its reset distance, and they come back only within obstacle_range (5 m): a
        re-plan put 14 poses inside obstacle's box, each waited for and skipped (25 s)."""
        return self.memory.with_memory(self.solid_obstacles(obstacles), self.now())

    @property
    def memory(self) -> "StaticMemory":
        if self._memory is None:
            self._memory = StaticMemory(self.config.static_obstacle_dwell, self.config.static_obstacle_memory)
        return self._memory

    def blocked_cells(self, obstacles) -> np.ndarray:
        """Cells the robot's body must keep off now: the map's and the costmap's unmapped
        obstacles (``obstacles``, may be None), compact ones filled."""
        return blocked_cells(self.grid, self.solid_obstacles(obstacles))

    def clearance_needed(self, index: int) -> float:
        """m the robot needs between pose ``index`` and any obstacle: room to turn in
        place at a corner, room to drive by elsewhere."""
        c = self.config
        if self.corners[index] and c.turn_clearance > 0:
            return max(c.turn_clearance, c.obstacle_clearance)
        return c.obstacle_clearance

    def edge_distance(self, xy) -> tuple:
        """(distance from ``xy`` to the area's boundary, unit inward normal of the nearest
        edge); (inf, (0, 0)) for a degenerate area."""
        ring = np.asarray(self.goal.area, float).reshape(-1, 2)
        best, normal = math.inf, np.zeros(2)
        ccw = _signed_area(ring) > 0
        for a, b in zip(ring, np.roll(ring, -1, axis=0)):
            d = b - a
            length = math.hypot(*d)
            if length < 1e-9:
                continue
            u = d / length
            t = min(max(float(np.dot(np.asarray(xy, float) - a, u)), 0.0), length)
            dist = math.hypot(*(np.asarray(xy, float) - (a + t * u)))
            if dist < best:
                best = dist
                normal = np.array([-u[1], u[0]]) if ccw else np.array([u[1], -u[0]])
        return best, normal

    def run_end(self, index: int, robot=None) -> np.ndarray:
        """The goal for pass pose ``index``: the end of its straight run (the next corner
        pose, or where the path bends), when the robot is within ``approach_distance`` of
        the pose; else the pose."""
        pose = self.poses[index]
        if (not self.config.drive_runs or robot is None
                or math.hypot(pose[0] - robot[0], pose[1] - robot[1]) > self.config.approach_distance):
            return pose
        j = index
        while j + 1 < len(self.poses) and not self.corners[j] and self._clear(j + 1):
            if j > index:
                a = self.poses[j, :2] - self.poses[j - 1, :2]
                b = self.poses[j + 1, :2] - self.poses[j, :2]
                bend = abs(math.remainder(math.atan2(b[1], b[0]) - math.atan2(a[1], a[0]), 2 * math.pi))
                if bend > 0.05:
                    break
            j += 1
        return self.poses[j]

    def _clear(self, index: int) -> bool:
        """Pose ``index`` is not blocked by what was last seen (a run's goal stops short of
        an obstacle found on it: move_base would find no plan to a goal inside it)."""
        if self.blocked is None or self.config.obstacle_clearance <= 0:
            return True
        return is_clear(self.poses[index, :2], self.blocked, self.grid, self.clearance_needed(index) - 0.05)

    def _run_frame(self, index: int, robot):
        """(along, lateral) of ``robot`` in the frame of the straight run that pose
        ``index`` starts (its end: ``run_end``); None for a run shorter than 0.3 m."""
        pose = self.poses[index, :2]
        end = self.run_end(index, (pose[0], pose[1]))[:2]
        run = end - pose
        length = math.hypot(*run)
        if length < 0.3:
            return None
        u = run / length
        rel = np.asarray(robot[:2], float) - pose
        return float(np.dot(rel, u)), abs(float(u[0] * rel[1] - u[1] * rel[0]))

    def off_run(self, index: int, robot) -> bool:
        """True when ``robot`` is more than ``line_tolerance`` off the line of the straight
        run that pass pose ``index`` starts (driven to its end from there, the robot would
        cut across the line the run was planned on: a wall pass 0.2 m off its wall)."""
        if robot is None or self.config.line_tolerance <= 0:
            return False
        frame = self._run_frame(index, robot)
        return frame is not None and frame[1] > self.config.line_tolerance

    def bends_at(self, index: int, angle: float = 0.05) -> bool:
        """True when the path turns at pass pose ``index`` by more than ``angle`` rad (less
        than a corner): the run the robot is on ends there, so it is driven to, not past
        at pass_distance (its goal would be the next run's end, cutting the bend short)."""
        if index <= 0 or index + 1 >= len(self.poses):
            return False
        a = self.poses[index, :2] - self.poses[index - 1, :2]
        b = self.poses[index + 1, :2] - self.poses[index, :2]
        if math.hypot(*a) < 1e-6 or math.hypot(*b) < 1e-6:
            return False
        return abs(math.remainder(math.atan2(b[1], b[0]) - math.atan2(a[1], a[0]), 2 * math.pi)) > angle

    def joined_run(self, index: int, robot) -> bool:
        """A robot joining the run of pose ``index`` is done: within ``join_distance`` of
        the pose, on the line (``line_tolerance``) within ``pass_distance`` before it, or
        past it already (it does not turn back for it)."""
        c = self.config
        pose = self.poses[index, :2]
        if math.hypot(robot[0] - pose[0], robot[1] - pose[1]) <= c.join_distance:
            return True
        frame = self._run_frame(index, robot)
        if frame is None:
            return False
        along, lateral = frame
        return along >= 0.0 or (along >= -c.pass_distance and lateral <= c.line_tolerance)

    def approach_pose(self, pose, robot) -> np.ndarray | None:
        """The stop before ``pose`` when the robot (x, y, yaw) is farther than
        ``approach_distance`` (and not in the wall's band, driving along it) and the pose
        nearer the area's edge than ``turn_clearance``: the pose moved off the edge
        (``keep_turn_room``); else None."""
        c = self.config
        if robot is None or c.turn_clearance <= 0 or c.approach_distance <= 0:
            return None
        pose = np.asarray(pose, float).reshape(3)
        way = pose[:2] - np.asarray(robot[:2], float)
        far = math.hypot(*way)
        moved = keep_turn_room(pose.reshape(1, 3), np.ones(1, bool), self.goal.area, c.turn_clearance,
                               c.corner_turn_clearance)[0]
        if np.allclose(moved[:2], pose[:2]) or far < 0.3:
            return None
        # Nearer: only a way in that heads into the edge (steeper than approach_angle);
        # along a lane the way is parallel to the wall. Farther too when the robot is in
        # the wall's band already (no farther off it than a turn pose) and the way runs
        # along the wall (a headland run): a stop off the edge first made it drive the
        # whole run diagonally, 0.5 -> 0.66 m off the wall, leaving the edge's strip.
        _, inward = self.edge_distance(pose[:2])
        into = -float(np.dot(way, inward)) / far
        in_band = self.edge_distance(robot[:2])[0] <= c.turn_clearance + c.line_tolerance
        if into < math.sin(c.approach_angle) and (far <= c.approach_distance or in_band):
            return None
        return moved

    def turn_room(self, poses) -> np.ndarray:
        """``poses`` as the robot can drive them: each heading for the next pose (a planner's
        in-between headings, e.g. diagonal ones at wall steps, would make the robot turn in
        place where it has no room), then turn room from the area's edges
        (``keep_turn_room``). Unchanged when ``turn_clearance`` is 0."""
        poses = np.asarray(poses, float).reshape(-1, 3)
        if self.config.turn_clearance <= 0 or len(poses) == 0:
            return poses
        poses = heading_to_next(simplify(poses, self.config.jog_tolerance))
        corners = corner_flags(poses, self.config.corner_angle)
        moved = keep_turn_room(poses, corners, self.goal.area, self.config.turn_clearance,
                               self.config.corner_turn_clearance)
        moved = self._map_turn_room(moved, corners)
        return rejoin_lanes(poses, moved, self.config.rejoin_distance, self.config.rejoin_angle)

    def _map_turn_room(self, poses, corners) -> np.ndarray:
        """Corner poses moved ``corner_turn_clearance`` off the map's obstacles too (a wall
        the area runs over, a block in its corner: the headland round them turns there),
        where that takes at most ``clear_shift`` and keeps them as far inside the area
        (``keep_turn_room`` moved them off the area's edges). At 0.56 m from circuit's block
        and 0.53 m from the edge the robot stood 30 s at such a corner."""
        c = self.config
        need = max(c.corner_turn_clearance, c.turn_clearance)
        out = np.asarray(poses, float).copy()
        if self.grid is None or len(out) == 0:
            return out
        tight = np.nonzero(np.asarray(corners, bool) & ~self.clear_of_map_obstacles(out[:, :2], need))[0]
        walls = ~self.grid.free_mask() if len(tight) else None
        for i in tight:
            moved = clear_pose(out[i], walls, self.grid, need, c.clear_shift)
            if moved is None:
                continue
            before, after = self.edge_distance(out[i, :2])[0], self.edge_distance(moved[:2])[0]
            if after >= min(before, c.turn_clearance) - 0.5 * self.grid.resolution:
                out[i] = moved
        return out

    def headland_free(self):
        """The map's free space over the area, whose outline the headland rings follow too
        (``edges.map_free_space``); None: the area's outline (headland_map_obstacles off)."""
        c = self.config
        if not c.headland_map_obstacles:
            return None
        if self._headland_free is None:
            from coverage_nav.coordinator.edges import map_free_space
            self._headland_free = map_free_space(self.grid, self.goal.area, c.headland_obstacle_min_area)
        return self._headland_free

    def clear_of_map_obstacles(self, xy, distance: float) -> np.ndarray:
        """Bool per point: at least ``distance`` m from every occupied or unknown map cell
        (and on the map)."""
        xy = np.asarray(xy, float).reshape(-1, 2)
        ix, iy = self.grid.world_to_cell(xy[:, 0], xy[:, 1])
        h, w = self._map_distance().shape
        inside = (ix >= 0) & (iy >= 0) & (ix < w) & (iy < h)
        ok = np.zeros(len(xy), bool)
        ok[inside] = self._map_distance()[iy[inside], ix[inside]] >= distance
        return ok

    def _map_distance(self) -> np.ndarray:
        """m, map cell -> its centre's distance to the nearest occupied or unknown cell's (lazy)."""
        from scipy import ndimage
        if self._free_distance is None:
            self._free_distance = ndimage.distance_transform_edt(self.grid.free_mask()) * self.grid.resolution
        return self._free_distance

    def execution_time(self) -> float:
        return 0.0 if self.started_at is None else self.now() - self.started_at


def _signed_area(ring: np.ndarray) -> float:
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))

