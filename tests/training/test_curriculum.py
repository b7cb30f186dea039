"""The start curriculum of the landing tasks: its starts against the task's own, and its
seeded reproducibility through the SB3 VecEnv."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from agents.config import CONFIGS
from agents.curriculum import (
    FIRST,
    StartCurriculum,
    forced_landing_start,
    landing_start,
    scale_at,
)
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.envs.sb3 import AutogyroSB3VecEnv
from alsr_gym.envs.tasks import forced_landing, landing
from alsr_gym.params import preset

P = preset("alsr_av")


def test_landing_start_scales_the_distance_only() -> None:
    """At scale 1 the task's own start; at s the distance is s times it, on the same
    glide path with the same height offset, everything else equal."""
    for seed in range(5):
        x_task, _, _ = landing.sample(P, np.random.default_rng(seed))
        np.testing.assert_array_equal(landing_start(P, np.random.default_rng(seed), 1.0),
                                      x_task)
        x = landing_start(P, np.random.default_rng(seed), 0.3)
        assert x[S.XE] == pytest.approx(0.3 * x_task[S.XE])
        off = -x_task[S.ZE] - landing.TAN_GLIDE * -x_task[S.XE]
        assert -x[S.ZE] - landing.TAN_GLIDE * -x[S.XE] == pytest.approx(off)
        same = [i for i in range(13) if i not in (S.XE, S.ZE)]
        np.testing.assert_array_equal(x[same], x_task[same])


def test_forced_landing_start_keeps_the_glide_geometry() -> None:
    """Height, distance and side offset scale together: the ratio of distance to height
    is the task's and the aircraft still heads for the mark."""
    for seed in range(5):
        x_task, _, _ = forced_landing.sample(P, np.random.default_rng(seed))
        x = forced_landing_start(P, np.random.default_rng(seed), 0.4)
        assert -x[S.ZE] == pytest.approx(0.4 * -x_task[S.ZE])
        assert x[S.XE] / x[S.ZE] == pytest.approx(x_task[S.XE] / x_task[S.ZE])
        assert x[S.PSI] == pytest.approx(math.atan2(-x[S.YE], -x[S.XE]))
        np.testing.assert_array_equal(x[:6], x_task[:6])


def test_scale_schedule() -> None:
    assert scale_at(0.0, 0.5) == FIRST
    assert scale_at(0.25, 0.5) == pytest.approx((FIRST + 1.0) / 2)
    assert scale_at(0.5, 0.5) == 1.0 and scale_at(0.9, 0.5) == 1.0
    assert scale_at(0.0, 0.0) == 1.0


def _starts(seed: int, scale: float, steps: int = 40) -> tuple[np.ndarray, np.ndarray]:
    venv = AutogyroSB3VecEnv("Landing", 4, seed=seed)
    hook = StartCurriculum("Landing", venv.batch.params)
    hook.scale = scale
    venv.reset_hook = hook
    first = venv.reset()
    x0 = venv.batch.x.copy()
    # short episodes: crash every env by full nose-down, so each autoresets through the hook
    obs = first
    for _ in range(steps):
        obs, *_ = venv.step(np.tile([0.0, -1.0, -1.0, 0.0, 0.0, 0.0, 1.0], (4, 1)))
    return x0, obs


def test_hooked_vec_env_starts_closer_and_repeats() -> None:
    x0, obs = _starts(7, 0.25)
    x0b, obsb = _starts(7, 0.25)
    np.testing.assert_array_equal(x0, x0b)
    np.testing.assert_array_equal(obs, obsb)
    assert np.all(-x0[:, S.XE] <= 0.25 * landing.START_DISTANCE[1] + 1e-9)
    x_full, _ = _starts(7, 1.0, steps=0)
    assert np.all(-x_full[:, S.XE] >= landing.START_DISTANCE[0])


def test_curriculum_is_for_the_landing_tasks() -> None:
    with pytest.raises(ValueError, match="start_curriculum"):
        dataclasses.replace(CONFIGS["Recovery"], start_curriculum=0.5)
    with pytest.raises(ValueError, match="start_curriculum"):
        dataclasses.replace(CONFIGS["Landing"], start_curriculum=1.5)
    dataclasses.replace(CONFIGS["Landing"], start_curriculum=0.5)
