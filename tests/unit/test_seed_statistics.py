"""Aggregation over training seeds: the IQM against scipy's trimmed mean, the two-level
bootstrap against scipy's bootstrap where they coincide (one seed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from alsr_gym.evaluation import iqm, seed_interval


def test_iqm_is_the_25_percent_trimmed_mean() -> None:
    rng = np.random.default_rng(1)
    for n in (1, 3, 4, 5, 8, 13, 100):
        v = rng.normal(size=n)
        assert iqm(v) == pytest.approx(stats.trim_mean(v, 0.25), rel=1e-12)


def test_one_seed_interval_is_the_percentile_bootstrap_of_the_mean() -> None:
    """With one seed the two-level bootstrap resamples the episodes only: scipy's
    percentile bootstrap of the mean gives the same interval up to resampling noise."""
    rng = np.random.default_rng(2)
    success = (rng.random(100) < 0.8).astype(float)
    point, lo, hi = seed_interval(success[None, :], n_boot=8000, seed=1)
    ref = stats.bootstrap((success,), np.mean, n_resamples=8000, method="percentile",
                          random_state=np.random.default_rng(5)).confidence_interval
    assert point == pytest.approx(success.mean())
    assert lo == pytest.approx(ref.low, abs=0.02)
    assert hi == pytest.approx(ref.high, abs=0.02)


def test_seed_spread_widens_the_interval() -> None:
    """Three seeds that disagree give a wider interval than three that agree, with the
    same pooled rate; the interval holds the point."""
    agree = np.tile((np.arange(100) < 70).astype(float), (3, 1))
    disagree = np.stack([(np.arange(100) < k).astype(float) for k in (40, 70, 100)])
    _, lo_a, hi_a = seed_interval(agree)
    p, lo_d, hi_d = seed_interval(disagree)
    assert hi_d - lo_d > 2 * (hi_a - lo_a)
    assert lo_d <= p <= hi_d
    with pytest.raises(ValueError, match="seeds, episodes"):
        seed_interval(np.ones(5))


def test_the_seed_figure_draws_the_seeded_rows_only(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    from alsr_gym.evaluation import plot_seeds

    levels = ("light", "moderate")
    base = {"task": "Landing", "ci_low": 0.5, "ci_high": 0.9}
    lqr = [{**base, "kind": "lqr_ekf", "controller": "LQR + EKF", "turbulence": lv,
            "success": 0.8} for lv in levels]
    assert not plot_seeds(tmp_path, lqr, ("Landing",), levels)  # nothing seeded: no figure
    assert not (tmp_path / "success_per_seed.png").exists()
    ppo = [{**base, "kind": "ppo", "controller": "PPO", "turbulence": lv, "success": 0.6,
            "seeds": 3, "per_seed": "s0:0.50 s1:0.60 s2:0.70"} for lv in levels]
    assert plot_seeds(tmp_path, lqr + ppo, ("Landing",), levels)
    assert (tmp_path / "success_per_seed.png").stat().st_size > 0
