"""Planner benchmark: every map of a dataset x every algorithm -> one CSV row each.

    from coverage_nav.datasets import open_dataset
    from coverage_nav.evaluation.benchmark import Settings, run_benchmark
    run_benchmark(open_dataset("synthetic:60"), ["boustrophedon"], "results/b", Settings())

One job plans one (map, algorithm) pair and scores the plan with
``metrics.evaluate_plan`` (docs/architecture.md §7); its row carries the figure names of docs/architecture.md §8.
The problem is the same for every algorithm on a map: the whole free space is the
target (no area polygon), radii from ``Settings``, and the start is fixed by
``choose_start`` (the reachable cell nearest the free-space centroid).

Rows are appended to ``results.csv`` as they arrive (flushed), so an interrupted run
leaves a valid CSV that ``resume=True`` continues; a finished run rewrites it in
dataset x algorithm order, so a resumed run and an uninterrupted one give the same file
(timings aside). A job that raises, times out or kills its worker is a row with status
``error``, ``timeout`` or ``crash`` and its reason; a map that cannot be read or has no
room for the robot gives ``skipped`` rows. The executors live in ``executors``.
"""
from __future__ import annotations

import csv
import importlib
import json
import math
import os
import time
import traceback
from dataclasses import asdict, dataclass, field, replace

import numpy as np
from scipy import ndimage

from coverage_nav.datasets.houseexpo import LayoutError
from coverage_nav.evaluation import peak_memory
from coverage_nav.evaluation.metrics import FIGURES, check_plan, evaluate_plan
from coverage_nav.planners import ALGORITHMS, PlanningError, get_planner
from coverage_nav.planners import common
from coverage_nav.planners.base import CoverageProblem

ROBOT_RADIUS = 0.3        # m, as ipa_coverage_planning's evaluation
COVERAGE_RADIUS = 0.3     # m
TIMEOUT = 120.0           # s per plan
PREVIEW_MAPS = 3          # maps whose plans are kept for the qualitative figure
# coverage_limit: % of the free pixels that are coverable, the most coverage_free can be;
# cpu_time: CPU seconds of the whole job (plan and scoring), to tell a slow planner from a
# busy machine (wall time / CPU time > 1 when other processes share the cores);
# peak_rss_mb: the worker's peak resident set (MiB) while it planned (peak_memory)
# finish_time / finish_poses / finish_length: what our gap-filling finish spent and added
# (s, poses, straight-line m; planners' finish_* diagnostics), 0 for --finish none
EXTRA_FIGURES = ("coverage_limit", "cpu_time", "peak_rss_mb", "finish_time", "finish_poses",
                 "finish_length")
FINISH_SEP = "@"          # "grid_tsp@none": a planner run with param finish = none
COLUMNS = (("map_id", "algorithm", "status", "width", "height") + FIGURES + EXTRA_FIGURES
           + ("n_outside", "n_disconnected", "reason"))
STATUSES = ("ok", "error", "timeout", "crash", "skipped")
_CACHE_MAPS = 2           # problems kept per worker (jobs of a map run back to back)


@dataclass
class Settings:
    """What every plan of a run shares; stored in run.json and report.json."""
    robot_radius: float = ROBOT_RADIUS
    coverage_radius: float = COVERAGE_RADIUS
    timeout: float = TIMEOUT
    seed: int = 0
    preview_ids: list = field(default_factory=list)
    params: dict = field(default_factory=dict)      # CoverageProblem.params of every plan

    def problem_key(self) -> dict:
        """The settings that change results (a resumed run must match them)."""
        return {"robot_radius": self.robot_radius, "coverage_radius": self.coverage_radius,
                "seed": self.seed, "params": dict(sorted(self.params.items()))}


# --- one job ---------------------------------------------------------------------------

def finish_variants(algorithms: list, finishes: list | None) -> list:
    """``["grid_tsp"], ["none", "gaps"]`` -> ``["grid_tsp@none", "grid_tsp@gaps"]`` (one
    row per algorithm and finish); None: the names as given (the planners' default)."""
    if not finishes:
        return list(algorithms)
    return [f"{a}{FINISH_SEP}{f}" for a in algorithms for f in finishes]


def parse_finishes(text: str) -> list:
    """``"none,gaps"`` -> ``["none", "gaps"]``; ValueError naming --finish otherwise."""
    items = [t.strip() for t in text.split(",") if t.strip()]
    bad = [t for t in items if t not in common.FINISHES]
    if bad or not items or len(set(items)) != len(items):
        raise ValueError(f"--finish {text!r}: expected a comma list of distinct values from "
                         f"{', '.join(common.FINISHES)}")
    return items


def base_name(name: str) -> str:
    """The algorithm of a row name (``grid_tsp@none`` -> ``grid_tsp``)."""
    return name.split(FINISH_SEP)[0]


def resolve_planner(name: str):
    """A planner by registry name, or ``package.module:function`` for one of your own;
    ``NAME@none`` / ``NAME@gaps`` runs it with that ``finish`` parameter."""
    if FINISH_SEP in name:
        base, _, mode = name.partition(FINISH_SEP)
        if mode not in common.FINISHES:
            raise PlanningError(f"planner {name!r}: finish {mode!r} is not one of "
                                f"{', '.join(common.FINISHES)}")
        planner = resolve_planner(base)
        return lambda problem: planner(replace(problem, params={**problem.params, "finish": mode}))
    if ":" in name:
        module, _, func = name.partition(":")
        try:
            return getattr(importlib.import_module(module), func)
        except (ImportError, AttributeError) as exc:
            raise PlanningError(f"planner {name!r} cannot be loaded ({exc})") from None
    return get_planner(name)


def choose_start(prep: common.PreparedArea) -> tuple:
    """(row, col) of the start: in the largest 8-connected piece of the configuration
    space, the cell nearest the centroid of the free cells (ties: the lowest index).
    The largest piece, so that a stray nook near the centre does not strand the plan."""
    labels, n = ndimage.label(prep.cspace, structure=np.ones((3, 3)))
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    sizes[0] = 0
    rows, cols = np.nonzero(labels == int(np.argmax(sizes)))
    cy, cx = (float(v.mean()) for v in np.nonzero(prep.target))
    k = int(np.argmin((rows - cy) ** 2 + (cols - cx) ** 2))
    return int(rows[k]), int(cols[k])


def load_problem(dataset, map_id: str, settings: Settings):
    """(problem, prep) of a map; LayoutError / PlanningError when it cannot be planned."""
    grid = dataset.grid(map_id)
    probe = CoverageProblem(grid=grid, robot_radius=settings.robot_radius,
                            coverage_radius=settings.coverage_radius, seed=settings.seed,
                            params=dict(settings.params))
    # centroid start first: prepare() validates the map and builds the cspace
    free = grid.free_mask()
    cy, cx = (float(v.mean()) for v in np.nonzero(free)) if free.any() else (0.0, 0.0)
    probe.start = tuple(float(v) for v in grid.cell_to_world(cx, cy)) + (0.0,)
    prep = common.prepare(probe)
    rc = choose_start(prep)
    x, y = (float(v) for v in grid.cell_to_world(rc[1], rc[0]))
    problem = CoverageProblem(grid=grid, start=(x, y, 0.0), robot_radius=settings.robot_radius,
                              coverage_radius=settings.coverage_radius, seed=settings.seed,
                              params=dict(settings.params))
    if rc != prep.start_rc:        # another component: its own reachable and coverable masks
        prep = common.prepare(problem)
    return problem, prep


_problems: dict = {}


def _cached_problem(dataset, map_id, settings):
    key = (getattr(dataset, "spec", id(dataset)), map_id, json.dumps(settings.problem_key()))
    if key not in _problems:
        while len(_problems) >= _CACHE_MAPS:
            _problems.pop(next(iter(_problems)))
        try:
            _problems[key] = load_problem(dataset, map_id, settings)
        except (LayoutError, PlanningError, OSError) as exc:
            _problems[key] = exc
    return _problems[key]


def empty_row(map_id: str, algorithm: str, status: str, reason: str = "") -> dict:
    row = {c: "" for c in COLUMNS}
    row.update(map_id=map_id, algorithm=algorithm, status=status, reason=_one_line(reason))
    return row


def _one_line(text: str, limit: int = 300) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _call_planner(planner, problem, timeout):
    """(plan, seconds); ``timeout`` (s) set: the planner runs in a thread that is left
    behind when it overruns (for executors that cannot kill a worker, such as dask)."""
    t0 = time.perf_counter()
    if not timeout:
        return planner(problem), time.perf_counter() - t0
    import threading
    box = {}

    def target():
        try:
            box["plan"] = planner(problem)
        except BaseException as exc:   # noqa: BLE001 - handed to the caller's thread
            box["error"] = exc
    worker = threading.Thread(target=target, daemon=True)
    worker.start()
    worker.join(timeout)
    if worker.is_alive():
        raise TimeoutError(f"no plan after {timeout:g} s")
    if "error" in box:
        raise box["error"]
    return box["plan"], time.perf_counter() - t0


def run_job(dataset, map_id: str, algorithm: str, settings: Settings,
            thread_timeout: float | None = None) -> dict:
    """One (map, algorithm) job -> {"row": CSV row, "poses": list or None}.

    Never raises for a bad map or planner: those become the row's status and reason."""
    cpu0 = time.process_time()
    loaded = _cached_problem(dataset, map_id, settings)
    if isinstance(loaded, Exception):
        return {"row": empty_row(map_id, algorithm, "skipped", loaded), "poses": None}
    problem, prep = loaded
    row = empty_row(map_id, algorithm, "ok")
    row.update(width=problem.grid.width, height=problem.grid.height,
               coverage_limit=100.0 * prep.coverable.sum() / max(int(prep.target.sum()), 1))
    try:
        planner = resolve_planner(algorithm)
        peak_memory.reset_peak()
        plan, seconds = _call_planner(planner, problem, thread_timeout)
        row.update(peak_rss_mb=peak_memory.peak_mib())
        poses = np.asarray(plan.poses, float).reshape(-1, 3)
        row.update(evaluate_plan(problem, poses, seconds, prep=prep))
        row.update(_finish_cost(plan.diagnostics))
        checks = check_plan(problem, poses, prep=prep)
    except TimeoutError as exc:
        return {"row": dict(row, status="timeout", reason=str(exc)), "poses": None}
    except Exception as exc:       # noqa: BLE001 - any planner bug is a row, not a stop
        where = traceback.extract_tb(exc.__traceback__)[-1]
        reason = f"{type(exc).__name__}: {exc} ({os.path.basename(where.filename)}:{where.lineno})"
        return {"row": dict(row, status="error", reason=_one_line(reason)), "poses": None}
    row.update(n_outside=len(checks["outside"]), n_disconnected=len(checks["disconnected"]),
               cpu_time=time.process_time() - cpu0)
    keep = map_id in settings.preview_ids
    return {"row": row, "poses": np.round(poses, 4).tolist() if keep else None}


def _finish_cost(diag) -> dict:
    """The finish's time, poses and length from a plan's diagnostics ("" when absent)."""
    diag = diag if isinstance(diag, dict) else {}
    return {"finish_time": diag.get("finish_time_s", ""), "finish_poses": diag.get("finish_poses", ""),
            "finish_length": diag.get("finish_length_m", "")}


# --- results files -----------------------------------------------------------------------

def format_row(row: dict) -> dict:
    """Row values as CSV text: floats to 6 significant decimals, so reruns compare."""
    out = {}
    for c in COLUMNS:
        v = row.get(c, "")
        if isinstance(v, (float, np.floating)):
            v = "" if not math.isfinite(v) else f"{float(v):.6f}"
        out[c] = v
    return out


def read_rows(path: str) -> list:
    """The complete rows of a results.csv (a torn last line of a killed run is dropped)."""
    if not os.path.exists(path):
        return []
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    # a column that an older version did not write reads as empty
    return [dict({c: "" for c in COLUMNS}, **r) for r in rows
            if None not in r and None not in r.values() and r.get("status") in STATUSES]


def sort_rows(rows: list, map_ids: list, algorithms: list) -> list:
    mi = {m: i for i, m in enumerate(map_ids)}
    ai = {a: i for i, a in enumerate(algorithms)}
    return sorted(rows, key=lambda r: (mi.get(r["map_id"], math.inf), r["map_id"],
                                       ai.get(r["algorithm"], math.inf), r["algorithm"]))


def write_rows(path: str, rows: list):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(format_row(r) for r in rows)
    os.replace(tmp, path)


class RowAppender:
    """Appends rows to results.csv one by one, each flushed to disk."""

    def __init__(self, path: str):
        fresh = not os.path.exists(path) or os.path.getsize(path) == 0
        self._f = open(path, "a", newline="", encoding="utf-8")
        self._w = csv.DictWriter(self._f, fieldnames=COLUMNS)
        if fresh:
            self._w.writeheader()

    def add(self, row: dict):
        self._w.writerow(format_row(row))
        self._f.flush()

    def close(self):
        self._f.close()


RUN_FILES = ("run.json", "results.csv")     # a folder with either holds a run to resume


def _check_resume(out_dir: str, dataset, settings: Settings, resume: bool):
    """Write run.json; on resume, refuse a run whose dataset or problem settings differ."""
    path = os.path.join(out_dir, "run.json")
    now = {"dataset": getattr(dataset, "spec", None), **settings.problem_key()}
    if resume and not any(os.path.exists(os.path.join(out_dir, n)) for n in RUN_FILES):
        # a typo in --out must not silently start a fresh run of hours
        why = "holds no run (no run.json, results.csv)" if os.path.isdir(out_dir) else "does not exist"
        raise ValueError(f"--resume: {out_dir} {why}; give the folder of the run to continue")
    if resume and os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            before = json.load(f)
        changed = {k: (before.get(k), v) for k, v in now.items() if before.get(k) != v}
        if changed:
            raise ValueError(f"--resume: {out_dir} was run with other settings "
                             f"(before, now): {changed}")
    elif not resume:
        for name in ("results.csv", "report.json", "report.md"):
            if os.path.exists(os.path.join(out_dir, name)):
                os.remove(os.path.join(out_dir, name))
    with open(path, "w", encoding="utf-8") as f:
        json.dump(now, f, indent=1)


def _save_poses(out_dir: str, row: dict, poses):
    folder = os.path.join(out_dir, "plans", row["map_id"])
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, f"{row['algorithm']}.json"), "w", encoding="utf-8") as f:
        json.dump({"map_id": row["map_id"], "algorithm": row["algorithm"], "poses": poses}, f)


def run_benchmark(dataset, algorithms, out_dir: str, settings: Settings | None = None,
                  executor=None, resume: bool = False, progress=None) -> dict:
    """Run the missing jobs and return {"rows", "interrupted", "wall_time_s", "jobs"}.

    ``executor`` (default ``executors.ProcessPool(2)``) has ``run(jobs, on_result)``;
    ``progress`` an optional ``update(row)`` object. Ctrl-C stops the run with the rows
    so far on disk (``interrupted`` True, the CSV left in arrival order)."""
    from coverage_nav.evaluation.executors import ProcessPool
    settings = settings or Settings()
    executor = executor or ProcessPool(2, settings.timeout)
    algorithms = list(algorithms)
    map_ids = dataset.ids()
    if not settings.preview_ids:
        settings.preview_ids = map_ids[:PREVIEW_MAPS]
    if not resume:
        os.makedirs(out_dir, exist_ok=True)
    _check_resume(out_dir, dataset, settings, resume)
    csv_path = os.path.join(out_dir, "results.csv")
    done = read_rows(csv_path) if resume else []
    if resume:
        write_rows(csv_path, done)            # drop a torn line before appending
    have = {(r["map_id"], r["algorithm"]) for r in done}
    jobs = [(m, a) for m in map_ids for a in algorithms if (m, a) not in have]
    appender = RowAppender(csv_path)

    def on_result(result):
        appender.add(result["row"])
        if result.get("poses") is not None:
            _save_poses(out_dir, result["row"], result["poses"])
        if progress is not None:
            progress.update(result["row"])

    t0 = time.perf_counter()
    interrupted = False
    try:
        executor.run(dataset, jobs, settings, on_result)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        appender.close()
    rows = read_rows(csv_path)
    if not interrupted:
        rows = sort_rows(rows, map_ids, algorithms)
        write_rows(csv_path, rows)
    return {"rows": rows, "interrupted": interrupted, "jobs": len(jobs),
            "wall_time_s": time.perf_counter() - t0, "settings": asdict(settings)}


def parse_params(items) -> dict:
    """``["fill_goal=0.999", "keep_inside_area=false"]`` -> planner params (JSON values,
    else strings); ValueError for an item without ``=``."""
    out = {}
    for item in items or []:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ValueError(f"--param {item!r}: expected KEY=VALUE")
        try:
            out[key.strip()] = json.loads(text)
        except ValueError:
            out[key.strip()] = text
    return out


def default_algorithms(text: str) -> list:
    """``all`` or a comma list; unknown registry names raise PlanningError (listing them)."""
    names = list(ALGORITHMS) if text.strip() == "all" else [n.strip() for n in text.split(",") if n.strip()]
    for n in names:
        if ":" not in n and n not in ALGORITHMS:
            raise PlanningError(f"unknown algorithm {n!r}; choose from: all, {', '.join(ALGORITHMS)}"
                                f" (or package.module:function)")
    if not names:
        raise PlanningError("no algorithm given")
    return names
