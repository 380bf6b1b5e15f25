"""The simulator node ends within a few seconds of a SIGINT or a SIGTERM, wherever the signal
finds it (issue 24), and writes its report into ~report_dir once it was up.

It used to ignore both at times: rospy's signal handler ran the node's whole shutdown in the
main thread at the line the signal interrupted, and waited for ever on a rospy lock that
line held (the master proxy's during a master call at start-up, a connection's queue lock
during a publish); every later signal only re-entered that shutdown. The moments:
  importing   right after the start, before the node is a node (Python's default handling);
  start-up    in a master call: the master is stopped (SIGSTOP) once the node registered,
              so the node's next call blocks, the signal comes, the master resumes;
  running     at full speed (rtf 0) with subscribers on its topics, publishing all the time.
The processes end with the tests (the fixtures)."""
import json
import os
import signal
import subprocess
import time

import psutil
import pytest

from rosutil import RosProcesses, wait_for
from sim_helpers import ROOT

rospy = pytest.importorskip("rospy")
import rosgraph.masterapi  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import PointCloud2  # noqa: E402
from tf2_msgs.msg import TFMessage  # noqa: E402

EXIT_WITHIN = 8.0      # s from the signal to the exit, report included, on a loaded 2-core machine
REPORT = ("summary.json", "trajectory.csv", "coverage.png", "trajectory.png")
SIGNALS = {"SIGINT": signal.SIGINT, "SIGTERM": signal.SIGTERM}


def _load_robot(ros) -> None:
    subprocess.run(["rosparam", "load", os.path.join(ROOT, "config", "robot.yaml"), "/robot"],
                   env=ros.env, check=True)


@pytest.fixture(scope="module")
def own_master():
    """A roscore of this module's own, as the start-up case stops its rosmaster for a while
    (the running case needs the session's: this process's subscribers are on it)."""
    ros = RosProcesses()
    _load_robot(ros)
    yield ros
    ros.close()


def _spawn_sim(ros, name: str, report_dir) -> subprocess.Popen:
    env = {"PYTHONPATH": os.path.join(ROOT, "src") + os.pathsep + os.environ.get("PYTHONPATH", "")}
    return ros.spawn(["/usr/bin/python3", os.path.join(ROOT, "scripts", "sim"), f"__name:={name}",
                      "_world:=" + os.path.join(ROOT, "maps", "simple.world.yaml"), "_rtf:=0",
                      "_fake_localization:=true", f"_report_dir:={report_dir}"], name, env)


def _registered(ros, name: str) -> bool:
    try:
        rosgraph.masterapi.Master("/cn_shutdown_test", master_uri=ros.env["ROS_MASTER_URI"]).lookupNode(name)
        return True
    except (rosgraph.masterapi.Error, OSError):
        return False


def _rosmaster(ros) -> psutil.Process:
    return next(p for p in psutil.Process(ros.core.pid).children(recursive=True)
                if "rosmaster" in " ".join(p.cmdline()))


def _exit_time(proc, sig=None) -> float:
    """Seconds from ``sig`` (None: from now) to the exit of ``proc``; inf (and a SIGKILL)
    past twice the bound."""
    t0 = time.monotonic()
    if sig is not None:
        proc.send_signal(sig)
    try:
        proc.wait(2 * EXIT_WITHIN)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(5)
        return float("inf")
    return time.monotonic() - t0


def _assert_report(folder, log: str) -> None:
    missing = [n for n in REPORT if not os.path.isfile(os.path.join(folder, n))]
    assert not missing, f"report lacks {missing}\n{log}"
    with open(os.path.join(folder, "summary.json")) as f:
        assert json.load(f)["time"] >= 0.0


@pytest.mark.parametrize("sig", SIGNALS)
def test_the_sim_ends_when_signalled_while_importing(own_master, tmp_path, sig):
    proc = _spawn_sim(own_master, f"sim_import_{sig}", tmp_path / "report")
    time.sleep(0.3)
    took = _exit_time(proc, SIGNALS[sig])
    assert took <= EXIT_WITHIN, f"{sig}: still running after {took:.1f} s\n" + own_master.log(f"sim_import_{sig}")


@pytest.mark.parametrize("sig", SIGNALS)
def test_the_sim_ends_and_reports_when_signalled_in_a_master_call_at_start_up(own_master, tmp_path, sig):
    master = own_master
    name = f"sim_startup_{sig}"
    proc = _spawn_sim(master, name, tmp_path / "report")
    rosmaster = _rosmaster(master)
    assert wait_for(lambda: _registered(master, "/" + name), 60.0, 0.02), master.log(name)
    rosmaster.suspend()                # the node's next master call now blocks (a slow master)
    try:
        time.sleep(2.0)                # it makes dozens while it starts (params, registrations)
        proc.send_signal(SIGNALS[sig])
        time.sleep(0.5)
    finally:
        rosmaster.resume()
    took = _exit_time(proc)
    assert took <= EXIT_WITHIN, f"{sig}: still running {took:.1f} s after the master resumed\n" + master.log(name)
    _assert_report(tmp_path / "report", master.log(name))


@pytest.mark.parametrize("sig", SIGNALS)
def test_the_sim_ends_and_reports_when_signalled_while_running(ros, tmp_path, sig):
    master = ros
    name = f"sim_running_{sig}"
    _load_robot(master)
    counts = {}
    subs = [rospy.Subscriber(f"/{topic}", cls, lambda _m, t=topic: counts.__setitem__(t, counts.get(t, 0) + 1),
                             queue_size=5)
            for topic, cls in (("clock", Clock), ("odom", Odometry), ("tf", TFMessage),
                               ("ouster/points", PointCloud2))]
    try:
        proc = _spawn_sim(master, name, tmp_path / "report")
        assert wait_for(lambda: len(counts) == len(subs), 60.0), f"{counts}\n" + master.log(name)
        time.sleep(1.0)
        took = _exit_time(proc, SIGNALS[sig])
    finally:
        for s in subs:
            s.unregister()
    assert took <= EXIT_WITHIN, f"{sig}: still running after {took:.1f} s\n" + master.log(name)
    _assert_report(tmp_path / "report", master.log(name))
