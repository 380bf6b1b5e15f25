"""Bio-inspired neural network coverage planner — Yang & Luo (2004), "A neural network
approach to complete coverage path planning", IEEE Trans. SMC-B 34(1), as the paper's
METODOLOGÍA describes it (equation redes).

The area is cut into square cells (``common.WorkingGrid``: side ~ sqrt(2)·r_c, so that
entering a cell covers it); every lattice position is a neuron joined to its 8 neighbours.
Its activity x_i follows the shunting equation

    dx_i/dt = -A x_i + (B - x_i) ([I_i]^+ + Σ_j w_ij [x_j]^+) - (D + x_i) [I_i]^-

with external input I_i = E on cells still to cover, -E where there is no cell (obstacle
or outside the area) and 0 on covered cells, lateral weights w_ij = μ / |q_i - q_j| (in
cell sides) and [a]^+ = max(a, 0), [a]^- = max(-a, 0). Uncovered cells attract the robot,
obstacles repel it, and the attraction spreads through the lattice. Over a step dt the
inputs are held, so each neuron relaxes exactly towards its equilibrium

    x* = (B S^+ - D S^-) / (A + S^+ + S^-),   x <- x* + (x - x*) exp(-(A + S^+ + S^-) dt)

which keeps x inside [-D, B] for any dt (S^+, S^- are the excitatory and inhibitory
terms above; the lateral sum is one 3x3 convolution of the lattice). The robot then moves
to the neighbour (joined to its cell by a collision-free segment) of largest

    p_n = x_j + c (1 - Δθ_j / π)

where Δθ_j is the turn needed to head to neighbour j. Covered cells may be revisited, as
long as the activity leads uphill; at a dead end (no uncovered neighbour and no neighbour
more active than the current cell) the robot takes the shortest path to the nearest
uncovered cell. The walk stops when every cell is covered; wall passes and
``finish.finish_plan`` add the last fringe poses, via points and yaws.

Parameters (problem.params):
    nn_A (1/s, default 10): passive decay rate A.
    nn_B (default 1): upper bound B of the activity.
    nn_D (default 1): lower bound -D of the activity.
    nn_E (default 100): external input magnitude E (E >> B keeps targets at the top).
    nn_mu (default 0.7): lateral weight μ between neighbouring neurons.
    nn_c (default 0.3): weight c of the turn term.
    nn_dt (s, default 0.1): time integrated per robot step.
    cell_size (m, default sqrt(2)·(r_c - 1 px), the WorkingGrid's): side of the cells.
    plus common's ``keep_inside_area``, ``fill_gaps``, ``fill_goal``, ``connect``, and
    ``wall_spacing`` (× r_c, default 0.5) for the wall-pass candidates.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import cv2
import numpy as np

from coverage_nav.planners import common, walks
from coverage_nav.planners.base import CoveragePlan, CoverageProblem
from coverage_nav.planners.walks import HEADINGS, CellGraph

NAME = "neural_network"


@dataclass
class Shunting:
    """Yang & Luo's shunting model on a lattice of neurons (parameters as in the paper)."""

    A: float = 10.0
    B: float = 1.0
    D: float = 1.0
    E: float = 100.0
    mu: float = 0.7
    dt: float = 0.1

    @classmethod
    def from_params(cls, prep: common.PreparedArea) -> "Shunting":
        defaults = cls()
        return cls(**{name: float(prep.param("nn_" + name, getattr(defaults, name)))
                      for name in ("A", "B", "D", "E", "mu", "dt")})

    def weights(self) -> np.ndarray:
        """3x3 lateral kernel w = μ / |q_i - q_j| (no self-connection)."""
        w = self.mu / np.hypot(*np.mgrid[-1:2, -1:2]).clip(min=1e-12)
        w[1, 1] = 0.0
        return w.astype(np.float32)

    def step(self, x: np.ndarray, inputs: np.ndarray, w: np.ndarray) -> np.ndarray:
        """Activity after dt with the inputs held (exact solution of the linear ODE)."""
        lateral = cv2.filter2D(np.maximum(x, 0), -1, w, borderType=cv2.BORDER_CONSTANT)
        s_plus = np.maximum(inputs, 0) + lateral
        s_minus = np.maximum(-inputs, 0)
        rate = self.A + s_plus + s_minus
        x_eq = (self.B * s_plus - self.D * s_minus) / rate
        return x_eq + (x - x_eq) * np.exp(-rate * self.dt)


def walk(graph: CellGraph, start: int, start_yaw: float, model: Shunting, c: float,
         record=None) -> list:
    """The neural-activity visiting order: list of cell indices (revisits included).
    ``record``, if a list, receives a copy of the activity lattice after every step."""
    cells = graph.grid.cells
    n = len(cells)
    visited = np.zeros(n, bool)
    inputs = np.where(graph.index >= 0, model.E, -model.E).astype(np.float32)
    x = np.zeros(graph.shape, np.float32)
    w = model.weights()
    order, cur, heading = [start], start, start_yaw
    uphill_left = max(graph.shape)          # bound on moves over covered cells in a row
    # plain Python lists for the per-step choice among 8 neighbours (numpy's per-call
    # cost would dominate); the lattice update stays one convolution
    neighbours, headings, cell_rc = graph.neighbours.tolist(), HEADINGS.tolist(), cells.tolist()
    left = [n]

    def cover(i):
        if not visited[i]:
            visited[i] = True
            left[0] -= 1
        inputs[cells[i, 0], cells[i, 1]] = 0.0

    cover(start)
    while left[0] > 0:
        x = model.step(x, inputs, w)
        if record is not None:
            record.append(x.copy())
        best, best_score, best_act = -1, -math.inf, 0.0
        for d, j in enumerate(neighbours[cur]):
            if j < 0:
                continue
            act = float(x[cell_rc[j][0], cell_rc[j][1]])
            turn = abs((headings[d] - heading + math.pi) % (2 * math.pi) - math.pi)
            score = act + c * (1.0 - turn / math.pi)
            if score > best_score:          # ties: the first direction, as argmax
                best, best_score, best_act = d, score, act
        x_cur = float(x[cell_rc[cur][0], cell_rc[cur][1]])
        j = neighbours[cur][best] if best >= 0 else -1
        if best >= 0 and (not visited[j] or (best_act > x_cur and uphill_left > 0)):
            uphill_left = uphill_left - 1 if visited[j] else max(graph.shape)
            path, heading = [j], headings[best]
        else:
            # dead end: shortest path to the nearest uncovered cell
            path = graph.escape(cur, ~visited)
            step = cells[path[-1]] - cells[path[-2] if len(path) > 1 else cur]
            heading = math.atan2(step[0], step[1])
            uphill_left = max(graph.shape)
        for k in path:
            cover(k)
        order.extend(path)
        cur = path[-1]
    return order


def plan(problem: CoverageProblem) -> CoveragePlan:
    t0 = time.perf_counter()
    prep = common.prepare(problem)
    grid, graph = walks.cell_lattice(prep)
    order = walk(graph, graph.start_cell(), prep.start_yaw, Shunting.from_params(prep),
                 float(prep.param("nn_c", 0.3)))
    return walks.finish_walk(prep, grid, graph, order, NAME, t0)
