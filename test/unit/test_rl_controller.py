"""ROS-free core of the RL local planner (coverage_nav.rl.controller): stale and blind
data stop the robot, bad goals are refused with a reason, the turn in place ends within
tolerance (or is refused beside an obstacle), no progress aborts, the safety clamp counts
its interventions, and a closed loop with the scripted teacher as the policy reaches a
goal behind a wall."""
import math
import os

import numpy as np
import pytest
import yaml

from coverage_nav.rl import controller as C
from coverage_nav.rl.observation import ObservationConfig
from coverage_nav.robot_config import load_robot_config

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
ROBOT = load_robot_config()
HX, HY = 0.40, 0.42


class FixedPolicy:
    """A policy that always answers ``action`` and keeps the observations it saw."""

    def __init__(self, action=(0.5, 0.0)):
        self.obs_cfg = ObservationConfig()
        self.action = np.asarray(action, np.float32)
        self.seen = []

    def act(self, obs):
        self.seen.append(np.asarray(obs))
        return self.action


class TeacherPolicy:
    """coverage_nav.rl.teacher's scripted driver behind the Policy interface."""

    def __init__(self):
        from coverage_nav.rl.teacher import Teacher
        from coverage_nav.sim.kinematics import Limits
        self.obs_cfg = ObservationConfig()
        self.teacher = Teacher(self.obs_cfg, Limits.from_robot(ROBOT), (HX, HY))

    def act(self, obs):
        return self.teacher.act(np.asarray(obs)[None])[0]


def open_grid(size=20.0, res=0.05, walls=()):
    """ROS occupancy values of a size x size m room (origin 0, 0) with a border wall and
    extra wall rectangles (x0, y0, x1, y1)."""
    n = int(round(size / res))
    data = np.zeros((n, n), np.int8)
    data[:2, :] = data[-2:, :] = data[:, :2] = data[:, -2:] = 100
    for x0, y0, x1, y1 in walls:
        data[int(y0 / res):int(y1 / res), int(x0 / res):int(x1 / res)] = 100
    return data, res


def make_controller(policy=None, grid=None, goal=(10.0, 10.0, 0.0), now=0.0, **cfg):
    data, res = grid or open_grid()
    ctl = C.RLController(policy or FixedPolicy(), ROBOT, C.RLControllerConfig(**cfg))
    field = C.make_field(C.field_grid(data, res, (0.0, 0.0)), goal[:2])
    ctl.start(goal, field, now)
    return ctl


def ring(r=3.0, n=180):
    """Returns on a circle of radius r round the robot (base_link)."""
    a = np.linspace(-math.pi, math.pi, n, endpoint=False)
    return np.c_[r * np.cos(a), r * np.sin(a)]


def sensors(pose, t, points=None, vel=(0.0, 0.0)):
    return C.Sensors(points=ring() if points is None else points, cloud_stamp=t, pose=tuple(pose),
                     pose_stamp=t, vel=tuple(vel), odom_stamp=t)


# --- stale and blind data ---------------------------------------------------------------------
def test_a_stale_cloud_gives_zero_then_aborts_after_stale_abort_time():
    ctl = make_controller()
    pose = (5.0, 10.0, 0.0)
    assert ctl.step(sensors(pose, 0.0), 0.0).status == "drive"
    s = sensors(pose, 0.0)
    s.pose_stamp = s.odom_stamp = 0.75          # pose and odometry fresh, the cloud 0.75 s old
    cmd = ctl.step(s, 0.75)
    assert (cmd.v, cmd.w, cmd.status) == (0.0, 0.0, "stale") and "no cloud for 0.75 s" in cmd.reason
    assert ctl.active, "the goal is kept while stale"
    for t in np.arange(0.875, 7.0, 0.125):   # exact binary fractions
        s.pose_stamp = s.odom_stamp = t
        cmd = ctl.step(s, t)
        if cmd.status != "stale":
            break
        assert (cmd.v, cmd.w) == (0.0, 0.0)
    assert cmd.status == "aborted" and "stale data for 5.0 s" in cmd.reason and "no cloud" in cmd.reason
    assert t == 0.75 + 5.0, "stale_abort_time after the first stale cycle"
    assert (cmd.v, cmd.w) == (0.0, 0.0)


@pytest.mark.parametrize("what", ["pose", "odom"])
def test_stale_pose_or_odometry_gives_zero(what):
    ctl = make_controller()
    s = sensors((5.0, 10.0, 0.0), 1.0)
    setattr(s, f"{what}_stamp", 0.4)
    cmd = ctl.step(s, 1.0)
    assert (cmd.v, cmd.w, cmd.status) == (0.0, 0.0, "stale")
    assert ("pose" if what == "pose" else "odometry") in cmd.reason


@pytest.mark.parametrize("points", [np.zeros((0, 2)), np.full((50, 2), np.nan),
                                    np.c_[np.linspace(-0.4, 0.4, 20), np.full(20, 0.3)]])
def test_a_blind_cloud_is_stale_never_free_space(points):
    ctl = make_controller()
    cmd = ctl.step(sensors((5.0, 10.0, 0.0), 0.0, points=points), 0.0)
    assert (cmd.v, cmd.w, cmd.status) == (0.0, 0.0, "stale") and "blind" in cmd.reason


def test_nothing_received_yet_is_stale():
    ctl = make_controller()
    cmd = ctl.step(C.Sensors(), 0.0)
    assert cmd.status == "stale" and "no cloud yet" in cmd.reason


# --- goals ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("position, q, words", [
    ((1.0, 2.0, 0.0), (0.0, 0.0, float("nan"), 1.0), "not a unit quaternion"),
    ((1.0, 2.0, 0.0), (float("nan"),) * 4, "not a unit quaternion"),
    ((1.0, 2.0, 0.0), (0.0, 0.0, 0.0, 0.0), "not a unit quaternion"),
    ((1.0, 2.0, 0.0), (0.0, 0.0, 0.5, 0.5), "not a unit quaternion"),
    ((float("inf"), 2.0, 0.0), (0.0, 0.0, 0.0, 1.0), "not finite"),
])
def test_bad_goal_poses_are_refused_with_the_reason(position, q, words):
    with pytest.raises(C.GoalError, match=words):
        C.goal_from_pose(position, q)


def test_a_good_goal_pose_gives_its_yaw():
    x, y, yaw = C.goal_from_pose((1.0, 2.0, 0.0), (0.0, 0.0, math.sin(0.6), math.cos(0.6)))
    assert (x, y) == (1.0, 2.0) and yaw == pytest.approx(1.2)


def test_goals_off_the_map_or_in_a_wall_are_refused_and_an_unreachable_start_aborts():
    data, res = open_grid(walls=[(8.0, 0.0, 8.2, 20.0)])    # a wall cuts the room in two
    grid = C.field_grid(data, res, (0.0, 0.0))
    with pytest.raises(C.GoalError, match="outside the map"):
        C.make_field(grid, (30.0, 5.0))
    with pytest.raises(C.GoalError, match="in an obstacle"):
        C.make_field(grid, (8.1, 5.0))
    ctl = make_controller(grid=(data, res), goal=(12.0, 10.0, 0.0))
    cmd = ctl.step(sensors((4.0, 10.0, 0.0), 0.0), 0.0)
    assert cmd.status == "aborted" and "cannot be reached" in cmd.reason


def test_field_grid_pools_occupied_cells_to_the_coarser_resolution():
    data = np.zeros((5, 7), np.int8)
    data[0, 0] = 100
    data[4, 6] = 70
    data[2, 3] = -1
    occ, unknown, res, origin = C.field_grid(data, 0.05, (1.0, 2.0, 0.0), 65, 0.1)
    assert occ.shape == (3, 4) and res == pytest.approx(0.1) and origin == (1.0, 2.0)
    assert occ[0, 0] and occ[2, 3] and occ.sum() == 2
    assert unknown[1, 1], "a block with an unknown cell and no occupied one is unknown"
    assert unknown[2, :3].all(), "the padding row is unknown"
    occ, _, res, _ = C.field_grid(data, 0.1, (0.0, 0.0), 65, 0.1)
    assert occ.shape == data.shape and res == 0.1


# --- the drive ----------------------------------------------------------------------------------
def test_drive_builds_the_observation_and_decodes_the_action():
    policy = FixedPolicy((0.5, -0.25))
    ctl = make_controller(policy, goal=(8.0, 10.0, 0.0))
    cmd = ctl.step(sensors((5.0, 10.0, 0.0), 0.0, vel=(0.5, 0.1)), 0.0)
    assert cmd.status == "drive" and (cmd.v, cmd.w) == pytest.approx((0.5, -0.25))
    obs, n = policy.seen[-1], ObservationConfig().n_sectors
    assert obs.shape == (ObservationConfig().size,)
    assert obs[:n] == pytest.approx(np.full(n, 3.0 / 6.0), abs=0.01), "the ring of returns at 3 m"
    assert obs[n:n + 3] == pytest.approx([3.0 / 6.0, 1.0, 0.0], abs=1e-6), "the goal 3 m ahead"
    assert obs[n + 4] > 0.99, "the carrot ahead on a straight path"
    assert obs[n + 6:] == pytest.approx([0.5, 0.1])
    assert ctl.inference.count == 1 and ctl.inference.mean >= 0.0


def test_the_turn_in_place_ends_within_the_yaw_tolerance_without_driving():
    ctl = make_controller(goal=(10.0, 10.0, 2.5))
    pose, w, t, dt = np.array([10.05, 10.0, -0.5]), 0.0, 0.0, 0.1
    braking = 0
    for _ in range(200):
        cmd = ctl.step(sensors(pose, t, vel=(0.0, w)), t)    # a base that follows at once
        if cmd.status != "rotate":
            break
        braking += cmd.reason == "braking"
        assert cmd.v == 0.0 and (0.3 - 1e-9 <= abs(cmd.w) <= 1.0 or cmd.reason == "braking")
        w = cmd.w
        pose[2] += w * dt
        t += dt
    assert cmd.status == "succeeded" and "goal reached" in cmd.reason
    assert braking == 1, "one cycle to stop the turn before the success"
    assert abs(math.remainder(pose[2] - 2.5, 2 * math.pi)) < 0.1
    assert 2.0 < ctl.rotate_time < 6.0, "3 rad at 0.3-1.0 rad/s"
    assert "rotate_s" in ctl.summary()


def test_success_waits_for_the_base_to_stop():
    ctl = make_controller(goal=(10.0, 10.0, 0.0))
    cmd = ctl.step(sensors((9.9, 10.0, 0.0), 0.0, vel=(0.4, 0.0)), 0.0)
    assert (cmd.v, cmd.w, cmd.status, cmd.reason) == (0.0, 0.0, "rotate", "braking")
    assert ctl.step(sensors((9.95, 10.0, 0.0), 0.1, vel=(0.05, 0.0)), 0.1).status == "succeeded"


def test_a_quarter_turn_beside_a_wall_goes_when_its_sweep_is_clear():
    ctl = make_controller(goal=(10.0, 10.0, 0.2))
    wall = np.c_[np.full(40, 0.55), np.linspace(-2.0, 2.0, 40)]     # 0.15 m off the front face
    cmd = ctl.step(sensors((10.0, 10.0, 0.0), 0.0, points=wall), 0.0)
    assert cmd.status == "rotate" and cmd.w > 0       # 0.2 rad sweeps 0.475 m ahead: 0.075 m clear


def test_the_turn_is_refused_with_an_obstacle_in_the_swept_circle():
    ctl = make_controller(goal=(10.0, 10.0, 1.5))
    front = np.c_[np.full(40, 0.55), np.linspace(-2.0, 2.0, 40)]    # 0.15 m off the front face
    wall = np.r_[front, front * (-1.0, 1.0)]                         # and off the back: no room
    cmd = ctl.step(sensors((10.0, 10.0, 0.0), 0.0, points=wall), 0.0)
    assert cmd.status == "aborted" and "cannot turn in place" in cmd.reason and (cmd.v, cmd.w) == (0.0, 0.0)


def test_a_goal_yaw_already_within_tolerance_succeeds_even_beside_a_wall():
    ctl = make_controller(goal=(10.0, 10.0, 0.05))
    wall = np.c_[np.full(40, 0.55), np.linspace(-2.0, 2.0, 40)]
    assert ctl.step(sensors((10.0, 10.0, 0.0), 0.0, points=wall), 0.0).status == "succeeded"


def test_no_progress_aborts_after_progress_timeout():
    ctl = make_controller(FixedPolicy((0.0, 0.0)))
    pose = (5.0, 10.0, 0.0)
    for t in np.arange(0.0, 15.05, 0.1):
        assert ctl.step(sensors(pose, t), t).status == "drive"
    cmd = ctl.step(sensors(pose, 15.2), 15.2)
    assert cmd.status == "aborted" and "no progress" in cmd.reason


def test_progress_resets_the_no_progress_clock():
    ctl = make_controller(FixedPolicy((0.0, 0.0)))
    x = 3.0
    for t in np.arange(0.0, 40.0, 0.1):
        x += 0.003                                   # 0.3 m per 10 s: just enough
        assert ctl.step(sensors((x, 10.0, 0.0), t), t).status == "drive"


def test_the_clamp_slows_the_drive_into_a_return_to_what_can_stop_and_counts_it():
    ctl = make_controller(FixedPolicy((1.0, 0.0)))
    wall = np.c_[np.full(40, 0.60), np.linspace(-2.0, 2.0, 40)]     # 0.20 m ahead of the front face
    for k in range(3):
        cmd = ctl.step(sensors((5.0, 10.0, 0.0), 0.1 * k, points=wall), 0.1 * k)
        assert cmd.status == "drive" and cmd.reason == "clamped" and cmd.w == 0.0
        # 0.2 s at v, then v^2 / 2 (acc_lim_x 1.0) to stop, within 0.20 - 0.03 m: v = 0.25.
        assert cmd.v == pytest.approx(0.25)
        assert cmd.v * 0.2 + cmd.v ** 2 / 2.0 <= 0.17
    assert ctl.clamp_interventions == 3 and "clamp_interventions 3" in ctl.summary()


def test_the_clamp_allows_for_braking_only_when_asked():
    wall = np.c_[np.full(40, 0.90), np.linspace(-2.0, 2.0, 40)]     # 0.50 m ahead of the front face
    # The arc alone (0.2 s at 0.8 m/s = 0.16 m) stays clear; with its 0.32 m to stop it does not.
    assert C.clamp_command(wall, 0.8, 0.0, HX, HY, 0.03, 0.2) == (0.8, 0.0, False)
    v, w, clamped = C.clamp_command(wall, 0.8, 0.0, HX, HY, 0.03, 0.2, decel=1.0)
    assert clamped and w == 0.0 and v == pytest.approx(0.6)       # 3/4 of 0.8: 0.30 m
    assert v * 0.2 + v ** 2 / 2.0 <= 0.47


def test_the_clamp_still_stops_at_a_return_on_the_face():
    wall = np.c_[np.full(40, 0.42), np.linspace(-2.0, 2.0, 40)]     # 0.02 m ahead
    assert C.clamp_command(wall, 0.5, 0.3, HX, HY, 0.03, 0.2, decel=1.0)[:2] in ((0.0, 0.3), (0.0, 0.0))


def test_the_clamp_lets_the_robot_back_off_and_drive_along_a_wall():
    wall_ahead = np.c_[np.full(40, 0.50), np.linspace(-2.0, 2.0, 40)]
    assert C.clamp_command(wall_ahead, -0.5, 0.0, HX, HY, 0.1, 0.3) == (-0.5, 0.0, False)
    wall_beside = np.c_[np.linspace(-3.0, 3.0, 120), np.full(120, 0.47)]
    assert C.clamp_command(wall_beside, 1.0, 0.0, HX, HY, 0.1, 0.3) == (1.0, 0.0, False)
    # Turning away from that wall swings the rear corner into it, in place too: straight on.
    assert C.clamp_command(wall_beside, 1.0, 1.0, HX, HY, 0.1, 0.3) == (1.0, 0.0, True)
    # Boxed in ahead and beside: stop.
    corner = np.vstack([wall_beside, np.c_[np.full(40, 0.52), np.linspace(-2.0, 2.0, 40)]])
    assert C.clamp_command(corner, 1.0, 1.0, HX, HY, 0.1, 0.3) == (0.0, 0.0, True)


def test_the_clamp_can_be_switched_off():
    ctl = make_controller(FixedPolicy((1.0, 0.0)), clamp_distance=0.0)
    wall = np.c_[np.full(40, 0.60), np.linspace(-2.0, 2.0, 40)]
    assert ctl.step(sensors((5.0, 10.0, 0.0), 0.0, points=wall), 0.0).v == 1.0
    assert ctl.clamp_interventions == 0


def test_cancel_leaves_the_controller_idle_with_zero():
    ctl = make_controller()
    ctl.cancel()
    cmd = ctl.step(sensors((5.0, 10.0, 0.0), 0.0), 0.0)
    assert (cmd.v, cmd.w, cmd.status) == (0.0, 0.0, "idle") and not ctl.active


# --- closed loop ------------------------------------------------------------------------------
def _wall_points(segments, pose, step=0.05, max_range=8.0):
    """Points along wall segments (x0, y0, x1, y1) seen from pose, in base_link."""
    pts = []
    for x0, y0, x1, y1 in segments:
        n = max(2, int(math.hypot(x1 - x0, y1 - y0) / step))
        pts.append(np.c_[np.linspace(x0, x1, n), np.linspace(y0, y1, n)])
    p = np.vstack(pts) - pose[:2]
    c, s = math.cos(pose[2]), math.sin(pose[2])
    local = p @ np.array([[c, -s], [s, c]])
    return local[np.hypot(local[:, 0], local[:, 1]) < max_range]


def test_the_teacher_as_policy_reaches_a_goal_behind_a_wall():
    # A wall across the room at x = 10 with a 2 m gap at y in [14, 16].
    walls = [(10.0, 0.0, 10.2, 14.0), (10.0, 16.0, 10.2, 20.0)]
    data, res = open_grid(walls=walls)
    segments = [(10.1, 0.0, 10.1, 14.0), (10.1, 16.0, 10.1, 20.0),
                (0.05, 0.05, 19.95, 0.05), (19.95, 0.05, 19.95, 19.95),
                (19.95, 19.95, 0.05, 19.95), (0.05, 19.95, 0.05, 0.05)]
    ctl = make_controller(TeacherPolicy(), grid=(data, res), goal=(15.0, 5.0, -1.0))
    pose, vel, t, dt = np.array([5.0, 5.0, 0.0]), np.zeros(2), 0.0, 0.1
    path = []
    for _ in range(900):
        cmd = ctl.step(sensors(pose, t, points=_wall_points(segments, pose), vel=vel), t)
        if cmd.status in ("succeeded", "aborted"):
            break
        vel += np.clip(np.array([cmd.v, cmd.w]) - vel, [-0.1, -0.2], [0.1, 0.2])   # acc limits x dt
        pose += [vel[0] * math.cos(pose[2]) * dt, vel[0] * math.sin(pose[2]) * dt, vel[1] * dt]
        path.append(pose.copy())
        t += dt
    assert cmd.status == "succeeded", (cmd.reason, pose)
    assert math.hypot(pose[0] - 15.0, pose[1] - 5.0) < 0.25
    assert max(p[1] for p in path) > 13.5, "through the gap, not through the wall"
    assert ctl.inference.count > 50


# --- parameters -------------------------------------------------------------------------------
def test_config_yaml_sets_the_declared_defaults_and_unknown_keys_are_refused():
    with open(os.path.join(ROOT, "config", "rl_controller.yaml")) as f:
        doc = yaml.safe_load(f)
    own = {"model_path", "controller_frequency", "cmd_vel_topic", "cloud_topic", "odom_topic",
           "map_topic", "area_topic", "global_frame", "robot_base_frame"}
    core = {k: v for k, v in doc.items() if k not in own}
    assert C.RLControllerConfig.from_dict(core) == C.RLControllerConfig()
    assert set(core) == set(vars(C.RLControllerConfig()))
    with pytest.raises(ValueError, match="xy_goal_tolerence"):
        C.RLControllerConfig.from_dict({"xy_goal_tolerence": 0.1})


def test_a_policy_of_another_observation_is_refused(tmp_path):
    from coverage_nav.rl.policy import Actor, Policy
    cfg = ObservationConfig(n_sectors=36)
    path = str(tmp_path / "p.pt")
    Policy(Actor(cfg.size), cfg).save(path)
    with pytest.raises(ValueError, match="observation config"):
        C.check_policy(Policy.load(path))
    C.check_policy(FixedPolicy())


@pytest.mark.parametrize("args, started, absent", [
    (["navigation:=rl"], {"/rl_controller"}, {"/move_base"}),
    ([], {"/move_base"}, {"/rl_controller"}),
    (["navigation:=rl", "start_navigation:=false"], set(), {"/move_base", "/rl_controller"}),
])
def test_coverage_sim_launch_starts_the_chosen_controller(args, started, absent):
    import subprocess
    out = subprocess.run(["roslaunch", "--nodes", "coverage_nav", "coverage_sim.launch"] + args,
                         capture_output=True, text=True, timeout=60)
    nodes = set(out.stdout.split())
    assert out.returncode == 0 and "/coordinator" in nodes, out.stdout + out.stderr
    assert started <= nodes and not (absent & nodes)


def test_area_edges_become_wall_points_in_base_link():
    from coverage_nav.rl.controller import area_wall_points
    square = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]
    pts = area_wall_points(square, (9.0, 5.0, math.pi / 2), 0.05, 3.0)
    assert len(pts) > 100 and np.hypot(*pts.T).max() < 3.0
    # The east edge (x = 10 in map) lies 1 m to the robot's right (it faces north).
    right = pts[np.abs(pts[:, 0]) < 0.5]
    assert np.allclose(right[:, 1], -1.0, atol=1e-9)


def test_a_goal_nearer_than_progress_distance_only_needs_reaching():
    ctl = make_controller(goal=(10.2, 10.0, 0.0))
    ctl.step(sensors((10.0, 10.0, 0.0), 0.0), 0.0)
    for k in range(1, 150):                         # creeping 1 mm per cycle, 0.1 m in 10 s
        cmd = ctl.step(sensors((10.0 + 0.001 * k, 10.0, 0.0), 0.1 * k), 0.1 * k)
    assert cmd.status != "aborted", cmd.reason


def test_the_path_keeps_inside_the_area_polygon():
    data = np.zeros((200, 200), dtype=np.int8)                 # 10 m open field at 0.05 m
    grid = C.field_grid(data, 0.05, (0.0, 0.0))
    area = [(2.0, 2.0), (8.0, 2.0), (8.0, 8.0), (2.0, 8.0)]
    field = C.make_field(grid, (7.4, 2.6), area=area)
    path = field.path_from((2.6, 7.4))
    assert len(path) and path.min() > 2.0 and path.max() < 8.0
    assert not np.isfinite(field.value([(1.0, 1.0)])[0])          # outside is wall
    free = C.make_field(grid, (1.0, 1.0), area=area)              # a goal outside keeps the map
    assert np.isfinite(free.value([(5.0, 5.0)])[0])


def test_no_room_to_turn_creeps_back_to_where_there_is():
    ctl = make_controller(goal=(10.0, 10.0, 1.5))
    wall = np.c_[np.full(40, 0.50), np.linspace(-2.0, 2.0, 40)]     # 0.10 m off the front face
    cmd = ctl.step(sensors((10.0, 10.0, 0.0), 0.0, points=wall), 0.0)
    assert cmd.status == "rotate" and cmd.v < 0 and cmd.w == 0.0 and "room to turn" in cmd.reason
    # 0.15 m back the quarter turn's corners (0.58 m out) clear the wall by 0.07 m.
    back = wall + (0.15, 0.0)
    cmd = ctl.step(sensors((9.85, 10.0, 0.0), 0.1, points=back), 0.1)
    assert cmd.status == "rotate" and cmd.v == 0.0 and cmd.w > 0


def test_a_wall_that_drops_out_of_the_cloud_near_the_body_is_remembered():
    from coverage_nav.rl.controller import Sensors
    ctl = make_controller(goal=(13.0, 10.0, 0.0))
    wall = np.c_[np.full(40, 0.60), np.linspace(-2.0, 2.0, 40)]         # 0.2 m ahead, in base_link
    far = np.c_[np.full(10, -5.0), np.linspace(-1.0, 1.0, 10)]          # something behind, always seen

    def at(x, t, pts):
        s = sensors((10.0 + x, 10.0, 0.0), t, points=pts)
        return Sensors(**{**vars(s), "odom_pose": (x, 0.0, 0.0), "cloud_odom_pose": (x, 0.0, 0.0)})
    ctl.step(at(0.0, 0.0, np.r_[wall, far]), 0.0)
    # 0.15 m on, the wall is 0.05 m off the front face: the cloud filter has dropped it.
    pts, _ = ctl._fresh_points(at(0.15, 0.5, far + (-0.15, 0.0)), 0.5)
    ahead = pts[(pts[:, 0] > 0) & (np.abs(pts[:, 1]) < 0.4)]
    assert len(ahead) and np.allclose(ahead[:, 0], 0.45, atol=1e-6)
    pts, _ = ctl._fresh_points(at(0.15, 3.0, far + (-0.15, 0.0)), 3.0)   # forgotten after 2 s
    assert not ((pts[:, 0] > 0) & (np.abs(pts[:, 1]) < 0.4)).any()


def test_a_standstill_while_driving_gets_a_counted_turn_towards_the_carrot():
    ctl = make_controller(goal=(5.0, 10.0, 0.0))                    # behind the robot
    cmds = [ctl.step(sensors((10.0, 10.0, 0.0), 0.1 * k), 0.1 * k) for k in range(0, 46)]
    turns = [c for c in cmds if c.reason == "stall turn"]
    assert turns and all(c.v == 0.0 and c.w != 0.0 for c in turns)
    assert 3.9 <= 0.1 * cmds.index(turns[0]) <= 4.2 and ctl.stall_turns == 1
    assert "stall_turns 1" in ctl.summary()
