"""Whether a mission's goal can run on its map: a known algorithm and navigation, an area
inside the map that the robot fits in. ``check_goal`` gives the area's free cells or the
reason it cannot run.
"""
from __future__ import annotations

import numpy as np

from coverage_nav.geometry import PolygonError, rasterize_polygon, validate_polygon
from coverage_nav.gridmap import GridMap
from coverage_nav.planners.base import ALGORITHMS


class MissionError(ValueError):
    """A goal that cannot be run; the message is the result's reason."""


def check_goal(goal, grid: GridMap, config) -> np.ndarray:
    """Validate a goal (``MissionGoal``) against the map; returns the area's free-cell mask
    or raises MissionError with the reason."""
    if goal.algorithm not in ALGORITHMS:
        raise MissionError(f"unknown algorithm '{goal.algorithm}' (one of {', '.join(ALGORITHMS)})")
    if goal.navigation not in config.navigation_servers:
        raise MissionError(f"unknown navigation '{goal.navigation}' "
                           f"(one of {', '.join(sorted(config.navigation_servers))})")
    try:
        area = validate_polygon(goal.area, "goal.area")
    except PolygonError as exc:
        raise MissionError(str(exc)) from None
    xmin, xmax, ymin, ymax = grid.extent
    if (area[:, 0].min() < xmin or area[:, 0].max() > xmax
            or area[:, 1].min() < ymin or area[:, 1].max() > ymax):
        raise MissionError(f"goal.area reaches outside the map (x {xmin:.2f}..{xmax:.2f}, "
                           f"y {ymin:.2f}..{ymax:.2f} m)")
    mask = rasterize_polygon(grid, area) & grid.free_mask()
    # The robot must fit: some free cell of the area at least robot_radius from its edge.
    width = 2.0 * _inscribed_radius(mask) * grid.resolution
    if width < 2.0 * config.robot_radius:
        raise MissionError(f"goal.area is smaller than the robot: its free part is at most "
                           f"{width:.2f} m wide, the robot needs {2 * config.robot_radius:.2f} m")
    return mask


def _inscribed_radius(mask: np.ndarray) -> float:
    from scipy import ndimage
    if not mask.any():
        return 0.0
    return float(ndimage.distance_transform_edt(np.pad(mask, 1)).max())
