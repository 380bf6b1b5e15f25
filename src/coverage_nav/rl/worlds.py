"""Randomised training worlds in the flat 2-D geometry the policy sees.

A world is what a flat cloud can show: line segments (room walls, inner walls with
passages, box outlines, the virtual walls of an area polygon, which virtual_boundary
turns into returns), static discs (cylinders) and walking people (discs that go back and
forth between two points, some standing). It is rasterised once into an occupancy grid
for the geodesic field (the path and the progress reward); the walkers are not on it.

Every draw comes from the Generator handed in, so a world is a function of its seed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from coverage_nav.rl.path import GeodesicField

RESOLUTION = 0.1   # m, grid of the geodesic field


@dataclass
class World2D:
    segments: np.ndarray      # (S, 4) x1 y1 x2 y2
    discs: np.ndarray         # (C, 3) x y r, static
    people_a: np.ndarray      # (P, 2) one end of each walker's line
    people_b: np.ndarray      # (P, 2) the other end (== a: standing)
    people_speed: np.ndarray  # (P,) m/s
    people_phase: np.ndarray  # (P,) in [0, 2)
    people_radius: np.ndarray  # (P,)
    occupied: np.ndarray      # (H, W) bool, the static world on the grid
    origin: tuple             # (x, y) of the grid's cell (0, 0)
    start: tuple = (0.0, 0.0, 0.0)
    goal: tuple = (0.0, 0.0)
    field: GeodesicField | None = None

    def people_at(self, t: float) -> np.ndarray:
        """(P, 3) x y r of the walkers at time t (triangle wave between a and b)."""
        if not len(self.people_a):
            return np.zeros((0, 3))
        length = np.maximum(np.hypot(*(self.people_b - self.people_a).T), 1e-6)
        u = (self.people_phase + t * self.people_speed / length) % 2.0
        u = np.where(u > 1.0, 2.0 - u, u)[:, None]
        xy = self.people_a + u * (self.people_b - self.people_a)
        return np.c_[xy, self.people_radius]


def _box_segments(cx, cy, yaw, sx, sy) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]]) * 0.5
    pts = local @ np.array([[c, s], [-s, c]]) + (cx, cy)
    return np.c_[pts, np.roll(pts, -1, axis=0)]


def _wall_with_gaps(rng, p, q, gap_min) -> list:
    """Segments of the wall p-q with one or two passages cut in it."""
    length = float(np.hypot(*(q - p)))
    gaps = []
    for _ in range(rng.integers(1, 3)):
        w = rng.uniform(gap_min, gap_min + 1.8) if rng.random() < 0.7 else rng.uniform(gap_min, gap_min + 0.3)
        c = rng.uniform(w / 2 + 0.5, max(w / 2 + 0.6, length - w / 2 - 0.5))
        gaps.append((c - w / 2, c + w / 2))
    gaps.sort()
    cuts, s0 = [], 0.0
    for a, b in gaps:
        if a > s0:
            cuts.append((s0, a))
        s0 = max(s0, b)
    if s0 < length:
        cuts.append((s0, length))
    d = (q - p) / length
    return [np.r_[p + d * a, p + d * b] for a, b in cuts if b - a > 0.05]


def _outline(rng, w, h) -> np.ndarray:
    """The arena's outer boundary, closed: a rectangle of walls or a star-shaped area polygon."""
    if rng.random() < 0.5:
        pts = np.array([[0, 0], [w, 0], [w, h], [0, h]], dtype=float)
    else:
        n = int(rng.integers(5, 10))
        ang = np.sort(rng.uniform(0, 2 * math.pi, n))
        rad = rng.uniform(0.7, 1.0, n)
        pts = np.c_[w / 2 + rad * (w / 2) * np.cos(ang), h / 2 + rad * (h / 2) * np.sin(ang)]
    return pts


def random_world(rng: np.random.Generator, robot_width=0.84, footprint_radius=0.58,
                 goal_range=(2.0, 12.0), people_max=3, wall_goal=False) -> World2D:
    """A world with a start pose and a goal the geodesic field reaches (retried until so).
    ``wall_goal``: the goal lies 0.50-0.62 m off the nearest wall, as coverage poses do."""
    for _ in range(50):
        world = _draw_world(rng, robot_width, people_max)
        if _place_start_goal(rng, world, footprint_radius, goal_range, wall_goal):
            return world
    raise RuntimeError("random_world: no start/goal pair found in 50 worlds")


def _draw_world(rng, robot_width, people_max) -> World2D:
    w, h = rng.uniform(10.0, 24.0), rng.uniform(10.0, 24.0)
    outline = _outline(rng, w, h)
    segs = [np.c_[outline, np.roll(outline, -1, axis=0)]]
    gap_min = robot_width + 0.3
    for _ in range(rng.choice(4, p=[0.3, 0.35, 0.25, 0.1])):
        if rng.random() < 0.5:    # across the arena, axis-aligned
            x = rng.uniform(0.25, 0.75) * w
            p, q = (np.array([x, 0.0]), np.array([x, h])) if rng.random() < 0.5 else \
                (np.array([0.0, x * h / w]), np.array([w, x * h / w]))
        else:                      # a free-standing wall at any angle
            p = rng.uniform([0, 0], [w, h])
            a = rng.uniform(0, math.pi)
            q = p + rng.uniform(2.0, 8.0) * np.array([math.cos(a), math.sin(a)])
        segs += [np.asarray(s)[None] for s in _wall_with_gaps(rng, p, q, gap_min)]
    boxes = []
    for _ in range(rng.integers(0, 11)):
        b = (*rng.uniform([0, 0], [w, h]), rng.uniform(0, math.pi), *rng.uniform(0.3, 2.0, 2))
        boxes.append(b)
        segs.append(_box_segments(*b))
    n_c = int(rng.integers(0, 9))
    discs = np.c_[rng.uniform([0, 0], [w, h], (n_c, 2)), rng.uniform(0.1, 0.6, n_c)]
    n_p = int(rng.integers(0, people_max + 1)) if rng.random() < 0.6 else 0
    a = rng.uniform([0, 0], [w, h], (n_p, 2))
    ang = rng.uniform(0, 2 * math.pi, n_p)
    length = rng.uniform(2.0, 10.0, n_p)
    b = a + length[:, None] * np.c_[np.cos(ang), np.sin(ang)]
    standing = rng.random(n_p) < 0.2
    b[standing] = a[standing]
    segments = np.concatenate(segs, axis=0).astype(float)
    origin = (-1.0, -1.0)
    occ = _rasterise(segments, discs, boxes, outline, origin, w + 2.0, h + 2.0)
    return World2D(segments, discs, a, b, rng.uniform(0.3, 1.3, n_p), rng.uniform(0, 2, n_p),
                   rng.uniform(0.25, 0.35, n_p), occ, origin)


def _rasterise(segments, discs, boxes, outline, origin, w, h) -> np.ndarray:
    nx, ny = int(math.ceil(w / RESOLUTION)), int(math.ceil(h / RESOLUTION))
    img = np.zeros((ny, nx), dtype=np.uint8)
    to_px = lambda p: np.round((np.asarray(p) - origin) / RESOLUTION - 0.5).astype(np.int32)  # noqa: E731
    inside = np.zeros_like(img)
    cv2.fillPoly(inside, [to_px(outline).reshape(-1, 1, 2)], 1)
    img[inside == 0] = 1
    for s in segments:
        cv2.line(img, tuple(int(v) for v in to_px(s[:2])), tuple(int(v) for v in to_px(s[2:])), 1, 1)
    for b in boxes:
        cv2.fillPoly(img, [to_px(_box_segments(*b)[:, :2]).reshape(-1, 1, 2)], 1)
    for x, y, r in discs:
        cx, cy = to_px((x, y))
        cv2.circle(img, (int(cx), int(cy)), max(1, int(round(r / RESOLUTION))), 1, -1)
    return img.astype(bool)


def _place_start_goal(rng, world: World2D, footprint_radius, goal_range, wall_goal=False) -> bool:
    clear = cv2.distanceTransform((~world.occupied).astype(np.uint8), cv2.DIST_L2, 5) * RESOLUTION
    start_cells = np.argwhere(clear >= footprint_radius + 0.07)
    goal_cells = np.argwhere((clear >= 0.50) & (clear <= 0.62)) if wall_goal else \
        np.argwhere(clear >= footprint_radius - 0.05)
    if not len(start_cells) or not len(goal_cells):
        return False
    people = world.people_at(0.0)
    for _ in range(20):
        iy, ix = start_cells[rng.integers(len(start_cells))]
        sx, sy = (ix + 0.5) * RESOLUTION + world.origin[0], (iy + 0.5) * RESOLUTION + world.origin[1]
        if len(people) and np.min(np.hypot(people[:, 0] - sx, people[:, 1] - sy) - people[:, 2]) < 1.5:
            continue
        d = np.hypot((goal_cells[:, 1] + 0.5) * RESOLUTION + world.origin[0] - sx,
                     (goal_cells[:, 0] + 0.5) * RESOLUTION + world.origin[1] - sy)
        ok = np.flatnonzero((d >= goal_range[0]) & (d <= goal_range[1]))
        if not len(ok):
            continue
        gy, gx = goal_cells[ok[rng.integers(len(ok))]]
        goal = ((gx + 0.5) * RESOLUTION + world.origin[0], (gy + 0.5) * RESOLUTION + world.origin[1])
        field = GeodesicField(world.occupied, RESOLUTION, world.origin, goal)
        g = field.value([(sx, sy)])[0]
        if not field.ok or not np.isfinite(g) or g > 2.5 * max(d.min(), math.hypot(goal[0] - sx, goal[1] - sy)) + 2:
            continue
        world.start = (sx, sy, rng.uniform(-math.pi, math.pi))
        world.goal = goal
        world.field = field
        return True
    return False


def world_from_shapes(segments, discs=(), start=(0.0, 0.0, 0.0), goal=(1.0, 0.0), people=(),
                      margin: float = 1.0) -> World2D:
    """A hand-made world (tests, scenarios): segments (S, 4), discs (C, 3), walkers as
    (ax, ay, bx, by, speed, radius) rows; the grid spans the shapes and poses + margin."""
    segs = np.asarray(segments, dtype=float).reshape(-1, 4)
    discs = np.asarray(discs, dtype=float).reshape(-1, 3)
    people = np.asarray(people, dtype=float).reshape(-1, 6)
    pts = np.concatenate([segs[:, :2], segs[:, 2:], discs[:, :2], [start[:2], goal[:2]]])
    lo, hi = pts.min(0) - margin, pts.max(0) + margin
    origin = (float(lo[0]), float(lo[1]))
    outline = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]) + \
        np.array([[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]])
    occ = _rasterise(segs, discs, [], outline, origin, *(hi - lo))
    w = World2D(segs, discs, people[:, 0:2], people[:, 2:4], people[:, 4], np.zeros(len(people)),
                people[:, 5], occ, origin, tuple(float(v) for v in start), (float(goal[0]), float(goal[1])))
    w.field = GeodesicField(occ, RESOLUTION, origin, w.goal)
    return w
