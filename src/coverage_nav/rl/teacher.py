"""The scripted teacher: pure pursuit of the carrot that slows and steers off near obstacles.

It reads only the observation (what the policy reads), so its actions label any state the
agent visits (the online imitation signal of Leiva & Ruiz-del-Solar). Per env:

  heading error e = bearing of the carrot (of the goal once the goal is nearer than the carrot)
  w = k_w e  + steer-off: sum over sectors with body clearance below ``avoid`` of
      -sign(bearing) k_avoid (avoid - clearance), for sectors within 100 deg of the front
  v = v_max max(0, 1 - |e| / e_turn)      turn on the spot beyond e_turn
      <= sqrt(2 a d_goal) * 0.7           arrive slowly
      <= (front clearance - stop) / slow   slow down in front of an obstacle
  front clearance below ``stop`` and the back free: reverse at 0.3 m/s.
It is a fair driver, not a good one: collisions and stalls are left for RL to improve on.
"""
from __future__ import annotations

import math

import numpy as np

from coverage_nav.rl.observation import ObservationConfig
from coverage_nav.rl.raycast import body_extent


class Teacher:
    def __init__(self, obs_cfg: ObservationConfig, limits, half_extent, k_w=1.5, e_turn=0.9,
                 avoid=0.45, k_avoid=1.2, stop=0.15, slow=0.8):
        self.cfg, self.limits = obs_cfg, limits
        n = obs_cfg.n_sectors
        self.bearing = -math.pi + (np.arange(n) + 0.5) * 2 * math.pi / n
        self.body = body_extent(self.bearing, *half_extent)
        self.front = np.abs(self.bearing) < math.radians(35)
        self.back = np.abs(self.bearing) > math.radians(145)
        self.side = np.abs(self.bearing) < math.radians(100)
        self.k_w, self.e_turn, self.avoid, self.k_avoid = k_w, e_turn, avoid, k_avoid
        self.stop, self.slow = stop, slow

    def act(self, obs: np.ndarray) -> np.ndarray:
        """Actions (B, 2) in [-1, 1] for observations (B, size)."""
        obs = np.atleast_2d(obs)
        c, n = self.cfg, self.cfg.n_sectors
        clear = obs[:, :n] * c.max_range - self.body[None]
        d_goal = obs[:, n] * c.goal_scale
        goal_b = np.arctan2(obs[:, n + 2], obs[:, n + 1])
        d_car = obs[:, n + 3] * c.carrot_scale
        car_b = np.arctan2(obs[:, n + 5], obs[:, n + 4])
        e = np.where(d_goal < np.maximum(d_car, 0.3), goal_b, car_b)
        push = np.clip(self.avoid - clear, 0.0, None) * self.side[None]
        w = self.k_w * e - self.k_avoid * np.sum(push * np.sign(self.bearing)[None], axis=1)
        front = np.min(np.where(self.front[None], clear, np.inf), axis=1)
        back = np.min(np.where(self.back[None], clear, np.inf), axis=1)
        v = self.limits.max_vel_x * np.clip(1.0 - np.abs(e) / self.e_turn, 0.0, 1.0)
        v = np.minimum(v, 0.7 * np.sqrt(2 * self.limits.acc_lim_x * np.maximum(d_goal - 0.05, 0.0)))
        v = np.minimum(v, np.clip((front - self.stop) / self.slow, 0.0, 1.0) * self.limits.max_vel_x)
        v = np.where((front < self.stop) & (back > 0.3), -0.3, v)
        a = np.c_[v / self.limits.max_vel_x, w / self.limits.max_vel_theta]
        return np.clip(a, -1.0, 1.0).astype(np.float32)
