"""The Ouster-like lidar: ranges, ground geometry, self-hits, dust, no-returns, shapes,
and the ouster-ros point layout."""
import math

import numpy as np

from coverage_nav.sim import cloud as C
from sim_helpers import make_sim

SIGMA = 0.015
QUIET = {"dust_rate": 0.0, "self_hit_rate": 0.0}


def _scan(sim, pose=None, actors=()):
    return sim.lidar.scan(sim.pose if pose is None else pose, 0.0, actors)


def _beam_angles(sim):
    b = sim.lidar.beams
    return np.broadcast_to(b.elevation[:, None], b.dirs.shape[:2]), np.broadcast_to(b.azimuth, b.dirs.shape[:2])


def test_a_wall_at_a_known_distance_returns_points_at_that_range_within_3_sigma(tmp_path):
    # Wall face at x = 5 m; the sensor sits 0 m in front of base_link, so 5 m away.
    sim = make_sim(tmp_path, walls=[(5.0, -15.0, 5.5, 15.0)], noise=QUIET)
    cloud = _scan(sim)
    elev, azim = _beam_angles(sim)
    on_wall = cloud.label == C.STATIC
    expected = 5.0 / (np.cos(elev) * np.cos(azim))
    resid = (cloud.range - expected)[on_wall]
    assert on_wall.sum() > 1000
    assert abs(resid.mean()) < 0.1 * SIGMA
    assert 0.9 * SIGMA < resid.std() < 1.1 * SIGMA
    assert np.mean(np.abs(resid) <= 3 * SIGMA) > 0.99
    # The wall is 2 m high (wall_height): nothing of it above 2 m, beams there miss.
    z_world = cloud.xyz[..., 2][on_wall] + 0.5
    assert z_world.max() <= 2.0 + 3 * SIGMA and z_world.max() > 1.8


def test_ground_returns_fall_where_the_beam_geometry_says(tmp_path):
    sim = make_sim(tmp_path, noise=QUIET)
    cloud = _scan(sim)
    elev, _ = _beam_angles(sim)
    ground = cloud.label == C.GROUND
    # Range along a beam of elevation e < 0 to the plane 0.5 m below the sensor.
    resid = cloud.range[ground] - 0.5 / np.sin(-elev[ground])
    assert abs(resid.mean()) < 0.1 * SIGMA and 0.9 * SIGMA < resid.std() < 1.1 * SIGMA
    assert np.mean(np.abs(resid) <= 3 * SIGMA) > 0.99
    z = cloud.xyz[ground][:, 2]
    assert np.all(np.abs(z + 0.5) <= 5 * SIGMA * np.abs(np.sin(elev[ground])) + 1e-4)
    # Every downward beam that is not shadowed by the body and reaches the ground within
    # 35 m returns ground, nothing else (no walls in range).
    b = sim.lidar.beams
    reach = (elev < 0) & (0.5 / np.sin(-np.minimum(elev, -1e-9)) <= 35.0) & ~b.body_blocked
    assert np.array_equal(ground, reach)


def test_beams_without_a_return_report_range_zero_and_the_origin(tmp_path):
    sim = make_sim(tmp_path, noise=QUIET)
    cloud = _scan(sim)
    none = cloud.label == C.NONE
    elev, _ = _beam_angles(sim)
    assert np.all(none[elev > 0])                       # open sky
    assert np.all(cloud.range[none] == 0) and np.all(cloud.xyz[none] == 0)
    rec = cloud.to_records()
    assert np.all(rec["range"][none] == 0) and np.all(rec["x"][none] == 0)


def test_self_hits_lie_inside_the_body_box_and_are_few(tmp_path):
    sim = make_sim(tmp_path, noise={"dust_rate": 0.0})
    n_body = sim.lidar.beams.body_beams.size
    counts = []
    for k in range(5):
        cloud = _scan(sim)
        pts = cloud.xyz[cloud.label == C.SELF].astype(float) + (0.0, 0.0, 0.5)   # base_link
        xmin, xmax, ymin, ymax, zmin, zmax = sim.robot.body_box
        eps = 1e-5
        assert np.all((pts[:, 0] >= xmin - eps) & (pts[:, 0] <= xmax + eps)
                      & (pts[:, 1] >= ymin - eps) & (pts[:, 1] <= ymax + eps)
                      & (pts[:, 2] >= zmin - eps) & (pts[:, 2] <= zmax + eps))
        counts.append(len(pts))
    rate = sim.config.lidar.self_hit_rate
    mean, sd = n_body * rate, math.sqrt(n_body * rate * (1 - rate))
    assert abs(np.mean(counts) - mean) <= 3 * sd
    assert 5 <= np.mean(counts) <= 100                  # "a few" per scan


def test_dust_returns_come_at_the_configured_rate_and_near_range(tmp_path):
    sim = make_sim(tmp_path, noise={"self_hit_rate": 0.0, "dust_rate": 0.01})
    counts = []
    for _ in range(5):
        cloud = _scan(sim)
        dust = cloud.label == C.OUTLIER
        assert np.all((cloud.range[dust] >= 0.3) & (cloud.range[dust] <= 4.0))
        counts.append(dust.sum())
    # Beams shadowed by the body cannot see dust beyond it.
    n = cloud.range.size - sim.lidar.beams.body_beams.size
    assert abs(np.mean(counts) - 0.01 * n) <= 3 * math.sqrt(0.01 * n) / math.sqrt(5) + 3


def test_boxes_cylinders_and_actors_are_seen_where_they_stand(tmp_path):
    obstacles = [{"type": "box", "x": 4.0, "y": 0.0, "yaw": 0.0, "size": [1.0, 2.0, 1.2]},
                 {"type": "cylinder", "x": 0.0, "y": 4.0, "radius": 0.5, "height": 1.0}]
    sim = make_sim(tmp_path, obstacles=obstacles, noise={**QUIET, "range_noise_sigma": 0.0})
    cloud = _scan(sim, actors=[(-4.0, 0.0, 0.3, 1.8)])
    xyz = cloud.xyz.astype(float)
    box = (cloud.label == C.OBSTACLE) & (xyz[..., 0] > 2)
    assert box.sum() > 50
    assert np.all(np.abs(xyz[box][:, 0] - 3.5) <= 1e-3)       # the near face
    assert xyz[box][:, 2].max() + 0.5 <= 1.2 + 1e-3
    cyl = (cloud.label == C.OBSTACLE) & (xyz[..., 1] > 2)
    assert cyl.sum() > 20
    assert np.all(np.abs(np.hypot(xyz[cyl][:, 0], xyz[cyl][:, 1] - 4.0) - 0.5) <= 1e-3)
    actor = cloud.label == C.ACTOR
    assert actor.sum() > 20
    assert np.all(np.abs(np.hypot(xyz[actor][:, 0] + 4.0, xyz[actor][:, 1]) - 0.3) <= 1e-3)
    assert xyz[actor][:, 2].max() + 0.5 <= 1.8 + 1e-3


def test_a_box_lower_than_the_sensor_returns_from_its_top_face(tmp_path):
    obstacles = [{"type": "box", "x": 3.0, "y": 0.0, "yaw": 0.0, "size": [2.0, 2.0, 0.3]}]
    sim = make_sim(tmp_path, obstacles=obstacles, noise={**QUIET, "range_noise_sigma": 0.0})
    cloud = _scan(sim)
    xyz = cloud.xyz[cloud.label == C.OBSTACLE].astype(float)
    top = np.abs(xyz[:, 2] + 0.5 - 0.3) < 1e-4
    front = np.abs(xyz[:, 0] - 2.0) < 1e-4
    assert top.sum() > 10 and front.sum() > 10 and np.all(top | front)
    assert np.all((xyz[top][:, 0] >= 2.0 - 1e-4) & (xyz[top][:, 0] <= 4.0 + 1e-4))


def test_scan_follows_the_robot_pose_and_columns_turn_clockwise(tmp_path):
    sim = make_sim(tmp_path, walls=[(5.0, -15.0, 5.5, 15.0)], noise=QUIET)
    b = sim.lidar.beams
    facing = _scan(sim, pose=(0.0, 0.0, 0.0))
    turned = _scan(sim, pose=(0.0, 0.0, math.pi / 2))      # wall now on the right (-y)
    mid = b.channels // 2
    assert facing.label[mid, b.columns // 2] == C.STATIC          # column W/2 looks forward
    assert turned.label[mid, 3 * b.columns // 4] == C.STATIC      # W * 3/4 looks right
    assert b.azimuth[1] < b.azimuth[0]


def test_records_use_the_ouster_ros_point_layout(tmp_path):
    sim = make_sim(tmp_path, profile="64x1024")
    cloud = _scan(sim)
    rec, lab = cloud.to_records(), cloud.to_records(with_label=True)
    assert rec.shape == (64, 1024) and rec.dtype.itemsize == 48 and lab.dtype.itemsize == 48
    offsets = {n: rec.dtype.fields[n][1] for n in rec.dtype.names}
    assert offsets == {"x": 0, "y": 4, "z": 8, "intensity": 16, "t": 20, "reflectivity": 24,
                       "ring": 26, "ambient": 28, "range": 32}
    assert lab.dtype.fields["label"][1] == 36
    assert np.array_equal(rec["ring"][:, 0], np.arange(64))
    assert rec["t"][0, -1] < 100_000_000 and np.all(np.diff(rec["t"][0].astype(int)) > 0)
    ok = rec["range"] > 0
    assert np.allclose(rec["range"][ok] / 1000.0, np.linalg.norm(cloud.xyz[ok], axis=1), atol=1e-3)


def test_same_seed_gives_the_same_cloud(tmp_path):
    a = make_sim(tmp_path, seed=7)
    b = make_sim(tmp_path, seed=7)
    c = make_sim(tmp_path, seed=8)
    ca, cb, cc = _scan(a), _scan(b), _scan(c)
    assert np.array_equal(ca.range, cb.range) and np.array_equal(ca.label, cb.label)
    assert not np.array_equal(ca.range, cc.range)
