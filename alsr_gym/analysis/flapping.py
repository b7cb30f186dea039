"""How much the quasi-static flapping assumption matters: a first-order flap-lag model.

The model solves the disc tilt (a1s, b1s) algebraically from the state, as the paper
does. A teetering rotor's tip-path plane actually follows that solution with the
regressing-flap time constant tau = 16 / (gamma Omega) (first-order flapping, as in
Heffley's and Tischler's low-order rotor models). This module builds the linear model
with that lag added as two states and compares its modes with the quasi-static ones:

    x' = (A - F G_x) x + (B - F G_u) u + F beta,     beta' = (G_x x + G_u u - beta) / tau

where G_x, G_u are the Jacobians of the quasi-static tilt (from ``diagnostics``) and F
(13 x 2) the response of the state derivatives to a tilt at a fixed state. F comes from
the cyclic by flapping-feathering equivalence: in the closed form A1 moves b1s with unit
slope and nothing else, and B1 moves a1s (and, through lambda', the thrust exactly as a
tilt does), so F = [df/dB1 / (da1s/dB1), df/dA1 / (db1s/dA1)]. (B1 also enters the small
TPP side-force term through the pitch relative to the TPP, where a tilt would enter
with the opposite weight; that term is under 1 % of the side force.) As tau -> 0 the
model reduces to the quasi-static one (tested).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dynamics import ControlIdx as C
from ..dynamics import diagnostics
from ..params import AircraftParams
from .linearize import LinearModel, linearize
from .modes import MODE_NAMES, modes

_EPS = 1e-6


def flap_time_constant(params: AircraftParams, rotor_speed: float) -> float:
    """Regressing-flap time constant 16 / (gamma Omega) of the disc, s."""
    return 16.0 / (params.rotor.lock_number * rotor_speed)


@dataclass(frozen=True)
class FlapLagModel:
    """Linear model with the disc tilt as two lagged states.

    Attributes
    ----------
    A : ndarray, shape (15, 15)
        States: the 13 model states, then a1s and b1s (rad).
    B : ndarray, shape (15, 7)
    tau : float
        Flap time constant, s.
    quasi_static : LinearModel
        The model without the lag at the same point.
    """

    A: np.ndarray
    B: np.ndarray
    tau: float
    quasi_static: LinearModel


def _tilt(x: np.ndarray, u: np.ndarray, params: AircraftParams) -> np.ndarray:
    d = diagnostics(x, u, params)
    return np.stack([d["a1s"], d["b1s"]], axis=-1)


def _tilt_jacobian(
    x0: np.ndarray, u0: np.ndarray, params: AircraftParams
) -> tuple[np.ndarray, np.ndarray]:
    z0 = np.concatenate([x0, u0])
    n = z0.size
    h = _EPS * np.maximum(1.0, np.abs(z0))
    z = np.tile(z0, (2 * n, 1))
    z[np.arange(n), np.arange(n)] += h
    z[n + np.arange(n), np.arange(n)] -= h
    t = _tilt(z[:, :13], z[:, 13:], params)
    jac = ((t[:n] - t[n:]) / (2 * h)[:, None]).T  # (2, 20)
    return jac[:, :13], jac[:, 13:]


def flap_lag_linear(
    params: AircraftParams, x0: np.ndarray, u0: np.ndarray, tau: float | None = None
) -> FlapLagModel:
    """The linear model at the operating point (``x0`` (13,), ``u0`` (7,), usually a trim)
    with the flap lag (``tau`` in s, default 16/(gamma Omega))."""
    x0, u0 = np.asarray(x0, dtype=float), np.asarray(u0, dtype=float)
    lin = linearize(x0, u0, params)
    g_x, g_u = _tilt_jacobian(x0, u0, params)
    f_tilt = np.column_stack(
        [lin.B[:, C.B1] / g_u[0, C.B1], lin.B[:, C.A1] / g_u[1, C.A1]]
    )
    if tau is None:
        tau = flap_time_constant(params, float(x0[12]))
    if not tau > 0:
        raise ValueError(f"flap_lag_linear: tau must be > 0, got {tau!r}")
    a = np.zeros((15, 15))
    a[:13, :13] = lin.A - f_tilt @ g_x
    a[:13, 13:] = f_tilt
    a[13:, :13] = g_x / tau
    a[13:, 13:] = -np.eye(2) / tau
    b = np.zeros((15, 7))
    b[:13] = lin.B - f_tilt @ g_u
    b[13:] = g_u / tau
    return FlapLagModel(a, b, float(tau), lin)


def lagged_modes(model: FlapLagModel) -> dict[str, complex]:
    """Each named quasi-static mode's eigenvalue in the lagged model (nearest root)."""
    qs = modes(model.quasi_static)
    roots = np.linalg.eigvals(model.A)
    out = {}
    for name in MODE_NAMES:
        lam = qs[name].eigenvalue
        cand = roots[np.argmin(np.abs(roots - lam))]
        out[name] = complex(cand.real, abs(cand.imag))
    return out
