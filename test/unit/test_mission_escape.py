"""GiveWay's escape drive keeps in its room (coordinator.motion.escape.Room): the footprint in
the area, the centre the inscribed radius (0.42 m) inside it and 0.45 m from obstacles
that only the costmap has (a box the map lacks); a pose pre-empted too often is skipped."""
import math
import os
import sys
from types import SimpleNamespace

import numpy as np
import pytest
from py_trees.common import Status

sys.path.insert(0, os.path.dirname(__file__))
from coordinator_fakes import AREA, free_grid  # noqa: E402
from test_mission_give_way import alone, person, tick  # noqa: E402

from coverage_nav.coordinator.motion.escape import ObstacleField, Room  # noqa: E402

BOX = (2.1, 2.9, 1.9, 2.5)            # x0, x1, y0, y1 (m): unmapped, in the costmap only


def box_mask(grid, box=BOX):
    iy, ix = np.mgrid[:grid.height, :grid.width]
    x, y = grid.cell_to_world(ix, iy)
    return (x >= box[0]) & (x <= box[1]) & (y >= box[2]) & (y <= box[3])


def box_distance(xy, box=BOX) -> float:
    dx = max(box[0] - xy[0], 0.0, xy[0] - box[1])
    dy = max(box[2] - xy[1], 0.0, xy[1] - box[3])
    return math.hypot(dx, dy)


def test_room_refuses_the_edge_band_and_the_costmap_box_but_lets_a_pose_there_get_out():
    grid = free_grid(9.0, origin=(-2.5, -2.5))
    room = Room(AREA, 0.40, 0.42, 0.05, 0.42, 0.45, ObstacleField(grid, box_mask(grid)))
    b = room.bounds((2.0, 1.0), 0.0)
    assert (b.out, b.depth, b.clear) == pytest.approx((0.05, 0.42, 0.45), abs=1e-5)
    assert room.fits((2.0, 1.0), 0.0, b)
    assert not room.fits((2.0, 0.40), 0.0, b)           # centre 0.40 m from the edge
    assert room.fits((2.0, 0.45), math.pi / 2, b)
    assert not room.fits((2.0, 0.45), math.pi / 4, b)    # corner 0.13 m out
    assert not room.fits((2.0, 1.50), 0.0, b)           # 0.40 m below the box
    assert room.fits((2.0, 1.40), 0.0, b)
    # Already 0.3 m from the edge: may go on at that depth or deeper, no shallower.
    near = room.bounds((2.0, 0.30), math.pi / 2)
    assert room.fits((2.5, 0.30), math.pi / 2, near) and room.fits((2.0, 0.6), math.pi / 2, near)
    assert not room.fits((2.0, 0.25), math.pi / 2, near)


def escape_run(start, walk, costmap=True, seconds=10.0):
    """GiveWay alone (FakeWorld) with the costmap box; (depth, footprint out, box distance)
    at their worst over the run, and the world."""
    gw, mission, world, clock = alone([person(*walk)], start=start)
    world.obstacles = (lambda: box_mask(mission.grid)) if costmap else (lambda: None)
    room = Room(AREA, 0.40, 0.42, 0.05, 0.42, 0.45)
    worst = [math.inf, 0.0, math.inf]
    for _ in range(int(round(seconds / 0.1))):
        tick(gw, world, clock, 0.1)
        xy, yaw = world.pose[:2], world.pose[2]
        worst = [min(worst[0], room.area.depth(xy)), max(worst[1], room.outside(xy, yaw)),
                 min(worst[2], box_distance(xy))]
    return worst, gw, world


def test_escape_up_towards_the_costmap_box_keeps_its_clearance():
    # The person comes along y = 1.2 from the right; the robot, 0.2 m above its line, has
    # the box 0.5 m above it: it gets off the line up and to the left, past the box.
    walk = ([7.0, 1.2], [-6.0, 1.2])
    (depth, out, clear), gw, world = escape_run((2.0, 1.4, 0.0), walk)
    assert gw.events == 1 and world.collisions == 0
    assert clear >= 0.45 - 0.02 and depth >= 0.42 - 0.02 and out <= 0.05
    # Facing the box it keeps clear of it too. (It turns in place there and is caught:
    # turning, it drifts into the box's clearance band and may not go on along it.)
    (_, _, clear), _, _ = escape_run((2.0, 1.4, math.pi / 2), walk)
    assert clear >= 0.45 - 0.02
    # Without the costmap's obstacles it drives into the box's clearance, 0.27 m from it.
    (_, _, blind), _, _ = escape_run((2.0, 1.4, math.pi / 2), walk, costmap=False)
    assert blind < 0.3


def test_escape_near_the_edge_keeps_the_inscribed_radius_inside():
    # 0.25 m below the person's line and 0.75 m from the bottom edge: its own side has no
    # room; it gets out of the way upwards and never nearer the edge than 0.42 m.
    (depth, out, _), gw, world = escape_run((2.0, 0.75, 0.0), ([7.0, 1.0], [-6.0, 1.0]), costmap=False)
    assert gw.events >= 1 and world.collisions == 0
    assert depth >= 0.42 - 0.02 and out <= 0.05


def test_a_pose_pre_empted_max_preempts_times_is_skipped_once_the_track_passed():
    # A threat standing in front of the robot comes and goes (a box taken for a walker):
    # each time the pose being driven is pre-empted; the third time it is skipped.
    threat = SimpleNamespace(id=3, position=np.array([3.0, 2.0]), velocity=np.array([-1.0, 0.0]), radius=0.3)
    tracks = []
    gw, mission, world, clock = alone([], start=(1.5, 2.0, 0.0), tracks=tracks)
    mission.set_plan([[3.0, 3.0, 0.0], [3.0, 1.0, 0.0]])
    for k in range(1, 4):
        mission.nav_goal = mission.poses[mission.pose_index]      # DrivePose drives it
        tracks[:] = [threat]
        assert Status.RUNNING in tick(gw, world, clock, 0.5)
        tracks[:] = []
        assert tick(gw, world, clock, 0.5)[-1] == Status.FAILURE
        assert mission.pose_index == (0 if k < 3 else 1), k
    assert mission.poses_skipped_give_way == 1 and mission.poses_skipped == 1
    assert any("pre-empted 3 times, skipped" in text for _, text in mission.events)
    # While the planner works (no goal out) nothing is counted.
    mission.nav_goal = None
    tracks[:] = [threat]
    tick(gw, world, clock, 0.5)
    assert mission.give_way_preempts == {(3.0, 3.0): 3}


def test_the_drive_towards_the_edge_is_never_faster_than_stops_it_in_the_room():
    # Facing the bottom edge: the centre may go down to y = 0.42; going on for the latency
    # (the pose's age and a tick), then braking at 0.8 m/s², it stops in the 0.25-0.3 m left.
    gw, mission, world, clock = alone([], start=(2.0, 0.7, -math.pi / 2))
    pose = world.pose
    v = gw._braked(pose, 0.9)
    lat = gw.latency()
    assert 0.3 <= lat <= 0.5
    assert 0.2 <= v * lat + v * v / (2 * 0.8) <= 0.3 and 0.25 < v < 0.5
    assert gw._braked(pose, -0.9) == pytest.approx(-0.9)                  # backwards: room
    assert gw._braked((2.0, 0.43, -math.pi / 2), 0.9) == 0.0
    assert gw._braked((2.0, 2.0, -math.pi / 2), 0.9) == pytest.approx(0.9)
