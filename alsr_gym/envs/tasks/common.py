"""What every task unit is made of, and the trims and state checks they share.

A task is one module of :mod:`alsr_gym.envs.tasks` that builds a :class:`TaskUnit`: its
constants, reward terms (named where they are computed, in its compiled ``terms``
function), observation features, termination reasons, metrics, initial-state sampler and
documentation rows. The registry (:mod:`.registry`) lists the units; the env core, the
registration, the vector envs, the SB3 VecEnv and the env docstrings read them from there.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...analysis.trim import trim
from ...dynamics import StateIdx as S
from ...params import AircraftParams
from ..layout import MAX_TERMS, N_FEATURES, Reason

Sampler = Callable[[AircraftParams, np.random.Generator], tuple[np.ndarray, np.ndarray, float]]


@dataclass(frozen=True)
class Feature:
    """One task feature of the observation: the physical quantity and its scale."""

    name: str
    unit: str
    scale: float


@dataclass(frozen=True)
class TaskUnit:
    """Everything about one task (see the module docstring).

    The compiled ``terms`` and ``features`` functions live in the task's module and are
    dispatched by :mod:`.registry`; the Python hooks below run at reset and at the end.
    """

    name: str
    task: int
    title: str
    description: str
    terms: Any
    weights: tuple[float, ...]
    reward_doc: str
    max_episode_steps: int
    altitude: float
    speed_range: tuple[float, float]
    features: tuple[Feature, ...]
    reasons: tuple[Reason, ...]
    starting_doc: str
    episode_end_doc: str
    sample: Sampler
    metrics: Callable[[np.ndarray, np.ndarray, int, bool], dict[str, Any]]
    flight_path_angle: float = 0.0
    ground_handled: bool = False
    gusts: bool = True
    reference: Callable[[AircraftParams, np.ndarray, float, bool], np.ndarray] | None = None
    place: Callable[[np.ndarray], np.ndarray] | None = None
    reset_memory: Callable[[np.ndarray, np.ndarray, np.ndarray], None] | None = None
    trim_at: Callable[[AircraftParams, float], tuple[np.ndarray, np.ndarray]] | None = None
    control_limits: tuple[tuple[int, float, float], ...] = ()
    versions: tuple[str, ...] = ("v0", "v1")
    history: tuple[str, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        n = len(self.terms)
        if len(self.weights) != n:
            raise ValueError(f"task {self.name}: {n} reward terms but {len(self.weights)} weights")
        if n > MAX_TERMS:
            raise ValueError(f"task {self.name}: {n} reward terms, at most {MAX_TERMS}")
        if "TERMINAL" not in self.terms.__members__:
            raise ValueError(f"task {self.name}: needs a 'terminal' reward term (crash penalty)")
        if len(self.features) != N_FEATURES:
            raise ValueError(f"task {self.name}: {N_FEATURES} features needed, got "
                             f"{len(self.features)}")

    @property
    def term_names(self) -> tuple[str, ...]:
        """The reward terms' names in index order (``info["reward_terms"]`` keys)."""
        return tuple(t.name.lower() for t in self.terms)

    @property
    def default_weights(self) -> dict[str, float]:
        """The reward terms' default weights by name (what ``reward_weights`` overrides)."""
        return dict(zip(self.term_names, self.weights, strict=True))

    def env_id(self, version: str) -> str:
        return f"ALSR/{self.name}-{version}"

    def trim_point(self, params: AircraftParams, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """The task's trim at ``speed`` (its flight-path angle; or its own, ``trim_at``)."""
        if self.trim_at is not None:
            return self.trim_at(params, speed)
        return trim_point(params, speed, self.flight_path_angle)


@functools.lru_cache(maxsize=16)
def trim_table(params: AircraftParams, gamma: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Trims at every 1 m/s from 30 to 78 m/s: (speeds, x (K, 13), u (K, 7)).

    Raises RuntimeError if a trim fails (a preset that cannot fly its envelope).
    """
    speeds = np.arange(30.0, 78.01, 1.0)
    xs, us = [], []
    warm = None
    for v in speeds:
        tr = trim(params, float(v), gamma, initial=warm)
        if not tr.success:
            tr = trim(params, float(v), gamma)
        tr.raise_if_failed()
        warm = np.array(list(tr.unknowns.values()))
        xs.append(tr.x)
        us.append(tr.u)
    return speeds, np.array(xs), np.array(us)


def trim_point(
    params: AircraftParams, speed: float, gamma: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Trim state and controls at ``speed`` (m/s), interpolated in the 1 m/s table."""
    return interpolate(trim_table(params, gamma), speed)


def interpolate(
    table: tuple[np.ndarray, np.ndarray, np.ndarray], speed: float
) -> tuple[np.ndarray, np.ndarray]:
    """(x, u) at ``speed`` in a trim table (speeds 1 m/s apart, x, u), clipped to its ends."""
    speeds, xs, us = table
    s = float(np.clip(speed, speeds[0], speeds[-1]))
    k = min(int(s - speeds[0]), len(speeds) - 2)
    f = s - speeds[k]
    return (1 - f) * xs[k] + f * xs[k + 1], (1 - f) * us[k] + f * us[k + 1]


# Bounds of an explicit initial state: outside them the env would end the episode at its
# first step (ground contact at 0.6 m, ceiling and range of the envelope, rotor-speed limits)
# or the state is not one of this aircraft (airspeed limit 100 m/s plus the largest steady
# wind, 30 m/s; the Euler kinematics are singular at |theta| = 90 deg).
STATE_MAX_SPEED = 130.0
STATE_MAX_RATE = 2.0 * math.pi
STATE_MAX_RANGE = 8000.0
STATE_MIN_HEIGHT = 0.6
STATE_MAX_HEIGHT = 3000.0


def check_initial_state(
    x: np.ndarray, omega_nominal: float | None = None, where: str = "options['state']"
) -> np.ndarray:
    """Validate an explicit initial state (13,): finite, inside the bounds above."""
    try:
        x = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{where} must be 13 numbers, got {x!r}") from None
    if x.shape != (13,):
        raise ValueError(f"{where} must have shape (13,), got {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{where} must be finite, got {x}")
    vel = x[[S.U, S.V, S.W]]
    if np.max(np.abs(vel)) > STATE_MAX_SPEED or np.linalg.norm(vel) > STATE_MAX_SPEED:
        raise ValueError(f"{where}: body velocity {vel} m/s exceeds {STATE_MAX_SPEED} m/s")
    rates = x[[S.P, S.Q, S.R]]
    if np.max(np.abs(rates)) > STATE_MAX_RATE:
        raise ValueError(f"{where}: body rates {rates} rad/s exceed {STATE_MAX_RATE:.3f} rad/s")
    if abs(x[S.THETA]) >= 0.5 * math.pi:
        raise ValueError(f"{where}: pitch {x[S.THETA]} rad must be within +-pi/2")
    if abs(x[S.PHI]) > 2 * math.pi or abs(x[S.PSI]) > 2 * math.pi:
        raise ValueError(f"{where}: bank and heading must be within +-2 pi rad")
    if abs(x[S.XE]) > STATE_MAX_RANGE or abs(x[S.YE]) > STATE_MAX_RANGE:
        raise ValueError(f"{where}: north/east position beyond {STATE_MAX_RANGE} m")
    h = -x[S.ZE]
    if h <= STATE_MIN_HEIGHT:
        raise ValueError(
            f"{where}: altitude {h} m (z = {x[S.ZE]}) is at or below the ground (the wheels "
            f"touch at {STATE_MIN_HEIGHT} m; z is positive down)"
        )
    if h > STATE_MAX_HEIGHT:
        raise ValueError(f"{where}: altitude {h} m is above the {STATE_MAX_HEIGHT} m ceiling")
    if x[S.OMEGA] <= 0:
        raise ValueError(f"{where}: the rotor speed must be > 0, got {x[S.OMEGA]}")
    if omega_nominal is not None and not (
        0.5 * omega_nominal <= x[S.OMEGA] <= 1.5 * omega_nominal
    ):
        raise ValueError(
            f"{where}: rotor speed {x[S.OMEGA]} rad/s outside the "
            f"{0.5 * omega_nominal:.1f}-{1.5 * omega_nominal:.1f} rad/s the env flies in "
            "(rotor-speed loss and overspeed limits)"
        )
    return x



__all__ = [
    "STATE_MAX_HEIGHT",
    "STATE_MAX_RANGE",
    "STATE_MAX_RATE",
    "STATE_MAX_SPEED",
    "STATE_MIN_HEIGHT",
    "Feature",
    "Sampler",
    "TaskUnit",
    "check_initial_state",
    "interpolate",
    "trim_point",
    "trim_table",
]
