"""The re-plan policy (coordinator.stages.plan_requests.ReplanPolicy), without ROS: how a
target is cut into planner requests, what each request carries, and how the answers are
joined. Bounds on the parts for a few areas: one block, an L of leftovers along two walls,
scattered crumbs."""
import numpy as np

from coverage_nav.coordinator.interfaces import PlanAnswer
from coverage_nav.coordinator.stages.plan_requests import PlanPart, ReplanPolicy, planning_grid
from coverage_nav.gridmap import GridMap

RES = 0.05
AREA = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])


def _grid(size_m: float = 10.0) -> GridMap:
    n = int(round(size_m / RES))
    return GridMap(np.zeros((n, n), np.int8), RES, (0.0, 0.0, 0.0))


def _cells(grid: GridMap, x0, y0, x1, y1) -> np.ndarray:
    """bool mask of the cells whose centres lie in [x0, x1) x [y0, y1) m."""
    xs, ys = grid.cell_to_world(*np.meshgrid(np.arange(grid.width), np.arange(grid.height)))
    return (xs >= x0) & (xs < x1) & (ys >= y0) & (ys < y1)


def _l_of_leftovers(grid):
    """Strips 0.5 m wide along the bottom and the left wall: one connected part 9 m a side."""
    return _cells(grid, 0.5, 0.5, 9.5, 1.0) | _cells(grid, 0.5, 0.5, 1.0, 9.5)


def _crumbs(grid, n: int = 12):
    """``n`` separate 0.3 m squares along a diagonal."""
    target = np.zeros((grid.height, grid.width), bool)
    for k in range(n):
        x = 0.5 + 0.75 * k
        target |= _cells(grid, x, x, x + 0.3, x + 0.3)
    return target


def _assert_partition(parts, target):
    """The parts are disjoint, none empty, and together they are the target."""
    total = np.zeros_like(target)
    for p in parts:
        assert p.any() and not (p & total).any()
        total |= p
    assert np.array_equal(total, target)


def _extent_m(part) -> float:
    rows, cols = np.nonzero(part)
    return RES * max(rows.max() - rows.min() + 1, cols.max() - cols.min() + 1)


def test_a_first_plan_asks_for_each_connected_piece_whole():
    grid, policy = _grid(), ReplanPolicy()
    block = _cells(grid, 1.0, 1.0, 9.0, 9.0)
    assert [p.sum() for p in policy.parts(block, RES, replan=False)] == [block.sum()]
    l_shape = _l_of_leftovers(grid)
    parts = policy.parts(l_shape, RES, replan=False)
    assert len(parts) == 1 and _extent_m(parts[0]) > 8.9          # not cut into squares


def test_re_plan_parts_are_squares_of_part_size_at_most_and_cover_the_target():
    grid = _grid()
    for policy in (ReplanPolicy(), ReplanPolicy(part_size=1.0, max_parts=100)):
        for target in (_cells(grid, 1.0, 1.0, 9.0, 9.0), _l_of_leftovers(grid)):
            parts = policy.parts(target, RES, replan=True)
            _assert_partition(parts, target)
            assert len(parts) <= policy.max_parts
            if len(parts) < policy.max_parts:       # none joined another: each within one square
                assert all(_extent_m(p) <= policy.part_size + 1e-9 for p in parts)
            sizes = [p.sum() for p in parts[:-1]]   # largest first (the last may hold the rest)
            assert sizes == sorted(sizes, reverse=True)


def test_parts_past_max_parts_join_the_last_one():
    grid = _grid()
    crumbs = _crumbs(grid, 12)
    for replan in (False, True):
        parts = ReplanPolicy(max_parts=5).parts(crumbs, RES, replan=replan)
        assert len(parts) == 5
        _assert_partition(parts, crumbs)
        assert parts[-1].sum() == max(p.sum() for p in parts)   # 8 crumbs in the last
    roomy = ReplanPolicy(max_parts=20)
    assert len(roomy.parts(crumbs, RES, replan=False)) == 12        # a part per crumb
    assert len(roomy.parts(crumbs, RES, replan=True)) >= 12         # and crumbs on a square's border cut


def test_a_request_is_cut_to_its_polygon_and_the_crop_margin():
    grid, policy = _grid(), ReplanPolicy(crop_margin=1.0)
    target = _cells(grid, 4.0, 4.0, 5.0, 5.0)
    req = policy.request(grid, target, AREA, 0.5, (0.0, 0.0, 0.0))
    lo, hi = req.area.min(axis=0), req.area.max(axis=0)
    assert np.all(lo >= 3.5 - 1e-6) and np.all(hi <= 5.5 + 1e-6)    # the hull grown by the margin
    x0, x1, y0, y1 = req.grid.extent
    assert x0 <= lo[0] - 1.0 + RES and x1 >= hi[0] + 1.0 - RES     # the map reaches crop_margin past it ...
    assert x1 - x0 <= hi[0] - lo[0] + 2.0 + 2 * RES                # ... and no farther
    assert y0 <= lo[1] - 1.0 + RES and y1 - y0 <= hi[1] - lo[1] + 2.0 + 2 * RES
    assert req.target.shape == req.grid.data.shape and req.target.sum() == target.sum()
    assert req.start == (0.0, 0.0, 0.0)


def test_a_request_for_nothing_keeps_the_whole_map_and_the_mission_area():
    grid = _grid()
    req = ReplanPolicy().request(grid, np.zeros((grid.height, grid.width), bool), AREA, 0.5, (1.0, 1.0, 0.0))
    assert req.grid is grid and np.array_equal(req.area, AREA)


def test_planning_grid_marks_the_unmapped_obstacles_occupied():
    grid = _grid()
    assert planning_grid(grid, None) is grid
    box = _cells(grid, 2.0, 2.0, 3.0, 3.0)
    marked = planning_grid(grid, box)
    assert (marked.data[box] == 100).all() and (marked.data[~box] == 0).all()
    assert not grid.data.any()                                     # the mission's map is untouched


class _Planner:
    """Answers each request with two poses inside its target, or fails the ones listed."""

    def __init__(self, fail=()):
        self.asked, self.fail = [], set(fail)

    def __call__(self, part: PlanPart) -> PlanAnswer:
        self.asked.append(part)
        if len(self.asked) - 1 in self.fail:
            return PlanAnswer(False, np.zeros((0, 3)), "no plan")
        rows, cols = np.nonzero(part.target)
        xs, ys = part.grid.cell_to_world(cols[[0, -1]], rows[[0, -1]])
        return PlanAnswer(True, np.c_[xs, ys, np.zeros(2)], f"part {len(self.asked)}", 1.0, 90.0)


def test_plan_visits_the_parts_nearest_first_from_where_the_last_plan_ends():
    grid, policy = _grid(), ReplanPolicy()
    far, near = _cells(grid, 8.0, 8.0, 9.0, 9.0), _cells(grid, 1.0, 1.0, 2.0, 2.0)
    planner = _Planner()
    answer = policy.plan(grid, [far, near], (0.0, 0.0, 0.0), AREA, 0.5, planner)
    assert answer.success and len(answer.poses) == 4
    first, second = planner.asked
    assert first.target.sum() == near.sum() and second.target.sum() == far.sum()
    assert np.allclose(second.start, answer.poses[1])              # from the first plan's end
    assert answer.message == "part 1; part 2" and answer.planning_time == 2.0


def test_plan_asks_for_the_whole_target_once_when_no_part_has_a_plan():
    grid, policy = _grid(), ReplanPolicy()
    parts = [_cells(grid, 1.0, 1.0, 2.0, 2.0), _cells(grid, 6.0, 6.0, 7.0, 7.0)]
    planner = _Planner(fail={0, 1})
    answer = policy.plan(grid, parts, (0.5, 0.5, 0.0), AREA, 0.5, planner)
    assert len(planner.asked) == 3 and answer.success
    assert planner.asked[2].target.sum() == sum(p.sum() for p in parts)
    assert planner.asked[2].start == (0.5, 0.5, 0.0)
    nothing = policy.plan(grid, [], (0.0, 0.0, 0.0), AREA, 0.5, _Planner())
    assert not nothing.success and nothing.message == "nothing to plan"
