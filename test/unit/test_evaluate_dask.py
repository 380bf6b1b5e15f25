"""scripts/evaluate's executors without ROS: a 2-job grid on a dask LocalCluster (threads)
with a fake mission in place of run_sim_mission, what a task carries, the box plots and the
paper's figures."""
import json
import os
import re
import threading

import pytest

from coverage_nav.evaluation import evaluate as ev
from coverage_nav.evaluation import paper_missions as paper
from coverage_nav.evaluation.mission_jobs import (DaskMissions, MissionSettings, ProcessMissions,
                                                  package_overlay, world_files, write_files)
from coverage_nav.paths import ENV_ROOT
from coverage_nav.world import load_world

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PAPER_TEX = "/work/shared/reference/000_95b8f9156c011502.txt"
CALLS, LOCK = [], threading.Lock()


def fake_mission(cmd, out, log_path, timeout, env=None):
    """run_mission's stand-in: checks what the mission would read, writes a report whose
    figures follow the seed."""
    world = cmd[cmd.index("--world") + 1]
    seed = int(cmd[cmd.index("--seed") + 1])
    if env is not None:                  # on a dask worker: the carried files, not ours
        assert not world.startswith(ROOT) and os.path.isfile(world)
        assert load_world(world).area.shape == (4, 2)         # its map and image came along
        with open(os.path.join(env[ENV_ROOT], "config", "robot.yaml")) as a, \
                open(os.path.join(ROOT, "config", "robot.yaml")) as b:
            assert a.read() == b.read()
    report = {"mission_state": "SUCCEEDED", "git_commit": "abc", "true_coverage_percent": 95.0 + seed,
              "execution_time_min": 6.0 + 0.5 * seed, "ratio_to_physical_limit": 1.5, "collisions": 0}
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "report.json"), "w") as f:
        json.dump(report, f)
    with open(log_path, "a") as log:
        log.write(f"fake mission seed {seed}\n")
    with LOCK:
        CALLS.append(seed)
    return report


def lost_mission(cmd, out, log_path, timeout, env=None):
    raise RuntimeError("worker lost")


def _grid():
    return ev.grid(["simple"], ["boustrophedon"], ["move_base"], ["amcl"], 2)


def _run(out, executor):
    csv = ev.ResultsCsv(str(out / "results.csv"))
    lines = []
    counts = ev.run_grid(_grid(), csv, executor, MissionSettings(rtf=4.0, timeout=60.0), str(out), lines.append)
    return counts, lines


@pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")
def test_dask_grid_appends_each_row_once_and_a_rerun_skips_them(tmp_path):
    pytest.importorskip("distributed")
    CALLS.clear()
    out = tmp_path / "dask"
    (out / "runs").mkdir(parents=True)
    dask = DaskMissions(None, workers=2, processes=False, launch=fake_mission)
    counts, lines = _run(out, dask)
    assert counts == {"jobs": 2, "done_before": 0, "ran": 2, "errors": 0}, lines
    rows = ev.read_rows(str(out / "results.csv"))
    assert sorted(r["seed"] for r in rows) == ["0", "1"]
    assert {r["seed"]: r["true_coverage_percent"] for r in rows} == {"0": "95.0", "1": "96.0"}
    for job in _grid():                  # the report folder came back as the process executor leaves it
        assert json.loads((out / "runs" / job.folder / "report.json").read_text())["mission_state"] == "SUCCEEDED"
    assert "fake mission seed 1" in (out / "runs.log").read_text()
    assert sorted(CALLS) == [0, 1]

    again, _ = _run(out, dask)           # resumed: nothing to run, nothing appended
    assert again == {"jobs": 2, "done_before": 2, "ran": 0, "errors": 0}
    assert len(ev.read_rows(str(out / "results.csv"))) == 2 and sorted(CALLS) == [0, 1]

    pool_out = tmp_path / "process"
    (pool_out / "runs").mkdir(parents=True)
    _run(pool_out, ProcessMissions(2, launch=fake_mission))
    key = lambda r: r["seed"]            # noqa: E731
    assert sorted(ev.read_rows(str(pool_out / "results.csv")), key=key) == sorted(rows, key=key)


@pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")
def test_a_lost_dask_task_appends_nothing_and_is_run_again(tmp_path):
    pytest.importorskip("distributed")
    (tmp_path / "runs").mkdir()
    counts, lines = _run(tmp_path, DaskMissions(None, workers=1, processes=False, launch=lost_mission))
    assert counts["ran"] == 0 and counts["errors"] == 2
    assert any("worker lost" in ln and "runs it again" in ln for ln in lines)
    assert ev.ResultsCsv(str(tmp_path / "results.csv")).done() == set()


def test_a_task_carries_the_world_with_its_maps_relative_to_each_other(tmp_path):
    rel, files = world_files(os.path.join(ROOT, "test", "worlds", "circuit_part.world.yaml"))
    assert rel == os.path.join("test", "worlds", "circuit_part.world.yaml")
    assert set(files) == {rel, os.path.join("maps", "circuit.yaml"), os.path.join("maps", "circuit.pgm")}
    write_files(str(tmp_path), files)
    assert load_world(str(tmp_path / rel)).map.data.shape == load_world(os.path.join(ROOT, rel)).map.data.shape
    with pytest.raises(ValueError, match="outside"):
        write_files(str(tmp_path / "w"), {"../escape.yaml": b""})


def test_the_overlay_package_reads_the_carried_config(tmp_path):
    env = package_overlay(str(tmp_path), {"robot.yaml": b"carried: 1\n", "navigation/dwa.yaml": b"x: 2\n"},
                          environ={"ROS_PACKAGE_PATH": "/elsewhere", "CMAKE_PREFIX_PATH": ""})
    pkg = env[ENV_ROOT]
    assert open(os.path.join(pkg, "config", "navigation", "dwa.yaml")).read() == "x: 2\n"
    assert not os.path.exists(os.path.join(pkg, "config", "sim.yaml"))      # only what was carried
    assert os.path.isfile(os.path.join(pkg, "launch", "coverage_sim.launch"))
    assert env["ROS_PACKAGE_PATH"].split(os.pathsep) == [os.path.dirname(pkg), "/elsewhere"]
    rospkg = pytest.importorskip("rospkg")
    assert rospkg.RosPack(env["ROS_PACKAGE_PATH"].split(os.pathsep)).get_path("coverage_nav") == pkg


def _rows():
    rows = []
    for cell, values in ((("simple", "boustrophedon", "move_base", "amcl"), (97.0, 98.0, 97.5)),
                         (("obstacle", "boustrophedon", "move_base", "amcl"), (93.0, 95.0, 94.0))):
        for seed, c_r in enumerate(values):
            report = {"mission_state": "SUCCEEDED", "true_coverage_percent": c_r,
                      "execution_time_min": 6.0 + seed, "ratio_to_physical_limit": 1.4 + 0.1 * seed}
            rows.append({k: str(v) for k, v in ev.row_from_report(ev.Job(*cell, seed), report).items()})
    return rows


def test_box_plots_are_written_one_png_per_figure(tmp_path):
    written = ev.box_plots(_rows(), str(tmp_path))
    assert [f for _, f in written] == ["box_c_r.png", "box_t_exec.png", "box_ratio_to_limit.png"]
    for _, f in written:
        assert (tmp_path / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert ev.box_plots([], str(tmp_path / "none")) == []


def test_the_paper_row_stands_under_the_matching_cell_only():
    header, body = ev.summary_table(ev.aggregate(_rows()))
    paper_rows = [r for r in body if r[4] == "paper"]
    assert len(paper_rows) == 1 and body[body.index(paper_rows[0]) - 1][:2] == ["simple", "boustrophedon"]
    assert paper_rows[0][header.index("C_R %")] == "84.9"
    assert paper_rows[0][header.index("T_exec (sim min)")] == "10.15"


def test_the_paper_data_is_what_the_paper_prints():
    simu = paper.TABLES["tab:cuadrado-simu"]["cells"]
    assert simu[("boustrophedon", "move_base")] == (84.86, 10.15)      # DWA column
    assert simu[("grid_tsp", "rl")] == (95.90, 5.24)
    assert simu[("contour_lines", "move_base")] == (92.42, 18.50)
    assert paper.TABLES["tab:pileta-amtc-circuit"]["cells"][("contour_lines", "rl")] == (85.45, 17.26)
    assert paper.paper_cell("simple", "grid_tsp", "rl", "amcl") == {
        "table": "tab:cuadrado-simu", "true_coverage_percent": 95.90, "execution_time_min": 5.24}
    # not the same experiment: ground-truth localization, a real-world table, no table
    assert paper.paper_cell("simple", "grid_tsp", "rl", "fake") is None
    assert paper.paper_cell("circuit", "grid_tsp", "rl", "amcl") is None
    assert paper.paper_cell("obstacle", "grid_tsp", "rl", "amcl") is None


@pytest.mark.skipif(not os.path.isfile(PAPER_TEX), reason="the paper's source is not on this machine")
def test_every_figure_of_the_paper_data_is_in_its_table():
    text = open(PAPER_TEX, encoding="utf-8").read()
    for label, table in paper.TABLES.items():
        start = text.index(f"\\label{{{label}}}")
        tex = text[start:text.index("\\end{tabular}", start)]
        for name, algorithm in paper.PLANNERS.items():
            line = next((ln for ln in tex.splitlines() if ln.strip().startswith(name)), None)
            printed = [float(v) for v in re.findall(r"\d+\.\d+", line or "")]
            ours = [v for nav in ("rl", "move_base") for v in table["cells"].get((algorithm, nav), ())]
            assert printed == ours, (label, name)
