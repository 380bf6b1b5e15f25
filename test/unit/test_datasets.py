"""Datasets: the HouseExpo renderer on hand-made layouts, the synthetic generator, specs."""
import json
import tarfile

import cv2
import numpy as np
import pytest

from coverage_nav.datasets import (SPEC_HELP, HouseExpoDataset, LayoutError, export_json,
                                   open_dataset, render)
from coverage_nav.datasets.synthetic import generate, render_size

# an L: 0.5 m x 0.4 m bounding box at (1.0, 2.0), its upper-right 0.2 m x 0.2 m cut off
L_LAYOUT = {"id": "l_room", "room_num": 1, "bbox": {"min": [1.0, 2.0], "max": [1.5, 2.4]},
            "verts": [[1.0, 2.0], [1.5, 2.0], [1.5, 2.2], [1.3, 2.2], [1.3, 2.4], [1.0, 2.4]],
            "room_category": {"kitchen": [[1.0, 2.0, 1.5, 2.4]]}}


def _cspace_pieces(grid, robot_radius=0.3):
    free = grid.free_mask().astype(np.uint8)
    dist = cv2.distanceTransform(np.pad(free, 1), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)[1:-1, 1:-1]
    return cv2.connectedComponents((dist >= robot_radius / grid.resolution + 0.5).astype(np.uint8))[0] - 1


def test_render_puts_the_outline_at_100_px_per_metre_inside_a_25_px_pad():
    g = render(L_LAYOUT)
    assert g.data.shape == (40 + 50, 50 + 50) and g.resolution == pytest.approx(0.01)
    assert g.origin[:2] == pytest.approx((0.75, 1.75))
    free = g.free_mask()
    # fillPoly fills the outline's own pixels: 51 x 41 box minus the 20 x 20 cut corner
    assert free.sum() == 51 * 41 - 20 * 20
    assert free[25, 25] and free[65, 25] and free[25, 75] and free[45, 55]
    assert not free[24, 25] and not free[25, 24] and not free[66, 25] and not free[25, 76]
    assert not free[46:66, 56:76].any()                 # the cut corner (row = y: upper right)
    ix, iy = g.world_to_cell(1.1, 2.3)                   # metres of the JSON = map frame
    assert free[iy, ix] and g.meta["id"] == "l_room"
    ix, iy = g.world_to_cell(1.4, 2.3)
    assert not free[iy, ix]


def test_interior_wall_slit_renders_as_obstacle_with_a_door():
    # 1 m x 0.5 m room; a 0.1 m wall at x = 0.5 rises from the bottom to y = 0.3 (door above)
    verts = [[0, 0], [0.45, 0], [0.45, 0.3], [0.55, 0.3], [0.55, 0], [1, 0], [1, 0.5], [0, 0.5]]
    g = render({"id": "slit", "bbox": {"min": [0, 0], "max": [1, 0.5]}, "verts": verts})
    free = g.free_mask()
    assert not free[25 + 10, 25 + 47:25 + 54].any()      # inside the wall
    assert free[25 + 40, 25 + 50]                         # in the door
    assert cv2.connectedComponents(free.astype(np.uint8))[0] - 1 == 1


def test_folder_and_archive_give_the_same_layouts(tmp_path):
    folder = tmp_path / "json"
    folder.mkdir()
    (folder / "l_room.json").write_text(json.dumps(L_LAYOUT))
    other = dict(L_LAYOUT, id="other")
    (folder / "other.json").write_text(json.dumps(other))
    archive = tmp_path / "json.tar.gz"
    with tarfile.open(archive, "w:gz") as tar:
        tar.add(folder, arcname="json")
    a, b = HouseExpoDataset(str(folder)), HouseExpoDataset(str(archive))
    assert a.ids() == b.ids() == ["l_room", "other"]
    assert np.array_equal(a.grid("other").data, b.grid("other").data)
    assert open_dataset(f"houseexpo:{archive}", limit=1).ids() == ["l_room"]


@pytest.mark.parametrize("text, words", [
    ("{not json", "not valid JSON"),
    (json.dumps({"id": "x", "bbox": {"min": [0, 0], "max": [1, 1]}}), "verts"),
    (json.dumps({"id": "x", "bbox": {"min": [1, 1], "max": [0, 0]}, "verts": [[0, 0]] * 3}), "bbox.max"),
    (json.dumps({"id": "x", "bbox": {"min": [0, 0], "max": [1, 1]}, "verts": [[0, "a"]] * 3}), "verts[0]"),
])
def test_bad_layout_files_raise_naming_the_file_and_field(tmp_path, text, words):
    (tmp_path / "bad.json").write_text(text)
    with pytest.raises(LayoutError, match=r"bad\.json.*" + words.replace("[", r"\[").replace("]", r"\]")):
        HouseExpoDataset(str(tmp_path)).layout("bad")
    with pytest.raises(LayoutError, match="missing.json"):
        HouseExpoDataset(str(tmp_path)).layout("missing")


def test_synthetic_generator_is_deterministic_per_seed_and_index():
    assert generate(7) == generate(7)
    assert generate(7) != generate(8)
    assert generate(7, seed=1) != generate(7)
    assert generate(7)["id"] == "synthetic-0007"


def test_synthetic_maps_are_500_to_700_px_with_one_reachable_free_space():
    layouts = [generate(i) for i in range(24)]
    rooms, pillars, corridors = set(), 0, 0
    for layout in layouts:
        g = render(layout)
        assert 500 <= g.width <= 700 and 500 <= g.height <= 700, layout["id"]
        assert (g.width, g.height) == render_size(layout)
        assert cv2.connectedComponents(g.free_mask().astype(np.uint8))[0] - 1 == 1, layout["id"]
        assert _cspace_pieces(g) == 1, layout["id"]       # the 0.3 m robot reaches every room
        assert layout["room_num"] in range(1, 9), layout["id"]
        rooms.add(layout["room_num"])
        pillars += layout["pillars"] > 0
        corridors += "corridor" in layout["room_category"]
    assert len(rooms) >= 4 and pillars >= 3 and corridors >= 1


def test_synthetic_walls_are_a_tenth_of_a_metre_thick():
    layout = next(generate(i) for i in range(40) if generate(i)["room_num"] >= 3)
    g = render(layout)
    inner = g.data[25:-25, 25:-25] == 100               # obstacles inside the bounding box
    # a thin wall: opening it with a 13 px square removes it, a 9 px one keeps most of it
    thin = inner & ~cv2.morphologyEx(inner.astype(np.uint8), cv2.MORPH_OPEN, np.ones((13, 13))).astype(bool)
    kept = cv2.morphologyEx(thin.astype(np.uint8), cv2.MORPH_OPEN, np.ones((9, 9))).astype(bool)
    assert thin.sum() > 500 and kept.sum() > 0.5 * thin.sum()


def test_synthetic_layouts_round_trip_through_the_houseexpo_loader(tmp_path):
    ds = open_dataset("synthetic:3:5")
    assert ds.ids() == ["synthetic-s5-0000", "synthetic-s5-0001", "synthetic-s5-0002"]
    assert export_json(ds, str(tmp_path)) == 3
    he = open_dataset(f"houseexpo:{tmp_path}")
    for m in ds.ids():
        assert np.array_equal(render(ds.layout(m)).data, he.grid(m).data)


@pytest.mark.parametrize("spec", ["synthetic", "synthetic:x", "synthetic:0", "houseexpo:", "maps:3",
                                  "synthetic:1:2:3"])
def test_bad_dataset_specs_name_the_accepted_forms(spec):
    with pytest.raises(ValueError, match="synthetic:N"):
        open_dataset(spec)
    assert "houseexpo:PATH" in SPEC_HELP


def test_missing_houseexpo_path_is_refused():
    with pytest.raises(LayoutError, match="does not exist"):
        open_dataset("houseexpo:/nonexistent/json.tar.gz")


def test_synthetic_maps_leave_no_strip_too_narrow_for_the_robot():
    # walls once ran beside an L's inner edge, leaving 0.3 m strips nobody can cover
    # (maps 6 and 7 had 94 % coverable); corners and door jambs alone cost 1-3 %
    from coverage_nav.evaluation.benchmark import Settings, load_problem
    ds = open_dataset("synthetic:12")
    for m in ds.ids():
        _, prep = load_problem(ds, m, Settings())
        assert 100.0 * prep.coverable.sum() / prep.target.sum() >= 96.5, m
