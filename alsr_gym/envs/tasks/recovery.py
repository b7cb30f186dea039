"""ALSR/Recovery: recover from an upset to steady autorotative flight."""

from __future__ import annotations

import math
from typing import Any

import numba as nb
import numpy as np

from ...dynamics import StateIdx as S
from ...params import AircraftParams
from ..flight import b2n, wrap
from ..layout import Cfg, E, M, Reason, terms
from .common import Feature, TaskUnit, trim_point

_DEG = math.pi / 180.0
ID = 1
SPEED_RANGE = (30.0, 70.0)
ALTITUDE = 500.0
STEADY_HOLD = 2.0  # s of steady flight that count as recovered
SPEED_TARGET = 53.0  # m/s, the speed term's centre

T = terms(("alive", "sink_rate", "attitude", "rates", "rotor_band", "speed", "terminal",
           "effort"))
WEIGHTS = (0.1, 0.3, 0.2, 0.1, 0.3, 0.1, 50.0, 0.05)

CALM_TIME = M.TASK + 0  # s of steady flight so far
RECOVER_TIME = M.TASK + 1  # episode time at recovery


@nb.njit(cache=True, error_model="numpy")
def step_terms(
    x: np.ndarray, du2: float, vair: float, ep: np.ndarray, mem: np.ndarray, cfg: np.ndarray,
    t: np.ndarray, cbn: np.ndarray,
) -> tuple[int, bool]:
    """Unweighted reward terms ``t`` and the task's own ending after a step."""
    deg = _DEG
    _, _, vd = b2n(cbn, x[0], x[1], x[2])
    t[T.ALIVE] = 1.0
    t[T.EFFORT] = -du2
    sink = max(0.0, vd)
    t[T.SINK_RATE] = -min(sink / 20.0, 1.0)
    t[T.ATTITUDE] = -min((x[9] / (30.0 * deg)) ** 2 + (wrap(x[10] - 0.03) / (30.0 * deg)) ** 2,
                         1.0)
    t[T.RATES] = -min((x[3] ** 2 + x[4] ** 2 + x[5] ** 2) / (30.0 * deg) ** 2, 1.0)
    lo, hi = cfg[Cfg.OMEGA_LOW], cfg[Cfg.OMEGA_HIGH]
    band = max(0.0, lo - x[12], x[12] - hi) / 20.0
    t[T.ROTOR_BAND] = -min(band, 1.0)
    steady = (
        abs(x[9]) < 5.0 * deg
        and abs(x[3]) < 5.0 * deg
        and abs(x[4]) < 5.0 * deg
        and abs(x[5]) < 5.0 * deg
        and lo <= x[12] <= hi
        and 30.0 <= vair <= 78.0
        and abs(vd) < 5.0
    )
    t[T.SPEED] = -min(((vair - SPEED_TARGET) / 25.0) ** 2, 1.0)
    mem[CALM_TIME] = mem[CALM_TIME] + cfg[Cfg.DT] if steady else 0.0
    if mem[CALM_TIME] >= STEADY_HOLD - 1e-9:
        t[T.TERMINAL] = 1.0
        mem[RECOVER_TIME] = mem[M.TIME]
        return Reason.RECOVERED, True
    return Reason.NONE, False


@nb.njit(cache=True, error_model="numpy")
def features(y: np.ndarray, ep: np.ndarray, cfg: np.ndarray, out: np.ndarray) -> None:
    """The task features (physical values, see :data:`FEATURES`) from the measured y."""
    out[0] = y[11] - ep[E.H0]
    out[1] = y[12] - cfg[Cfg.OMEGA_NOM]
    out[2] = y[0] - SPEED_TARGET
    out[3] = y[13]
    out[4] = y[8]
    out[5] = y[7]


FEATURES = (
    Feature("h - h_0", "m", 100.0),
    Feature("Omega - Omega_nom", "rad/s", 20.0),
    Feature("V - 53 m/s", "m/s", 20.0),
    Feature("sink rate", "m/s", 20.0),
    Feature("phi", "rad", 1.0),
    Feature("theta", "rad", 0.5),
)


def sample(
    params: AircraftParams, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, float]:
    """An upset at 500 m with the rotor slowed to 65-85 % of its nominal speed."""
    speed = float(rng.uniform(*SPEED_RANGE))
    _, u = trim_point(params, float(np.clip(speed, 34.0, 75.0)))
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
    x[S.ZE] = -ALTITUDE
    x[S.OMEGA] = rng.uniform(0.65, 0.85) * params.rotor.nominal_speed
    return x, u, speed


def place(x0: np.ndarray) -> np.ndarray:
    x0[S.ZE] = -ALTITUDE
    return x0


def metrics(mem: np.ndarray, x: np.ndarray, reason: int, success: bool) -> dict[str, Any]:
    return {"time_to_recover": float(mem[RECOVER_TIME]) if success else float("nan")}


UNIT = TaskUnit(
    name="Recovery",
    task=ID,
    title="recover from an upset to steady autorotative flight",
    description=(
        "Starts at 500 m in an upset: bank 30-90 deg, pitch +-30 deg, sideslip +-15 deg, "
        "rates +-30 deg/s, airspeed 30-70 m/s and the rotor at 65-85 % of its nominal speed. "
        "Return to steady autorotative flight (wings level, rates under 5 deg/s, rotor speed "
        "in its 90-110 % band, airspeed 30-78 m/s, sink under 5 m/s, held for 2 s) losing as "
        "little altitude as possible."
    ),
    terms=T,
    weights=WEIGHTS,
    reward_doc=(
        "alive; sink_rate -min(sink/20 m/s, 1); attitude; rates; rotor_band (distance outside "
        "the band over 20 rad/s); speed (about 53 m/s); terminal +1 on recovery, -1 on a "
        "crash; effort."
    ),
    max_episode_steps=1000,
    altitude=ALTITUDE,
    speed_range=SPEED_RANGE,
    features=FEATURES,
    reasons=(Reason.RECOVERED, Reason.GROUND_STRIKE, Reason.ROTOR_SPEED_LOSS,
             Reason.ROTOR_OVERSPEED, Reason.ENVELOPE_EXIT, Reason.DIVERGED),
    starting_doc="As in the description; controls at the trim of the starting airspeed.",
    episode_end_doc=(
        "success: recovered (the episode ends there). Metrics: altitude loss, minimum "
        "rotor speed, time to recover, control effort."
    ),
    sample=sample,
    metrics=metrics,
    place=place,
)
