"""agents.recovery_misses: the recovered criteria it reports on hand-made trajectories."""

from __future__ import annotations

import math

import numpy as np

from agents.recovery_misses import CRITERIA, unmet


def _steady(t: int = 100) -> np.ndarray:
    x = np.zeros((t, 13))
    x[:, 0], x[:, 2], x[:, 10], x[:, 12] = 45.0, 2.0, 0.03, 100.0  # level, slight sink
    return x


def test_a_steady_trajectory_meets_every_criterion() -> None:
    assert unmet(_steady(), np.full(100, 45.0), 100.0) == []


def test_each_criterion_is_reported_when_unmet_most_of_the_time() -> None:
    x = _steady()
    x[:60, 9] = 8 * math.pi / 180  # banked for 60 of 100 steps
    x[:, 12] = 85.0  # rotor below its band throughout
    slow = np.r_[np.full(70, 26.0), np.full(30, 40.0)]
    assert unmet(x, slow, 100.0) == ["airspeed < 30 m/s", "bank >= 5 deg", "rotor out of band"]
    x = _steady()
    x[:40, 5] = 0.2  # yawing for 40 of 100 steps: under half, not counted
    x[:, 2] = 8.0  # body w 8 m/s at small pitch: sink about 8 m/s
    assert unmet(x, np.full(100, 45.0), 100.0) == ["sink >= 5 m/s"]
    assert set(CRITERIA) >= {"rates >= 5 deg/s"}
