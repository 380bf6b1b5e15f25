"""ROS-free mission cores: sub-area tiling, re-plan targets (gap growing), pose skipping,
corner flags and the coordinator config."""
import math
import os

import numpy as np
import pytest
import yaml
from shapely.geometry import Polygon
from shapely.ops import unary_union

from coverage_nav.coordinator.config import MissionConfig
from coverage_nav.coordinator.stages import runs
from coverage_nav.coordinator.stages.area_maps import edge_distance
from coverage_nav.coordinator.stages.coverage_gain import pose_new_cells, sweep_new_cells
from coverage_nav.coordinator.stages.plan_requests import target_parts
from coverage_nav.coordinator.stages.replan_targets import grow_gaps, uncovered
from coverage_nav.coordinator.stages.subareas import split_area
from coverage_nav.coordinator.stages.turn_room import approach_pose, corner_flags, drivable_poses
from coverage_nav.geometry import PolygonError

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SQUARE = [[0, 0], [10, 0], [10, 10], [0, 10]]


def _union_area(subs):
    return unary_union([s.shape for s in subs]).area


def test_square_cut_into_tiles_in_snake_order_from_the_start_corner():
    subs = split_area(SQUARE, 5.0, start=(1, 1))
    assert [(s.row, s.col) for s in subs] == [(0, 0), (0, 1), (1, 1), (1, 0)]
    assert all(abs(s.shape.area - 25.0) < 1e-9 for s in subs)
    subs = split_area(SQUARE, 5.0, start=(9, 9))
    assert (subs[0].row, subs[0].col) == (1, 1)


def test_tiles_cover_the_polygon_exactly_without_overlap():
    area = [[3, 1.5], [17, 1.5], [17, 14.5], [3, 14.5]]
    subs = split_area(area, 5.0)
    assert abs(_union_area(subs) - Polygon(area).area) < 1e-6
    assert abs(sum(s.shape.area for s in subs) - Polygon(area).area) < 1e-6


def test_slivers_join_a_neighbour():
    # 10.5 m wide with 5 m tiles: the 0.5 m strip (2.5 m²) is a sliver.
    subs = split_area([[0, 0], [10.5, 0], [10.5, 10], [0, 10]], 5.0)
    assert len(subs) == 4
    assert min(s.shape.area for s in subs) >= 25.0
    assert abs(_union_area(subs) - 105.0) < 1e-6


def test_non_convex_area_tiles_follow_its_shape():
    c_shape = [[0, 0], [10, 0], [10, 2], [2, 2], [2, 8], [10, 8], [10, 10], [0, 10]]
    subs = split_area(c_shape, 4.5)
    assert abs(_union_area(subs) - Polygon(c_shape).area) < 1e-6
    assert all(s.shape.within(Polygon(c_shape).buffer(1e-6)) for s in subs)
    # Row after row, each row entered from the end nearer the last tile.
    assert [s.row for s in subs] == sorted(s.row for s in subs)
    # 10 m / 4.5 m: two tiles of 5 m each way (not 4.5 + 4.5 + a 1 m strip).
    assert [(s.row, s.col) for s in split_area(c_shape, 4.5, start=(9, 1))] == [
        (0, 1), (0, 0), (1, 0), (1, 1)]


def test_tiles_are_equal_and_nearest_to_the_asked_size():
    # 6.5 m with 5 m tiles: one tile (the old 5 m + 1.5 m cut gave a strip of turns);
    # 13 m: three of 4.33 m; 12 m: two of 6 m.
    assert len(split_area([[0, 0], [6.5, 0], [6.5, 6.5], [0, 6.5]], 5.0)) == 1
    subs = split_area([[0, 0], [13, 0], [13, 12], [0, 12]], 5.0)
    assert len(subs) == 6
    assert all(abs(s.shape.area - 13.0 / 3 * 6.0) < 1e-9 for s in subs)


def test_zero_or_huge_size_is_one_subarea():
    assert len(split_area(SQUARE, 0.0)) == 1
    assert len(split_area(SQUARE, 50.0)) == 1


def test_bad_polygon_is_refused():
    with pytest.raises(PolygonError):
        split_area([[0, 0], [1, 1]], 5.0)


def _blank(n=100):
    return np.zeros((n, n), bool)


def test_thin_gap_grows_to_the_footprint_width_and_wide_gap_stays():
    g = _blank()
    g[10:13, 10:40] = True            # 3 cells wide: thinner than 20
    g[50:90, 50:90] = True            # 40 x 40: plannable as it is
    out = grow_gaps(g, np.ones_like(g), min_width_px=20.0, min_cells=1)
    assert (out[50:90, 50:90] == g[50:90, 50:90]).all()
    assert out[45:, :].sum() == g[45:, :].sum(), "the wide gap is not grown"
    col = out[:, 25]
    assert 19 <= col.sum() <= 23, "the strip is about the footprint wide now"
    assert out[g].all()


def test_growth_stays_in_allowed_cells_and_crumbs_are_dropped():
    g = _blank()
    g[5, 5] = True                    # a crumb
    g[40:42, 40:42] = True            # four cells, thin
    allowed = np.ones_like(g)
    allowed[:, :40] = False
    out = grow_gaps(g, allowed, min_width_px=10.0, min_cells=3)
    assert not out[5, 5]
    assert out[40:42, 40:42].all() and not out[:, :40].any() and out.sum() > 4


def test_uncovered_excludes_covered_and_excluded():
    region, covered, excluded = _blank(10), _blank(10), _blank(10)
    region[2:8, 2:8] = True
    covered[2:8, 2:5] = True
    excluded[7, 7] = True
    out = uncovered(region, covered, excluded)
    assert out.sum() == 6 * 3 - 1


def test_pose_new_cells_counts_what_a_disc_adds():
    todo = _blank(100)
    todo[:, 50:] = True               # right half still to cover
    new, total = pose_new_cells(todo.shape, 0.05, (0.0, 0.0), (2.5, 2.5), 0.5, todo)
    assert abs(total - math.pi * 100) < 20
    assert abs(new - total / 2) < 15
    assert pose_new_cells(todo.shape, 0.05, (0, 0), (50.0, 50.0), 0.5, todo) == (0, 0)


def test_sweep_new_cells_counts_the_band_along_a_segment():
    todo = _blank(100)
    todo[:, 50:] = True               # right half still to cover
    # A 3 m segment along y = 2.5 from x = 1 to 4, radius 0.5: a 3 x 1 m band and two half discs.
    new, total = sweep_new_cells(todo.shape, 0.05, (0.0, 0.0), (1.0, 2.5), (4.0, 2.5), 0.5, todo)
    band = (3.0 * 1.0 + math.pi * 0.25) / 0.0025
    assert abs(total - band) < 30
    assert abs(new - (1.5 * 1.0 + math.pi * 0.25 / 2) / 0.0025) < 30     # x from 2.5 on
    # Between its end discs: the 3 x 1 m band less a half disc at each end; to cover, x from 2.5 on.
    new, total = sweep_new_cells(todo.shape, 0.05, (0.0, 0.0), (1.0, 2.5), (4.0, 2.5), 0.5, todo, end_radius=0.5)
    assert abs(total - (3.0 - math.pi / 4) / 0.0025) < 30 and abs(new - (1.5 - math.pi / 8) / 0.0025) < 30
    # A segment of no length is the disc.
    assert sweep_new_cells(todo.shape, 0.05, (0, 0), (2.5, 2.5), (2.5, 2.5), 0.5, todo) == \
        pose_new_cells(todo.shape, 0.05, (0, 0), (2.5, 2.5), 0.5, todo)


def test_corner_flags_mark_turns_and_ends_only():
    lane = [(x, 0.0, 0.0) for x in np.arange(0, 3.01, 0.5)] + [(3.0, 1.0, math.pi / 2),
                                                              (2.5, 1.0, math.pi), (2.0, 1.0, math.pi)]
    flags = corner_flags(np.asarray(lane), 0.5)
    assert flags[0] and flags[-1]
    assert not flags[1:6].any()
    assert flags[6] and flags[7], "the lane end and the turn-around pose"
    # A pose whose heading disagrees with the way on must be reached exactly.
    odd = np.array([(0, 0, 0), (1, 0, 1.5), (2, 0, 0), (3, 0, 0)], float)
    assert corner_flags(odd, 0.5).tolist() == [True, True, False, True]


def test_config_yaml_sets_exactly_the_declared_parameters():
    with open(os.path.join(ROOT, "config", "coordinator.yaml")) as f:
        doc = yaml.safe_load(f)["mission"]
    from coverage_nav.coordinator.config import ROBOT_FIELDS
    from coverage_nav.robot_config import load_robot_config
    declared = set(MissionConfig.__dataclass_fields__)
    assert set(doc) == declared - set(ROBOT_FIELDS)
    cfg = MissionConfig.from_dict(doc)
    defaults = MissionConfig()
    # The file and the declared defaults agree (one place for a default's value).
    assert {k: getattr(cfg, k) for k in declared} == {k: getattr(defaults, k) for k in declared}
    robot = load_robot_config()
    assert (cfg.coverage_radius, cfg.robot_circumradius) == (robot.coverage_radius, robot.circumradius)
    assert (cfg.robot_half_length, cfg.robot_half_width) == (robot.half_length, robot.half_width)
    # Lanes keep at least the planner's default radius (the footprint's half width) off the edge.
    assert robot.half_width < cfg.lane_offset == cfg.robot_radius <= robot.half_width + 0.15


def test_config_yaml_give_way_and_tracker_sections_are_the_declared_defaults():
    from dataclasses import asdict
    from coverage_nav.coordinator.bt.give_way import GiveWayConfig
    from coverage_nav.perception.tracks import TrackerConfig
    from coverage_nav.ros.moving_obstacles import FEED_DEFAULTS
    with open(os.path.join(ROOT, "config", "coordinator.yaml")) as f:
        doc = yaml.safe_load(f)
    assert doc["mission"]["give_way"] is MissionConfig().give_way is False
    from coverage_nav.coordinator.config import GIVE_WAY_ROBOT_FIELDS, give_way_config
    assert doc["give_way"] == {k: v for k, v in asdict(GiveWayConfig()).items() if k not in GIVE_WAY_ROBOT_FIELDS}
    assert give_way_config(doc["give_way"]) == GiveWayConfig()
    assert doc["moving_obstacles"] == {**FEED_DEFAULTS, **asdict(TrackerConfig())}
    with pytest.raises(ValueError, match="give_way_horizn"):
        GiveWayConfig.from_dict({"give_way_horizn": 2.0})


def test_config_typo_is_refused_by_name():
    with pytest.raises(ValueError, match="blocked_wiat"):
        MissionConfig.from_dict({"blocked_wiat": 2.0})


def test_turn_room_moves_corner_poses_off_the_walls_only():
    from coverage_nav.coordinator.stages.turn_room import corner_flags, keep_turn_room
    area = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]
    # A lane along the bottom wall, a turn at its end near the right wall, the next lane.
    poses = np.array([[0.55, 0.55, 0.0], [3.0, 0.55, 0.0], [9.45, 0.55, np.pi / 2],
                      [9.45, 1.35, np.pi], [5.0, 1.35, np.pi], [5.0, 5.0, 0.0]])
    corners = corner_flags(poses, 0.5)
    out = keep_turn_room(poses, corners, area, 0.68)
    assert np.allclose(out[1], poses[1]) and np.allclose(out[4], poses[4])   # passed: untouched
    assert np.allclose(out[0, :2], [0.68, 0.68])                             # area corner: both walls
    assert np.allclose(out[2, :2], [9.32, 0.68])
    assert np.allclose(out[3, :2], [9.32, 1.35])                             # one wall
    assert np.allclose(out[5], poses[5])                                     # far from walls
    assert np.allclose(out[:, 2], poses[:, 2])                                # headings as planned
    # Clockwise polygons and clearance 0 too.
    assert np.allclose(keep_turn_room(poses, corners, area[::-1], 0.68), out)
    assert np.allclose(keep_turn_room(poses, corners, area, 0.0), poses)
    # corner_clearance: more room in the area's corners only (two walls to turn between).
    roomy = keep_turn_room(poses, corners, area, 0.68, corner_clearance=0.8)
    assert np.allclose(roomy[0, :2], [0.8, 0.8]) and np.allclose(roomy[2, :2], [9.2, 0.8])
    assert np.allclose(roomy[3, :2], [9.32, 1.35])                           # one wall: 0.68
    # Two nearly collinear edges (a wall bending by 20 degrees) are not a corner.
    bent = [[0.0, 0.0], [5.0, 0.0], [10.0, 10 * np.tan(np.radians(20)) - 5 * np.tan(np.radians(20))],
            [10.0, 10.0], [0.0, 10.0]]
    one = keep_turn_room(np.array([[5.0, 0.3, 0.0]]), np.ones(1, bool), bent, 0.68, corner_clearance=0.8)
    assert one[0, 1] < 0.75


def test_a_pose_at_the_edge_reached_from_afar_is_approached_off_the_edge():
    from coverage_nav.coordinator.mission import MissionGoal, MissionState
    area = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    m = MissionState(MissionGoal(area, "boustrophedon", "move_base", 5.0), None,
                     MissionConfig(turn_clearance=0.72, approach_distance=1.5))
    stop = approach_pose(m, [4.5, 0.58, 0.0], (0.7, 5.0, 0.0))
    assert np.allclose(stop, [4.5, 0.72, 0.0])
    assert approach_pose(m, [4.5, 0.58, 0.0], (3.5, 0.58, 0.0)) is None     # near: along the lane
    assert np.allclose(approach_pose(m, [4.5, 0.58, 0.0], (4.1, 1.5, 0.0)), [4.5, 0.72, 0.0])  # near, steep
    assert approach_pose(m, [4.5, 3.0, 0.0], (0.7, 8.0, 0.0)) is None       # off the edge already
    # Far, but in the wall's band and along it (a headland run): no stop off the edge
    # (the robot drove the run diagonally to it); from farther off the wall it is one.
    assert approach_pose(m, [4.5, 0.5, 0.0], (1.3, 0.52, 0.0)) is None
    assert approach_pose(m, [4.5, 0.5, 0.0], (1.3, 0.72, 0.0)) is None
    assert np.allclose(approach_pose(m, [4.5, 0.5, 0.0], (1.3, 1.0, 0.0)), [4.5, 0.72, 0.0])
    assert approach_pose(m, [4.5, 0.58, 0.0], None) is None


def test_target_parts_split_scattered_leftovers_largest_first():
    t = np.zeros((40, 40), bool)
    t[0:10, 0:3] = True        # 30 cells
    t[20:22, 30:40] = True     # 20 cells
    t[35, 35] = True           # 1 cell
    parts = target_parts(t, 6)
    assert [int(p.sum()) for p in parts] == [30, 20, 1]
    assert not (parts[0] & parts[1]).any()
    capped = target_parts(t, 2)
    assert [int(p.sum()) for p in capped] == [30, 21]
    assert len(target_parts(t[:10, :5], 6)) == 1


def test_edge_distance_and_inward_normal_either_orientation():
    from coverage_nav.coordinator.mission import MissionGoal, MissionState
    area = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    for ring in (area, area[::-1]):
        m = MissionState(MissionGoal(ring, "boustrophedon", "move_base", 5.0), None, MissionConfig())
        d, n = edge_distance(m.goal.area, (4.0, 0.4))
        assert abs(d - 0.4) < 1e-9 and np.allclose(n, [0.0, 1.0])
        d, n = edge_distance(m.goal.area, (9.7, 5.0))
        assert abs(d - 0.3) < 1e-9 and np.allclose(n, [-1.0, 0.0])


def test_turn_room_heads_each_pose_for_the_next():
    from coverage_nav.coordinator.mission import MissionGoal, MissionState
    area = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    m = MissionState(MissionGoal(area, "boustrophedon", "move_base", 5.0), None,
                     MissionConfig(jog_tolerance=0.0))
    poses = np.array([[2.0, 2.0, 0.0], [2.6, 2.0, 0.79], [2.65, 2.0, 0.0], [4.0, 2.0, 1.57], [4.0, 3.0, 1.0]])
    out = drivable_poses(m, poses)
    assert np.allclose(out[:4, 2], [0.0, 0.0, 0.0, np.pi / 2]) and out[4, 2] == 1.0


def test_target_parts_cut_an_l_of_leftovers_into_squares():
    t = np.zeros((100, 100), bool)
    t[0:4, :] = True            # along the bottom wall
    t[:, 0:4] = True            # and the left one: one L-shaped part
    assert len(target_parts(t, 20)) == 1
    parts = target_parts(t, 20, 50)
    assert len(parts) == 3 and sum(int(p.sum()) for p in parts) == int(t.sum())


def test_simplify_drops_jogs_and_collinear_poses_keeps_turns():
    from coverage_nav.coordinator.stages.turn_room import simplify
    lane = np.array([[0.0, 0.0, 0], [1.0, 0.0, 0], [1.05, 0.05, 0], [2.0, 0.05, 0], [3.0, 0.0, 0],
                     [3.0, 1.0, 0], [0.0, 1.0, 0]])
    out = simplify(lane, 0.08)
    assert np.allclose(out[:, :2], [[0, 0], [3, 0], [3, 1], [0, 1]])
    back = np.array([[0.0, 0.0, 0], [2.0, 0.0, 0], [1.0, 0.0, 0]])       # a pose going back stays
    assert len(simplify(back, 0.08)) == 3


def test_unstick_drives_off_the_edge_the_way_the_robot_faces_then_stops():
    from py_trees.common import Status

    from coverage_nav.coordinator.bt.unstick import Unstick
    from coverage_nav.coordinator.mission import MissionGoal, MissionState
    area = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    t = [0.0]
    m = MissionState(MissionGoal(area, "boustrophedon", "move_base", 5.0), None, MissionConfig(),
                     clock=lambda: t[0])

    class Nav:
        cmds = []

        def nudge(self, v, w):
            self.cmds.append((v, w))

    class World:
        pose = (4.0, 0.40, -np.pi / 2)          # facing the bottom wall, in its inscribed zone

        def robot_pose(self):
            return self.pose

    nav, world = Nav(), World()
    leaf = Unstick("Unstick", m, nav=nav, world=world)
    leaf.initialise()
    assert leaf.update() == Status.RUNNING and nav.cmds[-1][0] < 0          # backs off
    world.pose = (4.0, 0.71, -np.pi / 2)
    assert leaf.update() == Status.SUCCESS and nav.cmds[-1] == (0.0, 0.0)   # out: stopped
    world.pose = (4.0, 0.40, np.pi / 2)
    leaf.initialise()
    assert leaf.update() == Status.RUNNING and nav.cmds[-1][0] > 0          # forward
    t[0] = 10.0
    assert leaf.update() == Status.SUCCESS                                    # gives up in time
    world.pose = (5.0, 5.0, 0.0)
    leaf.initialise()
    assert leaf.update() == Status.SUCCESS                                    # not stuck: nothing


def _lanes(x0, x1, y0, y1, spacing):
    """A back-and-forth trajectory (x, y, yaw) over a rectangle, samples 0.05 m apart."""
    rows = []
    for k, y in enumerate(np.arange(y0, y1 + 1e-9, spacing)):
        xs = np.arange(x0, x1 + 1e-9, 0.05)
        xs = xs if k % 2 == 0 else xs[::-1]
        rows.append(np.c_[xs, np.full_like(xs, y), np.zeros_like(xs)])
    return np.vstack(rows)


def test_reachable_coverage_leaves_the_unmapped_box_out():
    from coverage_nav.evaluation.mission_report import reachable_coverage_percent, truth_grid
    from coverage_nav.world import load_world
    world = load_world(os.path.join(ROOT, "maps", "obstacle.world.yaml"))
    grid = truth_grid(world)
    box = grid.data[world.map.data < 50] >= 50          # cells the map lacks, now occupied
    assert 2.0 <= box.sum() * grid.resolution ** 2 <= 2.6   # the 1.5 m x 1.5 m box
    # Lanes over the whole square (through the box, as a sim would not allow) cover all of
    # the reachable part; over the left half, about half of it.
    whole = _lanes(0.45, 9.55, 0.45, 9.55, 0.9)
    assert reachable_coverage_percent(world, world.area, whole, 0.40, 0.58) >= 99.5
    half = _lanes(0.45, 4.4, 0.45, 9.55, 0.9)
    assert 45.0 <= reachable_coverage_percent(world, world.area, half, 0.40, 0.58) <= 55.0


def test_a_robot_off_the_line_of_a_run_joins_it_at_its_first_pose():
    from coverage_nav.coordinator.mission import MissionGoal, MissionState
    area = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    m = MissionState(MissionGoal(area, "boustrophedon", "move_base", 5.0), None, MissionConfig())
    # A wall pass down x = 0.5 after a turn at (0.72, 5.0).
    m.set_plan(np.array([[0.72, 5.0, -1.57], [0.5, 4.2, -1.57], [0.5, 2.0, -1.57], [0.5, 1.3, -1.57],
                         [0.72, 0.72, 0.0]]))
    assert not m.corners[1] and runs.run_end(m, 1, (0.6, 4.5))[1] == 1.3
    assert runs.off_run(m, 1, (0.70, 4.6, -1.57))        # 0.2 m off x = 0.5
    assert not runs.off_run(m, 1, (0.55, 4.6, -1.57))    # 0.05 m off
    # Joined: near the pose, on the line before it, or past it; not 0.2 m off before it.
    assert runs.joined_run(m, 1, (0.60, 4.3)) and runs.joined_run(m, 1, (0.53, 4.6))
    assert runs.joined_run(m, 1, (0.7, 4.1))
    assert not runs.joined_run(m, 1, (0.72, 4.4))
    # The run down the wall ends at (0.5, 1.3), where the path bends towards the corner
    # turn: that pose is driven to (joined on the outgoing line), not passed 0.5 m early.
    assert runs.bends_at(m, 3) and not runs.bends_at(m, 2)
    assert not runs.joined_run(m, 3, (0.5, 1.8)) and runs.joined_run(m, 3, (0.5, 1.38))


def test_turn_room_rejoins_the_line_far_enough_for_a_shallow_way_to_a_moved_corner():
    # simple's south-east sub-area headland: along the south wall 0.53 m off it to the
    # corner, whose turn pose moves to 0.74 m off both walls. The pose where the robot
    # leaves the line must be far enough back for the way to the turn to stay within
    # rejoin_angle of the wall (at 0.8 m it was 20 deg: the robot stood there).
    import math
    from coverage_nav.coordinator.stages.turn_room import rejoin_lanes
    planned = np.array([[5.0, 0.53, 0.0], [9.47, 0.53, 1.57], [9.47, 5.0, 1.57]])
    moved = np.array([[5.0, 0.66, 0.0], [9.26, 0.74, 1.57], [9.34, 5.0, 1.57]])
    out = rejoin_lanes(planned, moved, 0.8, 0.15)
    i = int(np.argmin(np.hypot(out[:, 0] - 9.26, out[:, 1] - 0.74)))
    before = out[i - 1]
    assert abs(before[1] - 0.53) < 1e-9, "back on the planned line"
    steep = math.atan2(0.74 - 0.53, 9.26 - before[0])
    assert steep == pytest.approx(0.15, abs=1e-6) and 9.26 - before[0] >= 1.3
    # The far end of the next run, moved 0.13 m sideways: 0.86 m back.
    j = int(np.argmin(np.hypot(out[:, 0] - 9.34, out[:, 1] - 5.0)))
    assert out[j - 1][1] == pytest.approx(5.0 - 0.13 / math.tan(0.15), abs=1e-6)
    # No bound on the angle: the old 0.8 m.
    old = rejoin_lanes(planned, moved, 0.8)
    k = int(np.argmin(np.hypot(old[:, 0] - 9.26, old[:, 1] - 0.74)))
    assert old[k - 1][0] == pytest.approx(9.47 - 0.8)


def test_best_disc_gain_is_the_most_any_pose_adds():
    from coverage_nav.coordinator.stages.coverage_gain import best_disc_gain, pose_new_cells
    todo = np.zeros((80, 80), bool)
    todo[40:43, 10:70] = True                    # a 3-cell strip
    r = 10.0
    gain = best_disc_gain(todo, r)
    # Poses along the strip add 3 rows of a 21-cell-wide disc at most: ~ 3 * 21 / (pi r^2).
    new, total = pose_new_cells(todo.shape, 1.0, (0.0, 0.0), (40.5, 41.5, 0.0), r, todo)
    assert math.isclose(gain, new / total, rel_tol=0.05)
    assert 0.15 < gain < 0.25
    # Anywhere else adds less; nothing to do adds nothing.
    for x, y in ((20.5, 30.5), (5.5, 41.5), (40.5, 60.5)):
        n, t = pose_new_cells(todo.shape, 1.0, (0.0, 0.0), (x, y, 0.0), r, todo)
        assert n / t <= gain + 1e-6
    assert best_disc_gain(np.zeros((20, 20), bool), r) == 0.0
    # Only where a pose may stand: centres 15+ cells off the strip add nothing of it.
    far = np.zeros_like(todo)
    far[60:, :] = True
    assert best_disc_gain(todo, r, far) < 1e-6
