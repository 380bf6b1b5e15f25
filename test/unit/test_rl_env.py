"""The RL planner's ROS-free parts: observation, geometry, worlds, env, teacher, training."""
import math

import numpy as np
import pytest

from coverage_nav.rl import observation as O
from coverage_nav.rl.env import EnvConfig, VecNavEnv
from coverage_nav.rl.path import GeodesicField, PathFollower
from coverage_nav.rl.raycast import cast, footprint_hits
from coverage_nav.rl.teacher import Teacher
from coverage_nav.rl.worlds import RESOLUTION, random_world, world_from_shapes

QUIET = EnvConfig(range_noise=0.0, dust_rate=0.0, drop_rate=0.0, pose_noise=0.0, yaw_noise=0.0)
CORRIDOR = [[0, -2, 12, -2], [0, 2, 12, 2], [0, -2, 0, 2]]


def corridor_env(goal=(5.0, 0.0), extra=(), discs=()):
    env = VecNavEnv(1, seed=3, cfg=QUIET)
    env.reset()
    env.load_world(0, world_from_shapes(CORRIDOR + list(extra), discs, start=(1.5, 0.0, 0.0), goal=goal))
    return env


# --- observation -------------------------------------------------------------------------
def test_sector_ranges_bins_nearest_and_drops_body_and_nan():
    cfg = O.ObservationConfig(n_sectors=8, max_range=6.0)
    pts = np.array([[2.0, 0.01], [3.0, 0.02], [0.2, 0.1], [np.nan, 1.0], [0.0, -4.0], [-9.0, 0.0]])
    r = O.sector_ranges(pts, cfg, (0.4, 0.42))
    front = O.sector_index(np.array([0.01]), 8)[0]
    right = O.sector_index(np.array([-math.pi / 2]), 8)[0]
    assert r[front] == pytest.approx(2.0, abs=1e-3)      # nearest of the two in front
    assert r[right] == pytest.approx(4.0, abs=1e-6)
    assert r.max() == 6.0 and (r == 6.0).sum() == 6       # body point, NaN dropped; far clipped


def test_encode_layout_and_decode_limits():
    cfg = O.ObservationConfig()
    from coverage_nav.sim.kinematics import Limits
    lim = Limits()
    obs = O.encode(np.full((1, cfg.n_sectors), 3.0), (np.array([12.0]), np.array([math.pi / 2])),
                   (np.array([1.5]), np.array([0.0])), [[0.5, -1.0]], cfg, lim)
    n = cfg.n_sectors
    assert obs.shape == (1, cfg.size) and np.allclose(obs[0, :n], 0.5)
    assert obs[0, n] == 1.0 and obs[0, n + 2] == pytest.approx(1.0)      # saturated, to the left
    assert obs[0, n + 3] == pytest.approx(0.5) and obs[0, n + 4] == pytest.approx(1.0)
    assert obs[0, n + 6] == pytest.approx(0.5) and obs[0, n + 7] == pytest.approx(-1.0)
    v, w = O.decode_action(np.array([2.0, -0.5]), lim)
    assert v == 1.0 and w == -0.5


# --- geometry ------------------------------------------------------------------------------
def test_cast_hits_segment_and_disc_at_their_distance():
    segs = np.array([[[3.0, -1.0, 3.0, 1.0]]])
    discs = np.array([[[0.0, 5.0, 1.0]]])
    r = cast(np.zeros(1), np.zeros(1), np.array([[0.0, math.pi / 2, math.pi]]), segs, discs, 6.0)
    assert r[0] == pytest.approx([3.0, 4.0, 6.0])


def test_footprint_hits_segments_and_discs():
    z = np.zeros(1)
    inside = np.array([[[-0.1, 0.0, 0.1, 0.0]]])         # wholly inside the body
    crossing = np.array([[[0.3, -2.0, 0.3, 2.0]]])
    clear = np.array([[[0.45, -2.0, 0.45, 2.0]]])
    none = np.zeros((1, 0, 3))
    for segs, expect in ((inside, True), (crossing, True), (clear, False)):
        assert footprint_hits(z, z, z, 0.4, 0.42, segs, none)[0] == expect
    rotated = footprint_hits(z, z, np.array([math.pi / 4]), 0.4, 0.42, clear, none)[0]
    assert rotated          # the corner reaches 0.58 m at 45 deg
    disc = np.array([[[0.0, 0.6, 0.2]]])
    assert footprint_hits(z, z, z, 0.4, 0.42, np.zeros((1, 0, 4)), disc)[0]


def test_geodesic_field_goes_round_a_wall():
    w = world_from_shapes([[3, -3, 3, 1.5]], start=(1, 0, 0), goal=(5, 0), margin=2.0)
    g = w.field.value([(1.0, 0.0)])[0]
    assert 6.0 < g < 12.0                                   # round the wall's end, not 4 m
    path = w.field.path_from((1.0, 0.0))
    assert path[:, 1].max() > 1.5                           # it passes the wall's free end
    carrot = PathFollower(w.field, (1.0, 0.0), lookahead=1.5).carrot((1.0, 0.0))
    assert 1.0 < math.hypot(carrot[0] - 1.0, carrot[1]) <= 1.6 and carrot[1] > 0.3


def test_random_worlds_keep_their_promises():
    rng = np.random.default_rng(5)
    for _ in range(10):
        w = random_world(rng)
        d = math.hypot(w.goal[0] - w.start[0], w.goal[1] - w.start[1])
        assert 2.0 <= d <= 12.0 + RESOLUTION
        assert np.isfinite(w.field.value([w.start[:2]])[0])
        clear = w.field.clearance
        ix, iy = w.field.cell(w.start[:2])
        assert clear[iy, ix] >= 0.6


# --- env ----------------------------------------------------------------------------------
def test_env_is_deterministic_under_a_seed():
    def rollout():
        env = VecNavEnv(4, seed=11)
        obs, _ = env.reset()
        rng = np.random.default_rng(0)
        out = [obs]
        for _ in range(60):
            obs, r, te, tr, _ = env.step(rng.uniform(-1, 1, (4, 2)))
            out += [obs, r[:, None], te[:, None]]
        return np.concatenate([np.atleast_2d(x).reshape(4, -1) for x in out], axis=1)
    a, b = rollout(), rollout()
    assert np.array_equal(a, b)
    assert not np.array_equal(a, VecNavEnv(4, seed=12).reset()[0])


def test_progress_reward_and_success_termination():
    env = corridor_env(goal=(3.5, 0.0))
    rewards, success = [], False
    for _ in range(60):
        v = 1.0 if env.pose[0, 0] < 2.9 else 0.3
        _, r, te, _, info = env.step([[v, 0.0]])
        rewards.append(float(r[0]))
        if te[0]:
            success = bool(info["success"][0])
            break
    assert success and rewards[-1] > 9.0                     # +10 at the goal
    progress = sum(rewards) - 10.0 + 0.01 * len(rewards)     # the geodesic metres gained
    assert 2.0 - 0.15 - RESOLUTION <= progress <= 2.0 + RESOLUTION


def test_collision_terminates_with_penalty():
    env = corridor_env(goal=(8.0, 0.0), discs=[[3.0, 0.0, 0.3]])
    for k in range(60):
        _, r, te, _, info = env.step([[1.0, 0.0]])
        if te[0]:
            break
    assert info["collision"][0] and not info["success"][0] and r[0] < -9.0
    assert 0.9 < k * 0.1 < 1.6                              # 0.8 m to the disc at up to 1 m/s


def test_unreachable_goal_is_refused():
    env = VecNavEnv(1, seed=3, cfg=QUIET)
    env.reset()
    with pytest.raises(ValueError, match="goal"):
        env.load_world(0, world_from_shapes(CORRIDOR + [[3.0, -2.0, 3.0, 2.0]], start=(1.5, 0.0, 0.0),
                                            goal=(8.0, 0.0)))


def test_walkers_move_and_collide():
    env = VecNavEnv(1, seed=3, cfg=QUIET)
    env.reset()
    w = world_from_shapes(CORRIDOR, start=(1.5, 0.0, 0.0), goal=(8.0, 0.0),
                          people=[(6.0, 0.0, 1.5, 0.0, 1.0, 0.3)])
    env.load_world(0, w)
    for _ in range(40):
        _, _, te, _, info = env.step([[0.0, 0.0]])
        if te[0]:
            break
    assert info["collision"][0]                              # the walker ran into the robot


def test_truncation_after_time_limit():
    env = corridor_env(goal=(5.0, 0.0))
    limit = int(env.max_steps[0])
    for k in range(limit + 1):
        _, _, te, tr, _ = env.step([[0.0, 0.0]])
        if tr[0] or te[0]:
            break
    assert tr[0] and not te[0] and k + 1 == limit


def test_teacher_is_a_fair_driver():
    from coverage_nav.rl.train import evaluate
    env = VecNavEnv(1)
    res = evaluate(Teacher(env.obs_cfg, env.limits, (env.hx, env.hy)).act, n_worlds=20)
    assert res["success"] >= 0.75 and res["time_ratio"] < 2.5


# --- training ------------------------------------------------------------------------------
def test_training_smoke_raises_success_above_the_untrained_policy(tmp_path):
    torch = pytest.importorskip("torch")
    torch.set_num_threads(1)
    from coverage_nav.rl.policy import Policy
    from coverage_nav.rl.train import TrainConfig, Trainer, evaluate
    cfg = TrainConfig(steps=8000, seed=0, out=str(tmp_path), eval_every=8000, eval_worlds=20,
                      learning_starts=1000, replay_size=20000, checkpoint_minutes=100)
    trainer = Trainer(cfg)
    untrained = evaluate(Policy(trainer.agent.actor, trainer.env.obs_cfg).act, 20)
    trainer.run()
    trained = evaluate(Policy.load(str(tmp_path / "policy.pt")).act, 20)
    assert trained["success"] >= untrained["success"] + 0.2, (untrained, trained)
    # Resume continues from the checkpoint, replay buffer included.
    resumed = Trainer(TrainConfig(**{**cfg.__dict__, "steps": 8800, "resume": True}))
    resumed.load_checkpoint()
    assert resumed.env_steps == 8000 and resumed.replay.size == 8000
    # Fine-tuning from that checkpoint: p starts at the measured success, not at 0 (all IL).
    fine = Trainer(TrainConfig(**{**cfg.__dict__, "steps": 16, "out": str(tmp_path / "ft"), "eval_worlds": 5,
                                  "init_from": str(tmp_path / "checkpoint.pt")}))
    fine.run()
    first = evaluate(Policy.load(str(tmp_path / "ft" / "policy.pt")).act, 5)["success"]
    assert len(fine.outcomes) == cfg.performance_window
    assert fine.performance() == pytest.approx(first, abs=1.0 / cfg.performance_window + 1e-9)


def test_policies_rank_by_success_then_collisions_then_time():
    from coverage_nav.rl.train import seeded_outcomes, selection_key
    fast_but_hits = {"success": 0.9, "collision": 0.1, "time_ratio": 1.1}
    slow_and_safe = {"success": 0.9, "collision": 0.0, "time_ratio": 1.4}
    better = {"success": 0.92, "collision": 0.08, "time_ratio": 1.5}
    assert selection_key(slow_and_safe) > selection_key(fast_but_hits)
    assert selection_key(better) > selection_key(slow_and_safe)
    assert selection_key({"success": 0.0, "collision": 0.0, "time_ratio": None}) > (-1.0, -math.inf, -math.inf)
    assert seeded_outcomes(0.76, 100).count(1.0) == 76 and len(seeded_outcomes(0.76, 100)) == 100
    assert seeded_outcomes(1.3, 10) == [1.0] * 10
