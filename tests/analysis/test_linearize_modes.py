"""Linearisation by two methods and on a known system; modes on known systems."""

import math

import numpy as np
import pytest

from alsr_gym.analysis import LinearModel, characteristics, linearize, modes, trim
from alsr_gym.analysis.linearize import numerical_jacobians
from alsr_gym.analysis.modes import second_order_modes
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.params import AircraftParams


@pytest.fixture(scope="module")
def lin53(params: AircraftParams) -> LinearModel:
    tr = trim(params, 53.02)
    return linearize(tr.x, tr.u, params)


def test_central_agrees_with_other_step_and_forward(
    params: AircraftParams, lin53: LinearModel
) -> None:
    other = linearize(lin53.x0, lin53.u0, params, step=1e-4)
    fwd = linearize(lin53.x0, lin53.u0, params, step=1e-7, scheme="forward")
    scale_a = np.abs(lin53.A).max()
    assert np.abs(other.A - lin53.A).max() < 1e-6 * scale_a
    assert np.abs(fwd.A - lin53.A).max() < 1e-4 * scale_a
    assert np.abs(other.B - lin53.B).max() < 1e-6 * np.abs(lin53.B).max()


def test_jacobians_of_a_known_linear_system() -> None:
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(5, 5)), rng.normal(size=(5, 2))

    def f(xs: np.ndarray, us: np.ndarray) -> np.ndarray:
        # linear plus a quadratic term whose derivative vanishes at the origin
        return xs @ a.T + us @ b.T + 0.3 * xs**2

    ja, jb = numerical_jacobians(f, np.zeros(5), np.zeros(2), 1e-6, "central")
    np.testing.assert_allclose(ja, a, atol=1e-9)
    np.testing.assert_allclose(jb, b, atol=1e-9)


def test_linear_model_labels_and_kinematic_rows(lin53: LinearModel) -> None:
    assert lin53.A.shape == (13, 13) and lin53.B.shape == (13, 7)
    assert lin53.C.shape == (13, 13) and lin53.D.shape == (13, 7)
    assert lin53.state_names[S.OMEGA] == "Omega" and lin53.input_names[-1] == "B1"
    # heading and position never feed back into the dynamics: zero columns there
    dyn = [S.U, S.V, S.W, S.P, S.Q, S.R, S.PHI, S.THETA, S.OMEGA]
    for s in (S.XE, S.YE, S.ZE, S.PSI):
        assert np.abs(lin53.A[dyn, s]).max() < 1e-9
    # d(x_e)/dt = u cos(theta) + w sin(theta) at wings level
    th = lin53.x0[S.THETA]
    assert lin53.A[S.XE, S.U] == pytest.approx(math.cos(th), abs=1e-8)
    # outputs: altitude = -z_e, no feed-through
    assert lin53.C[11, S.ZE] == pytest.approx(-1.0)
    assert np.abs(lin53.D).max() < 1e-9


def test_to_control(lin53: LinearModel) -> None:
    sys = lin53.to_control()
    assert sys.nstates == 13 and sys.ninputs == 7
    np.testing.assert_allclose(sorted(np.abs(sys.poles())), sorted(np.abs(lin53.eigenvalues())))


@pytest.mark.parametrize(("zeta", "wn"), [(0.244, 7.04), (-0.0573, 0.315), (0.7, 2.0)])
def test_characteristics_of_a_second_order_system(zeta: float, wn: float) -> None:
    a = np.array([[0.0, 1.0], [-(wn**2), -2 * zeta * wn]])
    ((lam, z, w),) = second_order_modes(a)
    assert z == pytest.approx(zeta, rel=1e-10) and w == pytest.approx(wn, rel=1e-10)
    _z2, _w2, period, t_half, cycles = characteristics(lam)
    wd = wn * math.sqrt(1 - zeta**2)
    assert period == pytest.approx(2 * math.pi / wd)
    assert t_half == pytest.approx(math.log(2) / abs(zeta * wn))
    assert cycles == pytest.approx(t_half / period)


def _oscillator(a: np.ndarray, i: int, j: int, zeta: float, wn: float) -> None:
    a[i, j] = 1.0
    a[j, i] = -(wn**2)
    a[j, j] = -2 * zeta * wn


def test_modes_names_a_hand_built_aircraft() -> None:
    """Each mode sits on its characteristic states with known zeta, omega_n."""
    a = np.zeros((13, 13))
    _oscillator(a, S.U, S.THETA, -0.05, 0.3)  # phugoid
    _oscillator(a, S.W, S.Q, 0.25, 7.0)  # short period
    _oscillator(a, S.V, S.R, 0.11, 7.5)  # Dutch roll
    a[S.P, S.P], a[S.PHI, S.PHI], a[S.OMEGA, S.OMEGA] = -4.5, 0.005, -0.55
    a[S.PHI, S.P] = 1.0  # roll feeds bank: couples, as in an aircraft
    lin = LinearModel(
        A=a,
        B=np.zeros((13, 7)),
        C=np.eye(13),
        D=np.zeros((13, 7)),
        x0=np.zeros(13),
        u0=np.zeros(7),
        y0=np.zeros(13),
    )
    ma = modes(lin)
    assert ma["phugoid"].damping_ratio == pytest.approx(-0.05)
    assert ma["phugoid"].natural_frequency == pytest.approx(0.3)
    assert ma["short_period"].natural_frequency == pytest.approx(7.0)
    assert ma["dutch_roll"].damping_ratio == pytest.approx(0.11)
    assert ma["roll"].eigenvalue == pytest.approx(-4.5)
    assert ma["spiral"].eigenvalue == pytest.approx(0.005)
    assert not ma["spiral"].stable and ma["rotor_speed"].stable
    assert ma["rotor_speed"].eigenvalue == pytest.approx(-0.55)
    np.testing.assert_allclose(ma.zero_roots, 0.0, atol=1e-12)


def test_modes_are_named_the_same_across_the_envelope(params: AircraftParams) -> None:
    for speed in (34.0, 45.0, 53.0, 64.0, 75.0):
        tr = trim(params, speed)
        ma = modes(linearize(tr.x, tr.u, params))
        assert set(ma.modes) == {
            "phugoid",
            "short_period",
            "spiral",
            "roll",
            "dutch_roll",
            "rotor_speed",
        }
        assert ma["phugoid"].natural_frequency < 1.0 < ma["short_period"].natural_frequency
        assert ma["roll"].eigenvalue.real < -2.0
        assert abs(ma["spiral"].eigenvalue) < 0.1
        assert ma["dutch_roll"].participation[[1, 5]].sum() > 0.2
