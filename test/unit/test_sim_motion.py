"""Kinematics, watchdog, command sanitising, odometry drift, collisions and teleport."""
import math

import numpy as np
import pytest

from coverage_nav.sim.kinematics import Limits, integrate_pose, sanitize_command
from coverage_nav.sim.odometry import Odometry
from coverage_nav.sim.settings import OdometryNoise
from sim_helpers import make_sim


def _drive(sim, seconds, v, w):
    """Command (v, w) every step; return arrays of true (v, w) and poses per step."""
    vel, poses = [], []
    for _ in range(int(round(seconds / sim.config.dt))):
        sim.set_cmd(v, w)
        sim.step()
        vel.append(sim.velocity)
        poses.append(sim.pose)
    return np.array(vel), np.array(poses)


def test_velocity_and_acceleration_limits_hold(tmp_path):
    sim = make_sim(tmp_path, lidar=False)
    dt, lim = sim.config.dt, sim.limits
    vel, poses = [], []
    for cmd in ((5.0, 5.0), (-5.0, -5.0), (0.3, 0.0), (1.0, -1.0)):
        a, b = _drive(sim, 2.0, *cmd)
        vel.append(a), poses.append(b)
    vel, poses = np.vstack(vel), np.vstack(poses)
    assert np.abs(vel[:, 0]).max() <= lim.max_vel_x + 1e-12
    assert np.abs(vel[:, 1]).max() <= lim.max_vel_theta + 1e-12
    acc = np.abs(np.diff(np.vstack([[0.0, 0.0], vel]), axis=0)) / dt
    assert acc[:, 0].max() <= lim.acc_lim_x + 1e-9
    assert acc[:, 1].max() <= lim.acc_lim_theta + 1e-9
    assert acc[:, 0].max() == pytest.approx(lim.acc_lim_x)      # the limit is actually reached
    step = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    assert step.max() <= lim.max_vel_x * dt + 1e-9
    assert vel[:, 0].max() == pytest.approx(1.0) and vel[:, 0].min() == pytest.approx(-1.0)


def test_watchdog_stops_the_robot_half_a_second_after_the_last_command(tmp_path):
    sim = make_sim(tmp_path, lidar=False)
    _drive(sim, 2.0, 1.0, 0.0)
    assert sim.velocity[0] == pytest.approx(1.0)
    t_last = sim.time
    stopped_at, fired = None, 0
    for _ in range(200):
        fired += sim.step().watchdog
        if stopped_at is None and sim.velocity[0] == 0.0:
            stopped_at = sim.time
    assert fired == 1
    # Full speed until the timeout, then braking at acc_lim_x (1 m/s^2) from 1 m/s.
    assert 0.5 + 1.0 - 0.05 <= stopped_at - t_last <= 0.5 + 1.0 + 0.05
    assert sim.velocity == (0.0, 0.0)


def test_commands_closer_than_the_timeout_keep_the_robot_moving(tmp_path):
    sim = make_sim(tmp_path, lidar=False)
    for _ in range(10):
        sim.set_cmd(0.5, 0.0)
        for _ in range(int(0.4 / sim.config.dt)):
            sim.step()
    assert sim.velocity[0] == pytest.approx(0.5)


@pytest.mark.parametrize("v,w", [(math.nan, 0.0), (0.0, math.inf), (-math.inf, math.nan), ("x", 0)])
def test_non_finite_command_is_ignored_and_reported(v, w):
    rep = sanitize_command(v, w, Limits())
    assert not rep.accepted and "ignored" in rep.message


def test_out_of_limit_command_is_clamped_and_reported():
    rep = sanitize_command(7.0, -3.0, Limits())
    assert rep.accepted and (rep.v, rep.w) == (1.0, -1.0) and "clamped" in rep.message
    assert sanitize_command(0.2, 0.1, Limits()).message == ""


def test_nan_commands_never_move_the_robot_beyond_limits(tmp_path):
    sim = make_sim(tmp_path, lidar=False)
    for _ in range(100):                    # a robot at rest stays at rest
        sim.set_cmd(math.nan, 1e9)
        sim.step()
    assert sim.pose == pytest.approx((0.0, 0.0, 0.0))
    rng = np.random.default_rng(1)
    junk = [math.nan, math.inf, -math.inf, 1e12, -1e12, 0.5]
    vmax = wmax = 0.0
    for _ in range(300):
        sim.set_cmd(rng.choice(junk), rng.choice(junk))
        sim.step()
        vmax, wmax = max(vmax, abs(sim.velocity[0])), max(wmax, abs(sim.velocity[1]))
    assert vmax <= 1.0 and wmax <= 1.0
    assert all(math.isfinite(v) for v in sim.pose + sim.odom_pose)


def _circle_loop(noise, seed):
    """Drive one full circle (r = 2 m) with true velocities; return odometry and truth."""
    odo = Odometry(noise, np.random.default_rng(seed))
    v, w, dt = 0.5, 0.25, 0.02
    n = int(round(2 * math.pi / w / dt))
    length = 0.0
    last = (0.0, 0.0)
    for _ in range(n):
        odo.update(v, w, dt)
        length += math.hypot(odo.pose[0] - last[0], odo.pose[1] - last[1])
        last = odo.pose[:2]
    return odo, n * w * dt, n * v * dt, length


def test_odometry_drift_over_a_closed_loop_lies_in_the_configured_band():
    noise = OdometryNoise()
    for seed in range(5):
        odo, turned, driven, odo_length = _circle_loop(noise, seed)
        yaw_err = math.remainder(odo.pose[2] - turned, 2 * math.pi)
        expected = odo.expected_yaw_error(turned, driven)           # 0.03 x 2π + 0.002 x 4π
        assert expected == pytest.approx(0.2136, abs=1e-3)
        assert abs(yaw_err - expected) <= 3 * noise.yaw_noise * math.sqrt(turned) + 1e-3
        # Distance reads scale_error more, give or take the random walk.
        scale = odo_length / driven - 1.0
        assert abs(scale - noise.scale_error) <= 3 * noise.trans_noise / math.sqrt(driven) + 1e-3
        # The loop does not close in odometry: the yaw error opens it by ~ r * yaw_err.
        gap = math.hypot(*odo.pose[:2])
        assert 0.5 * 2.0 * expected <= gap <= 2.0 * 2.0 * expected


def test_odometry_is_seeded_and_exact_without_noise():
    a, _, _, _ = _circle_loop(OdometryNoise(), 3)
    b, _, _, _ = _circle_loop(OdometryNoise(), 3)
    c, _, _, _ = _circle_loop(OdometryNoise(), 4)
    assert a.pose == b.pose and a.pose != c.pose
    exact, turned, _, _ = _circle_loop(OdometryNoise(0, 0, 0, 0, 0), 0)
    truth = (0.0, 0.0, 0.0)
    for _ in range(int(round(turned / 0.25 / 0.02))):
        truth = integrate_pose(truth, 0.5, 0.25, 0.02)
    assert exact.pose == pytest.approx(truth, abs=1e-9)
    assert math.hypot(*truth[:2]) < 0.01                   # and the loop closes


def test_fake_localization_transform_maps_odom_onto_the_truth(tmp_path):
    sim = make_sim(tmp_path, lidar=False, robot={"start": [1.0, -0.5, 0.3]})
    _drive(sim, 3.0, 0.7, 0.4)
    from coverage_nav.geometry import se2_compose
    assert se2_compose(sim.map_to_odom(), sim.odom_pose) == pytest.approx(sim.pose, abs=1e-9)
    assert sim.odom_pose != pytest.approx(sim.pose, abs=1e-3)


def test_collisions_stop_the_robot_before_the_wall_and_count_once_per_contact(tmp_path):
    sim = make_sim(tmp_path, lidar=False, walls=[(3.0, -2.0, 3.5, 2.0)])
    _drive(sim, 6.0, 1.0, 0.0)
    front = sim.pose[0] + 0.40
    assert 3.0 - 0.05 <= front <= 3.0 + 1e-9          # touching, never inside the wall
    assert sim.velocity == (0.0, 0.0)
    assert sim.collisions == 1 and sim.collision_log[0][3] == "wall"
    _drive(sim, 2.0, -0.5, 0.0)                        # back off: no new contact
    assert sim.collisions == 1 and sim.pose[0] < 2.2
    _drive(sim, 5.0, 1.0, 0.0)                         # and hit again
    assert sim.collisions == 2


def test_collision_with_an_unmapped_box_and_with_a_walking_person(tmp_path):
    box = {"type": "box", "x": 3.0, "y": 0.0, "yaw": 0.5, "size": [1.0, 1.0, 1.0]}
    person = {"type": "person", "radius": 0.3, "speed": 1.0, "loop": False,
              "waypoints": [[0.0, 5.0], [0.0, -5.0]]}
    sim = make_sim(tmp_path, lidar=False, obstacles=[box])
    _drive(sim, 6.0, 1.0, 0.0)
    assert sim.collisions == 1 and sim.collision_log[0][3] == "obstacles[0]"
    assert sim.checker.check(sim.pose) is None and 1.5 < sim.pose[0] < 2.6
    (tmp_path / "b").mkdir()
    still = make_sim(tmp_path / "b", lidar=False, actors=[person])
    events = still.run(8.0)
    assert still.collisions == 1 and [e.collision for e in events] == ["actors[0]"]
    assert still.pose == (0.0, 0.0, 0.0)            # the robot was hit standing; it did not move


def test_teleport_moves_the_robot_but_not_its_odometry_and_refuses_walls(tmp_path):
    sim = make_sim(tmp_path, lidar=False, walls=[(3.0, -2.0, 3.5, 2.0)])
    ok, msg = sim.teleport(3.2, 0.0, 0.0)
    assert not ok and "wall" in msg and sim.pose == (0.0, 0.0, 0.0)
    assert not sim.teleport(100.0, 0.0, 0.0)[0] and not sim.teleport(math.nan, 0, 0)[0]
    before = sim.odom_pose
    ok, _ = sim.teleport(-5.0, 4.0, 1.0)
    assert ok and sim.pose == (-5.0, 4.0, 1.0) and sim.odom_pose == before
