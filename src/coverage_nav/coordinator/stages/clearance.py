"""Poses kept clear of obstacles: the map's and those the map lacks (the costmap's, an
unmapped box, a parked machine).

A plan is made over what was known when it was made; an obstacle found later sits on
some of its poses or beside them. Sent such a pose, move_base tries for a minute (its
oscillation timeout and four recoveries) before it gives up. Instead, before a pose is
driven to, it is checked against the cells blocked now: a pose nearer an obstacle than
the robot needs (``need``: the turn room of a pose where it turns in place, less where it
drives on) is pushed straight away from the nearest blocked cell, like ``keep_turn_room``
pushes turn poses off the area's edges; a pose that cannot be pushed clear within
``max_shift`` (it is inside the obstacle) is reported blocked and is not sent.

ROS-free: a bool grid of blocked cells (``GridMap`` geometry) in, poses out; the functions
of a mission ``m`` read its plan and what it saw last (``MissionState``).
"""
from __future__ import annotations

import math

import numpy as np

from coverage_nav.coordinator.stages.area_maps import edge_distance


def nearest_blocked(xy, blocked: np.ndarray, grid, radius: float):
    """(distance in m, (x, y) of the nearest blocked cell's centre) among the cells within
    ``radius`` of ``xy``; (inf, None) when there is none. Cells off the grid count as
    blocked (the robot has no map there)."""
    x, y = float(xy[0]), float(xy[1])
    res = grid.resolution
    ix, iy = grid.world_to_cell(x, y)
    r = int(math.ceil(radius / res)) + 1
    x0, x1, y0, y1 = int(ix) - r, int(ix) + r + 1, int(iy) - r, int(iy) + r + 1
    h, w = blocked.shape
    window = np.ones((y1 - y0, x1 - x0), bool)            # off the grid: blocked
    sx0, sx1, sy0, sy1 = max(x0, 0), min(x1, w), max(y0, 0), min(y1, h)
    if sx0 < sx1 and sy0 < sy1:
        window[sy0 - y0:sy1 - y0, sx0 - x0:sx1 - x0] = blocked[sy0:sy1, sx0:sx1]
    rows, cols = np.nonzero(window)
    if len(rows) == 0:
        return math.inf, None
    cx, cy = grid.cell_to_world(cols + x0, rows + y0)
    d = np.hypot(cx - x, cy - y)
    k = int(np.argmin(d))
    if d[k] > radius:
        return math.inf, None
    return float(d[k]), (float(cx[k]), float(cy[k]))


def clear_pose(pose, blocked: np.ndarray, grid, need: float, max_shift: float,
               iterations: int = 4):
    """``pose`` (x, y, yaw) moved until no blocked cell is nearer than ``need`` (m); its
    heading kept. None when that takes more than ``max_shift`` (or does not converge: a
    pose in a gap narrower than 2 ``need``). A cell's centre is half a cell from its edge,
    which the test allows for."""
    pose = np.asarray(pose, float).reshape(3).copy()
    start = pose[:2].copy()
    need_c = need + 0.5 * grid.resolution
    for _ in range(iterations):
        dist, cell = nearest_blocked(pose[:2], blocked, grid, need_c)
        if cell is None:
            return pose if math.hypot(*(pose[:2] - start)) <= max_shift else None
        away = pose[:2] - np.asarray(cell)
        norm = math.hypot(*away)
        if norm < 1e-9:
            return None                                    # on the blocked cell itself
        pose[:2] += (need_c - dist + 1e-3) * away / norm
        if math.hypot(*(pose[:2] - start)) > max_shift:
            return None
    dist, _ = nearest_blocked(pose[:2], blocked, grid, need_c)
    return pose if math.isinf(dist) else None


def is_clear(xy, blocked: np.ndarray, grid, need: float) -> bool:
    """No blocked cell nearer than ``need`` to ``xy``."""
    return math.isinf(nearest_blocked(xy, blocked, grid, need + 0.5 * grid.resolution)[0])


def solid_obstacles(obstacles: np.ndarray | None, grid, max_extent: float = 3.0):
    """``obstacles`` (the costmap's cells the map lacks) with each compact object filled:
    a lidar marks only the faces it sees, so an unmapped box seen from one corner is an
    L of cells whose inside looks free, and a planner puts poses there. Each 8-connected
    group of cells (gaps of a cell bridged) no wider than ``max_extent`` m becomes its
    convex hull; larger groups (a wall the map lacks, the virtual walls' outside) stay as
    they are. None stays None."""
    if obstacles is None or not obstacles.any():
        return obstacles
    import cv2
    from scipy import ndimage
    bridged = cv2.dilate(obstacles.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    labels, n = ndimage.label(bridged, structure=np.ones((3, 3)))
    out = obstacles.copy()
    limit = max_extent / grid.resolution
    filled = np.zeros(obstacles.shape, np.uint8)
    for k, box in enumerate(ndimage.find_objects(labels), start=1):
        if box is None:
            continue
        rows, cols = box
        if rows.stop - rows.start > limit or cols.stop - cols.start > limit:
            continue
        ys, xs = np.nonzero((labels[box] == k) & obstacles[box])
        if len(xs) < 3:
            continue
        hull = cv2.convexHull(np.c_[xs + cols.start, ys + rows.start].astype(np.int32))
        cv2.fillConvexPoly(filled, hull, 1)
    return out | filled.astype(bool)


def blocked_cells(grid, obstacles: np.ndarray | None) -> np.ndarray:
    """Cells the robot's body must keep off: not free on the map, or an obstacle the map
    lacks (``obstacles``, may be None; pass them through ``solid_obstacles`` first)."""
    blocked = ~grid.free_mask()
    if obstacles is not None and obstacles.shape == blocked.shape:
        blocked |= obstacles
    return blocked


def square_blocked(x: float, y: float, yaw: float, half: float, blocked: np.ndarray, grid) -> bool:
    """A square of half side ``half`` centred at (x, y), turned by ``yaw`` (the footprint
    with its padding, rounded up to a square), covers a blocked cell (or leaves the grid)."""
    n = max(2, int(math.ceil(2.0 * half / (0.5 * grid.resolution))) + 1)
    s = np.linspace(-half, half, n)
    u, v = np.meshgrid(s, s)
    c, si = math.cos(yaw), math.sin(yaw)
    ix, iy = grid.world_to_cell(x + c * u - si * v, y + si * u + c * v)
    h, w = blocked.shape
    inside = (ix >= 0) & (iy >= 0) & (ix < w) & (iy < h)
    if not inside.all():
        return True
    return bool(blocked[iy, ix].any())


class StaticMemory:
    """Unmapped obstacles the mission keeps after the costmap forgot them: a cell seen solid
    ``dwell`` s in a row (a box, a parked machine; not a person walking by) stays an
    obstacle for ``memory`` s after it was last seen. ``observe`` each new solid grid;
    ``with_memory`` adds the remembered cells to one."""

    def __init__(self, dwell: float, memory: float):
        self.dwell, self.memory = dwell, memory
        self.first_seen = self.until = None

    def observe(self, solid, now: float) -> None:
        if solid is None or self.memory <= 0:
            return
        if self.first_seen is None or self.first_seen.shape != solid.shape:
            self.first_seen = np.full(solid.shape, np.nan)
            self.until = np.full(solid.shape, -np.inf)
        self.first_seen[solid & np.isnan(self.first_seen)] = now
        self.first_seen[~solid] = np.nan
        with np.errstate(invalid="ignore"):
            static = solid & (now - self.first_seen >= self.dwell)
        self.until[static] = now + self.memory

    def with_memory(self, solid, now: float):
        if solid is None or self.until is None or self.until.shape != solid.shape:
            return solid
        kept = (self.until >= now) & ~solid
        return solid | kept if kept.any() else solid


class UnmappedObstacles:
    """The costmap's obstacles the map lacks, as the planner and the pose checks get them:
    the cells inside ``obstacle_area()`` (``AreaMaps.obstacle_area``) with compact objects
    filled (``solid``), the static ones kept after the costmap forgot them (``planning``),
    and with the map's obstacles (``blocked_cells``). ``clock() -> s`` stamps what the
    memory sees."""

    def __init__(self, grid, obstacle_area, config, clock):
        self.grid, self.obstacle_area, self.config, self.clock = grid, obstacle_area, config, clock
        self.memory = StaticMemory(config.static_obstacle_dwell, config.static_obstacle_memory)
        self._last = None                          # (obstacles, solid(obstacles)): the last one

    def solid(self, obstacles):
        """The unmapped obstacles inside the area with compact objects filled
        (``solid_obstacles``). The cells at the area's edge and outside it are the virtual
        walls, whose scan hits the costmap smears a few cm inwards while the robot turns
        (with amcl a corner pose 0.74 m off both edges read "blocked": 5 s of blocked_wait
        at a mission's start); the edges are kept by the poses' edge clearances instead.
        Computed once per grid."""
        if obstacles is None:
            return None
        if self._last is not None and self._last[0] is obstacles:
            return self._last[1]
        inside = obstacles & self.obstacle_area() if obstacles.shape == self.grid.data.shape else obstacles
        solid = solid_obstacles(inside, self.grid, self.config.solid_extent)
        self._last = (obstacles, solid)
        self.memory.observe(solid, self.clock())   # each new grid, as the leaves ask (~1 Hz)
        return solid

    def planning(self, obstacles):
        """``solid`` and the static ones seen before (``StaticMemory``): what the targets and
        the planner get. move_base's costmap reset forgets obstacles farther than its reset
        distance, and they come back only within obstacle_range (5 m): a re-plan put 14
        poses inside obstacle's box, each waited for and skipped (25 s)."""
        return self.memory.with_memory(self.solid(obstacles), self.clock())

    def blocked_cells(self, obstacles) -> np.ndarray:
        """Cells the robot's body must keep off now: the map's and the unmapped obstacles
        (``obstacles``, may be None), compact ones filled."""
        return blocked_cells(self.grid, self.solid(obstacles))


def clearance_needed(m, index: int) -> float:
    """m the robot needs between pose ``index`` of mission ``m``'s plan and any obstacle:
    room to turn in place at a corner, room to drive by elsewhere."""
    c = m.config
    if m.corners[index] and c.turn_clearance > 0:
        return max(c.turn_clearance, c.obstacle_clearance)
    return c.obstacle_clearance


def blocked_for_long(m, xy, radius: float) -> bool:
    """The nearest cell of ``m.blocked`` within ``radius`` of ``xy`` has been blocked for
    ``blocked_wait`` or longer (waiting for it to move is pointless)."""
    if m.blocked is None or m.blocked_since is None:
        return False
    _, cell = nearest_blocked(xy, m.blocked, m.grid, radius)
    if cell is None:
        return False
    ix, iy = m.grid.world_to_cell(*cell)
    if not m.grid.in_bounds(ix, iy):
        return True                                 # off the map: never moves
    return m.now() - float(m.blocked_since[iy, ix]) >= m.config.blocked_wait


def cleared_pose(m, index: int, pose=None):
    """Pose ``index`` of mission ``m``'s plan (or ``pose`` in its place) moved clear of
    ``m.blocked``, not into the virtual walls instead; None when it cannot be."""
    c = m.config
    pose = m.poses[index] if pose is None else np.asarray(pose, float)
    need = clearance_needed(m, index)
    moved = clear_pose(pose, m.blocked, m.grid, need, c.clear_shift)
    if moved is not None and not np.allclose(moved[:2], pose[:2]):
        # Half a cell of slack: a move straight off an obstacle's cell a few mm towards the
        # wall is no move into it (circuit: a corner by a block, 1 mm nearer, stood 10 s x 3).
        edge_now, _ = edge_distance(m.goal.area, moved[:2])
        if edge_now < min(need, edge_distance(m.goal.area, pose[:2])[0]) - 0.5 * m.grid.resolution:
            return None
    return moved
