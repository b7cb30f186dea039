"""The blade-element rotor with a real aerofoil: its aerofoil, and its limits.

The small-angle mode is the closed form's truth in tests/unit/test_rotor_bem.py; here the
exact mode is checked against what it must reduce to.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from alsr_gym.analysis.blade_element import Aerofoil, blade_element_rotor
from alsr_gym.dynamics.rotor import rotor_closed_form

A, SIGMA, LOCK, CD = 5.73, 0.108, 3.5, 0.02
FOIL = Aerofoil(A, 1.1, CD, 1.55 / 0.262)
NO_STALL = Aerofoil(A, 100.0, CD, 1.55 / 0.262)


def _closed(mu, lam_s, th0, a1, b1):
    out = rotor_closed_form(mu, lam_s, th0, a1, b1, 0.0, 0.0, math.nan, A, SIGMA, LOCK, CD, 0.0,
                            1.0, True, 1.4, math.nan, True, 1.2, math.inf)
    return dict(zip(("ct", "ch", "cq", "cy", "a1s", "b1s", "nu", "lam"), out[:8], strict=True))


def test_aerofoil_is_continuous_at_stall_and_a_flat_plate_at_90_deg() -> None:
    """Viterna-Corrigan: c_l and c_d continuous at the stall angle; c_l = 0 and
    c_d = c_d,max = 1.11 + 0.018 AR broadside; fore-aft symmetric (alpha + pi)."""
    xs = FOIL.stall_angle
    cl_lo, cd_lo = FOIL.coefficients(np.array([xs - 1e-9]))
    cl_hi, cd_hi = FOIL.coefficients(np.array([xs + 1e-9]))
    assert cl_hi[0] == pytest.approx(cl_lo[0], abs=1e-6)
    assert cd_hi[0] == pytest.approx(cd_lo[0], abs=1e-6)
    cl90, cd90 = FOIL.coefficients(np.array([math.pi / 2 - 1e-9]))
    assert abs(cl90[0]) < 1e-6
    assert cd90[0] == pytest.approx(1.11 + 0.018 * FOIL.aspect_ratio, rel=1e-6)
    alpha = np.linspace(-1.5, 1.5, 31)
    for f, g in zip(FOIL.coefficients(alpha), FOIL.coefficients(alpha + math.pi), strict=True):
        np.testing.assert_allclose(f, g, atol=1e-12)


@pytest.mark.parametrize("mu", [0.15, 0.22, 0.34])
def test_attached_flow_reduces_to_the_closed_form(mu: float) -> None:
    """No stall, exact angles and reverse flow: thrust and tilt within 1 % / 0.1 deg of
    the closed form at mu <= 0.34 (measured -0.12, -0.08, +0.50 % and under 0.03 deg; the
    neglected terms are O(phi^2) and the reverse-flow circle, mu^2 / 4 of the disc)."""
    th0, lam_s, a1, b1 = math.radians(6.0), 0.03, -0.03, 0.0
    cf = _closed(mu, lam_s, th0, a1, b1)
    be = blade_element_rotor(mu, lam_s, th0, a1, b1, NO_STALL, SIGMA, 1.4, 1.2,
                             start=(cf["a1s"], cf["b1s"], cf["nu"]))
    assert be.converged
    assert be.ct == pytest.approx(cf["ct"], rel=1e-2)
    assert abs(be.a1s - cf["a1s"]) < math.radians(0.1)
    assert be.stalled_area == 0.0
    assert be.reverse_area == pytest.approx(mu**2 / 4, abs=2e-3)


def test_retreating_blade_stall_loses_thrust_and_flaps_back() -> None:
    """At a 53 m/s-like state with c_l,max 1.1 the retreating blade stalls: thrust falls
    and the disc flaps back further than the attached-flow answer (the direction of the
    real effect; measured -30 % and +4.7 deg here)."""
    mu, th0, lam_s, a1, b1 = 0.34, math.radians(7.3), 0.04, -0.04, 0.05
    cf = _closed(mu, lam_s, th0, a1, b1)
    be = blade_element_rotor(mu, lam_s, th0, a1, b1, FOIL, SIGMA, 1.4, 1.2,
                             start=(cf["a1s"], cf["b1s"], cf["nu"]))
    assert be.converged
    assert be.stalled_area > 0.2
    assert be.ct < 0.9 * cf["ct"]
    assert be.a1s > cf["a1s"]


def test_compare_rotors_on_the_presets_trims() -> None:
    """The check the envs' rotor is measured with: at the v1 trims the attached-flow
    blade-element thrust is within 5 % of the compiled closed form (measured 0.8, 3.1 %:
    exact angles, reverse flow and the printed a1s denominator), and stall at c_l,max 1.1
    takes more (measured -7 % at 34 m/s, -25 % at 53 m/s)."""
    from alsr_gym.analysis import trim
    from alsr_gym.analysis.rotor_check import compare_rotors
    from alsr_gym.params import alsr_av

    p = alsr_av()
    trims = [trim(p, v).raise_if_failed() for v in (34.12, 53.02)]
    c = compare_rotors(p, np.array([t.x for t in trims]), np.array([t.u for t in trims]))
    assert np.all(c.converged)
    assert np.all(np.abs(c.attached_error) < 0.05)
    assert np.all(c.thrust_error < c.attached_error)
    assert c.thrust_error[1] < -0.1
