"""SAC with behaviour cloning weighted by a dynamic, performance-based modulation.

Leiva & Ruiz-del-Solar 2024 (arXiv 2405.09760): the actor's update combines the RL
gradient g_RL (SAC's policy loss) with the gradient g_IL of a behaviour-cloning loss on the
scripted teacher's actions, (1) equalised in size and (2) weighted by the agent's measured
performance p (its success rate over the last training episodes):

    g = p g_RL + (1 - p) (|g_RL| / |g_IL|) g_IL

so learning starts as imitation (p ~ 0) and hands over to RL as the agent succeeds (p -> 1).
With ``il=False`` it is plain SAC (g = g_RL). The critics are SAC's (twin Q, target nets,
entropy temperature tuned to a target entropy of -|A|).
"""
from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from coverage_nav.rl.policy import Actor


@dataclass
class SacConfig:
    hidden: tuple = (128, 128)
    gamma: float = 0.99
    tau: float = 0.005
    lr: float = 3e-4
    batch_size: int = 256
    il: bool = True


class Critic(nn.Module):
    """Twin Q networks Q1, Q2 (obs, action) -> value."""

    def __init__(self, obs_size: int, hidden=(256, 256), act_size: int = 2):
        super().__init__()

        def q():
            layers, last = [], obs_size + act_size
            for h in hidden:
                layers += [nn.Linear(last, h), nn.ReLU()]
                last = h
            return nn.Sequential(*layers, nn.Linear(last, 1))
        self.q1, self.q2 = q(), q()

    def forward(self, obs, act):
        x = torch.cat([obs, act], -1)
        return self.q1(x).squeeze(-1), self.q2(x).squeeze(-1)


class Replay:
    """Transitions with the teacher's action for each observation (the IL label)."""

    FIELDS = ("obs", "act", "rew", "next_obs", "done", "teacher")

    def __init__(self, capacity: int, obs_size: int, act_size: int = 2):
        self.capacity, self.size, self.ptr = int(capacity), 0, 0
        self.obs = np.zeros((self.capacity, obs_size), np.float32)
        self.next_obs = np.zeros_like(self.obs)
        self.act = np.zeros((self.capacity, act_size), np.float32)
        self.teacher = np.zeros_like(self.act)
        self.rew = np.zeros(self.capacity, np.float32)
        self.done = np.zeros(self.capacity, np.float32)

    def add(self, obs, act, rew, next_obs, done, teacher) -> None:
        n = len(obs)
        idx = (self.ptr + np.arange(n)) % self.capacity
        for name, value in zip(self.FIELDS, (obs, act, rew, next_obs, done, teacher)):
            getattr(self, name)[idx] = value
        self.ptr = int((self.ptr + n) % self.capacity)
        self.size = min(self.size + n, self.capacity)

    def sample(self, rng: np.random.Generator, n: int) -> dict:
        idx = rng.integers(0, self.size, n)
        return {k: torch.as_tensor(getattr(self, k)[idx]) for k in self.FIELDS}

    def state(self) -> dict:
        return {"size": self.size, "ptr": self.ptr,
                **{k: getattr(self, k)[:self.size] for k in self.FIELDS}}

    def load(self, state: dict) -> None:
        self.size, self.ptr = int(state["size"]), int(state["ptr"])
        for k in self.FIELDS:
            getattr(self, k)[:self.size] = state[k]


class SacIL:
    def __init__(self, obs_size: int, cfg: SacConfig, act_size: int = 2):
        self.cfg = cfg
        self.actor = Actor(obs_size, cfg.hidden, act_size)
        self.critic = Critic(obs_size, cfg.hidden, act_size)
        self.critic_target = copy.deepcopy(self.critic).requires_grad_(False)
        self.log_alpha = torch.zeros(1, requires_grad=True)
        self.target_entropy = -float(act_size)
        self.opt_actor = torch.optim.Adam(self.actor.parameters(), lr=cfg.lr)
        self.opt_critic = torch.optim.Adam(self.critic.parameters(), lr=cfg.lr)
        self.opt_alpha = torch.optim.Adam([self.log_alpha], lr=cfg.lr)

    @torch.no_grad()
    def explore(self, obs: np.ndarray) -> np.ndarray:
        a, _, _ = self.actor.sample(torch.as_tensor(obs))
        return a.numpy()

    def update(self, batch: dict, performance: float) -> dict:
        """One gradient step of critics, actor and temperature; ``performance`` is p."""
        cfg = self.cfg
        alpha = self.log_alpha.exp().detach()
        with torch.no_grad():
            a2, logp2, _ = self.actor.sample(batch["next_obs"])
            q1t, q2t = self.critic_target(batch["next_obs"], a2)
            target = batch["rew"] + cfg.gamma * (1 - batch["done"]) * (torch.min(q1t, q2t) - alpha * logp2)
        q1, q2 = self.critic(batch["obs"], batch["act"])
        critic_loss = ((q1 - target) ** 2).mean() + ((q2 - target) ** 2).mean()
        self.opt_critic.zero_grad()
        critic_loss.backward()
        self.opt_critic.step()

        a, logp, a_det = self.actor.sample(batch["obs"])
        q1p, q2p = self.critic(batch["obs"], a)
        rl_loss = (alpha * logp - torch.min(q1p, q2p)).mean()
        il_loss = ((a_det - batch["teacher"]) ** 2).sum(-1).mean()
        params = list(self.actor.parameters())
        g_rl = torch.autograd.grad(rl_loss, params, retain_graph=cfg.il)
        weight_il = 0.0
        if cfg.il:
            g_il = torch.autograd.grad(il_loss, params, allow_unused=True)   # log_std: unused
            g_il = [torch.zeros_like(p_) if g is None else g for p_, g in zip(params, g_il)]
            n_rl = torch.sqrt(sum((g ** 2).sum() for g in g_rl))
            n_il = torch.sqrt(sum((g ** 2).sum() for g in g_il))
            p = float(np.clip(performance, 0.0, 1.0))
            scale = (1 - p) * n_rl / (n_il + 1e-8)
            grads = [p * gr + scale * gi for gr, gi in zip(g_rl, g_il)]
            weight_il = 1 - p
        else:
            grads = g_rl
        self.opt_actor.zero_grad()
        for prm, g in zip(params, grads):
            prm.grad = g
        self.opt_actor.step()

        alpha_loss = -(self.log_alpha * (logp.detach() + self.target_entropy)).mean()
        self.opt_alpha.zero_grad()
        alpha_loss.backward()
        self.opt_alpha.step()
        with torch.no_grad():
            for p_, pt in zip(self.critic.parameters(), self.critic_target.parameters()):
                pt.mul_(1 - cfg.tau).add_(cfg.tau * p_)
        return {"critic_loss": critic_loss.item(), "rl_loss": rl_loss.item(), "il_loss": il_loss.item(),
                "alpha": float(alpha), "il_weight": weight_il}

    def state(self) -> dict:
        return {k: getattr(self, k).state_dict() for k in
                ("actor", "critic", "critic_target", "opt_actor", "opt_critic", "opt_alpha")} | \
            {"log_alpha": self.log_alpha.detach().clone()}

    def load(self, state: dict) -> None:
        for k in ("actor", "critic", "critic_target", "opt_actor", "opt_critic", "opt_alpha"):
            getattr(self, k).load_state_dict(state[k])
        with torch.no_grad():
            self.log_alpha.copy_(state["log_alpha"])
