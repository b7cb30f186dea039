"""ForcedLanding's reward ranks a landing above any crash: the approach's turns and
S-turns (banks of 30-35 deg for most of 30 s) must cost less than the crash penalty,
or PPO learns to fly into the ground near the mark.

The bound is closed form: the progress term telescopes to (d0 - d_end) / 10 and every
other shaping term is at most zero, so a crash returns at most -100 + d0 / 10 (d0 the
start's distance from the mark, undiscounted). The LQR + EKF's landings must beat it.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("control")

import alsr_gym  # noqa: F401  (registers the ids)
from alsr_gym.envs import evaluation_set
from baselines import LQRController


def test_a_landing_outscores_every_crash() -> None:
    env = gym.make("ALSR/ForcedLanding-v1")
    ctrl = LQRController.from_env(env, "ekf")
    landed = 0
    for seed, opts in evaluation_set("ForcedLanding", "light", 3, version="v1",
                                     split="validation"):
        obs, info = env.reset(seed=seed, options=opts)
        x0 = np.asarray(info["state"])
        d0 = math.hypot(x0[6], x0[7])  # the mark is the origin
        ret, start, done = 0.0, True, False
        while not done:
            action, _ = ctrl.predict(obs, None, np.array([start]))
            obs, r, term, trunc, info = env.step(action)
            ret, start, done = ret + float(r), False, term or trunc
        if info["success"]:
            landed += 1
            assert ret > -100.0 + d0 / 10.0 + 50.0, (seed, ret, d0)
    assert landed >= 2  # the bound is tested on landings
    env.close()
