"""Fixed, versioned evaluation sets: the same cases for every controller.

``evaluation_set(task, turbulence)`` returns a list of ``(seed, options)`` pairs: the
seed for ``reset(seed=...)`` (which draws the initial condition through the task's
sampler) and reset options fixing the turbulence level and the disturbance seed. The
cases of version ``v0`` are generated from a seed derived from (task, level, version)
only, so they never change; a test pins their checksum.
"""

from __future__ import annotations

import zlib
from typing import Any

import numpy as np

from .tasks import TASKS
from .turbulence import TURBULENCE_LEVELS

EVALUATION_VERSION = "v0"
EVALUATION_LEVELS = ("none", "light", "moderate", "severe")


def evaluation_set(
    task: str, turbulence: str, n: int = 100, version: str = EVALUATION_VERSION
) -> list[tuple[int, dict[str, Any]]]:
    """The first ``n`` cases (at most 1000) of a task's evaluation set at one level."""
    if task not in TASKS:
        raise ValueError(f"unknown task {task!r}; choose one of {sorted(TASKS)}")
    if turbulence not in TURBULENCE_LEVELS:
        raise ValueError(f"unknown turbulence level {turbulence!r}")
    if version != EVALUATION_VERSION:
        raise ValueError(f"unknown evaluation-set version {version!r}")
    if not 1 <= n <= 1000:
        raise ValueError("n must be in [1, 1000]")
    root = zlib.crc32(f"{task}/{turbulence}/{version}".encode())
    rng = np.random.default_rng(root)
    seeds = rng.integers(0, 2**31 - 1, size=(1000, 2))
    return [(int(s), {"turbulence": turbulence, "disturbance_seed": int(d)}) for s, d in seeds[:n]]


def initial_states(task: str, turbulence: str, n: int = 100, **env_kwargs: Any) -> np.ndarray:
    """The initial states (n, 13) of an evaluation set, for inspection and checksums."""
    import gymnasium as gym

    env = gym.make(f"ALSR/{task}-v1", **env_kwargs)
    out = np.empty((n, 13))
    for k, (seed, opts) in enumerate(evaluation_set(task, turbulence, n)):
        _, info = env.reset(seed=seed, options=opts)
        out[k] = info["state"]
    env.close()
    return out
