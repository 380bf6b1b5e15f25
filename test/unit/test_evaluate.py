"""scripts/evaluate's core: statistics against hand-computed examples, the resumable
results.csv, per-cell aggregation and the A/B comparison."""
import json
import math
import os
import subprocess
import sys

import pytest

from coverage_nav.evaluation import evaluate as ev
from coverage_nav.evaluation.statistics import compare, summarize

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


# --- statistics ------------------------------------------------------------------------
def test_summary_of_five_runs_by_hand():
    # 96, 97, 98, 97, 97: mean 97, s = sqrt(2 / 4) = 0.7071, t(0.975, 4) = 2.7764,
    # half-width 2.7764 * 0.7071 / sqrt(5) = 0.8780.
    s = summarize([96, 97, 98, 97, 97])
    assert s.n == 5 and s.mean == pytest.approx(97.0)
    assert s.sd == pytest.approx(math.sqrt(0.5))
    assert s.ci95 == pytest.approx((97.0 - 0.8780, 97.0 + 0.8780), abs=1e-3)


def test_summary_skips_missing_figures_and_needs_two_runs_for_an_interval():
    s = summarize([None, 5.0, float("nan"), True])     # a bool is no figure either
    assert (s.n, s.mean, s.sd, s.ci95) == (1, 5.0, None, None)
    assert summarize([]).mean is None


def test_welch_by_hand():
    # A = 1, 2, 3 (mean 2, var 1); B = 4, 6, 8 (mean 6, var 4). se = sqrt(1/3 + 4/3) = 1.2910,
    # t = 3.0984, dof = (5/3)^2 / ((1/3)^2/2 + (4/3)^2/2) = 2.9412; p = 0.0543 (two-sided).
    c = compare([1, 2, 3], [4, 6, 8])
    assert c.difference == pytest.approx(4.0)
    assert c.p_value == pytest.approx(0.0543, abs=2e-3)
    assert c.ci95[0] < 0.0 < c.ci95[1]                 # p > 0.05: the interval holds zero
    assert not c.differs and c.verdict() == "within the spread"
    far = compare([1, 2, 3], [11, 12, 13])
    assert far.differs and far.verdict() == "higher" and far.ci95[0] > 0


def test_compare_with_too_few_runs_says_so():
    c = compare([1.0], [2.0, 3.0])
    assert c.ci95 is None and c.verdict() == "too few runs" and c.difference == pytest.approx(1.5)


# --- grid and results.csv --------------------------------------------------------------
def test_grid_has_every_combination_seed_innermost():
    jobs = ev.grid(["simple", "circuit"], ["boustrophedon"], ["move_base", "rl"], ["amcl"], 3)
    assert len(jobs) == 12
    assert [j.seed for j in jobs[:3]] == [0, 1, 2] and jobs[0].navigation == jobs[2].navigation
    with pytest.raises(ValueError, match="seeds"):
        ev.grid(["simple"], ["boustrophedon"], ["move_base"], ["amcl"], 0)


def _report(c_r, t):
    return {"mission_state": "SUCCEEDED", "git_commit": "abc", "true_coverage_percent": c_r,
            "execution_time_min": t, "collisions": 0}


def test_results_csv_resumes_without_duplicates_after_a_cut_line(tmp_path):
    path = str(tmp_path / "results.csv")
    jobs = ev.grid(["simple"], ["boustrophedon"], ["move_base"], ["amcl"], 3)
    csv = ev.ResultsCsv(path)
    csv.append(ev.row_from_report(jobs[0], _report(97.0, 5.0)))
    csv.append(ev.row_from_report(jobs[1], _report(98.0, 6.0)))
    with open(path, "a") as f:                          # a kill mid-write of the third row
        f.write("simple,boustrophedon,move_base,amcl,2,SUCC")
    again = ev.ResultsCsv(path)
    assert again.done() == {jobs[0].key, jobs[1].key}
    again.append(ev.row_from_report(jobs[2], _report(99.0, 7.0)))
    rows = ev.ResultsCsv(path).rows
    assert [r["seed"] for r in rows] == ["0", "1", "2"]
    assert ev.aggregate(rows)[("simple", "boustrophedon", "move_base", "amcl")][
        "true_coverage_percent"].mean == pytest.approx(98.0)


def test_a_csv_of_another_tool_is_refused_by_name(tmp_path):
    path = tmp_path / "results.csv"
    path.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="no column world"):
        ev.ResultsCsv(str(path))


def test_comparison_table_calls_a_clear_shift_and_not_noise():
    key = ("simple", "boustrophedon", "move_base", "amcl")
    job = [ev.Job(*key, s) for s in range(4)]
    a = [ev.row_from_report(j, _report(c, t)) for j, c, t in zip(job, (97.0, 97.2, 96.8, 97.1), (5, 7, 6, 5.5))]
    b = [ev.row_from_report(j, _report(c, t)) for j, c, t in zip(job, (98.9, 99.0, 99.1, 98.8), (6, 5, 7, 6.5))]
    to_text = lambda rows: [{k: str(v) for k, v in r.items()} for r in rows]   # noqa: E731 (as read back)
    comp = ev.compare_cells(to_text(a), to_text(b))
    assert comp[key]["true_coverage_percent"].verdict() == "higher"
    assert comp[key]["execution_time_min"].verdict() == "within the spread"
    header, body = ev.comparison_table(comp)
    assert any(r[4] == "C_R %" and r[-1] == "higher" for r in body)


# --- the script's input checks ---------------------------------------------------------
@pytest.mark.parametrize("args, says", [
    (["--seeds", "0"], "--seeds"), (["--algorithms", "zigzag"], "--algorithms"),
    (["--navigation", "teb"], "--navigation"), (["--worlds", "atlantis"], "atlantis"),
    (["--rtf", "nan"], "--rtf"), (["--compare", "/nowhere"], "--compare"),
    (["--scheduler", "tcp://127.0.0.1:8786"], "--scheduler needs --executor dask"),
    (["--executor", "dask", "--scheduler", "tcp://127.0.0.1:8786", "--dashboard-address", ":8787"],
     "--dashboard-address"), (["--executor", "ray"], "--executor"),
    (["--safety", "maybe"], "--safety")])
def test_evaluate_refuses_bad_arguments_before_running_anything(tmp_path, args, says):
    proc = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "evaluate"), "--out",
                           str(tmp_path / "out"), *args], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and says in proc.stderr, proc.stderr
    assert not (tmp_path / "out").exists()


def test_reports_of_an_existing_results_csv(tmp_path):
    # A grid whose missions are all in results.csv runs nothing and writes the reports.
    out = tmp_path / "out"
    out.mkdir()
    csv = ev.ResultsCsv(str(out / "results.csv"))
    for s, c_r in enumerate((97.0, 98.0)):
        csv.append(ev.row_from_report(ev.Job("simple", "boustrophedon", "move_base", "amcl", s), _report(c_r, 5.0)))
    proc = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "evaluate"), "--worlds", "simple",
                           "--seeds", "2", "--out", str(out), "--compare", str(out)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "2 done already, 0 to run" in proc.stdout
    doc = json.loads((out / "report.json").read_text())
    assert doc["cells"][0]["true_coverage_percent"]["mean"] == pytest.approx(97.5)
    assert doc["comparison"][0]["true_coverage_percent"]["verdict"] == "within the spread"
    md = (out / "report.md").read_text()
    assert "97.5 ± " in md
    # the paper's row (tab:cuadrado-simu, DWA) under the cell, and the box plots beside report.md
    assert "|  |  |  |  | paper | 84.9 |" in md and "tab:cuadrado-simu" in md
    assert doc["cells"][0]["paper"]["execution_time_min"] == pytest.approx(10.15)
    for png in ("box_c_r.png", "box_t_exec.png", "box_ratio_to_limit.png"):
        assert f"]({png})" in md and (out / png).stat().st_size > 1000


def test_mission_command_passes_the_safety_setting_only_when_given():
    from coverage_nav.evaluation.missions import mission_command
    base = mission_command("simple", "boustrophedon", "move_base", "amcl", 4.0, 60.0, "/tmp/x")
    assert "--safety" not in base
    on = mission_command("simple", "boustrophedon", "move_base", "amcl", 4.0, 60.0, "/tmp/x", safety="on")
    assert on[on.index("--safety") + 1] == "on"
