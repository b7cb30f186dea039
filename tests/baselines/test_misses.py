"""The miss classes of baselines.misses on hand-made trajectories whose class is known."""

from __future__ import annotations

import math

import numpy as np

from alsr_gym.dynamics import StateIdx as S
from baselines.misses import classify, touchdown_geometry

_DEG = math.pi / 180.0


def _straight(psi: float, end_past: float, bank_at_flare: float = 0.0,
              n: int = 200) -> tuple[np.ndarray, ...]:
    """A descent from 200 m to the ground on heading psi along a line through the mark,
    ending ``end_past`` m beyond it; the flare flag set over the last quarter."""
    s = np.linspace(-600.0, end_past, n)  # along-track position, the mark at 0
    x = np.zeros((n, 13))
    x[:, S.ZE] = -np.linspace(200.0, 0.0, n)
    x[:, S.PSI] = psi
    flaring = np.arange(n) >= 3 * n // 4
    x[flaring, S.PHI] = bank_at_flare
    to_go, cross = -s * math.cos(psi), -s * math.sin(psi)
    return x, to_go, cross, flaring


def test_long_and_short_on_a_straight_final() -> None:
    for psi in (0.0, 40 * _DEG, -120 * _DEG):  # the class does not depend on the heading
        assert classify(*_straight(psi, 90.0), "touchdown") == "long"
        assert classify(*_straight(psi, -90.0), "touchdown") == "short"


def test_mark_off_the_heading_at_100_m_is_off_line() -> None:
    x, to_go, cross, flaring = _straight(0.0, 50.0)
    # turn the heading 40 deg off the bearing to the mark (the track unchanged)
    x[:, S.PSI] = 40 * _DEG
    assert classify(x, to_go, cross, flaring, "touchdown") == "off line"
    x[:, S.PSI] = 20 * _DEG  # within 25 deg: on line
    assert classify(x, to_go, cross, flaring, "touchdown") == "long"


def test_a_crash_after_a_banked_flare_is_a_departure() -> None:
    banked = _straight(0.0, 0.0, bank_at_flare=30 * _DEG)
    assert classify(*banked, "left the flight envelope") == "flare departure"
    assert classify(*banked, "hard landing") == "flare departure"
    level = _straight(0.0, 0.0, bank_at_flare=5 * _DEG)
    assert classify(*level, "left the flight envelope") == "left the flight envelope"
    x, to_go, cross, flaring = banked
    flaring[:] = False  # no flare at all: the crash is not the flare's
    assert classify(x, to_go, cross, flaring, "hard landing") == "hard landing"


def test_touchdown_geometry_of_a_known_final() -> None:
    # a final on heading 40 deg ending 90 m past the mark, flown 30 m to its right
    psi = 40 * _DEG
    x, to_go, cross, flaring = _straight(psi, 90.0)
    to_go, cross = to_go + 30.0 * math.sin(psi), cross - 30.0 * math.cos(psi)
    geo = touchdown_geometry(x, to_go, cross, flaring)
    assert math.isclose(geo["past_mark"], 90.0, abs_tol=1e-9)
    assert math.isclose(geo["right_of_mark"], 30.0, abs_tol=1e-9)
    # the flare begins at sample 150 of 200: 150/199 of the way from -600 m to +90 m
    k = 150
    along = -600.0 + 690.0 * k / 199
    assert math.isclose(geo["flare_distance"], math.hypot(along, 30.0), rel_tol=1e-9)
    assert math.isclose(geo["flare_height"], 200.0 * (1 - k / 199), rel_tol=1e-9)
    short = touchdown_geometry(*_straight(-120 * _DEG, -50.0))
    assert math.isclose(short["past_mark"], -50.0, abs_tol=1e-9)
    assert math.isclose(short["right_of_mark"], 0.0, abs_tol=1e-9)
