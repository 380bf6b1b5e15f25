"""The system evaluation (ROS-free core of scripts/evaluate): a grid of worlds x planners x
local planners x localization x seeds, one simulated mission per job, each finished one
appended to ``results.csv`` at once (a killed run resumes where it stopped, without
duplicates), then per cell the mean, standard deviation and 95 % confidence interval of
each figure (``statistics.summarize``) and, against a reference results.csv, whether each
figure moved by more than the run-to-run spread (``statistics.compare``).

  1. ``grid``               the jobs, in a fixed order
  2. ``ResultsCsv``         what is done (the key columns), and appending a finished job
  3. ``row_from_report``    a mission report's figures as one CSV row
  4. ``aggregate``          per cell, a Summary per figure
  5. ``compare_cells``      per cell, a Comparison per figure (B: these runs, A: the reference)
"""
from __future__ import annotations

import csv
import os
from dataclasses import dataclass

from coverage_nav.evaluation.missions import world_label
from coverage_nav.evaluation.statistics import compare, summarize

KEY = ("world", "algorithm", "navigation", "localization", "seed")
CELL = KEY[:-1]
# (report key, short name, format): the figures summarised, in the order of the tables.
FIGURES = (("true_coverage_percent", "C_R %", "{:.1f}"),
           ("true_coverage_reachable_percent", "C_R reachable %", "{:.1f}"),
           ("execution_time_min", "T_exec (sim min)", "{:.2f}"),
           ("ratio_to_physical_limit", "T_exec / limit", "{:.2f}"),
           ("collisions", "collisions", "{:.2f}"),
           ("contacts_moving", "contacts moving", "{:.2f}"),
           ("boundary_violation_max_m", "max outside (m)", "{:.3f}"),
           ("min_distance_to_people_m", "min to people (m)", "{:.2f}"),
           ("wall_time_total_s", "wall (s)", "{:.0f}"))
COLUMNS = KEY + ("mission_state", "git_commit") + tuple(k for k, _, _ in FIGURES)


@dataclass(frozen=True)
class Job:
    world: str
    algorithm: str
    navigation: str
    localization: str
    seed: int

    @property
    def key(self) -> tuple:
        return (self.world, self.algorithm, self.navigation, self.localization, str(self.seed))

    @property
    def folder(self) -> str:
        """The job's report folder, under the evaluation's runs/."""
        return f"{world_label(self.world)}-{self.algorithm}-{self.navigation}-{self.localization}-s{self.seed}"


def grid(worlds, algorithms, navigations, localizations, seeds: int, first_seed: int = 0) -> list:
    """1: every combination, seed innermost, so that an interrupted grid has whole cells."""
    if seeds < 1:
        raise ValueError(f"seeds: {seeds} must be at least 1")
    return [Job(w, a, n, loc, s) for w in worlds for a in algorithms for n in navigations
            for loc in localizations for s in range(first_seed, first_seed + seeds)]


class ResultsCsv:
    """2: results.csv, one row per finished mission, written and flushed as each ends."""

    def __init__(self, path: str):
        self.path = path
        self.rows = read_rows(path) if os.path.isfile(path) else []

    def done(self) -> set:
        return {tuple(str(r.get(k, "")) for k in KEY) for r in self.rows}

    def append(self, row: dict) -> None:
        new = not os.path.isfile(self.path) or os.path.getsize(self.path) == 0
        with open(self.path, "a", newline="", encoding="utf-8") as f:
            w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
            if new:
                w.writeheader()
            elif not _ends_with_newline(self.path):
                f.write("\r\n")                 # a line a kill cut off stays a line of its own
            w.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in COLUMNS})
            f.flush()
            os.fsync(f.fileno())
        self.rows.append({k: ("" if row.get(k) is None else str(row.get(k))) for k in COLUMNS})


def _ends_with_newline(path: str) -> bool:
    with open(path, "rb") as f:
        f.seek(-1, os.SEEK_END)
        return f.read(1) in (b"\n", b"\r")


def read_rows(path: str) -> list:
    """The rows of a results.csv; a last line cut off by a kill is dropped."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    missing = [k for k in KEY if rows and k not in rows[0]]
    if missing:
        raise ValueError(f"{path}: not a results.csv of scripts/evaluate (no column {', '.join(missing)})")
    return [r for r in rows if all(r.get(k) not in (None, "") for k in KEY)
            and None not in r.values()]


def row_from_report(job: Job, report: dict | None) -> dict:
    """3: the CSV row of a finished job (a run that left no report: its state says so)."""
    row = dict(zip(KEY, job.key))
    if report is None:
        return row | {"mission_state": "no report"}
    return row | {"mission_state": report.get("mission_state"), "git_commit": report.get("git_commit")} \
        | {k: report.get(k) for k, _, _ in FIGURES}


def _number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def cells(rows) -> dict:
    """Rows grouped by cell (the key without the seed), in first-seen order."""
    out = {}
    for r in rows:
        out.setdefault(tuple(r[k] for k in CELL), []).append(r)
    return out


def aggregate(rows) -> dict:
    """4: {cell: {figure: Summary}} over the cell's runs."""
    return {c: {k: summarize(_number(r.get(k)) for r in rs) for k, _, _ in FIGURES}
            for c, rs in cells(rows).items()}


def compare_cells(reference_rows, rows) -> dict:
    """5: {cell: {figure: Comparison}} for the cells both sets ran (B: ``rows``)."""
    ref = cells(reference_rows)
    return {c: {k: compare([_number(r.get(k)) for r in ref[c]], [_number(r.get(k)) for r in rs])
                for k, _, _ in FIGURES}
            for c, rs in cells(rows).items() if c in ref}


def summary_cell(s, fmt: str) -> str:
    """'mean ± half-width' (the 95 % interval), 'mean' for one run, '–' for none."""
    if s.mean is None:
        return "–"
    if s.ci95 is None:
        return fmt.format(s.mean)
    return f"{fmt.format(s.mean)} ± {fmt.format(s.half_width)}"


def summary_table(agg: dict) -> tuple:
    """(header, rows) of the per-cell table: runs, then each figure as mean ± ci95 half-width."""
    header = ["world", "algorithm", "navigation", "localization", "runs"] + [h for _, h, _ in FIGURES]
    body = []
    for c, figs in agg.items():
        runs = max(s.n for s in figs.values())
        body.append([world_label(c[0]), *c[1:], str(runs)]
                    + [summary_cell(figs[k], fmt) for k, _, fmt in FIGURES])
    return header, body


def comparison_table(comp: dict) -> tuple:
    """(header, rows): per cell and figure, B - A with its 95 % interval and the verdict."""
    header = ["world", "algorithm", "navigation", "localization", "figure", "runs A / B",
              "B - A", "95 % interval", "p (Welch)", "verdict"]
    body = []
    for c, figs in comp.items():
        for k, name, fmt in FIGURES:
            cmp = figs[k]
            if cmp.n_a == 0 and cmp.n_b == 0:
                continue
            interval = "–" if cmp.ci95 is None else f"[{fmt.format(cmp.ci95[0])}, {fmt.format(cmp.ci95[1])}]"
            body.append([world_label(c[0]), *c[1:], name,
                         f"{cmp.n_a} / {cmp.n_b}", "–" if cmp.difference is None else fmt.format(cmp.difference),
                         interval, "–" if cmp.p_value is None else f"{cmp.p_value:.3f}", cmp.verdict()])
    return header, body
