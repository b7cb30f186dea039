"""The task registry: every task unit, and the compiled dispatch to their functions.

A new task is a module of this package that builds a :class:`~.common.TaskUnit` with its
compiled ``step_terms`` and ``features``; registering it here (an import, an entry of
:data:`UNITS` and a branch in each dispatcher) is all the env core, the registration, the
vector envs, the SB3 VecEnv and the docs need.
"""

from __future__ import annotations

from enum import IntEnum
from typing import Any

import numba as nb
import numpy as np

from . import forced_landing, landing, recovery, stabilize
from .common import TaskUnit

UNITS: tuple[TaskUnit, ...] = (stabilize.UNIT, recovery.UNIT, landing.UNIT, forced_landing.UNIT)
TASKS: dict[str, TaskUnit] = {u.name: u for u in UNITS}
"""Task name -> unit, in registration order."""
Task: Any = IntEnum("Task", {u.name.upper(): u.task for u in UNITS})  # type: ignore[misc]
"""Task ids by name (``Task.LANDING``)."""

if sorted(u.task for u in UNITS) != list(range(len(UNITS))):
    raise RuntimeError("task ids must be 0, 1, ... in registration order")


@nb.njit(cache=True, error_model="numpy")
def step_terms(
    task: int, x: np.ndarray, du2: float, vair: float, ep: np.ndarray, mem: np.ndarray,
    cfg: np.ndarray, t: np.ndarray, cbn: np.ndarray,
) -> tuple[int, bool]:
    """The task's reward terms and its own ending (see each unit's ``step_terms``)."""
    if task == stabilize.ID:
        return stabilize.step_terms(x, du2, vair, ep, mem, cfg, t, cbn)
    if task == recovery.ID:
        return recovery.step_terms(x, du2, vair, ep, mem, cfg, t, cbn)
    if task == landing.ID:
        return landing.step_terms(x, du2, vair, ep, mem, cfg, t, cbn)
    return forced_landing.step_terms(x, du2, vair, ep, mem, cfg, t, cbn)


@nb.njit(cache=True, error_model="numpy")
def features(task: int, y: np.ndarray, ep: np.ndarray, cfg: np.ndarray, out: np.ndarray) -> None:
    """The task's observation features, physical values (see each unit's ``features``)."""
    if task == stabilize.ID:
        stabilize.features(y, ep, cfg, out)
    elif task == recovery.ID:
        recovery.features(y, ep, cfg, out)
    elif task == landing.ID:
        landing.features(y, ep, cfg, out)
    else:
        forced_landing.features(y, ep, cfg, out)
