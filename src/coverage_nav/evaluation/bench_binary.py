"""The C++ micro-benchmarks (cloud_filter_bench, localizer_bench, safety_limiter_bench, ...):
where catkin put them, and how the bench_* scripts run them pinned to one core."""
from __future__ import annotations

import os
import shutil


def find(name: str, root: str | None = None) -> str | None:
    """The executable ``name`` of package coverage_nav: in the workspace of the checkout at
    ``root`` (else $COVERAGE_NAV_ROOT; ``.catkin_ws/devel``) or under a prefix of
    CMAKE_PREFIX_PATH (devel or install space)."""
    root = root or os.environ.get("COVERAGE_NAV_ROOT")
    prefixes = [os.path.join(root, ".catkin_ws", "devel")] if root else []
    prefixes += [p for p in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep) if p]
    for prefix in prefixes:
        cand = os.path.join(prefix, "lib", "coverage_nav", name)
        if os.access(cand, os.X_OK):
            return cand
    return None


def pinned(cmd: list, pin: bool = True) -> list:
    """``cmd`` run on CPU 0 through taskset (when asked and taskset exists)."""
    return ["taskset", "-c", "0", *cmd] if pin and shutil.which("taskset") else list(cmd)
