"""A private roscore on a free port and processes that end with it (tests and tools).

Every process started here is killed (process group) when its owner closes, so a failing
test leaves nothing running. ROS_HOME points into a temporary folder (no log pile-up).
The roscore and its nodes run on loopback (ROS_IP = 127.0.0.1, no ROS_HOSTNAME, see
``network_env``): a simulation or a test is not reachable from the network.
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
LOOPBACK = "127.0.0.1"
HOST_VARS = ("ROS_IP", "ROS_HOSTNAME")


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


def network_env(environ, keep_user_choice: bool = False) -> dict:
    """The network variables for a roscore and nodes of our own: ROS_IP 127.0.0.1 (and no
    ROS_HOSTNAME), unless ``keep_user_choice`` and ``environ`` sets either (then what it sets,
    as it sets it: a tool's user may want the simulation seen from another machine; tests
    never keep it).

    ROS_IP=127.* alone puts both client libraries on loopback: rospy, rosmaster and
    roslaunch bind 127.0.0.1 when the first set of ROS_HOSTNAME, ROS_IP is 127.* or
    localhost (rosgraph.network.get_bind_address), and roscpp's TCPROS server listens on
    loopback only when ROS_IP is 127.* (ros::Transport). ROS_HOSTNAME=127.0.0.1 as well was
    tried: the C++ move_base then got no TF from the Python simulator ("transform odom ->
    base_link is too old") and 8 navigation ROS tests failed."""
    if keep_user_choice and any(environ.get(v) for v in HOST_VARS):
        return {v: environ[v] for v in HOST_VARS if environ.get(v)}
    return {"ROS_IP": LOOPBACK}


def is_loopback_host(host: str | None) -> bool:
    return bool(host) and (host == "localhost" or host.startswith("127.") or host == "::1")


def default_to_loopback(environ) -> None:
    """A client of a master on this machine's loopback (ROS_MASTER_URI 127.*, localhost or
    unset) that the user gave no ROS_IP / ROS_HOSTNAME listens on loopback too; a client of
    a remote master (a robot) keeps rospy's default, which the robot can reach."""
    from urllib.parse import urlparse
    if any(environ.get(v) for v in HOST_VARS):
        return
    if is_loopback_host(urlparse(environ.get("ROS_MASTER_URI", "http://localhost:11311")).hostname):
        environ.update(network_env({}))


def _master_up(host: str, port: int) -> bool:
    try:
        socket.create_connection((host, port), timeout=0.2).close()
        return True
    except OSError:
        return False


class RosProcesses:
    """A roscore on a free port and the processes started against it, on loopback
    (``keep_user_network``: the ROS_IP / ROS_HOSTNAME the user set, if any; see network_env)."""

    def __init__(self, home: str | None = None, keep_user_network: bool = False):
        self.home = home or tempfile.mkdtemp(prefix="cn_roshome_")
        self.port = free_port()
        net = network_env(os.environ, keep_user_network)
        host = net.get("ROS_HOSTNAME") or net["ROS_IP"]
        self.env = {k: v for k, v in os.environ.items() if k not in HOST_VARS}
        self.env.update(net, ROS_MASTER_URI=f"http://{host}:{self.port}", ROS_HOME=self.home,
                        PYTHONUNBUFFERED="1", PATH=_node_path())
        self.procs = []
        self.core = self.spawn(["roscore", "-p", str(self.port)], "roscore")
        deadline = time.time() + 30
        while not _master_up(host, self.port):
            if time.time() > deadline or self.core.poll() is not None:
                self.close()
                raise RuntimeError("roscore did not start: " + self.log("roscore"))
            time.sleep(0.1)
        time.sleep(0.5)

    def export_to(self, environ) -> None:
        """Makes ``environ`` (os.environ of a tool that is itself a node of this master) the
        master's and the network's of the nodes, before rospy.init_node."""
        for var in HOST_VARS:
            environ.pop(var, None)
        environ.update({k: self.env[k] for k in ("ROS_MASTER_URI", "ROS_HOME", *HOST_VARS)
                        if k in self.env})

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
