"""Issue 24: non-finite arguments of scripts/plan_coverage are refused with an error that
names the argument, and no JSON file ever holds NaN or Infinity. ``tool`` runs a script
as a user does (the other test_bad_input_* modules use it)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from coverage_nav.gridmap import GridMap
from coverage_nav.mapio import save_map

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
# no master: a tool that reaches ROS before its checks waits, or times out, instead
NO_MASTER = {"ROS_MASTER_URI": "http://127.0.0.1:1"}


def tool(name, args, cwd, timeout=60):
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src") + os.pathsep
               + os.environ.get("PYTHONPATH", ""), **NO_MASTER)
    return subprocess.run([sys.executable, os.path.join(ROOT, "scripts", name)] + args, cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=timeout)


@pytest.fixture
def map_yaml(tmp_path):
    data = np.zeros((60, 80), np.int8)
    data[[0, -1], :] = 100
    data[:, [0, -1]] = 100
    yml, _ = save_map(GridMap(data=data, resolution=0.05), str(tmp_path / "room"))
    return yml


@pytest.mark.parametrize("flag, value", [
    ("--start", "nan,1,0"), ("--start", "1,inf,0"), ("--start", "1,1,-inf"),
    ("--coverage-radius", "nan"), ("--robot-radius", "inf"), ("--coverage-radius", "-1"),
    ("--area", "0,0;nan,0;1,1"),
])
def test_plan_coverage_refuses_a_non_finite_argument_naming_it(tmp_path, map_yaml, flag, value):
    out = tmp_path / "out"
    proc = tool("plan_coverage", ["--map", map_yaml, "--algorithm", "grid_tsp", "--no-png",
                                  "--out", str(out), flag, value], tmp_path)
    assert proc.returncode == 2
    assert f"argument {flag}: must be" in proc.stderr
    assert "Traceback" not in proc.stderr and not out.exists()


def test_plan_json_is_strict_json(tmp_path, map_yaml):
    out = tmp_path / "out"
    proc = tool("plan_coverage", ["--map", map_yaml, "--start", "1,1,0", "--algorithm",
                                  "grid_tsp", "--no-png", "--out", str(out)], tmp_path)
    assert proc.returncode == 0, proc.stderr
    text = (out / "grid_tsp" / "plan.json").read_text()
    json.loads(text, parse_constant=lambda c: pytest.fail(f"plan.json holds {c}"))


def test_write_json_refuses_nan_before_it_opens_the_file(tmp_path):
    from coverage_nav import cli_checks
    path = tmp_path / "x.json"
    with pytest.raises(ValueError):
        cli_checks.write_json(str(path), {"poses": [[float("nan"), 0.0, 0.0]]})
    assert not path.exists()
