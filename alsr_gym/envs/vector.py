"""Batched vector envs over the compiled core: Gymnasium ``VectorEnv`` (``gym.make_vec``).

Autoreset follows Gymnasium's default ``NEXT_STEP`` mode: the step after an episode ends
resets that env and returns its first observation with reward 0 and both flags False.
Env i seeded through ``reset(seed=s)`` equals a single env reset with ``seed=s + i``.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv

from .base import AutogyroEnv
from .batch import AutogyroBatch, make_options, sequence_of
from .core import N_OBS, OBS_CLIP, REASON_TEXT, Reason
from .tasks import UNITS


class AutogyroVectorEnv(VectorEnv[np.ndarray, np.ndarray, np.ndarray]):
    """N ALSR envs of one task stepped together (registered as each id's vector entry)."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, task: str, num_envs: int = 1, **kwargs: Any) -> None:
        kwargs.pop("render_mode", None)
        self.options = make_options(task, kwargs)
        self.batch = AutogyroBatch(self.options, num_envs)  # checks num_envs
        self.num_envs = self.batch.n
        k = len(self.batch.action_idx)
        self.single_action_space = gym.spaces.Box(-1.0, 1.0, (k,), np.float32)
        self.single_observation_space = gym.spaces.Box(-OBS_CLIP, OBS_CLIP, (N_OBS,), np.float64)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, self.num_envs)
        self.observation_space = gym.vector.utils.batch_space(
            self.single_observation_space, self.num_envs
        )
        self._autoreset = np.zeros(self.num_envs, dtype=np.bool_)
        self._seed_counter: int | None = None

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        if seed is None and self._seed_counter is None:
            seed = int(np.random.SeedSequence().generate_state(1)[0] >> 1)
        seeds = sequence_of(seed, self.num_envs, "seed")
        self._seed_counter = 0
        if options is not None and not isinstance(options, dict):
            raise ValueError(f"reset options must be a dict, got {type(options).__name__}")
        mask = None if options is None else options.get("reset_mask")
        if mask is not None:
            m = np.asarray(mask)
            if m.shape != (self.num_envs,) or m.dtype != np.bool_:
                raise ValueError(
                    f"options['reset_mask'] must be {self.num_envs} booleans (one per env), "
                    f"got {mask!r}"
                )
            mask = m
        opts = None if options is None else {k: v for k, v in options.items() if k != "reset_mask"}
        for i in range(self.num_envs):
            if mask is None or mask[i]:
                self.batch.reset_env(i, seeds[i], opts)
                self._autoreset[i] = False
        b = self.batch
        return b.obs.copy(), self._info(b.x.copy(), b.success.copy())

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        b = self.batch
        a = b.check_actions(actions, single=False)
        obs, reward, terminated, truncated, state, success = b.step_out(a)
        for i in np.flatnonzero(self._autoreset):
            b.reset_env(int(i))
            obs[i], state[i], success[i] = b.obs[i], b.x[i], b.success[i]
            reward[i] = 0.0
            terminated[i] = truncated[i] = False
        self._autoreset = terminated | truncated
        return obs, reward, terminated, truncated, self._info(state, success)

    def _info(self, state: np.ndarray, success: np.ndarray) -> dict[str, Any]:
        """The step's info from arrays the caller owns (the true states, success flags)."""
        return {"state": state, "success": success, "reason": _REASONS[self.batch.reason]}


_REASONS = np.array([REASON_TEXT[r] for r in Reason], dtype=object)


def _vector_factory(task: str) -> Any:
    def make(num_envs: int = 1, **kwargs: Any) -> AutogyroVectorEnv:
        return AutogyroVectorEnv(task, num_envs, **kwargs)

    make.__name__ = f"make_{task.lower()}_vector"
    return make


# one factory per task unit, named as its ids' vector entry points
for _unit in UNITS:
    globals()[f"make_{_unit.name.lower()}_vector"] = _vector_factory(_unit.name)

__all__ = [
    "AutogyroEnv",
    "AutogyroVectorEnv",
    *(f"make_{u.name.lower()}_vector" for u in UNITS),
]
