"""A curriculum on the start of the landing tasks: shorter approaches first.

PPO on Landing and ForcedLanding learns to fly the approach long before it sees enough
touchdowns to learn the flare: a 400-700 m approach (a 250-400 m engine-out glide) is
600-1800 control steps for one terminal score. With ``PPOConfig.start_curriculum`` = f,
the training envs start at a fraction s of the task's own start distance (and, power
off, height), s growing linearly from :data:`FIRST` to 1 over the first f of the
training steps; the other draws (speed, offsets, turbulence) are the task's. The
validation and test sets are never affected: they reset with their own seeds and no
options.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from alsr_gym.dynamics import StateIdx as S
from alsr_gym.envs.tasks import forced_landing, landing
from alsr_gym.params import AircraftParams

FIRST = 0.25  # the start's share of the task's distance at the curriculum's beginning


def landing_start(params: AircraftParams, rng: np.random.Generator, s: float) -> np.ndarray:
    """Landing's start (on its glide path, the same height offset) at s times its
    distance from the mark."""
    x, _, _ = landing.sample(params, rng)
    dist = -x[S.XE]
    offset = -x[S.ZE] - landing.TAN_GLIDE * dist
    x[S.XE] = -s * dist
    x[S.ZE] = -(landing.TAN_GLIDE * s * dist + offset)
    return x


def forced_landing_start(params: AircraftParams, rng: np.random.Generator,
                         s: float) -> np.ndarray:
    """ForcedLanding's start with its height, distance and side offset scaled by s (the
    same ratio of distance to height, aimed at the mark)."""
    x, _, _ = forced_landing.sample(params, rng)
    return forced_landing._aim(x, s * -x[S.ZE], s * -x[S.XE], s * x[S.YE])


CURRICULA: dict[str, Callable[[AircraftParams, np.random.Generator, float], np.ndarray]] = {
    "Landing": landing_start,
    "ForcedLanding": forced_landing_start,
}


def scale_at(progress: float, share: float) -> float:
    """The start's scale after ``progress`` (0-1) of the training, with the curriculum
    over its first ``share``."""
    if share <= 0:
        return 1.0
    return float(FIRST + (1.0 - FIRST) * min(max(progress / share, 0.0), 1.0))


class StartCurriculum:
    """The reset hook of :class:`alsr_gym.envs.sb3.AutogyroSB3VecEnv`: env i's next start
    as reset options, drawn from that env's own generator (so a seeded run repeats)."""

    def __init__(self, task: str, params: AircraftParams) -> None:
        if task not in CURRICULA:
            raise ValueError(f"no start curriculum for {task!r}; tasks: {sorted(CURRICULA)}")
        self.task = task
        self.params = params
        self.scale = FIRST
        self._start = CURRICULA[task]

    def __call__(self, i: int, rng: np.random.Generator) -> dict[str, Any] | None:
        if self.scale >= 1.0:
            return None  # the task's own starts
        return {"state": self._start(self.params, rng, self.scale)}


def base_env(venv: Any) -> Any:
    """The AutogyroSB3VecEnv under SB3 wrappers (VecNormalize, the residual LQR)."""
    from alsr_gym.envs.sb3 import AutogyroSB3VecEnv

    e = venv
    while not isinstance(e, AutogyroSB3VecEnv):
        if not hasattr(e, "venv"):
            raise TypeError(f"{type(venv).__name__} wraps no AutogyroSB3VecEnv")
        e = e.venv
    return e


__all__ = ["CURRICULA", "FIRST", "StartCurriculum", "base_env", "forced_landing_start",
           "landing_start", "scale_at"]
