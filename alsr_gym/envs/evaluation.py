"""Fixed, versioned evaluation sets: the same cases for every controller.

``evaluation_set(task, turbulence)`` returns a list of ``(seed, options)`` pairs: the
seed for ``reset(seed=...)`` (which draws the initial condition through the task's
sampler) and reset options fixing the turbulence level and the disturbance seed. The
cases are generated from a seed derived from (task, level, version[, split]) only, so
they never change; tests pin their checksums.

Versions:

- ``v0``: one set per task and level (the published comparison's).
- ``v1``: two disjoint splits, ``validation`` for every choice made while building a
  controller (guidance constants, hyperparameters, best-model selection, reward weights)
  and ``test`` for the final report only. Their reset seeds lie in a range reserved for
  evaluation (:data:`EVALUATION_SEEDS`: validation in its lower half, test in its upper
  half), so training on seeds below it can never draw an evaluation case.
"""

from __future__ import annotations

import zlib
from typing import Any

import numpy as np

from .tasks import TASKS
from .turbulence import TURBULENCE_LEVELS

EVALUATION_VERSION = "v0"
"""The version the published comparison reports (the default)."""
EVALUATION_VERSIONS = ("v0", "v1")
SPLITS = ("validation", "test")
"""The splits of version ``v1``."""
EVALUATION_SEEDS = (2**30, 2**31)
"""Reset seeds [lo, hi) reserved for the v1 evaluation sets: train below ``lo``."""
EVALUATION_LEVELS = ("none", "light", "moderate", "severe")
MAX_CASES = 1000


def evaluation_set(
    task: str,
    turbulence: str,
    n: int = 100,
    version: str = EVALUATION_VERSION,
    split: str | None = None,
) -> list[tuple[int, dict[str, Any]]]:
    """The first ``n`` cases (at most 1000) of a task's evaluation set at one level.

    ``split`` (``validation`` or ``test``) is required for version ``v1`` and refused for
    ``v0``, which has one set.
    """
    if task not in TASKS:
        raise ValueError(f"unknown task {task!r}; choose one of {sorted(TASKS)}")
    if turbulence not in TURBULENCE_LEVELS:
        raise ValueError(f"unknown turbulence level {turbulence!r}")
    if version not in EVALUATION_VERSIONS:
        raise ValueError(
            f"unknown evaluation-set version {version!r}; choose one of {EVALUATION_VERSIONS}"
        )
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= MAX_CASES:
        raise ValueError(f"n must be an integer in [1, {MAX_CASES}], got {n!r}")
    if version == "v0":
        if split is not None:
            raise ValueError(
                f"evaluation-set version v0 has no splits (got split={split!r}); the "
                f"validation and test splits are version v1's"
            )
        root = zlib.crc32(f"{task}/{turbulence}/{version}".encode())
        seeds = np.random.default_rng(root).integers(0, 2**31 - 1, size=(MAX_CASES, 2))
    else:
        if split not in SPLITS:
            raise ValueError(
                f"evaluation-set version {version} needs split= one of {SPLITS}, got {split!r}"
            )
        root = zlib.crc32(f"{task}/{turbulence}/{version}/{split}".encode())
        rng = np.random.default_rng(root)
        lo, hi = EVALUATION_SEEDS
        half = (hi - lo) // 2
        base = lo if split == "validation" else lo + half
        # distinct reset seeds within the split's half of the reserved range
        reset = base + rng.choice(half, size=MAX_CASES, replace=False)
        disturbance = rng.integers(0, 2**31 - 1, size=MAX_CASES)
        seeds = np.stack([reset, disturbance], axis=1)
    return [
        (int(s), {"turbulence": turbulence, "disturbance_seed": int(d)}) for s, d in seeds[:n]
    ]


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
