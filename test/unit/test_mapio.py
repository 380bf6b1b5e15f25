"""map_server YAML/image semantics and the map_saver round trip (ROS-free)."""
import cv2
import numpy as np
import pytest
import yaml

from coverage_nav.gridmap import GridMap
from coverage_nav.mapio import MapFormatError, load_map, save_map


def write_map(tmp_path, img, **fields):
    cv2.imwrite(str(tmp_path / "m.png"), img)
    doc = dict(image="m.png", resolution=0.05, origin=[-1.0, 2.0, 0.0], negate=0,
               occupied_thresh=0.65, free_thresh=0.196)
    doc.update(fields)
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(doc))
    return str(path)


def test_trinary_thresholds_and_row_flip(tmp_path):
    img = np.array([[0, 254, 205], [255, 100, 230]], dtype=np.uint8)   # top row = max y
    grid = load_map(write_map(tmp_path, img))
    # occ = (255 - v) / 255: 0 -> 1.0 occupied; 254, 255 -> free; 205 -> 0.196 unknown;
    # 100 -> 0.61 unknown; 230 -> 0.098 free.
    assert grid.data.tolist() == [[0, -1, 0], [100, 0, -1]]
    assert grid.resolution == pytest.approx(0.05)
    assert grid.origin == (-1.0, 2.0, 0.0)


def test_negate_inverts_the_image(tmp_path):
    img = np.array([[0, 255]], dtype=np.uint8)
    assert load_map(write_map(tmp_path, img, negate=1)).data.tolist() == [[0, 100]]


def test_scale_mode_interpolates_between_thresholds(tmp_path):
    img = np.array([[255, 0, 128]], dtype=np.uint8)
    data = load_map(write_map(tmp_path, img, mode="scale")).data[0]
    occ = (255 - 128) / 255.0
    assert data[0] == 0 and data[1] == 100
    assert data[2] == int(99 * (occ - 0.196) / (0.65 - 0.196))


def test_raw_mode_keeps_values(tmp_path):
    img = np.array([[0, 37, 100, 255]], dtype=np.uint8)
    assert load_map(write_map(tmp_path, img, mode="raw")).data.tolist() == [[0, 37, 100, -1]]


def test_trinary_save_load_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(3)
    data = rng.choice(np.array([-1, 0, 100], dtype=np.int8), size=(37, 53))
    grid = GridMap(data=data, resolution=0.1, origin=(-3.2, 4.5, 0.0))
    yml, _ = save_map(grid, str(tmp_path / "out" / "saved"))
    back = load_map(yml)
    assert np.array_equal(back.data, data)
    assert back.same_geometry(grid)


def test_raw_save_load_round_trip_keeps_every_value(tmp_path):
    data = np.arange(-1, 101, dtype=np.int8).reshape(6, 17)
    grid = GridMap(data=data, resolution=0.05)
    yml, _ = save_map(grid, str(tmp_path / "raw"), mode="raw")
    assert np.array_equal(load_map(yml).data, data)


@pytest.mark.parametrize("field, value, words", [
    ("resolution", "fine", "resolution"),
    ("resolution", -0.1, "resolution"),
    ("origin", [0, 0], "origin"),
    ("mode", "colour", "mode"),
    ("image", "missing.png", "image"),
    ("free_thresh", 0.9, "free_thresh"),
])
def test_malformed_yaml_is_refused_naming_the_field(tmp_path, field, value, words):
    path = write_map(tmp_path, np.zeros((4, 4), np.uint8), **{field: value})
    with pytest.raises(MapFormatError) as err:
        load_map(path)
    assert words in str(err.value) and "m.yaml" in str(err.value)


def test_missing_field_and_garbage_yaml_are_refused(tmp_path):
    (tmp_path / "a.yaml").write_text("image: x.png\n")
    with pytest.raises(MapFormatError, match="resolution"):
        load_map(str(tmp_path / "a.yaml"))
    (tmp_path / "b.yaml").write_text("[unclosed\n")
    with pytest.raises(MapFormatError, match="YAML"):
        load_map(str(tmp_path / "b.yaml"))
    with pytest.raises(MapFormatError, match="not found"):
        load_map(str(tmp_path / "none.yaml"))


def test_a_cropped_grid_keeps_every_cell_where_it_was():
    import numpy as np
    from coverage_nav.gridmap import GridMap
    data = np.arange(20 * 30).reshape(20, 30) % 100
    g = GridMap(data.astype(np.int8), 0.05, (-1.0, 2.0, 0.0), "map")
    c = g.crop(5, 4, 12, 9)
    assert c.data.shape == (5, 7) and c.frame_id == "map"
    x, y = c.cell_to_world(3, 2)
    ix, iy = g.world_to_cell(x, y)
    assert (ix, iy) == (8, 6) and c.data[2, 3] == g.data[6, 8]
    # Clipped to the grid; an empty window is refused by name.
    assert g.crop(-5, -5, 3, 100).data.shape == (20, 3)
    import pytest
    with pytest.raises(ValueError, match="crop"):
        g.crop(10, 10, 10, 12)

