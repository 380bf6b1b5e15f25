"""Where scripts/evaluate's missions run: here, or on a dask.distributed cluster.

Both executors take ``run(jobs, settings, out, on_result, on_error=None)``: ``jobs`` are
``evaluate.Job``s, ``settings`` a ``MissionSettings``, ``out`` the evaluation's folder, and
``on_result(job, report)`` receives each finished mission's report.json (None when the run
left none) in the submitting process, once per job, as each ends; the caller appends the
row (``evaluate.run_grid``).

ProcessMissions: ``workers`` run_sim_mission children at once on this machine, each writing
its report into ``out/runs/<folder>/`` (evaluation/missions.py: each on its own roscore on
a free port, on loopback).

DaskMissions: the same missions as dask tasks (a scheduler address, or a LocalCluster of
``workers`` single-thread worker processes, on loopback; executors.dask_session). A task
carries what the mission reads, not paths of this machine (``PortableMission``): the world
file with its maps and images, the package's config/ files, the settings and the thread
variables the children would get here. The worker writes them into a temporary folder,
runs the mission there with a package overlay whose config/ is the carried one
(``package_overlay``) and sends back the report, the report folder's files (written into
``out/runs/<folder>/`` here, as the process executor leaves them) and the mission's log.
A lost task or a failed submission is reported through ``on_error`` and appends nothing: a
later run of the same grid runs it again. A world whose map YAML names its image by an
absolute path is carried with that path, which only the submitting machine has.
"""
from __future__ import annotations

import os
import socket
import tempfile
import threading
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass

from coverage_nav.evaluation.missions import mission_command, read_report, run_mission, world_path
from coverage_nav.paths import ENV_ROOT, PACKAGE, package_root

# dask's nanny sets these to 1 in every worker (distributed.nanny.pre-spawn-environ); a
# mission's nodes (torch in rl_controller, numpy) get the values of the submitting process
THREAD_VARS = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")
MAX_FILE_BYTES = 16 << 20        # a report folder's file larger than this is not sent back


@dataclass
class MissionSettings:
    rtf: float = 4.0
    timeout: float = 900.0         # s of wall time per mission
    give_way: str = "auto"
    safety: str | None = None      # "on"/"off": the safety limiter; None: run_sim_mission's default


# --- ProcessMissions -------------------------------------------------------------------
class ProcessMissions:
    """``workers`` missions at once on this machine (threads waiting on children);
    ``launch`` replaces missions.run_mission (tests)."""

    def __init__(self, workers: int = 1, launch=None):
        self.workers, self.launch = max(int(workers), 1), launch

    def run(self, jobs, settings: MissionSettings, out: str, on_result, on_error=None) -> None:
        lock = threading.Lock()

        def one(job):
            folder = os.path.join(out, "runs", job.folder)
            cmd = mission_command(job.world, job.algorithm, job.navigation, job.localization,
                                  settings.rtf, settings.timeout, folder, settings.give_way, seed=job.seed,
                                  safety=settings.safety)
            report = (self.launch or run_mission)(cmd, folder, os.path.join(out, "runs.log"), settings.timeout)
            with lock:
                on_result(job, report)

        with ThreadPoolExecutor(max_workers=self.workers) as pool:
            for fut in as_completed([pool.submit(one, j) for j in jobs]):
                fut.result()


# --- what a dask task carries ----------------------------------------------------------
@dataclass
class PortableMission:
    job: object                    # evaluate.Job (world: the name the rows use)
    world_rel: str                 # the world file, relative to the carried files' folder
    world_files: dict              # {relative path: bytes}: world file, maps, images
    config_files: dict             # {relative path: bytes}: the package's config/
    settings: MissionSettings
    thread_env: dict               # THREAD_VARS of the submitting process (None: unset)


def world_files(world: str) -> tuple:
    """(the world file's relative path, {relative path: bytes}) of a world (a name of maps/
    or a path) with the map files it names and their images, relative to their common
    folder, so that the world's relative references hold wherever they are written."""
    from coverage_nav.mapio import read_map_yaml
    from coverage_nav.world import load_world
    path = world_path(world)
    w = load_world(path)
    maps = {os.path.abspath(p) for p in (w.map_path, w.truth_map_path) if p}
    paths = {os.path.abspath(path)} | maps | {os.path.abspath(read_map_yaml(m)["image"]) for m in maps}
    base = os.path.commonpath([os.path.dirname(p) for p in paths])
    return os.path.relpath(path, base), {os.path.relpath(p, base): _read(p) for p in sorted(paths)}


def config_files(root: str | None = None) -> dict:
    """{path relative to config/: bytes} of every file under the package's config/."""
    folder = os.path.join(root or package_root(), "config")
    out = {}
    for d, dirs, files in os.walk(folder):
        dirs.sort()
        for name in sorted(files):
            p = os.path.join(d, name)
            out[os.path.relpath(p, folder)] = _read(p)
    return out


def _read(path: str) -> bytes:
    with open(path, "rb") as f:
        return f.read()


def write_files(folder: str, files: dict) -> None:
    """Writes {relative path: bytes} under ``folder``; a path leaving it is refused."""
    top = os.path.realpath(folder)
    for rel, data in files.items():
        path = os.path.realpath(os.path.join(top, rel))
        if os.path.commonpath([top, path]) != top:
            raise ValueError(f"carried file {rel!r} would be written outside {folder}")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(data)


def read_files(folder: str, limit: int = MAX_FILE_BYTES) -> tuple:
    """({relative path: bytes} of the files under ``folder`` up to ``limit`` bytes each,
    [relative paths of the larger ones])."""
    files, left_out = {}, []
    for d, _, names in os.walk(folder):
        for name in sorted(names):
            p = os.path.join(d, name)
            rel = os.path.relpath(p, folder)
            if os.path.islink(p) or not os.path.isfile(p):
                continue
            if os.path.getsize(p) > limit:
                left_out.append(rel)
            else:
                files[rel] = _read(p)
    return files, left_out


def package_overlay(folder: str, config: dict, environ=None, root: str | None = None) -> dict:
    """The environment variables that make a mission read ``config`` as the package's config/.

    ``folder``/ws is a catkin workspace of one package: src/coverage_nav holds a link to
    every entry of this machine's package root but config/, which is written from
    ``config``; lib/coverage_nav links to the built nodes (catkin's libexec folder of the
    package). With ROS_PACKAGE_PATH and CMAKE_PREFIX_PATH starting there (the workspaces
    that hold the package itself left out: roslaunch refuses a launch file found twice),
    ``$(find coverage_nav)`` in the launch files, roslaunch's node lookup and
    ``coverage_nav.paths`` ($COVERAGE_NAV_ROOT) all give the overlay."""
    environ = os.environ if environ is None else environ
    root = root or package_root()
    ws = os.path.join(folder, "ws")
    pkg = os.path.join(ws, "src", PACKAGE)
    os.makedirs(pkg)
    for name in sorted(os.listdir(root)):
        if name != "config":
            os.symlink(os.path.join(root, name), os.path.join(pkg, name))
    write_files(os.path.join(pkg, "config"), config)
    workspaces = [w for w in environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep) if w]
    libexec, others = _package_workspaces(workspaces)
    if libexec:
        os.makedirs(os.path.join(ws, "lib"))
        os.symlink(libexec, os.path.join(ws, "lib", PACKAGE))
    with open(os.path.join(ws, ".catkin"), "w", encoding="utf-8") as f:
        f.write(os.path.join(ws, "src"))           # the workspace's source space (catkin's marker)
    ros_paths = [p for p in environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    return {ENV_ROOT: pkg, "ROS_PACKAGE_PATH": os.pathsep.join([os.path.join(ws, "src")] + ros_paths),
            "CMAKE_PREFIX_PATH": os.pathsep.join([ws] + others)}


def _package_workspaces(workspaces) -> tuple:
    """(the package's libexec folder in the first workspace that has one, or None; the
    workspaces that do not hold the package)."""
    try:
        from catkin.find_in_workspaces import find_in_workspaces
    except ImportError:                            # no ROS here: nothing to find
        return None, list(workspaces)
    libexec, others = None, []
    for w in workspaces:
        found = find_in_workspaces(project=PACKAGE, _workspaces=[w])
        if not found:
            others.append(w)
        elif libexec is None:
            lib = find_in_workspaces(["libexec"], project=PACKAGE, _workspaces=[w])
            libexec = lib[0] if lib else None
    return libexec, others


def run_portable(spec: PortableMission, launch=None) -> dict:
    """A dask task: the carried files into a temporary folder, the mission there, and back
    {"report", "files" (the report folder's), "left_out", "log", "host"}. ``launch`` is
    missions.run_mission's stand-in (cmd, out, log_path, timeout, env=...) -> report."""
    launch = launch or run_mission
    job, s = spec.job, spec.settings
    with tempfile.TemporaryDirectory(prefix="cn_evaluate_") as tmp:
        write_files(os.path.join(tmp, "world"), spec.world_files)
        world = os.path.join(tmp, "world", spec.world_rel)
        env = dict(os.environ, **package_overlay(os.path.join(tmp, "package"), spec.config_files))
        for var, value in spec.thread_env.items():
            if value is None:
                env.pop(var, None)
            else:
                env[var] = value
        out, log = os.path.join(tmp, "out"), os.path.join(tmp, "mission.log")
        cmd = mission_command(world, job.algorithm, job.navigation, job.localization, s.rtf,
                              s.timeout, out, s.give_way, seed=job.seed, safety=s.safety)
        report = launch(cmd, out, log, s.timeout, env=env)
        files, left_out = read_files(out) if os.path.isdir(out) else ({}, [])
        text = ""
        if os.path.isfile(log):
            with open(log, encoding="utf-8", errors="replace") as f:
                text = f.read()
        return {"report": report, "files": files, "left_out": left_out, "log": text,
                "host": socket.gethostname()}


# --- DaskMissions ----------------------------------------------------------------------
class DaskMissions:
    """Missions as dask tasks: ``scheduler`` an address ("tcp://host:8786"), a Client, or
    None for a LocalCluster of ``workers`` single-thread processes (``processes=False``:
    threads, for tests); ``dashboard_address`` the LocalCluster's dashboard (default
    loopback); ``launch`` replaces missions.run_mission on the workers (tests)."""

    def __init__(self, scheduler=None, workers: int = 2, dashboard_address: str | None = None,
                 processes: bool = True, launch=None):
        self.scheduler, self.workers, self.processes = scheduler, workers, processes
        self.dashboard_address, self.launch = dashboard_address, launch

    def specs(self, jobs, settings: MissionSettings) -> list:
        config, worlds = config_files(), {}
        threads = {v: os.environ.get(v) for v in THREAD_VARS}
        out = []
        for job in jobs:
            if job.world not in worlds:
                worlds[job.world] = world_files(job.world)
            rel, files = worlds[job.world]
            out.append(PortableMission(job, rel, files, config, settings, threads))
        return out

    def run(self, jobs, settings: MissionSettings, out: str, on_result, on_error=None) -> None:
        from coverage_nav.evaluation.executors import dask_session, run_on_dask
        todo = []
        for job in jobs:               # a report left here by an earlier run counts, as in run_mission
            report = read_report(os.path.join(out, "runs", job.folder))
            if report is None:
                todo.append(job)
            else:
                on_result(job, report)
        if not todo:
            return

        def done(job, result):
            _keep(out, job, result)
            on_result(job, result["report"])

        def lost(job, exc):
            if on_error is None:
                raise exc
            on_error(job, f"dask: {exc!r}")

        # before the cluster starts: a LocalCluster's nanny sets THREAD_VARS in this process too
        tasks = [(s.job, (s, self.launch)) for s in self.specs(todo, settings)]
        with dask_session(self.scheduler, self.workers, self.processes, self.dashboard_address) as client:
            run_on_dask(client, run_portable, tasks, done, lost)


def _keep(out: str, job, result: dict) -> None:
    """A task's report folder into out/runs/<folder>/ and its log onto out/runs.log."""
    folder = os.path.join(out, "runs", job.folder)
    write_files(folder, result.get("files") or {})
    with open(os.path.join(out, "runs.log"), "a", encoding="utf-8") as log:
        log.write(f"\n### {job.folder} on {result.get('host')} (dask)\n{result.get('log', '')}")
        if result.get("left_out"):
            log.write(f"\n(not sent back, over {MAX_FILE_BYTES >> 20} MiB: {', '.join(result['left_out'])})\n")
