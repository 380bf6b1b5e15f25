"""Ground-truth figures of a simulated run: coverage grid and trajectory as PNG (Agg),
the trajectory as CSV and the figures as JSON."""
from __future__ import annotations

import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from coverage_nav.geometry import se2_compose  # noqa: E402


def _map_background(ax, grid) -> None:
    img = np.where(grid.data < 0, 0.8, np.where(grid.data >= 65, 0.0, 1.0))
    ax.imshow(img, origin="lower", cmap="gray", vmin=0, vmax=1, extent=grid.extent,
              interpolation="nearest")


def _area_outline(ax, area) -> None:
    ring = np.vstack([area, area[:1]])
    ax.plot(ring[:, 0], ring[:, 1], "b--", lw=1, label="area")


def _figure(sim, title: str):
    fig, ax = plt.subplots(figsize=(7, 7), dpi=100)
    _map_background(ax, sim.world.map)
    _area_outline(ax, sim.world.area)
    for o in sim.world.obstacles:
        ax.plot(o.x, o.y, "rs", ms=6)
    ax.set_title(title)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    return fig, ax


def _odom_in_map(sim, traj: np.ndarray) -> np.ndarray:
    """Odometry poses drawn in the map, anchored where the robot started."""
    out = np.full((len(traj), 2), np.nan)
    for i, row in enumerate(traj):
        if np.isfinite(row[4]):
            out[i] = se2_compose(sim.world.start, row[4:7])[:2]
    return out


def _replace(path: str, write) -> None:
    """``write(tmp_path)``, then rename it over ``path``: a write cut short (a kill at
    shutdown) leaves the last complete file, never a truncated one."""
    root, ext = os.path.splitext(path)
    tmp = f"{root}.partial{ext}"
    write(tmp)
    os.replace(tmp, path)


def _save_data(sim, traj: np.ndarray, pct: float, paths: dict) -> None:
    def csv(tmp):
        np.savetxt(tmp, traj, delimiter=",", fmt="%.4f",
                   header="t,x,y,yaw,odom_x,odom_y,odom_yaw", comments="")

    def summary(tmp):
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump({"world": sim.world.path, "time": sim.time, "true_coverage_percent": pct,
                       "collisions": sim.collisions, "seed": sim.seed,
                       "collision_log": [list(c) for c in sim.collision_log],
                       "people": sim.people.figures(), **sim.terrain_figures(),
                       "actor_contacts": [list(c) for c in sim.people.contacts]}, f, indent=1)
    _replace(paths["trajectory.csv"], csv)
    _replace(paths["summary.json"], summary)


def save_report(sim, folder: str) -> dict:
    """Write trajectory.csv, summary.json, coverage.png, trajectory.png into ``folder``
    (the data first: the figures are slow); returns {file name: path}."""
    os.makedirs(folder, exist_ok=True)
    paths = {n: os.path.join(folder, n) for n in
             ("coverage.png", "trajectory.png", "trajectory.csv", "summary.json")}
    traj = np.array(sim.trajectory, dtype=float).reshape(-1, 7)
    pct = sim.coverage_percent()
    _save_data(sim, traj, pct, paths)

    fig, ax = _figure(sim, f"ground-truth coverage {pct:.1f} %")
    occ = sim.coverage.as_occupancy().astype(float)
    shown = np.ma.masked_where(occ < 0, occ)
    ax.imshow(shown, origin="lower", cmap="RdYlGn", vmin=0, vmax=100, alpha=0.6,
              extent=sim.world.map.extent, interpolation="nearest")
    _replace(paths["coverage.png"], lambda tmp: fig.savefig(tmp, bbox_inches="tight"))
    plt.close(fig)

    fig, ax = _figure(sim, f"trajectory: {sim.time:.1f} s, {sim.collisions} collisions")
    ax.plot(traj[:, 1], traj[:, 2], "g-", lw=1.2, label="ground truth")
    odom = _odom_in_map(sim, traj)
    ax.plot(odom[:, 0], odom[:, 1], "m:", lw=1, label="odometry")
    for _, x, y, _what in sim.collision_log:
        ax.plot(x, y, "rx", ms=8)
    ax.legend(loc="upper right", fontsize=8)
    _replace(paths["trajectory.png"], lambda tmp: fig.savefig(tmp, bbox_inches="tight"))
    plt.close(fig)
    return paths
