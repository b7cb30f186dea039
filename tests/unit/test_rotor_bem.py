"""Check ``rotor_closed_form`` against an independent blade-element integration.

The truth here is the plain-numpy blade-element (BEM) model of a teetering rigid rotor in
``alsr_gym.analysis.blade_element``, written from first principles and sharing no algebra
with the closed form, run in its small-angle mode (the closed form's assumptions):

* non-dimensional radius ``r`` in [0, 1], azimuth ``psi`` from over the tail, rotor
  counter-clockwise seen from above (advancing blade at ``psi = 90 deg``);
* shaft-relative pitch ``theta = theta0 - A1 cos psi - B1 sin psi`` and flapping
  ``beta = -a1s cos psi - b1s sin psi``; in the tip-path plane (TPP), by
  flapping/feathering equivalence, ``theta_TPP = theta0 - (A1 - b1s) cos psi
  - (B1 + a1s) sin psi`` and the blade does not flap;
* velocities ``U_T = r + mu sin psi`` and ``U_P = lam' - kappa nu r cos psi`` (+ up),
  ``lam' = lam_s + mu a1s - nu``; small angles, no reverse flow, no tip loss;
* per element ``dL ~ a (theta U_T^2 + U_P U_T)``, ``dD ~ c_d U_T^2`` and the in-plane
  force ``F = dD - dL U_P / U_T``;
* ``C_T/sigma = 1/2 <int dL dr>``, ``C_Q/sigma = 1/2 <int r F dr>``,
  ``C_H/sigma = 1/2 <int F sin psi dr>`` (``<.>`` the azimuth mean);
* ``a1s`` and ``b1s`` from the quasi-static teeter equilibrium: the cos and sin
  harmonics of the hinge moment ``M(psi) ~ int r dL dr`` vanish (zero body rates).

The integrands are polynomials in ``r`` and trigonometric polynomials in ``psi``, so
Gauss-Legendre in ``r`` and a uniform azimuth grid integrate them exactly to rounding;
the flap equations are affine in ``(a1s, b1s)`` and the solver meets them to rounding.
The mean induced inflow ``nu`` is taken from the closed form run in the paper's
fixed-``C_T`` inflow mode, so only the blade-element part is under test.

Tolerances (measured maxima over the cases below are in the comments at each test):

* ``kappa = 0``: C_T/sigma, C_H/sigma, C_Q/sigma, a1s, b1s and lam' agree to 1e-9;
* ``kappa = 1``: C_T/sigma, a1s, b1s and lam' still agree to 1e-9, while C_Q and C_H
  differ because the closed form drops the inflow-gradient terms from them (measured
  up to 0.18 % of cd0/8 in C_Q and 4.0 % in C_H; asserted 1 % of cd0/8 and 6 %), and
  that gap is checked to be exactly the hand-derived neglected term;
* ``a1s_derived=False`` (the paper's printed ``1 + mu^2/2`` denominator) must miss the
  BEM ``a1s`` at ``mu = 0.34`` by far more than the tolerance, so the test can fail.
"""

from __future__ import annotations

import itertools
import math

import pytest

from alsr_gym.analysis.blade_element import Aerofoil, blade_element_rotor
from alsr_gym.dynamics.rotor import rotor_closed_form

A_LIFT = 5.73
SIGMA = 0.108
LOCK = 2.75
CD0 = 0.033
CT_FIXED = 0.013

TIGHT = 1e-9

_MUS = (0.15, 0.22, 0.34, 0.48)
_THETAS_DEG = (4.0, 7.3, 9.0)
_CONTROLS = (  # (lam_s, A1 deg, B1 deg)
    (0.03, 0.0, 0.0),
    (0.04, 1.5, -2.0),
    (0.05, -2.0, 3.0),
)
CASES = [
    (mu, math.radians(th), lam_s, math.radians(a1d), math.radians(b1d))
    for mu, th, (lam_s, a1d, b1d) in itertools.product(_MUS, _THETAS_DEG, _CONTROLS)
]
CASE_IDS = [
    f"mu{c[0]:.2f}-th{math.degrees(c[1]):.1f}-ls{c[2]:.2f}-A{math.degrees(c[3]):.1f}"
    f"-B{math.degrees(c[4]):.1f}"
    for c in CASES
]


def _closed(mu, lam_s, theta0, a1c, b1c, kappa, derived=True, ct_fixed=CT_FIXED):
    out = rotor_closed_form(
        float(mu),
        float(lam_s),
        float(theta0),
        float(a1c),  # A1
        float(b1c),  # B1
        0.0,  # pbar
        0.0,  # qbar
        float(ct_fixed),  # paper inflow mode: nu from this fixed C_T
        A_LIFT,
        SIGMA,
        LOCK,
        CD0,
        0.0,  # cd2: constant profile drag
        1.0,  # direction: counter-clockwise from above
        derived,  # a1s_derived
        float(kappa),  # b1s_factor
        math.nan,  # nu0: cold start
    )
    ct_s, ch_s, cq_s, cy_s, a1s, b1s, nu, lam, _iters, converged = out
    assert converged
    return {
        "ct": ct_s, "ch": ch_s, "cq": cq_s, "cy": cy_s, "a1s": a1s, "b1s": b1s, "nu": nu,
        "lam": lam,
    }


def bem_trim(mu, lam_s, theta0, a1c, b1c, nu, kappa, cd=CD0):
    """The blade-element rotor in the closed form's small-angle mode, inflow held at nu."""
    foil = Aerofoil(A_LIFT, 100.0, cd, 6.0)  # small_angle: the aerofoil's stall is unused
    res = blade_element_rotor(
        mu, lam_s, theta0, a1c, b1c, foil, SIGMA, b1s_factor=kappa, small_angle=True,
        nu=nu, start=(0.0, 0.0, nu),
    )
    assert res.converged
    return {
        "ct": res.ct, "ch": res.ch, "cq": res.cq, "cy": res.cy, "a1s": res.a1s,
        "b1s": res.b1s, "lam": res.lam,
    }


# ------------------------------------------------------------------ BEM sanity


@pytest.mark.parametrize("theta0_deg", [4.0, 9.0])
@pytest.mark.parametrize("lam", [0.03, -0.05])
def test_bem_hover_normalisation(theta0_deg, lam):
    """At mu = 0, C_T/sigma = a/4 (2/3 theta0 + lam) and C_Q/sigma = cd/8 - lam C_T/sigma."""
    th = math.radians(theta0_deg)
    out = bem_trim(0.0, lam, th, 0.0, 0.0, 0.0, 0.0)
    ct_ref = A_LIFT / 4.0 * (2.0 / 3.0 * th + lam)
    assert out["ct"] == pytest.approx(ct_ref, rel=1e-13, abs=1e-15)
    assert out["cq"] == pytest.approx(CD0 / 8.0 - lam * ct_ref, rel=1e-12, abs=1e-15)
    assert abs(out["ch"]) < 1e-15
    assert abs(out["a1s"]) < 1e-14 and abs(out["b1s"]) < 1e-14


@pytest.mark.parametrize("kappa", [0.0, 1.0])
@pytest.mark.parametrize(("mu", "theta0", "lam_s", "a1c", "b1c"), CASES[::3])
def test_bem_energy_balance(mu, theta0, lam_s, a1c, b1c, kappa):
    """C_Q + mu C_H + lam' C_T = cd/8 (1 + 3 mu^2) in the trimmed BEM (any kappa).

    For kappa != 0 the inflow-gradient work is kappa nu times the cos harmonic of the
    hinge moment, which the trim sets to zero (measured rel. error 2e-15).
    """
    nu = _closed(mu, lam_s, theta0, a1c, b1c, kappa)["nu"]
    out = bem_trim(mu, lam_s, theta0, a1c, b1c, nu, kappa)
    lhs = out["cq"] + mu * out["ch"] + out["lam"] * out["ct"]
    assert lhs == pytest.approx(CD0 / 8.0 * (1.0 + 3.0 * mu**2), rel=1e-12)


# ------------------------------------------------------- closed form vs BEM


@pytest.mark.parametrize(("mu", "theta0", "lam_s", "a1c", "b1c"), CASES, ids=CASE_IDS)
def test_closed_form_matches_bem_uniform_inflow(mu, theta0, lam_s, a1c, b1c):
    """kappa = 0: every output agrees to 1e-9 (measured max 8e-17 abs, 2e-14 rel)."""
    cf = _closed(mu, lam_s, theta0, a1c, b1c, 0.0)
    # the fixed-C_T inflow is Glauert's, nu = C_T / (2 sqrt(mu^2 + lam'^2))
    assert cf["nu"] == pytest.approx(
        CT_FIXED / (2.0 * math.sqrt(mu**2 + cf["lam"] ** 2)), rel=1e-10
    )
    ref = bem_trim(mu, lam_s, theta0, a1c, b1c, cf["nu"], 0.0)
    for key in ("ct", "ch", "cq", "a1s", "b1s", "lam"):
        assert cf[key] == pytest.approx(ref[key], rel=TIGHT, abs=TIGHT), key


# With kappa = 1 the closed form keeps only the uniform-inflow parts of C_Q and C_H.
# Measured over CASES: |dC_Q/sigma| <= 7.5e-6 (0.18 % of the profile torque cd0/8),
# |dC_H/sigma| <= 5.0e-5 (4.0 % of C_H/sigma, largest at mu = 0.15 where nu is large).
_CQ_BOUND = 0.01 * CD0 / 8.0  # absolute: C_Q passes through zero in autorotation
_CH_REL_BOUND = 0.06


@pytest.mark.parametrize(("mu", "theta0", "lam_s", "a1c", "b1c"), CASES, ids=CASE_IDS)
def test_closed_form_matches_bem_inflow_gradient(mu, theta0, lam_s, a1c, b1c):
    """kappa = 1: C_T, a1s, b1s, lam' to 1e-9 (measured ~1e-16); C_Q, C_H loosely."""
    cf = _closed(mu, lam_s, theta0, a1c, b1c, 1.0)
    ref = bem_trim(mu, lam_s, theta0, a1c, b1c, cf["nu"], 1.0)
    for key in ("ct", "a1s", "b1s", "lam"):
        assert cf[key] == pytest.approx(ref[key], rel=TIGHT, abs=TIGHT), key
    assert abs(cf["cq"] - ref["cq"]) < _CQ_BOUND
    assert abs(cf["ch"] - ref["ch"]) < _CH_REL_BOUND * abs(ref["ch"])


@pytest.mark.parametrize("kappa", [0.5, 1.0])
@pytest.mark.parametrize(("mu", "theta0", "lam_s", "a1c", "b1c"), CASES[1::4])
def test_inflow_gradient_discrepancy_is_the_neglected_term(mu, theta0, lam_s, a1c, b1c, kappa):
    """The whole C_Q, C_H gap is the kappa nu cross term the closed form omits.

    By hand from the BEM integrals, with theta_1c = kappa nu / (1 + mu^2/2) from the
    cos flap equation and g = kappa nu, the kappa-dependent parts are
    dC_Q/sigma = a g (theta_1c - g) / 16 = -a g^2 mu^2 / (32 (1 + mu^2/2)) and
    dC_H/sigma = a g theta_1c mu / 32 = a g^2 mu / (32 (1 + mu^2/2)); they cancel in
    C_Q + mu C_H, as the energy balance requires. (If the closed form ever gains these
    terms, this test is the one to update.)
    """
    cf = _closed(mu, lam_s, theta0, a1c, b1c, kappa)
    ref = bem_trim(mu, lam_s, theta0, a1c, b1c, cf["nu"], kappa)
    g = kappa * cf["nu"]
    d = A_LIFT * g**2 / (32.0 * (1.0 + 0.5 * mu**2))
    assert ref["cq"] - cf["cq"] == pytest.approx(-d * mu**2, rel=1e-8, abs=1e-15)
    assert ref["ch"] - cf["ch"] == pytest.approx(d * mu, rel=1e-8, abs=1e-15)


def test_printed_denominator_misses_bem():
    """a1s_derived=False (paper's 1 + mu^2/2) must not match the BEM a1s at mu = 0.34."""
    mu, theta0, lam_s = 0.34, math.radians(7.3), 0.04
    cf = _closed(mu, lam_s, theta0, 0.0, 0.0, 0.0, derived=False)
    ref = bem_trim(mu, lam_s, theta0, 0.0, 0.0, cf["nu"], 0.0)
    err = abs(cf["a1s"] - ref["a1s"])  # measured 0.0151 rad, 10.9 % of a1s = 0.138
    assert err > 1e6 * TIGHT
    assert err > 0.05 * abs(ref["a1s"])


@pytest.mark.parametrize("kappa", [0.0, 1.0, 1.4])
@pytest.mark.parametrize(("mu", "theta0", "lam_s", "a1c", "b1c"), CASES, ids=CASE_IDS)
def test_side_force_matches_bem(mu, theta0, lam_s, a1c, b1c, kappa):
    """The TPP side force C_Y/sigma is the BEM's cos-psi in-plane harmonic (to 1e-9).

    Measured: agreement to ~1e-17 absolute; C_Y/sigma is -1e-3 .. -4e-3 at kappa = 1, a
    few per cent of C_T/sigma, and vanishes with the inflow gradient and the TPP-relative
    lateral pitch (kappa = 0 gives b1s = A1, so both are zero).
    """
    cf = _closed(mu, lam_s, theta0, a1c, b1c, kappa)
    ref = bem_trim(mu, lam_s, theta0, a1c, b1c, cf["nu"], kappa)
    assert cf["cy"] == pytest.approx(ref["cy"], rel=TIGHT, abs=TIGHT)
    if kappa == 0.0:
        assert abs(ref["cy"]) < 1e-15
    else:
        assert abs(ref["cy"]) > 1e-4  # large enough that the comparison means something
