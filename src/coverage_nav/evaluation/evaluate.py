"""The system evaluation (ROS-free core of scripts/evaluate): a grid of worlds x planners x
local planners x localization x seeds, one simulated mission per job, each finished one
appended to ``results.csv`` at once (a killed run resumes where it stopped, without
duplicates), then per cell the mean, standard deviation and 95 % confidence interval of
each figure (``statistics.summarize``) and, against a reference results.csv, whether each
figure moved by more than the run-to-run spread (``statistics.compare``).

  1. ``grid``               the jobs, in a fixed order
  2. ``ResultsCsv``         what is done (the key columns), and appending a finished job
  3. ``row_from_report``    a mission report's figures as one CSV row
  4. ``run_grid``           the jobs not done yet on an executor (mission_jobs: processes here,
                            or dask), each row appended as its mission ends, in this process
  5. ``aggregate``          per cell, a Summary per figure
  6. ``compare_cells``      per cell, a Comparison per figure (B: these runs, A: the reference)
  7. ``box_plots``          one PNG per figure of BOX_FIGURES, one box per cell

``summary_table`` puts the paper's figures (paper_missions) under each cell that is the
same experiment as one of the paper's.
"""
from __future__ import annotations

import csv
import os
import time
from dataclasses import dataclass

from coverage_nav.evaluation.missions import world_label
from coverage_nav.evaluation.paper_missions import paper_cell
from coverage_nav.evaluation.statistics import compare, finite, summarize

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
# (report key, file): the box plots, written beside report.md.
BOX_FIGURES = (("true_coverage_percent", "box_c_r.png"), ("execution_time_min", "box_t_exec.png"),
               ("ratio_to_physical_limit", "box_ratio_to_limit.png"))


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


def run_grid(jobs, csv: ResultsCsv, executor, settings, out: str, progress=print) -> dict:
    """4: the jobs of ``jobs`` that ``csv`` does not hold yet, on ``executor`` (its
    ``run(jobs, settings, out, on_result, on_error)``); each finished one is appended to
    ``csv`` at once, in this process, and only once. {"jobs", "done_before", "ran", "errors"}."""
    done = csv.done()
    todo = [j for j in jobs if j.key not in done]
    counts = {"jobs": len(jobs), "done_before": len(jobs) - len(todo), "ran": 0, "errors": 0}
    t0 = time.time()

    def on_result(job, report):
        if job.key in done:                       # a job the executor gave back twice
            return
        row = row_from_report(job, report)
        csv.append(row)
        done.add(job.key)
        counts["ran"] += 1
        progress(f"[{counts['ran']}/{len(todo)}] {job.folder}: {row.get('mission_state')}, "
                 f"C_R {row.get('true_coverage_percent')}, T_exec {row.get('execution_time_min')} min "
                 f"({time.time() - t0:.0f} s so far)")

    def on_error(job, message):
        counts["errors"] += 1
        progress(f"{job.folder}: not run ({message}); the same command runs it again")

    if todo:
        executor.run(todo, settings, out, on_result, on_error)
    return counts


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
    """5: {cell: {figure: Summary}} over the cell's runs."""
    return {c: {k: summarize(_number(r.get(k)) for r in rs) for k, _, _ in FIGURES}
            for c, rs in cells(rows).items()}


def compare_cells(reference_rows, rows) -> dict:
    """6: {cell: {figure: Comparison}} for the cells both sets ran (B: ``rows``)."""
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


def cell_paper(cell) -> dict | None:
    """The paper's figures of the same experiment as ``cell``, or None (paper_missions)."""
    return paper_cell(world_label(cell[0]), *cell[1:])


def summary_table(agg: dict) -> tuple:
    """(header, rows) of the per-cell table: runs, then each figure as mean ± ci95 half-width;
    under a cell the paper has, a row "paper" with its figures (one run each)."""
    header = ["world", "algorithm", "navigation", "localization", "runs"] + [h for _, h, _ in FIGURES]
    body = []
    for c, figs in agg.items():
        runs = max(s.n for s in figs.values())
        body.append([world_label(c[0]), *c[1:], str(runs)]
                    + [summary_cell(figs[k], fmt) for k, _, fmt in FIGURES])
        paper = cell_paper(c)
        if paper:
            body.append(["", "", "", "", "paper"]
                        + [fmt.format(paper[k]) if k in paper else "" for k, _, fmt in FIGURES])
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


def _cell_label(cell) -> str:
    return f"{world_label(cell[0])}\n{cell[1]}\n{cell[2]} / {cell[3]}"


def box_plots(rows, out_dir: str) -> list:
    """7: [(figure's short name, file name)] of the PNGs written into ``out_dir``: per figure
    of BOX_FIGURES one box per cell over its runs, the runs as dots, the paper's value (where
    it has the cell) as a red cross. Headless (matplotlib's Agg)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups = cells(rows)
    if not groups:
        return []
    names = {k: name for k, name, _ in FIGURES}
    written = []
    for key, file in BOX_FIGURES:
        values = [list(finite(_number(r.get(key)) for r in rs)) for rs in groups.values()]
        fig, ax = plt.subplots(figsize=(max(4.0, 1.1 * len(groups) + 1.5), 4.2))
        ax.boxplot([v if v else [float("nan")] for v in values], widths=0.5, showfliers=False)
        for i, v in enumerate(values, 1):
            ax.plot([i + 0.08 * ((j % 5) - 2) / 2 for j in range(len(v))], v, ".", color="tab:blue", ms=4)
        paper_label = False
        for i, c in enumerate(groups, 1):
            p = cell_paper(c)
            if p and key in p:
                ax.plot(i, p[key], "x", color="tab:red", ms=8, mew=2,
                        label=None if paper_label else f"paper ({p['table']})")
                paper_label = True
        ax.set_xticks(range(1, len(groups) + 1))
        ax.set_xticklabels([_cell_label(c) for c in groups], fontsize=7)
        ax.set_ylabel(names[key])
        ax.set_title(f"{names[key]} per cell (runs: dots)")
        if paper_label:
            ax.legend(fontsize=7)
        ax.grid(axis="y", alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, file), dpi=100)
        plt.close(fig)
        written.append((names[key], file))
    return written
