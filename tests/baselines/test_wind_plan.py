"""The power-off landing's energy plan in a wind: glide ratios over the ground against their
closed forms, and the row-by-row interpolation against numpy's."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("filterpy")

from baselines.controller import (
    LandingGuidance,
    _rows_interp,
    ground_glide_ratios,
    wind_components,
)

SPEED = np.array([30.0, 40.0, 50.0])
RATIO = np.array([2.5, 3.5, 4.0])


def _parts(speed: float, ratio: float) -> tuple[float, float]:
    """(horizontal airspeed, sink) of a glide at ``speed`` with glide ratio ``ratio``."""
    gamma = math.atan(1.0 / ratio)
    return speed * math.cos(gamma), speed * math.sin(gamma)


def test_wind_components_along_and_across_a_track() -> None:
    wind = np.array([[3.0, 4.0, 1.0], [3.0, 4.0, 1.0]])
    tail, cross = wind_components(wind, np.array([0.0, math.pi / 2]))
    # flying north: the north wind is a tailwind, the east one blows from the left (+right)
    np.testing.assert_allclose(tail, [3.0, 4.0], atol=1e-12)
    np.testing.assert_allclose(cross, [4.0, -3.0], atol=1e-12)


def test_ground_glide_ratios_are_the_still_air_ones_in_still_air() -> None:
    out = ground_glide_ratios(SPEED, RATIO, np.zeros((2, 3)), np.array([0.0, 1.0]))
    np.testing.assert_allclose(out, np.tile(RATIO, (2, 1)), rtol=1e-12)


@pytest.mark.parametrize("track", [0.0, 0.7, -2.0])
def test_a_tailwind_adds_its_speed_over_the_sink_and_a_crosswind_costs_the_crab(
        track: float) -> None:
    """Along the track, w m/s of tailwind add w / sink to the ratio; across it, c m/s
    leave sqrt(v_h^2 - c^2) of the horizontal airspeed v_h to the track (the crab), on
    either side alike; the vertical wind is not counted."""
    c, s = math.cos(track), math.sin(track)
    along = np.array([[5.0 * c, 5.0 * s, 2.0], [-8.0 * c, -8.0 * s, 0.0]])
    across = np.array([[-6.0 * s, 6.0 * c, 0.0], [6.0 * s, -6.0 * c, 0.0]])
    tracks = np.full(2, track)
    got_along = ground_glide_ratios(SPEED, RATIO, along, tracks)
    got_across = ground_glide_ratios(SPEED, RATIO, across, tracks)
    for j, (v, r) in enumerate(zip(SPEED, RATIO, strict=True)):
        v_h, sink = _parts(v, r)
        assert got_along[0, j] == pytest.approx((v_h + 5.0) / sink, rel=1e-12)
        assert got_along[1, j] == pytest.approx((v_h - 8.0) / sink, rel=1e-12)
        assert got_across[0, j] == pytest.approx(math.sqrt(v_h**2 - 36.0) / sink, rel=1e-12)
        assert got_across[1, j] == pytest.approx(got_across[0, j], rel=1e-12)


def test_no_ground_ratio_is_negative_in_a_headwind_faster_than_the_glide() -> None:
    out = ground_glide_ratios(SPEED, RATIO, np.array([[-45.0, 0.0, 0.0]]), np.zeros(1))
    assert (out[0, :2] == 0.0).all() and out[0, 2] > 0.0


def test_rows_interp_is_numpys_row_by_row() -> None:
    rng = np.random.default_rng(0)
    xp = np.cumsum(rng.uniform(0.0, 1.0, (50, 6)), axis=1)
    xp[:5, 2] = xp[:5, 1]  # flat steps, as np.maximum.accumulate leaves them
    fp = np.linspace(30.0, 58.0, 6)
    x = rng.uniform(-1.0, 7.0, 50)
    want = [np.interp(x[i], xp[i], fp) for i in range(50)]
    np.testing.assert_allclose(_rows_interp(x, xp, fp), want, rtol=1e-12)


def test_wind_plan_must_not_be_negative() -> None:
    with pytest.raises(ValueError, match="wind_plan"):
        LandingGuidance(wind_plan=-1.0)
