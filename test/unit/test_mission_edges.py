"""coordinator.stages.headland: headland rings, their pieces per sub-area tile, and their order."""
import math

import numpy as np
import pytest

from coverage_nav.coordinator.stages.headland import headland_pieces, headland_rings, open_ring, order_pieces, resample

SQUARE = [[0, 0], [10, 0], [10, 10], [0, 10]]
L_SHAPE = [[0, 0], [8, 0], [8, 3], [3, 3], [3, 8], [0, 8]]


def _edge_distance(points, ring):
    from shapely.geometry import LinearRing, Point
    outline = LinearRing(ring)
    return np.array([outline.distance(Point(*p)) for p in points])


def test_a_square_headland_is_the_square_moved_in_with_square_corners():
    rings = headland_rings(SQUARE, 0.5)
    assert len(rings) == 1
    ring = rings[0]
    assert np.allclose(sorted(map(tuple, ring[:-1])), [(0.5, 0.5), (0.5, 9.5), (9.5, 0.5), (9.5, 9.5)])
    x, y = ring[:, 0], ring[:, 1]
    assert 0.5 * float(np.dot(x[:-1], y[1:]) - np.dot(y[:-1], x[1:])) > 0     # ccw


def test_every_headland_point_of_a_non_convex_area_is_offset_from_its_outline():
    ring = headland_rings(L_SHAPE, 0.5)[0]
    d = _edge_distance(resample(ring, 0.2), L_SHAPE)
    assert np.all(d >= 0.5 - 1e-6)
    # Only at the inner (reflex) corner is it farther: the mitre point, 0.5 x sqrt 2.
    assert np.all(d <= 0.5 * math.sqrt(2) + 1e-6) and np.mean(np.abs(d - 0.5) < 1e-6) > 0.9


def test_an_area_narrower_than_twice_the_offset_has_no_headland():
    assert headland_rings([[0, 0], [5, 0], [5, 0.9], [0, 0.9]], 0.5) == []


def test_tiles_get_the_pieces_of_the_ring_that_run_through_them():
    tiles = [[[0, 0], [5, 0], [5, 5], [0, 5]], [[5, 0], [10, 0], [10, 5], [5, 5]],
             [[5, 5], [10, 5], [10, 10], [5, 10]], [[0, 5], [5, 5], [5, 10], [0, 10]]]
    total = 0.0
    for tile in tiles:
        pieces = headland_pieces(SQUARE, tile, 0.5, 1.0)
        assert len(pieces) == 1                           # an L: two edges and a corner
        piece = pieces[0]
        steps = np.hypot(*np.diff(piece, axis=0).T)
        assert steps.max() <= 1.0 + 1e-9
        total += steps.sum()
    assert math.isclose(total, 4 * 9.0, abs_tol=1e-6)
    # An inner tile (no outline through it) gets nothing.
    assert headland_pieces(SQUARE, [[3, 3], [7, 3], [7, 7], [3, 7]], 0.5, 1.0) == []


def test_pieces_are_driven_nearest_first_from_their_nearer_end():
    a = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    b = np.array([[10.0, 0.0], [8.0, 0.0]])
    poses = order_pieces([b, a], (3.0, 0.5))
    assert np.allclose(poses[:3, :2], a[::-1])            # a's near end is (2, 0)
    assert np.allclose(poses[3:, :2], b[::-1])            # then b from (8, 0)
    assert np.allclose(poses[:2, 2], math.pi) and np.allclose(poses[3, 2], 0.0)


@pytest.mark.parametrize("start, first, way", [
    ((1.0, 1.0, 0.0), (1.5, 0.5), (1.0, 0.0)),          # heading east: along the south edge
    ((1.0, 1.0, math.pi / 2), (0.5, 1.5), (0.0, 1.0)),  # heading north: up the west edge, clockwise
    ((5.0, 9.0, math.pi), (4.5, 9.5), (-1.0, 0.0)),     # heading west by the north edge
])
def test_a_closed_ring_is_entered_ahead_of_the_robot_and_driven_round_back_to_the_entry(start, first, way):
    # The whole square's headland is one closed ring; from a start 0.5 m inside its corner
    # the ring's own first vertex (that corner) was behind the robot: move_base stood 8 s.
    (ring,) = headland_pieces(SQUARE, SQUARE, 0.5, 1.0)
    path = open_ring(ring, start)
    assert np.allclose(path[0], path[-1])
    assert np.hypot(*(path[0] - first)) <= 0.3, path[:3]
    step = path[1] - path[0]
    assert np.dot(step / np.hypot(*step), way) > 0.99
    # All of the ring, once: its length is unchanged, no step shorter than 0.1 m.
    steps = np.hypot(*np.diff(path, axis=0).T)
    assert math.isclose(steps.sum(), 4 * 9.0, abs_tol=1e-6) and steps.min() > 0.1 - 1e-9
    poses = order_pieces([ring], start)
    assert np.allclose(poses[:, :2], path)


# --- the map's obstacles: the rings follow the area's free part -----------------------
def _grid_with(blocks, size=12.0, res=0.05):
    """A free size x size m map (origin -1, -1: the square and 1 m round it) with the given
    (x0, y0, x1, y1) blocks occupied."""
    from coverage_nav.gridmap import GridMap
    n = int(round(size / res))
    data = np.zeros((n, n), np.int8)
    xs = (np.arange(n) + 0.5) * res - 1.0
    for x0, y0, x1, y1 in blocks:
        data[np.ix_((xs > y0) & (xs < y1), (xs > x0) & (xs < x1))] = 100
    return GridMap(data, res, (-1.0, -1.0, 0.0))


def test_a_map_obstacle_inside_the_area_gets_a_clockwise_ring_at_the_offset_round_it():
    from shapely.geometry import Point, box
    from coverage_nav.coordinator.stages.headland import map_free_space
    grid = _grid_with([(4.0, 4.0, 6.0, 6.0)])             # a 2 m block in the middle
    free = map_free_space(grid, SQUARE, 0.25)
    assert math.isclose(free.area, 144.0 - 4.0, abs_tol=0.05)
    outer, hole = headland_rings(SQUARE, 0.5, free)
    assert math.isclose(_length(outer), 4 * 9.0, abs_tol=0.1)
    block = box(4.0, 4.0, 6.0, 6.0)
    d = np.array([block.distance(Point(*p)) for p in resample(hole, 0.1)])
    # At the offset all round (round its corners too: arcs, no mitre's spike), a few cm of
    # slack for the map's cells (edges.MAP_TOLERANCE).
    assert d.min() >= 0.5 - 0.02 and d.max() <= 0.5 + 0.06, (d.min(), d.max())
    x, y = hole[:, 0], hole[:, 1]
    assert 0.5 * float(np.dot(x[:-1], y[1:]) - np.dot(y[:-1], x[1:])) < 0       # cw: the block on the right
    # The old rings, from the polygon alone, knew nothing of it.
    assert len(headland_rings(SQUARE, 0.5)) == 1


def test_speckles_get_no_ring_and_walls_the_area_runs_over_are_followed():
    from coverage_nav.coordinator.stages.headland import map_free_space
    grid = _grid_with([(3.0, 3.0, 3.1, 3.1), (7.0, 7.0, 7.3, 7.3), (8.0, -1.0, 11.0, 11.0)])
    free = map_free_space(grid, SQUARE, 0.25)
    rings = headland_rings(SQUARE, 0.5, free)
    assert len(rings) == 1                                 # 0.01 and 0.09 m² specks: no ring each
    ring = rings[0]
    # The map's wall from x = 8 on is the edge there: the ring runs 0.5 m inside it, not in it.
    assert 7.44 <= ring[:, 0].max() <= 7.5 and math.isclose(ring[:, 0].min(), 0.5, abs_tol=1e-6)
    pieces = headland_pieces(SQUARE, SQUARE, 0.5, 1.0, free=free)
    assert len(pieces) == 1 and np.hypot(*np.diff(pieces[0], axis=0).T).max() <= 1.0 + 1e-9


def test_an_area_off_the_map_has_no_free_space():
    from coverage_nav.coordinator.stages.headland import map_free_space
    grid = _grid_with([])
    assert map_free_space(grid, [[20, 20], [25, 20], [25, 25], [20, 25]], 0.25).is_empty


def _length(ring) -> float:
    return float(np.hypot(*np.diff(np.asarray(ring), axis=0).T).sum())
