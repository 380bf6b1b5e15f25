"""Headland passes: the area's edge strip, driven first in each sub-area.

The paper's runs lost most coverage at the edges and corners: lanes end where the robot
still has room to turn, a turn-room or more from the virtual walls, and the planner's
wall-following poses were driven wherever the navigation's cost valleys led. As on a
field (Fields2Cover's headlands), each sub-area first drives the piece of the area's
outline that runs through it, ``offset`` inside the polygon and parallel to it (the robot
fits there, heading along the wall; it only needs turn room at the corners, which the
``stages.turn_room`` gives them), so the planner is left only the inside.

    map_free_space(grid, area, min_area)      -> the map's free space over the area (shapely)
    headland_rings(area, offset, free)        -> [(N, 2) closed rings], ccw (round obstacles: cw)
    headland_pieces(area, tile, offset, step, free=free) -> [(N, 2) polylines], the rings within a tile

The map's obstacles in the area (a fountain, a pillar, a building's walls where the polygon
runs over them) get a headland too: the rings are those of the area's free part, so the
robot drives round them at ``offset`` as along the virtual walls, and the planner's lanes,
which end a turn's room short of them, leave no ring of gaps for the re-plans (circuit:
the re-plans of the ring round its fountain took 6 of 15 sim min for 2 % of the area).
    order_pieces(pieces, start)               -> (N, 3) poses, nearest piece first
    open_ring(ring, start)                    -> (N, 2) the closed ring entered ahead of the robot
"""
from __future__ import annotations

import math

import numpy as np
from shapely.geometry import LineString, Polygon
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


def map_free_space(grid, area, min_obstacle_area: float, margin: float = 1.0):
    """The map's free cells over the ``area`` and ``margin`` m round it, as shapely
    geometry: occupied, unknown and off-map cells are out, but obstacles smaller than
    ``min_obstacle_area`` m² are left in (a SLAM map's speckles and chair legs: a ring
    round each would cost more than it covers)."""
    import cv2
    from shapely.ops import unary_union
    shape = _valid(area)
    res, (x0, y0) = grid.resolution, grid.origin[:2]
    lo = np.floor((np.array(shape.bounds[:2]) - margin - (x0, y0)) / res).astype(int)
    hi = np.ceil((np.array(shape.bounds[2:]) + margin - (x0, y0)) / res).astype(int)
    lo, hi = np.maximum(lo, 0), np.minimum(hi, (grid.width, grid.height))
    if np.any(hi <= lo):
        return Polygon()
    free = grid.free_mask()[lo[1]:hi[1], lo[0]:hi[0]].astype(np.uint8)
    # Two levels: free components' outlines, and the outlines of the obstacles in them.
    contours, hierarchy = cv2.findContours(free, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_SIMPLE)

    def cells(c) -> Polygon:
        # A contour runs through its cells' centres; half a cell out is their edges.
        ij = c.reshape(-1, 2) + lo
        return _valid(np.c_[x0 + (ij[:, 0] + 0.5) * res, y0 + (ij[:, 1] + 0.5) * res]) if len(ij) >= 3 else Polygon()

    parts = []
    for k, c in enumerate(contours):
        if hierarchy[0][k][3] >= 0:
            continue                                     # an obstacle's outline: below
        holes, child = [], hierarchy[0][k][2]
        while child >= 0:
            hole = cells(contours[child]).buffer(-res / 2.0, join_style=2)
            if hole.area >= min_obstacle_area:
                holes.append(hole)
            child = hierarchy[0][child][0]
        part = cells(c).buffer(res / 2.0, join_style=2)
        parts.append(part.difference(unary_union(holes)) if holes else part)
    return unary_union(parts) if parts else Polygon()


def _valid(points) -> Polygon:
    shape = Polygon(np.asarray(points, float).reshape(-1, 2))
    return shape if shape.is_valid else shape.buffer(0)


MIN_RING_AREA = 0.05    # m², eroded pieces smaller than this (a pocket the robot's centre barely reaches) get no ring
MAP_TOLERANCE = 0.05    # m, the map's outlines are simplified this much (a circle's cell staircase:
#   rings of +-20 degree zigzags) and the ring kept this much farther off them, less a few cm


def headland_rings(area, offset: float, free=None) -> list:
    """The area's outline moved ``offset`` inward (mitred corners, so a square stays a
    square), and where the map's ``free`` space (``map_free_space``) is narrower, its
    outline moved as far from the map's obstacles (round joins: round an obstacle's corner
    the ring is an arc at ``offset``, not a mitre's spike): the outline ccw, a ring round an
    obstacle inside the area cw (the obstacle on the right, as the wall is), each a closed
    (N, 2) ring; [] where the area is narrower than 2 x offset. A narrow waist may split the
    result into several rings."""
    inner = _valid(area).buffer(-offset, join_style=2, mitre_limit=3.0)
    if free is not None:
        clear = free.simplify(MAP_TOLERANCE).buffer(-(offset + 0.6 * MAP_TOLERANCE), 4, join_style=1)
        inner = inner.intersection(clear).simplify(0.01)
    rings = []
    for p in _polygons(inner):
        if p.area <= (0.0 if free is None else MIN_RING_AREA):
            continue
        p = orient(p)
        rings += [np.asarray(r.coords) for r in (p.exterior, *p.interiors)]
    return rings


def resample(line: np.ndarray, step: float) -> np.ndarray:
    """``line``'s vertices plus points every ``step`` m or less between them."""
    line = np.asarray(line, float).reshape(-1, 2)
    out = [line[:1]]
    for a, b in zip(line[:-1], line[1:]):
        n = max(int(math.ceil(math.hypot(*(b - a)) / step)), 1)
        t = np.arange(1, n + 1)[:, None] / n
        out.append(a + t * (b - a))
    return np.vstack(out)


def headland_pieces(area, tile, offset: float, step: float, min_length: float = 0.3,
                    free=None) -> list:
    """The headland rings cut to the ``tile`` polygon: polylines in the ring's
    direction, resampled every ``step`` m; pieces shorter than ``min_length`` dropped."""
    tile_shape = Polygon(np.asarray(tile, float).reshape(-1, 2))
    pieces = []
    for ring in headland_rings(area, offset, free):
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
