"""Stability derivatives by component: additivity, removal, closed forms, stated signs."""

from __future__ import annotations

import functools
import math
import re
from dataclasses import replace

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
from alsr_gym.dynamics import ControlIdx as C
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
    # components are additive (no interaction between them); what is left is the
    # central differences' rounding over six linearisations (measured up to 1.5e-9 with
    # the v1 presets; an interaction between components would show at 1e-4 and above)
    cd = _table(name, airspeed)
    err = np.abs(cd.parts.sum(axis=0) - cd.total)
    assert np.all(err <= 5e-9 * np.maximum(1.0, np.abs(cd.total))), err.max()
    # and the table is not trivially zero: each component contributes something
    for k, comp in enumerate(COMPONENTS):
        assert np.abs(cd.parts[k]).max() > 1e-3, comp


@pytest.mark.parametrize("component", ["tail", "fin", "fuselage"])
def test_a_removed_component_contributes_nothing(component: str) -> None:
    """A component of zero size is credited with exactly nothing.

    The sum is held to the same 5e-9 as :func:`test_parts_sum_to_the_total`, not 1e-9:
    with ``tail_rate_velocity`` (v1) the stabiliser halves see +-p y_e, whose lift
    changes cancel in Z_p, and the cancellation leaves the central differences'
    rounding, 7.6e-10 in the tail's and in the fuselage's Z_p, 1.5e-9 of the sum (fin
    removed, 53 m/s; 2.6e-10 with the option off). The fin-removed trim is the full
    one (the fin carries no load in symmetric flight), so this is the full model's
    rounding.
    """
    p = without(_params("alsr_av"), component)
    cd = component_derivatives(p, trim(p, 53.0).raise_if_failed())
    k = COMPONENTS.index(component)
    assert np.all(cd.parts[k] == 0.0)
    assert np.all(np.abs(cd.parts.sum(axis=0) - cd.total) <= 5e-9 * np.maximum(1, np.abs(cd.total)))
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


def _tail_rho_v_s_a(p: AircraftParams, cd: ComponentDerivatives) -> float:
    """rho V S a cos(2 ae): the bounded lift law a sin(ae) cos(ae) has the slope
    a cos(2 ae) at the tail's angle ae = alpha + i_HS - tau_e delta_e (the mean
    elevon, zero at these trims)."""
    t = p.tail
    elev = 0.5 * (cd.u0[C.ELEVON_L] + cd.u0[C.ELEVON_R])
    ae = cd.alpha + t.hs_incidence - t.elevon_effectiveness * elev
    return _rho(p, cd) * cd.airspeed * t.hs_area * t.hs_lift_slope * math.cos(2.0 * ae)


@pytest.mark.parametrize("name", PRESETS)
@pytest.mark.parametrize("airspeed", SPEEDS)
def test_tail_pitch_damping_against_the_closed_form(name: str, airspeed: float) -> None:
    """M_q = -1/2 rho V S a x_h^2 / I_yy and M_w = 1/2 rho V S a x_h / I_yy.

    The v0 test also required ``tail_rate_velocity`` off; v1 turns it on, but its
    p y_e and r y_e velocities are zero at a symmetric trim and do not depend on q or
    w, so the closed form is unchanged: the test's assumption was stale, not the
    closed form. Drag and the inclined flow are left out of it (hence 2 %; measured
    0.12-0.33 % over the six trims). ``hs_z = 0`` keeps q z_h out of the tail's u.
    """
    p, cd = _params(name), _table(name, airspeed)
    t = p.tail
    assert t.hs_z == 0.0
    rho_v_s_a = _tail_rho_v_s_a(p, cd)
    m_q = -0.5 * rho_v_s_a * t.hs_x**2 / p.mass.iyy
    m_w = 0.5 * rho_v_s_a * t.hs_x / p.mass.iyy
    assert cd.value("M_q", "tail") == pytest.approx(m_q, rel=0.02)
    assert cd.value("M_w", "tail") == pytest.approx(m_w, rel=0.02)


@pytest.mark.parametrize("name", PRESETS)
@pytest.mark.parametrize("airspeed", SPEEDS)
def test_tail_roll_damping_against_the_closed_form(name: str, airspeed: float) -> None:
    """L_p of the stabiliser = -1/2 rho V S a y_e^2 cos(2 ae) / I_xx, y_e = elevon_arm.

    With ``tail_rate_velocity`` each half (area S/2 at y = +-y_e) sees the upwash
    p y, its lift change -1/2 rho V (S/2) a cos(2 ae) p y acts at the arm y, and the
    two add. Drag and the inclined flow are left out (2 %; measured 0.12-0.33 %, the
    same residual as M_q's). Without the option (v0) the tail has no L_p at all.
    """
    p, cd = _params(name), _table(name, airspeed)
    assert p.options.tail_rate_velocity and p.tail.hs_z == 0.0
    l_p = -0.5 * _tail_rho_v_s_a(p, cd) * p.tail.elevon_arm**2 / p.mass.ixx
    assert cd.value("L_p", "tail") == pytest.approx(l_p, rel=0.02)
    v0 = _params(f"{name}_v0")
    assert not v0.options.tail_rate_velocity
    assert _table(f"{name}_v0", airspeed).value("L_p", "tail") == 0.0


@pytest.mark.parametrize("name", PRESETS)
def test_hub_wind_flapping_gives_rotor_dihedral(name: str) -> None:
    """The hub-wind flapping blows the disc back away from a sideslip: rotor L_v < 0.

    Against the same preset re-trimmed with body-axes flapping (the paper's Eq. (1),
    which sees no sideslip in the flapping) and, for alsr_av, without the TPP side
    force too: the dihedral is the flapping frame's, not the side force's. Measured
    at 53 m/s: L_v rotor -0.192 (alsr_av) and -0.200 (alsr_av_paper) 1/(m s) against
    -0.035 and -0.039 with body axes, 5x; without the side force alsr_av's is -0.186.
    """
    p = _params(name)
    assert p.options.flapping_axes == "hub_wind"
    for airspeed in SPEEDS:
        assert _table(name, airspeed).value("L_v", "rotor") < 0.0
    hub_wind = _table(name, 53.0).value("L_v", "rotor")
    body = replace(p, options=replace(p.options, flapping_axes="body", rotor_side_force=False))
    l_v_body = component_derivatives(body, trim(body, 53.0).raise_if_failed()).value("L_v", "rotor")
    assert hub_wind < 3.0 * l_v_body < 0.0
    if p.options.rotor_side_force:
        no_sf = replace(p, options=replace(p.options, rotor_side_force=False))
        l_v_no_sf = component_derivatives(no_sf, trim(no_sf, 53.0).raise_if_failed()).value(
            "L_v", "rotor"
        )
        assert l_v_no_sf < 3.0 * l_v_body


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
    """Off its teeter stop the rotor's moment is r_hub x F: moment rows from force rows.

    The v0 test required the flap stop off and I_xz != 0, and both fail for v1 (stop
    on, I_xz = 0); the relation itself still holds to 8e-10. The stop adds a hub
    moment only with the disc on it, and at these trims the disc tilt is 0.003-0.145
    rad against a 0.209 rad stop (the 1e-6 linearisation steps never reach it). The
    hub-wind frame changes how the disc tilts, not where its force acts, and the TPP
    side force acts at the hub too. The undoing of A's inertia coupling, which
    I_xz = 0 no longer exercises, is checked by
    :func:`test_rotor_moments_with_product_of_inertia`.
    """
    p, cd = _params(name), _table(name, airspeed)
    assert p.options.flap_stop and not p.options.gyroscopic
    diag = diagnostics(cd.x0, cd.u0, p)
    assert float(diag["at_stop"]) == 0.0 and float(diag["hub_mx"]) == float(diag["hub_my"]) == 0.0
    assert float(diag["teeter"]) < p.rotor.teeter_stop - 0.05
    _check_rotor_moment_arms(p, cd)


def test_rotor_moments_with_product_of_inertia() -> None:
    """The same relation with I_xz = 5 kg m^2 put back into alsr_av (re-trimmed).

    Both v1 presets have I_xz = 0, so the moment rows there never mix L and N; with
    I_xz != 0 the A rows of p and r do, and only a correct undoing of I^-1 gives
    r_hub x F back.
    """
    p = _params("alsr_av")
    p = replace(p, mass=replace(p.mass, ixz=5.0))
    cd = component_derivatives(p, trim(p, 53.0).raise_if_failed())
    assert float(diagnostics(cd.x0, cd.u0, p)["at_stop"]) == 0.0
    _check_rotor_moment_arms(p, cd)


def _check_rotor_moment_arms(p: AircraftParams, cd: ComponentDerivatives) -> None:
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
    """The printed 53 m/s table of each v1 preset has every sign the notes state.

    The notes were rewritten for v1 (the fin above the c.g., hub-wind flapping, tail
    rate terms, the re-identified hub and Lock number): L_v, L_r, N_p and L_rud of the
    fin, and so the totals, changed sign from v0; the rotor's M_w lost its sign
    (alsr_av_paper's is negative at 53 and 75 m/s), M_T too (the presets' thrust lines
    lie either side of the c.g.), while M_Omega gained one (negative).
    """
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


@pytest.mark.parametrize(
    ("key", "comp"), [("M_w", "rotor"), ("M_T", "total"), ("Q_theta0", "total"), ("Z_u", "tail")]
)
def test_the_notes_without_a_sign_really_have_none(key: str, comp: str) -> None:
    # a note states no sign where the v1 presets or the speeds disagree; these four
    # say so in their text, so both signs must occur over the six trims
    assert comp not in SIGN_NOTES[key].signs
    values = [_table(n, v).value(key, comp) for n in PRESETS for v in SPEEDS]
    assert min(values) < 0.0 < max(values), values


@pytest.mark.parametrize("name", PRESETS)
def test_the_fin_moved_above_the_cg_flips_its_roll_and_cross_terms(name: str) -> None:
    # v1 moved the fin centre from below the c.g. (v0, z_v > 0) to above it: every
    # fin term with one factor z_v (L_v, L_r, N_p, L_rud) changes sign, those with none
    # or two (N_v, N_r, L_p, N_rud) keep theirs
    v0, v1 = _params(f"{name}_v0").tail.vs_z, _params(name).tail.vs_z
    assert v0 > 0.0 > v1
    for key, flips in (
        ("L_v", True), ("L_r", True), ("N_p", True), ("L_rud", True),
        ("N_v", False), ("N_r", False), ("L_p", False), ("N_rud", False),
    ):  # fmt: skip
        for airspeed in SPEEDS:
            old = _table(f"{name}_v0", airspeed).value(key, "fin")
            new = _table(name, airspeed).value(key, "fin")
            assert (old * new < 0.0) == flips, (key, airspeed, old, new)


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
