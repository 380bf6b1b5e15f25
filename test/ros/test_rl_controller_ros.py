"""rl_controller node (launch/rl_controller.launch) on the test roscore.

Without the simulator, on wall time: the test plays the robot (TF map->base_link and /odom
integrated from /cmd_vel, a ring of returns on /points_2d_bounded, a latched /map), so
stamps and stops are timed exactly: a cancel zeroes /cmd_vel within one cycle, a stopped
or blind cloud within sensor_timeout (and aborts after stale_abort_time), bad goals are
refused with the reason, the turn in place reaches the goal's yaw, and a missing or
invalid model file ends the node with an error naming the path. With the simulator
(circuit, rtf 4): the stack with perception takes goals and a cancel stops the base within
0.2 s sim. A placeholder (untrained) policy drives it all; the shipped policy's goals are
a mission-tier test (test/mission/test_rl_policy_mission.py)."""
import math
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(__file__))
import nav_stack  # noqa: E402
from rosutil import wait_for  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SUCCEEDED, ABORTED, PREEMPTED = 3, 4, 2
CYCLE = 0.1   # s, controller_frequency 10 Hz


@pytest.fixture(scope="module")
def placeholder(tmp_path_factory):
    """An untrained policy file (plumbing only: it drives, but nowhere in particular)."""
    from coverage_nav.rl.observation import ObservationConfig
    from coverage_nav.rl.policy import Actor, Policy
    path = str(tmp_path_factory.mktemp("policy") / "policy.pt")
    cfg = ObservationConfig()
    Policy(Actor(cfg.size), cfg).save(path)
    return path


class FakeRobot:
    """The robot as rl_controller sees it: a unicycle integrating /cmd_vel at 50 Hz
    (TF map->base_link, /odom), a ring of returns 3 m round it on /points_2d_bounded at
    10 Hz (``cloud``: "ring", "blind" or "off"), and a 20 x 20 m room on /map (latched).
    Every /cmd_vel is kept with its wall time of arrival."""

    def __init__(self, pose=(5.0, 10.0, 0.0)):
        import rospy
        import tf2_ros
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import OccupancyGrid, Odometry
        from sensor_msgs.msg import PointCloud2
        self.pose, self.vel = np.array(pose, float), np.zeros(2)
        self.cloud, self.last_cloud_stamp = "ring", None
        self.cmds, self.lock, self.running = [], threading.Lock(), True
        self.tf = tf2_ros.TransformBroadcaster()
        self.pubs = {"odom": rospy.Publisher("/odom", Odometry, queue_size=5),
                     "cloud": rospy.Publisher("/points_2d_bounded", PointCloud2, queue_size=2),
                     "map": rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)}
        self.sub = rospy.Subscriber("/cmd_vel", Twist, self._on_cmd, queue_size=20)
        self.pubs["map"].publish(self._map())
        self.threads = [threading.Thread(target=self._loop, args=(f, p), daemon=True)
                        for f, p in ((self._move, 0.02), (self._publish_cloud, 0.1))]
        for t in self.threads:
            t.start()

    @staticmethod
    def _map():
        from coverage_nav.gridmap import GridMap
        from coverage_nav.ros.grid_msgs import gridmap_to_msg
        data = np.zeros((400, 400), np.int8)
        data[:4, :] = data[-4:, :] = data[:, :4] = data[:, -4:] = 100
        return gridmap_to_msg(GridMap(data, 0.05, (0.0, 0.0, 0.0)))

    def _on_cmd(self, msg):
        with self.lock:
            self.cmds.append((time.time(), msg.linear.x, msg.angular.z))
            self.vel[:] = msg.linear.x, msg.angular.z

    def _loop(self, fn, period):
        while self.running:
            fn(period)
            time.sleep(period)

    def _move(self, dt):
        import rospy
        from coverage_nav.ros.conversions import make_odometry, make_transform
        with self.lock:
            v, w = self.vel
            self.pose += [v * math.cos(self.pose[2]) * dt, v * math.sin(self.pose[2]) * dt, w * dt]
            pose = self.pose.copy()
        now = rospy.Time.from_sec(time.time())   # wall time, as the node's (no /use_sim_time)
        self.tf.sendTransform(make_transform(now, "map", "base_link", *pose))
        self.pubs["odom"].publish(make_odometry(now, "odom", "base_link", pose, (v, w)))

    def _publish_cloud(self, _dt):
        import rospy
        from coverage_nav.ros.conversions import array_to_pointcloud2
        if self.cloud == "off":
            return
        n = 0 if self.cloud == "blind" else 360
        a = np.linspace(-math.pi, math.pi, n, endpoint=False)
        arr = np.zeros(n, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4")])
        arr["x"], arr["y"] = 3.0 * np.cos(a), 3.0 * np.sin(a)
        stamp = rospy.Time.from_sec(time.time())
        self.pubs["cloud"].publish(array_to_pointcloud2(arr, stamp, "base_link"))
        self.last_cloud_stamp = stamp.to_sec()

    def reset(self, pose=(5.0, 10.0, 0.0)):
        with self.lock:
            self.pose[:], self.vel[:] = pose, 0.0
        self.cloud = "ring"

    def cmds_after(self, t):
        with self.lock:
            return [c for c in self.cmds if c[0] >= t]

    def first_zero_after(self, t):
        return next((c[0] for c in self.cmds_after(t) if c[1] == 0.0 and c[2] == 0.0), None)

    def moving_command_after(self, t) -> bool:
        return any(c[1] != 0.0 or c[2] != 0.0 for c in self.cmds_after(t))

    def close(self):
        self.running = False
        for t in self.threads:
            t.join(1.0)
        self.sub.unregister()
        for p in self.pubs.values():
            p.unregister()


@pytest.fixture(scope="class")
def fake(ros_master, rospy_node, placeholder):
    """rl_controller (the launch file, the placeholder policy) beside the FakeRobot, on
    wall time; ended with the class (the simulator's tests must not meet the fake robot)."""
    import actionlib
    from move_base_msgs.msg import MoveBaseAction
    if rospy_node.has_param("/use_sim_time"):
        rospy_node.delete_param("/use_sim_time")
    robot = FakeRobot()
    proc = ros_master.spawn(["roslaunch", "coverage_nav", "rl_controller.launch", f"model:={placeholder}"],
                            "rl_fake")
    client = actionlib.SimpleActionClient("rl_controller", MoveBaseAction)
    assert client.wait_for_server(rospy_node.Duration(60)), ros_master.log("rl_fake")
    yield ros_master, client, robot
    robot.close()
    ros_master.stop(proc)


def _send(client, robot, x, y, yaw, frame="map"):
    """A goal from the fake robot's start, with fresh data."""
    robot.reset()
    time.sleep(0.3)                      # fresh data before the goal
    client.send_goal(nav_stack.make_goal(x, y, yaw, frame))


class TestWithoutSim:
    """One rl_controller beside the fake robot for these tests."""

    def test_a_goal_drives_and_a_cancel_zeroes_cmd_vel_within_one_cycle(self, fake):
        import rospy
        ros, client, robot = fake
        t0 = time.time()
        _send(client, robot, 12.0, 10.0, 0.0)
        assert wait_for(lambda: robot.moving_command_after(t0), 5.0), ros.log("rl_fake")
        time.sleep(0.5)
        t_cancel = time.time()
        client.cancel_goal()
        assert client.wait_for_result(rospy.Duration(5))
        assert client.get_state() == PREEMPTED
        text = client.get_goal_status_text()
        assert "canceled" in text and "inference_ms mean" in text and "clamp_interventions" in text, text
        time.sleep(0.5)
        t_zero = robot.first_zero_after(t_cancel)
        print(f"cancel -> zero /cmd_vel: {1e3 * (t_zero - t_cancel):.1f} ms wall; {text}")
        assert t_zero is not None and t_zero - t_cancel <= CYCLE
        assert not robot.moving_command_after(t_zero), "nothing but zero after a cancel"
        assert len(robot.cmds_after(t_zero + 2 * CYCLE)) == 0, "silent while idle (after the loop's own zero)"

    @pytest.mark.parametrize("cloud, words", [("off", "no cloud for"), ("blind", "blind cloud")])
    def test_a_stopped_or_blind_cloud_zeroes_cmd_vel_then_aborts(self, fake, cloud, words):
        import rospy
        ros, client, robot = fake
        t0 = time.time()
        _send(client, robot, 12.0, 10.0, 0.0)
        assert wait_for(lambda: robot.moving_command_after(t0), 5.0)
        time.sleep(0.3)
        t_stop = time.time()
        robot.cloud = cloud
        assert wait_for(lambda: robot.first_zero_after(t_stop) is not None, 2.0)
        t_zero = robot.first_zero_after(t_stop)
        last = robot.last_cloud_stamp if cloud == "off" else t_stop + CYCLE   # a blind one comes <= 0.1 s later
        bound = (0.5 if cloud == "off" else 0.0) + CYCLE + 0.05   # sensor_timeout, one cycle, receive lag
        print(f"{cloud} cloud -> zero /cmd_vel {t_zero - last:.3f} s after the last good cloud")
        assert t_zero - last <= bound
        assert client.wait_for_result(rospy.Duration(8)), "stale_abort_time 5 s"
        text = client.get_goal_status_text()
        assert client.get_state() == ABORTED and "stale data for 5" in text and words in text, text
        assert not robot.moving_command_after(t_zero), "stopped while stale"

    @pytest.mark.parametrize("goal, words", [
        ((12.0, 10.0, (0.0, 0.0, float("nan"), 1.0)), "not a unit quaternion"),
        ((12.0, 10.0, (0.0, 0.0, 0.0, 0.5)), "not a unit quaternion"),
        ((float("nan"), 10.0, (0.0, 0.0, 0.0, 1.0)), "not finite"),
        ((50.0, 50.0, (0.0, 0.0, 0.0, 1.0)), "outside the map"),
        ((0.05, 10.0, (0.0, 0.0, 0.0, 1.0)), "in an obstacle"),
        ((1.0, 1.0, (0.0, 0.0, 0.0, 1.0), "nowhere"), "cannot transform the goal from frame 'nowhere'"),
    ])
    def test_bad_goals_are_aborted_with_the_reason_and_no_drive(self, fake, goal, words):
        import rospy
        ros, client, robot = fake
        x, y, q = goal[:3]
        g = nav_stack.make_goal(x, y, 0.0, goal[3] if len(goal) > 3 else "map")
        o = g.target_pose.pose.orientation
        o.x, o.y, o.z, o.w = q
        t0 = time.time()
        client.send_goal(g)
        assert client.wait_for_result(rospy.Duration(5))
        assert client.get_state() == ABORTED and words in client.get_goal_status_text(), client.get_goal_status_text()
        assert not robot.moving_command_after(t0)

    def test_the_turn_in_place_reaches_the_goal_yaw(self, fake):
        import rospy
        ros, client, robot = fake
        target = 1.5
        _send(client, robot, 5.0, 10.0, target)     # in position already: only the turn
        assert client.wait_for_result(rospy.Duration(10))
        text = client.get_goal_status_text()
        assert client.get_state() == SUCCEEDED and "goal reached" in text and "rotate_s" in text, text
        time.sleep(0.2)
        with robot.lock:
            err = math.remainder(robot.pose[2] - target, 2 * math.pi)
        assert abs(err) < 0.15

    def test_inference_ms_is_published(self, fake):
        import rospy
        from std_msgs.msg import Float32
        ms = rospy.wait_for_message("/rl_controller/inference_ms", Float32, timeout=5).data
        print(f"rl_controller inference: {ms:.3f} ms mean (placeholder policy)")
        assert 0.0 < ms < 50.0    # ~0.5 ms alone; the mean takes in preemption on a loaded machine


@pytest.mark.parametrize("content, words", [(None, "not found"), (b"not a torch file", "not a usable policy")])
def test_a_missing_or_invalid_model_ends_the_node_naming_the_path(ros, tmp_path, content, words):
    path = tmp_path / "policy.pt"
    if content is not None:
        path.write_bytes(content)
    out = subprocess.run(["roslaunch", "coverage_nav", "rl_controller.launch", f"model:={path}"],
                         env=ros.env, capture_output=True, text=True, timeout=90)
    log = out.stdout + out.stderr
    assert "refusing to start" in log and str(path) in log and words in log, log[-2000:]
    assert "REQUIRED process [rl_controller-1] has died" in log and "exit code 1" in log, \
        "a required node: the launch ends"


# --- in the simulator ---------------------------------------------------------------------
def test_in_the_sim_the_stack_takes_goals_and_a_cancel_stops_within_one_cycle(ros, rospy_node, placeholder):
    import rospy
    procs, client = nav_stack.start_stack(ros, "circuit", "rlsim", controller="rl", model=placeholder)
    watch = nav_stack.Watch()
    try:
        goal = nav_stack.reachable_goals("circuit", 1, seed=11, min_dist=6.0)[0]
        client.send_goal(nav_stack.make_goal(*goal))
        assert wait_for(lambda: any(v or w for _, v, w in watch.cmds), 20.0), ros.log("rlsim_nav")
        t_end = watch.clock + 2.0
        while watch.clock < t_end:
            time.sleep(0.02)
        t_cancel = watch.clock
        client.cancel_goal()
        assert client.wait_for_result(rospy.Duration(5)) and client.get_state() == PREEMPTED
        time.sleep(0.5)
        t_zero = watch.first_zero_after(t_cancel)
        print(f"sim: cancel -> zero /cmd_vel {t_zero - t_cancel:.3f} s sim; {client.get_goal_status_text()}")
        assert t_zero is not None and t_zero - t_cancel <= 0.2
        assert all(v == 0.0 and w == 0.0 for t, v, w in watch.cmds if t > t_zero)
    finally:
        watch.close()
