"""The switchable rotor and tail physics, each against an independent truth.

* hub-wind flapping: the isolated rotor is axisymmetric, so turning the in-plane wind by
  an angle (sideslip) must turn the disc tilt by the same angle and leave thrust, torque
  and H unchanged; the body-axis form of the paper's Eq. (1) fails this;
* tail-surface rate terms: strip theory's roll damping of two surface halves at +-y_e,
  L_p = -1/2 rho V S a y_e^2 (cos 2 alpha for the bounded lift law);
* ground effect: Cheeseman & Bennett's hover limit nu_IGE / nu_OGE = 1 - (R / 4z)^2 and
  no effect above four radii;
* teeter stop: on the stop the hub carries the rigid rotor's gyroscopic moment
  N I_beta Omega q and the stiff-rotor damping -(N/2) gamma/8 I_beta Omega p (Padfield);
  below it nothing changes;
* the validity state: the reverse-flow area is mu^2 / 4 of the disc.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from alsr_gym.analysis import trim
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.dynamics import derivatives, diagnostics
from alsr_gym.dynamics.rotor import ground_effect_factor
from alsr_gym.params import ModelOptions, alsr_av


def _with(params, **options):
    return replace(params, options=replace(params.options, **options))


@pytest.fixture(scope="module")
def base():
    return alsr_av()


@pytest.fixture(scope="module")
def trim53(base):
    return trim(base, 53.02).raise_if_failed()


def _sideslip_state(tr, params, beta_h):
    """The trim state with its shaft-plane velocity turned by beta_h (rates zero)."""
    ci, si = math.cos(params.rotor.shaft_tilt), math.sin(params.rotor.shaft_tilt)
    u, w = tr.x[S.U], tr.x[S.W]
    u_s, w_s = u * ci - w * si, u * si + w * ci
    us2, vs2 = u_s * math.cos(beta_h), u_s * math.sin(beta_h)
    x = tr.x.copy()
    x[S.U], x[S.V], x[S.W] = us2 * ci + w_s * si, vs2, -us2 * si + w_s * ci
    return x


@pytest.mark.parametrize("beta_deg", [-30.0, 10.0, 90.0])
def test_hub_wind_flapping_turns_with_the_wind(base, trim53, beta_deg):
    """Disc tilt rotates by the sideslip; thrust, torque, H unchanged (to 1e-10)."""
    p = _with(base, flapping_axes="hub_wind")
    u0 = trim53.u.copy()
    u0[4:] = [u0[4], 0.0, 0.0]  # collective only: cyclic is body-fixed and would not turn
    d0 = diagnostics(trim53.x, u0, p)
    beta = math.radians(beta_deg)
    d1 = diagnostics(_sideslip_state(trim53, p, beta), u0, p)
    a1s = d0["a1s"] * math.cos(beta) + d0["b1s"] * math.sin(beta)
    b1s = -d0["a1s"] * math.sin(beta) + d0["b1s"] * math.cos(beta)
    assert d1["a1s"] == pytest.approx(a1s, abs=1e-10)
    assert d1["b1s"] == pytest.approx(b1s, abs=1e-10)
    for key in ("thrust", "torque", "h_force", "mu"):
        assert d1[key] == pytest.approx(d0[key], rel=1e-10)
    if beta_deg > 0:
        assert d1["b1s"] < d0["b1s"]  # a wind from the right blows the disc to the left


def test_body_axis_flapping_does_not_turn(base, trim53):
    """The paper's body-axis form keeps the disc tilt fixed in a 30 deg sideslip."""
    p = _with(base, flapping_axes="body")
    u0 = trim53.u.copy()
    u0[5:] = 0.0
    d0 = diagnostics(trim53.x, u0, p)
    d1 = diagnostics(_sideslip_state(trim53, p, math.radians(30.0)), u0, p)
    turned = -d0["a1s"] * 0.5 + d0["b1s"] * math.cos(math.radians(30.0))
    assert abs(d1["b1s"] - turned) > 0.01  # rad: the test above can fail


def test_tail_roll_damping_is_strip_theory(base, trim53):
    """The rate terms add L_p = -1/2 rho V S a y_e^2 cos(2 alpha_e) (within 2 %)."""
    on = _with(base, tail_rate_velocity=True)
    off = _with(base, tail_rate_velocity=False)
    eps = 1e-3
    x_hi, x_lo = trim53.x.copy(), trim53.x.copy()
    x_hi[S.P] += eps
    x_lo[S.P] -= eps

    def mx(params, x):
        return diagnostics(x, trim53.u, params)["mx"]

    lp = ((mx(on, x_hi) - mx(on, x_lo)) - (mx(off, x_hi) - mx(off, x_lo))) / (2 * eps)
    t = base.tail
    v = math.hypot(trim53.x[S.U], trim53.x[S.W])
    alpha_e = trim53.alpha + t.hs_incidence  # elevons zero at trim
    expected = -0.5 * 1.225 * v * t.hs_area * t.hs_lift_slope * t.elevon_arm**2
    expected *= math.cos(2 * alpha_e)
    assert lp == pytest.approx(expected, rel=0.02)
    assert lp < 0


def test_ground_effect_hover_limit_and_ceiling(base):
    """Cheeseman-Bennett: hover ratio 1 - (R/4z)^2; skewed wake weaker; none above 4 R."""
    assert ground_effect_factor(1.0, 0.0, 0.05) == pytest.approx(1.0 - 1.0 / 16.0, rel=1e-12)
    assert 1.0 / ground_effect_factor(1.0, 0.0, 0.05) == pytest.approx(1.0667, abs=1e-4)
    assert ground_effect_factor(1.0, 0.3, 0.03) > ground_effect_factor(1.0, 0.0, 0.03)
    p = _with(base, ground_effect=True, inflow="paper")  # fixed C_T: nu alone responds
    x = np.zeros(13)
    x[S.U], x[S.OMEGA] = 0.01, 100.0  # hover (mu ~ 1e-4)
    u = np.zeros(7)
    u[4] = math.radians(6.0)
    hub_up = -p.rotor.hub_z
    r = p.rotor.radius
    x[S.ZE] = -(1.0 * r - hub_up)  # hub one radius above the ground
    ige = diagnostics(x, u, p)
    x_high = x.copy()
    x_high[S.ZE] = -300.0
    oge = diagnostics(x_high, u, p)
    assert ige["height_ratio"] == pytest.approx(1.0, rel=1e-12)
    assert ige["nu"] / oge["nu"] == pytest.approx(1.0 - 1.0 / 16.0, rel=1e-6)
    # above four radii the model is evaluated exactly as out of ground effect
    x_4r = x.copy()
    x_4r[S.ZE] = -(4.05 * r - hub_up)
    np.testing.assert_array_equal(derivatives(x_4r, u, p), derivatives(x_high, u, p))


def test_ground_effect_raises_thrust_in_forward_flight(base, trim53):
    """At the 53 m/s trim flown at 1 m c.g. height, thrust rises but by under 5 %.

    (The wake is skewed almost flat, mu / nu ~ 12, so the effect is small: measured
    +0.03 %.)
    """
    p = _with(base, ground_effect=True)
    x = trim53.x.copy()
    x[S.ZE] = -1.0
    x_high = trim53.x.copy()
    x_high[S.ZE] = -300.0
    d_ige = diagnostics(x, trim53.u, p)
    d_oge = diagnostics(x_high, trim53.u, p)
    assert 1.0 < d_ige["thrust"] / d_oge["thrust"] < 1.05


def _on_stop_state(params):
    """Near hover (mu ~ 0.03), cyclic pushing the disc past its stop."""
    x = np.zeros(13)
    x[S.U], x[S.OMEGA], x[S.ZE] = 10.0, 100.0, -300.0
    u = np.zeros(7)
    u[4], u[6] = math.radians(5.0), -1.5 * params.rotor.teeter_stop  # aft tilt beyond stop
    # lateral cyclic cancelling the inflow-gradient b1s, so the tilt is purely aft
    # (b1s is affine in A1 with unit slope)
    u[5] = -diagnostics(x, u, replace(params, options=replace(params.options, flap_stop=False)))[
        "b1s"
    ]
    return x, u


def test_flap_stop_gives_rigid_rotor_gyroscopic_moment(base):
    """On the stop, dL/dq = N I_beta Omega and dL/dp = -(N/2) gamma/8 I_beta Omega (1 %)."""
    # hub at the c.g., so that body rates do not also change the hub's velocity
    hub_at_cg = replace(base, rotor=replace(base.rotor, hub_x=0.0, hub_z=0.0))
    p = _with(hub_at_cg, flap_stop=True)
    x, u = _on_stop_state(p)
    d = diagnostics(x, u, p)
    assert d["at_stop"] == 1.0
    assert d["teeter"] > p.rotor.teeter_stop
    assert abs(d["b1s"]) < 1e-12
    i_beta = p.rotor.blade_flap_inertia()
    n, om, lock = p.rotor.n_blades, x[S.OMEGA], p.rotor.lock_number
    eps = 1e-4

    def dhub(idx):
        hi, lo = x.copy(), x.copy()
        hi[idx] += eps
        lo[idx] -= eps
        return (diagnostics(hi, u, p)["hub_mx"] - diagnostics(lo, u, p)["hub_mx"]) / (2 * eps)

    # the closed form's rate terms carry 1 / (1 - mu^2/2) (mu ~ 0.065 here); the inflow's
    # coupling to a1s through lambda' adds O(mu) on top (measured -0.5 % in q, 0.0 in p)
    mu2 = d["mu"] ** 2
    assert d["hub_mx"] < 0  # an aft excess rolls the aircraft left (direction +1)
    assert dhub(S.Q) == pytest.approx(n * i_beta * om / (1 - 0.5 * mu2), rel=1e-2)
    assert dhub(S.P) == pytest.approx(-0.5 * n * lock / 8 * i_beta * om / (1 - 0.5 * mu2), rel=1e-2)


def test_flap_stop_changes_nothing_below_the_stop(base, trim53):
    on, off = _with(base, flap_stop=True), _with(base, flap_stop=False)
    np.testing.assert_array_equal(
        derivatives(trim53.x, trim53.u, on), derivatives(trim53.x, trim53.u, off)
    )
    assert diagnostics(trim53.x, trim53.u, on)["at_stop"] == 0.0


@pytest.mark.parametrize("speed", [34.12, 53.02, 75.02])
def test_reverse_flow_fraction_is_mu_squared_over_four(base, speed):
    """The grid's reverse-flow share matches the circle of diameter mu (grid 1/288)."""
    tr = trim(base, speed).raise_if_failed()
    d = diagnostics(tr.x, tr.u, base)
    assert d["reverse_fraction"] == pytest.approx(d["mu"] ** 2 / 4, abs=2.5 / 288)
    assert 0.0 <= d["stalled_fraction"] <= 1.0


def test_new_switches_reject_non_bools():
    with pytest.raises(ValueError, match="ground_effect"):
        ModelOptions(ground_effect="no")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="gyroscopic"):
        ModelOptions(gyroscopic="no")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="flapping_axes"):
        ModelOptions(flapping_axes="wind")  # type: ignore[arg-type]


def test_numbers_must_be_numbers() -> None:
    from alsr_gym.params import MassParams

    with pytest.raises(ValueError, match="MassParams.mass must be a number"):
        MassParams(mass="300", ixx=20.0, iyy=100.0, izz=100.0, ixz=0.0)  # type: ignore[arg-type]
