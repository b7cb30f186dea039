"""Throughput of sb3-contrib's RecurrentPPO against SB3's PPO on Landing's v4 config.

    python results/ppo/landing/recurrent_speed.py recurrent   # and, at once: ... ppo

Two rollouts (64 envs x n_steps) and their updates on one torch thread; prints the
env-steps per second. sb3-contrib is not a dependency of the package (rl-zoo3 brings it).
"""

from __future__ import annotations

import sys
import time

import torch
from sb3_contrib import RecurrentPPO
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecNormalize

from agents.config import CONFIGS
from agents.ppo import make_vec_env


def main(algo: str) -> None:
    torch.set_num_threads(1)
    config = CONFIGS["Landing"]
    venv = VecNormalize(make_vec_env(config, 0), norm_obs=True, norm_reward=True,
                        clip_obs=10.0, gamma=config.gamma)
    kw = config.ppo_kwargs()
    model: PPO | RecurrentPPO
    if algo == "recurrent":  # 64-unit LSTMs for the actor and the critic
        kw["policy_kwargs"] = dict(kw["policy_kwargs"], lstm_hidden_size=64,
                                   enable_critic_lstm=True)
        model = RecurrentPPO("MlpLstmPolicy", venv, seed=0, device="cpu", **kw)
    else:
        model = PPO("MlpPolicy", venv, seed=0, device="cpu", **kw)
    steps = 2 * config.n_envs * kw["n_steps"]
    t0 = time.perf_counter()
    model.learn(steps)
    print(f"{algo}: {kw['n_steps']}-step rollouts, "
          f"{steps / (time.perf_counter() - t0):.0f} env-steps/s")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "recurrent")
