"""Task definitions: reward terms and weights, episode lengths, initial conditions.

Each task draws its initial conditions from the env's seeded ``np.random.Generator``
(:func:`sample_initial`); an explicit initial state or a trim speed plus deviations can be
passed through ``reset(options=...)`` instead.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..analysis.trim import trim
from ..dynamics import ControlIdx as C
from ..dynamics import StateIdx as S
from ..params import AircraftParams
from .core import Task

_DEG = math.pi / 180.0


@dataclass(frozen=True)
class TaskSpec:
    """What a task rewards and how long it runs."""

    task: Task
    name: str
    term_names: tuple[str, ...]
    weights: tuple[float, ...]
    max_episode_steps: int
    altitude: float
    speed_range: tuple[float, float]
    flight_path_angle: float = 0.0


TASKS: dict[str, TaskSpec] = {
    "Stabilize": TaskSpec(
        Task.STABILIZE,
        "Stabilize",
        ("alive", "speed", "altitude", "attitude", "rates", "rotor_speed", "terminal", "effort"),
        (0.2, 0.2, 0.2, 0.2, 0.1, 0.1, 50.0, 0.05),
        1500,
        300.0,
        (34.0, 75.0),
    ),
    "Recovery": TaskSpec(
        Task.RECOVERY,
        "Recovery",
        ("alive", "sink_rate", "attitude", "rates", "rotor_band", "speed", "terminal", "effort"),
        (0.1, 0.3, 0.2, 0.1, 0.3, 0.1, 50.0, 0.05),
        1000,
        500.0,
        (30.0, 70.0),
    ),
    "Landing": TaskSpec(
        Task.LANDING,
        "Landing",
        (
            "alive",
            "progress",
            "glide_path",
            "attitude",
            "rotor_band",
            "sink_rate",
            "terminal",
            "effort",
        ),
        (0.0, 1.0, 0.2, 0.2, 0.2, 0.2, 100.0, 0.05),
        3000,
        0.0,
        (40.0, 55.0),
        flight_path_angle=-7.0 * _DEG,
    ),
}

GLIDE_PATH = 7.0 * _DEG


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
    speeds, xs, us = trim_table(params, gamma)
    s = float(np.clip(speed, speeds[0], speeds[-1]))
    k = min(int(s - speeds[0]), len(speeds) - 2)
    f = s - speeds[k]
    return (1 - f) * xs[k] + f * xs[k + 1], (1 - f) * us[k] + f * us[k + 1]


def sample_initial(
    spec: TaskSpec, params: AircraftParams, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, float]:
    """(x0, u_trim, trim speed) of a new episode, drawn from ``rng``."""
    lo, hi = spec.speed_range
    speed = float(rng.uniform(lo, hi))
    if spec.task == Task.STABILIZE:
        x, u = trim_point(params, speed)
        x = x.copy()
        x[S.ZE] = -spec.altitude
        dev = rng.normal(0.0, 1.0, 13) * np.array(
            [1.0, 0.5, 0.5, 2 * _DEG, 2 * _DEG, 2 * _DEG, 0, 0, 0, 3 * _DEG, 1 * _DEG, 0, 2.0]
        )
        return x + dev, u, speed
    if spec.task == Task.RECOVERY:
        x, u = trim_point(params, float(np.clip(speed, 34.0, 75.0)))
        x = np.zeros(13)
        sign = rng.choice([-1.0, 1.0])
        phi = sign * rng.uniform(30.0, 90.0) * _DEG
        theta = rng.uniform(-30.0, 30.0) * _DEG
        beta = rng.uniform(-15.0, 15.0) * _DEG
        alpha = rng.uniform(-5.0, 15.0) * _DEG
        x[S.U] = speed * math.cos(alpha) * math.cos(beta)
        x[S.V] = speed * math.sin(beta)
        x[S.W] = speed * math.sin(alpha) * math.cos(beta)
        x[[S.P, S.Q, S.R]] = rng.uniform(-30.0, 30.0, 3) * _DEG
        x[S.PHI], x[S.THETA] = phi, theta
        x[S.PSI] = rng.uniform(-math.pi, math.pi)
        x[S.ZE] = -spec.altitude
        x[S.OMEGA] = rng.uniform(0.65, 0.85) * params.rotor.nominal_speed
        return x, u, speed
    # landing: on the glide path to the mark at the origin, in a trimmed descent
    x, u = trim_point(params, speed, spec.flight_path_angle)
    x = x.copy()
    dist = rng.uniform(400.0, 700.0)
    x[S.XE] = -dist
    x[S.YE] = rng.uniform(-30.0, 30.0)
    x[S.ZE] = -(math.tan(GLIDE_PATH) * dist + rng.uniform(-10.0, 10.0))
    x[S.PSI] = rng.uniform(-5.0, 5.0) * _DEG
    return x, u, speed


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
    "GLIDE_PATH",
    "TASKS",
    "C",
    "TaskSpec",
    "check_initial_state",
    "sample_initial",
    "trim_point",
    "trim_table",
]
