"""A private roscore on a free port and processes that end with it (tests and tools).

Every process started here is killed (process group) when its owner closes, so a failing
test leaves nothing running. ROS_HOME points into a temporary folder (no log pile-up).
"""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import tempfile
import time

import psutil

from coverage_nav.paths import package_root

ROOT = package_root()   # nodes run from here (scripts/..., .venv): the package's folder


def _node_path() -> str:
    """PATH for nodes: the project's venv (Debian's Python plus what pip added), then
    /usr/bin, before anything else (another python3 may come first otherwise)."""
    venv = os.path.join(ROOT, ".venv", "bin")
    head = ([venv] if os.path.isdir(venv) else []) + ["/usr/bin", "/bin"]
    return ":".join(head + [os.environ.get("PATH", "")])


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _master_up(port: int) -> bool:
    with socket.socket() as s:
        s.settimeout(0.2)
        return s.connect_ex(("127.0.0.1", port)) == 0


class RosProcesses:
    """A roscore on a free port and the processes started against it."""

    def __init__(self, home: str | None = None):
        self.home = home or tempfile.mkdtemp(prefix="cn_roshome_")
        self.port = free_port()
        self.env = dict(os.environ)
        self.env.update(ROS_MASTER_URI=f"http://127.0.0.1:{self.port}", ROS_HOME=self.home,
                        ROS_IP="127.0.0.1", PYTHONUNBUFFERED="1",
                        PATH=_node_path())
        self.env.pop("ROS_HOSTNAME", None)
        self.procs = []
        self.core = self.spawn(["roscore", "-p", str(self.port)], "roscore")
        deadline = time.time() + 30
        while not _master_up(self.port):
            if time.time() > deadline or self.core.poll() is not None:
                self.close()
                raise RuntimeError("roscore did not start: " + self.log("roscore"))
            time.sleep(0.1)
        time.sleep(0.5)

    def spawn(self, cmd, name: str, extra_env: dict | None = None):
        env = dict(self.env, **(extra_env or {}))
        log = open(os.path.join(self.home, name + ".log"), "w")
        proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT,
                                start_new_session=True)
        proc.cn_name = name
        self.procs.append(proc)
        return proc

    def log(self, name: str) -> str:
        try:
            with open(os.path.join(self.home, name + ".log")) as f:
                return f.read()[-4000:]
        except OSError:
            return ""

    def stop(self, proc, timeout: float = 10.0) -> None:
        """SIGINT to the process group, SIGKILL after ``timeout``. roslaunch starts every
        node in a session of its own, so the nodes found under ``proc`` beforehand are
        killed too if they outlive it (a SIGKILLed roslaunch leaves its nodes running)."""
        if proc.poll() is not None:
            return
        try:
            nodes = psutil.Process(proc.pid).children(recursive=True)
        except psutil.Error:
            nodes = []
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(5)
        _, alive = psutil.wait_procs(nodes, timeout=5)
        for node in alive:
            try:
                node.kill()
            except psutil.Error:
                pass

    def close(self) -> None:
        for proc in reversed(self.procs):
            try:
                self.stop(proc)
            except ProcessLookupError:
                pass
