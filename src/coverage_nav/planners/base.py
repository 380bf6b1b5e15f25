"""The one signature every coverage planner shares: ``plan(problem) -> CoveragePlan``.

A planner module exposes ``NAME`` and ``plan(problem: CoverageProblem) -> CoveragePlan``.
``CoverageProblem`` carries everything a planner may use; ``CoveragePlan`` what it returns.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from coverage_nav.gridmap import GridMap

ALGORITHMS = ("boustrophedon", "grid_tsp", "neural_network", "contour_lines",
              "convex_sensor_placement", "energy_functional")


class PlanningError(ValueError):
    """The problem cannot be planned (bad area, no free cell, unknown algorithm, ...)."""


@dataclass
class CoverageProblem:
    """What to cover, with what robot.

    Attributes:
        grid: the occupancy map (ROS convention, see GridMap).
        area: optional polygon [[x, y], ...] in the map frame; None = all free space.
        target: optional bool (H, W) mask of cells still to cover (re-planning); it is
            intersected with the area.
        start: (x, y, yaw) start pose in the map frame.
        robot_radius: m, radius used to keep poses collision-free (configuration space).
        coverage_radius: m, r_c of the coverage disc (docs/architecture.md §7).
        footprint: optional polygon (base_link) for footprint-mode coverage.
        params: algorithm-specific parameters (documented in each module), and the
            limits every planner obeys, ``memory_budget_mb`` and ``work_budget``
            (planners/sizing.py: a request that exceeds them is refused before it runs).
        seed: for any randomness.
    """

    grid: GridMap
    area: list | None = None
    target: np.ndarray | None = None
    start: tuple = (0.0, 0.0, 0.0)
    robot_radius: float = 0.3
    coverage_radius: float = 0.3
    footprint: list | None = None
    params: dict = field(default_factory=dict)
    seed: int = 0


@dataclass
class CoveragePlan:
    """A planner's answer.

    Attributes:
        poses: (N, 3) float array of x, y, yaw in the map frame, in driving order.
        algorithm: the planner's name.
        planning_time: s of wall time spent in the planner.
        diagnostics: free-form figures (cells, tour length, ...), JSON-serialisable.
    """

    poses: np.ndarray
    algorithm: str
    planning_time: float = 0.0
    diagnostics: dict = field(default_factory=dict)
