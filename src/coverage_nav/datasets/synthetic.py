"""HouseExpo-like synthetic floor plans, deterministic from (seed, index).

Each layout is in HouseExpo's JSON schema (see ``houseexpo``) so the same renderer reads
both. A plan is built in metres with shapely, in five steps:

  I.   outline: a rectangle of 4.5-6.5 m per side (renders 500-700 px with the 25 px
       pad), or an L (a corner cut off) or a U (a notch cut into one side);
  II.  rooms: recursive splits of the largest room by straight 0.1 m walls, 1-8 rooms,
       none narrower than 1.5 m (nor a wall that close to a parallel edge of the
       outline); a split may instead carve a 1.0-1.3 m corridor strip;
  III. doors: every split wall gets one 0.8-1.0 m door where both of its sides are
       inside the outline; later walls keep clear of earlier doors;
  IV.  pillars: 0-2 square pillars of 0.2-0.35 m, at least 0.9 m from walls;
  V.   the free space (outline - walls - pillars) must be one piece, and stay one piece
       when eroded by a robot radius plus a margin (every room reachable); otherwise
       the attempt is drawn again from the next sub-seed.

Walls reach the outline, so the free space has no holes except the pillars; those are
joined to the outline by a zero-width cut, because HouseExpo's ``verts`` is one ring.
"""
from __future__ import annotations

import numpy as np
from shapely.geometry import LineString, Point, Polygon, box
from shapely.geometry.polygon import orient
from shapely.ops import nearest_points, unary_union

from coverage_nav.datasets.houseexpo import BORDER_PAD, PIXELS_PER_METRE

SIDE_M = (4.5, 6.5)           # bounding-box side, m
SNAP_M = 0.05                 # every coordinate on this grid (whole pixels)
WALL_M = 0.10                 # wall thickness
DOOR_M = (0.8, 1.0)           # door width
MIN_ROOM_M = 1.5              # smallest room side
CORRIDOR_M = (1.0, 1.3)       # corridor width
CORRIDOR_P = 0.25             # chance that a split carves a corridor
DOOR_CLEAR_M = 0.45           # a new wall keeps this far from existing doors
PILLAR_M = (0.2, 0.35)        # pillar side
PILLAR_CLEAR_M = 0.9          # pillar to walls and to other pillars
REACH_CLEARANCE_M = 0.32      # erosion that must leave the free space in one piece
MAX_ROOMS = 8
SPLIT_TRIES = 12            # random cut positions tried per room
MAX_ATTEMPTS = 50
ROOM_KINDS = ("bedroom", "living_room", "kitchen", "bathroom", "office", "dining_room",
              "storage")


class GenerationError(RuntimeError):
    """No valid layout in MAX_ATTEMPTS draws (does not happen with the defaults)."""


def _snap(v):
    return float(np.round(np.asarray(v) / SNAP_M) * SNAP_M)


def _outline(rng, w, h) -> Polygon:
    """I. rectangle, L or U shape inside the box [0, w] x [0, h]."""
    full = box(0, 0, w, h)
    kind = rng.choice(["rect", "L", "U"], p=[0.4, 0.35, 0.25])
    if kind == "L":
        cw, ch = _snap(w * rng.uniform(0.3, 0.5)), _snap(h * rng.uniform(0.3, 0.5))
        x0 = 0.0 if rng.random() < 0.5 else w - cw
        y0 = 0.0 if rng.random() < 0.5 else h - ch
        return full.difference(box(x0, y0, x0 + cw, y0 + ch))
    if kind == "U":
        horizontal = rng.random() < 0.5       # notch in a bottom/top side, else left/right
        length, depth_of = (w, h) if horizontal else (h, w)
        nw, nd = _snap(length * rng.uniform(0.25, 0.4)), _snap(depth_of * rng.uniform(0.3, 0.45))
        a = _snap(rng.uniform(1.0, length - 1.0 - nw))   # arms of >= 1 m
        b = 0.0 if rng.random() < 0.5 else depth_of - nd
        cut = box(a, b, a + nw, b + nd) if horizontal else box(b, a, b + nd, a + nw)
        return full.difference(cut)
    return full


class _Plan:
    """II-III. rooms as boxes of the bounding box, walls and doors as shapely shapes."""

    def __init__(self, rng, outline: Polygon):
        self.rng, self.outline = rng, outline
        w, h = outline.bounds[2], outline.bounds[3]
        self.rooms = [(box(0, 0, w, h), "room")]
        self.walls, self.doors = [], []

    def n_rooms(self) -> int:
        return sum(1 for r, _ in self.rooms if r.intersection(self.outline).area >= 1.0)

    def _wall(self, axis: int, s: float, cell) -> LineString:
        x0, y0, x1, y1 = cell.bounds
        return LineString([(s, y0), (s, y1)] if axis == 0 else [(x0, s), (x1, s)])

    def _door(self, line: LineString) -> Polygon | None:
        """A door box on ``line`` where both sides are inside the outline, or None."""
        inner = self.outline.buffer(-(WALL_M + 0.1), join_style=2)
        ends = 2 * WALL_M                              # no door flush with a crossing wall
        inside = _shortened(line, ends).intersection(inner)
        parts = [g for g in getattr(inside, "geoms", [inside]) if g.length > 0]
        width = _snap(self.rng.uniform(*DOOR_M))
        parts = [g for g in parts if g.length >= width + 2 * SNAP_M]
        if not parts:
            return None
        seg = max(parts, key=lambda g: g.length)
        t = _snap(self.rng.uniform(0.0, seg.length - width))
        a, b = seg.interpolate(t), seg.interpolate(t + width)
        # the gap spans the wall's thickness (and a little more, so no sliver is left)
        lo = (min(a.x, b.x) - WALL_M, min(a.y, b.y) - WALL_M)
        hi = (max(a.x, b.x) + WALL_M, max(a.y, b.y) + WALL_M)
        vertical = a.x == b.x
        return (box(lo[0], min(a.y, b.y), hi[0], max(a.y, b.y)) if vertical
                else box(min(a.x, b.x), lo[1], max(a.x, b.x), hi[1]))

    def _clear_of_outline(self, axis, cuts, lo, hi) -> bool:
        """No wall parallel to an outline edge of an L or U and closer than a room's
        width: the strip between them would be too narrow for the robot to enter."""
        edges = {round(float(c[axis]), 3) for c in self.outline.exterior.coords}
        return all(abs(c - e) < 1e-6 or abs(c - e) >= MIN_ROOM_M
                   for c in cuts for e in edges if lo < e < hi)

    def _clear_of_doors(self, line: LineString) -> bool:
        return all(line.distance(d) >= DOOR_CLEAR_M for d in self.doors)

    def _add_wall(self, axis, s, cell) -> bool:
        line = self._wall(axis, s, cell)
        if not self._clear_of_doors(line):
            return False
        door = self._door(line)
        if door is None:
            return False
        self.walls.append(line.buffer(WALL_M / 2, cap_style=3))
        self.doors.append(door)
        return True

    def split(self, index: int) -> bool:
        """Split room ``index`` once (into two rooms, or two rooms and a corridor)."""
        cell, _ = self.rooms[index]
        x0, y0, x1, y1 = cell.bounds
        axis = int(np.argmax([x1 - x0, y1 - y0]))      # cut across the longer side
        lo, hi = (x0, x1) if axis == 0 else (y0, y1)
        corridor = _snap(self.rng.uniform(*CORRIDOR_M)) if self.rng.random() < CORRIDOR_P else 0.0
        room = hi - lo - SNAP_M                         # a margin against rounding
        if room < 2 * MIN_ROOM_M + corridor:
            corridor = 0.0
        if room < 2 * MIN_ROOM_M:
            return False
        s = _snap(self.rng.uniform(lo + MIN_ROOM_M, hi - MIN_ROOM_M - corridor))
        cuts = [s] + ([s + corridor] if corridor else [])
        if not self._clear_of_outline(axis, cuts, lo, hi):
            return False
        walls, doors = len(self.walls), len(self.doors)
        if not all(self._add_wall(axis, c, cell) for c in cuts):
            del self.walls[walls:], self.doors[doors:]
            return False
        edges = [lo] + cuts + [hi]
        pieces = [box(a, y0, b, y1) if axis == 0 else box(x0, a, x1, b)
                  for a, b in zip(edges[:-1], edges[1:])]
        kinds = ["room", "corridor", "room"] if corridor else ["room", "room"]
        self.rooms[index:index + 1] = list(zip(pieces, kinds))
        return True

    def build(self, target: int):
        """Split the largest splittable room until ``target`` rooms (or none splits)."""
        blocked = set()
        while self.n_rooms() < target:
            order = sorted((i for i, (r, k) in enumerate(self.rooms)
                            if k == "room" and r.bounds not in blocked),
                           key=lambda i: -self.rooms[i][0].intersection(self.outline).area)
            if not order:
                return
            i = order[0]
            if not any(self.split(i) for _ in range(SPLIT_TRIES)):
                blocked.add(self.rooms[i][0].bounds)


def _shortened(line: LineString, by: float) -> LineString:
    a, b = (np.asarray(p) for p in line.coords)
    u = (b - a) / np.linalg.norm(b - a)
    return LineString([a + by * u, b - by * u])


def _pillars(rng, plan: _Plan, free: Polygon) -> list:
    """IV. square pillars well inside rooms (not corridors)."""
    out = []
    for _ in range(int(rng.integers(0, 3))):
        side = _snap(rng.uniform(*PILLAR_M))
        for _try in range(10):
            x0, y0, x1, y1 = free.bounds
            c = Point(_snap(rng.uniform(x0, x1)), _snap(rng.uniform(y0, y1)))
            sq = c.buffer(side / 2, cap_style=3)
            in_corridor = any(k == "corridor" and r.contains(c) for r, k in plan.rooms)
            if (not in_corridor and free.buffer(-PILLAR_CLEAR_M).contains(sq)
                    and all(sq.distance(p) >= PILLAR_CLEAR_M for p in out)):
                out.append(sq)
                break
    return out


def _single_ring(free: Polygon) -> list:
    """The free polygon as one ring: each hole joined to the ring by a zero-width cut,
    nearest hole first (so a cut never crosses a hole that is still open)."""
    free = orient(free, 1.0)                          # exterior CCW, holes CW
    ring = [tuple(p) for p in free.exterior.coords[:-1]]
    holes = [[tuple(p) for p in h.coords[:-1]] for h in free.interiors]
    while holes:
        line = LineString(ring + ring[:1])
        k = min(range(len(holes)), key=lambda j: line.distance(Polygon(holes[j]).exterior))
        hole = holes.pop(k)
        p, q = nearest_points(line, LineString(hole + hole[:1]))
        i = _segment_index(ring, p)
        j = _segment_index(hole, q)
        loop = [q.coords[0]] + hole[j + 1:] + hole[:j + 1] + [q.coords[0]]
        ring = ring[:i + 1] + [p.coords[0]] + loop + [p.coords[0]] + ring[i + 1:]
    return ring


def _segment_index(ring, pt: Point) -> int:
    """Index i of the ring segment (ring[i], ring[i+1]) that holds ``pt``."""
    n = len(ring)
    return min(range(n), key=lambda i: LineString([ring[i], ring[(i + 1) % n]]).distance(pt))


def _attempt(rng, map_id: str) -> dict | None:
    w, h = (_snap(rng.uniform(*SIDE_M)) for _ in range(2))
    outline = _outline(rng, w, h)
    plan = _Plan(rng, outline)
    plan.build(int(rng.integers(1, MAX_ROOMS + 1)))
    walls = unary_union(plan.walls) if plan.walls else Polygon()
    free = outline.difference(walls.difference(unary_union(plan.doors)) if plan.walls else walls)
    if free.geom_type != "Polygon":
        return None                                    # a wall sealed a room off
    pillars = _pillars(rng, plan, free)
    if pillars:
        free = free.difference(unary_union(pillars))
    if free.geom_type != "Polygon" or free.buffer(-REACH_CLEARANCE_M).geom_type != "Polygon":
        return None                                    # some room is out of reach
    kinds = {}
    for r, k in plan.rooms:
        part = r.intersection(outline)
        if part.area >= 1.0:
            kind = k if k == "corridor" else ROOM_KINDS[int(rng.integers(len(ROOM_KINDS)))]
            kinds.setdefault(kind, []).append([round(v, 3) for v in part.bounds])
    verts = [[round(x, 3), round(y, 3)] for x, y in _single_ring(free)]
    return {"id": map_id, "room_num": plan.n_rooms(),
            "bbox": {"min": [0.0, 0.0], "max": [w, h]}, "verts": verts,
            "room_category": kinds, "pillars": len(pillars)}


def map_id(index: int, seed: int = 0) -> str:
    return f"synthetic-{index:04d}" if seed == 0 else f"synthetic-s{seed}-{index:04d}"


def generate(index: int, seed: int = 0) -> dict:
    """Layout number ``index`` of the set ``seed`` (the same on every machine)."""
    for attempt in range(MAX_ATTEMPTS):
        rng = np.random.default_rng([seed, index, attempt])
        layout = _attempt(rng, map_id(index, seed))
        if layout is not None:
            return layout
    raise GenerationError(f"synthetic: no valid layout for seed {seed}, index {index}")


def render_size(layout: dict) -> tuple:
    """(width, height) in pixels of the layout's render."""
    lo, hi = np.asarray(layout["bbox"]["min"]), np.asarray(layout["bbox"]["max"])
    w, h = np.rint((hi - lo) * PIXELS_PER_METRE).astype(int) + 2 * BORDER_PAD
    return int(w), int(h)


class SyntheticDataset:
    """``n`` synthetic layouts of set ``seed``: ids(), layout(map_id) and grid(map_id), as
    HouseExpoDataset."""

    def __init__(self, n: int, seed: int = 0):
        if n < 1:
            raise ValueError(f"synthetic: the number of maps must be >= 1, got {n}")
        self.n, self.seed = int(n), int(seed)
        self._index = {map_id(i, self.seed): i for i in range(self.n)}

    @property
    def spec(self) -> str:
        return f"synthetic:{self.n}" + (f":{self.seed}" if self.seed else "")

    def ids(self) -> list:
        return list(self._index)

    def layout(self, map_id_: str) -> dict:
        from coverage_nav.datasets.houseexpo import LayoutError
        if map_id_ not in self._index:
            raise LayoutError(f"{map_id_}: not in {self.spec}")
        return generate(self._index[map_id_], self.seed)

    def grid(self, map_id_: str):
        """The layout rendered as HouseExpo's viewer does (the benchmark's map)."""
        from coverage_nav.datasets.houseexpo import render
        return render(self.layout(map_id_))
