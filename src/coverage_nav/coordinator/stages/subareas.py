"""Sub-areas of a coverage polygon: equal tiles of about the asked size clipped to it,
slivers merged, visited in a boustrophedon (snake) order.

The paper cuts the area into smaller sub-areas so that what an obstacle made the robot
miss is re-planned soon, while the robot is still near it, instead of at the very end.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Point, Polygon, box
from shapely.ops import unary_union

from coverage_nav.geometry import rasterize_polygon, validate_polygon


@dataclass
class SubArea:
    """One tile. ``row``/``col`` index the tile grid (kept from the largest merged piece)."""

    polygon: np.ndarray          # (N, 2) exterior, map frame
    row: int
    col: int

    @property
    def shape(self) -> Polygon:
        return Polygon(self.polygon)


def _pieces(geom):
    """The polygons of a clipping result (a non-convex area may split a tile)."""
    if geom.is_empty:
        return []
    if geom.geom_type == "Polygon":
        return [geom]
    return [g for g in getattr(geom, "geoms", []) if g.geom_type == "Polygon" and g.area > 0]


def _tile_count(extent: float, size: float) -> int:
    """Tiles along an extent: the whole number that makes them nearest to ``size`` (from
    2/3 to 3/2 of it). Cutting at every ``size`` instead left a strip of what remained:
    on a 6.5 m area with 5 m tiles, a 1.5 m wide sub-area whose lanes were all turns."""
    return max(1, int(math.floor(extent / size + 0.5)))


def _tiles(area: Polygon, size: float) -> list:
    """[(row, col, piece)] of the grid of equal tiles of about size x size over the area's
    bounding box."""
    xmin, ymin, xmax, ymax = area.bounds
    cols, rows = _tile_count(xmax - xmin, size), _tile_count(ymax - ymin, size)
    w, h = (xmax - xmin) / cols, (ymax - ymin) / rows
    out = []
    for r in range(rows):
        for c in range(cols):
            cell = box(xmin + c * w, ymin + r * h, xmin + (c + 1) * w, ymin + (r + 1) * h)
            out += [(r, c, p) for p in _pieces(area.intersection(cell))]
    return out


def _merge_slivers(tiles: list, min_area: float) -> list:
    """Merge every piece smaller than ``min_area`` into the neighbour it shares the longest
    border with (smallest first, so a sliver never swallows a big tile). A sliver that
    shares no edge with any tile stays on its own."""
    tiles, alone = list(tiles), set()
    while len(tiles) > 1:
        small = [i for i, t in enumerate(tiles) if t[2].area < min_area and id(t[2]) not in alone]
        if not small:
            break
        i = min(small, key=lambda k: tiles[k][2].area)
        length, j = max((tiles[i][2].intersection(t[2]).length, j)
                        for j, t in enumerate(tiles) if j != i)
        merged = unary_union([tiles[j][2], tiles[i][2]]) if length > 1e-9 else None
        if merged is None or merged.geom_type != "Polygon":
            alone.add(id(tiles[i][2]))
            continue
        tiles[j] = (tiles[j][0], tiles[j][1], merged)
        del tiles[i]
    return tiles


def _snake(tiles: list, flip_rows: bool, flip_cols: bool) -> list:
    """Rows one after the other; each row runs from the end nearer the last tile (in a
    rectangle: alternating directions, the boustrophedon)."""
    rows = sorted({t[0] for t in tiles}, reverse=flip_rows)
    order = []
    for r in rows:
        row = sorted((t for t in tiles if t[0] == r), key=lambda t: (t[1], t[2].centroid.x))
        if order:
            last = order[-1][2]

            def nearness(t):
                return (round(t[2].distance(last), 6), t[2].centroid.distance(last.centroid))
            if nearness(row[-1]) < nearness(row[0]):
                row.reverse()
        elif flip_cols:
            row.reverse()
        order += row
    return order


def split_area(points, size: float, sliver_fraction: float = 0.3, start=None) -> list:
    """Cut polygon ``points`` into sub-areas.

    Args:
        points: [[x, y], ...] polygon in the map frame.
        size: m, about the side of the tiles (each extent is cut into the whole number of
            equal tiles nearest to it); <= 0 or over 1.5x the area's extents: one sub-area.
        sliver_fraction: pieces smaller than this fraction of size² join a neighbour
            (a non-convex area's tiles can still be cut small).
        start: optional (x, y): the snake starts in the corner nearest to it.
    Returns:
        [SubArea] in visiting order.
    """
    area = Polygon(validate_polygon(points))
    if not (size > 0 and math.isfinite(size)):
        size = float("inf")
    if math.isinf(size):
        tiles = [(0, 0, area)]
    else:
        tiles = _merge_slivers(_tiles(area, size), sliver_fraction * size * size)
    orders = [_snake(tiles, fr, fc) for fr in (False, True) for fc in (False, True)]
    if start is not None:
        p = Point(start[0], start[1])
        orders.sort(key=lambda o: o[0][2].distance(p) + 1e-3 * o[0][2].centroid.distance(p))
    return [SubArea(np.asarray(t[2].exterior.coords)[:-1], t[0], t[1]) for t in orders[0]]


def split_goal(goal, grid, area_mask: np.ndarray, config, start=None) -> tuple:
    """(sub-areas of the mission ``goal``'s area in visiting order, each one's cells of
    ``area_mask``): tiles of the goal's sub-area size (else the config's), the snake
    starting near ``start``."""
    size = goal.subarea_size if goal.subarea_size > 0 else config.subarea_size
    tiles = split_area(goal.area, size, config.sliver_fraction, start)
    return tiles, tile_masks(grid, area_mask, tiles)


def tile_masks(grid, area_mask: np.ndarray, tiles: list) -> list:
    """Each tile's cells of ``area_mask``. Cells on a tile border may belong to two
    rasterised tiles or to none: every area cell goes to exactly one tile (the first that
    claims it, else the last)."""
    masks = [rasterize_polygon(grid, s.polygon) & area_mask for s in tiles]
    claimed = np.zeros_like(area_mask)
    for m in masks:
        m &= ~claimed
        claimed |= m
    left = area_mask & ~claimed
    if left.any() and masks:
        masks[-1] |= left
    return masks
