"""The simulated robot on terrain: attitude on a known slope, grade speed limits, tipping
over, drop-off crossings, odometry on slopes, the report's fields, and worlds without
terrain running bit for bit as before."""
import hashlib
import json
import math
import os

import numpy as np
import pytest

from coverage_nav.robot_config import load_robot_config
from coverage_nav.sim.report import save_report
from coverage_nav.sim.simulator import Simulator
from coverage_nav.sim.terrain_ride import grade_speed_limit
from coverage_nav.world import load_world

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
ROBOT = load_robot_config()


def terrain_world(tmp_path, shapes: str, start=(5.0, 5.0, 0.0), name="t"):
    path = tmp_path / f"{name}.world.yaml"
    path.write_text(f"map: {os.path.join(ROOT, 'maps', 'obstacle.yaml')}\n"
                    f"robot: {{start: {list(start)}}}\narea: [[0, 0], [10, 0], [10, 10], [0, 10]]\n"
                    f"terrain:\n  shapes:\n{shapes}")
    return load_world(str(path))


def plane(slope_deg, yaw=0.0):
    return f"  - {{type: plane, x: 5.0, y: 5.0, yaw: {yaw}, slope_deg: {slope_deg}}}\n"


def drive(sim, v, seconds, w=0.0):
    for _ in range(int(round(seconds / sim.config.dt))):
        sim.set_cmd(v, w)
        if sim.step().tipped_over:
            return True
    return False


@pytest.mark.parametrize("yaw, pitch, roll", [
    (0.0, -10.0, 0.0),                 # facing uphill: nose up (REP-103 pitch < 0)
    (math.pi, 10.0, 0.0),              # facing downhill
    (math.pi / 2, 0.0, -10.0),         # uphill on the right: left side down
    (math.pi / 4, -math.degrees(math.atan(math.tan(math.radians(10)) * math.cos(math.pi / 4))),
     -math.degrees(math.asin(math.sin(math.radians(10)) * math.sin(math.pi / 4)))),
])
def test_attitude_on_a_ten_degree_slope(tmp_path, yaw, pitch, roll):
    sim = Simulator(terrain_world(tmp_path, plane(10.0), (5.0, 5.0, yaw)), lidar=False)
    att = sim.attitude
    assert math.degrees(att.pitch) == pytest.approx(pitch, abs=1e-4)
    assert math.degrees(att.roll) == pytest.approx(roll, abs=1e-4)
    assert math.degrees(att.tilt) == pytest.approx(10.0, abs=1e-4)
    # base_link on the plane; the lowest sample lies no more than a corner's reach x tan 10 deg below it.
    assert att.z == pytest.approx(0.0, abs=1e-5) and 0.0 < att.drop <= 0.59 * math.tan(math.radians(10))


def test_grade_limits_the_speed_and_a_climb_too_steep_stalls(tmp_path):
    full, climb = math.radians(ROBOT.full_speed_grade_deg), math.radians(ROBOT.max_climb_deg)
    assert grade_speed_limit(math.radians(3.0), 1.0, full, climb) == 1.0
    expect = math.sin(full) / math.sin(math.radians(12.0))          # constant power
    assert grade_speed_limit(math.radians(12.0), 1.0, full, climb) == pytest.approx(expect)
    assert grade_speed_limit(math.radians(-12.0), 1.0, full, climb) == pytest.approx(expect)
    sim = Simulator(terrain_world(tmp_path, plane(12.0), (2.0, 5.0, 0.0)), lidar=False)
    drive(sim, 1.0, 3.0)
    assert sim.velocity[0] == pytest.approx(expect * ROBOT.max_vel_x, rel=1e-6)
    # Horizontal speed over the map: v cos(grade).
    x0 = sim.pose[0]
    drive(sim, 1.0, 1.0)
    assert (sim.pose[0] - x0) == pytest.approx(expect * math.cos(math.radians(12.0)), rel=1e-3)
    steep = Simulator(terrain_world(tmp_path, plane(ROBOT.max_climb_deg + 3.0), (5.0, 5.0, 0.0), "s"),
                      lidar=False)
    drive(steep, 1.0, 2.0)
    assert steep.pose[0] == pytest.approx(5.0) and steep.velocity[0] == 0.0    # stalled uphill
    drive(steep, -1.0, 2.0)
    assert steep.pose[0] < 4.8                   # backs down (power-limited: 0.27 m/s on 23 deg)


def test_tips_over_past_the_roll_limit_and_stays_down(tmp_path):
    ok = Simulator(terrain_world(tmp_path, plane(ROBOT.tip_over_roll_deg - 3.0, math.pi / 2)), lidar=False)
    assert not drive(ok, 0.5, 2.0) and ok.terrain_figures()["tipped_over"] is None
    assert ok.terrain_figures()["max_tilt_deg"] == pytest.approx(ROBOT.tip_over_roll_deg - 3.0, abs=1e-3)
    # Level ground up to x = 6, then a face tip_over_roll + 8 deg steep falling towards +x.
    side = ROBOT.tip_over_roll_deg + 8.0
    world = terrain_world(tmp_path, f"  - {{type: crest, x: 6.0, y: 0.0, yaw: 0.0, drop: 20.0, "
                                    f"face_deg: {side}}}\n", (2.0, 5.0, math.pi / 2), "roll")
    sim = Simulator(world, lidar=False)
    sim.teleport(4.0, 5.0, math.pi / 2)          # facing +y: the face will fall away on its right
    assert not drive(sim, 0.0, 0.1)
    sim.teleport(6.6, 5.0, math.pi / 2)          # on the face: left side up, past the limit
    tipped = drive(sim, 0.5, 0.1)
    figures = sim.terrain_figures()
    assert tipped and figures["tipped_over"]["roll_deg"] == pytest.approx(side, abs=0.5)
    before = sim.pose
    report = sim.set_cmd(1.0, 0.0)
    drive(sim, 1.0, 1.0)
    assert not report.accepted and "tipped over" in report.message and sim.pose == before


def test_driving_off_the_dump_edge_crosses_a_drop_and_tips_over():
    sim = Simulator(load_world(os.path.join(ROOT, "maps", "dump_edge.world.yaml")), lidar=False)
    sim.teleport(26.0, 12.0, 0.0)                # 4 m before the 8 m drop at x = 30, facing it
    assert drive(sim, 1.0, 10.0)
    f = sim.terrain_figures()
    assert f["dropoff_crossings"] == 1 and f["tipped_over"]["pitch_deg"] > ROBOT.tip_over_pitch_deg
    assert 30.0 < sim.pose[0] + ROBOT.half_length < 31.0          # its nose went over the edge


@pytest.mark.parametrize("drop, crossings", [(1.0, 1), (0.3, 0)])
def test_a_vertical_step_counts_from_half_a_metre(tmp_path, drop, crossings):
    world = terrain_world(tmp_path, f"  - {{type: crest, x: 7.0, y: 0.0, yaw: 0.0, drop: {drop}}}\n",
                          (3.0, 5.0, 0.0))
    sim = Simulator(world, lidar=False)
    drive(sim, 0.5, 12.0)
    assert sim.terrain_figures()["dropoff_crossings"] == crossings


def test_nosing_into_a_berm_is_no_drop_and_the_berm_stalls_the_base():
    sim = Simulator(load_world(os.path.join(ROOT, "maps", "ramp.world.yaml")), lidar=False)
    sim.teleport(5.0, 5.0, -math.pi / 2)         # facing the 0.6 m berm at y = 2
    drive(sim, 0.5, 8.0)
    f = sim.terrain_figures()
    assert f["dropoff_crossings"] == 0 and f["tipped_over"] is None
    assert sim.velocity[0] == 0.0 and sim.pose[1] > 2.5 and f["max_tilt_deg"] == pytest.approx(
        ROBOT.max_climb_deg, abs=1.0)


def test_odometry_drifts_more_on_a_slope(tmp_path):
    def distance_error(shapes):
        sim = Simulator(terrain_world(tmp_path, shapes, (1.0, 5.0, 0.0), "o"), lidar=False, seed=4)
        drive(sim, 0.5, 16.0)
        return math.hypot(*sim.odom_pose[:2]) / (sim.pose[0] - 1.0) - 1.0
    flat, slope = distance_error(plane(0.0)), distance_error(plane(10.0))
    s10, c10 = math.sin(math.radians(10)), math.cos(math.radians(10))
    expect = (1.0 + 0.01 + 0.2 * s10) / c10 - 1.0     # scale error, slip, surface vs map distance
    assert flat == pytest.approx(0.01, abs=0.005)
    assert slope == pytest.approx(expect, abs=0.01) and slope > 4 * flat


def test_report_has_the_terrain_fields(tmp_path):
    sim = Simulator(terrain_world(tmp_path, plane(8.0), (2.0, 5.0, 0.0)), lidar=False)
    drive(sim, 0.5, 2.0)
    paths = save_report(sim, str(tmp_path / "report"))
    doc = json.load(open(paths["summary.json"]))
    assert doc["max_tilt_deg"] == pytest.approx(8.0, abs=1e-3)
    assert doc["dropoff_crossings"] == 0 and doc["tipped_over"] is None
    flat = Simulator(load_world(os.path.join(ROOT, "maps", "simple.world.yaml")), lidar=False)
    assert flat.terrain_figures() == {"max_tilt_deg": 0.0, "dropoff_crossings": 0, "tipped_over": None}


def run_digest(world_path: str) -> str:
    """SHA-256 of a 3 s run: every pose, odometry pose and cloud (ranges, labels, xyz,
    intensity), and the collisions."""
    sim = Simulator(load_world(world_path), seed=3)
    h = hashlib.sha256()
    for k in range(150):
        sim.set_cmd(0.8, 0.3 * np.sin(0.05 * k))
        out = sim.step()
        h.update(np.array(sim.pose + sim.odom_pose, float).tobytes())
        if out.cloud is not None:
            for a in (out.cloud.range, out.cloud.label, out.cloud.xyz, out.cloud.intensity):
                h.update(np.ascontiguousarray(a).tobytes())
    h.update(str(sim.collisions).encode())
    return h.hexdigest()


# Recorded with the simulator of commit c394b3a, before terrain existed (same configs).
DIGESTS = {"obstacle": "901deb7cf0d005b5f3fffb48af10a091a876e5d6161dc980d7f37928e9ea13b1",
           "dynamic": "10ddea8a328d088dea153845016e2326adc03133fa7bc5b5f0bea0feabd6816f"}


@pytest.mark.parametrize("name", sorted(DIGESTS))
def test_worlds_without_terrain_run_bit_for_bit_as_before(name):
    assert run_digest(os.path.join(ROOT, "maps", f"{name}.world.yaml")) == DIGESTS[name]


def test_the_robot_rides_a_png_heightmap(tmp_path):
    import cv2
    # A 16-bit PNG grade: 1 mm per unit, rising 0.1 m per 0.5 m cell towards +y (11.3 deg).
    rows = np.arange(40)[::-1, None] * 100 + 1000          # row 0 is the top (north): highest
    cv2.imwrite(str(tmp_path / "grade.png"), np.repeat(rows, 40, axis=1).astype(np.uint16))
    path = tmp_path / "hm.world.yaml"
    path.write_text(f"map: {os.path.join(ROOT, 'maps', 'obstacle.yaml')}\nrobot: {{start: [5.0, 5.0, 1.5708]}}\n"
                    "area: [[0, 0], [10, 0], [10, 10], [0, 10]]\n"
                    "terrain:\n  heightmap: {file: grade.png, resolution: 0.5, origin: [-5.0, -5.0],"
                    " height_scale: 0.001}\n")
    sim = Simulator(load_world(str(path)), lidar=False)
    grade = math.degrees(math.atan(0.1 / 0.5))
    assert math.degrees(sim.attitude.pitch) == pytest.approx(-grade, abs=1e-3)   # facing up it
    assert math.degrees(sim.attitude.roll) == pytest.approx(0.0, abs=1e-3)
    # (5, 5) is 10 m = 20 cells above y = -5; the bottom cell's centre reads 1.0 m.
    assert sim.attitude.z == pytest.approx(1.0 + (10.0 - 0.25) * 0.2, abs=1e-4)
