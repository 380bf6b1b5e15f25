"""U-turns as arcs (coordinator/stages/u_turns.py, coordinator/motion/arc.py): which lane
changes are U-turns, how far their lane ends move back for room, and the tracker driving a
simulated base round one."""
import math

import numpy as np

from coverage_nav.coordinator.motion.arc import ArcTracker
from coverage_nav.coordinator.stages.u_turns import plan_u_turns, u_turn_at

AREA = [[0, 0], [10, 0], [10, 10], [0, 10]]
# Two boustrophedon lanes 0.9 m apart, their ends 0.66 m off the east edge (turn_clearance).
LANES = np.array([[0.66, 1.0, 0], [9.34, 1.0, math.pi / 2], [9.34, 1.9, math.pi], [0.66, 1.9, 0]])


def _everywhere_clear(xy):
    return np.ones(len(xy), bool)


def _plan(poses, clear=_everywhere_clear, pull=0.6):
    return plan_u_turns(poses, AREA, clear, min_width=0.4, max_width=1.6, half_length=0.40,
                        half_width=0.42, margin=0.05, max_pull_back=lambda xy: pull)


def test_a_lane_change_is_a_u_turn_and_a_corner_is_not():
    turn = u_turn_at(LANES, 1, 0.4, 1.6)
    assert turn is not None and abs(turn.radius - 0.45) < 1e-9 and turn.side == 1.0
    assert np.allclose(turn.centre, [9.34, 1.45])
    corner = np.array([[1, 1, 0], [5, 1, 0], [5, 5, 0], [1, 5, 0]], float)   # a square's sides
    assert u_turn_at(corner, 1, 0.4, 1.6) is None
    wide = LANES.copy()
    wide[2:, 1] = 4.0                                     # 3 m apart: not driven as an arc
    assert u_turn_at(wide, 1, 0.4, 1.6) is None


def test_lane_ends_move_back_just_enough_for_the_arc_to_stay_inside():
    poses, turns = _plan(LANES)
    assert list(turns) == [1]
    back = LANES[1, 0] - poses[1, 0]
    # The arc bulges r = 0.45 past the lane end; the footprint's front corners reach
    # 0.58 m (+0.05 margin) from the centre: the end must be ~1.0-1.1 m off the edge.
    assert 0.25 <= back <= 0.5, back
    assert abs(poses[2, 0] - poses[1, 0]) < 1e-9      # B moved with A: still a half circle
    edge_gap = 10.0 - turns[1].poses()[:, 0].max()
    assert 0.55 <= edge_gap <= 0.75, edge_gap


def test_no_room_and_no_pull_back_means_no_arc():
    _, turns = _plan(LANES, pull=0.0)
    assert turns == {}
    _, turns = _plan(LANES, clear=lambda xy: xy[:, 0] < 9.0)    # an obstacle beyond x = 9
    assert turns == {}


def _drive(turn, start, v0, steps=1500, dt=0.02):
    """A base with the sim's acceleration limits (1 m/s², 2 rad/s²) and a 10 Hz tracker."""
    tracker = ArcTracker(turn)
    x, y, th = start
    v, w, cmd, path = v0, 0.0, (v0, 0.0), []
    for k in range(steps):
        if k % 5 == 0:
            cv, cw, state = tracker.command((x, y, th))
            if state != "driving":
                return state, k * dt, (x, y, th), np.array(path)
            cmd = (cv, cw)
        v += max(-dt, min(dt, cmd[0] - v))
        w += max(-2 * dt, min(2 * dt, cmd[1] - w))
        x, y, th = x + v * math.cos(th) * dt, y + v * math.sin(th) * dt, th + w * dt
        path.append((x, y))
    return "timeout", steps * dt, (x, y, th), np.array(path)


def test_the_tracker_drives_the_half_circle_in_about_pi_seconds():
    poses, turns = _plan(LANES)
    turn = turns[1]
    start = (turn.start[0] - 0.1, turn.start[1], 0.0)      # handed over 0.1 m before, moving
    state, t, end, path = _drive(turn, start, v0=0.45)
    assert state == "done"
    assert 2.6 <= t <= 4.0, t                              # stop-turn-drive-stop-turn: ~6.5 s
    assert abs(end[1] - turn.end[1]) < 0.1                 # on the next lane's line
    assert abs(math.remainder(end[2] - math.pi, 2 * math.pi)) < 0.35
    radius = np.hypot(path[:, 0] - turn.centre[0], path[:, 1] - turn.centre[1])
    assert radius.max() - turn.radius < 0.12, radius.max()  # never far outside the circle
    assert path[:, 0].max() <= turn.centre[0] + turn.radius + 0.12


def test_a_robot_far_off_the_circle_is_lost():
    _, turns = _plan(LANES)
    turn = turns[1]
    _, _, state = ArcTracker(turn).command((turn.centre[0] - 2.0, turn.centre[1], 0.0))
    assert state == "lost"


# The tree round a U-turn, on the kinematic fake (coordinator_fakes): two lanes of a
# 4 m square, the arc at x = 2.6 bulging to 3.05 (+0.47 of footprint and margin): room
# enough without a pull-back.
TWO_LANES = np.array([[0.7, 1.0, 0.0], [2.6, 1.0, 0.0], [2.6, 1.9, math.pi], [0.7, 1.9, math.pi]])


def _two_lanes(target, n):
    from coverage_nav.coordinator.interfaces import PlanAnswer
    if n:
        return PlanAnswer(True, np.zeros((0, 3)), "nothing left")
    return PlanAnswer(True, TWO_LANES.copy(), "two lanes")


def _mission(unmapped=None, odometry_age=None, precovered=()):
    from py_trees.common import Status
    from test_coordinator_tree import DT, make
    root, mission, world, planner, clock = make(
        planner_answer=_two_lanes, subarea_size=0.0, max_replans=1,
        world_kw={"drivable": True, "start": (0.3, 0.6, 0.0), "unmapped": unmapped})
    if odometry_age is not None:
        world.odometry_age = lambda: odometry_age
    for x, y in precovered:                          # as a headland leaves the lanes' ends
        world.coverage.add_pose(x, y, 0.0)
    xs = []
    for _ in range(600):
        root.tick_once()
        if root.status != Status.RUNNING:
            break
        world.step(DT)
        clock.t += DT
        xs.append(world.pose[0])
    assert root.status == Status.SUCCESS, mission.events
    return mission, world, np.array(xs)


def test_the_tree_drives_a_u_turn_as_an_arc_and_the_next_lane_without_stopping():
    mission, world, xs = _mission()
    assert mission.arcs_planned == 1 and mission.arcs_driven == 1, mission.events
    assert world.nudges >= 20                      # ~3 s of direct commands at 10 Hz
    assert 2.95 <= xs.max() <= 3.2, xs.max()       # round the half circle (r = 0.45), not beyond
    assert mission.poses_reached >= 3 and mission.poses_skipped_failed == 0
    # No goal was sent for the arc's end (B): the lanes' start, A, then the last lane's end.
    assert not any(abs(g[0] - 2.6) < 1e-6 and abs(g[1] - 1.9) < 1e-6 for g in world.sent), world.sent


def test_a_covered_lane_end_the_robot_drives_towards_is_kept_for_its_arc():
    # The headland covered the first lane's end (A) and the next lane's start (B): skipped,
    # the robot stopped where it was and turned twice to reach the next lane.
    mission, world, xs = _mission(precovered=[(2.6, 1.0), (2.4, 1.0), (2.6, 1.9), (2.4, 1.9)])
    assert mission.arcs_planned == 1 and mission.arcs_driven == 1, mission.events
    assert 2.95 <= xs.max() <= 3.2, xs.max()


def test_an_obstacle_on_the_arc_hands_the_u_turn_back_to_the_navigation():
    from coordinator_fakes import free_grid
    grid = free_grid()
    xs_, ys_ = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    box = (np.abs(xs_ - 3.35) < 0.1) & (np.abs(ys_ - 1.45) < 0.1)   # beyond the lane ends
    mission, world, xs = _mission(unmapped=box)
    assert mission.arcs_driven == 0
    assert any("arc blocked by an obstacle" in t for _, t in mission.events), mission.events
    assert mission.poses_reached >= 3 and xs.max() < 2.7       # stop, turn, go: never round


def test_stale_odometry_never_drives_an_arc():
    mission, world, xs = _mission(odometry_age=1.0)
    assert mission.arcs_driven == 0 and world.nudges == 0
    assert any("stale odometry" in t for _, t in mission.events), mission.events
    assert mission.poses_reached >= 3 and xs.max() < 2.7
