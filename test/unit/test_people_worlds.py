"""The people and machine scenario worlds of issue 20 (test/worlds/): each loads with the
robot's footprint, and its actors do what the scenario says, on the open yard map that
scripts/make_scenario_maps --test-maps regenerates identically."""
import filecmp
import os
import subprocess

import numpy as np
import pytest
from matplotlib.path import Path

from coverage_nav.robot_config import load_robot_config
from coverage_nav.world import load_world

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCENARIOS = ("worker_crossing", "person_standing", "two_people", "machine")
STEP = 0.1


def world(name):
    return load_world(os.path.join(ROOT, "test", "worlds", f"{name}.world.yaml"), load_robot_config().footprint)


def track(actor, t0, t1):
    ts = np.arange(t0, t1, STEP)
    return ts, np.array([actor.position(t) for t in ts])


def inside(w, xy):
    return Path(w.area).contains_points(xy)


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_people_world_loads_with_its_start_free_and_inside_the_area(name):
    w = world(name)
    assert Path(w.area).contains_point(w.start[:2]) and w.actors
    x0, x1, y0, y1 = w.map.extent
    for a in w.actors:                     # actors stay on the map, off its walls
        _, xy = track(a, 0.0, 200.0)
        assert (xy[:, 0] - a.radius >= x0 + 0.4).all() and (xy[:, 0] + a.radius <= x1 - 0.4).all()
        assert (xy[:, 1] - a.radius >= y0 + 0.4).all() and (xy[:, 1] + a.radius <= y1 - 0.4).all()
        ix, iy = w.map.world_to_cell(xy[:, 0], xy[:, 1])
        assert (w.map.data[iy, ix] == 0).all(), name
    # Small enough for a mission at rtf 4 in under 5 min of wall time (simple: 100 m2 in 68 s).
    area = 0.5 * abs(np.dot(w.area[:, 0], np.roll(w.area[:, 1], 1)) - np.dot(w.area[:, 1], np.roll(w.area[:, 0], 1)))
    assert area <= 180.0


def test_the_worker_crosses_the_area_again_and_again():
    w = world("worker_crossing")
    (a,) = w.actors
    assert a.type == "person" and a.loop and a.speed == 0.9
    ts, xy = track(a, a.start_time, a.start_time + 3 * 83.8)
    inn = inside(w, xy)
    entries = np.flatnonzero(np.diff(inn.astype(int)) == 1)
    assert len(entries) >= 6                                   # twice a lap
    assert 0.35 < inn.mean() < 0.6
    # Each crossing runs from one long edge to the other: across lanes along x or along y.
    for k in entries[:2]:
        leg = xy[k + 1:k + 1 + int(round(20.0 / 0.9 / STEP))]
        leg = leg[inside(w, leg)]
        assert np.ptp(leg[:, 0]) > 14.0 and np.ptp(leg[:, 1]) > 8.0


def test_the_person_stands_in_the_path_for_60_s_then_leaves_for_good():
    w = world("person_standing")
    (a,) = w.actors
    ts, xy = track(a, 0.0, 600.0)
    inn = inside(w, xy)
    assert not inn[ts < a.start_time].any()
    assert 60.0 <= inn.sum() * STEP <= 62.0                  # stood 60 s, walked a second in and out
    standing = np.all(np.abs(xy - [4.5, 0.55]) < 1e-9, axis=1)
    assert 59.9 <= standing.sum() * STEP <= 60.1
    # On the robot's headland line (0.53 m inside the south edge), ahead of its start.
    assert abs(0.55 - 0.53) < a.radius and 4.5 > w.start[0] + 2.0
    assert not inn[ts > 70.0].any()


def test_the_two_people_walk_side_by_side_across_the_area():
    w = world("two_people")
    a, b = w.actors
    ts, pa = track(a, 0.0, 300.0)
    _, pb = track(b, 0.0, 300.0)
    gap = np.hypot(*(pa - pb).T)
    assert np.allclose(gap, 0.9, atol=0.01)                  # abreast all along
    for p in (pa, pb):
        assert 0.3 < inside(w, p).mean() < 0.8
        assert np.ptp(p[:, 1]) > 10.0                        # across, edge to edge and out


def test_the_machine_drives_along_and_across_the_area_at_1_5_m_s():
    w = world("machine")
    (m,) = w.actors
    assert (m.type, m.radius, m.speed, m.loop) == ("machine", 1.1, 1.5, True)
    ts, xy = track(m, m.start_time + STEP, m.start_time + 2 * 40.7)
    speed = np.hypot(*np.diff(xy, axis=0).T) / STEP
    assert np.median(speed) == pytest.approx(1.5, abs=0.01)
    inn = inside(w, xy)
    along = inn & (np.abs(xy[:, 1] - 2.5) < 1e-6)
    across = inn & (np.abs(xy[:, 0] - 7.0) < 1e-6)
    assert np.ptp(xy[along, 0]) > 13.5 and np.ptp(xy[across, 1]) > 8.5


def test_the_people_yard_map_is_regenerated_identically(tmp_path):
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "make_scenario_maps"),
                    "--out", str(tmp_path / "maps"), "--test-maps", str(tmp_path / "test")],
                   check=True, capture_output=True)
    for name in ("people_yard.yaml", "people_yard.pgm"):
        assert filecmp.cmp(tmp_path / "test" / name, os.path.join(ROOT, "test", "worlds", name), shallow=False)
    assert os.path.getsize(os.path.join(ROOT, "test", "worlds", "people_yard.pgm")) < 400_000
