"""One simulated mission as a child process (scripts/run_sim_mission), for the tools that run
many: mission_table (one run per cell) and evaluate (cells x seeds, with statistics).

Each run_sim_mission starts its own roscore on a free port on loopback, so several may run
side by side; each needs about two cores at rtf 4.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys

from coverage_nav.paths import package_root

ROOT = package_root()


def world_path(world: str) -> str:
    """A world name (maps/<name>.world.yaml) or a path, absolute."""
    return os.path.abspath(world) if world.endswith(".yaml") else os.path.join(ROOT, "maps", f"{world}.world.yaml")


def world_label(world: str) -> str:
    return os.path.basename(world).replace(".world.yaml", "")


def give_way_args(choice: str, world: str) -> list:
    """run_sim_mission's --give-way for one world (auto: on where people or machines walk)."""
    if choice != "auto":
        return ["--give-way", choice]
    from coverage_nav.world import load_world
    try:
        has_actors = bool(load_world(world_path(world)).actors)
    except Exception:                 # run_sim_mission names a bad world file itself
        return []
    return ["--give-way", "on"] if has_actors else []


def mission_command(world: str, algorithm: str, navigation: str, localization: str, rtf: float,
                    timeout: float, out: str, give_way: str = "auto", seed: int | None = None,
                    safety: str | None = None) -> list:
    """run_sim_mission's command line; ``safety`` "on"/"off" (None: run_sim_mission's default)."""
    cmd = [sys.executable, os.path.join(ROOT, "scripts", "run_sim_mission"), "--world", world,
           "--algorithm", algorithm, "--navigation", navigation, "--localization", localization,
           "--rtf", str(rtf), "--timeout", str(timeout), "--out", out, "--no-record",
           *give_way_args(give_way, world)]
    if safety is not None:
        cmd += ["--safety", safety]
    return cmd if seed is None else cmd + ["--seed", str(int(seed))]


def run_child(cmd, log, timeout: float, env: dict | None = None) -> None:
    """One run_sim_mission (in ``env``, default this process's). Ctrl-C is passed on to it
    as SIGINT and waited for (it cancels its mission and writes the report; subprocess.run
    would SIGKILL it and lose the report), then re-raised; a run past ``timeout`` gets
    SIGINT too."""
    child = subprocess.Popen(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT, env=env)
    try:
        child.wait(timeout)
    except (KeyboardInterrupt, subprocess.TimeoutExpired) as exc:
        child.send_signal(signal.SIGINT)
        try:
            child.wait(120)
        except subprocess.TimeoutExpired:
            child.kill()
            child.wait()
        if isinstance(exc, KeyboardInterrupt):
            raise


def read_report(out: str) -> dict | None:
    """The report.json a mission left in ``out``, or None."""
    report = os.path.join(out, "report.json")
    if not os.path.isfile(report):
        return None
    with open(report, encoding="utf-8") as f:
        return json.load(f)


def run_mission(cmd, out: str, log_path: str, timeout: float, env: dict | None = None) -> dict | None:
    """Runs ``cmd`` (a mission_command writing into ``out``; in ``env``, default this
    process's) unless ``out`` holds a report already; the report, or None when the run
    left none."""
    if not os.path.isfile(os.path.join(out, "report.json")):
        with open(log_path, "a", encoding="utf-8") as log:
            log.write(f"\n### {' '.join(cmd)}\n")
            log.flush()
            run_child(cmd, log, timeout + 300, env)
    return read_report(out)
