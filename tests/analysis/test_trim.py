"""Trim: converges from a cold start across the envelope, fails clearly outside it."""

import math

import numpy as np
import pytest

from alsr_gym.analysis import trim
from alsr_gym.dynamics import ControlIdx as C
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.dynamics import derivatives
from alsr_gym.params import AircraftParams

DEG = math.pi / 180


@pytest.mark.parametrize("speed", np.arange(34.0, 75.1, 4.1))
@pytest.mark.parametrize("preset_name", ["params", "paper_params"])
def test_level_trim_converges_across_the_envelope(
    speed: float, preset_name: str, request: pytest.FixtureRequest
) -> None:
    p: AircraftParams = request.getfixturevalue(preset_name)
    tr = trim(p, speed)
    assert tr.success, tr.message
    xd = derivatives(tr.x, tr.u, p)
    assert np.max(np.abs(xd[[S.U, S.V, S.W, S.P, S.Q, S.R, S.OMEGA]])) < 1e-8
    assert tr.x[S.OMEGA] == p.rotor.nominal_speed
    assert tr.u[C.RUDDER] == tr.u[C.ELEVON_L] == tr.u[C.ELEVON_R] == 0.0
    assert math.hypot(tr.x[S.U], tr.x[S.W]) == pytest.approx(speed)
    # level: the velocity in NED has no vertical part
    assert abs(xd[S.ZE]) < 1e-9


@pytest.mark.parametrize("gamma_deg", [-10.0, -6.0, -3.0, 0.0, 2.0, 5.0])
def test_climb_and_descent_trims(params: AircraftParams, gamma_deg: float) -> None:
    tr = trim(params, 53.0, gamma_deg * DEG)
    assert tr.success, tr.message
    xd = derivatives(tr.x, tr.u, params)
    climb_rate = -xd[S.ZE]
    assert climb_rate == pytest.approx(53.0 * math.sin(gamma_deg * DEG), abs=1e-9)


def test_descending_needs_less_thrust(params: AircraftParams) -> None:
    level, descent = trim(params, 53.0), trim(params, 53.0, -5 * DEG)
    assert descent.u[C.THRUST] < level.u[C.THRUST]


@pytest.mark.parametrize("speed", [10.0, 120.0])
def test_trim_outside_the_envelope_fails_clearly(params: AircraftParams, speed: float) -> None:
    tr = trim(params, speed)
    assert not tr.success
    assert "trim failed" in tr.message
    assert ("unbalanced" in tr.message) or ("advance ratio" in tr.message)
    with pytest.raises(RuntimeError, match="trim failed"):
        tr.raise_if_failed()


def test_autorotation_formulation_finds_the_rotor_speed(params: AircraftParams) -> None:
    held = trim(params, 53.0)
    free = trim(params, 53.0, formulation="autorotation", collective=held.u[C.THETA0])
    assert free.success, free.message
    assert free.x[S.OMEGA] == pytest.approx(100.0, abs=1e-4)
    lower = trim(params, 53.0, formulation="autorotation", collective=held.u[C.THETA0] - DEG)
    assert lower.success and lower.x[S.OMEGA] > 100.0  # less collective, faster rotor


def test_nelder_mead_agrees_with_least_squares(params: AircraftParams) -> None:
    ls = trim(params, 53.0)
    nm = trim(params, 53.0, method="nelder-mead", tol=1e-5)
    assert nm.success, nm.message
    tol = np.array([1e-6, 1e-6, 1e-6, 0.05, 1e-4, 1e-4, 1e-4])
    assert np.all(np.abs(nm.u - ls.u) <= tol), nm.u - ls.u


def test_coordinated_turn(params: AircraftParams) -> None:
    rate = 6 * DEG
    tr = trim(params, 53.0, turn_rate=rate)
    assert tr.success, tr.message
    xd = derivatives(tr.x, tr.u, params)
    assert xd[S.PSI] == pytest.approx(rate, rel=1e-9)
    assert tr.x[S.PHI] == pytest.approx(math.atan(53.0 * rate / params.gravity), abs=3 * DEG)


def test_trim_rejects_bad_requests(params: AircraftParams) -> None:
    with pytest.raises(ValueError, match="airspeed"):
        trim(params, -3.0)
    with pytest.raises(ValueError, match="airspeed"):
        trim(params, math.nan)
    with pytest.raises(ValueError, match="collective"):
        trim(params, 53.0, formulation="autorotation")
    with pytest.raises(ValueError, match="formulation"):
        trim(params, 53.0, formulation="hover")  # type: ignore[arg-type]


def test_power_off_glide_matches_the_level_thrust_it_replaces() -> None:
    """A glide replaces the level-flight thrust by the weight's component along the path.

    Energy: in level flight T_prop V balances the drag power; in a power-off glide W V
    sin(-gamma) does. The aerodynamic state differs a little (more upflow in the
    descent), so gamma is close to -asin(T_level / W): measured within 0.6 deg at
    34-75 m/s; asserted 1.5 deg.
    """
    from alsr_gym.params import alsr_av

    p = alsr_av()
    for v in (34.12, 53.02, 75.02):
        level = trim(p, v).raise_if_failed()
        glide = trim(p, v, power_off=True).raise_if_failed()
        assert glide.u[3] == 0.0
        assert "gamma" in glide.unknowns and "T_prop" not in glide.unknowns
        expect = -math.asin(level.u[3] / p.weight)
        assert abs(glide.flight_path_angle - expect) < math.radians(1.5)
        assert glide.flight_path_angle < 0


def test_slow_envelope_edge_names_the_binding_limit() -> None:
    from alsr_gym.analysis.trim import slow_envelope_edge
    from alsr_gym.params import alsr_av

    edge = slow_envelope_edge(alsr_av())
    assert 20.0 < edge.airspeed < 34.0
    assert edge.trim.success and edge.failed_at < edge.airspeed
    assert "nearest their bounds" in edge.limit and "trim failed" in edge.limit


def test_trim_rejects_a_non_params_argument() -> None:
    with pytest.raises(ValueError, match="AircraftParams"):
        trim(None, 53.0)  # type: ignore[arg-type]
