"""PPO training throughput: the batched SB3 VecEnv against SB3's DummyVecEnv of single
envs, same config, measured in one run (prints figures; not a timed test).

    python tests/benchmarks/bench_training.py [--steps 131072]
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor, VecNormalize

import alsr_gym  # noqa: F401
from agents.config import CONFIGS
from alsr_gym.envs.sb3 import AutogyroSB3VecEnv


def run(venv, steps: int) -> float:  # type: ignore[no-untyped-def]
    cfg = CONFIGS["Stabilize"]
    venv = VecNormalize(venv, gamma=cfg.gamma)
    model = PPO(
        "MlpPolicy",
        venv,
        n_steps=cfg.n_steps,
        batch_size=cfg.batch_size,
        n_epochs=cfg.n_epochs,
        seed=0,
        device="cpu",
        policy_kwargs={"net_arch": list(cfg.net_arch)},
    )
    t0 = time.perf_counter()
    model.learn(steps)
    return model.num_timesteps / (time.perf_counter() - t0)


def collect(venv, steps: int) -> float:  # type: ignore[no-untyped-def]
    """Env stepping alone (random actions), to separate env cost from PPO's."""
    import numpy as np

    venv.reset()
    n = venv.num_envs
    a = np.zeros((n, 7), dtype=np.float32)
    t0 = time.perf_counter()
    for _ in range(steps // n):
        venv.step(a)
    return (steps // n) * n / (time.perf_counter() - t0)


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=131072)
    p.add_argument("--n-envs", type=int, default=64)
    args = p.parse_args()
    torch.set_num_threads(1)
    n = args.n_envs

    def dummy() -> VecMonitor:
        return VecMonitor(DummyVecEnv([lambda: gym.make("ALSR/Stabilize-v1") for _ in range(n)]))

    print(f"PPO (Stabilize config, {n} envs, torch 1 thread), env-steps/s:")
    batched = AutogyroSB3VecEnv("Stabilize", n)
    print(f"  batched AutogyroSB3VecEnv : {run(batched, args.steps):10,.0f}")
    print(f"  DummyVecEnv of gym.make   : {run(dummy(), args.steps):10,.0f}")
    print("env stepping alone (zero actions), env-steps/s:")
    batched = AutogyroSB3VecEnv("Stabilize", n)
    print(f"  batched AutogyroSB3VecEnv : {collect(batched, args.steps):10,.0f}")
    print(f"  DummyVecEnv of gym.make   : {collect(dummy(), args.steps):10,.0f}")


if __name__ == "__main__":
    main()
