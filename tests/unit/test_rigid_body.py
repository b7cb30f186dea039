"""Rigid-body equations against closed-form truths: conservation laws and free fall."""

import numpy as np
import pytest

from alsr_gym.dynamics import StateIdx as S
from alsr_gym.dynamics import derivatives, diagnostics, rk4_step
from alsr_gym.params import AircraftParams


def _dcm_nb(phi: float, th: float, psi: float) -> np.ndarray:
    """NED <- body direction cosines (independent of the kernel's own)."""

    def rx(a: float) -> np.ndarray:
        return np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])

    def ry(a: float) -> np.ndarray:
        return np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])

    def rz(a: float) -> np.ndarray:
        return np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])

    return rz(psi) @ ry(th) @ rx(phi)


def _inertia(p: AircraftParams) -> np.ndarray:
    m = p.mass
    return np.array([[m.ixx, 0, -m.ixz], [0, m.iyy, 0], [-m.ixz, 0, m.izz]])


def test_torque_free_body_conserves_momentum_and_energy(aero_off: AircraftParams) -> None:
    """Omega = 0 stalls the rotor and the areas are zero: only gravity acts, at the c.g."""
    x = np.zeros(13)
    x[S.P], x[S.Q], x[S.R] = 0.15, -0.1, 1.0
    x[S.PHI], x[S.THETA], x[S.PSI] = 0.2, -0.1, 0.3
    u = np.zeros(7)
    inertia = _inertia(aero_off)

    def invariants(xx: np.ndarray) -> tuple[np.ndarray, float]:
        w = xx[[S.P, S.Q, S.R]]
        h_body = inertia @ w
        h_ned = _dcm_nb(xx[S.PHI], xx[S.THETA], xx[S.PSI]) @ h_body
        return h_ned, 0.5 * w @ h_body

    h0, e0 = invariants(x)
    for _ in range(6000):  # 60 s at 100 Hz
        x = rk4_step(x, u, aero_off, 0.01)
    h1, e1 = invariants(x)
    assert diagnostics(x, u, aero_off)["stalled"] == 1.0
    np.testing.assert_allclose(h1, h0, rtol=0, atol=1e-6 * np.linalg.norm(h0))
    assert e1 == pytest.approx(e0, rel=1e-7)


def test_free_fall_gives_g(aero_off: AircraftParams) -> None:
    x = np.zeros(13)
    x[S.PHI], x[S.THETA], x[S.PSI] = 0.4, 0.3, -1.0  # any attitude
    u = np.zeros(7)
    t, dt = 3.0, 0.01
    for _ in range(int(t / dt)):
        x = rk4_step(x, u, aero_off, dt)
    g = aero_off.gravity
    assert x[S.ZE] == pytest.approx(0.5 * g * t**2, rel=1e-9)
    assert abs(x[S.XE]) < 1e-9 and abs(x[S.YE]) < 1e-9
    v_ned = _dcm_nb(x[S.PHI], x[S.THETA], x[S.PSI]) @ x[[S.U, S.V, S.W]]
    np.testing.assert_allclose(v_ned, [0, 0, g * t], atol=1e-9)


def test_propeller_thrust_accelerates_at_t_over_m(aero_off: AircraftParams) -> None:
    x = np.zeros(13)
    u = np.zeros(7)
    u[3] = 600.0
    xd = derivatives(x, u, aero_off)
    assert xd[S.U] == pytest.approx(600.0 / aero_off.mass.mass, rel=1e-12)
    # thrust line below the c.g. pitches the nose up
    assert xd[S.Q] == pytest.approx(600.0 * aero_off.propulsion.thrust_z / aero_off.mass.iyy)
