"""Sizing a coverage request before computing it.

A request too big for the machine must be refused in milliseconds, with the figure at
fault, rather than hang in an OpenCV loop (which ignores Ctrl-C) or die of
std::bad_alloc gigabytes later. ``common.prepare`` calls ``check_problem`` before it
builds any mask, and ``common.pairwise_geodesic`` calls ``check_matrix`` before it
allocates its dense (N, N) matrices, so the CLI, the /plan_coverage service and the
benchmark all get the same refusal (a PlanningError).

Limits, as CoverageProblem.params keys (defaults suit a laptop with 8 GB):
    memory_budget_mb (2048): MiB one plan may allocate at its peak, estimated as
        BYTES_PER_CELL per map cell (masks, distance transforms, their index arrays),
        the coverage disc's kernel, and BYTES_PER_MATRIX_ENTRY per entry of the
        node x node distance matrices of the TSP planners.
    work_budget (1e12): cell operations of one dilation by the coverage disc
        (map cells x disc cells); OpenCV does about 8e10 a second on one core, so
        the limit is some 10 s (a 20 m disc on a 20 m x 16 m map at 0.05 m: 6.4e10).
Radii must be finite, > 0 and at most the map's diagonal: a larger disc covers the whole
map from any cell, so such a value is a slip (cm typed as m), not a request.
"""
from __future__ import annotations

import math

from coverage_nav.planners.base import CoverageProblem, PlanningError

MEMORY_BUDGET_MB = 2048.0
WORK_BUDGET = 1e12
BYTES_PER_CELL = 64           # ~10 bool/uint8 masks, float32 + float64 transforms, int indices
BYTES_PER_MATRIX_ENTRY = 40   # float64 diffs x2, distances, Dijkstra output, argpartition


def memory_budget(problem: CoverageProblem) -> float:
    """Bytes one plan of ``problem`` may use (params ``memory_budget_mb``)."""
    return float(problem.params.get("memory_budget_mb", MEMORY_BUDGET_MB)) * 2 ** 20


def _human(nbytes: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB"):
        if nbytes < 1024 or unit == "TiB":
            return f"{nbytes:.3g} {unit}"
        nbytes /= 1024.0
    return ""


def _refuse_memory(what: str, estimate: float, problem: CoverageProblem) -> None:
    budget = memory_budget(problem)
    if estimate > budget:
        raise PlanningError(f"{what} needs about {_human(estimate)}, over the memory budget of "
                            f"{_human(budget)} (params memory_budget_mb)")


def check_radius(problem: CoverageProblem, name: str) -> None:
    """``name`` (robot_radius, coverage_radius) is finite, > 0 and no larger than the map."""
    value = getattr(problem, name)
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise PlanningError(f"{name} must be a positive number of metres, got {value!r}")
    grid = problem.grid
    diagonal = math.hypot(grid.width, grid.height) * grid.resolution
    if value > diagonal:
        raise PlanningError(f"{name} {value:g} m is larger than the map's diagonal "
                            f"({diagonal:.2f} m): check the units")


def disc_cells(radius_px: float) -> tuple:
    """(cells of the coverage disc, bytes ``common.disc_kernel`` allocates to draw it)."""
    side = 2 * (int(math.ceil(radius_px)) + 1) + 1
    canvas = side + 64
    return math.pi * radius_px ** 2, 2 * canvas ** 2 + side ** 2


def _finite_numbers(values) -> bool:
    """All finite numbers (numpy scalars of any width included)."""
    try:
        return all(math.isfinite(float(v)) for v in values)
    except (TypeError, ValueError):
        return False


def check_problem(problem: CoverageProblem) -> None:
    """Refuse a problem whose start or radii are not sensible or that cannot fit the limits."""
    if not _finite_numbers(problem.start):
        raise PlanningError(f"start must be finite numbers (x, y[, yaw]), got {tuple(problem.start)}")
    for name in ("robot_radius", "coverage_radius"):
        check_radius(problem, name)
    grid = problem.grid
    cells = grid.width * grid.height
    rc_px = problem.coverage_radius / grid.resolution
    disc, kernel_bytes = disc_cells(rc_px)
    _refuse_memory(f"the map ({grid.width} x {grid.height} cells)", cells * BYTES_PER_CELL, problem)
    _refuse_memory(f"coverage_radius {problem.coverage_radius:g} m (a disc of {rc_px:.0f} cells' "
                   f"radius)", kernel_bytes + cells * BYTES_PER_CELL, problem)
    work = cells * disc
    limit = float(problem.params.get("work_budget", WORK_BUDGET))
    if work > limit:
        raise PlanningError(f"coverage_radius {problem.coverage_radius:g} m: dilating the map's "
                            f"{cells} cells by a disc of {disc:.3g} cells is {work:.3g} cell "
                            f"operations, over the limit of {limit:.3g} (params work_budget)")


def check_matrix(problem: CoverageProblem, nodes: int, what: str) -> None:
    """Refuse a dense ``nodes`` x ``nodes`` distance matrix (and the TSP on it) that
    would not fit the memory budget; ``what`` names the nodes for the message."""
    _refuse_memory(f"the distance matrix of {nodes} {what} ({nodes} x {nodes})",
                   float(nodes) ** 2 * BYTES_PER_MATRIX_ENTRY, problem)


def placement_tour_nodes(coverable_cells: int, rc_px: float) -> int:
    """Fewest poses that can cover ``coverable_cells`` with discs of ``rc_px`` cells'
    radius (each covers at most pi r_c^2 cells): a lower bound of a placement tour's
    nodes, known before any pose is placed."""
    return int(coverable_cells / max(math.pi * rc_px ** 2, 1.0)) + 1


def check_placement_tour(problem: CoverageProblem, coverable_cells: int, rc_px: float) -> None:
    """Refuse, before placing any pose, a placement planner (convex_sensor_placement)
    whose tour's distance matrix cannot fit even at its fewest poses: on a hectare site
    with r_c 0.58 m that is >= 8549 poses, >= 2.7 GiB, found in milliseconds rather than
    after a set cover over 1e5 candidates."""
    nodes = placement_tour_nodes(coverable_cells, rc_px) + 1        # + the start
    check_matrix(problem, nodes, "poses at the least (coverable area / disc area)")
