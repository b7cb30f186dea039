"""Sweeps over airspeed, control effectiveness, and time responses (nonlinear and linear).

Time responses hold the trim controls plus an input history; the nonlinear model is
integrated with the package's RK4 (:func:`alsr_gym.dynamics.rk4_step`), the linear one
exactly (zero-order hold, matrix exponential of the augmented system), on the same grid.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from ..dynamics import ControlIdx as C
from ..dynamics import StateIdx as S
from ..dynamics import rk4_step
from ..params import AircraftParams
from .linearize import LinearModel, linearize
from .modes import DYNAMIC_STATES, ModalAnalysis, modes
from .trim import TrimResult, trim

_DEG = math.pi / 180.0


@dataclass(frozen=True)
class SweepPoint:
    """Trim, linear model and modes at one airspeed."""

    airspeed: float
    trim: TrimResult
    linear: LinearModel
    modes: ModalAnalysis


def mode_sweep(params: AircraftParams, airspeeds: Sequence[float]) -> list[SweepPoint]:
    """Trim, linearise and name the modes at each airspeed (m/s), warm-starting the trims.

    Raises
    ------
    RuntimeError
        If a trim fails (its message says which equations stay unbalanced).
    """
    out: list[SweepPoint] = []
    warm = None
    for v in airspeeds:
        tr = trim(params, float(v), initial=warm)
        if not tr.success:
            tr = trim(params, float(v))
        tr.raise_if_failed()
        warm = np.array(list(tr.unknowns.values()))
        lin = linearize(tr.x, tr.u, params)
        out.append(SweepPoint(float(v), tr, lin, modes(lin)))
    return out


def control_effectiveness(lin: LinearModel) -> dict[str, float]:
    """Angular acceleration per degree of each control at the operating point, rad/s^2/deg.

    Keys: ``dp/dA1``, ``dp/d(diff elevon)`` (delta_eR = +d, delta_eL = -d),
    ``dq/dB1``, ``dq/d(elevator)`` (both elevons +d), ``dr/drudder``,
    ``dOmega/dtheta0`` (rad/s^2 per deg).
    """
    b = lin.B * _DEG
    return {
        "dp/dA1": float(b[S.P, C.A1]),
        "dp/d(diff elevon)": float(b[S.P, C.ELEVON_R] - b[S.P, C.ELEVON_L]),
        "dq/dB1": float(b[S.Q, C.B1]),
        "dq/d(elevator)": float(b[S.Q, C.ELEVON_L] + b[S.Q, C.ELEVON_R]),
        "dr/drudder": float(b[S.R, C.RUDDER]),
        "dOmega/dtheta0": float(b[S.OMEGA, C.THETA0]),
    }


InputFn = Callable[[float], np.ndarray]


def step_input(control: int, amplitude: float, start: float = 0.5) -> InputFn:
    """Control increment ``amplitude`` (rad or N) on ``control`` from ``start`` s on."""

    def du(t: float) -> np.ndarray:
        d = np.zeros(7)
        if t >= start:
            d[control] = amplitude
        return d

    return du


def pulse_input(control: int, amplitude: float, start: float = 0.5, width: float = 0.5) -> InputFn:
    """Control increment ``amplitude`` on ``control`` for ``width`` s from ``start``."""

    def du(t: float) -> np.ndarray:
        d = np.zeros(7)
        if start <= t < start + width:
            d[control] = amplitude
        return d

    return du


@dataclass(frozen=True)
class Response:
    """Nonlinear and linear time histories on one grid.

    Attributes
    ----------
    t : ndarray, shape (K,)
        s.
    x_nonlinear, x_linear : ndarray, shape (K, 13)
        Full states (the linear one is x0 + dx).
    du : ndarray, shape (K, 7)
        Control increments applied.
    """

    t: np.ndarray
    x_nonlinear: np.ndarray
    x_linear: np.ndarray
    du: np.ndarray


def simulate(
    params: AircraftParams,
    lin: LinearModel,
    du: InputFn,
    duration: float,
    dt: float = 0.01,
    dx0: np.ndarray | None = None,
    substeps: int = 1,
) -> Response:
    """Nonlinear and linear responses from (x0 + dx0, u0 + du(t)).

    Parameters
    ----------
    params : AircraftParams
    lin : LinearModel
        Linear model whose operating point is the starting trim.
    du : callable
        t (s) -> control increment, shape (7,), rad and N; held over each step.
    duration, dt : float
        s.
    dx0 : ndarray, shape (13,), optional
        Initial state perturbation, SI.
    """
    n = round(duration / dt) + 1
    t = np.arange(n) * dt
    dx = np.zeros(13) if dx0 is None else np.asarray(dx0, dtype=float)
    # exact zero-order-hold discretisation of the linear model
    m = np.zeros((20, 20))
    m[:13, :13], m[:13, 13:] = lin.A * dt, lin.B * dt
    e = expm(m)
    ad, bd = e[:13, :13], e[:13, 13:]
    xn = np.empty((n, 13))
    xl = np.empty((n, 13))
    us = np.empty((n, 7))
    x = lin.x0 + dx
    z = dx.copy()
    for k in range(n):
        d = du(float(t[k]))
        us[k] = d
        xn[k], xl[k] = x, lin.x0 + z
        if k + 1 < n:
            x = rk4_step(x, lin.u0 + d, params, dt, substeps)
            z = ad @ z + bd @ d
    return Response(t=t, x_nonlinear=xn, x_linear=xl, du=us)


# amplitude used to scale a mode's eigenvector for its free response, per state
_FREE_AMPLITUDE = {
    S.U: 1.0,
    S.V: 1.0,
    S.W: 1.0,
    S.P: 2 * _DEG,
    S.Q: 2 * _DEG,
    S.R: 2 * _DEG,
    S.PHI: 1 * _DEG,
    S.THETA: 1 * _DEG,
    S.OMEGA: 2.0,
}


def mode_initial_condition(ma: ModalAnalysis, name: str, scale: float = 1.0) -> np.ndarray:
    """State perturbation along the real part of a mode's eigenvector, shape (13,).

    Scaled so that the state with the largest participation moves by ``scale`` times a
    small reference amplitude (1 m/s, 2 deg/s, 1 deg or 2 rad/s of rotor speed).
    """
    mode = ma[name]
    dyn = list(DYNAMIC_STATES)
    lead = int(dyn[int(np.argmax(mode.participation))])
    vec = mode.eigenvector.copy()
    if abs(vec[lead]) < 1e-12:
        lead = int(np.argmax(np.abs(vec)))
    vec = vec / vec[lead]  # real, unit on the leading state
    amplitude = _FREE_AMPLITUDE.get(S(lead), 1.0)
    return np.asarray(scale * amplitude * vec.real)


def collective_response(
    params: AircraftParams, airspeed: float, step_deg: float = 1.0, duration: float = 8.0
) -> Response:
    """Response to a collective step at the trim of ``airspeed`` (m/s)."""
    tr = trim(params, airspeed).raise_if_failed()
    lin = linearize(tr.x, tr.u, params)
    return simulate(params, lin, step_input(C.THETA0, step_deg * _DEG), duration)
