"""The benchmark's summary: report.json and report.md (docs/architecture.md §8).

report.json = {"summary": {algorithm: {figure: {"mean", "std", "n"}}},
               "failures": {algorithm: count}, "status": {algorithm: {status: count}},
               "failed_maps": {algorithm: [[map_id, status, reason], ...]},
               "below_target": {algorithm: [map_id, ...]}, "paper": {...},
               "parameters", "dataset", "machine", "commit", "wall_time_s", ...}

Means and stds are over the rows with status ``ok`` (population std, as numpy's);
every other status counts as a failure. report.md puts each algorithm's row next to the
paper's published one (its Table tab:benchmark, HouseExpo maps, ipa's 0.3 m radii).
"""
from __future__ import annotations

import datetime
import json
import os

import numpy as np

from coverage_nav.evaluation.benchmark import EXTRA_FIGURES, FINISH_SEP, base_name
from coverage_nav.evaluation.metrics import FIGURES
from coverage_nav.evaluation.results_file import git_commit, machine  # noqa: F401 (report.json's git, machine)

COVERAGE_TARGET = 98.0        # % of free pixels, the target for every planner
MAX_LISTED = 100              # map ids listed per algorithm in report.json

# The paper's Table tab:benchmark: (mean, std) per figure.
PAPER = {
    "grid_tsp": {"coverage_free": (98.93, 1.29), "planning_time": (3.47, 3.82),
                 "path_length": (56.05, 35.47), "rotation": (68.01, 31.01),
                 "pose_separation": (1.30, 0.10)},
    "boustrophedon": {"coverage_free": (86.56, 5.57), "planning_time": (1.34, 0.73),
                      "path_length": (54.25, 35.24), "rotation": (29.89, 12.21),
                      "pose_separation": (0.19, 0.02)},
    "neural_network": {"coverage_free": (96.04, 2.65), "planning_time": (0.03, 0.03),
                       "path_length": (205.12, 174.65), "rotation": (57.94, 52.51),
                       "pose_separation": (1.46, 0.09)},
    "convex_sensor_placement": {"coverage_free": (98.93, 0.01), "planning_time": (3.37, 3.75),
                                "path_length": (61.80, 33.82), "rotation": (67.39, 30.82),
                                "pose_separation": (1.30, 0.07)},
    "energy_functional": {"coverage_free": (96.27, 2.54), "planning_time": (0.008, 0.004),
                          "path_length": (75.88, 49.12), "rotation": (38.51, 14.69),
                          "pose_separation": (1.45, 0.10)},
    "contour_lines": {"coverage_free": (62.72, 11.16), "planning_time": (0.06, 0.02),
                      "path_length": (69.35, 36.55), "rotation": (52.01, 19.12),
                      "pose_separation": (2.22, 0.85)},
}
TABLE = (("coverage_free", "C% free", 2), ("coverage_coverable", "C% coverable", 2),
         ("coverage_limit", "C% free limit", 2),
         ("planning_time", "T_c [s]", 3), ("cpu_time", "job CPU [s]", 3),
         ("peak_rss_mb", "peak RSS [MiB]", 0), ("path_length", "P_len [m]", 2),
         ("rotation", "θ_T [rad]", 2), ("pose_separation", "λ_path", 2), ("n_poses", "poses", 0),
         ("finish_time", "finish T [s]", 3), ("finish_poses", "finish poses", 0))


def _number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def summarize(rows: list, algorithms: list) -> dict:
    """summary, failures, status counts, failed and below-target maps per algorithm."""
    names = list(algorithms) + sorted({r["algorithm"] for r in rows} - set(algorithms))
    out = {"summary": {}, "failures": {}, "status": {}, "failed_maps": {}, "below_target": {}}
    for name in names:
        mine = [r for r in rows if r["algorithm"] == name]
        ok = [r for r in mine if r["status"] == "ok"]
        out["summary"][name] = {}
        for fig in FIGURES + EXTRA_FIGURES:
            vals = np.array([v for v in (_number(r[fig]) for r in ok) if v is not None])
            out["summary"][name][fig] = ({"mean": float(vals.mean()), "std": float(vals.std()),
                                          "n": int(len(vals))} if len(vals) else
                                         {"mean": None, "std": None, "n": 0})
        statuses = [r["status"] for r in mine]
        out["status"][name] = {s: statuses.count(s) for s in sorted(set(statuses))}
        failed = [r for r in mine if r["status"] != "ok"]
        out["failures"][name] = len(failed)
        out["failed_maps"][name] = [[r["map_id"], r["status"], r["reason"]] for r in failed][:MAX_LISTED]
        low = [r["map_id"] for r in ok if (_number(r["coverage_free"]) or 0.0) < COVERAGE_TARGET]
        out["below_target"][name] = {"count": len(low), "maps": low[:MAX_LISTED]}
    return out


def build_report(rows, algorithms, run: dict, dataset_spec: str, extra: dict) -> dict:
    report = summarize(rows, algorithms)
    cpu = sum(_number(r.get("cpu_time")) or 0.0 for r in rows)
    workers = max(int(extra.get("workers") or 1), 1)
    report["cpu_time_s"] = cpu
    # below 1: other processes had part of the cores (or the workers waited on IPC)
    wall = run["wall_time_s"]
    report["cpu_share"] = cpu / (workers * wall) if wall else None
    report.update(paper=PAPER, dataset=dataset_spec, n_maps=len({r["map_id"] for r in rows}),
                  n_rows=len(rows), parameters=run["settings"], wall_time_s=run["wall_time_s"],
                  jobs_run=run["jobs"], machine=machine(),
                  created=datetime.datetime.now().isoformat(timespec="seconds"), **extra)
    return report


def _seconds(value):
    return "unknown" if value is None else f"{value:.0f} s"


def _cell(stat, digits):
    if stat is None or stat.get("mean") is None:
        return "–"
    return f"{stat['mean']:.{digits}f} ± {stat['std']:.{digits}f}"


def _paper_cell(name, fig, digits):
    v = PAPER.get(name, {}).get(fig)
    return "" if v is None else _cell({"mean": v[0], "std": v[1]}, digits)


def finish_adds(summary: dict, base: str) -> dict:
    """{figure: mean with the gaps finish - mean without} for one algorithm (None where
    either mean is missing): what our finishing adds to the algorithm's own plan."""
    none, gaps = summary[f"{base}{FINISH_SEP}none"], summary[f"{base}{FINISH_SEP}gaps"]
    out = {}
    for fig, _, _ in TABLE:
        a, b = (none.get(fig) or {}).get("mean"), (gaps.get(fig) or {}).get("mean")
        out[fig] = None if a is None or b is None else b - a
    return out


def _finish_row(summary: dict, base: str) -> str:
    adds = finish_adds(summary, base)
    cells = ["–" if adds[f] is None else f"{adds[f]:+.{d}f}" for f, _, d in TABLE]
    return "| | finish adds (gaps − none) | " + " | ".join(cells) + " | |"


def markdown(report: dict, figures: list) -> str:
    """report.md: the table in the paper's layout, failures, setup, figures."""
    head = "| algorithm | | " + " | ".join(t for _, t, _ in TABLE) + " | failures |"
    lines = [f"# Coverage planner benchmark: {report['dataset']}", "",
             f"{report['n_maps']} maps, {report['n_rows']} plans, wall time "
             f"{_seconds(report['wall_time_s'])}"
             f"{'' if report.get('complete', True) else ' (incomplete run)'}; "
             "mean ± std over successful plans; "
             "the paper's row (HouseExpo, Table tab:benchmark) below each"
             + ("; NAME@none is the algorithm's own plan, NAME@gaps with our gap-filling "
                "finish, and the row between them what the finish adds"
                if any(FINISH_SEP in n for n in report["summary"]) else "") + ".", "",
             head, "|" + "---|" * (len(TABLE) + 3)]
    names = list(report["summary"])
    for i, name in enumerate(names):
        figs = report["summary"][name]
        cells = [_cell(figs.get(f), d) for f, _, d in TABLE]
        base, _, mode = name.partition(FINISH_SEP)
        label = f"ours, finish {mode}" if mode else "ours"
        lines.append(f"| {name} | {label} | " + " | ".join(cells)
                     + f" | {report['failures'][name]} |")
        last = i + 1 == len(names) or base_name(names[i + 1]) != base
        if last and f"{base}{FINISH_SEP}none" in names and f"{base}{FINISH_SEP}gaps" in names:
            lines.append(_finish_row(report["summary"], base))
        if last and base in PAPER:
            paper = [_paper_cell(base, f, d) for f, _, d in TABLE]
            lines.append("| | paper | " + " | ".join(paper) + " | |")
    lines += ["", f"## Failures and maps below {COVERAGE_TARGET:g} % (free)", ""]
    for name in report["summary"]:
        st = ", ".join(f"{k}: {v}" for k, v in report["status"][name].items())
        low = report["below_target"][name]
        lines.append(f"- **{name}**: {st}; {low['count']} plans below target"
                     + (f" (e.g. {', '.join(low['maps'][:5])})" if low["maps"] else ""))
        for m, status, reason in report["failed_maps"][name][:5]:
            lines.append(f"  - {m}: {status}: {reason}")
    p, mach, git = report["parameters"], report["machine"], report.get("git", {})
    lines += ["", "## Setup", "",
              f"- robot_radius {p['robot_radius']} m, coverage_radius {p['coverage_radius']} m, "
              f"timeout {p['timeout']} s per plan, whole free space, start: reachable cell "
              "nearest the free-space centroid",
              f"- executor: {report.get('executor')}, workers: {report.get('workers')}",
              f"- machine: {mach['host']}, {mach['cpus']} CPUs ({mach['cpu']}), "
              f"load average at the end {', '.join(f'{v:.1f}' for v in mach['load_avg'])}",
              f"- CPU time of the jobs run: {report['cpu_time_s']:.0f} s, "
              + (f"{100 * report['cpu_share']:.0f} % of workers x wall time"
               if report["cpu_share"] else "(wall time unknown)"),
              f"- commit: {git.get('commit')}{' (with local changes)' if git.get('dirty') else ''}",
              ""]
    if figures:
        lines += ["## Figures", ""] + [f"![{os.path.basename(f)}]({f})" for f in figures] + [""]
    return "\n".join(lines)


def write_report(out_dir: str, report: dict, figures: list):
    with open(os.path.join(out_dir, "report.json"), "w", encoding="utf-8") as f:
        json.dump(report, f, indent=1)
    with open(os.path.join(out_dir, "report.md"), "w", encoding="utf-8") as f:
        f.write(markdown(report, figures))
