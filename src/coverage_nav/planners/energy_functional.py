"""Grid-based local energy minimisation — Bormann, Hampp & Hägele (2015), "New brooms
sweep clean: an autonomous robotic cleaning assistant for professional office cleaning",
ICRA 2015, as described in the paper's METODOLOGÍA (equations cost, d-xy, d-theta, atract).

The area is cut into square cells (``common.WorkingGrid``: side ~ sqrt(2)·r_c, so that
entering a cell covers it). From the current cell p, heading p_θ, the robot moves to the
not yet visited 8-neighbour n of least energy

    E(p, n) = d_t(p, n) + d_r(p, n) + N(n)
    d_t(p, n) = |p - n| / l                  translation, in cell sides l (1 or sqrt 2)
    d_r(p, n) = |p_θ - n_θ| / (π/2)          rotation to face n (wrapped to [0, π])
    N(n) = 4 - Σ_{k ∈ Nb8(n)} |k ∩ L| / 2     attraction towards the visited cells L

so it prefers straight moves along what is already covered (and, with ``walls_attract``,
along walls: cells that cannot be entered count as part of L, which makes the walk hug the
boundary instead of leaving stripes behind). When no neighbour is left unvisited it jumps
along the shortest collision-free path to the nearest unvisited cell. The walk ends when
every cell is visited; ``finish.finish_plan`` then adds poses for the last uncovered
fringes and via points around obstacles.

Parameters (problem.params):
    cell_size (m, default sqrt(2)·(r_c - 1 px), the WorkingGrid's): side of the cells.
    walls_attract (bool, default True): cells outside the free space count in L.
    plus common's ``keep_inside_area``, ``fill_gaps``, ``fill_goal``, ``connect``.
"""
from __future__ import annotations

import math
import time

import numpy as np
from scipy import ndimage

from coverage_nav.planners import common, walks
from coverage_nav.planners.base import CoveragePlan, CoverageProblem
from coverage_nav.planners.walks import DIRECTIONS, HEADINGS, CellGraph

NAME = "energy_functional"

WALLS_ATTRACT = True
STEP_LENGTH = np.hypot(DIRECTIONS[:, 0], DIRECTIONS[:, 1])     # d_t of each direction (cells)


_HEADINGS, _STEPS = HEADINGS.tolist(), STEP_LENGTH.tolist()


def energy(p_theta: float, direction: int, n_in_l: float) -> float:
    """E(p, n) for the neighbour n in DIRECTIONS[direction], with n_in_l of its 8
    neighbours in L."""
    # plain floats (a walk evaluates eight a step; numpy's per-call cost would dominate)
    turn = abs((p_theta - _HEADINGS[direction] + math.pi) % (2 * math.pi) - math.pi)
    return _STEPS[direction] + turn / (math.pi / 2) + 4.0 - float(n_in_l) / 2.0


def greedy_step(neighbours: np.ndarray, p_theta: float, visited: np.ndarray,
                in_l: np.ndarray) -> tuple:
    """The unvisited neighbour of least energy: (cell, direction), or (-1, -1) when none.

    Args:
        neighbours: (8,) cell index per direction, -1 where no move is possible.
        p_theta: current heading (rad).
        visited: (N,) bool.
        in_l: (N,) count of each cell's 8 neighbours that are in L.
    """
    best, best_e = (-1, -1), math.inf
    for d, n in enumerate(neighbours.tolist()):
        if n < 0 or visited[n]:
            continue
        e = energy(p_theta, d, in_l[n])
        if e < best_e - 1e-12:       # ties: the first direction (counter-clockwise from +x)
            best, best_e = (n, d), e
    return best


def _initial_in_l(graph: CellGraph, walls_attract: bool) -> np.ndarray:
    """Neighbours in L per cell before the walk: the lattice positions with no cell."""
    cells = graph.grid.cells
    if not walls_attract:
        return np.zeros(len(cells))
    # pad by one: positions past the map edge are walls too
    wall = np.pad(graph.index < 0, 1, constant_values=True).astype(float)
    ring = np.ones((3, 3))
    ring[1, 1] = 0
    count = ndimage.correlate(wall, ring, mode="constant")
    return count[cells[:, 0] + 1, cells[:, 1] + 1]


def walk(graph: CellGraph, start: int, start_yaw: float, walls_attract: bool = WALLS_ATTRACT):
    """The energy-minimising visiting order: list of cell indices (revisits on escapes)."""
    n = len(graph.grid.cells)
    cells = graph.grid.cells
    visited = np.zeros(n, bool)
    in_l = _initial_in_l(graph, walls_attract)

    def visit(i):
        if not visited[i]:
            visited[i] = True
            # L grows: every lattice neighbour of i, connected to it or not, counts one more
            in_l[graph.lattice_neighbours(i)] += 1

    order, cur, heading = [start], start, start_yaw
    visit(start)
    while True:
        nxt, d = greedy_step(graph.neighbours[cur], heading, visited, in_l)
        if nxt >= 0:
            path, heading = [nxt], HEADINGS[d]
        else:
            path = graph.escape(cur, ~visited)
            if not path:
                return order
            step = cells[path[-1]] - cells[path[-2] if len(path) > 1 else cur]
            heading = math.atan2(step[0], step[1])
        for k in path:
            visit(k)
        order.extend(path)
        cur = path[-1]


def plan(problem: CoverageProblem) -> CoveragePlan:
    t0 = time.perf_counter()
    prep = common.prepare(problem)
    grid, graph = walks.cell_lattice(prep)
    order = walk(graph, graph.start_cell(), prep.start_yaw,
                 bool(prep.param("walls_attract", WALLS_ATTRACT)))
    return walks.finish_walk(prep, grid, graph, order, NAME, t0)
