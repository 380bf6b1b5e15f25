"""sizing on the large generated maps: what cannot fit is refused up front, with its size."""
import pytest

from coverage_nav.datasets import open_dataset
from coverage_nav.evaluation.benchmark import Settings, load_problem
from coverage_nav.planners import PlanningError, common, sizing


@pytest.fixture(scope="module")
def site():
    ds = open_dataset("sites:1")
    return load_problem(ds, ds.ids()[0], Settings(robot_radius=0.42, coverage_radius=0.58))


def test_grid_tsp_on_a_hectare_site_is_refused_with_the_matrix_it_would_need(site):
    problem, prep = site
    _, used = common.used_blocks(prep.coverable, common.WorkingGrid.default_cell_px(prep))
    with pytest.raises(PlanningError, match=r"distance matrix of \d{5} grid cells .* needs about "
                                            r"1\d\.\d GiB, over the memory budget of 2 GiB"):
        sizing.check_matrix(problem, int(used.sum()) + 1, "grid cells")


def test_a_placement_tour_on_a_hectare_site_is_refused_before_any_pose(site):
    problem, prep = site
    nodes = sizing.placement_tour_nodes(int(prep.coverable.sum()), prep.rc_px)
    assert 8000 < nodes < 9500           # 3.6e6 coverable px / (pi 11.6^2)
    with pytest.raises(PlanningError, match=r"needs about 2\.\d+ GiB, over the memory budget"):
        sizing.check_placement_tour(problem, int(prep.coverable.sum()), prep.rc_px)


def test_a_building_fits_the_budget():
    ds = open_dataset("buildings:1")
    problem, prep = load_problem(ds, ds.ids()[0], Settings(robot_radius=0.3, coverage_radius=0.3))
    sizing.check_placement_tour(problem, int(prep.coverable.sum()), prep.rc_px)
    # the map itself: 64 B a cell is far under 2 GiB
    assert problem.grid.width * problem.grid.height * sizing.BYTES_PER_CELL < 0.1 * 2 ** 31


def test_convex_sensor_placement_refuses_the_site_before_its_set_cover(site, monkeypatch):
    from coverage_nav.planners import convex_sensor_placement
    problem, _ = site

    def no_cover(*_):
        raise AssertionError("the coverage matrix was built for a tour that cannot fit")
    monkeypatch.setattr(convex_sensor_placement, "coverage_matrix", no_cover)
    with pytest.raises(PlanningError, match=r"GiB, over the memory budget"):
        convex_sensor_placement.plan(problem)
