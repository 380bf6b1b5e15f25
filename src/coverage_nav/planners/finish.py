"""Finishing a planner's pose sequence (the last step of every planner).

    fill_gaps(prep, rc_seq)
        greedy extra poses for coverable pixels a sequence misses (largest pieces first,
        up to the ``fill_goal`` fraction), inserted where they lengthen the tour least.
    boundary_poses(prep, spacing_px)
        wall-hugging poses along each outline of the useful reachable space.
    connect(prep, rc_seq)
        via points so that consecutive poses are joined by straight collision-free segments.
    assign_yaw(xy)
        heading of each pose towards the next one.
    thin_poses(prep, rc_seq, spacing_px)
        drop waypoints closer than ``pose_spacing`` that cover nothing on their own.
    timed_finish(prep, step, seq)
        run a finishing step and book its cost apart (``prep.finish_cost``).
    finish_plan(prep, rc_seq, algorithm, t0, diagnostics)
        thinning, gap filling (``finish`` = ``gaps``), connection, yaw, timing -> CoveragePlan.

Pixel coordinates are (row, col) as in common.py.
"""
from __future__ import annotations

import math
import time

import cv2
import numpy as np
from scipy import ndimage

from coverage_nav.coverage import CoverageFootprint, stamp
from coverage_nav.gridmap import GridMap
from coverage_nav.planners.base import CoveragePlan
from coverage_nav.planners.masks import segments_free
from coverage_nav.planners.common import (CONNECT, FILL_GAPS, FILL_GOAL, FILL_MIN_GAIN, MAX_GAP_POSES, POSE_SPACING, PreparedArea, disc_kernel, shortest_path, simplify_path, uncovered_mask)


def _cheapest_insert(seq: list, p) -> int:
    """Index at which inserting p into the open path seq adds the least Euclidean length."""
    if not seq:
        return 0
    arr = np.asarray(seq, float)
    p = np.asarray(p, float)
    to_p = np.hypot(*(arr - p).T)
    step = np.hypot(*np.diff(arr, axis=0).T) if len(arr) > 1 else np.zeros(0)
    inner = to_p[:-1] + to_p[1:] - step                 # between k and k+1
    best = int(np.argmin(inner)) + 1 if len(inner) else 1
    if len(inner) == 0 or to_p[-1] < inner.min():
        best = len(seq)                                  # append at the end
    return best


def fill_gaps(prep: PreparedArea, rc_seq, goal: float | None = None) -> tuple:
    """Add poses until ``goal`` (fraction, param ``fill_goal``) of the coverable pixels is
    covered. Uncovered pieces are visited largest first; in each, the new pose is the
    reachable pixel within r_c of its first uncovered pixel that covers the most
    uncovered pixels, inserted where the path grows least; a pose that would cover less
    than ``fill_min_gain`` of a disc is not added. Returns (sequence, added)."""
    goal = prep.param("fill_goal", FILL_GOAL) if goal is None else goal
    seq = [tuple(int(v) for v in p) for p in np.reshape(rc_seq, (-1, 2))]
    left = uncovered_mask(prep, seq).astype(np.uint8)
    allowed = int((1.0 - goal) * prep.coverable.sum())
    ker = disc_kernel(prep.rc_px)
    fkernel, ckernel = ker.astype(np.float32), ker[::-1, ::-1].copy()
    k = ker.shape[0] // 2
    min_gain = math.floor(prep.param("fill_min_gain", FILL_MIN_GAIN) * ker.sum())
    h, w = left.shape
    labels, _ = ndimage.label(left, structure=np.ones((3, 3)))
    pieces = ndimage.find_objects(labels)
    sizes = np.bincount(labels.ravel())[1:]
    # gains only fall as poses are added: the first gain map bounds them all from above
    # (a box sum over the disc's square: O(1) per pixel where the disc filter is O(disc))
    bound = cv2.boxFilter(left.astype(np.float32), -1, ker.shape, normalize=False,
                          borderType=cv2.BORDER_CONSTANT)
    missing, added = int(left.sum()), 0
    for lab in np.argsort(-sizes, kind="stable") + 1:
        if missing <= allowed or added >= MAX_GAP_POSES or sizes[lab - 1] < max(min_gain, 1):
            break               # sorted by size: every piece left is a sliver
        sl = pieces[lab - 1]
        rr, cc = np.nonzero(labels[sl] == lab)
        for r, c in zip(rr + sl[0].start, cc + sl[1].start):
            if not left[r, c]:
                continue                # covered by an earlier gap pose
            box = (max(r - 2 * k, 0), min(r + 2 * k + 1, h), max(c - 2 * k, 0), min(c + 2 * k + 1, w))
            r0, r1, c0, c1 = box
            # candidates: reachable p whose disc holds q = (r, c), i.e. q - p in the kernel
            cand = _window(ckernel, (r - r0, c - c0), (r1 - r0, c1 - c0)) & prep.reachable[r0:r1, c0:c1]
            if not cand.any() or bound[r0:r1, c0:c1][cand].max() < min_gain:
                left[r, c] = 0      # no pose here can be worth it (or none exists)
                continue
            # gain[p] = uncovered pixels a disc at p covers (stamp offsets, correlation)
            gain = cv2.filter2D(left[r0:r1, c0:c1].astype(np.float32), -1, fkernel,
                                borderType=cv2.BORDER_CONSTANT)
            _tighten(bound, gain, box, k, left.shape)
            best = np.unravel_index(int(np.argmax(np.where(cand, gain, -1))), gain.shape)
            pose = (int(best[0] + r0), int(best[1] + c0))
            before = int(left[r0:r1, c0:c1].sum())
            left[r0:r1, c0:c1][_stamp_local(prep, pose, box) > 0] = 0
            if gain[best] < min_gain:
                continue    # a sliver not worth a pose: counted as handled, left uncovered
            seq.insert(_cheapest_insert(seq, pose), pose)
            missing -= before - int(left[r0:r1, c0:c1].sum())
            added += 1
            if missing <= allowed or added >= MAX_GAP_POSES:
                break
    return seq, added


def _tighten(bound, gain, box, k, shape) -> None:
    """Copy the exact gains of a box into the bound map where the filter saw the whole
    disc (k from the box's inner edges; the map's own edges are exact)."""
    r0, r1, c0, c1 = box
    a0 = r0 if r0 == 0 else r0 + k
    a1 = r1 if r1 == shape[0] else r1 - k
    b0 = c0 if c0 == 0 else c0 + k
    b1 = c1 if c1 == shape[1] else c1 - k
    if a1 > a0 and b1 > b0:
        bound[a0:a1, b0:b1] = gain[a0 - r0:a1 - r0, b0 - c0:b1 - c0]


def _window(ker: np.ndarray, centre, shape) -> np.ndarray:
    """Bool array of ``shape`` holding ``ker`` centred at ``centre`` (clipped)."""
    out = np.zeros(shape, bool)
    k = ker.shape[0] // 2
    r, c = centre
    rr0, cc0 = max(r - k, 0), max(c - k, 0)
    rr1, cc1 = min(r + k + 1, shape[0]), min(c + k + 1, shape[1])
    out[rr0:rr1, cc0:cc1] = ker[rr0 - r + k:rr1 - r + k, cc0 - c + k:cc1 - c + k].astype(bool)
    return out


def _stamp_local(prep, pose, box) -> np.ndarray:
    """The disc stamp of ``pose`` inside ``box`` = (r0, r1, c0, c1), drawn on the box only."""
    r0, r1, c0, c1 = box
    grid = prep.grid
    sub = GridMap(np.zeros((r1 - r0, c1 - c0), np.int8), grid.resolution,
                  (grid.origin[0] + c0 * grid.resolution, grid.origin[1] + r0 * grid.resolution, 0.0))
    m = np.zeros((r1 - r0, c1 - c0), np.uint8)
    x, y = prep.to_world([pose])[0]
    stamp(m, sub, CoverageFootprint(radius=prep.problem.coverage_radius), x, y)
    return m


def boundary_poses(prep: PreparedArea, spacing_px: float) -> list:
    """Poses along the border of the useful reachable space (one (K, 2) (row, col) array
    per outline, outer outlines and holes alike), about ``spacing_px`` apart along the
    outline: wall-hugging passes that cover the strips lanes and grid cells leave at the
    walls (only where the outline is the reachable space's own border, not a cut)."""
    contours, _ = cv2.findContours(prep.useful.astype(np.uint8), cv2.RETR_LIST,
                                   cv2.CHAIN_APPROX_NONE)
    out = []
    for cnt in contours:
        pts = cnt.reshape(-1, 2)[:, ::-1]                   # (x, y) -> (row, col)
        if len(pts) < 2:
            out.append(pts.astype(int))
            continue
        step = np.hypot(*np.diff(np.vstack([pts, pts[:1]]), axis=0).T)
        arc = np.r_[0.0, np.cumsum(step)[:-1]]
        n = max(1, int(round(arc[-1] / spacing_px)))
        keep = np.searchsorted(arc, np.linspace(0.0, arc[-1], n, endpoint=False))
        out.append(pts[np.unique(keep)].astype(int))
    return out


def connect(prep: PreparedArea, rc_seq) -> tuple:
    """Insert via points (a simplified shortest path) wherever the straight segment between
    consecutive poses leaves the reachable space. Returns (sequence, number of detours)."""
    seq = np.reshape(np.asarray(rc_seq, int), (-1, 2))
    out, detours = [seq[0]] if len(seq) else [], 0
    # every segment at once (clearance discs first), then a shortest path for the cut ones
    free = segments_free(prep.reachable, seq[:-1], seq[1:], prep.clear_bound)
    for a, b, ok in zip(seq[:-1], seq[1:], free):
        if not ok:
            path = simplify_path(prep.reachable, shortest_path(prep, a, b))
            out.extend(path[1:-1])
            detours += 1
        out.append(b)
    return np.asarray(out, int).reshape(-1, 2), detours


def assign_yaw(xy, start_yaw: float = 0.0) -> np.ndarray:
    """Yaw of each pose = direction to the next pose (the last keeps the previous one's);
    a pose that coincides with the next inherits the previous yaw."""
    xy = np.asarray(xy, float).reshape(-1, 2)
    yaw = np.full(len(xy), float(start_yaw))
    if len(xy) < 2:
        return yaw
    d = np.diff(xy, axis=0)
    moving = np.hypot(d[:, 0], d[:, 1]) > 1e-9
    # each step takes the heading of the last moving step up to it (forward fill)
    last = np.maximum.accumulate(np.where(moving, np.arange(len(d)), -1))
    heading = np.arctan2(d[:, 1], d[:, 0])
    yaw[:-1] = np.where(last >= 0, heading[np.maximum(last, 0)], float(start_yaw))
    yaw[-1] = yaw[-2]
    return yaw


def timed_finish(prep: PreparedArea, step, seq, *args, **kwargs) -> tuple:
    """Run a finishing step ``step(prep, seq, ...) -> (sequence, added)`` and book its
    time, poses and straight-line length in ``prep.finish_cost`` (reported apart from the
    algorithm's own figures)."""
    t0 = time.perf_counter()
    out, added = step(prep, seq, *args, **kwargs)
    cost = prep.finish_cost
    cost["time_s"] += time.perf_counter() - t0
    cost["poses"] += int(added)
    cost["length_px"] = cost.get("length_px", 0.0) + _length(out) - _length(seq)
    return out, added


def _length(seq) -> float:
    seq = np.reshape(np.asarray(seq, float), (-1, 2))
    return float(np.hypot(*np.diff(seq, axis=0).T).sum()) if len(seq) > 1 else 0.0


def thin_poses(prep: PreparedArea, rc_seq, spacing_px: float) -> np.ndarray:
    """Drop poses closer than ``spacing_px`` to the last pose kept, where the straight
    segment from that pose to the next one is collision-free and the dropped pose alone
    covers less than ``fill_min_gain`` of a disc (the threshold below which fill_gaps adds
    no pose): sparser waypoints for the same coverage (param ``pose_spacing``, × r_c)."""
    seq = np.reshape(np.asarray(rc_seq, int), (-1, 2))
    if spacing_px <= 0 or len(seq) < 3:
        return seq
    ker = disc_kernel(prep.rc_px).astype(np.int32)
    k = ker.shape[0] // 2
    h, w = prep.coverable.shape
    pad = np.zeros((h + 2 * k, w + 2 * k), np.int32)   # how many poses cover each pixel
    for r, c in seq:
        pad[r:r + 2 * k + 1, c:c + 2 * k + 1] += ker
    need = np.pad(prep.coverable, k)
    min_gain = math.floor(prep.param("fill_min_gain", FILL_MIN_GAIN) * ker.sum())
    keep, last = [0], seq[0]
    for i in range(1, len(seq) - 1):
        r, c = seq[i]
        win = np.s_[r:r + 2 * k + 1, c:c + 2 * k + 1]
        close = math.hypot(*(seq[i] - last)) < spacing_px
        if close and segments_free(prep.reachable, [last], [seq[i + 1]], prep.clear_bound)[0]:
            alone = int(np.count_nonzero((pad[win] == 1) & (ker > 0) & need[win]))
            if alone < max(min_gain, 1):
                pad[win] -= ker
                continue
        keep.append(i)
        last = seq[i]
    keep.append(len(seq) - 1)
    return seq[keep]


def _slivers(prep: PreparedArea, seq) -> tuple:
    """What fill_gaps leaves below ``fill_goal``: pieces smaller than its least gain, which
    one pose may still cover several of; a lazy greedy set cover over the outline and
    inner candidates (walks.add_covering_poses) takes them, most pixels first."""
    from coverage_nav.planners import walks     # walks builds on this module
    return walks.add_covering_poses(prep, seq, prep.param("fill_goal", FILL_GOAL),
                                    prep.clear_bound, inner=True)


def _thin(prep, seq):
    thinned = thin_poses(prep, seq, float(prep.param("pose_spacing", POSE_SPACING)) * prep.rc_px)
    return thinned, len(thinned) - len(np.reshape(seq, (-1, 2)))


def finish_plan(prep: PreparedArea, rc_seq, algorithm: str, t0: float,
                diagnostics: dict | None = None) -> CoveragePlan:
    """Pose sequence (row, col) -> CoveragePlan: thin the waypoints (param
    ``pose_spacing``), fill coverage gaps (param ``finish`` = ``gaps`` and ``fill_gaps``),
    add via points (param ``connect``), set yaws, time the call from ``t0``
    (time.perf_counter() taken before ``prepare``). The finish's own cost (time, poses,
    straight-line length it adds) goes to the diagnostics as ``finish_*``."""
    diag = dict(diagnostics or {})
    seq = np.reshape(np.asarray(rc_seq, int), (-1, 2))
    diag["algorithm_poses"] = int(len(seq))
    seq, dropped = _thin(prep, seq)
    diag["thinned_poses"] = -int(dropped)
    if prep.finish == "gaps" and prep.param("fill_gaps", FILL_GAPS):
        seq, diag["gap_poses"] = timed_finish(prep, fill_gaps, seq)
        seq, diag["sliver_poses"] = timed_finish(prep, _slivers, seq)
    if prep.param("connect", CONNECT) and len(seq) > 1:
        seq, diag["detours"] = connect(prep, seq)
    seq = np.reshape(np.asarray(seq, int), (-1, 2))
    xy = prep.to_world(seq)
    poses = np.c_[xy, assign_yaw(xy, prep.start_yaw)] if len(xy) else np.zeros((0, 3))
    cost = prep.finish_cost
    diag.update(finish=prep.finish, finish_time_s=float(cost["time_s"]),
                finish_poses=int(cost["poses"]),
                finish_length_m=float(cost.get("length_px", 0.0) * prep.resolution))
    diag["warnings"] = list(prep.warnings)
    diag["start_used"] = [float(v) for v in prep.to_world([prep.start_rc])[0]]
    return CoveragePlan(poses=poses, algorithm=algorithm,
                        planning_time=time.perf_counter() - t0, diagnostics=diag)
