"""Integration: the safety_limiter node (issue 20, part 1) on a private roscore, fed from the
test: a fake /odom (at rest) and /scan (a ring of walls 5 m away, plus returns the test places),
and commands on /cmd_vel/navigation and /cmd_vel/mission. Checked on /cmd_vel and
/safety/state (coverage_nav/SafetyState): clear commands pass through; a return in the stop
field gives zero, one in the slow field a scaled command; a stale scan and a blind (all-NaN)
scan give zero; the mux follows the higher-priority input while it is live and falls back
when it times out; non-finite commands are rejected. The node's parameters are loaded as a
launch file would: config/robot.yaml onto /robot, config/safety_limiter.yaml into its namespace.
"""
import math
import os
import subprocess
import threading
import time

import pytest
import yaml

rospy = pytest.importorskip("rospy")
from geometry_msgs.msg import Twist  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from sensor_msgs.msg import LaserScan  # noqa: E402

from coverage_nav.msg import SafetyState  # noqa: E402
from rosutil import wait_for  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CONFIG = yaml.safe_load(open(os.path.join(ROOT, "config", "safety_limiter.yaml")))
ROBOT = yaml.safe_load(open(os.path.join(ROOT, "config", "robot.yaml")))
NAME = "sl_test"
BEAMS = 360
FRONT = max(p[0] for p in ROBOT["footprint"])  # m, the footprint's front edge (0.40)


def stop_distance(v):
    """The stop field's length ahead of the footprint for a straight drive at v."""
    a = CONFIG["brake_decel"] or ROBOT["acc_lim_x"]
    return v * v / (2 * a) + CONFIG["latency"] * v + CONFIG["stop_margin"]


class Fake:
    """The robot's side of the node: /odom at 20 Hz (at rest), /scan at 10 Hz, and each input's
    command at 10 Hz while it is set; /cmd_vel and /safety/state as they arrive (wall time)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.scan_on, self.scan_nan, self.points = True, False, []
        self.cmds = {"navigation": None, "mission": None}
        self.last_scan_sent = None
        self.out, self.states = [], []
        self.scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=1)
        self.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=1)
        self.cmd_pubs = {n: rospy.Publisher(f"/cmd_vel/{n}", Twist, queue_size=1) for n in self.cmds}
        self.subs = [rospy.Subscriber("/cmd_vel", Twist, self._on_cmd, queue_size=50),
                     rospy.Subscriber("/safety/state", SafetyState, self._on_state, queue_size=50)]
        self.running = True
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def _on_cmd(self, msg):
        with self.lock:
            self.out.append((time.time(), msg.linear.x, msg.angular.z))

    def _on_state(self, msg):
        with self.lock:
            self.states.append(msg)

    def _scan(self):
        s = LaserScan()
        s.header.stamp, s.header.frame_id = rospy.Time.now(), "base_link"
        s.angle_min, s.angle_increment = -math.pi, 2 * math.pi / BEAMS
        s.angle_max = s.angle_min + (BEAMS - 1) * s.angle_increment
        s.range_min, s.range_max, s.scan_time = 0.3, 35.0, 0.1
        ranges = [float("nan")] * BEAMS if self.scan_nan else [5.0] * BEAMS
        for x, y in self.points:
            i = int(round((math.atan2(y, x) - s.angle_min) / s.angle_increment)) % BEAMS
            ranges[i] = math.hypot(x, y)
        s.ranges = ranges
        return s

    def _loop(self):
        k = 0
        while self.running and not rospy.is_shutdown():
            with self.lock:
                scan = self._scan() if self.scan_on and k % 2 == 0 else None
                cmds = dict(self.cmds)
            odom = Odometry()
            odom.header.stamp, odom.header.frame_id, odom.child_frame_id = rospy.Time.now(), "odom", "base_link"
            odom.pose.pose.orientation.w = 1.0
            self.odom_pub.publish(odom)
            if scan is not None:
                self.scan_pub.publish(scan)
                self.last_scan_sent = time.time()
            if k % 2 == 0:
                for name, cmd in cmds.items():
                    if cmd is not None:
                        t = Twist()
                        t.linear.x, t.angular.z = cmd
                        self.cmd_pubs[name].publish(t)
            k += 1
            time.sleep(0.05)

    def set(self, **kw):
        with self.lock:
            for key, value in kw.items():
                if key in self.cmds:
                    self.cmds[key] = value
                else:
                    setattr(self, key, value)

    def last(self):
        with self.lock:
            return self.out[-1] if self.out else None

    def state(self):
        with self.lock:
            return self.states[-1] if self.states else None

    def outputs_since(self, t):
        with self.lock:
            return [o for o in self.out if o[0] >= t]

    def close(self):
        self.running = False
        self.thread.join(2)
        for s in self.subs:
            s.unregister()
        for p in [self.scan_pub, self.odom_pub, *self.cmd_pubs.values()]:
            p.unregister()


def load_params(env, ns):
    for f, where in (("robot.yaml", "/robot"), ("safety_limiter.yaml", ns)):
        subprocess.run(["rosparam", "load", os.path.join(ROOT, "config", f), where], env=env, check=True)


@pytest.fixture(scope="module")
def limiter(ros_master, rospy_node):
    if rospy.has_param("/use_sim_time"):  # another test's simulator: this node runs on wall time
        rospy.delete_param("/use_sim_time")
    load_params(ros_master.env, f"/{NAME}")
    # Line-buffered stdout: the test reads the node's ROS_INFO lines while it runs.
    proc = ros_master.spawn(["rosrun", "coverage_nav", "safety_limiter", f"__name:={NAME}"], NAME,
                            extra_env={"ROSCONSOLE_STDOUT_LINE_BUFFERED": "1"})
    fake = Fake()
    try:
        assert wait_for(lambda: fake.state() is not None, 20.0), ros_master.log(NAME)
        yield fake, ros_master
    finally:
        fake.close()
        ros_master.stop(proc)
        ros_master.procs.remove(proc)


@pytest.fixture
def fake(limiter):
    """A clear world, no command, before and after each test."""
    f, _ = limiter
    f.set(scan_on=True, scan_nan=False, points=[], navigation=None, mission=None)
    assert wait_for(lambda: f.state() is not None and f.state().state == "no_input", 3.0), f.state()
    yield f
    f.set(scan_on=True, scan_nan=False, points=[], navigation=None, mission=None)


def near(out, v, w, tol=1e-6):
    return out is not None and abs(out[1] - v) <= tol and abs(out[2] - w) <= tol


def test_clear_commands_pass_through(fake):
    fake.set(navigation=(0.5, 0.1))
    assert wait_for(lambda: near(fake.last(), 0.5, 0.1), 3.0), (fake.last(), fake.state())
    s = fake.state()
    assert s.state == "clear" and s.active_input == "navigation" and s.active_field == "front_left", s
    assert s.scale == pytest.approx(1.0)
    assert s.nearest_range == pytest.approx(5.0, abs=1e-3)
    # The fixed rate: /cmd_vel comes at >= 20 Hz (timer) on top of the 10 Hz inputs.
    t0 = time.time()
    time.sleep(1.0)
    n = len(fake.outputs_since(t0))
    assert n >= 20, n


def test_a_return_in_the_stop_field_gives_zero_and_in_the_slow_field_a_scaled_command(fake):
    v = 0.5
    fake.set(navigation=(v, 0.0))
    assert wait_for(lambda: near(fake.last(), v, 0.0), 3.0)
    stops = fake.state().stops
    d_stop = stop_distance(v)  # 0.325 m ahead of the front at 0.5 m/s
    gap = d_stop - 0.1
    t_in = time.time()
    fake.set(points=[(FRONT + gap, 0.0)])
    assert wait_for(lambda: near(fake.last(), 0.0, 0.0), 2.0), (fake.last(), fake.state())
    t_zero = fake.last()[0]
    s = fake.state()
    print(f"return {gap:.3f} m ahead (stop field {d_stop:.3f} m) -> zero {1e3 * (t_zero - t_in):.0f} ms after it "
          f"was set; state {s.state}: {s.reason}")
    assert t_zero - t_in < 0.5  # the next scan (<= 0.1 s) plus transport, on a loaded machine
    assert s.state == "stop" and s.field_source == "command" and s.active_field == "front"
    assert s.stops == stops + 1
    assert s.free_distance == pytest.approx(gap, abs=0.02)
    assert s.nearest_clearance == pytest.approx(gap, abs=0.02) and abs(s.nearest_bearing) < 0.02
    # Just beyond the stop field, in the slow field: scaled linearly by the depth.
    depth = 0.5
    fake.set(points=[(FRONT + d_stop + depth, 0.0)])
    lo = CONFIG["slow_min_scale"]
    scale = lo + (1 - lo) * depth / CONFIG["slow_margin"]
    assert wait_for(lambda: near(fake.last(), v * scale, 0.0, tol=0.02), 2.0), (fake.last(), fake.state())
    assert fake.state().state == "slow"
    fake.set(points=[])
    assert wait_for(lambda: near(fake.last(), v, 0.0), 2.0)
    assert fake.state().state == "clear"


def test_a_stale_scan_gives_zero(fake):
    fake.set(navigation=(0.5, 0.0))
    assert wait_for(lambda: near(fake.last(), 0.5, 0.0), 3.0)
    time.sleep(0.5)
    t0 = time.time()
    time.sleep(0.5)
    assert all(near(o, 0.5, 0.0) for o in fake.outputs_since(t0))  # steady before the scans stop
    stale = fake.state().stale_stops
    fake.set(scan_on=False)
    time.sleep(0.15)
    last = fake.last_scan_sent
    assert wait_for(lambda: near(fake.last(), 0.0, 0.0), 2.0), fake.state()
    zeros = [o for o in fake.outputs_since(last) if near(o, 0.0, 0.0)]
    delay = zeros[0][0] - last
    print(f"last scan -> zero /cmd_vel after {1e3 * delay:.0f} ms (scan_timeout {CONFIG['scan_timeout']} s)")
    assert CONFIG["scan_timeout"] - 0.05 <= delay <= CONFIG["scan_timeout"] + 0.25
    s = fake.state()
    assert s.state == "stale" and "scan" in s.reason and s.stale_stops == stale + 1
    fake.set(scan_on=True)
    assert wait_for(lambda: near(fake.last(), 0.5, 0.0), 2.0)


def test_a_blind_scan_gives_zero(fake):
    fake.set(navigation=(0.5, 0.0))
    assert wait_for(lambda: near(fake.last(), 0.5, 0.0), 3.0)
    fake.set(scan_nan=True)
    assert wait_for(lambda: near(fake.last(), 0.0, 0.0), 2.0), fake.state()
    assert fake.state().state == "blind"
    fake.set(scan_nan=False)
    assert wait_for(lambda: near(fake.last(), 0.5, 0.0), 2.0)


def test_the_mux_follows_the_higher_priority_while_it_is_live_then_falls_back(fake):
    fake.set(navigation=(0.5, 0.0))
    assert wait_for(lambda: near(fake.last(), 0.5, 0.0), 3.0)
    fake.set(mission=(-0.2, 0.3))  # the coordinator's own motion: priority 20 over 10
    assert wait_for(lambda: near(fake.last(), -0.2, 0.3), 2.0), fake.state()
    s = fake.state()
    assert s.active_input == "mission" and s.active_field == "rear_left", s
    # While it is live, navigation's commands never get through.
    t0 = time.time()
    time.sleep(1.0)
    assert all(near(o, -0.2, 0.3) for o in fake.outputs_since(t0))
    fake.set(mission=None)  # the mission input goes quiet: navigation again after its timeout
    t_quiet = time.time()
    assert wait_for(lambda: near(fake.last(), 0.5, 0.0), 2.0), fake.state()
    delay = fake.last()[0] - t_quiet
    timeout = next(t["timeout"] for t in CONFIG["topics"] if t["name"] == "mission")
    print(f"mission quiet -> navigation after {1e3 * delay:.0f} ms (timeout {timeout} s)")
    assert timeout - 0.15 <= delay <= timeout + 0.4
    assert fake.state().active_input == "navigation"
    fake.set(navigation=None)  # nothing live: zero
    assert wait_for(lambda: near(fake.last(), 0.0, 0.0), 2.0)
    assert fake.state().state == "no_input" and fake.state().active_input == ""


def test_non_finite_commands_are_rejected(fake):
    rejected = fake.state().rejected_commands
    t0 = time.time()
    fake.set(navigation=(float("nan"), 0.0))
    assert wait_for(lambda: fake.state().rejected_commands >= rejected + 3, 3.0), fake.state()
    outs = fake.outputs_since(t0)
    assert outs and all(near(o, 0.0, 0.0) for o in outs)  # never NaN, and not live
    assert fake.state().state == "no_input"


def test_state_changes_are_logged(limiter, fake):
    _, ros = limiter

    def log():
        with open(os.path.join(ros.home, NAME + ".log")) as f:
            return f.read()

    clear, stop = "-> clear [input navigation]: clear", "clear -> stop [input navigation]: return at 0.10 m"
    n_clear, n_stop = log().count(clear), log().count(stop)
    fake.set(navigation=(0.3, 0.0))
    assert wait_for(lambda: log().count(clear) > n_clear, 3.0), log()[-2000:]
    time.sleep(0.6)  # one line per 0.5 s at most
    fake.set(points=[(FRONT + 0.1, 0.0)])
    assert wait_for(lambda: log().count(stop) > n_stop, 3.0), log()[-2000:]


def test_config_yaml_equals_the_compiled_defaults():
    out = subprocess.run(["rosrun", "coverage_nav", "safety_limiter", "--print-defaults"], capture_output=True,
                         text=True, timeout=30)
    assert out.returncode == 0, out.stderr
    compiled = yaml.safe_load(out.stdout)
    assert set(compiled) == set(CONFIG)
    for key, value in compiled.items():
        if key == "topics":
            assert value == CONFIG[key]
        else:
            assert CONFIG[key] == pytest.approx(value, rel=1e-9) if not isinstance(value, str) else CONFIG[key] == value
    # The robot's geometry is not restated here: it comes from /robot (config/robot.yaml).
    assert not set(CONFIG) & {"footprint", "acc_lim_x", "acc_lim_theta", "max_vel_x", "max_vel_theta"}


def test_it_refuses_to_start_without_the_robot_config(ros_master):
    env = dict(ros_master.env)
    subprocess.run(["rosparam", "load", os.path.join(ROOT, "config", "safety_limiter.yaml"), "/sl_bare"],
                   env=env, check=True)
    subprocess.run(["rosparam", "delete", "/robot"], env=env, capture_output=True)  # another test's
    try:
        out = subprocess.run(["rosrun", "coverage_nav", "safety_limiter", "__name:=sl_bare"], env=env,
                             capture_output=True, text=True, timeout=30)
    finally:
        subprocess.run(["rosparam", "load", os.path.join(ROOT, "config", "robot.yaml"), "/robot"], env=env,
                       check=True)
    assert out.returncode != 0
    assert "refusing to start" in out.stderr and "footprint" in out.stderr, out.stderr
