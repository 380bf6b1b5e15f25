"""Client side of /coverage_mission: send a goal, show progress, return the result
(scripts/run_mission and scripts/run_sim_mission)."""
from __future__ import annotations

import sys
import time

import actionlib
from actionlib.simple_action_client import SimpleGoalState
import rospy
from actionlib_msgs.msg import GoalStatus

from coverage_nav.msg import CoverageMissionAction, CoverageMissionGoal
from coverage_nav.ros.mission_io import polygon_msg

STATES = {v: k for k, v in vars(GoalStatus).items() if k.isupper() and isinstance(v, int)}


def progress_line(fb) -> str:
    width = 30
    filled = int(round(width * max(0.0, min(fb.coverage_percent, 100.0)) / 100.0))
    return (f"[{'#' * filled}{'.' * (width - filled)}] {fb.coverage_percent:5.1f}%  "
            f"sub-area {min(fb.subarea_index + 1, fb.subarea_count)}/{fb.subarea_count}  "
            f"pose {fb.pose_index}/{fb.pose_count}  {fb.state}")


def _wait_done(client, seconds: float, alive) -> None:
    """Waits up to ``seconds`` (wall) for the cancelled mission to end (its report being
    written); a second Ctrl-C, e.g. one passed on by scripts/mission_table, does not cut it."""
    stop = time.time() + seconds
    while client.simple_state != SimpleGoalState.DONE and time.time() < stop and alive():
        try:
            time.sleep(0.2)
        except KeyboardInterrupt:
            pass


def run_goal(area, algorithm: str, navigation: str, subarea_size: float = 0.0,
             timeout_wall: float = 3600.0, server_wait: float = 60.0, show: bool = True,
             alive=lambda: True):
    """Runs one mission; returns (state name, result or None, status text). ``alive()``
    False (the stack died) ends the wait like the wall-time timeout does; waits are in
    wall time (sim time stands still when the simulator is gone)."""
    client = actionlib.SimpleActionClient("/coverage_mission", CoverageMissionAction)
    if not client.wait_for_server(rospy.Duration(server_wait)):
        return "NO_SERVER", None, f"no /coverage_mission server within {server_wait:.0f} s"
    goal = CoverageMissionGoal(area=polygon_msg(area, "map"), algorithm=algorithm,
                               navigation=navigation, subarea_size=subarea_size)
    last = [0.0]
    tty = sys.stdout.isatty()

    def on_feedback(fb):
        if show and (tty or time.time() - last[0] > 5.0):
            last[0] = time.time()
            sys.stdout.write(("\r" if tty else "") + progress_line(fb) + ("" if tty else "\n"))
            sys.stdout.flush()

    client.send_goal(goal, feedback_cb=on_feedback)
    end = time.time() + timeout_wall
    interrupted = False
    while client.simple_state != SimpleGoalState.DONE:
        try:
            time.sleep(0.2)
        except KeyboardInterrupt:
            interrupted = True          # Ctrl-C: cancel, so that the report is still written
        if interrupted or time.time() > end or rospy.is_shutdown() or not alive():
            client.cancel_goal()
            _wait_done(client, 30.0, alive)
            break
    if show and tty:
        sys.stdout.write("\n")
    state = client.get_state()
    text = client.get_goal_status_text() + ("; interrupted (Ctrl-C)" if interrupted else "")
    return STATES.get(state, str(state)), client.get_result(), text
