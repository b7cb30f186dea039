"""Benchmark of the envs (prints figures; not a timed test).

python tests/benchmarks/bench_envs.py
"""

from __future__ import annotations

import time

import gymnasium as gym
import numpy as np

import alsr_gym


def single(env_id: str, steps: int = 30000) -> float:
    env = gym.make(env_id)
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape, dtype=np.float32)
    for _ in range(200):
        _, _, te, tr, _ = env.step(zero)
        if te or tr:
            env.reset()
    t0 = time.perf_counter()
    for _ in range(steps):
        _, _, te, tr, _ = env.step(zero)
        if te or tr:
            env.reset()
    return steps / (time.perf_counter() - t0)


def vector(env_id: str, n: int, steps: int) -> float:
    env = gym.make_vec(env_id, num_envs=n)
    env.reset(seed=0)
    a = np.zeros(env.action_space.shape, dtype=np.float32)
    for _ in range(5):
        env.step(a)
    t0 = time.perf_counter()
    for _ in range(steps):
        env.step(a)
    return n * steps / (time.perf_counter() - t0)


def main() -> None:
    print("single env through gym.make, zero action (trim held), steps/s:")
    for env_id in alsr_gym.ENV_IDS:
        print(f"  {env_id:20s} {single(env_id):10,.0f}")
    print("vector env (gym.make_vec, batched core), env-steps/s:")
    for env_id in alsr_gym.ENV_IDS:
        for n, steps in ((64, 2000), (1024, 300), (4096, 100)):
            print(f"  {env_id:20s} N = {n:5d} {vector(env_id, n, steps):12,.0f}")


if __name__ == "__main__":
    main()
