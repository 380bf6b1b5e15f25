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


def order_pieces(pieces: list, start) -> np.ndarray:
    """Poses (x, y, yaw) over all ``pieces``: from ``start``, the piece with the nearest
    end next, driven from that end; each pose heads for the next point of its piece."""
    left = [np.asarray(p, float) for p in pieces if len(p) >= 2]
    start = np.asarray(start, float).reshape(-1)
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
