"""The six coverage planners behind one signature, ``plan(problem) -> CoveragePlan``.

    from coverage_nav.planners import plan, get_planner
    result = plan(problem, "boustrophedon")

Modules are imported on first use, so one missing or broken planner does not stop the
others from loading.
"""
from __future__ import annotations

import importlib

from coverage_nav.planners.base import (ALGORITHMS, CoveragePlan, CoverageProblem,  # noqa: F401
                                        PlanningError)


def get_planner(name: str):
    """The ``plan`` function of the planner ``name`` (one of ALGORITHMS).

    Raises PlanningError that lists the six names for an unknown name, and names the
    module when a known planner cannot be imported.
    """
    if name not in ALGORITHMS:
        raise PlanningError(f"unknown algorithm {name!r}; choose one of: {', '.join(ALGORITHMS)}")
    try:
        module = importlib.import_module(f"coverage_nav.planners.{name}")
    except ImportError as exc:
        raise PlanningError(f"algorithm {name!r} is not available ({exc})") from exc
    return module.plan


def plan(problem: CoverageProblem, algorithm: str) -> CoveragePlan:
    """Plan ``problem`` with ``algorithm``."""
    return get_planner(algorithm)(problem)


def available() -> list:
    """The algorithm names whose module imports."""
    names = []
    for name in ALGORITHMS:
        try:
            get_planner(name)
        except PlanningError:
            continue
        names.append(name)
    return names
