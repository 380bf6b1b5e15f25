"""Headland passes: the area's edge strip, driven first in each sub-area.

The paper's runs lost most coverage at the edges and corners: lanes end where the robot
still has room to turn, a turn-room or more from the virtual walls, and the planner's
wall-following poses were driven wherever the navigation's cost valleys led. As on a
field (Fields2Cover's headlands), each sub-area first drives the piece of the area's
outline that runs through it, ``offset`` inside the polygon and parallel to it (the robot
fits there, heading along the wall; it only needs turn room at the corners, which the
coordinator's ``turn_room`` gives them), so the planner is left only the inside.

    headland_rings(area, offset)              -> [(N, 2) closed rings], ccw
    headland_pieces(area, tile, offset, step) -> [(N, 2) polylines], the rings within a tile
    order_pieces(pieces, start)               -> (N, 3) poses, nearest piece first
    open_ring(ring, start)                    -> (N, 2) the closed ring entered ahead of the robot
"""
from __future__ import annotations

import math

import numpy as np
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.polygon import orient


def _polygons(geom) -> list:
    if geom.is_empty:
        return []
    if geom.geom_type == "Polygon":
        return [geom]
    return [g for g in getattr(geom, "geoms", []) if g.geom_type == "Polygon"]


def _lines(geom) -> list:
    if geom.is_empty:
        return []
    if geom.geom_type == "LineString":
        return [geom]
    return [g for g in getattr(geom, "geoms", []) if g.geom_type == "LineString" and g.length > 0]


def headland_rings(area, offset: float) -> list:
    """The area's outline moved ``offset`` inward (mitred corners, so a square stays a
    square), ccw, each as a closed (N, 2) ring; [] where the area is narrower than
    2 x offset. A narrow waist may split the result into several rings."""
    shape = Polygon(np.asarray(area, float).reshape(-1, 2))
    if not shape.is_valid:
        shape = shape.buffer(0)
    inner = shape.buffer(-offset, join_style=2, mitre_limit=3.0)
    return [np.asarray(orient(p).exterior.coords) for p in _polygons(inner) if p.area > 0]


def resample(line: np.ndarray, step: float) -> np.ndarray:
    """``line``'s vertices plus points every ``step`` m or less between them."""
    line = np.asarray(line, float).reshape(-1, 2)
    out = [line[:1]]
    for a, b in zip(line[:-1], line[1:]):
        n = max(int(math.ceil(math.hypot(*(b - a)) / step)), 1)
        t = np.arange(1, n + 1)[:, None] / n
        out.append(a + t * (b - a))
    return np.vstack(out)


def headland_pieces(area, tile, offset: float, step: float, min_length: float = 0.3) -> list:
    """The headland rings cut to the ``tile`` polygon: polylines in the ring's (ccw)
    direction, resampled every ``step`` m; pieces shorter than ``min_length`` dropped."""
    tile_shape = Polygon(np.asarray(tile, float).reshape(-1, 2))
    pieces = []
    for ring in headland_rings(area, offset):
        clipped = LineString(ring).intersection(tile_shape)
        for piece in _lines(_merge(clipped)):
            if piece.length >= min_length:
                pieces.append(resample(np.asarray(piece.coords), step))
    return pieces


def _merge(geom):
    from shapely.ops import linemerge
    lines = _lines(geom)
    if len(lines) < 2:
        return geom
    return linemerge(lines)


TURN_COST = 1.0     # m, what entering a ring heading 90 degrees off the robot's heading costs


def _is_ring(piece: np.ndarray) -> bool:
    return len(piece) >= 4 and bool(np.allclose(piece[0], piece[-1]))


def _entry_cost(robot, point, tangent) -> float:
    """Metres to ``point``, plus TURN_COST per (1 - cos) of the turn from the robot's
    heading to the bearing of the point and to the ring's way there: an entry ahead
    of the robot, driven on the way it heads, is cheap; one beside or behind it is not."""
    way = point - robot[:2]
    dist = float(math.hypot(*way))
    heading = np.array([math.cos(robot[2]), math.sin(robot[2])])
    bearing = 1.0 - float(way @ heading) / max(dist, 1e-9)
    along = 1.0 - float(tangent @ heading)
    return dist + TURN_COST * (bearing + along)


def open_ring(ring: np.ndarray, start, step: float = 0.25) -> np.ndarray:
    """The closed ``ring`` as a polyline from an entry point back round to it, driven the
    way the robot at ``start`` (x, y, yaw) heads: the entry (every ``step`` m along the
    ring, both ways round) with the least ``_entry_cost``. The strip beside the robot is
    driven last, on the way round. (From a ring's own first vertex, a corner 0.37 m
    behind a robot starting 1 m inside it, move_base stood 8 s before it moved.)"""
    ring = np.asarray(ring, float).reshape(-1, 2)
    start = np.asarray(start, float).reshape(-1)
    if len(start) < 3:
        start = np.r_[start[:2], 0.0]
    best = None
    for way in (ring, ring[::-1]):
        line = LineString(way)
        for s in np.arange(0.0, line.length, step):
            p = np.asarray(line.interpolate(s).coords[0])
            q = np.asarray(line.interpolate(min(s + 0.05, line.length)).coords[0])
            tangent = (q - p) / max(float(math.hypot(*(q - p))), 1e-9)
            cost = _entry_cost(start, p, tangent)
            if best is None or cost < best[0]:
                best = (cost, way, s, p)
    _, way, cut, at = best
    arc = np.r_[0.0, np.cumsum(np.hypot(*np.diff(way, axis=0).T))]
    after = way[(arc > cut + 1e-6) & (arc < arc[-1] - 1e-6)]
    before = way[(arc > 1e-6) & (arc < cut - 1e-6)]
    inner = np.vstack([after, way[:1], before])
    inner = inner[np.hypot(*(inner - at).T) > 0.1]         # no sliver of a step beside the entry
    return np.vstack([at, inner, at])


def order_pieces(pieces: list, start) -> np.ndarray:
    """Poses (x, y, yaw) over all ``pieces``: from ``start``, the piece with the nearest
    end next, driven from that end (a closed ring: ``open_ring``, cut ahead of the robot);
    each pose heads for the next point of its piece."""
    start = np.asarray(start, float).reshape(-1)
    left = [open_ring(p, start) if _is_ring(np.asarray(p, float)) else np.asarray(p, float)
            for p in pieces if len(p) >= 2]
    pos = start[:2]
    heading = np.array([math.cos(start[2]), math.sin(start[2])]) if len(start) > 2 else np.zeros(2)
    out = []

    def cost(point) -> float:
        # Distance, ties (a robot in a tile's corner) broken for the end ahead of the robot.
        way = point - pos
        return math.hypot(*way) - 0.1 * float(np.dot(way, heading)) / max(math.hypot(*way), 1e-9)

    while left:
        ends = [(min(cost(p[0]), cost(p[-1])), k) for k, p in enumerate(left)]
        _, k = min(ends)
        piece = left.pop(k)
        if cost(piece[-1]) < cost(piece[0]):
            piece = piece[::-1]
        d = np.diff(piece, axis=0)
        yaw = np.arctan2(d[:, 1], d[:, 0])
        out.append(np.c_[piece, np.r_[yaw, yaw[-1:]]])
        pos, heading = piece[-1], np.zeros(2)
    return np.vstack(out) if out else np.zeros((0, 3))
