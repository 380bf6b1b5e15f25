"""The training environment: reach a goal 2-12 m away in a randomised world.

``VecNavEnv`` steps N worlds at once in numpy (gymnasium's VectorEnv API, same-step
autoreset: a finished env starts its next episode in the step that ended it and the last
observation is in ``infos["final_obs"]``). ``NavEnv`` is the single-env gymnasium.Env.

Per control step (``dt`` 0.1 s, the lidar's period), in ``substeps``:
  the base approaches the commanded (v, w) at the robot's acceleration limits (sim.kinematics'
  model), moves along the exact arc, and a footprint that would touch a wall, box, disc,
  walker or virtual wall stops the episode (collision). The policy sees ranges cast from the
  true pose (Gaussian noise, dust returns, dropped beams) and the goal and carrot from a
  pose estimate that wanders a few cm off the truth (the localizer's error).

Reward (per step):  (g_prev - g) progress on the geodesic cost-to-go, clipped to +-0.3
                    - 0.01 time  - 0.1 (proximity: from 0 at ``proximity_clearance`` of body
                    clearance to 1 at contact)
                    + 10 at success (within ``goal_tolerance`` at |v| <= ``arrive_speed``)
                    - 10 at a collision. Truncated after 20 s + 3 s per m of path.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv

from coverage_nav.rl import observation as O
from coverage_nav.rl.path import PathFollower
from coverage_nav.rl.raycast import body_extent, cast, footprint_hits
from coverage_nav.rl.worlds import random_world
from coverage_nav.robot_config import load_robot_config
from coverage_nav.sim.kinematics import Limits

MAX_SEGMENTS, MAX_DISCS, MAX_PEOPLE = 128, 12, 3


@dataclass
class EnvConfig:
    dt: float = 0.1                 # s, control period
    substeps: int = 2
    rays_per_sector: int = 2
    goal_tolerance: float = 0.15    # m
    arrive_speed: float = 0.4       # m/s, success needs |v| below this (the base can stop)
    range_noise: float = 0.015      # m (config/sim.yaml)
    dust_rate: float = 0.002
    drop_rate: float = 0.01
    pose_noise: float = 0.03        # m, localization error scale
    yaw_noise: float = 0.02         # rad
    people_max: int = 3
    proximity_clearance: float = 0.25   # m of body clearance below which the proximity penalty grows
    wall_goal_fraction: float = 0.0     # share of episodes whose goal lies 0.50-0.62 m off a wall
                                        # (a headland or lane-end pose: the body 0.08-0.2 m off it)
    short_goal_fraction: float = 0.0    # share of episodes whose goal lies 0.3-2 m away (the next
                                        # pose of a headland ring or a re-plan), any bearing


class VecNavEnv(VectorEnv):
    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int = 8, seed: int = 0, obs_cfg: O.ObservationConfig | None = None,
                 cfg: EnvConfig | None = None, robot=None, world_seeds=None):
        self.num_envs = int(num_envs)
        self.obs_cfg = obs_cfg or O.ObservationConfig()
        self.cfg = cfg or EnvConfig()
        robot = robot or load_robot_config()
        self.limits = Limits.from_robot(robot)
        fp = np.asarray(robot.footprint)
        self.hx, self.hy = float(np.abs(fp[:, 0]).max()), float(np.abs(fp[:, 1]).max())
        self.width = 2 * self.hy
        self.footprint_radius = float(np.hypot(fp[:, 0], fp[:, 1]).max())
        self.rng = np.random.default_rng(seed)
        self.world_seeds = list(world_seeds) if world_seeds is not None else None
        n, k = self.obs_cfg.n_sectors, self.cfg.rays_per_sector
        self.ray_bearing = -math.pi + (np.arange(n * k) + 0.5) * (2 * math.pi / (n * k))
        self.sector_body = body_extent(-math.pi + (np.arange(n) + 0.5) * 2 * math.pi / n, self.hx, self.hy)
        self.single_observation_space = gym.spaces.Box(-1.0, 1.0, (self.obs_cfg.size,), np.float32)
        self.single_action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, self.num_envs)
        N = self.num_envs
        self.segs = np.full((N, MAX_SEGMENTS, 4), np.nan, dtype=np.float32)
        self.n_segs = np.zeros(N, dtype=np.int64)
        self.discs = np.full((N, MAX_DISCS + MAX_PEOPLE, 3), np.nan)
        self.pose = np.zeros((N, 3))
        self.err = np.zeros((N, 3))
        self.vel = np.zeros((N, 2))
        self.t = np.zeros(N)
        self.steps = np.zeros(N, dtype=np.int64)
        self.max_steps = np.zeros(N, dtype=np.int64)
        self.g_prev = np.zeros(N)
        self.worlds = [None] * N
        self.followers = [None] * N
        self.episodes = 0

    # --- episodes ---------------------------------------------------------------------
    def _new_world(self, i: int) -> None:
        if self.world_seeds is not None:
            seed = self.world_seeds[self.episodes % len(self.world_seeds)]
            rng = np.random.default_rng(seed)
        else:
            rng = self.rng
        self.episodes += 1
        # No draw when off: the held-back worlds of a run without wall goals stay as they were.
        wall_goal = self.cfg.wall_goal_fraction > 0 and rng.random() < self.cfg.wall_goal_fraction
        short = self.cfg.short_goal_fraction > 0 and rng.random() < self.cfg.short_goal_fraction
        self.load_world(i, random_world(rng, self.width, self.footprint_radius, people_max=self.cfg.people_max,
                                        wall_goal=wall_goal, goal_range=(0.3, 2.0) if short else (2.0, 12.0)))

    def load_world(self, i: int, w) -> None:
        """Start env i's episode in world ``w`` (a worlds.World2D with start, goal and field)."""
        if len(w.segments) > MAX_SEGMENTS or len(w.discs) > MAX_DISCS:
            raise ValueError(f"world has {len(w.segments)} segments / {len(w.discs)} discs: "
                             f"at most {MAX_SEGMENTS} / {MAX_DISCS}")
        if not np.isfinite(w.field.value([w.start[:2]])[0]):
            raise ValueError(f"world: the goal {w.goal} cannot be reached from the start {w.start[:2]}")
        segs = w.segments
        self.segs[i] = np.nan
        self.segs[i, :len(segs)] = segs
        self.n_segs[i] = len(segs)
        d = w.discs
        self.discs[i] = np.nan
        self.discs[i, :len(d)] = d
        self.worlds[i] = w
        self.pose[i] = w.start
        self.err[i] = 0.0
        self.vel[i] = 0.0
        self.t[i] = 0.0
        self.steps[i] = 0
        g = w.field.value([w.start[:2]])[0]
        self.g_prev[i] = g
        self.max_steps[i] = int((20.0 + 3.0 * g) / self.cfg.dt)
        self.followers[i] = PathFollower(w.field, w.start[:2], self.obs_cfg.lookahead)
        self._update_people(i)

    def _update_people(self, i: int) -> None:
        p = self.worlds[i].people_at(self.t[i])[:MAX_PEOPLE]
        self.discs[i, MAX_DISCS:] = np.nan
        self.discs[i, MAX_DISCS:MAX_DISCS + len(p)] = p

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self.rng = np.random.default_rng(seed)
            self.episodes = 0
        for i in range(self.num_envs):
            self._new_world(i)
        return self._observe(), {}

    # --- stepping ---------------------------------------------------------------------
    def step(self, actions):
        cfg, lim = self.cfg, self.limits
        a = np.clip(np.nan_to_num(np.asarray(actions, dtype=float).reshape(self.num_envs, 2)), -1, 1)
        tv, tw = O.decode_action(a, lim)
        h = cfg.dt / cfg.substeps
        collided = np.zeros(self.num_envs, dtype=bool)
        for _ in range(cfg.substeps):
            self.vel[:, 0] += np.clip(tv - self.vel[:, 0], -lim.acc_lim_x * h, lim.acc_lim_x * h)
            self.vel[:, 1] += np.clip(tw - self.vel[:, 1], -lim.acc_lim_theta * h, lim.acc_lim_theta * h)
            new = _arc(self.pose, self.vel[:, 0], self.vel[:, 1], h)
            self.t += h
            for i in range(self.num_envs):
                self._update_people(i)
            segs = self.segs[:, :max(1, int(self.n_segs.max()))]
            hit = footprint_hits(new[:, 0], new[:, 1], new[:, 2], self.hx, self.hy, segs, self.discs)
            hit &= ~collided
            collided |= hit
            self.pose = np.where(collided[:, None], self.pose, new)
            self.vel[collided] = 0.0
        self._drift_estimate()
        self.steps += 1
        obs = self._observe()
        g = np.array([w.field.value([p[:2]])[0] for w, p in zip(self.worlds, self.pose)])
        progress = np.clip(np.nan_to_num(self.g_prev - g, nan=0.0, posinf=0.0, neginf=0.0), -0.3, 0.3)
        self.g_prev = g
        n = self.obs_cfg.n_sectors
        clearance = np.min(obs[:, :n] * self.obs_cfg.max_range - self.sector_body, axis=1)
        near = cfg.proximity_clearance
        reward = progress - 0.01 - 0.1 * np.clip((near - clearance) / near, 0.0, 1.0)
        goal = np.array([w.goal for w in self.worlds])
        dist = np.hypot(*(goal - self.pose[:, :2]).T)
        success = (dist < cfg.goal_tolerance) & (np.abs(self.vel[:, 0]) <= cfg.arrive_speed) & ~collided
        reward += 10.0 * success - 10.0 * collided
        terminated = success | collided
        truncated = (self.steps >= self.max_steps) & ~terminated
        infos = {"success": success, "collision": collided, "final_obs": obs.copy(),
                 "episode_steps": self.steps.copy()}
        done = terminated | truncated
        if done.any():
            for i in np.flatnonzero(done):
                self._new_world(i)
            obs[done] = self._observe()[done]
        return obs, reward.astype(np.float32), terminated, truncated, infos

    def _drift_estimate(self) -> None:
        """The pose estimate's error: a mean-reverting walk of pose_noise / yaw_noise scale."""
        c = self.cfg
        scale = np.array([c.pose_noise, c.pose_noise, c.yaw_noise])
        self.err += -0.05 * self.err + 0.3 * scale * self.rng.standard_normal(self.err.shape)

    def _observe(self) -> np.ndarray:
        cfg, oc = self.cfg, self.obs_cfg
        N, n = self.num_envs, oc.n_sectors
        ang = self.pose[:, 2:3] + self.ray_bearing[None]
        segs = self.segs[:, :max(1, int(self.n_segs.max()))]    # the padding never hits
        r = cast(self.pose[:, 0].astype(np.float32), self.pose[:, 1].astype(np.float32),
                 ang.astype(np.float32), segs, self.discs.astype(np.float32), oc.max_range)
        r = r + cfg.range_noise * self.rng.standard_normal(r.shape)
        dust = self.rng.random(r.shape) < cfg.dust_rate
        r = np.where(dust, np.minimum(r, self.rng.uniform(0.3, 4.0, r.shape)), r)
        r = np.where(self.rng.random(r.shape) < cfg.drop_rate, oc.max_range, r)
        # Returns inside the body are dropped, as sector_ranges drops them from a real cloud.
        body = body_extent(self.ray_bearing, self.hx + oc.footprint_margin, self.hy + oc.footprint_margin)
        r = np.where(r < body[None], oc.max_range, r)
        ranges = np.clip(r, 0.0, oc.max_range).reshape(N, n, cfg.rays_per_sector).min(axis=2)
        est = self.pose + self.err
        goal = np.array([w.goal for w in self.worlds])
        carrot = np.array([f.carrot(p[:2]) for f, p in zip(self.followers, est)])
        return O.encode(ranges, O.relative(goal, est), O.relative(carrot, est), self.vel, oc, self.limits)


def _arc(pose, v, w, dt) -> np.ndarray:
    """Exact unicycle motion (N, 3) over dt (sim.kinematics.integrate_pose, batched)."""
    x, y, th = pose.T
    straight = np.abs(w) < 1e-9
    ws = np.where(straight, 1.0, w)
    th2 = th + w * dt
    r = v / ws
    nx = np.where(straight, x + v * dt * np.cos(th), x + r * (np.sin(th2) - np.sin(th)))
    ny = np.where(straight, y + v * dt * np.sin(th), y - r * (np.cos(th2) - np.cos(th)))
    return np.c_[nx, ny, np.remainder(th2 + math.pi, 2 * math.pi) - math.pi]


class NavEnv(gym.Env):
    """One env of VecNavEnv behind the gymnasium.Env API (reset / step, no autoreset)."""

    def __init__(self, seed: int = 0, **kwargs):
        self._vec = VecNavEnv(1, seed=seed, **kwargs)
        self.observation_space = self._vec.single_observation_space
        self.action_space = self._vec.single_action_space

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        obs, _ = self._vec.reset(seed=seed)
        return obs[0], {}

    def step(self, action):
        obs, r, term, trunc, info = self._vec.step(np.asarray(action)[None])
        if term[0] or trunc[0]:
            obs = info["final_obs"]
        return obs[0], float(r[0]), bool(term[0]), bool(trunc[0]), {k: v[0] for k, v in info.items()}
