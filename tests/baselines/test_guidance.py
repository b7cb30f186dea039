"""The engine-out guidance's laws against their closed forms: the attitude flare's pitch
ramp, the coordinated turn's bank and heading rate, and the constants' validation."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from alsr_gym.dynamics import StateIdx as S
from baselines.controller import GUIDANCE, LQRController

G = 9.81


@pytest.mark.parametrize(
    "field, value",
    [("flare_rate", -0.1), ("stretch_angle", -0.2), ("turn_rate", 0.0), ("turn_rate", -1.0),
     ("speed_max", math.nan), ("weave_angle", -0.1), ("weave_angle", 2.0),
     ("put_down_pitch", -0.01), ("put_down_height", -1.0), ("put_down_tailwind", -1.0),
     ("rotor_gain", -1.0), ("rotor_span", -1.0), ("rotor_rate", 0.0),
     ("turn_back_rate", -0.1), ("turn_back_error", -0.1), ("turn_back_error", 4.0)],
)
def test_guidance_constants_are_checked(field: str, value: float) -> None:
    with pytest.raises(ValueError, match="LandingGuidance"):
        replace(GUIDANCE["ForcedLanding"], **{field: value})


def _plan_inputs(n: int, psi: np.ndarray, v: float = 36.0, h: float = 300.0,
                 to_go: float = 900.0) -> tuple[np.ndarray, ...]:
    """Wings-level states at airspeed v flying heading psi (rad), and the plan's inputs."""
    x = np.zeros((n, 13))
    x[:, S.U] = v
    x[:, S.ZE] = -h
    x[:, S.PSI] = psi
    x[:, S.OMEGA] = 100.0
    feat = np.zeros((n, 6))
    return x, np.full(n, to_go), np.full(n, h), feat, np.full(n, 11.0)


def test_coordinated_turn_bank_and_rate() -> None:
    """Homing on a mark straight ahead from headings off it: the bank settles (at 10 deg/s)
    on 1.5 times the heading error, capped at the bank of a turn at ``turn_rate``,
    atan(V turn_rate / g), and the heading rate reference is the coordinated turn's,
    g tan(bank) / V."""
    g = replace(GUIDANCE["ForcedLanding"], stretch_floor=1e4, weave_angle=0.0)  # homing
    ctrl = LQRController("ForcedLanding", "none", guidance=g)
    errors = np.array([-0.9, -0.05, 0.0, 0.04, 0.9])  # rad, mark minus heading
    ctrl._resize(len(errors))
    v = 36.0
    x, to_go, h, feat, sink = _plan_inputs(len(errors), -errors, v)
    for _ in range(200):  # 4 s at 50 Hz: every bank reached at 10 deg/s
        ctrl._glide_plan(x, to_go, h, feat, sink)
    most = math.atan(v * g.turn_rate / G)
    want = np.clip(1.5 * errors, -most, most)
    np.testing.assert_allclose(ctrl._bank, want, atol=1e-12)
    np.testing.assert_allclose(ctrl._psi_rate, G * np.tan(want) / v, rtol=1e-12, atol=1e-15)


def test_turn_back_banks_to_its_own_rate_far_off_the_heading() -> None:
    """Off the stretching leg, a heading error beyond ``turn_back_error`` caps the bank at
    a turn at ``turn_back_rate``, atan(V turn_back_rate / g); within it, at ``turn_rate``;
    without the turn back (rate 0) at ``turn_rate`` at every error."""
    base = replace(GUIDANCE["ForcedLanding"], stretch_floor=1e4, weave_angle=0.0)
    assert base.turn_back_rate > base.turn_rate
    errors = np.array([-1.3, -0.95, 0.95, 1.3])  # rad: 74 and 54 deg, either side
    v = 36.0
    for g, far in ((base, base.turn_back_rate), (replace(base, turn_back_rate=0.0),
                                                  base.turn_rate)):
        ctrl = LQRController("ForcedLanding", "none", guidance=g)
        ctrl._resize(len(errors))
        x, to_go, h, feat, sink = _plan_inputs(len(errors), -errors, v)
        for _ in range(300):  # 6 s: every bank reached at 10 deg/s
            ctrl._glide_plan(x, to_go, h, feat, sink)
        beyond = np.abs(errors) > g.turn_back_error
        most = np.where(beyond, math.atan(v * far / G), math.atan(v * g.turn_rate / G))
        np.testing.assert_allclose(ctrl._bank, np.sign(errors) * most, atol=1e-12)


def test_bank_moves_at_ten_degrees_per_second() -> None:
    g = replace(GUIDANCE["ForcedLanding"], stretch_floor=1e4, weave_angle=0.0)
    ctrl = LQRController("ForcedLanding", "none", guidance=g)
    ctrl._resize(1)
    x, to_go, h, feat, sink = _plan_inputs(1, np.array([-1.0]))
    for _ in range(25):  # 0.5 s
        ctrl._glide_plan(x, to_go, h, feat, sink)
    assert ctrl._bank[0] == pytest.approx(5 * math.pi / 180, rel=1e-9)


def test_stretch_turns_away_while_too_high() -> None:
    """From a start too high for the glide at approach speed (ratio below its reach), the
    plan turns onto a leg ``stretch_angle`` off the start's heading, to the side it
    started on; from a start it can just reach, it homes on the mark."""
    g = GUIDANCE["ForcedLanding"]
    for cross, side in ((40.0, -1.0), (-40.0, 1.0)):
        ctrl = LQRController("ForcedLanding", "none", guidance=g)
        ctrl._resize(2)
        x, _, h, feat, sink = _plan_inputs(2, np.zeros(2), h=300.0)
        to_go = np.array([600.0, 1400.0])  # ratios about 1.7 (too high) and 4.4 (short)
        feat[:, 1] = cross
        for _ in range(100):
            ctrl._glide_plan(x, to_go, h, feat, sink)
        assert np.sign(ctrl._bank[0]) == side
        assert ctrl._stretching[0] and not ctrl._stretching[1]
        # the far one homes on the mark: its bank follows the small bearing error
        bearing = math.atan2(cross, 1400.0) - math.atan2(cross, 1400.0)
        assert abs(ctrl._bank[1]) <= 1.5 * abs(bearing) + 1e-12


def test_s_turns_swing_either_side_while_high_off_the_stretch() -> None:
    """Off the stretching leg and too high for the glide at approach speed, the heading
    reference swings weave_angle to one side of the bearing to the mark, then, once the
    heading is there, to the other; a start the glide cannot reach is not weaved."""
    g = replace(GUIDANCE["ForcedLanding"], stretch_floor=1e4, weave_angle=0.3,
                weave_floor=0.0, weave_margin=0.0)
    ctrl = LQRController("ForcedLanding", "none", guidance=g)
    ctrl._resize(2)
    x, _, h, feat, sink = _plan_inputs(2, np.zeros(2), h=300.0)
    to_go = np.array([600.0, 1400.0])  # ratios about 1.7 (too high) and 4.4 (short)
    for _ in range(100):
        ctrl._glide_plan(x, to_go, h, feat, sink)
    side = ctrl._weave_side[0]
    assert np.sign(ctrl._bank[0]) == side and not ctrl._stretching[0]
    assert abs(ctrl._bank[1]) < 1e-12  # on the bearing, not weaving
    x[0, S.PSI] = side * 0.3  # the swing reached: the next one goes the other way
    for _ in range(100):
        ctrl._glide_plan(x, to_go, h, feat, sink)
    assert ctrl._weave_side[0] == -side and np.sign(ctrl._bank[0]) == -side
    assert abs(ctrl._bank[1]) < 1e-12


def test_rotor_lever_moves_the_rotor_speed_reference_beyond_the_glides_reach() -> None:
    """Off the stretching leg, a row too high for the steepest glide has its rotor-speed
    reference raised, a row short of the flattest glide lowered, each at rotor_rate up
    to rotor_span; a row within the reach of the glides it flies (approach_speed to
    speed_max) keeps the nominal rotor speed."""
    g = replace(GUIDANCE["ForcedLanding"], stretch_floor=1e4, weave_angle=0.0)
    assert g.rotor_gain > 0 and g.rotor_span > 0 and g.rotor_collective < 0
    ctrl = LQRController("ForcedLanding", "none", guidance=g)
    ctrl._resize(3)
    x, _, h, feat, sink = _plan_inputs(3, np.zeros(3), h=300.0)
    lo, hi = ctrl._glide_ratio[0], ctrl._glide_ratio[-1]
    # within reach: the ratio of a glide between the approach speed and the fastest
    mid = np.interp(0.5 * (g.approach_speed + g.speed_max), ctrl._glide_speed, ctrl._glide_ratio)
    ratio = np.array([lo - 0.5, hi + 0.5, mid])  # high, short, within reach
    x[:, S.U] = g.approach_speed  # no speed above the approach's to count as height
    to_go = g.aim_short + ratio * (300.0 - g.flare_height)
    steps = 25  # 0.5 s: less than the span at rotor_rate
    for _ in range(steps):
        ctrl._glide_plan(x, to_go, h, feat, sink)
    assert not ctrl._stretching.any()
    ramp = min(g.rotor_rate * ctrl.dt * (steps - 1), g.rotor_span)  # from the second step
    np.testing.assert_allclose(ctrl._omega_off, [ramp, -ramp, 0.0], atol=1e-9)
    for _ in range(int(g.rotor_span / (g.rotor_rate * ctrl.dt)) + 10):
        ctrl._glide_plan(x, to_go, h, feat, sink)
    np.testing.assert_allclose(ctrl._omega_off, [g.rotor_span, -g.rotor_span, 0.0],
                               atol=1e-9)
    # the LQR's rotor-speed reference carries it
    z = np.zeros((3, 16))
    z[:, 0], z[:, 13] = g.approach_speed, 11.0
    feat[:, 0], feat[:, 2] = to_go, 300.0
    omega_ref = ctrl._references(x, z, feat, np.ones(3, dtype=np.bool_))[4]
    np.testing.assert_allclose(omega_ref - ctrl.nominal_omega,
                               [g.rotor_span, -g.rotor_span, 0.0], atol=1e-9)


def test_rotor_lever_rests_on_the_power_off_trims() -> None:
    """The lever's premise, from the trim solver: at the approach's speeds a power-off
    glide held at a higher rotor speed is steeper and needs less collective, by the
    guidance's rotor_collective per rad/s within 15 %."""
    from alsr_gym.analysis.trim import trim
    from alsr_gym.params.presets import alsr_av

    g = GUIDANCE["ForcedLanding"]
    params = alsr_av()
    for speed in (36.0, 40.0, 44.0):
        glides = [trim(params, speed, power_off=True, formulation="paper", rotor_speed=w)
                  for w in (95.0, 100.0, 105.0)]
        assert all(t.success for t in glides)
        ratios = [-1.0 / math.tan(t.flight_path_angle) for t in glides]
        assert ratios[0] > ratios[1] > ratios[2]
        slope = (glides[2].u[4] - glides[0].u[4]) / 10.0
        assert slope == pytest.approx(g.rotor_collective, rel=0.15)


def test_attitude_flare_pitch_ramp() -> None:
    """In the attitude flare the pitch reference starts at the pitch the flare starts
    from and rises at flare_rate until flare_pitch, plus flare_sink_gain times the sink
    above the constant time-to-touchdown profile."""
    g = replace(GUIDANCE["ForcedLanding"], flare_sink_gain=0.04, flare_tau_min=1.0)
    ctrl = LQRController("ForcedLanding", "none", guidance=g)
    n = 1
    ctrl._resize(n)
    theta0 = -0.25
    x, _, _, _, _ = _plan_inputs(n, np.zeros(n), h=g.flare_height - 1.0, to_go=50.0)
    x[:, S.THETA] = theta0
    z = np.zeros((n, 16))
    z[:, 0] = 36.0
    z[:, 13] = 11.0  # sink rate
    feat = np.zeros((n, 6))
    feat[:, 0] = 50.0
    feat[:, 2] = g.flare_height - 1.0
    ok = np.ones(n, dtype=np.bool_)
    refs = []
    for _ in range(150):
        ctrl._references(x, z, feat, ok)
        refs.append(ctrl._pitch_offset[0])
    refs = np.array(refs)
    dt = ctrl.dt
    ramp = np.minimum(theta0 + g.flare_rate * dt * np.arange(150), g.flare_pitch)
    # plus the sink term: 11 m/s against the profile's height / tau, within -10..20 deg
    excess = 11.0 - (g.flare_height - 1.0) / g.flare_tau_min
    d = math.pi / 180
    expect = np.clip(ramp + g.flare_sink_gain * excess, -10 * d, 20 * d)
    assert ctrl._flaring[0]
    np.testing.assert_allclose(refs, expect, atol=1e-12)


def test_put_down_lowers_the_flare_pitch_near_the_mark_only() -> None:
    """The put-down lowers the flare's pitch reference by put_down_pitch in the rows that
    are below put_down_height with the mark less than put_down_distance ahead along the
    heading (or behind, or abeam) and a ground speed less than put_down_tailwind above
    the airspeed, and leaves every other row's as without it."""
    g = GUIDANCE["ForcedLanding"]
    assert g.put_down_pitch > 0 and g.put_down_tailwind > 0
    # (height m, mark north m, mark east m, heading rad, ground speed m/s): lowered?
    rows = [(5.0, 10.0, 0.0, 0.0, 30.0, True), (5.0, 100.0, 0.0, 0.0, 30.0, False),
            (5.0, -20.0, 0.0, 0.0, 30.0, True), (12.0, 10.0, 0.0, 0.0, 30.0, False),
            (5.0, 100.0, 0.0, math.pi / 2, 30.0, True),  # flying east: the mark is abeam
            (5.0, 0.0, 100.0, math.pi / 2, 30.0, False),  # the mark 100 m ahead, east
            (5.0, 10.0, 0.0, 0.0, 30.0 + g.put_down_tailwind + 0.5, False)]  # a tailwind
    n = len(rows)
    refs = {}
    for pitch in (g.put_down_pitch, 0.0):
        ctrl = LQRController("ForcedLanding", "none", guidance=replace(g, put_down_pitch=pitch))
        ctrl._resize(n)
        x, _, _, _, _ = _plan_inputs(n, np.array([r[3] for r in rows]))
        x[:, S.ZE] = [-r[0] for r in rows]
        z = np.zeros((n, 16))
        z[:, 0] = 30.0  # airspeed
        z[:, 13] = 1.0  # sink rate: the flare starts at once (below flare_height)
        z[:, 14] = [r[4] for r in rows]  # ground speed
        feat = np.zeros((n, 6))
        feat[:, 0] = [r[1] for r in rows]
        feat[:, 1] = [r[2] for r in rows]
        feat[:, 2] = [r[0] for r in rows]  # radar height
        ctrl._references(x, z, feat, np.ones(n, dtype=np.bool_))
        assert ctrl._flaring.all()
        refs[pitch] = ctrl._pitch_offset.copy()
    lowered = np.array([r[5] for r in rows])
    np.testing.assert_allclose(refs[g.put_down_pitch] - refs[0.0],
                               np.where(lowered, -g.put_down_pitch, 0.0), atol=1e-15)


def test_recovery_attitude_error_limit_ends_the_limit_cycle(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Two still-air validation upsets that the linear gains turned into a saturated
    roll-pitch limit cycle (out of the envelope within 2 s): recovered with the bank and
    pitch errors saturated, lost without."""
    from alsr_gym.evaluation import evaluate_batch
    from baselines import controller

    def run() -> list[bool]:
        ctrl = LQRController("Recovery", "none")
        res = evaluate_batch(ctrl, "Recovery", ("none",), 94, set_version="v1",
                             split="validation")
        return [res[35]["success"], res[93]["success"]]

    assert run() == [True, True]
    monkeypatch.setattr(controller, "ATTITUDE_ERROR_LIMIT", {})
    assert run() == [False, False]


def test_flare_search_cost_is_zero_only_inside_the_criteria() -> None:
    """The open-loop search's cost: zero for a touchdown inside every criterion (with its
    margin), positive past any one of them, and 20 without a ground contact."""
    from alsr_gym.envs.layout import Reason
    from baselines.flare_search import cost

    d = math.pi / 180
    td = float(Reason.TOUCHDOWN)
    rows = np.array([
        [2.0, 28.0, 10 * d, 2 * d, td, 4.0],  # inside: 0
        [2.6, 28.0, 10 * d, 2 * d, td, 4.0],  # sink
        [2.0, 31.0, 10 * d, 2 * d, td, 4.0],  # ground speed
        [2.0, 28.0, 26 * d, 2 * d, td, 4.0],  # tail
        [2.0, 28.0, -12 * d, 2 * d, td, 4.0],  # nose down
        [2.0, 28.0, 10 * d, 11 * d, td, 4.0],  # bank
        [math.nan, math.nan, 0.0, 0.0, float(Reason.ENVELOPE_EXIT), 2.0],  # no contact
    ])
    c = cost(rows)
    assert c[0] == 0.0
    assert np.all(c[1:6] > 0.0)
    assert c[6] == 20.0
