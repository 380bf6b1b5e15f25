"""Localizer (issue 7) in the live simulator: a kidnap is recovered within 30 s sim time.

The sim (circuit world, no fake_localization), the point-cloud filter (/scan) and
launch/localization.launch run on the test's roscore. The robot follows the loop round the
area on its ground truth (coverage_nav.scripted_route); once the localizer tracks it, the
robot is carried by /sim/teleport several metres away and turned by 90° (odometry does not
see it) and drives on. /amcl_pose must then be back within 0.25 m / 0.25 rad of
/ground_truth/odom, and stay there, within 30 s of sim time.
"""
import math
import os
import threading
import time

import numpy as np
import pytest

import localizer_bags as lb

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RTF = 3.0              # sim speed (x real time)
TRACKED_BEFORE = 0.10  # m: the localizer tracks the robot before the kidnap
# Carried from the left leg of the loop (x = 4, y >= KIDNAP_FROM_Y, heading +y) 10 m away
# to the bottom leg, turned by 90° (heading -x, along the leg). Not to the right leg: the
# belief would then sit near the point mirror of the truth (circuit is near-symmetric),
# and the loop's corner at (16, 2.5) is where the footprint touches the corner block.
KIDNAP_FROM_Y = 8.0
KIDNAP_TO = (13.0, 2.5, math.pi)
RECOVER_WITHIN = 30.0  # s sim time
WATCH_AFTER = 40.0     # s sim time watched after the kidnap


class Recorder:
    """/clock, /ground_truth/odom and /amcl_pose as rows (t, x, y, yaw)."""

    def __init__(self):
        import rospy
        from geometry_msgs.msg import PoseWithCovarianceStamped
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        self.lock = threading.Lock()
        self.clock = None
        self.truth, self.poses = [], []
        self.subs = [rospy.Subscriber("/clock", Clock, self._clock),
                     rospy.Subscriber("/ground_truth/odom", Odometry, self._row, self.truth),
                     rospy.Subscriber("/amcl_pose", PoseWithCovarianceStamped, self._row, self.poses)]

    def _clock(self, m):
        self.clock = m.clock.to_sec()

    def _row(self, m, rows):
        p, q = m.pose.pose.position, m.pose.pose.orientation
        with self.lock:
            rows.append((m.header.stamp.to_sec(), p.x, p.y, lb.yaw_of(q)))

    def arrays(self):
        with self.lock:
            return np.array(self.truth), np.array(self.poses)

    def close(self):
        for s in self.subs:
            s.unregister()


def teleport(x, y, yaw):
    import rospy
    from coverage_nav.srv import Teleport
    from geometry_msgs.msg import Pose2D
    rospy.wait_for_service("/sim/teleport", 10)
    return rospy.ServiceProxy("/sim/teleport", Teleport)(pose=Pose2D(x=x, y=y, theta=yaw))


def start_stack(ros, world):  # world: the circuit World (its start)
    """Sim + map_server, cloud_filter, localizer started at the world's robot start."""
    import rospy
    # Every node must start on sim time (see test/nav_stack.py: the launches start at once).
    rospy.set_param("/use_sim_time", True)
    ros.spawn(["roslaunch", "coverage_nav", "sim.launch", "world:=circuit", f"rtf:={RTF}",
               "fake_localization:=false"], "kidnap_sim")
    ros.spawn(["roslaunch", "coverage_nav", "perception.launch", "virtual_boundary:=false"],
              "kidnap_perception")
    x, y, a = world.start
    ros.spawn(["roslaunch", "coverage_nav", "localization.launch", f"initial_pose_x:={x}",
               f"initial_pose_y:={y}", f"initial_pose_a:={a}"], "kidnap_localizer")


def last_error(rec):
    """(position m, yaw rad) error of the latest /amcl_pose against the truth at its stamp."""
    truth, poses = rec.arrays()
    if len(poses) == 0 or len(truth) < 2:
        return math.inf, math.inf
    pos, yaw = lb.errors_against_truth(poses[-1:], truth)
    return float(pos[0]), float(yaw[0])


def test_recovers_from_a_kidnap_in_the_live_simulator_within_30_s(ros):
    import rospy
    from geometry_msgs.msg import Twist, Vector3
    from coverage_nav.robot_config import load_robot_config
    from coverage_nav.scripted_route import PurePursuit, loop
    from coverage_nav.world import load_world
    world = load_world(os.path.join(ROOT, "maps", "circuit.world.yaml"))
    robot = load_robot_config()
    follower = PurePursuit(loop(world.area, 1.0, 3), max_v=robot.max_vel_x, max_w=robot.max_vel_theta)
    rec = Recorder()
    cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
    log = lambda: "\n".join(ros.log(n)[-3000:] for n in ("kidnap_localizer", "kidnap_sim"))  # noqa: E731
    try:
        start_stack(ros, world)
        end = time.time() + 90
        while time.time() < end and not (rec.clock and rec.truth and rec.poses):
            time.sleep(0.1)
        assert rec.truth and rec.poses, "no ground truth or /amcl_pose\n" + log()
        kidnap_t, tracked, wall_end = None, None, time.time() + 300
        while time.time() < wall_end:
            x, y, yaw = rec.truth[-1][1:]
            if kidnap_t is None and y >= KIDNAP_FROM_Y and abs(x - 4.0) < 0.3:
                tracked = last_error(rec)
                res = teleport(*KIDNAP_TO)
                assert res.success, res.message
                kidnap_t = rec.clock
                time.sleep(0.3)  # the truth at the new place, before the route is re-joined
                x, y, yaw = rec.truth[-1][1:]
                # Drive on along the loop from the corner nearest the new place.
                corners = follower.waypoints[follower.index:]
                follower.index += int(np.argmin(np.hypot(*(corners - (x, y)).T))) + 1
            if kidnap_t is not None and rec.clock - kidnap_t > WATCH_AFTER:
                break
            v, w = follower.command(x, y, yaw)
            cmd.publish(Twist(linear=Vector3(x=v), angular=Vector3(z=w)))
            time.sleep(0.05)
        cmd.publish(Twist())
    finally:
        rec.close()
        cmd.unregister()
        rospy.set_param("/use_sim_time", False)
    assert kidnap_t is not None, "the robot never reached the kidnap place\n" + log()
    assert tracked[0] <= TRACKED_BEFORE, f"not tracking before the kidnap: {tracked}\n" + log()
    truth, poses = rec.arrays()
    assert np.isfinite(poses).all()
    after = poses[poses[:, 0] >= kidnap_t]
    pos, yaw = lb.errors_against_truth(after, truth)
    assert pos.max() > 1.0, "the kidnap did not throw the localizer off"
    ok = (pos <= 0.25) & (yaw <= 0.25)
    bad = np.nonzero(~ok)[0]
    assert len(bad) < len(ok) and (len(bad) == 0 or bad[-1] + 1 < len(ok)), "never recovered"
    settled = after[bad[-1] + 1 if len(bad) else 0, 0] - kidnap_t
    trace = " ".join(f"{t - kidnap_t:.1f}:{p:.2f}/{a:.2f}" for t, p, a in
                     zip(after[::10, 0], pos[::10], yaw[::10]))
    trace += (f"; truth at the end {np.round(truth[-1, 1:], 2).tolist()}, waypoint "
              f"{follower.index}/{len(follower.waypoints)}")
    print(f"kidnap: recovered {settled:.1f} s sim after the teleport "
          f"(tracking error before {tracked[0]:.3f} m); error m/rad: {trace}")
    assert settled <= RECOVER_WITHIN, f"recovered after {settled:.1f} s; {trace}"
    # Watched long enough after settling that "stays within" means something.
    assert after[-1, 0] - kidnap_t - settled >= 5.0, trace
