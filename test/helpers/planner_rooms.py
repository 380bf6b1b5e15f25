"""Small synthetic rooms at 0.05 m/px for the planner tests (walls 0.25 m thick)."""
import numpy as np

from coverage_nav.gridmap import GridMap

RES = 0.05
WALL = 5            # px


def _grid(free: np.ndarray) -> GridMap:
    return GridMap(np.where(free, 0, 100).astype(np.int8), RES)


def _box(h, w):
    free = np.zeros((h, w), bool)
    free[WALL:-WALL, WALL:-WALL] = True
    return free


def rectangle():
    """5 m × 4 m room."""
    return _grid(_box(80, 100))


def l_shape():
    """6 m × 5 m room with its upper right 3 m × 2.5 m quarter walled off."""
    free = _box(100, 120)
    free[50:, 60:] = False
    return _grid(free)


def pillar():
    """5 m × 4 m room with a 0.8 m square pillar in the middle."""
    free = _box(80, 100)
    free[32:48, 42:58] = False
    return _grid(free)


def two_rooms():
    """Two 3.5 m × 4 m rooms, a 0.25 m wall between them with a 0.9 m door."""
    free = _box(80, 150)
    free[:, 72:77] = False
    free[30:48, 72:77] = True
    return _grid(free)


ROOMS = {"rectangle": rectangle, "l_shape": l_shape, "pillar": pillar, "two_rooms": two_rooms}
START = (0.6, 0.6, 0.0)
