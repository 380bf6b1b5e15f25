"""Re-plan targets: what of a sub-area is still uncovered, with small gaps grown.

A grid planner whose cells are the size of the coverage footprint cannot place a pose for
a gap thinner than that footprint (the paper's sub-robot gaps, which it left uncovered).
Growing such gaps to a plannable size (dilating each until it is the footprint's width,
clipped to the cells that may be covered) makes the planner place a pose over them; the extra
target cells are already covered, so driving there costs little.

``coverage_target`` and ``best_pose_gain`` apply this to a mission ``m`` (``MissionState``)
and its current sub-area.
"""
from __future__ import annotations

import cv2
import numpy as np
from scipy import ndimage

from coverage_nav.coordinator.stages.coverage_gain import best_disc_gain, disc


def uncovered(region: np.ndarray, covered: np.ndarray, excluded: np.ndarray | None = None) -> np.ndarray:
    """Cells of ``region`` not ``covered`` nor ``excluded`` (all bool (H, W))."""
    out = region & ~covered
    if excluded is not None:
        out &= ~excluded
    return out


def grow_gaps(gaps: np.ndarray, allowed: np.ndarray, min_width_px: float,
              min_cells: int = 1) -> np.ndarray:
    """Grow gaps thinner than the footprint to a plannable size.

    Args:
        gaps: bool (H, W) uncovered cells.
        allowed: bool (H, W) cells a target may hold (the area's free cells).
        min_width_px: the width, in cells, a gap needs to be plannable (2 r_c); a thinner
            gap (twice its largest inscribed radius) is dilated by the half difference.
        min_cells: gaps with fewer cells are dropped (rasterisation crumbs).
    Returns:
        bool (H, W) target: the wide gaps as they are plus the thin ones grown.
    """
    labels, n = ndimage.label(gaps, structure=np.ones((3, 3)))
    out = np.zeros_like(gaps, dtype=bool)
    if n == 0:
        return out
    index = np.arange(1, n + 1)
    sizes = ndimage.sum(gaps, labels, index)
    # Largest inscribed radius of each gap: the peak of its distance transform.
    widths = 2.0 * ndimage.maximum(ndimage.distance_transform_edt(gaps), labels, index)
    grow = np.where(sizes >= min_cells, np.ceil(np.maximum(min_width_px - widths, 0.0) / 2.0), -1)
    # One dilation per distinct growth radius (a handful), not one per gap.
    for radius in np.unique(grow[grow >= 0]):
        members = np.zeros(n + 1, bool)
        members[1:] = grow == radius
        mask = members[labels]
        if radius > 0:
            mask = cv2.dilate(mask.astype(np.uint8), disc(radius)).astype(bool)
        out |= mask
    return out & allowed


def coverage_target(m, covered, solid) -> tuple:
    """(target, todo, excluded) of the current sub-area: what is uncovered (``covered``:
    None = nothing yet), less the cells ``excluded`` (under unmapped obstacles, ``solid``,
    or failed too often), thin gaps grown to a plannable size."""
    c = m.config
    region = m.subarea_masks[m.subarea_index]
    covered = np.zeros_like(region) if covered is None else covered
    # Cells under obstacles the map lacks (filled: a box's inside too) leave the target;
    # the planner gets them in its map and leaves out what it cannot reach beside them.
    excluded = m.failures >= c.exclude_after_failures
    if solid is not None and solid.shape == excluded.shape:
        excluded = excluded | solid
    todo = uncovered(region, covered, excluded)
    if m.replans_here == 0 and todo.any():
        # The first plan of a sub-area covers all of it: the headland's ragged inner
        # border (its discs' scallops) as the target's edge tilted the lanes and cut
        # rows of jogs into them. Poses the headland covered are skipped as driven.
        todo = region & ~excluded
    rc_px = c.coverage_radius / m.grid.resolution
    return grow_gaps(todo, m.area_mask & ~excluded, 2.0 * rc_px, c.min_gap_cells), todo, excluded


def best_pose_gain(m, target, covered, excluded) -> float:
    """The largest fraction of its coverage disc any pose could still add to ``target``:
    poses' centres keep robot_radius inside the area and off what is ``excluded``."""
    c = m.config
    centres = cv2.erode((m.area_mask & ~excluded).astype(np.uint8),
                        disc(c.robot_radius / m.grid.resolution)).astype(bool)
    covered = np.zeros_like(target) if covered is None else covered
    return best_disc_gain(target & ~covered, c.coverage_radius / m.grid.resolution, centres)
