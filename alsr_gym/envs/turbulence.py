"""Atmospheric disturbances: Dryden turbulence (MIL-F-8785C / MIL-HDBK-1797) and gusts.

Dryden forms (temporal, airspeed V, scale lengths L, intensities sigma):

    Phi_u(w) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u w / V)^2)
    Phi_v(w) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v w / V)^2) / (1 + (L_v w / V)^2)^2
    Phi_w(w) = sigma_w^2 (L_w / (pi V)) (1 + 3 (L_w w / V)^2) / (1 + (L_w w / V)^2)^2

(one-sided in w, rad/s, so that the integral over [0, inf) is sigma^2), realised by the
shaping filters

    H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + L_u s / V)
    H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) L_v s / V) / (1 + L_v s / V)^2

driven by white noise of unit one-sided PSD in the same convention (sigma^2 = int_0^inf
Phi dw, so the noise's autocorrelation is pi delta(tau)), discretised exactly (Van Loan)
at the env step, with the state started from its stationary distribution. Low-altitude model
(h < 1000 ft): L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (ft), sigma_w = 0.1 W_20,
sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4, with W_20 = 15, 30, 45 kt for light,
moderate and severe turbulence. Above 1000 ft this model keeps its 1000 ft values
(the medium/high-altitude exceedance tables are not implemented). The components are in
body axes (u along the flight path) and held frozen in V and h for an episode.

The discrete gust is the 1-cosine shape v(t) = v_m/2 (1 - cos(pi (t - t0) / tau)) for
t0 <= t <= t0 + 2 tau, with tau = d_m / V (MIL-F-8785C, d_m the gust half-length).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from scipy.linalg import expm, solve_discrete_lyapunov

TurbulenceLevel = Literal["none", "light", "moderate", "severe"]
TURBULENCE_LEVELS: tuple[str, ...] = ("none", "light", "moderate", "severe")
W20_KT = {"none": 0.0, "light": 15.0, "moderate": 30.0, "severe": 45.0}
_FT = 0.3048
_KT = 0.514444


def dryden_parameters(level: str, altitude: float) -> tuple[np.ndarray, np.ndarray]:
    """Intensities sigma (u, v, w), m/s, and scale lengths L (u, v, w), m.

    Parameters
    ----------
    level : {"none", "light", "moderate", "severe"}
    altitude : float
        Height above ground, m (clamped to 10-1000 ft).
    """
    if level not in W20_KT:
        raise ValueError(f"unknown turbulence level {level!r}; choose one of {TURBULENCE_LEVELS}")
    h = min(max(altitude / _FT, 10.0), 1000.0)
    k = 0.177 + 0.000823 * h
    lw = h
    luv = h / k**1.2
    sw = 0.1 * W20_KT[level] * _KT
    suv = sw / k**0.4
    return np.array([suv, suv, sw]), np.array([luv, luv, lw]) * _FT


def _filters(
    sigma: np.ndarray, length: np.ndarray, airspeed: float
) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Continuous (A, B, C) of the three shaping filters."""
    out = []
    v = airspeed
    lu = length[0]
    out.append(
        (
            np.array([[-v / lu]]),
            np.array([[sigma[0] * math.sqrt(2 * lu / (math.pi * v)) * v / lu]]),
            np.array([[1.0]]),
        )
    )
    for j in (1, 2):
        lj = length[j]
        tau = lj / v
        g = sigma[j] * math.sqrt(lj / (math.pi * v))
        # (1 + sqrt3 tau s) / (1 + tau s)^2 in controllable canonical form
        a = np.array([[0.0, 1.0], [-1.0 / tau**2, -2.0 / tau]])
        b = np.array([[0.0], [1.0]])
        c = np.array([[g / tau**2, g * math.sqrt(3.0) * tau / tau**2]])
        out.append((a, b, c))
    return out


def discretise(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discrete (Phi, Q_d) of dx = A x dt + B dW for white noise of unit PSD.

    Unit one-sided PSD per rad/s (variance = int_0^inf PSD dw) means an autocorrelation
    pi delta(tau), so Q_d = pi int_0^dt e^{A t} B B^T e^{A^T t} dt (Van Loan's method).
    """
    n = a.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a
    m[:n, n:] = math.pi * b @ b.T
    m[n:, n:] = a.T
    e = expm(m * dt)
    phi = e[n:, n:].T
    q = phi @ e[:n, n:]
    return phi, 0.5 * (q + q.T)


def dryden_discrete(level: str, altitude: float, airspeed: float, dt: float) -> np.ndarray:
    """Packed discrete filter coefficients (21,) for the env core.

    Layout: u: [phi, sqrt(q), c]; v and w: [Phi (4, row-major), chol(Q) (l11, l21, l22),
    C (2)]. All zero for ``level="none"``.
    """
    out = np.zeros(21)
    if level == "none":
        return out
    if not (airspeed > 1.0 and dt > 0):
        raise ValueError("dryden_discrete needs airspeed > 1 m/s and dt > 0")
    sigma, length = dryden_parameters(level, altitude)
    f = _filters(sigma, length, airspeed)
    phi, q = discretise(f[0][0], f[0][1], dt)
    out[0:3] = [phi[0, 0], math.sqrt(q[0, 0]), f[0][2][0, 0]]
    for j, k in ((1, 3), (2, 12)):
        a, b, c = f[j]
        phi, q = discretise(a, b, dt)
        chol = np.linalg.cholesky(q + 1e-300 * np.eye(2))
        out[k : k + 4] = phi.ravel()
        out[k + 4 : k + 7] = [chol[0, 0], chol[1, 0], chol[1, 1]]
        out[k + 7 : k + 9] = c.ravel()
    return out


def stationary_factor(coeffs: np.ndarray) -> np.ndarray:
    """A (5, 5) factor F of the filters' stationary covariance (P = F F^T)."""
    f = np.zeros((5, 5))
    if not np.any(coeffs):
        return f
    phi_u, s_u = coeffs[0], coeffs[1]
    f[0, 0] = s_u / math.sqrt(max(1e-300, 1.0 - phi_u**2))
    for j, k in ((1, 3), (3, 12)):
        phi = coeffs[k : k + 4].reshape(2, 2)
        l11, l21, l22 = coeffs[k + 4 : k + 7]
        chol = np.array([[l11, 0.0], [l21, l22]])
        p = solve_discrete_lyapunov(phi, chol @ chol.T)
        w, v = np.linalg.eigh(0.5 * (p + p.T))
        f[j : j + 2, j : j + 2] = v * np.sqrt(np.maximum(w, 0.0))
    return f


def stationary_state(
    coeffs: np.ndarray, rng: np.random.Generator, factor: np.ndarray | None = None
) -> np.ndarray:
    """Draw the five filter states (u; v1, v2; w1, w2) from their stationary law."""
    f = stationary_factor(coeffs) if factor is None else factor
    return np.asarray(f @ rng.normal(size=5))


def dryden_psd(omega: np.ndarray, level: str, altitude: float, airspeed: float) -> np.ndarray:
    """One-sided Dryden PSDs (3, len(omega)) of u, v, w, (m/s)^2 / (rad/s)."""
    sigma, length = dryden_parameters(level, altitude)
    out = np.empty((3, omega.size))
    x = length[0] * omega / airspeed
    out[0] = sigma[0] ** 2 * 2 * length[0] / (math.pi * airspeed) / (1 + x**2)
    for j in (1, 2):
        x = length[j] * omega / airspeed
        out[j] = sigma[j] ** 2 * length[j] / (math.pi * airspeed) * (1 + 3 * x**2) / (1 + x**2) ** 2
    return out
