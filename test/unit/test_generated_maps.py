"""The generated raster map sets: buildings:N[:SEED] and sites:N[:SEED]."""
import math

import cv2
import numpy as np
import pytest
from scipy import ndimage

from coverage_nav.datasets import LayoutError, buildings, open_dataset, sites
from coverage_nav.evaluation.benchmark import Settings, load_problem
from coverage_nav.gridmap import FREE, OCCUPIED, UNKNOWN


def _largest_share(grid, radius_m):
    """Share of the free space eroded by ``radius_m`` that its largest piece holds."""
    r = int(math.ceil(radius_m / grid.resolution))
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))
    cspace = cv2.erode((grid.data == FREE).astype(np.uint8), disc) > 0
    labels, n = ndimage.label(cspace)
    sizes = np.bincount(labels.ravel())[1:]
    return sizes.max() / sizes.sum()


def _free_run_m(grid, centre, along):
    """Length (m) of the free stretch through ``centre`` along the unit vector ``along``."""
    res, (ux, uy) = grid.resolution, along
    cx, cy = (v / res for v in centre)
    total = 0.0
    for sign in (1.0, -1.0):
        t = 0.0
        while t < 40:                                # px; doors are under 1.1 m = 22 px
            col, row = int(cx + sign * t * ux), int(cy + sign * t * uy)
            if grid.data[row, col] != FREE:
                break
            t += 0.25
        total += t
    return total * res


def test_buildings_are_the_same_for_a_seed_and_differ_between_seeds():
    a, b = buildings.generate(2, seed=7), buildings.generate(2, seed=7)
    assert np.array_equal(a.data, b.data) and a.meta == b.meta
    assert not np.array_equal(buildings.generate(2, seed=8).data, a.data)


@pytest.mark.parametrize("index", range(6))
def test_building_free_area_walls_and_unknown_outside(index):
    grid = buildings.generate(index)
    assert grid.resolution == 0.05
    free_m2 = (grid.data == FREE).sum() * 0.05 ** 2
    assert 300.0 <= free_m2 <= 600.0 and grid.meta["free_area_m2"] == pytest.approx(free_m2, abs=0.1)
    assert grid.data[0, 0] == UNKNOWN and grid.data[-1, -1] == UNKNOWN
    assert 0.03 < (grid.data == OCCUPIED).mean() < 0.25
    # several rooms: at least a dozen doors, some of them half open (a leaf in the way)
    doors = grid.meta["doors"]
    assert len(doors) >= 12 and any(d["half_open"] for d in doors)
    # the 0.3 m disc reaches most of the floor through one connected piece
    assert _largest_share(grid, 0.3) > 0.6


@pytest.mark.parametrize("index", range(6))
def test_every_building_has_a_door_narrower_than_the_robot_can_pass(index):
    grid = buildings.generate(index)
    narrow = [d for d in grid.meta["doors"] if d["width_m"] < 0.7 and not d["half_open"]]
    assert narrow
    # measured in the raster: the gap at the door's centre, along its wall, is that narrow
    runs = [_free_run_m(grid, d["centre"], d["along"]) for d in narrow]
    assert min(runs) < 0.75 and max(runs) > 0.3


def test_sites_are_hectares_at_5_cm_with_scattered_obstacles():
    grid = sites.generate(0)
    assert grid.data.shape == (2000, 2000) and grid.resolution == 0.05
    assert 8000.0 < grid.meta["free_area_m2"] < 9900.0
    counts = grid.meta["obstacles"]
    assert counts["stockpile"] >= 2 and counts["machine"] >= 4 and counts["boulder"] >= 15
    assert (grid.data == UNKNOWN).mean() > 0.01       # the insides of solids are not seen
    assert _largest_share(grid, 0.42) > 0.99           # the Panther reaches all the ground


def test_sites_are_the_same_for_a_seed():
    assert np.array_equal(sites.generate(1, seed=3).data, sites.generate(1, seed=3).data)
    assert not np.array_equal(sites.generate(1, seed=3).data, sites.generate(1, seed=4).data)


def test_specs_name_the_maps_and_deliver_grids():
    ds = open_dataset("buildings:3:2")
    assert ds.spec == "buildings:3:2"
    assert ds.ids() == ["buildings-s2-0000", "buildings-s2-0001", "buildings-s2-0002"]
    assert ds.grid("buildings-s2-0001").meta["id"] == "buildings-s2-0001"
    assert open_dataset("sites:5", limit=2).ids() == ["sites-0000", "sites-0001"]
    with pytest.raises(LayoutError, match="not in buildings:3:2"):
        ds.grid("buildings-0007")


@pytest.mark.parametrize("spec, why", [
    ("buildings:0", "N must be >= 1"), ("buildings:x", "N must be a whole number"),
    ("sites:2:y", "SEED must be a whole number"), ("sites:1:2:3", "too many"),
    ("sites:3:-1", "SEED must be >= 0"), ("building:3", "unknown kind 'building'"),
    ("sites", "N must be a whole number")])
def test_bad_specs_are_refused_by_name(spec, why):
    with pytest.raises(ValueError, match=why) as err:
        open_dataset(spec)
    assert repr(spec) in str(err.value) and "buildings:N[:SEED]" in str(err.value)


def test_the_benchmark_loads_a_building_as_its_problem():
    ds = open_dataset("buildings:1")
    problem, prep = load_problem(ds, ds.ids()[0], Settings(robot_radius=0.3, coverage_radius=0.3))
    assert problem.grid.data.shape == ds.grid(ds.ids()[0]).data.shape
    assert prep.reachable[prep.start_rc]
    assert prep.coverable.sum() > 0.6 * (problem.grid.data == FREE).sum()
