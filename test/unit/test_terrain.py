"""Terrain in world files: the analytic shapes and the heightmap against hand-computed
heights, the simulator's raster against the exact field, and validation by field name."""
import math
import os

import cv2
import numpy as np
import pytest

from coverage_nav.robot_config import load_robot_config
from coverage_nav.terrain import Berm, Crest, HeightGrid, Plane, Ramp, Terrain
from coverage_nav.world import WorldFormatError, load_world

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
HEAD = f"map: {os.path.join(ROOT, 'maps', 'simple.yaml')}\nrobot: {{start: [1.0, 1.0, 0.0]}}\n" \
       "area: [[0.5, 0.5], [9.5, 0.5], [9.5, 9.5], [0.5, 9.5]]\n"


def world_with(tmp_path, terrain_yaml: str):
    path = tmp_path / "t.world.yaml"
    path.write_text(HEAD + terrain_yaml)
    return load_world(str(path))


def test_plane_rises_along_its_yaw_only():
    p = Plane(x=1.0, y=2.0, yaw=math.pi / 2, slope_deg=10.0, z=0.5)
    assert p.elevation(1.0, 5.0) == pytest.approx(0.5 + 3.0 * math.tan(math.radians(10.0)))
    assert p.elevation(4.0, 2.0) == pytest.approx(0.5)          # across the grade: level
    assert p.elevation(1.0, 0.0) == pytest.approx(0.5 - 2.0 * math.tan(math.radians(10.0)))


def test_ramp_is_bench_grade_bench():
    r = Ramp(x=2.0, y=0.0, yaw=0.0, length=10.0, rise=2.0)
    assert r.elevation(np.array([-5.0, 2.0, 7.0, 12.0, 30.0]), np.zeros(5)) == pytest.approx(
        [0.0, 0.0, 1.0, 2.0, 2.0])
    assert math.degrees(math.atan(2.0 / 10.0)) == pytest.approx(11.31, abs=0.01)


def test_berm_has_a_triangular_section_and_round_ends():
    b = Berm(points=np.array([[0.0, 0.0], [10.0, 0.0]]), height=0.5, width=2.0)
    x = np.array([5.0, 5.0, 5.0, 10.5, 11.0, -0.5])
    y = np.array([0.0, 0.5, 1.2, 0.0, 0.0, 0.0])
    assert b.elevation(x, y) == pytest.approx([0.5, 0.25, 0.0, 0.25, 0.0, 0.25])


def test_crest_face_and_vertical_drop():
    sloped = Crest(x=0.0, y=0.0, yaw=0.0, drop=3.0, face_deg=45.0)
    assert sloped.elevation(np.array([-1.0, 0.0, 1.0, 2.5, 5.0]), np.zeros(5)) == pytest.approx(
        [0.0, 0.0, -1.0, -2.5, -3.0])
    cliff = Crest(x=0.0, y=0.0, yaw=math.pi, drop=2.0)       # edge facing -x, vertical face
    assert cliff.elevation(np.array([0.5, -0.01, -4.0]), np.zeros(3)) == pytest.approx([0.0, -2.0, -2.0])


def test_terrain_sums_the_heightmap_and_the_shapes():
    grid = HeightGrid(np.full((4, 4), 0.25), 1.0, (0.0, 0.0))
    t = Terrain(grid, [Plane(0.0, 0.0, 0.0, 45.0), Crest(3.0, 0.0, 0.0, 1.0)])
    assert t.height(np.array([1.0, 2.5, 3.5]), np.array([1.0, 1.0, 1.0])) == pytest.approx(
        [1.25, 2.75, 3.75 - 1.0])


def test_heightgrid_is_bilinear_between_centres_and_clamped_outside():
    g = HeightGrid(np.array([[0.0, 1.0], [2.0, 3.0]]), 0.5, (10.0, 20.0))
    # Cell centres at x = 10.25, 10.75 and y = 20.25, 20.75; row 0 is the bottom.
    assert g.height(10.25, 20.25) == pytest.approx(0.0)
    assert g.height(10.75, 20.75) == pytest.approx(3.0)
    assert g.height(10.5, 20.5) == pytest.approx(1.5)
    assert g.height(0.0, 0.0) == pytest.approx(0.0) and g.height(99.0, 99.0) == pytest.approx(3.0)
    z, gx, gy = g.height_and_gradient(10.5, 20.5)
    assert (float(z), float(gx), float(gy)) == pytest.approx((1.5, 2.0, 4.0))


def test_raster_matches_the_exact_field_on_planes_and_ramps():
    t = Terrain(None, [Plane(3.0, 1.0, 0.4, 12.0), Ramp(2.0, 0.0, 1.0, 6.0, 1.5)])
    grid = t.raster((0.0, 10.0, 0.0, 10.0))
    rng = np.random.default_rng(0)
    x, y = rng.uniform(0, 10, 500), rng.uniform(0, 10, 500)
    err = np.abs(grid.height(x, y) - t.height(x, y))
    # Bilinear is exact on a plane; the ramp's two kinks blur within one 0.1 m cell.
    assert np.median(err) < 1e-5 and err.max() < 0.1 * math.tan(math.atan(1.5 / 6.0)) + 1e-5


def test_world_heightmap_png_and_npy(tmp_path):
    img = np.array([[1000, 2000], [3000, 4000]], dtype=np.uint16)     # row 0 is the top
    cv2.imwrite(str(tmp_path / "h.png"), img)
    w = world_with(tmp_path, "terrain:\n  heightmap: {file: h.png, resolution: 1.0, origin: [2.0, 3.0],"
                             " height_scale: 0.001, z_offset: -1.0}\n")
    hm = w.terrain.heightmap
    assert hm.height(2.5, 3.5) == pytest.approx(2.0) and hm.height(2.5, 4.5) == pytest.approx(0.0)
    np.save(tmp_path / "h.npy", np.array([[1.0, 2.0, 3.0]]))
    w = world_with(tmp_path, "terrain:\n  heightmap: {file: h.npy, resolution: 0.5}\n"
                             "  shapes: [{type: plane, x: 0, y: 0, yaw: 0, slope_deg: 45}]\n")
    assert w.terrain.height(1.25, 0.25) == pytest.approx(3.0 + 1.25)


@pytest.mark.parametrize("terrain, field, what", [
    ("terrain: [1]", "terrain", "must be a mapping"),
    ("terrain: {}", "terrain", "heightmap or at least one shape"),
    ("terrain: {hills: 1}", "terrain.hills", "is not a field of terrain"),
    ("terrain: {shapes: [{type: hill, x: 0}]}", "terrain.shapes[0].type", "must be one of"),
    ("terrain: {shapes: [{type: plane, x: 0, y: 0, yaw: 0, slope_deg: 95}]}",
     "terrain.shapes[0].slope_deg", "must be <= 89"),
    ("terrain: {shapes: [{type: plane, x: 0, y: 0, yaw: 0, slope: 5}]}",
     "terrain.shapes[0].slope", "is not a field"),
    ("terrain: {shapes: [{type: plane, x: 0, y: 0, slope_deg: 5}]}", "terrain.shapes[0].yaw", "is missing"),
    ("terrain: {shapes: [{type: ramp, x: 0, y: 0, yaw: 0, length: 0, rise: 1}]}",
     "terrain.shapes[0].length", "must be > 0"),
    ("terrain: {shapes: [{type: berm, points: [[0, 0], [0, 0]], height: 1, width: 1}]}",
     "terrain.shapes[0].points", "two distinct points"),
    ("terrain: {shapes: [{type: berm, points: [[0, 0], [1, 0]], height: 1, width: -1}]}",
     "terrain.shapes[0].width", "must be > 0"),
    ("terrain: {shapes: [{type: crest, x: 0, y: 0, yaw: 0, drop: 2, face_deg: 0}]}",
     "terrain.shapes[0].face_deg", "must be > 0"),
    ("terrain: {shapes: [{type: crest, x: 0, y: 0, yaw: 0, drop: .nan}]}",
     "terrain.shapes[0].drop", "finite number"),
    ("terrain: {shapes: 3}", "terrain.shapes", "must be a list"),
    ("terrain: {heightmap: {file: none.png, resolution: 1}}", "terrain.heightmap.file", "missing file"),
    ("terrain: {heightmap: {file: h8.png, resolution: 1}}", "terrain.heightmap.file", "16-bit PNG"),
    ("terrain: {heightmap: {file: nan.npy, resolution: 1}}", "terrain.heightmap.file", "non-finite"),
    ("terrain: {heightmap: {file: h.txt, resolution: 1}}", "terrain.heightmap.file", ".png or .npy"),
    ("terrain: {heightmap: {file: ok.npy}}", "terrain.heightmap.resolution", "is missing"),
    ("terrain: {heightmap: {file: ok.npy, resolution: 1, height_scale: 0}}",
     "terrain.heightmap.height_scale", "must be > 0"),
    ("terrain: {heightmap: {file: ok.npy, resolution: 1, origin: [1]}}",
     "terrain.heightmap.origin", "must be 2 numbers"),
])
def test_bad_terrain_fields_are_refused_by_name(tmp_path, terrain, field, what):
    cv2.imwrite(str(tmp_path / "h8.png"), np.zeros((3, 3), np.uint8))
    np.save(tmp_path / "nan.npy", np.array([[0.0, np.nan]]))
    np.save(tmp_path / "ok.npy", np.zeros((2, 2)))
    (tmp_path / "h.txt").write_text("1 2\n")
    with pytest.raises(WorldFormatError) as exc:
        world_with(tmp_path, terrain + "\n")
    assert f"field '{field}'" in str(exc.value) and what in str(exc.value), str(exc.value)


@pytest.mark.parametrize("name", ["crest", "ramp", "dump_edge"])
def test_terrain_worlds_load_with_a_level_start_inside_their_area(name):
    w = load_world(os.path.join(ROOT, "maps", f"{name}.world.yaml"), load_robot_config().footprint)
    assert w.terrain is not None and w.terrain.shapes
    x, y, _ = w.start
    x0, x1, y0, y1 = w.area[:, 0].min(), w.area[:, 0].max(), w.area[:, 1].min(), w.area[:, 1].max()
    assert x0 < x < x1 and y0 < y < y1
    # The whole area is drivable: no grade in it past 10 deg (the ramp: 9.5), half the climb limit.
    robot = load_robot_config()
    grid = w.terrain.raster(w.map.extent)
    gx_, gy_ = np.meshgrid(np.linspace(x0, x1, 80), np.linspace(y0, y1, 40))
    _, gx, gy = grid.height_and_gradient(gx_.ravel(), gy_.ravel())
    grade = np.degrees(np.arctan(np.hypot(gx, gy)))
    assert grade.max() <= min(10.0, robot.max_climb_deg / 2), grade.max()
