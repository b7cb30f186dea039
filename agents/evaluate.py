"""Score controllers on the fixed evaluation sets; one runner for LQR, PPO and the rest.

A controller follows SB3's policy interface, ``predict(obs, state, episode_start,
deterministic) -> (action, state)``; optional hooks ``reset()`` (called at each episode
start) and ``update_info(info)`` (called with each step's ``info``, for controllers that
read the true state, such as the full-state LQR).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, Protocol

import gymnasium as gym
import numpy as np

from alsr_gym import ENV_VERSION, env_id  # importing alsr_gym registers the ids
from alsr_gym.envs import evaluation_set


class Controller(Protocol):
    def predict(
        self,
        obs: np.ndarray,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]: ...


def _action_shape(obs: np.ndarray, action_dim: int) -> tuple[int, ...]:
    """Action shape for one observation (obs_dim,) or a batch (n, obs_dim)."""
    return (action_dim,) if np.ndim(obs) == 1 else (len(obs), action_dim)


class ZeroPolicy:
    """Open loop: every action 0, i.e. the trim controls held (delta action mode)."""

    name = "open loop"

    def __init__(self, action_dim: int = 7) -> None:
        self.action_dim = action_dim

    def predict(
        self,
        obs: np.ndarray,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        shape = _action_shape(obs, self.action_dim)
        return np.zeros(shape, dtype=np.float32), state


class RandomPolicy:
    """Uniform random actions from a seeded generator."""

    name = "random"

    def __init__(self, action_dim: int = 7, seed: int = 0) -> None:
        self.action_dim = action_dim
        self.rng = np.random.default_rng(seed)

    def predict(
        self,
        obs: np.ndarray,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        shape = _action_shape(obs, self.action_dim)
        return self.rng.uniform(-1, 1, shape).astype(np.float32), state


def run_episode(
    env: gym.Env, controller: Any, seed: int, options: dict[str, Any], record: bool = False
) -> dict[str, Any]:
    """One episode; returns the episode metrics, the return and (optionally) the states."""
    obs, info = env.reset(seed=seed, options=options)
    if hasattr(controller, "reset"):
        controller.reset()
    if hasattr(controller, "update_info"):
        controller.update_info(info)
    total, states, t = 0.0, [info["state"]], 0
    start = True
    state = None
    while True:
        action, state = controller.predict(obs, state, np.array([start]), True)
        start = False
        obs, r, te, tr, info = env.step(np.asarray(action, dtype=np.float32))
        total += r
        t += 1
        if hasattr(controller, "update_info"):
            controller.update_info(info)
        if record:
            states.append(info["state"])
        if te or tr:
            break
    m = dict(env.unwrapped.episode_metrics())
    m["return"] = total
    m["steps"] = t
    m["truncated"] = bool(tr and not te)
    if record:
        m["states"] = np.array(states)
    return m


def evaluate(
    controller: Any,
    task: str,
    turbulence: str,
    n_cases: int = 100,
    env_kwargs: dict[str, Any] | None = None,
    progress: Callable[[int, int], None] | None = None,
    version: str = ENV_VERSION,
) -> list[dict[str, Any]]:
    """Run ``controller`` on the first ``n_cases`` of a task's fixed set at one level,
    on the env id of ``version`` (default the current one)."""
    env = gym.make(env_id(task, version), **(env_kwargs or {}))
    out = []
    cases = evaluation_set(task, turbulence, n_cases)
    for k, (seed, opts) in enumerate(cases):
        out.append(run_episode(env, controller, seed, opts))
        if progress is not None:
            progress(k + 1, len(cases))
    env.close()
    return out


def wilson(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval of a success rate."""
    if n == 0:
        return (math.nan, math.nan)
    p = successes / n
    d = 1 + z**2 / n
    c = (p + z**2 / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / d
    return (max(0.0, c - h), min(1.0, c + h))


@dataclass(frozen=True)
class Summary:
    """Aggregate metrics of one controller on one set: mean and 95 % half-width."""

    n: int
    success: float
    success_ci: tuple[float, float]
    metrics: dict[str, tuple[float, float]]


def summarize(results: Iterable[dict[str, Any]]) -> Summary:
    res = list(results)
    n = len(res)
    k = sum(bool(r["success"]) for r in res)
    keys = [
        key
        for key, v in res[0].items()
        if isinstance(v, (int, float)) and not isinstance(v, bool) and key not in ("steps",)
    ]
    metrics = {}
    for key in keys:
        vals = np.array([r[key] for r in res], dtype=float)
        vals = vals[np.isfinite(vals)]
        if vals.size == 0:
            metrics[key] = (math.nan, math.nan)
            continue
        half = 1.96 * vals.std(ddof=1) / math.sqrt(vals.size) if vals.size > 1 else math.nan
        metrics[key] = (float(vals.mean()), float(half))
    return Summary(n=n, success=k / n, success_ci=wilson(k, n), metrics=metrics)


def timed(fn: Callable[[], Any]) -> tuple[Any, float]:
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0
