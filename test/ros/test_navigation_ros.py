"""move_base integration in the simulator (fake_localization, sim at RTF x real time):
random reachable goals in `circuit` and in a house-like floor plan, a goal behind the unmapped box of `obstacle`, cancel
and new goals honoured at once (also during recovery), stale scans stop the robot, bad
goals are refused with a reason, a bad footprint keeps the node from starting."""
import math
import os
import subprocess
import sys
import time

import pytest

sys.path.insert(0, os.path.dirname(__file__))
import nav_stack  # noqa: E402
from rosutil import wait_for  # noqa: E402

SUCCEEDED, ABORTED, PREEMPTED = 3, 4, 2


@pytest.fixture(scope="class")
def circuit(ros_master, rospy_node):
    procs, client = nav_stack.start_stack(ros_master, "circuit", "circuit")
    watch = nav_stack.Watch()
    yield ros_master, client, watch
    watch.close()
    for p in reversed(procs):
        ros_master.stop(p)


def _cancel_and_time_the_stop(client, watch):
    """Cancel the goal; (sim time of the first zero /cmd_vel after it, time of the cancel).
    The stop must come within one control cycle (0.2 s sim time)."""
    import rospy
    t_cancel = watch.clock
    client.cancel_goal()
    assert client.wait_for_result(rospy.Duration(5))
    assert client.get_state() == PREEMPTED
    time.sleep(0.5)
    t_zero = watch.first_zero_after(t_cancel)
    assert t_zero is not None and t_zero - t_cancel <= 0.2
    return t_zero, t_cancel


def _wait_log(ros, name, text, timeout=10.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if text in ros.log(name):
            return True
        time.sleep(0.1)
    print(ros.log(name)[-1500:])
    return False


def _bad_goal(part, axis, value):
    """A goal 1 m off the start, facing +x, with one number of its pose replaced."""
    goal = nav_stack.make_goal(1.0, 1.0, 0.0)
    setattr(getattr(goal.target_pose.pose, part), axis, value)
    return goal


def _moving_commands(watch, since):
    """The non-zero /cmd_vel messages sent since sim time ``since``."""
    return [(t, v, w) for t, v, w in list(watch.cmds) if t >= since and (v != 0.0 or w != 0.0)]


def _drive_then(client, watch, goal, after_s):
    import rospy
    client.send_goal(nav_stack.make_goal(*goal))
    t_end = watch.clock + after_s
    while watch.clock < t_end:
        time.sleep(0.02)



class TestCircuit:
    """One circuit stack for these tests (ended before the other worlds start)."""

    def test_random_reachable_goals_in_circuit(self, circuit):
        ros, client, watch = circuit
        goals = nav_stack.reachable_goals("circuit", 8, seed=3)
        results = [nav_stack.drive(client, *g) for g in goals]
        ok = sum(r[0] == SUCCEEDED for r in results)
        failed = [(g, r) for g, r in zip(goals, results) if r[0] != SUCCEEDED]
        assert ok / len(goals) >= 0.97, (failed, ros.log("circuit_nav")[-1500:])
        assert watch.collisions == 0
        x, y, yaw = watch.truth[:3]
        gx, gy, gyaw = goals[-1]
        assert math.hypot(x - gx, y - gy) < 0.25
        assert abs(math.atan2(math.sin(yaw - gyaw), math.cos(yaw - gyaw))) < 0.15


    def test_bad_goals_are_aborted_with_a_reason_and_no_drive(self, circuit):
        """Unreachable goals, and goals whose numbers are unusable: a NaN quaternion was
        taken (the unit-norm test is false for NaN) and the robot spun at -1 rad/s for ~70 s.
        Each is aborted at once with the field named, and not one non-zero command is sent."""
        import rospy
        ros, client, watch = circuit
        assert wait_for(lambda: watch.truth is not None, 30.0), "no ground truth"
        for goal, words in [(nav_stack.make_goal(50.0, 50.0, 0.0), "outside"),
                            (nav_stack.make_goal(0.1, 0.1, 0.0), "obstacle"),
                            (nav_stack.make_goal(1.0, 1.0, 0.0, frame="nowhere"), "transform"),
                            (_bad_goal("orientation", "z", float("nan")), "pose.orientation.z is nan"),
                            (_bad_goal("orientation", "w", float("inf")), "pose.orientation.w is inf"),
                            (_bad_goal("position", "x", float("nan")), "pose.position.x is nan"),
                            (_bad_goal("position", "y", -float("inf")), "pose.position.y is -inf"),
                            (_bad_goal("orientation", "w", 0.0), "zero quaternion"),
                            (_bad_goal("orientation", "w", 0.5), "not a unit quaternion (norm 0.5)")]:
            start, t_sent = watch.truth, watch.clock
            t0 = time.time()
            client.send_goal(goal)
            assert client.wait_for_result(rospy.Duration(10)), words
            assert client.get_state() == ABORTED
            assert words in client.get_goal_status_text(), client.get_goal_status_text()
            assert time.time() - t0 < 5.0, (words, "refused at once")
            time.sleep(0.5)
            assert math.hypot(watch.truth[0] - start[0], watch.truth[1] - start[1]) < 0.05
            assert abs(watch.truth[4]) < 0.01, (words, "turning")
            assert not _moving_commands(watch, t_sent), (words, _moving_commands(watch, t_sent))

    def test_bad_simple_goals_are_refused_and_the_robot_stays(self, circuit):
        import rospy
        from geometry_msgs.msg import PoseStamped
        ros, client, watch = circuit
        pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1)
        try:
            assert wait_for(lambda: pub.get_num_connections() > 0 and watch.truth is not None, 30.0)
            for field, axis, value, words in [("orientation", "z", float("nan"), "pose.orientation.z is nan"),
                                              ("position", "x", float("inf"), "pose.position.x is inf")]:
                start, t_sent = watch.truth, watch.clock
                pub.publish(_bad_goal(field, axis, value).target_pose)
                assert _wait_log(ros, "circuit_nav", f"move_base: goal refused: {words}"), words
                time.sleep(1.0)
                assert math.hypot(watch.truth[0] - start[0], watch.truth[1] - start[1]) < 0.05
                assert abs(watch.truth[4]) < 0.01, (words, "turning")
                assert not _moving_commands(watch, t_sent), words
        finally:
            pub.unregister()


    def test_cancel_stops_within_one_cycle(self, circuit):
        import rospy
        ros, client, watch = circuit
        goal = nav_stack.reachable_goals("circuit", 1, seed=11, min_dist=6.0)[0]
        _drive_then(client, watch, goal, 3.0)
        assert abs(watch.truth[3]) > 0.2, "driving before the cancel"
        t_zero, t_cancel = _cancel_and_time_the_stop(client, watch)
        later = [c for c in watch.cmds if c[0] > t_zero]
        assert all(v == 0.0 and w == 0.0 for _, v, w in later), "nothing but zero after a cancel"


    def test_new_goal_replaces_the_old_one_at_once(self, circuit):
        import rospy
        ros, client, watch = circuit
        a, b = nav_stack.reachable_goals("circuit", 2, seed=21, min_dist=5.0)
        _drive_then(client, watch, a, 2.0)
        state, text, _ = nav_stack.drive(client, *b)
        assert state == SUCCEEDED, text
        assert math.hypot(watch.truth[0] - b[0], watch.truth[1] - b[1]) < 0.25


    def test_keep_out_layer_keeps_the_footprint_inside_the_coverage_area(self, circuit):
        """An L-shaped /coverage_area: a goal in its notch is refused at once; a goal at the
        other end of the L is reached around the corner, the footprint inside all the way.
        A NaN polygon or one in a frame without TF is refused with the reason."""
        import rospy
        ros, client, watch = circuit
        area = [(1.0, 1.0), (9.0, 1.0), (9.0, 3.5), (3.5, 3.5), (3.5, 9.0), (1.0, 9.0)]
        state, text, _ = nav_stack.drive(client, 2.25, 7.5, -math.pi / 2)  # top of the L, area off
        assert state == SUCCEEDED, text
        try:
            # Bad input first: refused with the reason, the node runs on, the layer stays off.
            nav_stack.publish_area([(1.0, 1.0), (float("nan"), 2.0), (3.0, 3.0)])
            assert _wait_log(ros, "circuit_nav", "/coverage_area ignored: vertex 1 is not finite")
            nav_stack.publish_area(area, frame="nowhere")
            assert _wait_log(ros, "circuit_nav", "no transform nowhere -> map; keep-out layer stays off")
            nav_stack.publish_area(area)
            time.sleep(1.0)  # both costmaps take the area in (update at 5 and 10 Hz, sim rtf 4)
            t0 = time.time()
            start = watch.truth
            state, text, _ = nav_stack.drive(client, 6.0, 6.0, 0.0)  # in the notch: outside the area
            assert state == ABORTED and "coverage area" in text, (state, text)
            assert time.time() - t0 < 5.0, "refused at once, not after recoveries"
            assert math.hypot(watch.truth[0] - start[0], watch.truth[1] - start[1]) < 0.05
            watch.track.clear()
            state, text, _ = nav_stack.drive(client, 7.5, 2.25, 0.0)  # the straight line leaves the L
            assert state == SUCCEEDED, (text, ros.log("circuit_nav")[-1500:])
            margins = [nav_stack.footprint_margin_inside(area, p) for p in watch.track[::5]]
            print(f"keep-out: smallest footprint margin inside the area {min(margins):.3f} m")
            assert min(margins) > 0.0, f"footprint left the area by {-min(margins):.3f} m"
            assert watch.collisions == 0
        finally:
            nav_stack.publish_area([])  # layer off again
            time.sleep(0.5)


def test_stale_scans_stop_the_robot(ros, rospy_node):
    """Run in real time: at rtf 4 the 0.5 s bound is 125 ms of wall time, less than the
    receive lag between the test and move_base on a loaded 2-core machine."""
    import rospy
    procs, client = nav_stack.start_stack(ros, "circuit", "stale", rtf=1.0)
    watch = nav_stack.Watch()
    try:
        goal = nav_stack.reachable_goals("circuit", 1, seed=5, min_dist=6.0)[0]
        _drive_then(client, watch, goal, 2.5)
        perception = [p for p in procs if getattr(p, "cn_name", "") == "stale_perception"]
        ros.stop(perception[0])  # the scan stream stops
        time.sleep(1.5)
        last = watch.last_scan
        t_zero = watch.first_zero_after(last)
        assert t_zero is not None and t_zero - last <= 0.5, (last, t_zero)
        client.cancel_goal()
        client.wait_for_result(rospy.Duration(5))
    finally:
        watch.close()


def test_random_reachable_goals_in_a_house(ros, rospy_node, tmp_path):
    # A synthetic floor plan (four rooms, doors, a corridor) enlarged for the Panther.
    world = nav_stack.make_house_world(tmp_path, index=3)
    procs, client = nav_stack.start_stack(ros, world, "house")
    watch = nav_stack.Watch()
    try:
        goals = nav_stack.reachable_goals(world, 6, seed=3)
        results = [nav_stack.drive(client, *g) for g in goals]
        failed = [(g, r) for g, r in zip(goals, results) if r[0] != SUCCEEDED]
        assert not failed, (failed, ros.log("house_nav")[-1500:])
        assert watch.collisions == 0
        gx, gy, gyaw = goals[-1]
        assert math.hypot(watch.truth[0] - gx, watch.truth[1] - gy) < 0.25
        assert abs(math.atan2(math.sin(watch.truth[2] - gyaw), math.cos(watch.truth[2] - gyaw))) < 0.15
    finally:
        watch.close()


def test_goal_behind_the_unmapped_box_is_reached(ros, rospy_node):
    procs, client = nav_stack.start_stack(ros, "obstacle", "obstacle")
    watch = nav_stack.Watch()
    try:
        state, text, _ = nav_stack.drive(client, 8.0, 8.0, 0.78)
        assert state == SUCCEEDED, text
        assert watch.collisions == 0
        assert math.hypot(watch.truth[0] - 8.0, watch.truth[1] - 8.0) < 0.25
    finally:
        watch.close()


def test_cancel_during_recovery_stops_at_once(ros, rospy_node, tmp_path):
    import rospy
    from sim_helpers import write_world
    # A closed room: its inside is free but cannot be reached -> no plan -> recoveries.
    room = [(3.0, 3.0, 6.0, 3.2), (3.0, 5.8, 6.0, 6.0), (3.0, 3.0, 3.2, 6.0), (5.8, 3.0, 6.0, 6.0)]
    world = write_world(tmp_path, walls=room, size=(12.0, 12.0), origin=(-3.0, -3.0),
                        area=[[-2.0, -2.0], [8.0, -2.0], [8.0, 8.0], [-2.0, 8.0]])
    procs, client = nav_stack.start_stack(ros, world, "room", map_yaml=str(tmp_path / "m.yaml"))
    watch = nav_stack.Watch()
    try:
        client.send_goal(nav_stack.make_goal(4.5, 4.5, 0.0))
        deadline = time.time() + 60
        while time.time() < deadline and (watch.truth is None or abs(watch.truth[4]) < 0.5):
            time.sleep(0.05)  # wait for the rotate recovery
        assert abs(watch.truth[4]) >= 0.5, ros.log("room_nav")
        t_zero, t_cancel = _cancel_and_time_the_stop(client, watch)
    finally:
        watch.close()


def test_unparsable_footprint_refuses_to_start(ros):
    env = dict(ros.env)
    cfg = os.path.join(nav_stack.ROOT, "config", "navigation")
    # The robot description is there (the limits): only the costmap's own footprint is bad.
    subprocess.run(["rosparam", "load", os.path.join(nav_stack.ROOT, "config", "robot.yaml"), "/robot"],
                   env=env, check=True)
    subprocess.run(["rosparam", "set", "/bad_move_base/global_costmap/footprint", "[[0.4, 0.4], [0.4]]"],
                   env=env, check=True)
    for ns in ("global_costmap", "local_costmap"):
        subprocess.run(["rosparam", "load", os.path.join(cfg, "costmap_common.yaml"), f"/bad_move_base/{ns}"],
                       env=env, check=True)
    subprocess.run(["rosparam", "load", os.path.join(cfg, "global_costmap.yaml"), "/bad_move_base"], env=env, check=True)
    subprocess.run(["rosparam", "set", "/bad_move_base/global_costmap/footprint", "[[0.4, 0.4], [0.4]]"],
                   env=env, check=True)
    out = subprocess.run(["rosrun", "coverage_nav", "move_base", "__name:=bad_move_base"], env=env,
                         capture_output=True, text=True, timeout=30)
    assert out.returncode != 0
    assert "refusing to start" in out.stderr and "footprint" in out.stderr, out.stderr
