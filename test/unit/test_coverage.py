"""Coverage footprints: stamped and swept areas match their geometry."""
import math

import numpy as np
import pytest

from coverage_nav.coverage import CoverageFootprint, CoverageGrid, stamp, sweep
from coverage_nav.geometry import PolygonError, rasterize_polygon, validate_polygon
from coverage_nav.gridmap import GridMap

RES = 0.02


def empty_grid(size_m=6.0):
    n = int(size_m / RES)
    return GridMap(data=np.zeros((n, n), np.int8), resolution=RES, origin=(0.0, 0.0, 0.0))


def test_disc_stamp_area_matches_pi_r_squared():
    grid = empty_grid()
    mask = np.zeros(grid.data.shape, np.uint8)
    stamp(mask, grid, CoverageFootprint(radius=0.58), 3.0, 3.0)
    area = mask.sum() * RES ** 2
    assert area == pytest.approx(math.pi * 0.58 ** 2, rel=0.02)
    ix, iy = grid.world_to_cell(3.0, 3.0)
    assert mask[iy, ix] == 1 and mask[iy, ix + int(0.62 / RES)] == 0


def test_disc_sweep_is_a_capsule():
    grid = empty_grid()
    mask = np.zeros(grid.data.shape, np.uint8)
    r, length = 0.3, 4.0
    sweep(mask, grid, CoverageFootprint(radius=r), [[1, 3, 0], [1 + length, 3, 0]])
    expected = 2 * r * length + math.pi * r ** 2
    assert mask.sum() * RES ** 2 == pytest.approx(expected, rel=0.03)


def test_footprint_sweep_of_a_rotating_box_covers_its_circumscribed_disc():
    grid = empty_grid()
    fp = CoverageFootprint(polygon=[[0.4, 0.42], [-0.4, 0.42], [-0.4, -0.42], [0.4, -0.42]])
    mask = np.zeros(grid.data.shape, np.uint8)
    sweep(mask, grid, fp, [[3, 3, 0.0], [3, 3, math.pi / 2], [3, 3, math.pi]])
    # A half turn of a box sweeps its circumscribed disc (r = 0.58 m) up to the corners' chords.
    assert mask.sum() * RES ** 2 == pytest.approx(math.pi * 0.58 ** 2, rel=0.06)
    still = np.zeros_like(mask)
    stamp(still, grid, fp, 3, 3, 0.0)
    assert still.sum() * RES ** 2 == pytest.approx(0.8 * 0.84, rel=0.03)


def test_coverage_grid_percent_counts_only_the_area():
    grid = empty_grid()
    area = rasterize_polygon(grid, [[1, 1], [5, 1], [5, 5], [1, 5]])
    cov = CoverageGrid(grid, area, CoverageFootprint(radius=0.5))
    for x in np.arange(1.5, 5.0, 1.0):          # lanes 1 m apart with a 1 m wide disc
        cov.break_trajectory()
        cov.add_pose(x, 1.0, 0.0)
        cov.add_pose(x, 5.0, 0.0)
    assert cov.percent() == pytest.approx(100.0, abs=1.0)
    occ = cov.as_occupancy()
    assert set(np.unique(occ)) <= {-1, 0, 100} and (occ[~area] == -1).all()
    cov.reset()
    assert cov.percent() == 0.0


@pytest.mark.parametrize("points, words", [
    ([[0, 0], [1, 0]], "at least 3"),
    ([[0, 0], [1, 1], [1, 0], [0, 1]], "not a simple polygon"),
    ([[0, 0], [1, 0], [float("nan"), 1]], "NaN"),
    ("abc", "list of"),
])
def test_bad_polygons_are_refused(points, words):
    with pytest.raises(PolygonError, match=words):
        validate_polygon(points, "area")
