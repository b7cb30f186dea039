"""LQRController.from_env: the controller for a made env (its rate, action mode, control
subset, actuators), flying it, and clear refusals of what the LQR cannot do."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("control")

import alsr_gym  # noqa: F401  (registers the ids)
from alsr_gym.envs import evaluation_set
from alsr_gym.evaluation import run_episode, summarize
from alsr_gym.params import alsr_av
from baselines import LQRController, schedule
from baselines.lqr import NZ, design_model, env_actuators

ROTOR_ONLY = ["theta_0", "A1", "B1"]


@pytest.mark.parametrize(
    "kw",
    [
        {"control_rate": 25.0, "action_mode": "absolute"},
        {"control_rate": 10.0, "substeps": 2, "controls": ROTOR_ONLY},
        {"actuators": False, "sensor_noise": 0.5},
    ],
)
def test_from_env_reads_the_env(kw: dict) -> None:
    env = gym.make("ALSR/Recovery-v1", **kw)
    ctrl = LQRController.from_env(env, "ekf")
    opts = env.unwrapped.options  # type: ignore[attr-defined]
    assert ctrl.task == "Recovery" and ctrl.dt == opts.dt == ctrl.sched.dt
    assert ctrl.actions.mode == opts.action_mode
    assert ctrl.controls == tuple(env.unwrapped.batch.action_idx)  # type: ignore[attr-defined]
    assert ctrl.estimator is not None and ctrl.estimator.substeps == opts.substeps
    obs, _ = env.reset(seed=0)
    action, _ = ctrl.predict(obs)
    assert action.shape == env.action_space.shape
    undriven = [j for j in range(7) if j not in ctrl.controls]
    for p in ctrl.sched.points:
        assert not np.any(p.K[undriven])  # the controls the env holds get no gain
    env.close()


def test_from_env_of_the_default_env_is_the_default_controller() -> None:
    """Bit-equal actions: from_env changes nothing where the options are the defaults."""
    env = gym.make("ALSR/Stabilize-v1")
    a, b = LQRController.from_env(env, "ekf"), LQRController("Stabilize", "ekf")
    obs, _ = env.reset(seed=5)
    for step in range(60):
        act_a, _ = a.predict(obs, None, np.array([step == 0]))
        act_b, _ = b.predict(obs, None, np.array([step == 0]))
        np.testing.assert_array_equal(act_a, act_b)
        obs, *_ = env.step(act_a)
    env.close()


def test_absolute_and_delta_actions_command_the_same() -> None:
    """The same aircraft in both action modes gets the same physical commands."""
    from alsr_gym.envs.models import action_scaling, actuator_model

    envs = [gym.make("ALSR/Recovery-v1", action_mode=m) for m in ("delta", "absolute")]
    ctrls = [LQRController.from_env(e, "ekf") for e in envs]
    obs = [e.reset(seed=7)[0] for e in envs]
    trims = [e.unwrapped.batch.act[0].copy() for e in envs]  # type: ignore[attr-defined]
    np.testing.assert_array_equal(trims[0], trims[1])
    # what both modes can command: the position limits and delta's reach about the trim
    lim = actuator_model(envs[0])
    reach = action_scaling(envs[0]).scale
    lo, hi = np.maximum(lim.low, trims[0] - reach), np.minimum(lim.high, trims[0] + reach)
    moved = 0.0
    for step in range(40):
        acts = [c.predict(o, None, np.array([step == 0]))[0]
                for c, o in zip(ctrls, obs, strict=True)]
        cmds = [np.clip(action_scaling(e).decode(a.astype(float), trims[0]), lo, hi)
                for e, a in zip(envs, acts, strict=True)]
        # float32 actions: commands agree to a few parts in 1e7 of each range
        diff = np.abs(cmds[0] - cmds[1])
        assert np.all(diff <= 1e-6 * (hi - lo)), f"step {step}: {cmds[0]} vs {cmds[1]}"
        moved = max(moved, float(np.max(np.abs(cmds[0] - trims[0]) / reach)))
        obs = [e.step(a)[0] for e, a in zip(envs, acts, strict=True)]
    assert moved > 0.1  # the controller was acting
    for e in envs:
        e.close()


@pytest.mark.parametrize(
    ("kw", "estimator"),
    [
        ({"control_rate": 25.0}, "none"),
        ({"control_rate": 100.0}, "ekf"),
        ({"action_mode": "absolute"}, "ekf"),
        ({"controls": ROTOR_ONLY}, "none"),
        ({"control_rate": 10.0, "substeps": 2, "action_mode": "absolute"}, "none"),
    ],
)
def test_from_env_recovers_upsets(kw: dict, estimator: str) -> None:
    """Recovery, where holding the trim never recovers (0 of 100 cases), on the LQR's
    own options: measured 5 of 5 light cases for each (3 asserted)."""
    env = gym.make("ALSR/Recovery-v1", **kw)
    ctrl = LQRController.from_env(env, estimator)
    res = [run_episode(env, ctrl, s, o) for s, o in evaluation_set("Recovery", "light", 3)]
    assert summarize(res).success == 1.0
    env.close()


def test_from_env_stabilizes_in_absolute_mode() -> None:
    env = gym.make("ALSR/Stabilize-v1", action_mode="absolute", control_rate=25.0)
    ctrl = LQRController.from_env(env, "none")
    res = [run_episode(env, ctrl, s, o) for s, o in evaluation_set("Stabilize", "moderate", 2)]
    assert summarize(res).success == 1.0
    env.close()


@pytest.mark.parametrize("dt", [0.04, 0.01])
def test_design_at_another_rate_is_stable_and_its_own(dt: float) -> None:
    sched = schedule("Stabilize", "alsr_av", dt)
    default = schedule("Stabilize")
    params = alsr_av()
    for v in (34.0, 51.0, 75.0):
        _, closed = sched.closed_loop_check(params, v, regulated=True)
        assert np.abs(closed).max() < 1.0 - 1e-6
    assert not np.allclose(sched.points[0].K, default.points[0].K, rtol=1e-3)


def test_design_without_actuators_has_no_actuator_lag() -> None:
    lin = schedule("Stabilize").points[4].linear
    ad, bd = design_model(lin, 0.02, env_actuators("alsr_av", enabled=False))
    np.testing.assert_array_equal(ad[NZ:, NZ:], 0.0)  # a+ = c: no memory of a
    np.testing.assert_array_equal(bd[NZ:], np.eye(7))


def test_from_env_refuses_what_the_lqr_cannot_do() -> None:
    # the rudder alone cannot hold Stabilize's height: no stabilising design
    with pytest.raises(ValueError, match=r"from_env: .*controls \['delta_r'\]"):
        LQRController.from_env(gym.make("ALSR/Stabilize-v1", controls=["delta_r"]))
    with pytest.raises(ValueError, match=r"a vector env of 2 envs; build the controller"):
        LQRController.from_env(gym.make_vec("ALSR/Stabilize-v1", num_envs=2))
    wrapped = gym.wrappers.TransformObservation(
        gym.make("ALSR/Stabilize-v1"), lambda o: 2 * o, None
    )
    with pytest.raises(ValueError, match="TransformObservation"):
        LQRController.from_env(wrapped)
    with pytest.raises(TypeError, match="ALSR env"):
        LQRController.from_env(gym.make("CartPole-v1"))
    with pytest.raises(ValueError, match="estimator"):
        LQRController.from_env(gym.make("ALSR/Stabilize-v1"), "kalman")
    # every task has a design and guidance, the engine-out ForcedLanding included; an
    # unknown one is refused by name
    from alsr_gym.envs.tasks import TASKS

    for task in sorted(TASKS):
        assert LQRController.from_env(gym.make(f"ALSR/{task}-v1"), "none").task == task
    with pytest.raises(ValueError, match="not task 'Hover'"):
        LQRController("Hover")
    # wrappers that keep the observations and actions are fine
    kept = gym.wrappers.RecordEpisodeStatistics(gym.make("ALSR/Landing-v1", control_rate=25.0))
    assert LQRController.from_env(kept, "none").dt == pytest.approx(0.04)
