"""Scripted routes: lane geometry and a follower that reaches every waypoint."""
import math

import numpy as np
import pytest

from coverage_nav.scripted_route import PurePursuit, lawnmower, loop

SQUARE = [[0, 0], [10, 0], [10, 10], [0, 10]]


def test_lawnmower_lanes_are_spaced_and_inside():
    pts = lawnmower(SQUARE, spacing=2.0, margin=1.0)
    ys = np.unique(pts[:, 1])
    assert np.allclose(np.diff(ys), 2.0) and ys[0] == pytest.approx(1.0)
    assert pts[:, 0].min() == pytest.approx(1.0) and pts[:, 0].max() == pytest.approx(9.0)
    assert pts[0, 0] < pts[1, 0] and pts[2, 0] > pts[3, 0]      # alternating direction


def test_loop_runs_round_the_inset_outline():
    pts = loop(SQUARE, margin=2.0, laps=2)
    assert len(pts) == 9 and np.allclose(pts[0], pts[-1])
    assert pts.min() == pytest.approx(2.0) and pts.max() == pytest.approx(8.0)


def test_pure_pursuit_reaches_every_waypoint_with_a_unicycle():
    follower = PurePursuit(lawnmower(SQUARE, 3.0, 1.0))
    x, y, yaw, dt = 1.0, 1.0, math.pi / 2, 0.05
    for _ in range(20000):
        if follower.done:
            break
        v, w = follower.command(x, y, yaw)
        assert 0.0 <= v <= 1.0 and abs(w) <= 1.0
        x, y, yaw = x + v * math.cos(yaw) * dt, y + v * math.sin(yaw) * dt, yaw + w * dt
    assert follower.done


def test_too_narrow_area_is_refused():
    with pytest.raises(ValueError, match="margin"):
        lawnmower([[0, 0], [1, 0], [1, 1], [0, 1]], 1.0, 0.6)
