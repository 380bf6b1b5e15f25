"""The coordinator's rviz markers (coordinator.markers, /coverage_mission/markers): the area,
the sub-areas, the plan's poses, the next pose, the state and the footprint as lists of points
and colours; new only when a plan, a sub-area, the next pose or the state changes (the node
publishes on a new key, never per tick); the node's conversion keeps them as they are."""
import math

import numpy as np
import pytest
from py_trees.common import Status

from coordinator_fakes import AREA, Clock, FakePlanner, FakeWorld, free_grid
from coverage_nav.coordinator import markers as M
from coverage_nav.coordinator.bt.tree import create_root
from coverage_nav.coordinator.config import MissionConfig
from coverage_nav.coordinator.mission import MissionGoal, MissionState

SUBAREAS = [[[0, 0], [2, 0], [2, 4], [0, 4]], [[2, 0], [4, 0], [4, 4], [2, 4]]]
POSES = [[0.5, 0.5, 0.0], [1.5, 0.5, math.pi / 2], [1.5, 3.5, math.pi]]
FOOTPRINT = [[0.4, 0.42], [-0.4, 0.42], [-0.4, -0.42], [0.4, -0.42]]


def by_ns(specs):
    return {(s.ns, s.id): s for s in specs}


def xy(points):
    return [tuple(p[:2]) for p in points]


def test_static_markers_outline_the_area_subareas_plan_and_footprint():
    specs = by_ns(M.static_markers(AREA, SUBAREAS, 1, POSES, FOOTPRINT))
    area = specs["coverage_area", 0]
    assert area.kind == M.LINE_STRIP and area.frame == ""
    assert xy(area.points) == [tuple(p) for p in AREA + AREA[:1]]          # closed
    for i, poly in enumerate(SUBAREAS):
        s = specs["subareas", i]
        assert s.kind == M.LINE_STRIP and xy(s.points) == [tuple(p) for p in poly + poly[:1]]
    assert specs["subareas", 1].colour == M.CURRENT_SUBAREA_COLOUR
    assert specs["subareas", 0].colour == M.SUBAREA_COLOUR
    pts = specs["plan_poses", 0]
    assert pts.kind == M.POINTS and xy(pts.points) == [tuple(p[:2]) for p in POSES]
    ticks = np.asarray(specs["plan_headings", 0].points)[:, :2].reshape(-1, 2, 2)
    assert specs["plan_headings", 0].kind == M.LINE_LIST and len(ticks) == len(POSES)
    for (start, end), (x, y, yaw) in zip(ticks, POSES):
        assert start == pytest.approx([x, y])
        assert end - start == pytest.approx(M.TICK_LENGTH * np.array([math.cos(yaw), math.sin(yaw)]))
    fp = specs["footprint", 0]
    assert fp.frame == "base_link" and xy(fp.points) == [tuple(p) for p in FOOTPRINT + FOOTPRINT[:1]]
    assert all(len(s.colour) == 4 and all(0 <= c <= 1 for c in s.colour) for s in specs.values())


def test_nothing_drawn_from_empty_or_non_finite_input():
    assert M.static_markers(None, [], 0, np.zeros((0, 3))) == []
    bad = [[0, 0], [float("nan"), 1], [1, 1]]
    specs = by_ns(M.static_markers(bad, [bad, SUBAREAS[0]], 0, [[1, 1, 0], [float("inf"), 0, 0]]))
    assert set(specs) == {("subareas", 1), ("plan_poses", 0), ("plan_headings", 0)}
    assert len(specs["plan_poses", 0].points) == 1
    assert all(math.isfinite(v) for s in specs.values() for p in s.points for v in p)


def test_progress_markers_show_the_next_pose_and_the_state():
    specs = by_ns(M.progress_markers(AREA, POSES, 1, "driving", 0, 2))
    arrow = specs["next_pose", 0]
    assert arrow.kind == M.ARROW and arrow.pose[:2] == (1.5, 0.5) and arrow.pose[3] == pytest.approx(math.pi / 2)
    text = specs["state", 0]
    assert text.kind == M.TEXT and text.text == "driving  sub-area 1/2  pose 2/3"
    assert text.pose[0] == 0.0 and text.pose[1] > 4.0          # above the area's top-left corner
    done = by_ns(M.progress_markers(AREA, POSES, 3, "done", 2, 2))
    assert ("next_pose", 0) not in done and done["state", 0].text.startswith("done  sub-area 2/2")
    assert by_ns(M.progress_markers(None, [], 0, "", 0, 0))["state", 0].text == "idle"


def test_yaw_quaternion_is_unit_and_about_z():
    for yaw in (0.0, 1.0, -2.5, math.pi):
        q = M.yaw_quaternion(yaw)
        assert sum(v * v for v in q) == pytest.approx(1.0) and q[:2] == (0.0, 0.0)
        assert 2 * math.atan2(q[2], q[3]) == pytest.approx(yaw)


def test_keys_change_with_plans_subareas_poses_and_states_not_per_tick():
    """A whole mission of the tree (four sub-areas): the markers are new on far fewer ticks
    than the tree ticks, the static part once per plan or sub-area."""
    clock = Clock()
    grid = free_grid()
    cfg = MissionConfig(blocked_wait=2.0, pose_timeout=20.0, lane_offset=0.42, pass_distance=0.35,
                        drive_runs=False, turn_clearance=0.0, headland=False)
    mission = MissionState(MissionGoal(np.asarray(AREA, float), "boustrophedon", "move_base", 2.0),
                           grid, cfg, clock=clock)
    world = FakeWorld(grid)
    root = create_root(mission, FakePlanner(grid), world, world)
    keys, ticks = [], 0
    for ticks in range(1, 20000):
        root.tick_once()
        keys.append(M.marker_keys(mission))
        if root.status != Status.RUNNING:
            break
        world.step(0.1)
        clock.t += 0.1
    assert root.status == Status.SUCCESS and mission.subarea_count == 4
    new = [k for a, k in zip([None] + keys, keys) if k != a]
    new_static = [k for a, k in zip([None] + keys, keys) if a is None or k[0] != a[0]]
    assert len(new) < ticks / 3
    # Each plan and each sub-area change shows (the first tick too); nothing else does.
    assert len(mission.plans) + mission.subarea_count <= len(new_static) <= 2 * (len(mission.plans) + mission.subarea_count) + 2
    # Every new next pose and every state is shown.
    assert {k[1][2] for k in keys} == {k[1][2] for k in new}
    assert {k[1][0] for k in keys} == {k[1][0] for k in new}
    specs = by_ns(M.mission_markers(mission, "succeeded", FOOTPRINT))
    assert len([k for k in specs if k[0] == "subareas"]) == 4 and specs["state", 0].text.startswith("succeeded")


def test_node_converts_each_spec_as_it_is():
    rospy = pytest.importorskip("rospy")
    pytest.importorskip("visualization_msgs.msg")
    from visualization_msgs.msg import Marker

    from coverage_nav.ros.coordinator_node import marker_msg
    specs = M.static_markers(AREA, SUBAREAS, 0, POSES, FOOTPRINT) + M.progress_markers(AREA, POSES, 0, "driving", 0, 2)
    kinds = {M.LINE_STRIP: Marker.LINE_STRIP, M.LINE_LIST: Marker.LINE_LIST, M.POINTS: Marker.POINTS,
             M.ARROW: Marker.ARROW, M.TEXT: Marker.TEXT_VIEW_FACING}
    for s in specs:
        mk = marker_msg(s, "map", rospy.Time(0))
        assert (mk.ns, mk.id, mk.type, mk.action, mk.text) == (s.ns, s.id, kinds[s.kind], Marker.ADD, s.text)
        assert mk.header.frame_id == (s.frame or "map")
        assert [(p.x, p.y, p.z) for p in mk.points] == list(s.points)
        assert (mk.color.r, mk.color.g, mk.color.b, mk.color.a) == pytest.approx(s.colour)
        assert (mk.scale.x, mk.scale.y, mk.scale.z) == pytest.approx(s.scale)
        q = mk.pose.orientation
        assert q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2 == pytest.approx(1.0)
        assert (mk.pose.position.x, mk.pose.position.y) == pytest.approx(s.pose[:2])
