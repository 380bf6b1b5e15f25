"""Tests of the walk-based planners: neural_network, energy_functional, contour_lines.

Synthetic rooms at 0.05 m/px, robot_radius = coverage_radius = 0.3 m (as the benchmark).
"""
import math

import numpy as np
import pytest

from coverage_nav.coverage import CoverageFootprint, stamp
from coverage_nav.evaluation import metrics
from coverage_nav.gridmap import GridMap
from coverage_nav.planners import common, contour_lines, energy_functional, neural_network, walks
from coverage_nav.planners.base import CoverageProblem

RES = 0.05
PLANNERS = {m.NAME: m for m in (neural_network, energy_functional, contour_lines)}


def _room(w_m, h_m, blocks=(), openings=()):
    """Free w × h room inside a one-cell wall; ``blocks`` / ``openings``: (x0, y0, x1, y1)
    metres, set occupied / free."""
    px = lambda v: int(round(v / RES))  # noqa: E731
    data = np.full((px(h_m) + 2, px(w_m) + 2), 100, np.int8)
    data[1:-1, 1:-1] = 0
    for value, boxes in ((100, blocks), (0, openings)):
        for x0, y0, x1, y1 in boxes:
            data[px(y0) + 1:px(y1) + 1, px(x0) + 1:px(x1) + 1] = value
    return GridMap(data, RES)


ROOMS = {
    "rectangle": _room(5.0, 3.5),
    "l_shape": _room(5.0, 4.0, blocks=[(2.5, 2.0, 5.0, 4.0)]),
    "pillar": _room(5.0, 4.0, blocks=[(2.0, 1.5, 2.8, 2.3)]),
    # two 3 m rooms, a 0.1 m wall at x = 3.0 with a 0.9 m door
    "two_rooms": _room(6.1, 3.0, blocks=[(3.0, 0.0, 3.1, 3.0)], openings=[(3.0, 1.0, 3.1, 1.9)]),
}


def _problem(name, **params):
    return CoverageProblem(grid=ROOMS[name], start=(0.6, 0.6, 0.0), robot_radius=0.3,
                           coverage_radius=0.3, params=params)


@pytest.fixture(scope="module")
def plans():
    """Every planner on every room, planned once for the module."""
    return {(alg, room): PLANNERS[alg].plan(_problem(room)) for alg in PLANNERS for room in ROOMS}


@pytest.mark.parametrize("room", ROOMS)
@pytest.mark.parametrize("alg", PLANNERS)
def test_plan_stays_in_free_configuration_space(plans, alg, room):
    problem = _problem(room)
    prep = common.prepare(problem)
    poses = plans[(alg, room)].poses
    assert poses.shape[1] == 3 and len(poses) > 10
    check = metrics.check_plan(problem, poses, prep)
    assert check == {"outside": [], "disconnected": []}
    # stronger than a path existing: connect() left straight collision-free segments
    rc = prep.to_pixel(poses[:, :2])
    assert walks.segments_free(prep.reachable, rc[:-1], rc[1:]).all()


@pytest.mark.parametrize("room", ROOMS)
@pytest.mark.parametrize("alg", PLANNERS)
def test_plan_covers_the_coverable_area(plans, alg, room):
    problem = _problem(room)
    prep = common.prepare(problem)
    covered = np.zeros(prep.target.shape, np.uint8)
    disc = CoverageFootprint(radius=problem.coverage_radius)
    for x, y, yaw in plans[(alg, room)].poses:
        stamp(covered, problem.grid, disc, x, y, yaw)
    covered = covered.astype(bool)
    c_coverable = 100.0 * (covered & prep.coverable).sum() / prep.coverable.sum()
    c_free = 100.0 * (covered & prep.target).sum() / prep.target.sum()
    assert c_coverable >= 98.0
    # the fringe a 0.3 m disc cannot reach along the walls lowers the free C%
    assert 85.0 <= c_free <= c_coverable
    assert (c_free, c_coverable) == pytest.approx(metrics.coverage_figures(problem, plans[(alg, room)].poses))


@pytest.mark.parametrize("alg", PLANNERS)
def test_plan_is_deterministic(plans, alg):
    again = PLANNERS[alg].plan(_problem("two_rooms"))
    np.testing.assert_array_equal(again.poses, plans[(alg, "two_rooms")].poses)


def test_neural_activity_stays_within_minus_d_and_b():
    prep = common.prepare(_problem("pillar"))
    graph = walks.CellGraph(prep, common.WorkingGrid(prep))
    # a large step and strong input: the exact update must still keep x in [-D, B]
    model = neural_network.Shunting(A=10.0, B=1.0, D=0.5, E=200.0, mu=0.7, dt=5.0)
    record = []
    order = neural_network.walk(graph, graph.start_cell(), 0.0, model, c=0.3, record=record)
    act = np.stack(record)
    assert act.min() >= -model.D - 1e-6 and act.max() <= model.B + 1e-6
    assert set(order) == set(range(len(graph.grid.cells)))      # every cell covered
    # first step, at equilibrium (dt = 5 s >> 1/A): targets near B·E/(A+E) (plus the
    # lateral push), obstacles at -D·E/(A+E), as the shunting equation gives
    first = act[0]
    obstacle = graph.index < 0
    assert first[obstacle].max() == pytest.approx(-0.5 * 200 / 210, abs=1e-4)
    target = first[~obstacle & (first > 0.5)]
    assert target.min() >= 200 / 210 - 1e-4 and target.max() <= 1.0


def test_neural_step_relaxes_towards_equilibrium():
    model = neural_network.Shunting(A=10.0, B=1.0, D=1.0, E=100.0, mu=0.7, dt=0.1)
    inputs = np.full((3, 3), 0.0, np.float32)
    inputs[1, 1] = 100.0
    x = model.step(np.zeros((3, 3), np.float32), inputs, model.weights())
    # isolated target: x* = B·E / (A + E), reached up to exp(-(A + E)·dt)
    x_eq = 100.0 / 110.0
    assert x[1, 1] == pytest.approx(x_eq * (1 - math.exp(-110 * 0.1)), rel=1e-5)
    # neighbours had no positive activity yet: they stay at 0
    assert np.count_nonzero(x) == 1


def test_energy_greedy_step_takes_the_least_energy_neighbour():
    # current heading east (0 rad); neighbours in walks.DIRECTIONS order: E, NE, N, NW, W, ...
    neighbours = np.array([0, 1, 2, 3, -1, -1, -1, -1])
    visited = np.array([False, False, False, True])       # NW is visited: never chosen
    in_l = np.array([2, 3, 6, 8])                         # neighbours of each cell in L
    # E(p, n) = d_t + d_r + N(n), N = 4 - in_l / 2
    assert energy_functional.energy(0.0, 0, in_l[0]) == pytest.approx(1 + 0 + 3)
    assert energy_functional.energy(0.0, 1, in_l[1]) == pytest.approx(math.sqrt(2) + 0.5 + 2.5)
    assert energy_functional.energy(0.0, 2, in_l[2]) == pytest.approx(1 + 1 + 1)
    assert energy_functional.greedy_step(neighbours, 0.0, visited, in_l) == (2, 2)
    # without the attraction of L the straight move wins
    assert energy_functional.greedy_step(neighbours, 0.0, visited, np.zeros(4)) == (0, 0)
    # nothing unvisited: no step
    assert energy_functional.greedy_step(neighbours, 0.0, np.ones(4, bool), in_l) == (-1, -1)


def test_contour_cells_split_at_the_door():
    prep = common.prepare(_problem("two_rooms"))
    dist = walks.clearance(prep.reachable)
    labels, n = contour_lines.voronoi_cells(prep.reachable, dist, prep.rc_px)
    assert n == 2
    doors = contour_lines.critical_points(labels, dist)
    assert list(doors) == [(1, 2)]
    x, y = prep.to_world([doors[(1, 2)]])[0]
    assert 2.8 <= x <= 3.4 and 1.0 <= y <= 1.9          # inside the door's passage


def test_contour_levels_are_omega_apart():
    prep = common.prepare(_problem("rectangle"))
    reach = prep.reachable
    labels = reach.astype(np.int32)
    omega = 2 * prep.rc_px * (1 - contour_lines.OVERLAP)
    loops = contour_lines.contour_loops(walks.clearance(reach), labels, omega, 4.0, reach)[1]
    dist = walks.clearance(reach)
    # a 5 × 3.5 m room less the 0.3 m margin: half-width 1.45 m = 29 px, ω = 10.8 px
    assert sorted(level for level, _ in loops) == [0, 1, 2]
    for level, pts in loops:
        d = dist[pts[:, 0], pts[:, 1]]
        assert np.all(np.abs(d - (level * omega + 1)) <= 1.5), level
    # per cell, ω shrinks so that the innermost contour is r_c·(1 - overlap) = 5.4 px
    # from the ridge at depth 29 px: ceil((29 - 5.4) / 10.8) = 3 steps of 7.87 px
    reach = prep.rc_px * (1 - contour_lines.OVERLAP)
    depth = dist.max()
    spread = contour_lines.cell_levels(dist, labels, 1, omega, reach)[1]
    assert depth == 29.0
    assert spread == pytest.approx((29.0 - reach) / 3)
