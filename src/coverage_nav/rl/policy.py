"""The trained actor, for inference: ``Policy.load(path).act(obs)`` -> action in [-1, 1]^2.

A policy file (``policy.pt``) is a torch dict: the actor's state_dict, its layer sizes, the
ObservationConfig it was trained with and the training's metadata (command, seed, steps).
The node checks the observation config against its own and refuses a mismatch.
"""
from __future__ import annotations

import numpy as np
import torch
from torch import nn

from coverage_nav.rl.observation import ObservationConfig

LOG_STD_MIN, LOG_STD_MAX = -5.0, 1.0


class Actor(nn.Module):
    """Gaussian policy squashed by tanh (SAC): obs -> (mean, log_std) of the pre-tanh action."""

    def __init__(self, obs_size: int, hidden=(256, 256), act_size: int = 2):
        super().__init__()
        layers, last = [], obs_size
        for h in hidden:
            layers += [nn.Linear(last, h), nn.ReLU()]
            last = h
        self.body = nn.Sequential(*layers)
        self.mean = nn.Linear(last, act_size)
        self.log_std = nn.Linear(last, act_size)
        self.hidden = tuple(hidden)

    def forward(self, obs):
        h = self.body(obs)
        return self.mean(h), self.log_std(h).clamp(LOG_STD_MIN, LOG_STD_MAX)

    def sample(self, obs):
        """(action, log_prob, deterministic action) with the tanh change of variables."""
        mean, log_std = self(obs)
        std = log_std.exp()
        u = mean + std * torch.randn_like(mean)
        a = torch.tanh(u)
        logp = (-0.5 * ((u - mean) / std) ** 2 - log_std - 0.5 * np.log(2 * np.pi)).sum(-1)
        logp = logp - torch.log(1 - a * a + 1e-6).sum(-1)
        return a, logp, torch.tanh(mean)


class Policy:
    """The deterministic actor (tanh of the mean) on the CPU, one thread."""

    def __init__(self, actor: Actor, obs_cfg: ObservationConfig, meta: dict | None = None):
        self.actor = actor.eval()
        self.obs_cfg = obs_cfg
        self.meta = meta or {}

    @classmethod
    def load(cls, path: str) -> "Policy":
        blob = torch.load(path, map_location="cpu", weights_only=False)
        for key in ("actor", "hidden", "obs_cfg"):
            if key not in blob:
                raise ValueError(f"{path}: not a policy file (no {key!r})")
        cfg = ObservationConfig(**blob["obs_cfg"])
        actor = Actor(cfg.size, blob["hidden"])
        actor.load_state_dict(blob["actor"])
        return cls(actor, cfg, blob.get("meta", {}))

    def save(self, path: str) -> None:
        torch.save({"actor": self.actor.state_dict(), "hidden": list(self.actor.hidden),
                    "obs_cfg": self.obs_cfg.to_dict(), "meta": self.meta}, path)

    @torch.no_grad()
    def act(self, obs) -> np.ndarray:
        """Actions (B, 2) (or (2,) for one observation) in [-1, 1]."""
        x = torch.as_tensor(np.asarray(obs, dtype=np.float32))
        one = x.ndim == 1
        mean, _ = self.actor(x[None] if one else x)
        a = torch.tanh(mean).numpy()
        return a[0] if one else a
