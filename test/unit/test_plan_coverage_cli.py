"""Smoke test of scripts/plan_coverage on a world file written here."""
import json
import os
import subprocess

import yaml

from coverage_nav.mapio import save_map
from planner_rooms import ROOMS

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "scripts", "plan_coverage")


def run(args, cwd):
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src"))
    return subprocess.run(["/usr/bin/python3", SCRIPT] + args, cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)


def write_world(tmp_path):
    save_map(ROOMS["pillar"](), str(tmp_path / "pillar"))
    world = {"map": "pillar.yaml", "robot": {"start": [0.6, 0.6, 0.0]},
             "area": [[0.0, 0.0], [5.0, 0.0], [5.0, 4.0], [0.0, 4.0]]}
    path = tmp_path / "pillar.world.yaml"
    path.write_text(yaml.safe_dump(world))
    return path


def test_plan_coverage_writes_plan_json_and_png(tmp_path):
    world = write_world(tmp_path)
    out = tmp_path / "out"
    proc = run(["--world", str(world), "--algorithm", "grid_tsp", "--out", str(out)], tmp_path)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads((out / "grid_tsp" / "plan.json").read_text())
    assert set(doc) >= {"algorithm", "poses", "metrics", "parameters"}
    assert doc["algorithm"] == "grid_tsp" and len(doc["poses"][0]) == 3
    assert doc["metrics"]["coverage_coverable"] >= 98.0
    assert doc["checks"] == {"outside": [], "disconnected": []}
    assert (out / "grid_tsp" / "plan.png").stat().st_size > 1000
    assert "coverage_coverable" in proc.stdout and "grid_tsp" in proc.stdout


def test_plan_coverage_area_and_start_override_the_world(tmp_path):
    world = write_world(tmp_path)
    out = tmp_path / "out"
    proc = run(["--map", str(tmp_path / "pillar.yaml"), "--area", "0.5,0.5;2,0.5;2,2;0.5,2",
                "--start", "1,1,0", "--algorithm", "boustrophedon", "--no-png", "--out", str(out)],
               tmp_path)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads((out / "boustrophedon" / "plan.json").read_text())
    assert doc["parameters"]["start"] == [1.0, 1.0, 0.0]
    assert max(p[0] for p in doc["poses"]) <= 2.0
    assert world.exists()


def test_plan_coverage_unknown_algorithm_fails_listing_the_names(tmp_path):
    world = write_world(tmp_path)
    proc = run(["--world", str(world), "--algorithm", "spiral", "--out", str(tmp_path / "o")], tmp_path)
    assert proc.returncode == 1
    assert "boustrophedon" in proc.stdout and "energy_functional" in proc.stdout


def test_plan_coverage_runs_under_usr_bin_python3_help():
    proc = subprocess.run(["/usr/bin/python3", SCRIPT, "--help"], capture_output=True, text=True,
                          timeout=60, env=dict(os.environ, PYTHONPATH=""))
    assert proc.returncode == 0 and "--coverage-radius" in proc.stdout
