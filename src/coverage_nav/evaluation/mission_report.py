"""Mission figures and report files (docs/architecture.md §7, §8), without ROS: used by the coordinator
node at the end of a mission and by scripts/rescore_bag on a recorded one, so a live run
and its replay are scored by the same code.
"""
from __future__ import annotations

import json
import math
import os
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.path import Path as MplPath  # noqa: E402

from coverage_nav.coverage import CoverageFootprint, CoverageGrid  # noqa: E402
from coverage_nav.evaluation.metrics import path_length, rotation  # noqa: E402
from coverage_nav.geometry import rasterize_polygon  # noqa: E402
from coverage_nav.paths import package_root  # noqa: E402
from coverage_nav.planners import PlanningError, common  # noqa: E402
from coverage_nav.planners.base import CoverageProblem  # noqa: E402

ROOT = package_root()   # git asks here for the commit a report names


def swept_coverage(grid, area, trajectory, coverage_radius: float) -> CoverageGrid:
    """The coverage disc swept along ``trajectory`` (N x 3) over the area's free cells:
    the simulator's own recipe, so a rescored run matches its live figure."""
    mask = rasterize_polygon(grid, area) & grid.free_mask()
    cov = CoverageGrid(grid, mask, CoverageFootprint(radius=coverage_radius))
    for x, y, yaw in np.asarray(trajectory, float).reshape(-1, 3):
        cov.add_pose(x, y, yaw)
    return cov


def boundary_violation(area, trajectory, footprint) -> float:
    """m, the farthest any footprint corner got outside the area polygon along the
    trajectory (0 when it never left)."""
    traj = np.asarray(trajectory, float).reshape(-1, 3)
    if len(traj) == 0:
        return 0.0
    fp = np.asarray(footprint, float)
    c, s = np.cos(traj[:, 2])[:, None], np.sin(traj[:, 2])[:, None]
    xs = traj[:, :1] + c * fp[:, 0] - s * fp[:, 1]
    ys = traj[:, 1:2] + s * fp[:, 0] + c * fp[:, 1]
    pts = np.c_[xs.ravel(), ys.ravel()]
    outside = ~MplPath(np.asarray(area, float)).contains_points(pts)
    if not outside.any():
        return 0.0
    return float(_distance_to_ring(pts[outside], np.asarray(area, float)).max())


def _distance_to_ring(pts: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """Distance of each point to the closed polyline ``ring`` (vectorised over edges)."""
    a, b = ring, np.roll(ring, -1, axis=0)
    ab = b - a
    t = np.clip(((pts[:, None, :] - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0, 1)
    closest = a + t[..., None] * ab
    return np.sqrt(((pts[:, None, :] - closest) ** 2).sum(-1)).min(axis=1)


def physical_limit_min(grid, area, poses, start, robot_radius, coverage_radius,
                       max_vel_x: float, max_vel_theta: float) -> dict:
    """The least time the executed plans take (sim minutes): P_len / max_vel_x +
    θ_T / max_vel_theta over the plans' poses in driving order, from the start."""
    poses = np.asarray(poses, float).reshape(-1, 3)
    seq = np.vstack([np.asarray(start, float).reshape(1, 3), poses]) if len(poses) else np.zeros((0, 3))
    if len(seq) < 2:
        return {"path_length": 0.0, "rotation": 0.0, "physical_limit_min": 0.0}
    try:
        prep = common.prepare(CoverageProblem(grid=grid, area=np.asarray(area).tolist(),
                                              start=tuple(seq[0]), robot_radius=robot_radius,
                                              coverage_radius=coverage_radius))
        plen = path_length(prep, seq)
    except PlanningError:
        plen = float(np.hypot(*np.diff(seq[:, :2], axis=0).T).sum())
    rot = rotation(seq)
    return {"path_length": plen, "rotation": rot,
            "physical_limit_min": (plen / max_vel_x + rot / max_vel_theta) / 60.0}


def truth_grid(world):
    """The world as it really is: its truth map with the obstacles the map lacks burnt in
    as occupied cells (boxes as their rotated rectangles, cylinders as discs)."""
    import cv2

    from coverage_nav.gridmap import OCCUPIED
    from coverage_nav.sim.collision import box_corners
    grid = world.truth_map
    data = grid.data.copy()
    for obs in world.obstacles:
        if obs.type == "box":
            corners = box_corners(obs.x, obs.y, obs.yaw, obs.size[0], obs.size[1])
            cols, rows = grid.world_to_cell(corners[:, 0], corners[:, 1])
            cv2.fillPoly(data, [np.c_[cols, rows].astype(np.int32)], int(OCCUPIED))
        else:
            col, row = grid.world_to_cell(obs.x, obs.y)
            cv2.circle(data, (int(col), int(row)), int(math.ceil(obs.radius / grid.resolution)),
                       int(OCCUPIED), -1)
    return grid.like(data)


def reachable_coverage_percent(world, area, trajectory, robot_radius: float,
                               coverage_radius: float) -> float | None:
    """C_R over the area's coverable cells of the real world (docs/architecture.md §7: free cells that
    some collision-free placement of a robot of ``robot_radius`` reachable from the start
    covers): what issue 8 asks 95 % of around an unmapped obstacle. None when the area
    has no coverable cell."""
    traj = np.asarray(trajectory, float).reshape(-1, 3)
    if len(traj) == 0:
        return None
    grid = truth_grid(world)
    try:
        prep = common.prepare(CoverageProblem(grid=grid, area=np.asarray(area).tolist(),
                                              start=tuple(traj[0]), robot_radius=robot_radius,
                                              coverage_radius=coverage_radius))
    except PlanningError:
        return None
    coverable = prep.coverable
    if not coverable.any():
        return None
    covered = swept_coverage(grid, area, traj, coverage_radius).covered > 0
    return 100.0 * float((covered & coverable).sum()) / float(coverable.sum())


# Beside people and machines (issue 20): the simulator's /sim/people figures
# (coverage_nav.sim.people), and the safety_limiter's interventions from /safety/state.
PEOPLE_FIGURES = ("contacts_moving", "contacts_total", "min_distance_to_people_m", "time_stopped_for_people_s")
SAFETY_FIGURES = ("safety_stops", "safety_slowdowns", "safety_stop_time_s", "safety_slow_time_s")
# /safety/state's fields behind SAFETY_FIGURES: counts, then seconds a moving command was held
# at zero or slowed (what the limiter costs a mission, beside how often it acted)
SAFETY_FIELDS = (("stops", int), ("slowdowns", int), ("stop_time", float), ("slow_time", float))


def safety_counts(state) -> tuple | None:
    """(stops, slowdowns, stop_time, slow_time) so far of a /safety/state, a mapping (its
    JSON) or a message with those fields; each None where it lacks it or it is not a
    non-negative number; None when it has none of them."""
    get = state.get if isinstance(state, dict) else (lambda k: getattr(state, k, None))
    counts = []
    for key, kind in SAFETY_FIELDS:
        v = get(key)
        ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v >= 0
        counts.append(kind(v) if ok else None)
    return None if all(c is None for c in counts) else tuple(counts)


def people_and_safety(people: dict | None, safety: tuple | None, safety_start: tuple | None = None) -> dict:
    """The report's PEOPLE_FIGURES (from the last /sim/people; None without one) and
    SAFETY_FIGURES: the counts of the last /safety/state less those at the mission's start
    (a limiter restarted since: its own counts), None without a /safety/state."""
    out = {k: (people or {}).get(k) for k in PEOPLE_FIGURES}
    none = (None,) * len(SAFETY_FIGURES)
    now = safety or none
    start = safety_start or none
    for key, n, n0 in zip(SAFETY_FIGURES, now, start):
        out[key] = None if n is None else n - n0 if n0 is not None and n >= n0 else n
    return {key: None for key in SAFETY_FIGURES} | out


# On terrain worlds (the simulator's /sim/terrain): the steepest tilt, footprint crossings of
# drops >= 0.5 m, and the tip-over (None, or where and when) that fails the run.
TERRAIN_FIGURES = ("max_tilt_deg", "dropoff_crossings", "tipped_over")


def terrain_report(terrain: dict | None) -> dict:
    """The report's TERRAIN_FIGURES from the last /sim/terrain; None each without it."""
    return {k: (terrain or {}).get(k) for k in TERRAIN_FIGURES}


def git_commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True,
                              text=True, timeout=5).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def _background(ax, grid, area, title):
    img = np.where(grid.data < 0, 0.8, np.where(grid.data >= 65, 0.0, 1.0))
    ax.imshow(img, origin="lower", cmap="gray", vmin=0, vmax=1, extent=grid.extent,
              interpolation="nearest")
    ring = np.vstack([area, area[:1]])
    ax.plot(ring[:, 0], ring[:, 1], "b--", lw=1)
    pad = 1.0
    ax.set_xlim(ring[:, 0].min() - pad, ring[:, 0].max() + pad)
    ax.set_ylim(ring[:, 1].min() - pad, ring[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_title(title)


def _save_figures(folder, grid, area, plans, subareas, trajectory, coverages) -> None:
    fig, ax = plt.subplots(figsize=(7, 7), dpi=100)
    _background(ax, grid, area, f"plans ({len(plans)}) and trajectory")
    for sub in subareas:
        ring = np.vstack([sub, sub[:1]])
        ax.plot(ring[:, 0], ring[:, 1], ":", color="0.5", lw=0.8)
    colours = plt.cm.tab10(np.linspace(0, 1, 10))
    for k, plan in enumerate(plans):
        p = np.asarray(plan["poses"], float).reshape(-1, 3)
        if len(p):
            ax.plot(p[:, 0], p[:, 1], ".-", ms=3, lw=0.6, color=colours[k % 10],
                    label=f"sub-area {plan['subarea']} plan {plan['replan']}" if k < 10 else None)
    traj = np.asarray(trajectory, float).reshape(-1, 3)
    if len(traj):
        ax.plot(traj[:, 0], traj[:, 1], "g-", lw=1.0, label="trajectory")
    ax.legend(loc="upper right", fontsize=6)
    fig.savefig(os.path.join(folder, "plans.png"), bbox_inches="tight")
    plt.close(fig)
    for name, cov in coverages.items():
        fig, ax = plt.subplots(figsize=(7, 7), dpi=100)
        _background(ax, grid, area, f"{name} coverage {cov.percent():.1f} %")
        occ = cov.as_occupancy().astype(float)
        ax.imshow(np.ma.masked_where(occ < 0, occ), origin="lower", cmap="RdYlGn", vmin=0,
                  vmax=100, alpha=0.6, extent=grid.extent, interpolation="nearest")
        fig.savefig(os.path.join(folder, f"coverage_{name}.png"), bbox_inches="tight")
        plt.close(fig)


FIGURES = ("coverage_percent", "true_coverage_percent", "execution_time_min",
           "physical_limit_min", "collisions", "boundary_violation_max_m", "poses_reached",
           "poses_skipped", "replans") + PEOPLE_FIGURES + SAFETY_FIGURES


def markdown(report: dict) -> str:
    lines = [f"# Coverage mission: {report.get('algorithm', '')} on {report.get('world', '')}", "",
             f"status: **{report.get('status', '')}** {report.get('reason', '')}", "",
             "| figure | value |", "|---|---|"]
    for k in FIGURES + ("ratio_to_physical_limit", "path_length", "rotation",
                        "poses_skipped_covered", "poses_skipped_failed", "subarea_count"):
        v = report.get(k)
        if v is not None:
            lines.append(f"| {k} | {v:.3f} |" if isinstance(v, float) else f"| {k} | {v} |")
    lines += ["", "## Events", ""] + [f"- {t:8.1f} s  {e}" for t, e in report.get("events", [])]
    return "\n".join(lines) + "\n"


def write_report(folder: str, report: dict, grid, area, plans, subareas, trajectory,
                 coverages: dict) -> str:
    """report.json, report.md, plans.png and coverage_<name>.png into ``folder``."""
    os.makedirs(folder, exist_ok=True)
    report = dict(report, git_commit=report.get("git_commit") or git_commit())
    with open(os.path.join(folder, "report.json"), "w", encoding="utf-8") as f:
        json.dump(report, f, indent=1, default=_jsonable)
    with open(os.path.join(folder, "report.md"), "w", encoding="utf-8") as f:
        f.write(markdown(report))
    _save_figures(folder, grid, np.asarray(area, float), plans, subareas, trajectory, coverages)
    return folder


def _jsonable(v):
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    raise TypeError(f"not JSON-serialisable: {type(v)}")
