"""The built-map figures of coverage_nav.evaluation.map_quality on hand-made grids."""
import math

import numpy as np
import pytest

from coverage_nav.evaluation.map_quality import map_quality, reachable_free, trajectory_rmse
from coverage_nav.gridmap import FREE, OCCUPIED, UNKNOWN, GridMap

RES = 0.05


def room(size_m=10.0, wall_m=0.2, origin=(0.0, 0.0)) -> GridMap:
    """A square room: walls ``wall_m`` thick round free space, nothing outside."""
    n = int(round(size_m / RES))
    w = int(round(wall_m / RES))
    data = np.full((n, n), OCCUPIED, np.int8)
    data[w:n - w, w:n - w] = FREE
    return GridMap(data=data, resolution=RES, origin=(origin[0], origin[1], 0.0))


def as_built(truth: GridMap) -> GridMap:
    """What a perfect SLAM map of the room looks like: free inside, the walls' inner faces
    occupied, the inside of the walls unknown."""
    data = np.full(truth.data.shape, UNKNOWN, np.int8)
    free = truth.data == FREE
    data[free] = FREE
    grown = np.zeros_like(free)
    grown[1:, :] |= free[:-1, :]
    grown[:-1, :] |= free[1:, :]
    grown[:, 1:] |= free[:, :-1]
    grown[:, :-1] |= free[:, 1:]
    data[grown & ~free] = OCCUPIED
    return GridMap(data=data, resolution=RES, origin=truth.origin)


def test_a_perfect_map_scores_one():
    truth = room()
    q = map_quality(as_built(truth), truth, (5.0, 5.0))
    assert q["occupied_precision"] == pytest.approx(1.0)
    assert q["occupied_recall"] == pytest.approx(1.0)
    assert q["occupied_f1"] == pytest.approx(1.0)
    assert q["free_iou"] >= 0.999
    assert q["max_wall_offset_m"] <= 1e-6


def test_a_map_shifted_by_30_cm_loses_its_walls_and_shows_the_offset():
    truth = room()
    built = as_built(truth)
    shifted = GridMap(data=built.data, resolution=RES, origin=(0.3, 0.0, 0.0))
    q = map_quality(shifted, truth, (5.0, 5.0))
    # Only the two walls along x still match (y unchanged); the two across are 0.3 m off.
    assert 0.4 < q["occupied_f1"] < 0.7
    # The west face (the wall's inner cell) moved 0.3 m into the room.
    assert q["max_wall_offset_m"] == pytest.approx(0.3, abs=RES / 2)
    assert q["free_iou"] < 0.97


def test_a_doubled_wall_shows_as_a_wall_offset_and_lower_precision():
    truth = room()
    built = as_built(truth)
    data = built.data.copy()
    data[40:160, 10] = OCCUPIED          # a ghost of the west wall's face, 0.3 m inside it
    ghost = GridMap(data=data, resolution=RES, origin=truth.origin)
    q = map_quality(ghost, truth, (5.0, 5.0))
    assert q["max_wall_offset_m"] == pytest.approx((10 - 3) * RES, abs=RES / 2)
    assert q["occupied_precision"] < 0.9
    assert q["occupied_recall"] == pytest.approx(1.0)


def test_speckle_is_not_a_wall():
    truth = room()
    built = as_built(truth)
    data = built.data.copy()
    data[100, 100] = OCCUPIED             # one stray cell in the middle of the room
    q = map_quality(GridMap(data=data, resolution=RES, origin=truth.origin), truth, (5.0, 5.0))
    assert q["max_wall_offset_m"] <= 1e-6
    assert q["occupied_f1"] == pytest.approx(1.0)


def test_recall_counts_only_walls_the_robot_observed_and_iou_the_unseen_half():
    truth = room()
    built = as_built(truth)
    data = built.data.copy()
    data[:, 100:] = UNKNOWN               # the east half was never seen
    q = map_quality(GridMap(data=data, resolution=RES, origin=truth.origin), truth, (2.0, 5.0))
    assert q["occupied_recall"] >= 0.98   # the walls of the seen half are all there
    assert q["free_iou"] == pytest.approx(0.5, abs=0.03)


def test_a_coarser_built_map_is_compared_in_metres():
    truth = room()
    n = truth.height // 2
    coarse = np.full((n, n), UNKNOWN, np.int8)
    coarse[2:n - 2, 2:n - 2] = FREE
    coarse[1, 1:n - 1] = coarse[n - 2, 1:n - 1] = OCCUPIED
    coarse[1:n - 1, 1] = coarse[1:n - 1, n - 2] = OCCUPIED
    q = map_quality(GridMap(data=coarse, resolution=2 * RES, origin=(0, 0, 0)), truth, (5.0, 5.0))
    assert q["occupied_f1"] >= 0.95
    assert q["max_wall_offset_m"] <= math.sqrt(2) * 2 * RES


def test_reachable_free_is_the_start_component():
    truth = room()
    data = truth.data.copy()
    data[:, 100] = OCCUPIED               # a wall splits the room
    grid = GridMap(data=data, resolution=RES, origin=truth.origin)
    left = reachable_free(grid, (2.0, 5.0))
    assert left[:, :100].sum() > 0 and left[:, 101:].sum() == 0


def test_trajectory_rmse_against_the_interpolated_truth():
    truth = np.array([[0.0, 0.0, 0.0], [10.0, 10.0, 0.0]])          # 1 m/s along x
    estimate = np.array([[1.0, 1.0, 0.3], [5.0, 5.0, -0.4], [20.0, 0.0, 0.0]])  # last one after the truth
    r = trajectory_rmse(estimate, truth)
    assert r["trajectory_poses"] == 2
    assert r["trajectory_rmse_m"] == pytest.approx(math.sqrt((0.09 + 0.16) / 2), abs=1e-4)
    assert r["trajectory_max_error_m"] == pytest.approx(0.4, abs=1e-4)
    assert trajectory_rmse(np.zeros((0, 3)), truth)["trajectory_rmse_m"] is None
