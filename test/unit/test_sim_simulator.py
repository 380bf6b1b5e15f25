"""The Simulator as a whole: scan timing, ground-truth coverage, actors, determinism, report."""
import math
import os

import numpy as np
import pytest

from coverage_nav.robot_config import load_robot_config
from coverage_nav.sim.report import save_report
from coverage_nav.sim.simulator import Simulator
from coverage_nav.world import load_world
from sim_helpers import ROOT, make_sim


def test_scans_come_at_10_hz_of_sim_time(tmp_path):
    sim = make_sim(tmp_path)
    stamps = [e.cloud.stamp for e in sim.run(2.0, 0.5, 0.2) if e.cloud is not None]
    assert len(stamps) == 20
    assert np.allclose(np.diff(stamps), 0.1, atol=1e-9)


def test_ground_truth_coverage_follows_the_swept_disc():
    world = load_world(os.path.join(ROOT, "maps", "simple.world.yaml"))
    sim = Simulator(world, lidar=False)
    assert sim.coverage_percent() == pytest.approx(100 * math.pi * 0.58 ** 2 / 100.0, rel=0.05)
    sim.run(6.0, 1.0, 0.0)                      # accelerate 1 s (0.5 m), then 5 m at 1 m/s
    sim.run(2.0)                                # 0.5 s to the watchdog, braking: 1 m more
    driven = sim.pose[0] - 1.0
    assert driven == pytest.approx(6.5, abs=0.05)
    expected = (2 * 0.58 * driven + math.pi * 0.58 ** 2) / 100.0 * 100   # % of the 10 x 10 m area
    assert sim.coverage_percent() == pytest.approx(expected, rel=0.03)


def test_actor_walks_back_and_forth_at_its_speed():
    world = load_world(os.path.join(ROOT, "maps", "dynamic.world.yaml"))
    actor = world.actors[0]                      # [-1.5, 5] -> [11.5, 5] at 1 m/s from t = 2 s
    assert actor.position(0.0) == (-1.5, 5.0) and actor.position(2.0) == (-1.5, 5.0)
    assert actor.position(2.0 + 6.5) == pytest.approx((5.0, 5.0))
    assert actor.position(2.0 + 13.0) == pytest.approx((11.5, 5.0))
    assert actor.position(2.0 + 19.5) == pytest.approx((5.0, 5.0))
    assert actor.position(2.0 + 26.0) == pytest.approx((-1.5, 5.0))


def test_actor_is_seen_in_the_cloud_where_it_walks(tmp_path):
    person = {"type": "person", "radius": 0.3, "height": 1.8, "speed": 1.0, "loop": True,
              "waypoints": [[3.0, -3.0], [3.0, 3.0]]}
    sim = make_sim(tmp_path, actors=[person])
    from coverage_nav.sim import cloud as C
    for event in sim.run(3.0):
        if event.cloud is None:
            continue
        ax, ay = sim.world.actors[0].position(event.cloud.stamp)
        pts = event.cloud.xyz[event.cloud.label == C.ACTOR].astype(float)
        assert len(pts) > 10
        assert np.all(np.hypot(pts[:, 0] - ax, pts[:, 1] - ay) < 0.3 + 0.1)


def test_same_seed_replays_the_same_run(tmp_path):
    runs = []
    for seed in (3, 3, 4):
        sim = make_sim(tmp_path, seed=seed)
        clouds = [e.cloud.range for e in sim.run(1.0, 0.8, 0.5) if e.cloud is not None]
        runs.append((sim.odom_pose, np.concatenate([c.ravel() for c in clouds])))
    assert runs[0][0] == runs[1][0] and np.array_equal(runs[0][1], runs[1][1])
    assert runs[0][0] != runs[2][0] and not np.array_equal(runs[0][1], runs[2][1])


def test_lidar_off_leaves_the_odometry_unchanged(tmp_path):
    a, b = make_sim(tmp_path, lidar=True), make_sim(tmp_path, lidar=False)
    a.run(2.0, 0.5, 0.3)
    b.run(2.0, 0.5, 0.3)
    assert a.odom_pose == b.odom_pose and a.pose == b.pose


def test_report_writes_coverage_and_trajectory_pngs(tmp_path):
    world = load_world(os.path.join(ROOT, "maps", "obstacle.world.yaml"), load_robot_config().footprint)
    sim = Simulator(world, lidar=False)
    sim.run(3.0, 1.0, 0.3)
    paths = save_report(sim, str(tmp_path / "out"))
    for name in ("coverage.png", "trajectory.png", "trajectory.csv", "summary.json"):
        assert os.path.getsize(paths[name]) > 100
    rows = np.loadtxt(paths["trajectory.csv"], delimiter=",", skiprows=1)
    assert rows.shape[1] == 7 and rows[-1, 1] == pytest.approx(sim.pose[0], abs=1e-3)
