"""Pilot: residual PPO on Landing with temporally correlated exploration (SB3's gSDE).

    python results/residual/gsde/gsde_pilot.py --out runs/gsde [--steps 3000000] [--log-std -3.5]

White per-step noise of the residual's size never changes a landing's outcome
(``agents.residual_sizes --noise``); noise held for 0.5 s does. gSDE's noise is a fixed
linear function of the policy's latent features for a whole rollout, so it is
correlated in time. This trains the shipped residual Landing config with 64 x 256-step
rollouts (selected nothing: the final network is scored) and ``use_sde=True``, and
scores the deterministic policy on 50 light and 50 moderate v1 validation cases, against
the base alone. Not part of the package: a one-off script, its result in
``results/residual/README.md`` (the JSON files beside it).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecNormalize

from agents.config import residual_config
from agents.ppo import PPOPolicy, make_vec_env
from agents.residual import lqr_base
from alsr_gym.evaluation import evaluate_batch

LEVELS = ["light", "moderate"]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--steps", type=int, default=3_000_000)
    p.add_argument("--log-std", type=float, default=-3.5)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--cases", type=int, default=50)
    a = p.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)
    config = dataclasses.replace(residual_config("Landing"), n_steps=256,
                                 log_std_init=a.log_std)
    kwargs = config.ppo_kwargs()
    kwargs["use_sde"] = True
    venv = VecNormalize(make_vec_env(config, a.seed), norm_obs=True, norm_reward=True,
                        clip_obs=10.0, gamma=config.gamma)
    model = PPO("MlpPolicy", venv, seed=a.seed, device="cpu", **kwargs)
    # the exploration it starts with, in the action's units after the residual's scale
    obs = venv.reset()
    o = torch.as_tensor(obs, dtype=torch.float32)
    draws = []
    for _ in range(20):  # a fresh noise matrix each (gSDE holds one per rollout)
        model.policy.reset_noise(len(obs))
        dist = model.policy.get_distribution(o)
        draws.append(dist.get_actions().detach().numpy())
    mean = dist.distribution.mean.detach().numpy()
    draws = np.stack(draws)
    spread = float(config.residual_scale * np.std(draws - mean[None], axis=0).mean())
    print(f"initial exploration SD (scaled): {spread:.4f}", flush=True)
    t0 = time.time()
    model.learn(a.steps)
    wall = time.time() - t0
    policy = PPOPolicy(model.policy, venv.obs_rms, residual_scale=config.residual_scale,
                       task="Landing")
    policy.model.set_training_mode(False)
    base = lqr_base("Landing")
    scores = {}
    for name, ctrl in (("base", base), ("residual gSDE", policy)):
        res = evaluate_batch(ctrl, "Landing", LEVELS, a.cases, split="validation",
                             set_version="v1")
        scores[name] = {lev: [bool(r["success"]) for r in res[i * a.cases:(i + 1) * a.cases]]
                        for i, lev in enumerate(LEVELS)}
    lines = []
    for lev in LEVELS:
        b, r = np.array(scores["base"][lev]), np.array(scores["residual gSDE"][lev])
        lines.append(f"{lev}: base {b.mean():.2f}, residual gSDE {r.mean():.2f} "
                     f"(won {int((r & ~b).sum())}, lost {int((~r & b).sum())})")
    print("\n".join(lines), f"\ntrained {a.steps} steps in {wall:.0f} s", flush=True)
    (out / "result.json").write_text(json.dumps({
        "steps": a.steps, "log_std_init": a.log_std, "seed": a.seed, "cases": a.cases,
        "initial_exploration_sd": spread, "wall_clock_s": wall, "success": scores,
        "summary": lines}, indent=1))
    model.save(out / "model.zip")


if __name__ == "__main__":
    main()
