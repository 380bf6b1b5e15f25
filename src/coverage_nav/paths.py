"""Where the package's files are (config/, maps/, models/, launch/, scripts/, ...).

The package root is, in this order:
1. ``$COVERAGE_NAV_ROOT``, when set (a tool pointed at another checkout);
2. the ROS package path: ``rospkg.RosPack().get_path('coverage_nav')``, which is the source
   folder in a devel space and ``share/coverage_nav`` in an install space;
3. the source checkout this module sits in (``src/coverage_nav/paths.py``), for use without
   a sourced workspace (plain ``PYTHONPATH=src``, a venv, CI before ``make build``).

Code asks here instead of walking up from its own ``__file__``, so that the same code
works from a checkout, a devel space and an install space.
"""
from __future__ import annotations

import functools
import os

PACKAGE = "coverage_nav"
ENV_ROOT = "COVERAGE_NAV_ROOT"


def _from_ros() -> str | None:
    """The package's folder on ROS_PACKAGE_PATH, or None without rospkg or the package."""
    try:
        import rospkg
    except ImportError:
        return None
    try:
        return rospkg.RosPack().get_path(PACKAGE)
    except rospkg.ResourceNotFound:
        return None


def _from_checkout() -> str:
    # The one walk up from __file__: src/coverage_nav/ -> the checkout's root.
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


@functools.lru_cache(maxsize=None)
def package_root() -> str:
    """The package's root folder (absolute, symlinks resolved: the devel space reaches the
    checkout through .catkin_ws/src/coverage_nav)."""
    root = os.environ.get(ENV_ROOT) or _from_ros() or _from_checkout()
    return os.path.realpath(root)


def resource(*parts: str) -> str:
    """A path under the package root, e.g. ``resource('config', 'robot.yaml')``."""
    return os.path.join(package_root(), *parts)


def config_path(name: str) -> str:
    """A file of config/, e.g. ``config_path('sim.yaml')``."""
    return resource("config", name)
