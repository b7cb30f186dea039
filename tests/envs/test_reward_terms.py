"""Contract: each task's reward terms on hand-built states, against their closed forms.

The compiled ``step_terms`` of each unit is called on a state, episode constants and
memory built by hand, and every term is checked against the formula the env docs give
(``TaskUnit.reward_doc``), written out again here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from alsr_gym.envs.flight import set_dcm
from alsr_gym.envs.layout import MAX_TERMS, Cfg, E, M, Reason
from alsr_gym.envs.tasks import forced_landing, landing, recovery, stabilize

DEG = math.pi / 180.0


def _arrays(dt: float = 0.02, omega_nom: float = 100.0):
    cfg = np.zeros(Cfg.SIZE)
    cfg[Cfg.DT] = dt
    cfg[Cfg.OMEGA_NOM] = omega_nom
    cfg[Cfg.OMEGA_LOW], cfg[Cfg.OMEGA_HIGH] = 0.9 * omega_nom, 1.1 * omega_nom
    return np.zeros(E.SIZE), np.zeros(M.SIZE), cfg, np.zeros(MAX_TERMS)


def _level(speed: float, h: float, omega: float = 100.0) -> np.ndarray:
    x = np.zeros(13)
    x[0], x[8], x[12] = speed, -h, omega
    return x


def _call(mod, x, du2, vair, ep, mem, cfg, t):  # type: ignore[no-untyped-def]
    cbn = np.empty(9)
    set_dcm(x, cbn)
    return mod.step_terms(x, du2, vair, ep, mem, cfg, t, cbn)


def test_stabilize_terms() -> None:
    ep, mem, cfg, t = _arrays()
    ref = _level(50.0, 300.0, 100.0)
    ep[E.X_REF : E.X_REF + 13] = ref
    ep[E.V_REF] = 50.0
    x = ref.copy()
    x[8] = -(300.0 + 8.0)  # 8 m high
    x[10] = 2.0 * DEG  # 2 deg nose up
    x[9] = 1.0 * DEG
    x[4] = 5.0 * DEG  # q
    x[12] = 103.0
    reason, ok = _call(stabilize, x, 0.25, 52.0, ep, mem, cfg, t)
    T = stabilize.T
    assert t[T.ALIVE] == 1.0 and t[T.EFFORT] == -0.25
    assert t[T.SPEED] == pytest.approx(-((2.0 / 5.0) ** 2))
    assert t[T.ALTITUDE] == pytest.approx(-((8.0 / 20.0) ** 2))
    assert t[T.ATTITUDE] == pytest.approx(-((2.0 / 5.0) ** 2 + (1.0 / 5.0) ** 2))
    assert t[T.RATES] == pytest.approx(-((5.0 / 10.0) ** 2))
    assert t[T.ROTOR_SPEED] == pytest.approx(-((3.0 / 10.0) ** 2))
    assert t[T.TERMINAL] == 0.0 and reason == Reason.NONE and not ok
    # every error term saturates at -1
    x[8] = -400.0
    _call(stabilize, x, 0.0, 52.0, ep, mem, cfg, t)
    assert t[T.ALTITUDE] == -1.0
    # success after 5 s inside the bounds (3 m/s, 15 m, 5 deg, 10 deg of heading)
    x = ref.copy()
    for k in range(250):
        reason, ok = _call(stabilize, x, 0.0, 51.0, ep, mem, cfg, t)
        assert ok == (k >= 249)


def test_recovery_terms_and_recovered() -> None:
    ep, mem, cfg, t = _arrays()
    x = _level(60.0, 400.0, 80.0)
    x[9] = 15.0 * DEG
    x[3] = 10.0 * DEG
    reason, ok = _call(recovery, x, 0.1, 60.0, ep, mem, cfg, t)
    T = recovery.T
    assert t[T.ALIVE] == 1.0 and t[T.EFFORT] == -0.1
    assert t[T.SINK_RATE] == 0.0  # level flight
    assert t[T.ATTITUDE] == pytest.approx(-((15 / 30) ** 2 + ((0.0 - 0.03) / (30 * DEG)) ** 2))
    assert t[T.RATES] == pytest.approx(-((10 / 30) ** 2))
    assert t[T.ROTOR_BAND] == pytest.approx(-(90.0 - 80.0) / 20.0)
    assert t[T.SPEED] == pytest.approx(-((60.0 - 53.0) / 25.0) ** 2)
    # descending at 10 m/s: sink term -10/20
    x2 = x.copy()
    x2[9] = 0.0
    x2[2] = 10.0  # body w down with level attitude
    _call(recovery, x2, 0.0, 60.8, ep, mem, cfg, t)
    assert t[T.SINK_RATE] == pytest.approx(-0.5)
    # steady for 2 s: recovered, terminal +1
    steady = _level(55.0, 400.0, 100.0)
    for _ in range(100):
        reason, ok = _call(recovery, steady, 0.0, 55.0, ep, mem, cfg, t)
    assert ok and reason == Reason.RECOVERED and t[T.TERMINAL] == 1.0


@pytest.mark.parametrize("mod", [landing, forced_landing])
def test_landing_progress_attitude_and_graded_touchdown(mod) -> None:  # type: ignore[no-untyped-def]
    ep, mem, cfg, t = _arrays()
    T = mod.T
    x = _level(40.0, 60.0)
    x[6] = -300.0
    mem[mod.PREV_DIST] = 305.0
    reason, ok = _call(mod, x, 0.0, 40.0, ep, mem, cfg, t)
    assert reason == Reason.NONE
    assert t[T.PROGRESS] == pytest.approx(5.0 / 10.0)
    assert mem[mod.PREV_DIST] == pytest.approx(300.0)
    if mod is landing:
        want = (60.0 - math.tan(7 * DEG) * 300.0 - 1.0) / 30.0
        assert t[T.GLIDE_PATH] == pytest.approx(-min(want**2, 1.0))
    else:
        # the energy height (at the 40 m/s reference speed, the height) against a 1:3 path
        # that reaches the ground 100 m short of the mark
        path = (300.0 - 100.0) / 3.0
        want = (60.0 - path) / 50.0
        assert t[T.ENERGY] == pytest.approx(-(want**2))
        # beyond 50 m off the path the term is linear (it continues the parabola's slope),
        # down to -5 at 150 m off
        for height, term in ((path + 100.0, -3.0), (path - 60.0, -1.4), (250.0, -5.0),
                             (400.0, -5.0)):
            x[8] = -height
            mem[mod.PREV_DIST] = 300.0
            _call(mod, x, 0.0, 40.0, ep, mem, cfg, t)
            assert t[T.ENERGY] == pytest.approx(term)
        # speed is energy: 60 m/s at 60 m holds (60^2 - 40^2) / 2g = 102 m more
        x[8] = -60.0
        mem[mod.PREV_DIST] = 300.0
        _call(mod, x, 0.0, 60.0, ep, mem, cfg, t)
        e = (60.0 + (60.0**2 - 40.0**2) / (2 * 9.81) - path) / 50.0
        assert t[T.ENERGY] == pytest.approx(-(2 * e - 1))
        # inside 100 m of the mark the path is the ground
        x[6], x[8] = -50.0, -10.0
        mem[mod.PREV_DIST] = 50.0
        _call(mod, x, 0.0, 40.0, ep, mem, cfg, t)
        assert t[T.ENERGY] == pytest.approx(-((10.0 / 50.0) ** 2))
        x[6] = -300.0
        x[8] = -60.0
    # touchdown 20 m from the mark at 1.5 m/s sink and 20 m/s ground speed: success
    x = _level(20.0, 0.55)
    x[2] = 1.5
    x[6] = -20.0
    reason, ok = _call(mod, x, 0.0, 20.0, ep, mem, cfg, t)
    assert reason == Reason.TOUCHDOWN and ok and t[T.TERMINAL] == 1.0
    # 3 m/s sink (firm), 36 m/s ground speed, 80 m out: a graded touchdown
    x = _level(36.0, 0.55)
    x[2] = 3.0
    x[6] = -80.0
    reason, ok = _call(mod, x, 0.0, 36.0, ep, mem, cfg, t)
    gs = math.hypot(36.0, 0.0)
    want = 0.5 - 0.4 * 3.0 / 3.5 - 0.6 * 0.8 - 0.4 * (gs - 30.0) / 20.0
    assert reason == Reason.TOUCHDOWN and not ok
    assert t[T.TERMINAL] == pytest.approx(want)
    # a bank of 20 deg at contact: rotor strike (the core adds the crash penalty)
    x = _level(20.0, 0.55)
    x[9] = 20.0 * DEG
    reason, ok = _call(mod, x, 0.0, 20.0, ep, mem, cfg, t)
    assert reason == Reason.ROTOR_STRIKE and not ok


def test_forced_landing_sink_term_only_above_the_flare_profile() -> None:
    """Below 30 m the sink may exceed 2.5 m/s by h / 1.5 s; beyond that the term falls
    linearly, -1 at 20 m/s over the profile."""
    ep, mem, cfg, t = _arrays()
    x = _level(40.0, 100.0)
    x[2] = 12.0  # sinking 12 m/s
    _call(forced_landing, x, 0.0, 41.8, ep, mem, cfg, t)
    assert t[forced_landing.T.SINK_RATE] == 0.0  # high up
    x[8] = -20.0
    _call(forced_landing, x, 0.0, 41.8, ep, mem, cfg, t)
    assert t[forced_landing.T.SINK_RATE] == 0.0  # 2.5 + 20 / 1.5 = 15.8 m/s allowed at 20 m
    x[8] = -3.0
    _call(forced_landing, x, 0.0, 41.8, ep, mem, cfg, t)
    assert t[forced_landing.T.SINK_RATE] == pytest.approx(-(12.0 - 4.5) / 20.0)
    x[2] = 40.0
    _call(forced_landing, x, 0.0, 41.8, ep, mem, cfg, t)
    assert t[forced_landing.T.SINK_RATE] == pytest.approx(-1.0)  # capped


def test_reward_weights_replace_the_named_terms_weights_only() -> None:
    """``reward_weights`` changes the reward by the named terms' new weights and nothing
    else: the same seed gives the same observations, endings and other terms, and each
    step's reward is the sum of the weighted terms it reports."""
    import gymnasium as gym

    import alsr_gym  # noqa: F401  (registers the ids)

    plain = gym.make("ALSR/Recovery-v1")
    shaped = gym.make("ALSR/Recovery-v1", reward_weights={"speed": 1.0, "alive": 0.0})
    o1, _ = plain.reset(seed=11)
    o2, _ = shaped.reset(seed=11)
    assert np.array_equal(o1, o2)
    rng = np.random.default_rng(0)
    for _ in range(40):
        a = rng.uniform(-0.3, 0.3, plain.action_space.shape).astype(np.float32)
        s1, s2 = plain.step(a), shaped.step(a)
        assert np.array_equal(s1[0], s2[0]) and s1[2:4] == s2[2:4]
        t1, t2 = s1[4]["reward_terms"], s2[4]["reward_terms"]
        assert t2["speed"] == pytest.approx(t1["speed"] * 10.0, rel=1e-12)  # 0.1 -> 1.0
        assert t2["alive"] == 0.0 and t1["alive"] == pytest.approx(0.1)
        assert {k: v for k, v in t2.items() if k not in ("speed", "alive")} == {
            k: v for k, v in t1.items() if k not in ("speed", "alive")}
        assert s2[1] == pytest.approx(sum(t2.values()), rel=1e-9, abs=1e-12)
        assert s2[1] != pytest.approx(s1[1])  # and the test can fail: the reward moved


@pytest.mark.parametrize(
    ("weights", "match"),
    [({"spd": 1.0}, "unknown reward term"), ({"speed": float("nan")}, "finite"),
     ({"speed": -0.5}, ">= 0"), ({"speed": "1"}, "real number"),
     ([("speed", 1.0)], "dict of reward-term names")],
)
def test_bad_reward_weights_are_refused(weights, match) -> None:  # type: ignore[no-untyped-def]
    import gymnasium as gym

    import alsr_gym  # noqa: F401

    with pytest.raises(ValueError, match=match):
        gym.make("ALSR/Recovery-v1", reward_weights=weights)
