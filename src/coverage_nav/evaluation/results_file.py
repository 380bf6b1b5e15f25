"""Results files: the tables in docs/results/, each with what it was measured on.

Every tool that publishes figures (scripts/benchmark, mission_table, the bench_* tools) takes
``--results FILE.md`` and writes its table through :func:`write`, so that every file starts
with the same header: the tool, its command line, the UTC date, the git commit (and whether
tracked files had local changes), the machine (CPU model, cores, memory, OS, load) and the
settings of the run. No table in docs/results/ is typed by hand (docs/architecture.md §8).

    from coverage_nav.evaluation import results_file
    results_file.add_argument(parser)
    ...
    if args.results:
        results_file.write(args.results, "bench_sim", "Simulator speed",
                           {"sim seconds per profile": 30},
                           results_file.table(["profile", "rtf"], [["32x512", "29.2"]]))
"""
from __future__ import annotations

import datetime
import os
import platform
import shlex
import subprocess
import sys

MAX_CHANGED_LISTED = 5        # changed paths named in the header


def _repo_dir() -> str:
    """A folder inside the checkout (git finds the repository from there)."""
    from coverage_nav.paths import package_root      # honours $COVERAGE_NAV_ROOT
    return package_root()


def _git(cwd: str, *args: str) -> str:
    try:
        return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True,
                              timeout=5).stdout.rstrip()
    except (OSError, subprocess.SubprocessError):
        return ""


def git_commit(cwd: str | None = None) -> dict:
    """{"commit": full hash or None, "short", "dirty": tracked files changed, "changed": paths}."""
    cwd = cwd or _repo_dir()
    commit = _git(cwd, "rev-parse", "HEAD").strip() or None
    status = _git(cwd, "status", "--porcelain", "--untracked-files=no")
    changed = [ln[3:] for ln in status.splitlines() if len(ln) > 3]
    return {"commit": commit, "short": commit[:7] if commit else None, "dirty": bool(changed),
            "changed": changed}


def _first(path: str, key: str, sep: str = ":") -> str | None:
    try:
        with open(path, encoding="utf-8") as f:
            for ln in f:
                if ln.startswith(key):
                    return ln.split(sep, 1)[1].strip().strip('"')
    except OSError:
        pass
    return None


def machine() -> dict:
    """host, cpu (model), cpus, memory_gib, os, platform, python, load_avg (1, 5, 15 min)."""
    mem_kb = _first("/proc/meminfo", "MemTotal")
    return {"host": platform.node(), "cpu": _first("/proc/cpuinfo", "model name") or platform.processor(),
            "cpus": os.cpu_count(),
            "memory_gib": round(int(mem_kb.split()[0]) / 2 ** 20, 1) if mem_kb else None,
            "os": _first("/etc/os-release", "PRETTY_NAME", "=") or platform.system(),
            "platform": platform.platform(), "python": platform.python_version(),
            "load_avg": [round(v, 2) for v in os.getloadavg()]}


def command_line(argv: list | None = None) -> str:
    """The command as typed from the repository root (the script path made relative)."""
    argv = list(sys.argv if argv is None else argv)
    if argv:
        root = os.path.abspath(os.environ.get("COVERAGE_NAV_ROOT") or os.getcwd())
        script = os.path.abspath(argv[0])
        if script.startswith(root + os.sep):
            argv[0] = os.path.relpath(script, root)
    return " ".join(shlex.quote(a) for a in argv)


def run_json(cmd: list) -> tuple:
    """Runs a benchmark binary that prints one JSON object on its last line; its output is
    passed through. Returns (exit status, that object or None)."""
    import json
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
    sys.stdout.write(proc.stdout)
    sys.stdout.flush()
    lines = proc.stdout.strip().splitlines()
    try:
        return proc.returncode, json.loads(lines[-1]) if lines else None
    except ValueError:
        return proc.returncode, None


def add_argument(parser) -> None:
    """The shared ``--results FILE.md`` option."""
    parser.add_argument("--results", metavar="FILE.md",
                        help="also write the table, with command, commit, machine and settings, "
                             "to FILE.md (e.g. docs/results/...)")


def cell(value, fmt: str = "{}") -> str:
    """One table cell: '–' for a missing value."""
    return "–" if value is None else fmt.format(value)


def table(headers: list, rows: list) -> list:
    """A markdown table as lines."""
    return (["| " + " | ".join(str(h) for h in headers) + " |", "|" + "---|" * len(headers)]
            + ["| " + " | ".join(str(c) for c in row) + " |" for row in rows])


def header(tool: str, title: str, settings: dict, argv: list | None = None,
           started: datetime.datetime | None = None) -> list:
    """The lines every results file starts with."""
    git, mach = git_commit(), machine()
    when = (started or datetime.datetime.now(datetime.timezone.utc)).strftime("%Y-%m-%d %H:%M UTC")
    commit = git["short"] or "unknown (no git checkout)"
    if git["dirty"]:
        names = ", ".join(git["changed"][:MAX_CHANGED_LISTED])
        more = len(git["changed"]) - MAX_CHANGED_LISTED
        commit += f" with local changes ({names}{f', +{more} more' if more > 0 else ''})"
    load = ", ".join(f"{v:.1f}" for v in mach["load_avg"])
    lines = [f"# {title}", "",
             f"- tool: `scripts/{tool}`",
             f"- command: `{command_line(argv)}`",
             f"- date: {when}",
             f"- commit: {commit}",
             f"- machine: {mach['cpu']}, {mach['cpus']} cores, {mach['memory_gib']} GiB, {mach['os']} "
             f"(host {mach['host']}; load average {load} when written)"]
    if settings:
        text = {True: "yes", False: "no", None: "–"}
        lines.append("- settings: " + "; ".join(
            f"{k} {text[v] if isinstance(v, bool) or v is None else v}" for k, v in settings.items()))
    return lines + [""]


def write(path: str, tool: str, title: str, settings: dict, body, argv: list | None = None,
          notes: list | None = None, started: datetime.datetime | None = None) -> str:
    """Writes header + body (lines or one string) + notes to ``path``; returns the path."""
    body = body.splitlines() if isinstance(body, str) else list(body)
    lines = header(tool, title, settings, argv, started) + body
    if notes:
        lines += [""] + list(notes)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    print(f"{tool}: wrote {path}", file=sys.stderr)
    return path
