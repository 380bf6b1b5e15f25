"""The lidar on terrain: the cloud cast from the tilted sensor, ground returns on the
surface, nothing beyond a drop-off's edge, shapes standing on the ground, steep faces
labelled obstacles, and a level plane giving the flat ground's cloud."""
import math
import os

import numpy as np
import pytest

from coverage_nav.sim import cloud as C
from coverage_nav.sim.simulator import Simulator
from coverage_nav.sim.terrain_ray import rotation
from coverage_nav.world import load_world

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SIGMA = 0.015     # m, config/sim.yaml's range noise


def world(tmp_path, shapes: str, start, extra: str = "", name: str = "t"):
    path = tmp_path / f"{name}.world.yaml"
    body = (f"map: {os.path.join(ROOT, 'maps', 'obstacle.yaml')}\nrobot: {{start: {list(start)}}}\n"
            f"area: [[0, 0], [10, 0], [10, 10], [0, 10]]\n{extra}")
    if shapes:
        body += f"terrain:\n  shapes:\n{shapes}"
    path.write_text(body)
    return load_world(str(path))


def scan_in_map(sim):
    """The first scan's valid points in the map frame (N, 3) and their labels."""
    cloud = sim.lidar.scan(sim.pose, 0.0, sim.actor_states(), sim.attitude)
    att = sim.attitude
    rot = rotation(sim.pose[2], att.pitch, att.roll)
    sensor = np.array([sim.pose[0], sim.pose[1], att.z]) + rot @ sim.lidar.mount
    ok = cloud.range.ravel() > 0
    pts = cloud.xyz.reshape(-1, 3)[ok].astype(float) @ rot.T + sensor
    return pts, cloud.label.ravel()[ok], cloud


def test_ground_returns_on_a_slope_lie_on_it_within_noise(tmp_path):
    w = world(tmp_path, "  - {type: plane, x: 5.0, y: 5.0, yaw: 0.5, slope_deg: 12.0}\n", (5.0, 5.0, 1.0))
    sim = Simulator(w, seed=2)
    assert math.degrees(sim.attitude.tilt) == pytest.approx(12.0, abs=1e-3)
    pts, lab, _ = scan_in_map(sim)
    # Inside the raster (the map plus 10 m); beyond it the ground keeps its edge heights.
    g = (lab == C.GROUND) & (np.abs(pts[:, 0] - 5.0) < 14.0) & (np.abs(pts[:, 1] - 5.0) < 14.0)
    err = pts[g, 2] - w.terrain.height(pts[g, 0], pts[g, 1])
    assert g.sum() > 1500
    assert np.percentile(np.abs(err), 99) < 3 * SIGMA and np.abs(err).max() < 5 * SIGMA
    assert abs(err.mean()) < 0.003


def test_no_ground_returns_beyond_a_drop_off(tmp_path):
    # The ground ends at x = 8 in a 6 m vertical drop; the sensor is 4 m back, 0.5 m up.
    w = world(tmp_path, "  - {type: crest, x: 8.0, y: 0.0, yaw: 0.0, drop: 6.0}\n", (4.0, 5.0, 0.0))
    sim = Simulator(w, seed=1)
    pts, lab, cloud = scan_in_map(sim)
    beyond = (pts[:, 0] > 8.1) & (lab != C.OUTLIER)
    assert beyond.sum() == 0, pts[beyond][:5]
    near_edge = (lab == C.GROUND) & (pts[:, 0] > 7.0) & (pts[:, 0] < 8.0)
    assert near_edge.sum() >= 5
    # The beams over the edge come back with nothing (range 0): more than over flat ground.
    flat = Simulator(world(tmp_path, "", (4.0, 5.0, 0.0), name="flat"), seed=1)
    flat_cloud = flat.lidar.scan(flat.pose, 0.0)
    front = np.abs(np.remainder(sim.lidar.beams.azimuth + np.pi, 2 * np.pi) - np.pi) < 0.5
    missing = (cloud.range[:, front] == 0).sum()
    assert missing > (flat_cloud.range[:, front] == 0).sum() + 50


def test_obstacles_and_actors_stand_on_the_ground(tmp_path):
    extra = ("obstacles:\n- {type: cylinder, x: 8.0, y: 5.0, radius: 0.4, height: 1.0}\n"
             "actors:\n- {type: person, radius: 0.3, height: 1.8, speed: 0.0,"
             " waypoints: [[5.0, 8.0], [5.0, 9.0]]}\n")
    w = world(tmp_path, "  - {type: plane, x: 5.0, y: 5.0, yaw: 0.0, slope_deg: 10.0}\n", (4.0, 5.0, 0.0), extra)
    sim = Simulator(w, seed=1)
    pts, lab, _ = scan_in_map(sim)
    for label, (x, y, h) in ((C.OBSTACLE, (8.0, 5.0, 1.0)), (C.ACTOR, (5.0, 8.0, 1.8))):
        near = (lab == label) & (np.hypot(pts[:, 0] - x, pts[:, 1] - y) < 1.0)
        base = float(w.terrain.height(x, y))
        z = pts[near, 2]
        assert near.sum() >= 10
        # Tops at ground + height (the beams lie ~0.15 m apart up there), none below ground.
        assert base + h - 0.35 < z.max() < base + h + 3 * SIGMA, (label, base, z.max())
        assert z.min() > base - 0.4 * math.tan(math.radians(10.0)) - 3 * SIGMA


def test_berm_faces_are_obstacles_and_the_ramp_is_ground():
    w = load_world(os.path.join(ROOT, "maps", "ramp.world.yaml"))
    sim = Simulator(w, seed=1)
    sim.teleport(11.0, 6.0, 0.0)
    pts, lab, _ = scan_in_map(sim)
    berm = (np.abs(pts[:, 1] - 2.0) > 0.15) & (np.abs(pts[:, 1] - 2.0) < 0.7) & \
        (pts[:, 0] > 6.0) & (pts[:, 0] < 13.0) & (lab != C.OUTLIER)
    ramp = (pts[:, 0] > 15.0) & (pts[:, 0] < 25.0) & (pts[:, 1] > 4.0) & (pts[:, 1] < 12.0) & \
        (lab != C.OUTLIER)
    assert berm.sum() >= 20 and ramp.sum() >= 100
    assert (lab[berm] == C.OBSTACLE).mean() > 0.9
    assert (lab[ramp] == C.GROUND).mean() > 0.99


def test_a_level_plane_gives_the_flat_grounds_cloud(tmp_path):
    flat = Simulator(world(tmp_path, "", (3.0, 4.0, 0.7), name="flat"), seed=5)
    level = Simulator(world(tmp_path, "  - {type: plane, x: 0, y: 0, yaw: 0, slope_deg: 0}\n",
                            (3.0, 4.0, 0.7)), seed=5)
    a = flat.lidar.scan(flat.pose, 0.0)
    b = level.lidar.scan(level.pose, 0.0, (), level.attitude)
    both = (a.range > 0) & (b.range > 0)
    assert ((a.range > 0) == (b.range > 0)).mean() > 0.999 and both.sum() > 3000
    assert np.abs(a.range[both] - b.range[both]).max() < 1e-3
    assert (a.label == b.label).mean() > 0.999
