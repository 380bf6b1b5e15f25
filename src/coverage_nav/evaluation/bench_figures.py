"""The benchmark's figures: a qualitative grid of plans and one box plot per metric.

    preview_grid(dataset, out_dir, algorithms)  -> "preview.png"
        rows: the preview maps (plans kept under out_dir/plans/<map_id>/<alg>.json),
        columns: the algorithms; each panel the map, the poses in driving order and the
        straight segments between them (as the paper's fig:benchmark-preview).
    box_plots(rows, out_dir, algorithms)  -> ["box_<figure>.png", ...]
        one figure per metric of docs/architecture.md §8, one box per algorithm, over the ok rows.

Paths are returned relative to out_dir, as report.md links them.
"""
from __future__ import annotations

import json
import os

import numpy as np

from coverage_nav.evaluation.bench_report import COVERAGE_TARGET, TABLE
from coverage_nav.evaluation.metrics import FIGURES


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _read_plan(out_dir, map_id, algorithm):
    path = os.path.join(out_dir, "plans", map_id, f"{algorithm}.json")
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        return np.asarray(json.load(f)["poses"], float).reshape(-1, 3)


def _draw_map(ax, grid):
    img = np.where(grid.free_mask(), 1.0, 0.25)
    ax.imshow(img, cmap="gray", origin="lower", extent=grid.extent, vmin=0, vmax=1)
    ax.set_xticks([])
    ax.set_yticks([])


def _draw_plan(ax, poses):
    ax.plot(poses[:, 0], poses[:, 1], "--", color="tab:orange", lw=0.5)
    ax.scatter(poses[:, 0], poses[:, 1], c=np.arange(len(poses)), cmap="viridis", s=2, zorder=3)
    ax.plot(*poses[0, :2], "o", color="tab:green", ms=4, zorder=4)


def preview_grid(dataset, out_dir: str, algorithms, map_ids) -> str | None:
    """The qualitative grid (maps x algorithms); None when no plan was kept."""
    plans = {(m, a): _read_plan(out_dir, m, a) for m in map_ids for a in algorithms}
    if not any(p is not None for p in plans.values()):
        return None
    plt = _pyplot()
    fig, axes = plt.subplots(len(map_ids), len(algorithms), squeeze=False,
                             figsize=(2.2 * len(algorithms), 2.2 * len(map_ids)))
    for i, m in enumerate(map_ids):
        grid = dataset.grid(m)
        for j, a in enumerate(algorithms):
            ax = axes[i][j]
            _draw_map(ax, grid)
            poses = plans[(m, a)]
            if poses is not None and len(poses):
                _draw_plan(ax, poses)
            else:
                ax.text(0.5, 0.5, "no plan", ha="center", transform=ax.transAxes, color="red")
            if i == 0:
                ax.set_title(a.replace("_", " "), fontsize=8)
            if j == 0:
                ax.set_ylabel(m, fontsize=7)
    fig.tight_layout()
    path = "preview.png"
    fig.savefig(os.path.join(out_dir, path), dpi=110)
    plt.close(fig)
    return path


def box_plots(rows, out_dir: str, algorithms) -> list:
    """One box plot per metric over the ok rows; returns the PNG names written."""
    ok = [r for r in rows if r["status"] == "ok"]
    if not ok:
        return []
    plt = _pyplot()
    names = [a for a in algorithms if any(r["algorithm"] == a for r in ok)]
    paths = []
    for fig_name, title, _ in TABLE:
        if fig_name not in FIGURES:        # the coverage limit is a map's, not a plan's
            continue
        data = [[float(r[fig_name]) for r in ok if r["algorithm"] == a and r[fig_name] != ""]
                for a in names]
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.boxplot(data, labels=[a.replace("_", "\n") for a in names], showfliers=True,
                   flierprops={"markersize": 2})
        if fig_name == "coverage_free":
            ax.axhline(COVERAGE_TARGET, color="tab:red", lw=0.8, ls=":")
        if fig_name == "planning_time":
            ax.set_yscale("log")
        ax.set_ylabel(title)
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(axis="y", lw=0.3)
        fig.tight_layout()
        path = f"box_{fig_name}.png"
        fig.savefig(os.path.join(out_dir, path), dpi=100)
        plt.close(fig)
        paths.append(path)
    return paths
