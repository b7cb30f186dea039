"""A stable-baselines3 ``VecEnv`` over the batched core (needs the ``rl`` extra).

SB3's semantics: a finished env is reset at once; its last observation goes to
``info["terminal_observation"]`` and ``info["TimeLimit.truncated"]`` marks a time limit.
Env i seeded ``s`` equals a single env seeded ``s + i``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from .batch import AutogyroBatch, make_options
from .core import N_OBS, OBS_CLIP, REASON_TEXT, Reason
from .tasks import TASKS


class AutogyroSB3VecEnv(VecEnv):
    """N envs of one ALSR task for SB3 (PPO and friends)."""

    def __init__(self, task: str, num_envs: int = 8, seed: int = 0, **kwargs: Any) -> None:
        kwargs.setdefault("max_episode_steps", TASKS[task].max_episode_steps)
        self.options = make_options(task, kwargs)
        self.batch = AutogyroBatch(self.options, num_envs)  # checks num_envs
        num_envs = self.batch.n
        k = len(self.batch.action_idx)
        self.render_mode = None
        super().__init__(
            num_envs,
            gym.spaces.Box(-OBS_CLIP, OBS_CLIP, (N_OBS,), np.float64),
            gym.spaces.Box(-1.0, 1.0, (k,), np.float32),
        )
        self._seed = seed
        self._actions = np.zeros((num_envs, k))
        self._episode_returns = np.zeros(num_envs)
        self._episode_lengths = np.zeros(num_envs, dtype=np.int64)
        # reset_hook(i, generator) -> reset options of env i's next episode (or None): a
        # training curriculum's starts, drawn from env i's own seeded generator
        self.reset_hook: Callable[[int, np.random.Generator], dict[str, Any] | None] | None
        self.reset_hook = None

    def _hooked(self, i: int) -> dict[str, Any] | None:
        return None if self.reset_hook is None else self.reset_hook(i, self.batch.rngs[i])

    def reset(self) -> np.ndarray:
        seeds = (
            self._seeds
            if self._seeds and self._seeds[0] is not None
            else [self._seed + i for i in range(self.num_envs)]
        )
        for i in range(self.num_envs):
            seed = seeds[i]
            if self.reset_hook is not None and seed is not None:
                # seed env i's generator first: the hook draws its start from it
                self.batch.rngs[i] = np.random.default_rng(int(seed))
                self.batch.reset_env(i, None, self._options[i] or self._hooked(i))
            else:
                self.batch.reset_env(i, seeds[i], self._options[i] or None)
        self._reset_seeds()
        self._reset_options()
        self._episode_returns[:] = 0.0
        self._episode_lengths[:] = 0
        return self.batch.obs.astype(np.float32)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        b = self.batch
        b.step(self.batch.check_actions(self._actions, single=False))
        rewards = b.reward.copy()
        truncated = b.truncated()
        dones = b.terminated | truncated
        self._episode_returns += rewards
        self._episode_lengths += 1
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        obs = b.obs.astype(np.float32)
        for i in np.flatnonzero(dones):
            info = infos[i]
            info["terminal_observation"] = obs[i].copy()
            info["TimeLimit.truncated"] = bool(truncated[i])
            info["episode_metrics"] = b.metrics(int(i))
            info["reason"] = REASON_TEXT[Reason(int(b.reason[i]))] or "time limit"
            info["is_success"] = bool(b.success[i])
            info["episode"] = {
                "r": float(self._episode_returns[i]),
                "l": int(self._episode_lengths[i]),
            }
            self._episode_returns[i] = 0.0
            self._episode_lengths[i] = 0
            b.reset_env(int(i), None, self._hooked(int(i)))
            obs[i] = b.obs[i]
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        pass

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        if not hasattr(self, attr_name):
            raise AttributeError(f"{type(self).__name__} has no attribute {attr_name!r}")
        return [getattr(self, attr_name) for _ in self.env_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        if len(self.env_indices(indices)) != self.num_envs:
            raise ValueError(
                f"set_attr({attr_name!r}) sets an attribute of the whole batch; it cannot "
                "apply to some envs only (indices must be None or every env)"
            )
        setattr(self, attr_name, value)

    def env_method(
        self, method_name: str, *args: Any, indices: Any = None, **kwargs: Any
    ) -> list[Any]:
        """Per-env methods: ``reset`` (that env only; returns its observation) and
        ``episode_metrics``; anything else is an AttributeError."""
        idx = self.env_indices(indices)
        if method_name == "reset":
            out = []
            for i in idx:
                self.batch.reset_env(i, *args, **kwargs)
                self._episode_returns[i] = 0.0
                self._episode_lengths[i] = 0
                out.append(self.batch.obs[i].astype(np.float32))
            return out
        if method_name == "episode_metrics":
            return [self.batch.metrics(i) for i in idx]
        raise AttributeError(
            f"{type(self).__name__} has no per-env method {method_name!r} "
            "(per-env methods: reset, episode_metrics)"
        )

    def env_is_wrapped(self, wrapper_class: Any, indices: Any = None) -> list[bool]:
        return [False for _ in self.env_indices(indices)]

    def env_indices(self, indices: Any) -> Sequence[int]:
        """SB3's ``indices`` argument (None, an int or a list) as a checked list."""
        if indices is None:
            return range(self.num_envs)
        idx = [indices] if isinstance(indices, (int, np.integer)) else list(indices)
        for i in idx:
            if (isinstance(i, (bool, np.bool_)) or not isinstance(i, (int, np.integer))
                    or not 0 <= i < self.num_envs):
                raise ValueError(
                    f"indices must be env numbers in [0, {self.num_envs}), got {indices!r}"
                )
        return [int(i) for i in idx]
