"""Simulation and tests stay on loopback (issue 24): the roscore of coverage_nav.ros.processes
(roslaunch, rosmaster, rosout), a roslaunch that starts the simulator (sim.launch: the sim
and map_server, Python) and a C++ node, all started as the tests and the tools start them,
listen on 127.0.0.1 only, and advertise 127.0.0.1.

One known exception, asserted as such: roscpp's XML-RPC server (every C++ node's, rosout's
too) binds INADDR_ANY whatever ROS_IP says (xmlrpcpp's XmlRpcSocket::bind takes no address);
its TCPROS server does honour ROS_IP=127.*. Closing it needs a patched xmlrpcpp or an
LD_PRELOAD bind shim; test_roscpp_xmlrpc_is_on_all_interfaces turns red when it is gone."""
import os
import subprocess
from urllib.parse import urlparse

import psutil
import pytest

from coverage_nav.ros import processes
from rosutil import RosProcesses, wait_for
from sim_helpers import ROOT

rosgraph = pytest.importorskip("rosgraph")
import rosgraph.masterapi  # noqa: E402

CPP_NODE = "loopback_limiter"          # safety_limiter: a C++ node that needs only its params
PY_NODES = ("/sim", "/map_server")


def _load_params(ros) -> None:
    for f, ns in (("robot.yaml", "/robot"), ("safety_limiter.yaml", f"/{CPP_NODE}")):
        subprocess.run(["rosparam", "load", os.path.join(ROOT, "config", f), ns], env=ros.env, check=True)


def _node_uri(ros, name: str):
    try:
        return rosgraph.masterapi.Master("/cn_loopback_test", master_uri=ros.env["ROS_MASTER_URI"]).lookupNode(name)
    except (rosgraph.masterapi.Error, OSError):
        return None


@pytest.fixture(scope="module")
def stack():
    """A roscore as RosProcesses starts it, sim.launch through roslaunch and a C++ node:
    (the RosProcesses, {process name: psutil processes of that tree}, {node: XML-RPC URI})."""
    ros = RosProcesses()
    try:
        _load_params(ros)
        launch = ros.spawn(["roslaunch", "coverage_nav", "sim.launch", "world:=simple", "rtf:=1",
                            "fake_localization:=true"], "sim_launch")
        cpp = ros.spawn(["rosrun", "coverage_nav", "safety_limiter", f"__name:={CPP_NODE}"], CPP_NODE)
        nodes = ("/rosout", f"/{CPP_NODE}", *PY_NODES)
        assert wait_for(lambda: all(_node_uri(ros, n) for n in nodes), 90.0, 0.5), \
            ros.log("sim_launch") + ros.log(CPP_NODE)
        trees = {name: [psutil.Process(p.pid), *psutil.Process(p.pid).children(recursive=True)]
                 for name, p in (("roscore", ros.core), ("roslaunch", launch), ("c++ node", cpp))}
        yield ros, trees, {n: _node_uri(ros, n) for n in nodes}
    finally:
        ros.close()


def _listeners(trees) -> list:
    """(tree, process name, pid, address, port) of every listening TCP socket in ``trees``."""
    out = []
    for tree, procs in trees.items():
        for p in procs:
            try:
                conns = p.connections(kind="inet")
                name = p.name()
            except psutil.NoSuchProcess:
                continue
            out += [(tree, name, p.pid, c.laddr.ip, c.laddr.port) for c in conns
                    if c.status == psutil.CONN_LISTEN]
    return out


def _loopback(ip: str) -> bool:
    return ip.startswith("127.") or ip == "::1"


def _roscpp_xmlrpc_ports(uris) -> set:
    """The XML-RPC ports of the C++ nodes (rosout and ours): the one known exception."""
    return {urlparse(uris[n]).port for n in ("/rosout", f"/{CPP_NODE}")}


def test_the_processes_listen_where_we_look(stack):
    """The check below sees the sockets: the master's port, every node's XML-RPC port and a
    TCPROS port per node are among the listeners (else an empty list would pass it)."""
    ros, trees, uris = stack
    ports = {port for *_, port in _listeners(trees)}
    assert ros.port in ports
    assert {urlparse(u).port for u in uris.values()} <= ports
    assert len(ports) >= 1 + 2 * len(uris)


def test_nothing_but_roscpp_xmlrpc_listens_on_all_interfaces(stack):
    _, trees, uris = stack
    exempt = _roscpp_xmlrpc_ports(uris)
    open_ = [entry for entry in _listeners(trees) if not _loopback(entry[3]) and entry[4] not in exempt]
    assert not open_, f"listening beyond loopback: {open_}"


def test_roscpp_xmlrpc_is_on_all_interfaces(stack):
    """The known exception is still there (xmlrpcpp binds INADDR_ANY): when this fails,
    drop the exemption above."""
    _, trees, uris = stack
    exempt = _roscpp_xmlrpc_ports(uris)
    assert {entry[3] for entry in _listeners(trees) if entry[4] in exempt} == {"0.0.0.0"}


def test_every_node_advertises_loopback(stack):
    ros, _, uris = stack
    assert urlparse(ros.env["ROS_MASTER_URI"]).hostname == "127.0.0.1"
    assert {n: urlparse(u).hostname for n, u in uris.items()} == {n: "127.0.0.1" for n in uris}


# --- the environment the tools and the tests start processes with --------------------------

def test_tests_are_on_loopback_whatever_the_user_set(monkeypatch):
    monkeypatch.setenv("ROS_HOSTNAME", "robot.example")
    monkeypatch.setenv("ROS_IP", "10.1.2.3")
    assert processes.network_env(os.environ) == {"ROS_IP": "127.0.0.1"}


def test_a_tool_keeps_what_the_user_set_and_else_is_on_loopback():
    assert processes.network_env({"ROS_IP": "10.1.2.3"}, keep_user_choice=True) == {"ROS_IP": "10.1.2.3"}
    assert processes.network_env({"ROS_HOSTNAME": "robot.example"}, keep_user_choice=True) == \
        {"ROS_HOSTNAME": "robot.example"}
    assert processes.network_env({}, keep_user_choice=True) == {"ROS_IP": "127.0.0.1"}


def test_a_client_of_a_local_master_goes_on_loopback_and_of_a_remote_one_not():
    local = {"ROS_MASTER_URI": "http://localhost:11311"}
    processes.default_to_loopback(local)
    assert local["ROS_IP"] == "127.0.0.1" and "ROS_HOSTNAME" not in local
    remote = {"ROS_MASTER_URI": "http://robot.example:11311"}
    processes.default_to_loopback(remote)
    assert "ROS_IP" not in remote and "ROS_HOSTNAME" not in remote
    chosen = {"ROS_MASTER_URI": "http://127.0.0.1:11311", "ROS_IP": "10.1.2.3"}
    processes.default_to_loopback(chosen)
    assert chosen == {"ROS_MASTER_URI": "http://127.0.0.1:11311", "ROS_IP": "10.1.2.3"}


def test_export_to_replaces_the_users_network_variables():
    ros = RosProcesses.__new__(RosProcesses)      # only the env: no roscore needed
    ros.env = {"ROS_MASTER_URI": "http://127.0.0.1:1234", "ROS_HOME": "/tmp/x", "ROS_IP": "127.0.0.1"}
    environ = {"ROS_HOSTNAME": "robot.example", "ROS_IP": "10.1.2.3", "OTHER": "1"}
    ros.export_to(environ)
    assert environ == dict(ros.env, OTHER="1")
