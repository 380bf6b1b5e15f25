"""ROS-free mission cores: sub-area tiling, re-plan targets (gap growing), pose skipping,
corner flags and the coordinator config."""
import math
import os

import numpy as np
import pytest
import yaml
from shapely.geometry import Polygon
from shapely.ops import unary_union

from coverage_nav.coordinator import gaps
from coverage_nav.coordinator.mission import MissionConfig, corner_flags
from coverage_nav.coordinator.subareas import split_area
from coverage_nav.geometry import PolygonError

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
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
    assert [(s.row, s.col) for s in split_area(c_shape, 4.5, start=(9, 1))] == [
        (0, 1), (0, 0), (1, 0), (2, 1)]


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
    out = gaps.grow_gaps(g, np.ones_like(g), min_width_px=20.0, min_cells=1)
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
    out = gaps.grow_gaps(g, allowed, min_width_px=10.0, min_cells=3)
    assert not out[5, 5]
    assert out[40:42, 40:42].all() and not out[:, :40].any() and out.sum() > 4


def test_uncovered_excludes_covered_and_excluded():
    region, covered, excluded = _blank(10), _blank(10), _blank(10)
    region[2:8, 2:8] = True
    covered[2:8, 2:5] = True
    excluded[7, 7] = True
    out = gaps.uncovered(region, covered, excluded)
    assert out.sum() == 6 * 3 - 1


def test_pose_new_cells_counts_what_a_disc_adds():
    todo = _blank(100)
    todo[:, 50:] = True               # right half still to cover
    new, total = gaps.pose_new_cells(todo.shape, 0.05, (0.0, 0.0), (2.5, 2.5), 0.5, todo)
    assert abs(total - math.pi * 100) < 20
    assert abs(new - total / 2) < 15
    assert gaps.pose_new_cells(todo.shape, 0.05, (0, 0), (50.0, 50.0), 0.5, todo) == (0, 0)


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
    declared = set(MissionConfig.__dataclass_fields__)
    assert set(doc) == declared
    cfg = MissionConfig.from_dict(doc)
    defaults = MissionConfig()
    # The file and the declared defaults agree (one place for a default's value).
    assert {k: getattr(cfg, k) for k in declared} == {k: getattr(defaults, k) for k in declared}
    with open(os.path.join(ROOT, "config", "robot.yaml")) as f:
        assert yaml.safe_load(f)["coverage_radius"] == cfg.coverage_radius
    with open(os.path.join(ROOT, "config", "coverage_planner.yaml")) as f:
        assert yaml.safe_load(f)["robot_radius"] == cfg.robot_radius


def test_config_typo_is_refused_by_name():
    with pytest.raises(ValueError, match="blocked_wiat"):
        MissionConfig.from_dict({"blocked_wiat": 2.0})
