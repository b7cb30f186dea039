"""Typed, versioned PPO hyperparameters per task.

Change a value by ``dataclasses.replace``; a changed config gets a new ``version`` so a
checkpoint always says what produced it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class PPOConfig:
    """Everything a training run depends on besides the seed."""

    task: str
    version: str = "v0"
    n_envs: int = 64
    n_steps: int = 256
    batch_size: int = 4096
    n_epochs: int = 10
    learning_rate: float = 3e-4
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    log_std_init: float = -2.0
    net_arch: tuple[int, ...] = (128, 128)
    total_timesteps: int = 3_000_000
    eval_freq: int = 200_000
    eval_cases: int = 20
    eval_turbulence: str = "light"
    residual: bool = False
    residual_scale: float = 0.3
    env_kwargs: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.task not in ("Stabilize", "Recovery", "Landing"):
            raise ValueError(f"unknown task {self.task!r}")
        for name in (
            "n_envs",
            "n_steps",
            "batch_size",
            "n_epochs",
            "total_timesteps",
            "eval_freq",
            "eval_cases",
        ):
            if getattr(self, name) < 1:
                raise ValueError(f"PPOConfig.{name} must be >= 1")
        if (self.n_envs * self.n_steps) % self.batch_size:
            raise ValueError("PPOConfig.batch_size must divide n_envs * n_steps")

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["net_arch"] = list(self.net_arch)
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> PPOConfig:
        d = dict(d)
        d["net_arch"] = tuple(d["net_arch"])
        return cls(**d)


CONFIGS: dict[str, PPOConfig] = {
    "Stabilize": PPOConfig(
        "Stabilize", total_timesteps=3_000_000, env_kwargs={"turbulence": "random"}
    ),
    "Recovery": PPOConfig(
        "Recovery", total_timesteps=4_000_000, env_kwargs={"turbulence": "random"}
    ),
    # v1: long horizon (gamma 0.999, lambda 0.98, 1024-step rollouts) with the graded
    # touchdown score; v0 (gamma 0.995) learned to fly but never to land
    "Landing": PPOConfig(
        "Landing", version="v1", total_timesteps=6_000_000, gamma=0.999, gae_lambda=0.98,
        n_steps=1024, batch_size=8192, env_kwargs={"turbulence": "random"}
    ),
}
