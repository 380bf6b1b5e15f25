"""coordinator.edges: headland rings, their pieces per sub-area tile, and their order."""
import math

import numpy as np
import pytest

from coverage_nav.coordinator.edges import headland_pieces, headland_rings, open_ring, order_pieces, resample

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
