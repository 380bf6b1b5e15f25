"""Stand-in planners for the benchmark runner's tests, named as ``bench_fakes:<name>``."""
import os
import time

import numpy as np

from coverage_nav.planners import common
from coverage_nav.planners.base import CoveragePlan, PlanningError


def lattice(problem):
    """A cheap deterministic plan: reachable cells on a lattice of one coverage radius."""
    prep = common.prepare(problem)
    step = max(int(prep.rc_px), 1)
    rows, cols = np.nonzero(prep.reachable[::step, ::step])
    xy = prep.to_world(np.c_[rows * step, cols * step])
    return CoveragePlan(np.c_[xy, np.zeros(len(xy))], "lattice")


def slow(problem):
    """The lattice plan after 1.5 s, so that a run can be interrupted half-way (at 0.3 s
    a quiet machine finished all six jobs of the CLI test before its Ctrl-C arrived)."""
    time.sleep(1.5)
    return lattice(problem)


def raises(problem):
    raise PlanningError("fake planner refuses this map")


def hangs(problem):
    time.sleep(600)


def dies(problem):
    os._exit(3)
