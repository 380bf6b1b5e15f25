"""Small ROS-free pieces of the mission stages and motion primitives that the tree tests
reach only through whole scenarios: sub-area cells, the area rasters, the edge distance,
the drive off an edge and the stop-in-room speed."""
import math

import numpy as np

from coverage_nav.coordinator.config import MissionConfig
from coverage_nav.coordinator.motion.drive_off import drive_off_command
from coverage_nav.coordinator.motion.escape import stopping_speed
from coverage_nav.coordinator.stages.area_maps import AreaMaps, edge_distance
from coverage_nav.coordinator.stages.subareas import split_area, tile_masks
from coverage_nav.geometry import rasterize_polygon
from coverage_nav.gridmap import GridMap

RES = 0.05
SQUARE = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])


def _grid(size_m: float = 5.0) -> GridMap:
    n = int(round(size_m / RES))
    return GridMap(np.zeros((n, n), np.int8), RES, (-0.5, -0.5, 0.0))


def test_every_area_cell_belongs_to_exactly_one_sub_area():
    grid = _grid()
    area_mask = rasterize_polygon(grid, SQUARE) & grid.free_mask()
    tiles = split_area(SQUARE, 1.3, 0.3)
    masks = tile_masks(grid, area_mask, tiles)
    assert len(masks) == len(tiles) == 9
    count = np.sum(masks, axis=0)
    assert (count[area_mask] == 1).all() and not count[~area_mask].any()


def test_edge_distance_gives_the_inward_normal_whichever_way_the_ring_runs():
    for ring in (SQUARE, SQUARE[::-1]):
        d, n = edge_distance(ring, (2.0, 0.5))
        assert math.isclose(d, 0.5) and np.allclose(n, (0.0, 1.0))
        d, n = edge_distance(ring, (3.9, 2.0))
        assert math.isclose(d, 0.1) and np.allclose(n, (-1.0, 0.0))


def test_area_maps_erode_the_area_and_measure_the_map_obstacles():
    grid = _grid()
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    grid.data[(abs(xs - 2.0) < 0.25) & (abs(ys - 2.0) < 0.25)] = 100          # a 0.5 m pillar
    maps = AreaMaps(grid, SQUARE, MissionConfig(edge_obstacle_band=0.3))
    inside = rasterize_polygon(grid, SQUARE)
    assert maps.inner_area().sum() < inside.sum() and not (maps.inner_area() & ~inside).any()
    near_pillar = np.hypot(np.maximum(abs(xs - 2.0) - 0.25, 0.0), np.maximum(abs(ys - 2.0) - 0.25, 0.0)) < 0.25
    assert not maps.obstacle_area()[near_pillar].any()                          # within the band: the pillar's
    assert maps.clear_of_map_obstacles([[2.0, 3.0], [2.0, 2.4], [9.0, 9.0]], 0.5).tolist() == [True, False, False]
    assert maps.inner_area() is maps.inner_area()                               # computed once


def test_the_drive_off_an_edge_goes_the_way_that_leaves_it():
    inward = (0.0, 1.0)                                   # the edge below the robot
    v, w = drive_off_command(math.pi / 2, inward, 0.2)    # facing off the edge: forward
    assert v == 0.2 and w == 0.0
    v, w = drive_off_command(-math.pi / 2, inward, 0.2)   # facing the edge: backward
    assert v == -0.2 and w == 0.0
    v, w = drive_off_command(0.1, inward, 0.2)            # along the edge: turns off it as it drives
    assert v == 0.2 and w > 0.0


def test_stopping_speed_stops_within_the_room():
    for free, brake, latency in ((1.0, 0.8, 0.4), (0.2, 1.0, 0.1), (0.0, 0.8, 0.3)):
        v = stopping_speed(free, brake, latency)
        assert v >= 0.0 and math.isclose(v * latency + v * v / (2.0 * brake), free, abs_tol=1e-9)
