"""The first-order flap-lag model against its quasi-static limit and the flap equation."""

from __future__ import annotations

import numpy as np
import pytest

from alsr_gym.analysis import modes, trim
from alsr_gym.analysis.flapping import flap_lag_linear, flap_time_constant, lagged_modes
from alsr_gym.params import AircraftParams


@pytest.fixture(scope="module")
def trim53(params: AircraftParams):  # type: ignore[no-untyped-def]
    return trim(params, 53.02).raise_if_failed()


def test_vanishing_lag_is_the_quasi_static_model(params: AircraftParams, trim53) -> None:  # type: ignore[no-untyped-def]
    """As tau -> 0 every named mode returns to its quasi-static eigenvalue (to 1e-3)."""
    lag = flap_lag_linear(params, trim53.x, trim53.u, tau=1e-6)
    qs = modes(lag.quasi_static)
    for name, lam in lagged_modes(lag).items():
        assert abs(lam - qs[name].eigenvalue) < 1e-3, name


def test_two_flap_roots_near_minus_one_over_tau(params: AircraftParams, trim53) -> None:  # type: ignore[no-untyped-def]
    """The added roots are the disc's: real parts within a factor 2 of -1/tau."""
    lag = flap_lag_linear(params, trim53.x, trim53.u)
    assert lag.tau == pytest.approx(flap_time_constant(params, 100.0))
    assert lag.tau == pytest.approx(16.0 / (params.rotor.lock_number * 100.0))
    roots = np.linalg.eigvals(lag.A)
    fast = roots[np.argsort(roots.real)[:2]]
    assert np.all(fast.real < -0.5 / lag.tau) and np.all(fast.real > -2.0 / lag.tau)


def test_steady_state_gain_is_unchanged(params: AircraftParams, trim53) -> None:  # type: ignore[no-untyped-def]
    """At equilibrium the lagged tilt equals the quasi-static one, so the static response
    of the state derivatives to a control equals the quasi-static B (exactly)."""
    lag = flap_lag_linear(params, trim53.x, trim53.u)
    a, b = lag.A, lag.B
    # eliminate the two flap states at steady state: beta = -(A_bb^-1)(A_bx x + B_b u)
    a_xx, a_xb, a_bx, a_bb = a[:13, :13], a[:13, 13:], a[13:, :13], a[13:, 13:]
    a_red = a_xx - a_xb @ np.linalg.solve(a_bb, a_bx)
    b_red = b[:13] - a_xb @ np.linalg.solve(a_bb, b[13:])
    np.testing.assert_allclose(a_red, lag.quasi_static.A, atol=1e-9)
    np.testing.assert_allclose(b_red, lag.quasi_static.B, atol=1e-9)


def test_tau_must_be_positive(params: AircraftParams, trim53) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match="tau"):
        flap_lag_linear(params, trim53.x, trim53.u, tau=0.0)
