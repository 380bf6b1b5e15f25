"""How good a built map is, against the world it was built in (issue 22's map_quality.json).

Both grids are in the same frame (the SLAM node starts at the world's start pose, so its
map frame is the world's). Figures:

- ``occupied_precision``: share of the built map's occupied cells that lie within one cell
  (Chebyshev: sqrt(2) * resolution) of a true occupied cell.
- ``occupied_recall``: share of the true wall *surface* cells (occupied cells with a free
  4-neighbour: the inside of a thick wall is never seen) inside the part of the world the
  robot observed, that have a built occupied cell within one cell.
- ``occupied_f1``: their harmonic mean.
- ``free_iou``: intersection over union of the built map's free cells and the true free
  space connected to the robot's start (the space it can be in and see).
- ``max_wall_offset_m`` / ``wall_offset_p95_m``: distance from the built map's occupied
  cells to the nearest true occupied cell (a doubled wall after a bad loop shows here),
  speckle (occupied groups of fewer than ``min_blob`` cells) left out.
- ``trajectory_rmse_m``: root-mean-square position error of the optimised trajectory
  against the ground truth at the same stamps (absolute trajectory error, no alignment).
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from coverage_nav.gridmap import GridMap

MIN_BLOB = 3          # occupied cells: smaller groups are speckle, not walls


def _cell_centres(grid: GridMap, mask: np.ndarray) -> np.ndarray:
    iy, ix = np.nonzero(mask)
    x, y = grid.cell_to_world(ix, iy)
    return np.c_[x, y]


def _distance_field(grid: GridMap, targets: np.ndarray):
    """Metres from each cell of ``grid`` to the nearest ``targets`` cell (a bool mask)."""
    if not targets.any():
        return np.full(targets.shape, np.inf)
    dist = cv2.distanceTransform((~targets).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    return dist.astype(float) * grid.resolution


def _sample(grid: GridMap, field: np.ndarray, points: np.ndarray, outside: float) -> np.ndarray:
    """``field`` (over ``grid``) at metric ``points``; ``outside`` beyond the grid."""
    if len(points) == 0:
        return np.zeros(0)
    ix, iy = grid.world_to_cell(points[:, 0], points[:, 1])
    inside = grid.in_bounds(ix, iy)
    out = np.full(len(points), outside, dtype=float)
    out[inside] = field[iy[inside], ix[inside]]
    return out


def _without_speckle(mask: np.ndarray, min_blob: int) -> np.ndarray:
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    keep = np.zeros(n, bool)
    keep[1:] = stats[1:, cv2.CC_STAT_AREA] >= min_blob
    return keep[labels]


def _surface(occupied: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Occupied cells with a free 4-neighbour."""
    kernel = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], np.uint8)
    near_free = cv2.dilate(free.astype(np.uint8), kernel).astype(bool)
    return occupied & near_free


def reachable_free(grid: GridMap, start_xy) -> np.ndarray:
    """The true free cells 8-connected to the start cell (all free cells when the start
    is not on a free cell: then nothing better is known)."""
    free = grid.free_mask()
    ix, iy = grid.world_to_cell(start_xy[0], start_xy[1])
    if not (grid.in_bounds(ix, iy) and free[iy, ix]):
        return free
    _, labels = cv2.connectedComponents(free.astype(np.uint8), connectivity=8)
    return labels == labels[iy, ix]


def _padded_to(truth: GridMap, built: GridMap) -> GridMap:
    """``truth`` grown with unknown cells to cover ``built``'s extent too (built cells beyond
    the true map are then measured against the nearest true wall, not left out)."""
    bx0, bx1, by0, by1 = built.extent
    tx0, tx1, ty0, ty1 = truth.extent
    r = truth.resolution
    left = max(0, int(math.ceil((tx0 - bx0) / r)))
    below = max(0, int(math.ceil((ty0 - by0) / r)))
    right = max(0, int(math.ceil((bx1 - tx1) / r)))
    above = max(0, int(math.ceil((by1 - ty1) / r)))
    if not (left or below or right or above):
        return truth
    data = np.pad(truth.data, ((below, above), (left, right)), constant_values=-1)
    return GridMap(data=data, resolution=r, origin=(tx0 - left * r, ty0 - below * r, 0.0))


def map_quality(built: GridMap, truth: GridMap, start_xy, min_blob: int = MIN_BLOB) -> dict:
    """The map figures of the module docstring (trajectory excluded: ``trajectory_rmse``)."""
    tol = math.sqrt(2.0) * max(built.resolution, truth.resolution) + 1e-9
    truth = _padded_to(truth, built)
    truth_occ = truth.occupied_mask()
    built_occ = _without_speckle(built.occupied_mask(), min_blob)
    built_known = built.data >= 0

    # Precision and wall offsets: built occupied cells against the true walls.
    occ_pts = _cell_centres(built, built_occ)
    d_to_truth = _sample(truth, _distance_field(truth, truth_occ), occ_pts, np.inf)
    precision = float((d_to_truth <= tol).mean()) if len(d_to_truth) else 0.0

    # Recall: true wall surfaces the robot observed (a built known cell within one cell).
    surface = _surface(truth_occ, truth.free_mask())
    surf_pts = _cell_centres(truth, surface)
    d_to_known = _sample(built, _distance_field(built, built_known), surf_pts, np.inf)
    observed = d_to_known <= tol
    d_to_built = _sample(built, _distance_field(built, built_occ), surf_pts[observed], np.inf)
    recall = float((d_to_built <= tol).mean()) if len(d_to_built) else 0.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall > 0 else 0.0

    # Free space: the built map's free cells resampled onto the truth grid.
    truth_free = reachable_free(truth, start_xy)
    all_pts = _cell_centres(truth, np.ones(truth.data.shape, bool))
    built_vals = _sample(built, built.data.astype(float), all_pts, -1.0).reshape(truth.data.shape)
    built_free = (built_vals >= 0) & (built_vals <= 25)
    union = (truth_free | built_free).sum()
    iou = float((truth_free & built_free).sum() / union) if union else 0.0

    finite = d_to_truth[np.isfinite(d_to_truth)]
    return {
        "occupied_precision": round(precision, 4),
        "occupied_recall": round(recall, 4),
        "occupied_f1": round(f1, 4),
        "free_iou": round(iou, 4),
        "max_wall_offset_m": round(float(d_to_truth.max()), 3) if len(d_to_truth) else None,
        "wall_offset_p95_m": round(float(np.percentile(finite, 95)), 3) if len(finite) else None,
        "occupied_cells": int(built_occ.sum()),
        "observed_wall_cells": int(observed.sum()),
    }


def trajectory_rmse(estimate, truth) -> dict:
    """RMSE and max of the position error of ``estimate`` ((N, 3) stamp, x, y) against
    ``truth`` ((M, 3) stamp, x, y; interpolated at the estimate's stamps). Estimate poses
    outside the truth's time span are left out."""
    est = np.asarray(estimate, float).reshape(-1, 3)
    ref = np.asarray(truth, float).reshape(-1, 3)
    if len(est) == 0 or len(ref) < 2:
        return {"trajectory_rmse_m": None, "trajectory_max_error_m": None, "trajectory_poses": 0}
    ref = ref[np.argsort(ref[:, 0])]
    inside = (est[:, 0] >= ref[0, 0]) & (est[:, 0] <= ref[-1, 0])
    est = est[inside]
    if len(est) == 0:
        return {"trajectory_rmse_m": None, "trajectory_max_error_m": None, "trajectory_poses": 0}
    tx = np.interp(est[:, 0], ref[:, 0], ref[:, 1])
    ty = np.interp(est[:, 0], ref[:, 0], ref[:, 2])
    err = np.hypot(est[:, 1] - tx, est[:, 2] - ty)
    return {"trajectory_rmse_m": round(float(np.sqrt(np.mean(err ** 2))), 4),
            "trajectory_max_error_m": round(float(err.max()), 4),
            "trajectory_poses": int(len(est))}


def overlay_png(built: GridMap, truth: GridMap, path: str, trajectory=None) -> None:
    """The built map in grey with the true walls in red (and the trajectory in blue)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    img = np.full(built.data.shape, 0.6)
    img[built.free_mask()] = 1.0
    img[built.occupied_mask()] = 0.0
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.imshow(img, cmap="gray", origin="lower", extent=built.extent, vmin=0, vmax=1)
    walls = _cell_centres(truth, _surface(truth.occupied_mask(), truth.free_mask()))
    ax.plot(walls[:, 0], walls[:, 1], ",", color="red", alpha=0.6, label="true walls")
    if trajectory is not None and len(trajectory):
        t = np.asarray(trajectory, float)
        ax.plot(t[:, 1], t[:, 2], "-", color="tab:blue", lw=0.8, label="SLAM trajectory")
    seen = np.vstack([_cell_centres(built, built.data >= 0), walls])
    if len(seen):           # the part that was mapped, not the whole preallocated grid
        lo, hi = seen.min(axis=0) - 1.0, seen.max(axis=0) + 1.0
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("built map (grey), true walls (red)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
