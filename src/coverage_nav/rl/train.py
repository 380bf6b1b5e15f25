"""Training loop of the RL local planner: collect, update, evaluate, checkpoint, log.

    run(TrainConfig(steps=..., seed=..., out=DIR, il=True))

Every ``eval_every`` env steps the deterministic actor drives the fixed held-back worlds
(``EVAL_WORLD_SEEDS``, never drawn in training) once each; the CSV log gets a row, the best
actor so far (success, then time ratio) is kept as ``policy.pt``. Every
``checkpoint_minutes`` the whole state (networks, optimisers, replay buffer, counters,
random generators) goes to ``checkpoint.pt``; ``resume=True`` continues from it.
"""
from __future__ import annotations

import csv
import json
import math
import os
import time
from collections import deque
from dataclasses import asdict, dataclass, field

import numpy as np
import torch

from coverage_nav.rl.env import EnvConfig, VecNavEnv
from coverage_nav.rl.policy import Policy
from coverage_nav.rl.sac_il import Replay, SacConfig, SacIL
from coverage_nav.rl.teacher import Teacher

EVAL_WORLD_SEEDS = tuple(range(1_000_000, 1_000_050))
LOG_FIELDS = ("env_steps", "updates", "episodes", "wall_s", "train_success", "il_weight",
              "eval_success", "eval_collision", "eval_timeout", "eval_time_ratio",
              "critic_loss", "rl_loss", "il_loss", "alpha", "env_steps_per_s")


@dataclass
class TrainConfig:
    steps: int = 1_000_000          # env steps (transitions) in all
    seed: int = 0
    out: str = "results/rl_train"
    il: bool = True
    num_envs: int = 16
    updates_per_step: int = 2       # gradient steps per vector step (num_envs transitions)
    learning_starts: int = 5_000    # env steps of uniform random actions first
    replay_size: int = 300_000
    eval_every: int = 50_000
    eval_worlds: int = len(EVAL_WORLD_SEEDS)
    checkpoint_minutes: float = 5.0
    performance_window: int = 100   # training episodes the success rate p is measured over
    resume: bool = False
    init_from: str = ""             # a checkpoint.pt whose networks start this run (fine-tuning)
    sac: SacConfig = field(default_factory=SacConfig)
    env: EnvConfig = field(default_factory=EnvConfig)


def evaluate(policy_fn, n_worlds: int = len(EVAL_WORLD_SEEDS), seed: int = 12345,
             env_cfg: EnvConfig | None = None) -> dict:
    """One episode in each held-back world with ``policy_fn(obs) -> actions``."""
    env = VecNavEnv(n_worlds, seed=seed, world_seeds=EVAL_WORLD_SEEDS[:n_worlds], cfg=env_cfg)
    obs, _ = env.reset()
    ideal = np.array([f.s[-1] / env.limits.max_vel_x for f in env.followers])
    outcome = np.full(n_worlds, "", dtype=object)
    steps = np.zeros(n_worlds)
    while (outcome == "").any():
        obs, _, term, trunc, info = env.step(policy_fn(obs))
        for i in np.flatnonzero((term | trunc) & (outcome == "")):
            outcome[i] = "success" if info["success"][i] else "collision" if info["collision"][i] else "timeout"
            steps[i] = info["episode_steps"][i]
    ok = outcome == "success"
    ratio = steps[ok] * env.cfg.dt / np.maximum(ideal[ok], 1e-6)
    return {"success": float(ok.mean()), "collision": float((outcome == "collision").mean()),
            "timeout": float((outcome == "timeout").mean()), "worlds": n_worlds,
            "time_ratio": float(np.median(ratio)) if ok.any() else None,
            "time_ratio_mean": float(ratio.mean()) if ok.any() else None}


class Trainer:
    def __init__(self, cfg: TrainConfig):
        self.cfg = cfg
        os.makedirs(cfg.out, exist_ok=True)
        torch.manual_seed(cfg.seed)
        self.rng = np.random.default_rng(cfg.seed)
        self.env = VecNavEnv(cfg.num_envs, seed=cfg.seed, cfg=cfg.env)
        self.teacher = Teacher(self.env.obs_cfg, self.env.limits, (self.env.hx, self.env.hy))
        self.agent = SacIL(self.env.obs_cfg.size, SacConfig(**{**asdict(cfg.sac), "il": cfg.il}))
        self.replay = Replay(cfg.replay_size, self.env.obs_cfg.size)
        self.outcomes = deque(maxlen=cfg.performance_window)
        self.env_steps = self.updates = self.episodes = 0
        self.wall_before = 0.0          # wall time of earlier runs (resumed)
        self.best = (-1.0, -math.inf, -math.inf)
        self.next_eval = 0
        self.last_losses = {}
        self.log_path = os.path.join(cfg.out, "train_log.csv")
        self.ckpt_path = os.path.join(cfg.out, "checkpoint.pt")
        if cfg.init_from and not cfg.resume:
            state = torch.load(cfg.init_from, map_location="cpu", weights_only=False)
            self.agent.load(state["agent"])
            print(f"[train] networks from {cfg.init_from} ({state['counters'][0]} env steps there)", flush=True)

    # --- state ------------------------------------------------------------------------
    def save_checkpoint(self, wall: float) -> None:
        state = {"agent": self.agent.state(), "replay": self.replay.state(),
                 "counters": (self.env_steps, self.updates, self.episodes, wall, self.next_eval),
                 "best": self.best, "outcomes": list(self.outcomes),
                 "rng": self.rng.bit_generator.state, "env_rng": self.env.rng.bit_generator.state,
                 "torch_rng": torch.get_rng_state(), "config": asdict(self.cfg)}
        tmp = self.ckpt_path + ".tmp"
        torch.save(state, tmp)
        os.replace(tmp, self.ckpt_path)      # an interruption mid-write keeps the old one

    def load_checkpoint(self) -> None:
        if not os.path.exists(self.ckpt_path):
            raise FileNotFoundError(f"--resume: no checkpoint at {self.ckpt_path}")
        state = torch.load(self.ckpt_path, map_location="cpu", weights_only=False)
        self.agent.load(state["agent"])
        self.replay.load(state["replay"])
        self.env_steps, self.updates, self.episodes, self.wall_before, self.next_eval = state["counters"]
        best = tuple(state["best"])          # (success, time) before collisions joined the key
        self.best = best if len(best) == 3 else (best[0], -math.inf, best[1])
        self.outcomes.extend(state["outcomes"])
        self.rng.bit_generator.state = state["rng"]
        self.env.rng.bit_generator.state = state["env_rng"]
        torch.set_rng_state(state["torch_rng"])

    # --- loop -------------------------------------------------------------------------
    def performance(self) -> float:
        return float(np.mean(self.outcomes)) if self.outcomes else 0.0

    def run(self) -> dict:
        cfg = self.cfg
        if cfg.resume:
            self.load_checkpoint()
            print(f"[train] resumed at {self.env_steps} env steps ({self.replay.size} transitions)", flush=True)
        elif os.path.exists(self.log_path):
            os.remove(self.log_path)
        t0, last_ckpt = time.time(), time.time()
        steps_at_t0 = self.env_steps
        obs, _ = self.env.reset(seed=None)
        while self.env_steps < cfg.steps:
            if self.env_steps >= self.next_eval:
                res = self.log_eval(time.time() - t0 + self.wall_before,
                                    (self.env_steps - steps_at_t0) / max(time.time() - t0, 1e-6))
                if cfg.init_from and not self.outcomes:
                    self.outcomes.extend(seeded_outcomes(res["success"], cfg.performance_window))
                self.next_eval += cfg.eval_every
            obs = self.collect(obs)
            if self.env_steps >= cfg.learning_starts:
                for _ in range(cfg.updates_per_step):
                    self.last_losses = self.agent.update(self.replay.sample(self.rng, cfg.sac.batch_size),
                                                         self.performance())
                    self.updates += 1
            if time.time() - last_ckpt > 60 * cfg.checkpoint_minutes:
                self.save_checkpoint(time.time() - t0 + self.wall_before)
                last_ckpt = time.time()
        wall = time.time() - t0 + self.wall_before
        self.log_eval(wall, (self.env_steps - steps_at_t0) / max(time.time() - t0, 1e-6))
        self.save_checkpoint(wall)
        return {"env_steps": self.env_steps, "wall_s": wall, "best": self.best}

    def collect(self, obs):
        cfg = self.cfg
        if self.env_steps < cfg.learning_starts:
            act = self.rng.uniform(-1, 1, (cfg.num_envs, 2)).astype(np.float32)
        else:
            act = self.agent.explore(obs)
        teacher = self.teacher.act(obs)
        nxt, rew, term, trunc, info = self.env.step(act)
        self.replay.add(obs, act, rew, info["final_obs"], term.astype(np.float32), teacher)
        for i in np.flatnonzero(term | trunc):
            self.outcomes.append(float(info["success"][i]))
            self.episodes += 1
        self.env_steps += cfg.num_envs
        return nxt

    def log_eval(self, wall: float, rate: float) -> None:
        policy = Policy(self.agent.actor, self.env.obs_cfg)
        res = evaluate(policy.act, self.cfg.eval_worlds, env_cfg=self.cfg.env)
        key = selection_key(res)
        if key > self.best:
            self.best = key
            policy.meta = {"env_steps": self.env_steps, "eval": res, "il": self.cfg.il, "seed": self.cfg.seed,
                           "env": asdict(self.cfg.env), "init_from": self.cfg.init_from}
            policy.save(os.path.join(self.cfg.out, "policy.pt"))
        losses = self.last_losses
        row = {"env_steps": self.env_steps, "updates": self.updates, "episodes": self.episodes,
               "wall_s": round(wall, 1), "train_success": round(self.performance(), 3),
               "il_weight": round(losses.get("il_weight", 1.0 if self.cfg.il else 0.0), 3),
               "eval_success": res["success"], "eval_collision": res["collision"],
               "eval_timeout": res["timeout"], "eval_time_ratio": res["time_ratio"],
               **{k: round(losses.get(k, float("nan")), 4) for k in ("critic_loss", "rl_loss", "il_loss", "alpha")},
               "env_steps_per_s": round(rate, 1)}
        new = not os.path.exists(self.log_path)
        with open(self.log_path, "a", newline="") as fh:
            w = csv.DictWriter(fh, LOG_FIELDS)
            if new:
                w.writeheader()
            w.writerow(row)
        print("[train] " + " ".join(f"{k}={v}" for k, v in row.items()), flush=True)
        return res


def selection_key(res: dict) -> tuple:
    """The order in which evaluations rank policies (higher is better): success rate, then
    fewer collisions (a timeout is cheaper than a contact beside people), then speed."""
    return (res["success"], -res["collision"], -(res["time_ratio"] or math.inf))


def seeded_outcomes(success: float, window: int) -> list:
    """A performance window filled to ``success``: a fine-tuned policy's p starts at its
    measured success, not 0 (an empty window would mean all imitation, pulling a policy
    that already beats the teacher back towards it)."""
    wins = int(round(float(np.clip(success, 0.0, 1.0)) * window))
    return [1.0] * wins + [0.0] * (window - wins)


def steps_to_success(log_path: str, level: float = 0.9):
    """First logged env step whose evaluation success reached ``level`` (None if never)."""
    with open(log_path) as fh:
        for row in csv.DictReader(fh):
            if float(row["eval_success"]) >= level:
                return int(row["env_steps"])
    return None


def plot_learning_curve(log_paths: dict, out_png: str) -> None:
    """Evaluation success (and the training success p) against env steps, one line per run."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, path in log_paths.items():
        rows = list(csv.DictReader(open(path)))
        x = [int(r["env_steps"]) for r in rows]
        line, = ax.plot(x, [float(r["eval_success"]) for r in rows], marker="o", ms=3, label=f"{label}: eval")
        ax.plot(x, [float(r["train_success"]) for r in rows], ls="--", color=line.get_color(), alpha=0.6,
                label=f"{label}: train p")
    ax.axhline(0.9, color="grey", lw=0.8)
    ax.set_xlabel("env steps")
    ax.set_ylabel("success rate")
    ax.set_ylim(0, 1.02)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
