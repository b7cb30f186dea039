"""The env against the analysis: step size, trim hold, modal growth and decay rates."""

import math

import gymnasium as gym
import numpy as np
import pytest

from alsr_gym.analysis import linearize, modes
from alsr_gym.analysis.modes import DYNAMIC_STATES
from alsr_gym.analysis.sweeps import mode_initial_condition
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.envs.tasks import trim_point
from alsr_gym.params import alsr_av

DEG = math.pi / 180
QUIET = {"sensor_noise": 0.0, "turbulence": "none", "gusts": False}


def _upset() -> np.ndarray:
    x = np.zeros(13)
    x[S.U], x[S.V], x[S.W] = 50.0, 4.0, 5.0
    x[S.P], x[S.Q], x[S.R] = 20 * DEG, -10 * DEG, 15 * DEG
    x[S.PHI], x[S.THETA], x[S.ZE], x[S.OMEGA] = 45 * DEG, 10 * DEG, -500.0, 80.0
    return x


def _run(substeps: int, steps: int = 500) -> np.ndarray:
    env = gym.make("ALSR/Recovery-v1", substeps=substeps, **QUIET)
    env.reset(seed=0, options={"state": _upset()})
    traj = []
    for _ in range(steps):
        _, _, te, tr, info = env.step(np.zeros(7, dtype=np.float32))
        traj.append(info["state"])
        if te or tr:
            break
    return np.array(traj)


def test_default_step_matches_ten_times_finer() -> None:
    """10 s from an upset: 50 Hz with 1 RK4 step against 10 sub-steps (500 Hz).

    Tolerance: 0.05 m/s on velocities, 0.05 deg and 0.05 deg/s on attitudes and rates,
    0.5 m on position, 0.05 rad/s on rotor speed, at every step.
    """
    coarse, fine = _run(1), _run(10)
    assert len(coarse) == len(fine) == 500, "the upset should fly 10 s"
    err = np.abs(coarse - fine).max(axis=0)
    assert err[[S.U, S.V, S.W]].max() < 0.05
    assert err[[S.P, S.Q, S.R]].max() < 0.05 * DEG
    assert err[[S.PHI, S.THETA, S.PSI]].max() < 0.05 * DEG
    assert err[[S.XE, S.YE, S.ZE]].max() < 0.5
    assert err[S.OMEGA] < 0.05


def test_trim_is_held_for_ten_seconds() -> None:
    params = alsr_av()
    x0, _ = trim_point(params, 53.0)
    env = gym.make("ALSR/Stabilize-v1", **QUIET)
    env.reset(seed=0, options={"trim_speed": 53.0})
    for _ in range(500):
        _, _, te, _, info = env.step(np.zeros(7, dtype=np.float32))
        assert not te
    x = info["state"]
    v0 = np.linalg.norm(x0[:3])
    assert abs(np.linalg.norm(x[:3]) - v0) < 0.1
    for s in (S.PHI, S.THETA, S.PSI):
        assert abs(x[s] - x0[s]) < 0.05 * DEG
    assert abs(x[S.OMEGA] - x0[S.OMEGA]) < 0.05


@pytest.mark.parametrize(
    ("mode", "t_end"),
    [
        ("short_period", 1.0),
        ("dutch_roll", 1.5),
        ("roll", 0.4),
        ("rotor_speed", 3.0),
        ("phugoid", 30.0),
    ],
)
def test_perturbation_grows_or_decays_at_the_modal_rate(mode: str, t_end: float) -> None:
    """The modal coordinate l_k . dx(t) of the env's motion follows exp(Re(lambda) t)."""
    params = alsr_av()
    x0, u0 = trim_point(params, 53.0)
    x0 = x0.copy()
    x0[S.ZE] = -300.0
    lin = linearize(x0, u0, params)
    ma = modes(lin)
    dyn = list(DYNAMIC_STATES)
    lam, right = np.linalg.eig(lin.A[np.ix_(dyn, dyn)])
    k = int(np.argmin(np.abs(lam - ma[mode].eigenvalue)))
    left = np.linalg.inv(right)[k]
    dx0 = mode_initial_condition(ma, mode, 0.2)
    env = gym.make("ALSR/Stabilize-v1", **QUIET)
    # trim_speed + deviation keeps the trim controls of 53 m/s exactly
    env.reset(seed=0, options={"trim_speed": 53.0, "deviation": dx0})
    z0 = left @ dx0[dyn]
    steps = int(round(t_end * 50))
    for _ in range(steps):
        _, _, te, _, info = env.step(np.zeros(7, dtype=np.float32))
        assert not te
    z = left @ (info["state"] - x0)[dyn]
    want = math.exp(ma[mode].eigenvalue.real * steps / 50)
    assert abs(z) / abs(z0) == pytest.approx(want, rel=0.03)
