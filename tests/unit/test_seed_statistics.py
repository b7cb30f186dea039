"""Aggregation over training seeds: the IQM against scipy's trimmed mean, the two-level
bootstrap against scipy's bootstrap where they coincide (one seed), the paired
head-to-head difference against scipy's bootstrap and the exact sign test."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from alsr_gym.evaluation import (
    head_to_head,
    iqm,
    paired_difference,
    plot_head_to_head,
    seed_interval,
    wilson,
)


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


def test_one_seed_paired_difference_is_the_bootstrap_of_the_case_differences() -> None:
    """One row each: the per-case differences' mean, and scipy's percentile bootstrap of
    it up to resampling noise."""
    rng = np.random.default_rng(3)
    b = (rng.random(100) < 0.7).astype(float)
    a = np.where(rng.random(100) < 0.2, 1.0 - b, b)  # a flips a fifth of b's outcomes
    d, lo, hi = paired_difference(a[None, :], b[None, :], n_boot=8000, seed=1)
    ref = stats.bootstrap((a - b,), np.mean, n_resamples=8000, method="percentile",
                          random_state=np.random.default_rng(5)).confidence_interval
    assert d == pytest.approx((a - b).mean(), abs=1e-12)
    assert lo == pytest.approx(ref.low, abs=0.015)
    assert hi == pytest.approx(ref.high, abs=0.015)
    assert paired_difference(b[None, :], b[None, :]) == (0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="same cases"):
        paired_difference(np.ones((3, 100)), np.ones((1, 99)))


def test_pairing_finds_what_overlapping_intervals_miss() -> None:
    """Two controllers that agree on 94 of 100 cases, the agent winning all 6 others
    (86 against 80 %): the exact sign test on the 6 discordant cases gives p = 2 / 64 =
    0.031, and the paired interval excludes 0, though the two Wilson intervals overlap;
    with the 6 split 3 / 3 the paired interval holds 0 (sign test p = 1)."""
    b = (np.arange(100) < 80).astype(float)
    a = b.copy()
    a[80:86] = 1.0
    assert stats.binomtest(6, 6, 0.5).pvalue == pytest.approx(2 / 64)
    assert wilson(86, 100)[0] < wilson(80, 100)[1]  # the intervals overlap
    d, lo, hi = paired_difference(a[None, :], b[None, :])
    assert d == pytest.approx(0.06) and lo > 0
    even = b.copy()
    even[80:83], even[:3] = 1.0, 0.0
    d, lo, hi = paired_difference(even[None, :], b[None, :])
    assert d == 0.0 and lo < 0 < hi


def test_seed_spread_widens_the_paired_interval() -> None:
    """Three agent seeds that disagree (40 / 70 / 100 %) against a reference at their
    mean: the difference is 0 and its interval wider than for three that agree."""
    ref = (np.arange(100) < 70).astype(float)[None, :]
    agree = np.tile(ref, (3, 1))
    disagree = np.stack([(np.arange(100) < k).astype(float) for k in (40, 70, 100)])
    _, lo_a, hi_a = paired_difference(agree, ref)
    d, lo_d, hi_d = paired_difference(disagree, ref)
    assert lo_a == pytest.approx(0.0, abs=1e-12) and hi_a == pytest.approx(0.0, abs=1e-12)
    assert d == pytest.approx(0.0, abs=1e-12) and lo_d < -0.1 and hi_d > 0.1


def test_head_to_head_tables_pair_the_agents_with_the_lqr_ekf(tmp_path: Path) -> None:
    def row(kind: str, name: str, level: str, cases: str) -> dict[str, object]:
        return {"task": "Landing", "kind": kind, "controller": name, "turbulence": level,
                "case_success": cases}

    lqr = "1" * 80 + "0" * 20
    better = "1" * 90 + "0" * 10  # wins 10 cases, loses none
    rows = [row("lqr_ekf", "LQR + EKF", "light", lqr),
            row("ppo", "PPO", "light", " ".join([better] * 3)),
            row("residual", "residual PPO", "light", lqr)]
    md = "\n".join(head_to_head(rows, ("Landing",), ("light", "moderate")))
    assert "## Head to head" in md and "### Landing" in md
    assert "| PPO | +10 [+5, +16] better (10 / 0) | - |" in md
    assert "| residual PPO | 0 [0, 0] tie (0 / 0) | - |" in md
    # no per-case successes (a table written before they were): no section, no figure
    bare = [{**r, "case_success": ""} for r in rows]
    assert head_to_head(bare, ("Landing",), ("light",)) == []
    assert not plot_head_to_head(tmp_path, bare, ("Landing",), ("light",))
    assert not (tmp_path / "head_to_head.png").exists()
    pytest.importorskip("matplotlib")
    assert plot_head_to_head(tmp_path, rows, ("Landing",), ("light", "moderate"))
    assert (tmp_path / "head_to_head.png").stat().st_size > 0
