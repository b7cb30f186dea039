"""ALSR/ForcedLanding: the engine-out task, checked on hand-built states and against the
power-off glide it is built on."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import alsr_gym
from alsr_gym.analysis.trim import trim
from alsr_gym.dynamics import ControlIdx as C
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.dynamics import derivatives
from alsr_gym.envs.tasks import TASKS, forced_landing
from alsr_gym.params import preset

ID = "ALSR/ForcedLanding-v1"


def test_registered_in_v1_only_and_documented() -> None:
    assert ID in alsr_gym.ENV_IDS and "ALSR/ForcedLanding-v0" not in gym.registry
    with pytest.raises(ValueError, match="has no v0"):
        alsr_gym.env_id("ForcedLanding", "v0")
    doc = gym.make(ID).unwrapped.__doc__
    assert "height above the 1:3 path to the mark" in doc and "energy" in doc


@pytest.mark.parametrize("mode", ["delta", "absolute"])
def test_the_propeller_stays_off_whatever_the_action(mode: str) -> None:
    env = gym.make(ID, action_mode=mode, turbulence="none")
    env.reset(seed=0)
    b = env.unwrapped.batch
    assert b.act[0, C.THRUST] == 0.0
    for _ in range(20):
        env.step(np.ones(7, dtype=np.float32))
        assert b.act[0, C.THRUST] == 0.0


def test_starts_in_a_power_off_glide_within_gliding_range() -> None:
    """The start is the power-off glide trim (balanced: no acceleration), heading for the
    mark, from 2.6-3.4 times its height; the preset's power-off glides span that: 2.5:1 at
    30 m/s to over 3.4:1 at the best glide."""
    p = preset("alsr_av")
    env = gym.make(ID, turbulence="none", sensor_noise=0.0)
    for seed in range(5):
        env.reset(seed=seed)
        x = env.unwrapped.batch.x[0].copy()
        u = env.unwrapped.batch.act[0].copy()
        xdot = derivatives(x, u, p)
        # interpolated between the 1 m/s trims: measured up to 5e-3 (rad/s^2 in Omega)
        assert np.max(np.abs(xdot[[S.U, S.V, S.W, S.P, S.Q, S.R, S.OMEGA]])) < 0.02
        h, d = -x[S.ZE], math.hypot(x[S.XE], x[S.YE])
        assert 250.0 <= h <= 400.0 and 2.6 * h - 51 <= d <= 3.4 * h + 51
        # flying toward the mark
        vn, ve = xdot[S.XE], xdot[S.YE]
        assert (vn * -x[S.XE] + ve * -x[S.YE]) / (math.hypot(vn, ve) * d) > 0.99
    ratios = [1 / abs(math.tan(trim(p, v, power_off=True).flight_path_angle))
              for v in (30.0, 60.0)]
    assert ratios[0] < forced_landing.RANGE_OVER_HEIGHT[0] < forced_landing.RANGE_OVER_HEIGHT[1]
    assert ratios[1] > forced_landing.RANGE_OVER_HEIGHT[1]


def _contact(env: gym.Env, sink: float, bank: float = 0.0, pitch: float = 0.05,
             north: float = -10.0, speed: float = 20.0) -> dict:
    """One step from a hand-built state just above the wheels' contact height."""
    x = np.zeros(13)
    x[S.U], x[S.W] = speed, sink  # level attitude: body w is the sink rate
    x[S.THETA], x[S.PHI] = pitch, bank
    x[S.U], x[S.W] = (speed * math.cos(pitch) - sink * math.sin(pitch),
                      speed * math.sin(pitch) + sink * math.cos(pitch))
    x[S.XE] = north
    x[S.ZE] = -0.61
    x[S.OMEGA] = 100.0
    env.reset(seed=0, options={"state": x})
    _, r, te, _, info = env.step(np.zeros(7, dtype=np.float32))
    assert te
    return info | {"reward": r}


@pytest.mark.parametrize(
    ("sink", "bank", "pitch", "reason", "success"),
    [
        (1.5, 0.0, 0.05, "touchdown", True),
        (3.0, 0.0, 0.05, "touchdown", False),  # firm: graded, not a success
        (5.0, 0.0, 0.05, "hard landing", False),
        (15.0, 0.0, 0.05, "hard landing", False),  # graded by its sink rate
        (30.0, 0.0, 0.05, "hard landing", False),  # the grade's cap
        (1.5, 0.35, 0.05, "rotor strike", False),  # 20 deg bank
        (15.0, 0.35, 0.05, "rotor strike", False),  # graded as a hard landing is
        (1.5, 0.0, 0.5, "tail strike", False),  # 29 deg nose up
    ],
)
def test_touchdown_is_graded_on_sink_attitude_and_distance(
    sink: float, bank: float, pitch: float, reason: str, success: bool
) -> None:
    env = gym.make(ID, turbulence="none", sensor_noise=0.0, actuators=False)
    info = _contact(env, sink, bank, pitch)
    assert info["reason"] == reason and info["success"] is success
    terminal = info["reward_terms"]["terminal"]
    m = info["episode_metrics"]
    if success:
        assert terminal == pytest.approx(100.0)
    elif reason == "touchdown":
        assert -100.0 < terminal < 100.0
    else:
        # a crash on the ground: the crash penalty and half of it more at 20 m/s above
        # the hard-landing limit, growing as the square root of the excess
        grade = 0.5 * math.sqrt(min(max(m["touchdown_sink_rate"] - 3.5, 0.0) / 20.0, 1.0))
        assert terminal == pytest.approx(-100.0 * (1.0 + grade))
        assert (terminal < -100.0) == (sink > 3.5)
    assert m["touchdown_bank"] == pytest.approx(bank, abs=0.02)


def test_a_touchdown_far_from_the_mark_is_not_a_success() -> None:
    env = gym.make(ID, turbulence="none", sensor_noise=0.0, actuators=False)
    near = _contact(env, 1.5, north=-60.0)
    far = _contact(env, 1.5, north=-120.0)
    assert near["success"] and not far["success"] and far["reason"] == "touchdown"
    assert far["reward_terms"]["terminal"] < near["reward_terms"]["terminal"]


def test_same_seed_same_episode_and_the_vector_env_agrees() -> None:
    def run(env: gym.Env) -> list[float]:
        obs, _ = env.reset(seed=11)
        out = [float(obs.sum())]
        for k in range(50):
            obs, r, *_ = env.step(np.full(7, 0.1 * math.sin(k), dtype=np.float32))
            out.append(float(obs.sum()) + r)
        return out

    assert run(gym.make(ID)) == run(gym.make(ID))
    venv = gym.make_vec(ID, num_envs=3)
    obs, _ = venv.reset(seed=[11, 12, 13])
    env = gym.make(ID)
    obs1, _ = env.reset(seed=12)
    assert np.array_equal(obs[1], obs1)


def test_unit_is_complete() -> None:
    u = TASKS["ForcedLanding"]
    assert u.term_names == ("progress", "energy", "attitude", "rotor_band", "sink_rate",
                            "terminal", "effort")
    assert u.control_limits == ((C.THRUST, 0.0, 0.0),) and u.ground_handled and not u.gusts
