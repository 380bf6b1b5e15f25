"""Whole-building maps as a lidar SLAM run leaves them, deterministic from (seed, index).

A floor of 300-600 m^2 of free space at 0.05 m/px, built in metres and drawn as pixels:

  I.   rows: one corridor with a row of rooms either side, or two corridors with three
       rows of rooms, joined by a cross corridor through the middle row; the length
       follows from a drawn free area (the building's depth is set by its rows);
  II.  rooms: each row split at random widths by thin walls (some left out: halls);
  III. doors: every room one onto a corridor (middle rooms maybe two), some rooms one to
       a neighbour; widths 0.8-1.0 m, a few narrow ones of 0.55-0.70 m (at least one
       per building: under 0.6 m a 0.3 m disc cannot pass), some half open, their leaf
       drawn at 40-80 degrees into the room;
  IV.  furniture: shelves and cabinets against walls (rim occupied, inside unknown, as a
       lidar sees a solid), tables as four legs, bins in the corridors; kept clear of
       the doors;
  V.   SLAM look: wall faces ragged by a pixel, stray speckle, the whole floor turned by a
       few degrees (stair-step walls), unknown outside the outer walls.

A draw whose free area falls outside 300-600 m^2 is drawn again from the next sub-seed.
The grid's meta lists the doors: {"width_m", "clear_m", "half_open", "centre": [x, y],
"along": unit vector of the door's wall} in the map frame (after the turn).
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from coverage_nav.datasets import generated
from coverage_nav.gridmap import FREE, OCCUPIED, UNKNOWN, GridMap

RESOLUTION = 0.05              # m per px, a typical SLAM map
FREE_AREA_M2 = (300.0, 600.0)  # accepted free area
DRAW_AREA_M2 = (340.0, 560.0)  # free area aimed at (walls and furniture take ~15 %)
FILL = 0.85                    # free area / floor area inside the outer walls, roughly
PAD_M = 1.0                    # unknown margin around the building
OUTER_WALL_M = (0.20, 0.30)
INNER_WALL_M = (0.10, 0.15)
CORRIDOR_M = (1.5, 2.2)
ROOM_DEPTH_M = (3.5, 5.5)
ROOM_WIDTH_M = (3.0, 6.5)
LENGTH_M = (12.0, 60.0)
DOOR_M = (0.80, 1.00)
NARROW_DOOR_M = (0.55, 0.70)
NARROW_P = 0.12
HALF_OPEN_P = 0.25
LEAF_ANGLE_DEG = (40.0, 80.0)  # a half-open leaf's angle from its wall
LINK_P = 0.3                   # two neighbouring rooms share a door
HALL_P = 0.12                  # a room wall left out
DOOR_KEEP_OUT_M = 1.0          # furniture keeps this far from a door's centre
FURNITURE = (1, 5)             # pieces per room, [lo, hi)
ROTATION_DEG = (-4.0, 4.0)
SPECKLE_PER_M2 = 0.08
RAGGED_GROW_P, RAGGED_PIT_P = 0.25, 0.15
MAX_ATTEMPTS = 30


class GenerationError(RuntimeError):
    """No building in range in MAX_ATTEMPTS draws (does not happen with the defaults)."""


def _px(v: float) -> int:
    return int(round(v / RESOLUTION))


class _Floor:
    """The building in metres (x along the corridors, y across), drawn onto ``img``."""

    def __init__(self, rng, length: float, rows: list, inner_wall: float, outer_wall: float):
        self.rng, self.length, self.rows = rng, length, rows
        self.inner, self.outer = inner_wall, outer_wall
        self.depth = sum(d for _, d in rows) + inner_wall * (len(rows) - 1)
        self.off = PAD_M + outer_wall                   # interior (0, 0) in canvas metres
        side = lambda v: _px(v + 2 * self.off)          # noqa: E731 - canvas size in px
        self.img = np.full((side(self.depth), side(length)), UNKNOWN, np.int8)
        self.doors, self.keep_out, self.rooms = [], [], []

    def rect(self, x0, y0, x1, y1, value) -> None:
        """Fill the interior-metre box [x0, x1] x [y0, y1]."""
        c0, r0 = _px(x0 + self.off), _px(y0 + self.off)
        c1, r1 = _px(x1 + self.off), _px(y1 + self.off)
        self.img[max(r0, 0):max(r1, r0 + 1), max(c0, 0):max(c1, c0 + 1)] = value

    def shell(self) -> None:
        o = self.outer
        self.rect(-o, -o, self.length + o, self.depth + o, OCCUPIED)
        self.rect(0, 0, self.length, self.depth, FREE)

    def row_spans(self) -> list:
        """(kind, y0, y1) of each row, bottom up."""
        out, y = [], 0.0
        for kind, d in self.rows:
            out.append((kind, y, y + d))
            y += d + self.inner
        return out

    def door(self, x: float, y: float, along_x: bool, width: float | None = None,
             may_half_open: bool = True) -> None:
        """A door centred on (x, y) in a wall along x (horizontal) or along y."""
        rng = self.rng
        if width is None:
            narrow = rng.random() < NARROW_P
            width = float(rng.uniform(*(NARROW_DOOR_M if narrow else DOOR_M)))
        t = self.inner / 2 + 0.02                       # cut a little past both faces
        if along_x:
            self.rect(x - width / 2, y - t, x + width / 2, y + t, FREE)
        else:
            self.rect(x - t, y - width / 2, x + t, y + width / 2, FREE)
        clear, half_open = width, may_half_open and rng.random() < HALF_OPEN_P
        if half_open:
            clear = self._leaf(x, y, along_x, width)
        self.doors.append({"width_m": width, "clear_m": clear, "half_open": bool(half_open),
                           "centre": [x, y], "along_x": along_x})
        self.keep_out.append((x, y))

    def _leaf(self, x, y, along_x, width) -> float:
        """Draw a half-open leaf hinged at one jamb; returns the clear passage left."""
        angle = math.radians(self.rng.uniform(*LEAF_ANGLE_DEG))
        into = 1.0 if self.rng.random() < 0.5 else -1.0   # which side the leaf swings to
        hinge = -width / 2 if self.rng.random() < 0.5 else width / 2
        ux, uy = (-math.copysign(1, hinge) * math.cos(angle), into * math.sin(angle))
        if along_x:
            a, b = (x + hinge, y), (x + hinge + width * ux, y + width * uy)
        else:
            a, b = (x, y + hinge), (x + width * uy, y + hinge + width * ux)
        pts = [(_px(p[0] + self.off), _px(p[1] + self.off)) for p in (a, b)]
        cv2.line(self.img, pts[0], pts[1], int(OCCUPIED), thickness=2)
        return width * math.sin(angle)


def _room_widths(rng, length: float) -> list:
    """Split [0, length] into room widths of ROOM_WIDTH_M (the last takes the rest)."""
    edges = [0.0]
    while length - edges[-1] > ROOM_WIDTH_M[1]:
        edges.append(edges[-1] + float(rng.uniform(*ROOM_WIDTH_M)))
    if length - edges[-1] < ROOM_WIDTH_M[0] and len(edges) > 1:
        edges.pop()
    return edges + [length]


def _rows(rng, two_corridors: bool) -> list:
    corridor = lambda: ("corridor", float(rng.uniform(*CORRIDOR_M)))   # noqa: E731
    rooms = lambda: ("rooms", float(rng.uniform(*ROOM_DEPTH_M)))       # noqa: E731
    if two_corridors:
        return [rooms(), corridor(), rooms(), corridor(), rooms()]
    return [rooms(), corridor(), rooms()]


def _walls_and_doors(floor: _Floor) -> None:
    """II-III. row walls, room walls, the doors, a cross corridor between two corridors."""
    rng, spans = floor.rng, floor.row_spans()
    for (_, _, y1), _ in zip(spans[:-1], spans[1:]):
        floor.rect(0, y1, floor.length, y1 + floor.inner, OCCUPIED)
    cross = None
    if len(spans) == 5:
        w = float(rng.uniform(*CORRIDOR_M))
        x0 = float(rng.uniform(0.2, 0.8)) * (floor.length - w)
        cross = (x0, x0 + w)
    for i, (kind, y0, y1) in enumerate(spans):
        if kind != "rooms":
            continue
        below = i > 0 and spans[i - 1][0] == "corridor"
        above = i + 1 < len(spans) and spans[i + 1][0] == "corridor"
        _room_row(floor, y0, y1, below, above, cross if below and above else None)


def _room_row(floor: _Floor, y0: float, y1: float, below: bool, above: bool, cross) -> None:
    rng, t = floor.rng, floor.inner
    edges = _room_widths(rng, floor.length)
    if cross is not None:                 # the cross corridor cuts the middle row
        floor.rect(cross[0], y0 - t, cross[1], y1 + t, FREE)
    for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        if cross is not None and a < cross[1] and b > cross[0]:
            a, b = (a, cross[0]) if cross[0] - a > b - cross[1] else (cross[1], b)
            if b - a < 1.5:
                continue                  # a sliver beside the cross corridor: no room
            if a > 0:                     # walls between the room and the cross corridor
                floor.rect(a - t, y0, a, y1, OCCUPIED)
            if b < floor.length:
                floor.rect(b, y0, b + t, y1, OCCUPIED)
        floor.rooms.append((a, y0, b, y1))
        if k > 0 and edges[k] == a and rng.random() >= HALL_P:
            floor.rect(a - t / 2, y0, a + t / 2, y1, OCCUPIED)
            if rng.random() < LINK_P:
                floor.door(a, float(rng.uniform(y0 + 0.8, y1 - 0.8)), along_x=False)
        sides = [s for s, ok in ((y0 - t / 2, below), (y1 + t / 2, above)) if ok]
        if len(sides) == 2 and rng.random() < 0.5:
            sides = sides[:1] if rng.random() < 0.5 else sides[1:]
        for y in sides:
            floor.door(float(rng.uniform(a + 0.7, b - 0.7)), y, along_x=True)


def _clear_of_doors(floor: _Floor, x0, y0, x1, y1) -> bool:
    cx = lambda x, lo, hi: min(max(x, lo), hi)    # noqa: E731 - nearest point of the box
    return all(math.hypot(px - cx(px, x0, x1), py - cx(py, y0, y1)) >= DOOR_KEEP_OUT_M
               for px, py in floor.keep_out)


def _piece(floor: _Floor, room) -> None:
    """IV. one piece of furniture in ``room`` (skipped when it would block a door)."""
    rng = floor.rng
    a, y0, b, y1 = room
    kind = rng.choice(["shelf", "cabinet", "table"], p=[0.4, 0.25, 0.35])
    if kind == "table":
        w, d = float(rng.uniform(0.8, 1.8)), float(rng.uniform(0.6, 1.0))
        x, y = float(rng.uniform(a + 0.3, b - 0.3 - w)), float(rng.uniform(y0 + 0.3, y1 - 0.3 - d))
        if _clear_of_doors(floor, x, y, x + w, y + d):
            leg = 0.06
            for lx, ly in ((x, y), (x + w - leg, y), (x, y + d - leg), (x + w - leg, y + d - leg)):
                floor.rect(lx, ly, lx + leg, ly + leg, OCCUPIED)
        return
    depth = float(rng.uniform(0.35, 0.5)) if kind == "shelf" else float(rng.uniform(0.6, 1.0))
    length = float(rng.uniform(1.0, 2.5))
    if rng.random() < 0.5:                          # against the bottom or top wall
        x = float(rng.uniform(a, max(a, b - length)))
        y = y0 if rng.random() < 0.5 else y1 - depth
        box = (x, y, min(x + length, b), y + depth)
    else:                                           # against the left or right wall
        y = float(rng.uniform(y0, max(y0, y1 - length)))
        x = a if rng.random() < 0.5 else b - depth
        box = (x, y, x + depth, min(y + length, y1))
    if _clear_of_doors(floor, *box):
        mask = np.zeros(floor.img.shape, bool)
        c0, r0 = _px(box[0] + floor.off), _px(box[1] + floor.off)
        c1, r1 = _px(box[2] + floor.off), _px(box[3] + floor.off)
        mask[r0:r1, c0:c1] = True
        generated.outline_only(floor.img, mask & (floor.img == FREE), 1)


def _corridor_bins(floor: _Floor) -> None:
    rng = floor.rng
    for kind, y0, y1 in floor.row_spans():
        if kind != "corridor":
            continue
        for _ in range(int(rng.integers(0, 4))):
            s = float(rng.uniform(0.3, 0.45))
            x = float(rng.uniform(0.5, floor.length - 0.5 - s))
            y = y0 if rng.random() < 0.5 else y1 - s
            if _clear_of_doors(floor, x, y, x + s, y + s):
                floor.rect(x, y, x + s, y + s, OCCUPIED)


def _draw(rng) -> tuple:
    """One building: (image, doors in canvas metres before the turn, turn in degrees)."""
    rows = _rows(rng, rng.random() < 0.5)
    area = float(rng.uniform(*DRAW_AREA_M2))
    depth = sum(d for _, d in rows)
    length = float(np.clip(area / FILL / depth, *LENGTH_M))
    floor = _Floor(rng, length, rows, float(rng.uniform(*INNER_WALL_M)),
                   float(rng.uniform(*OUTER_WALL_M)))
    floor.shell()
    _walls_and_doors(floor)
    if not any(d["width_m"] < NARROW_DOOR_M[1] for d in floor.doors) and floor.doors:
        _narrow_one(floor)
    for room in floor.rooms:
        for _ in range(int(rng.integers(*FURNITURE))):
            _piece(floor, room)
    _corridor_bins(floor)
    generated.ragged_faces(floor.img, rng, RAGGED_GROW_P, RAGGED_PIT_P)
    generated.speckle(floor.img, rng, SPECKLE_PER_M2, RESOLUTION)
    return floor, float(rng.uniform(*ROTATION_DEG))


def _narrow_one(floor: _Floor) -> None:
    """Make sure the building has a narrow door: a new one in a room's corridor wall
    beside an existing door, so no room loses its only way in."""
    rng = floor.rng
    d = floor.doors[int(rng.integers(len(floor.doors)))]
    width = float(rng.uniform(*NARROW_DOOR_M))
    x, y = d["centre"]
    step = d["width_m"] / 2 + width / 2 + 0.6
    for sign in (1.0, -1.0):
        nx, ny = (x + sign * step, y) if d["along_x"] else (x, y + sign * step)
        if 0.5 < nx < floor.length - 0.5 and 0.5 < ny < floor.depth - 0.5:
            floor.door(nx, ny, d["along_x"], width, may_half_open=False)
            return


def _doors_in_map(floor: _Floor, m: np.ndarray) -> list:
    """The doors' centres and wall directions in map metres after the turn ``m``."""
    out = []
    for d in floor.doors:
        c = np.array([(d["centre"][0] + floor.off) / RESOLUTION,
                      (d["centre"][1] + floor.off) / RESOLUTION, 1.0])
        col, row = m @ c
        u = m[:, :2] @ (np.array([1.0, 0.0]) if d["along_x"] else np.array([0.0, 1.0]))
        out.append({"width_m": round(d["width_m"], 3), "clear_m": round(d["clear_m"], 3),
                    "half_open": d["half_open"],
                    "centre": [round(col * RESOLUTION, 3), round(row * RESOLUTION, 3)],
                    "along": [round(float(u[0]), 4), round(float(u[1]), 4)]})
    return out


def generate(index: int, seed: int = 0) -> GridMap:
    """Building number ``index`` of set ``seed`` (the same on every machine)."""
    for attempt in range(MAX_ATTEMPTS):
        rng = np.random.default_rng([seed, index, attempt, 0xB1D])
        floor, degrees = _draw(rng)
        img, m = generated.rotate(_grown(floor.img, degrees), degrees)
        area = generated.area_m2(img, RESOLUTION)
        if FREE_AREA_M2[0] <= area <= FREE_AREA_M2[1]:
            pad = (img.shape[1] - floor.img.shape[1]) // 2, (img.shape[0] - floor.img.shape[0]) // 2
            m = m.copy()
            m[:, 2] += m[:, :2] @ np.array(pad, float)   # doors were drawn on the unpadded floor
            return GridMap(img, RESOLUTION, (0.0, 0.0, 0.0),
                           meta={"kind": "building", "free_area_m2": round(area, 1),
                                 "rotation_deg": round(degrees, 2),
                                 "doors": _doors_in_map(floor, m)})
    raise GenerationError(f"buildings: no building in range for seed {seed}, index {index}")


def _grown(img: np.ndarray, degrees: float) -> np.ndarray:
    """``img`` on a canvas big enough that the turn cuts nothing off (unknown border)."""
    h, w = img.shape
    a = math.radians(abs(degrees))
    nh = int(math.ceil(h * math.cos(a) + w * math.sin(a))) + 2
    nw = int(math.ceil(w * math.cos(a) + h * math.sin(a))) + 2
    out = np.full((nh, nw), UNKNOWN, np.int8)
    r0, c0 = (nh - h) // 2, (nw - w) // 2
    out[r0:r0 + h, c0:c0 + w] = img
    return out


def dataset(n: int, seed: int = 0) -> generated.GeneratedDataset:
    return generated.GeneratedDataset("buildings", generate, n, seed)
