"""Bad input gets a clear error; a stopped rotor gets a stall flag, never a NaN."""

from dataclasses import replace

import numpy as np
import pytest

from alsr_gym.dynamics import StateIdx as S
from alsr_gym.dynamics import derivatives, diagnostics, outputs, rk4_step
from alsr_gym.params import AircraftParams, MassParams, RotorParams, alsr_av, preset

from ..conftest import table1_controls, table1_state


@pytest.mark.parametrize(
    ("x_shape", "u_shape"), [((12,), (7,)), ((13,), (6,)), ((4, 13), (3, 7)), ((2, 2, 13), (7,))]
)
def test_wrong_shapes_raise(params: AircraftParams, x_shape, u_shape) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match="shape|rows"):
        derivatives(np.ones(x_shape), np.ones(u_shape), params)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_state_or_control_raises(params: AircraftParams, bad: float) -> None:
    x, u = table1_state(), table1_controls()
    x[S.Q] = bad
    with pytest.raises(ValueError, match=r"x is not finite .*column 4"):
        derivatives(x, u, params)
    u2 = table1_controls()
    u2[3] = bad
    with pytest.raises(ValueError, match="u is not finite"):
        rk4_step(table1_state(), u2, params, 0.02)
    with pytest.raises(ValueError, match="wind is not finite"):
        outputs(table1_state(), table1_controls(), params, [0.0, bad, 0.0])


def test_bad_step_raises(params: AircraftParams) -> None:
    with pytest.raises(ValueError, match="dt"):
        rk4_step(table1_state(), table1_controls(), params, 0.0)
    with pytest.raises(ValueError, match="substeps"):
        rk4_step(table1_state(), table1_controls(), params, 0.02, substeps=0)


@pytest.mark.parametrize("omega", [0.0, -5.0, 1e-300, 4.9])
def test_stopped_rotor_is_stalled_not_nan(params: AircraftParams, omega: float) -> None:
    x = table1_state()
    x[S.OMEGA] = omega
    xd = derivatives(x, table1_controls(), params)
    assert np.all(np.isfinite(xd))
    d = diagnostics(x, table1_controls(), params)
    assert d["stalled"] == 1.0 and d["thrust"] == 0.0
    assert xd[S.OMEGA] == 0.0


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("radius", 0.0, "RotorParams.radius"),
        ("radius", np.nan, "RotorParams.radius"),
        ("lock_number", -1.0, "RotorParams.lock_number"),
        ("direction", 0, "RotorParams.direction"),
        ("shaft_tilt", 1.0, "RotorParams.shaft_tilt"),
    ],
)
def test_invalid_rotor_params_name_the_field(field: str, value: float, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        replace(alsr_av().rotor, **{field: value})


def test_invalid_mass_params() -> None:
    m = alsr_av().mass
    with pytest.raises(ValueError, match="MassParams.mass"):
        replace(m, mass=-3.0)
    with pytest.raises(ValueError, match="triangle"):
        MassParams(mass=300.0, ixx=1.0, iyy=1.0, izz=10.0, ixz=0.0)


def test_invalid_options_and_presets() -> None:
    p = alsr_av()
    with pytest.raises(ValueError, match="inflow"):
        replace(p.options, inflow="fixed")
    with pytest.raises(ValueError, match="unknown preset"):
        preset("nope")
    with pytest.raises(TypeError, match="AircraftParams"):
        derivatives(table1_state(), table1_controls(), p.rotor)  # type: ignore[arg-type]
    assert isinstance(p.rotor, RotorParams)


def test_derived_rotor_values() -> None:
    r = alsr_av().rotor
    assert r.solidity == pytest.approx(2 * 0.262 / (np.pi * 1.55))
    assert r.blade_area == pytest.approx(r.solidity * r.disc_area)
    assert r.blade_flap_inertia() == pytest.approx(
        1.225 * r.lift_slope * r.chord * r.radius**4 / r.lock_number
    )
