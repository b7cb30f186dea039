"""Residual PPO: the agent's action is added, scaled, to the LQR SAS's action.

The base controller is the deployable one (LQR + EKF on the sensor observations): one
batched controller with a row per env, each row restarted with its env. The PPO action
a in [-1, 1] becomes clip(a_LQR + scale a, -1, 1). Evaluation
(:class:`agents.ppo.PPOPolicy`) rebuilds the same sum, so training and scoring see the
same closed loop. The base comes from ``baselines``
(the ``control`` extra), imported lazily by :func:`lqr_base` only.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvWrapper


def lqr_base(task: str, estimator: str = "ekf", preset_name: str = "alsr_av") -> Any:
    """The residual's base controller: the LQR SAS of ``baselines`` for ``task``."""
    from baselines import LQRController

    return LQRController(task, estimator, preset_name=preset_name)


class ResidualLQRVecEnv(VecEnvWrapper):
    """Wraps the batched SB3 VecEnv of a task with the LQR base controller of every env
    (one batched controller, a row per env, restarted with its env)."""

    def __init__(self, venv: VecEnv, scale: float, estimator: str = "ekf") -> None:
        super().__init__(venv)
        task = venv.options.task  # type: ignore[attr-defined]
        self.scale = float(scale)
        self.base = lqr_base(task, estimator)
        self._obs: np.ndarray | None = None
        self._start = np.ones(venv.num_envs, dtype=np.bool_)

    def reset(self) -> np.ndarray:
        obs = np.asarray(self.venv.reset())  # the batched core's: one array
        self.base.reset()
        self._start[:] = True
        self._obs = obs
        return obs

    def env_method(
        self, method_name: str, *args: Any, indices: Any = None, **kwargs: Any
    ) -> list[Any]:
        out: list[Any] = self.venv.env_method(method_name, *args, indices=indices, **kwargs)
        if method_name == "reset":  # a reset env starts its base controller afresh
            for k, i in enumerate(self.venv.env_indices(indices)):  # type: ignore[attr-defined]
                self._start[i] = True
                if self._obs is not None:
                    self._obs[i] = out[k]
        return out

    def step_async(self, actions: np.ndarray) -> None:
        assert self._obs is not None, "reset() first"
        acts = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)
        base, _ = self.base.predict(self._obs, None, self._start)
        self._start[:] = False
        self.venv.step_async(np.clip(base + self.scale * acts, -1.0, 1.0))

    def step_wait(self) -> Any:
        obs, rewards, dones, infos = self.venv.step_wait()
        self._start |= np.asarray(dones, dtype=np.bool_)
        self._obs = np.asarray(obs)
        return obs, rewards, dones, infos
