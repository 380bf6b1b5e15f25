"""The benchmark runner: failures as rows, resume, dask = process pool, report and CLI.

Maps are small hand-made HouseExpo layouts (about 2 m across) so that real planners
take a fraction of a second; ``bench_fakes`` holds planners that raise, hang or die.
"""
import csv
import json
import os
import signal
import subprocess
import time

import numpy as np
import pytest

from coverage_nav.datasets import open_dataset
from coverage_nav.evaluation import bench_report
from coverage_nav.evaluation.benchmark import (COLUMNS, Settings, choose_start, load_problem,
                                               read_rows, run_benchmark)
from coverage_nav.evaluation.executors import DaskExecutor, ProcessPool
from coverage_nav.evaluation.metrics import FIGURES

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "scripts", "benchmark")
HELPERS = os.path.join(ROOT, "test", "helpers")   # bench_fakes, named on the command line


def _layout(map_id, w, h, verts=None):
    verts = verts or [[0, 0], [w, 0], [w, h], [0, h]]
    return {"id": map_id, "bbox": {"min": [0, 0], "max": [w, h]}, "verts": verts}


MAPS = {
    "a_room": _layout("a_room", 2.0, 1.6),
    "b_ell": _layout("b_ell", 2.2, 2.0, [[0, 0], [2.2, 0], [2.2, 1.0], [1.0, 1.0], [1.0, 2.0], [0, 2.0]]),
    # two 1 m rooms joined by a 0.8 m door in a 0.1 m wall
    "c_door": _layout("c_door", 2.1, 1.2, [[0, 0], [1.0, 0], [1.0, 0.2], [1.1, 0.2], [1.1, 0],
                                          [2.1, 0], [2.1, 1.2], [1.1, 1.2], [1.1, 1.0], [1.0, 1.0],
                                          [1.0, 1.2], [0, 1.2]]),
}


@pytest.fixture
def maps(tmp_path):
    folder = tmp_path / "maps"
    folder.mkdir()
    for m, layout in MAPS.items():
        (folder / f"{m}.json").write_text(json.dumps(layout))
    return folder


def _without_timing(rows):
    return [{k: v for k, v in r.items() if k not in ("planning_time", "cpu_time", "peak_rss_mb", "finish_time")} for r in rows]


def _csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_runner_records_errors_timeouts_crashes_and_bad_maps_and_goes_on(maps, tmp_path):
    (maps / "d_corrupt.json").write_text("{ broken")
    (maps / "e_tiny.json").write_text(json.dumps(_layout("e_tiny", 0.4, 0.4)))   # robot cannot fit
    ds = open_dataset(f"houseexpo:{maps}")
    algs = ["bench_fakes:raises", "bench_fakes:hangs", "bench_fakes:dies", "energy_functional",
            "no_such_module:plan"]
    # the timeout leaves room for a real plan on a busy machine
    run = run_benchmark(ds, algs, str(tmp_path / "out"), Settings(timeout=4.0),
                        ProcessPool(2, timeout=4.0))
    rows = {(r["map_id"], r["algorithm"]): r for r in run["rows"]}
    assert len(rows) == 5 * len(algs) and not run["interrupted"]
    for m in MAPS:
        assert rows[(m, "bench_fakes:raises")]["status"] == "error"
        assert "refuses this map" in rows[(m, "bench_fakes:raises")]["reason"]
        assert rows[(m, "bench_fakes:hangs")]["status"] == "timeout"
        assert rows[(m, "bench_fakes:dies")]["status"] == "crash"
        assert "exit code 3" in rows[(m, "bench_fakes:dies")]["reason"]
        assert rows[(m, "no_such_module:plan")]["status"] == "error"
        ok = rows[(m, "energy_functional")]
        assert ok["status"] == "ok" and float(ok["coverage_coverable"]) > 95.0, ok
        assert ok["n_outside"] == "0" and int(ok["width"]) > 200
    for a in algs:
        assert rows[("d_corrupt", a)]["status"] == "skipped"
        assert "not valid JSON" in rows[("d_corrupt", a)]["reason"]
        assert "no collision-free pose" in rows[("e_tiny", a)]["reason"]
    assert list(_csv(tmp_path / "out" / "results.csv")[0]) == list(COLUMNS)
    summary = bench_report.summarize(run["rows"], algs)
    assert summary["failures"]["energy_functional"] == 2
    assert summary["status"]["bench_fakes:hangs"] == {"skipped": 2, "timeout": 3}


class _StopAfter:
    """A progress object that presses Ctrl-C after ``n`` rows."""

    def __init__(self, n):
        self.n = n

    def update(self, row):
        self.n -= 1
        if self.n == 0:
            raise KeyboardInterrupt


def test_resume_after_interrupt_gives_the_same_csv_as_an_uninterrupted_run(maps, tmp_path):
    ds = open_dataset(f"houseexpo:{maps}")
    algs = ["energy_functional", "bench_fakes:lattice"]
    whole = run_benchmark(ds, algs, str(tmp_path / "whole"), Settings(), ProcessPool(2))
    part = tmp_path / "part"
    first = run_benchmark(ds, algs, str(part), Settings(), ProcessPool(2), progress=_StopAfter(2))
    assert first["interrupted"] and len(read_rows(str(part / "results.csv"))) == 2
    with open(part / "results.csv", "a") as f:
        f.write("c_door,energy_functional,o")              # a torn line from a killed run
    second = run_benchmark(ds, algs, str(part), Settings(), ProcessPool(2), resume=True)
    assert second["jobs"] == 4 and not second["interrupted"]
    assert _without_timing(_csv(part / "results.csv")) == _without_timing(_csv(tmp_path / "whole" / "results.csv"))
    assert len(whole["rows"]) == 6
    with pytest.raises(ValueError, match="other settings"):
        run_benchmark(ds, algs, str(part), Settings(robot_radius=0.25), ProcessPool(1), resume=True)


@pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")
def test_dask_local_cluster_gives_the_same_rows_as_the_process_pool(maps, tmp_path):
    ds = open_dataset(f"houseexpo:{maps}")
    algs = ["neural_network", "bench_fakes:lattice"]
    pool = run_benchmark(ds, algs, str(tmp_path / "pool"), Settings(), ProcessPool(2))
    dask = run_benchmark(ds, algs, str(tmp_path / "dask"), Settings(),
                         DaskExecutor(None, workers=2, timeout=60, processes=False))
    assert len(pool["rows"]) == 6
    assert _without_timing(dask["rows"]) == _without_timing(pool["rows"])


def test_start_is_the_reachable_cell_nearest_the_free_centroid(maps):
    ds = open_dataset(f"houseexpo:{maps}")
    problem, prep = load_problem(ds, "b_ell", Settings())
    rc = choose_start(prep)
    assert prep.reachable[rc] and prep.start_rc == rc
    rows, cols = np.nonzero(prep.cspace)
    cy, cx = (v.mean() for v in np.nonzero(prep.target))
    best = np.min((rows - cy) ** 2 + (cols - cx) ** 2)
    assert (rc[0] - cy) ** 2 + (rc[1] - cx) ** 2 == pytest.approx(best)
    assert load_problem(ds, "b_ell", Settings())[0].start == problem.start


def _script(args, cwd, **kw):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([os.path.join(ROOT, "src"), HELPERS]))
    return subprocess.Popen(["/usr/bin/python3", SCRIPT] + args, cwd=cwd, env=env, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kw)


def test_cli_ctrl_c_leaves_a_partial_csv_that_resume_completes_with_the_report(maps, tmp_path):
    out = tmp_path / "cli"
    args = ["--dataset", f"houseexpo:{maps}", "--algorithms", "bench_fakes:slow,neural_network",
            "--workers", "2", "--out", str(out)]
    proc = _script(args, tmp_path)
    deadline = time.time() + 60
    while len(read_rows(str(out / "results.csv"))) < 2 and time.time() < deadline:
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "--resume" in err
    partial = read_rows(str(out / "results.csv"))
    assert 2 <= len(partial) < 6
    proc = _script(args + ["--resume"], tmp_path)
    stdout, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    rows = _csv(out / "results.csv")
    assert [(r["map_id"], r["algorithm"]) for r in rows] == [
        (m, a) for m in sorted(MAPS) for a in ("bench_fakes:slow", "neural_network")]
    assert all(r["status"] == "ok" for r in rows)
    report = json.loads((out / "report.json").read_text())
    assert set(report["summary"]["neural_network"]) >= set(FIGURES)
    assert set(report["summary"]["neural_network"]["coverage_free"]) >= {"mean", "std"}
    assert report["failures"] == {"bench_fakes:slow": 0, "neural_network": 0}
    md = (out / "report.md").read_text()
    assert "96.04 ± 2.65" in md and "neural_network" in md      # the paper's row beside ours
    assert (out / "preview.png").stat().st_size > 5000
    assert (out / "box_coverage_free.png").exists() and "neural_network" in stdout
    proc = _script(args + ["--report-only", "--no-figures"], tmp_path)     # plans nothing
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    again = json.loads((out / "report.json").read_text())
    assert again["n_rows"] == 6 and again["wall_time_s"] is None and again["complete"]


def test_cli_refuses_an_unknown_algorithm_listing_the_names(tmp_path):
    proc = _script(["--dataset", "synthetic:1", "--algorithms", "spiral"], tmp_path)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2 and "boustrophedon" in err and "spiral" in err


def test_planner_params_parse_as_json_values_and_reach_the_problem(maps):
    from coverage_nav.evaluation.benchmark import parse_params
    params = parse_params(["fill_goal=0.999", "keep_inside_area=false", "name=abc"])
    assert params == {"fill_goal": 0.999, "keep_inside_area": False, "name": "abc"}
    with pytest.raises(ValueError, match="KEY=VALUE"):
        parse_params(["fill_goal"])
    ds = open_dataset(f"houseexpo:{maps}")
    problem, _ = load_problem(ds, "a_room", Settings(params={"fill_goal": 0.5}))
    assert problem.params == {"fill_goal": 0.5}
