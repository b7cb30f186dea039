"""Stability derivatives by component: additivity, removal, closed forms, stated signs."""

from __future__ import annotations

import functools
import math
import re

import numpy as np
import pytest

from alsr_gym.analysis import trim
from alsr_gym.analysis.derivatives import (
    COMPONENT_TITLES,
    COMPONENTS,
    CONTROL_VARIABLES,
    ROWS,
    SIGN_NOTES,
    STATE_VARIABLES,
    TABLE_ENTRIES,
    VARIABLES,
    ComponentDerivatives,
    component_derivatives,
    derivative_unit,
    markdown_tables,
    without,
)
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.dynamics import diagnostics
from alsr_gym.params import AircraftParams, preset

PRESETS = ("alsr_av", "alsr_av_paper")
SPEEDS = (34.0, 53.0, 75.0)


@functools.cache
def _params(name: str) -> AircraftParams:
    return preset(name)


@functools.cache
def _table(name: str, airspeed: float) -> ComponentDerivatives:
    p = _params(name)
    return component_derivatives(p, trim(p, airspeed).raise_if_failed())


def _rho(p: AircraftParams, cd: ComponentDerivatives) -> float:
    return float(diagnostics(cd.x0, cd.u0, p)["rho"])


@pytest.mark.parametrize("name", PRESETS)
@pytest.mark.parametrize("airspeed", SPEEDS)
def test_parts_sum_to_the_total(name: str, airspeed: float) -> None:
    # every part is its own linearisation, so this holds only if the kernel's
    # components are additive (no interaction between them)
    cd = _table(name, airspeed)
    err = np.abs(cd.parts.sum(axis=0) - cd.total)
    assert np.all(err <= 1e-9 * np.maximum(1.0, np.abs(cd.total))), err.max()
    # and the table is not trivially zero: each component contributes something
    for k, comp in enumerate(COMPONENTS):
        assert np.abs(cd.parts[k]).max() > 1e-3, comp


@pytest.mark.parametrize("component", ["tail", "fin", "fuselage"])
def test_a_removed_component_contributes_nothing(component: str) -> None:
    p = without(_params("alsr_av"), component)
    cd = component_derivatives(p, trim(p, 53.0).raise_if_failed())
    k = COMPONENTS.index(component)
    assert np.all(cd.parts[k] == 0.0)
    assert np.all(np.abs(cd.parts.sum(axis=0) - cd.total) <= 1e-9 * np.maximum(1, np.abs(cd.total)))
    # the others still contribute at the new trim
    assert abs(cd.value("Z_w", "rotor")) > 0.1
    full = _table("alsr_av", 53.0)
    assert np.abs(full.parts[k]).max() > 1e-2


def test_the_propeller_at_the_cg_keeps_only_its_force() -> None:
    p = without(_params("alsr_av"), "propeller")
    cd = component_derivatives(p, trim(p, 53.0).raise_if_failed())
    prop = cd.parts[COMPONENTS.index("propeller")]
    x_t = cd.value("X_T", "propeller")
    assert x_t == pytest.approx(1.0 / p.mass.mass, rel=1e-6)
    prop_others = prop.copy()
    prop_others[ROWS.index("X"), VARIABLES.index("T")] = 0.0
    assert np.abs(prop_others).max() < 1e-9


@pytest.mark.parametrize("name", PRESETS)
def test_fin_derivatives_against_strip_theory(name: str) -> None:
    # the fins see (u + q z_v, v + r x_v - p z_v): side force -1/2 rho u S a v_fin at
    # beta = 0 (d(sin a cos a)/da = 1 there), at (x_v, 0, z_v)
    p, cd = _params(name), _table(name, 53.0)
    t, ms = p.tail, p.mass
    y_vfin = -0.5 * _rho(p, cd) * cd.x0[S.U] * t.vs_area * t.vs_lift_slope  # dY/dv_fin, N s/m
    expected = {
        "Y_v": y_vfin / ms.mass,
        "N_v": t.vs_x * y_vfin / ms.izz,
        "L_v": -t.vs_z * y_vfin / ms.ixx,
        "N_r": t.vs_x**2 * y_vfin / ms.izz,
        "L_p": t.vs_z**2 * y_vfin / ms.ixx,
        "N_p": -t.vs_x * t.vs_z * y_vfin / ms.izz,
    }
    for key, value in expected.items():
        assert cd.value(key, "fin") == pytest.approx(value, rel=1e-5), key


@pytest.mark.parametrize("name", PRESETS)
@pytest.mark.parametrize("airspeed", SPEEDS)
def test_tail_pitch_damping_against_the_closed_form(name: str, airspeed: float) -> None:
    # M_q = -1/2 rho V S a x_h^2 / I_yy, with the bounded lift law a sin(ae) cos(ae)
    # giving the slope a cos(2 ae) at the tail's angle ae = alpha + i_HS; drag and the
    # inclined flow are left out of the closed form (hence 2 %)
    p, cd = _params(name), _table(name, airspeed)
    t = p.tail
    assert t.hs_z == 0.0 and not p.options.tail_rate_velocity
    ae = cd.alpha + t.hs_incidence
    slope = t.hs_lift_slope * math.cos(2.0 * ae)
    rho_v_s_a = _rho(p, cd) * cd.airspeed * t.hs_area * slope
    m_q = -0.5 * rho_v_s_a * t.hs_x**2 / p.mass.iyy
    m_w = 0.5 * rho_v_s_a * t.hs_x / p.mass.iyy
    assert cd.value("M_q", "tail") == pytest.approx(m_q, rel=0.02)
    assert cd.value("M_w", "tail") == pytest.approx(m_w, rel=0.02)


@pytest.mark.parametrize("name", PRESETS)
def test_fuselage_and_propeller_closed_forms(name: str) -> None:
    p, cd = _params(name), _table(name, 53.0)
    m, f, v = p.mass.mass, p.airframe.drag_area, cd.airspeed
    u0, w0 = cd.x0[S.U], cd.x0[S.W]
    half_rho_f = 0.5 * _rho(p, cd) * f
    # drag -1/2 rho |V| f (u, v, w) at the c.g.
    assert cd.value("X_u", "fuselage") == pytest.approx(-half_rho_f * (v + u0**2 / v) / m, rel=1e-6)
    assert cd.value("Z_w", "fuselage") == pytest.approx(-half_rho_f * (v + w0**2 / v) / m, rel=1e-6)
    assert cd.value("X_w", "fuselage") == pytest.approx(-half_rho_f * u0 * w0 / v / m, rel=1e-5)
    fus = cd.parts[COMPONENTS.index("fuselage"), ROWS.index("L") : ROWS.index("N") + 1]
    assert np.abs(fus).max() < 1e-8
    # thrust along +x at (x_p, 0, z_p)
    assert cd.value("X_T", "propeller") == pytest.approx(1.0 / m, rel=1e-6)
    assert cd.value("M_T", "propeller") == pytest.approx(
        p.propulsion.thrust_z / p.mass.iyy, rel=1e-6
    )
    prop_states = cd.parts[COMPONENTS.index("propeller"), :, : len(STATE_VARIABLES)]
    assert np.abs(prop_states).max() < 1e-9


@pytest.mark.parametrize("name", PRESETS)
def test_remainder_is_the_rigid_body_kinematics(name: str) -> None:
    # Etkin's force equations in straight flight (p = q = r = v = 0): X_q = -w0,
    # Z_q = u0, Y_p = w0, Y_r = -u0; nothing else of the state derivatives
    cd = _table(name, 53.0)
    u0, w0 = cd.x0[S.U], cd.x0[S.W]
    expected = np.zeros((len(ROWS), len(VARIABLES)))
    for key, value in (("X_q", -w0), ("Z_q", u0), ("Y_p", w0), ("Y_r", -u0)):
        i, j = ROWS.index(key[0]), VARIABLES.index(key[2:])
        expected[i, j] = value
    rem = cd.parts[COMPONENTS.index("remainder")]
    assert np.allclose(rem, expected, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("name", PRESETS)
@pytest.mark.parametrize("airspeed", SPEEDS)
def test_rotor_moments_are_hub_arm_times_rotor_forces(name: str, airspeed: float) -> None:
    # the teetering rotor (flap stop off) transmits no hub moment: its moment is
    # r_hub x F, so the moment rows follow from its force rows; this also checks the
    # undoing of A's inertia coupling (I_xz != 0 in both presets)
    p, cd = _params(name), _table(name, airspeed)
    assert not p.options.flap_stop and not p.options.gyroscopic and p.mass.ixz != 0.0
    rot = cd.parts[COMPONENTS.index("rotor")]
    m, ms = p.mass.mass, p.mass
    hx, hz = p.rotor.hub_x, p.rotor.hub_z
    fx, fy, fz = (m * rot[ROWS.index(r)] for r in "XYZ")
    for row, arm, inertia in (
        ("L", -hz * fy, ms.ixx),
        ("M", hz * fx - hx * fz, ms.iyy),
        ("N", hx * fy, ms.izz),
    ):
        got = rot[ROWS.index(row)]
        assert np.allclose(got, arm / inertia, rtol=1e-6, atol=1e-7), row


def _markdown_signs(text: str) -> dict[tuple[str, str], float]:
    """Parse a to_markdown table back into {(derivative, component): value}."""
    titles = {title: comp for comp, title in COMPONENT_TITLES.items()}
    titles["total"] = "total"
    rows = [ln for ln in text.splitlines() if ln.startswith("|")]
    head = [c.strip() for c in rows[0].strip("|").split("|")]
    out = {}
    for ln in rows[2:]:
        cells = [c.strip() for c in ln.strip("|").split("|")]
        for title, cell in zip(head[1:-1], cells[1:-1], strict=True):
            out[(cells[0], titles[title])] = float(cell)
    return out


@pytest.mark.parametrize("name", PRESETS)
def test_the_53_table_has_the_signs_the_notes_state(name: str) -> None:
    cd = _table(name, 53.0)
    printed = _markdown_signs(cd.to_markdown())
    stated = 0
    for key, note in SIGN_NOTES.items():
        assert key in TABLE_ENTRIES, key
        for comp, sign in note.signs.items():
            assert sign in (-1, 1)
            value = printed[(key, comp)]
            assert value * sign > 0, (
                f"{name} 53 m/s: {key} {comp} = {value:+g}, note says {sign:+d}"
            )
            stated += 1
    assert stated > 50


@pytest.mark.parametrize("name", PRESETS)
@pytest.mark.parametrize("airspeed", [34.0, 75.0])
def test_the_notes_hold_across_the_speed_range(name: str, airspeed: float) -> None:
    cd = _table(name, airspeed)
    for key, note in SIGN_NOTES.items():
        for comp, sign in note.signs.items():
            value = cd.value(key, comp)
            assert value * sign > 0, f"{name} {airspeed} m/s: {key} {comp} = {value:+g}"


def test_markdown_lists_every_entry_with_its_unit() -> None:
    text = _table("alsr_av", 53.0).to_markdown()
    assert text.startswith("V = 53 m/s")
    for key in TABLE_ENTRIES:
        assert re.search(rf"^\| {key} \|.*\| {re.escape(derivative_unit(key))} \|$", text, re.M)
    assert derivative_unit("M_q") == "1/s"
    assert derivative_unit("L_v") == "1/(m s)"
    assert derivative_unit("X_T") == "1/kg"
    assert len(CONTROL_VARIABLES) + len(STATE_VARIABLES) == len(VARIABLES)
    both = markdown_tables([_table("alsr_av", 34.0), _table("alsr_av", 53.0)])
    assert both.count("| derivative |") == 2 and "V = 34 m/s" in both
    assert all(f"- **{key}**: " in both for key in SIGN_NOTES)


def test_bad_inputs_are_refused() -> None:
    av, paper = _params("alsr_av"), _params("alsr_av_paper")
    tr = trim(av, 53.0)
    with pytest.raises(ValueError, match="not an equilibrium"):
        component_derivatives(paper, tr)
    with pytest.raises(ValueError, match="successful trim"):
        component_derivatives(av, trim(av, 53.0, tol=0.0))
    cd = _table("alsr_av", 53.0)
    with pytest.raises(KeyError, match="unknown derivative"):
        cd.value("M_x")
    with pytest.raises(KeyError, match="unknown component"):
        cd.value("M_q", "wing")
    with pytest.raises(ValueError, match="unknown component"):
        without(av, "wing")
