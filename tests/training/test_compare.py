"""The main job's machinery: worker processes give the tables one process gives, the
progress line says the time left, and the run is recorded with its command."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
pytest.importorskip("control")

from agents import compare
from agents.provenance import RESULT_PACKAGES


def test_workers_give_the_same_tables(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = ["--tasks", "Recovery", "Landing", "--levels", "none", "--cases", "2",
            "--controllers", "open", "lqr", "--no-plots"]
    assert compare.main([*args, "--out", str(tmp_path / "one"), "--workers", "1"]) == 0
    assert compare.main([*args, "--out", str(tmp_path / "two"), "--workers", "2"]) == 0
    out = capsys.readouterr().out
    assert "min left" in out and "progress: 100 %" in out
    a = (tmp_path / "one" / "comparison.csv").read_text()
    b = (tmp_path / "two" / "comparison.csv").read_text()
    assert a == b and "v1 test" in a
    run = json.loads((tmp_path / "two" / "run.json").read_text())
    assert run["command"].startswith("python -m agents.compare") and run["wall_clock_s"] > 0
    # the versions that can move a result, as installed (numpy's is the one imported)
    assert run["packages"]["numpy"] == np.__version__ and set(run["packages"]) == set(
        RESULT_PACKAGES)
    md = (tmp_path / "two" / "comparison.md").read_text()
    assert "Written by `python -m agents.compare" in md


def test_time_histories_drawn_in_the_pool_equal_those_drawn_after(tmp_path: Path) -> None:
    """The main job draws the figures in its worker pool, beside the sets: the same PNG
    bytes as drawing them in this process after the sets."""
    pool, after = tmp_path / "pool", tmp_path / "after"
    pool.mkdir()
    after.mkdir()
    ck = compare.CHECKPOINTS["v1"]
    kw = {"tasks": ("Recovery",), "levels": ("none",), "cases": 2, "kinds": ("open", "lqr"),
          "checkpoints": ck}
    rows = compare.compare(pool, workers=2, histories=True, **kw)  # type: ignore[arg-type]
    compare.compare(after, **kw)  # type: ignore[arg-type]
    compare.plots(after, rows, ("Recovery",), ("none",), ("open", "lqr"), ck)
    name = "time_histories_recovery.png"
    assert (pool / name).read_bytes() == (after / name).read_bytes()
    assert not (tmp_path / "pool" / "success_vs_turbulence.png").exists()  # main() draws it


def test_tasks_must_exist_in_the_env_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        compare.main(["--env-version", "v0", "--tasks", "ForcedLanding", "--no-plots"])
    assert "no v0 env ids" in capsys.readouterr().err


def test_seeds_flown_in_one_batch_equal_their_separate_runs() -> None:
    """A trained agent's seeds combined in one batch (one shared residual base) give each
    seed's episodes exactly as its own batch does; bad replica counts are refused."""
    from agents.ppo import PPOPolicy
    from alsr_gym.evaluation import _run_seeds, evaluate_batch, run_set

    root = Path(__file__).resolve().parents[2] / "checkpoints" / "v1"
    levels = ("light", "moderate")
    for kind in ("residual", "ppo"):
        def load(kind: str = kind) -> list[PPOPolicy]:
            return [PPOPolicy.load(root / f"{kind}_recovery_s{s}") for s in (0, 1)]

        alone = [run_set(p, "Recovery", levels, 3, {}, "v1", "v1", "validation")
                 for p in load()]
        together = _run_seeds(load(), "Recovery", levels, 3, {}, "v1", "v1", "validation")
        # every metric bit for bit (NaN where undefined, e.g. no recovery time)
        assert json.dumps(together) == json.dumps(alone)
    pol = PPOPolicy.load(root / "ppo_recovery_s0")
    with pytest.raises(ValueError, match="replicas must be"):
        evaluate_batch(pol, "Recovery", "light", 2, replicas=0)
    with pytest.raises(ValueError, match="max_envs None"):
        evaluate_batch(pol, "Recovery", "light", 2, replicas=2, max_envs=1)


def test_a_steady_wind_is_flown_and_said(tmp_path: Path) -> None:
    """``--wind`` flies every case in that steady wind (the episodes change, the CSV and
    the title say which wind); a wind the env refuses is refused before anything runs."""
    args = ["--tasks", "Landing", "--levels", "none", "--cases", "2", "--controllers",
            "open", "--no-plots", "--workers", "1"]
    assert compare.main([*args, "--out", str(tmp_path / "calm")]) == 0
    assert compare.main([*args, "--out", str(tmp_path / "head"), "--wind", "-8", "0", "0"]) == 0
    with open(tmp_path / "calm" / "comparison.csv") as f:
        calm = next(csv.DictReader(f))
    with open(tmp_path / "head" / "comparison.csv") as f:
        head = next(csv.DictReader(f))
    assert "wind" not in calm and head["wind"] == "-8 0 0"
    # the headwind moves where the open loop's glide meets the ground
    assert float(head["distance_from_mark"]) != float(calm["distance_from_mark"])
    assert "steady wind (-8, 0, 0) m/s" in (tmp_path / "head" / "comparison.md").read_text()
    # merged, the wind (and each case's outcome) stay text: "-8 0 0" is not a number
    assert compare.main(["--merge", str(tmp_path / "head"), "--out", str(tmp_path / "m")]) == 0
    merged = (tmp_path / "m" / "comparison.md").read_text()
    assert (tmp_path / "head" / "comparison.md").read_text().startswith(merged.rstrip())
    assert "steady wind (-8, 0, 0) m/s" in merged  # (the run's own footer is not merged)
    for bad in (["nan", "0", "0"], ["100", "0", "0"]):
        with pytest.raises(SystemExit):
            compare.main([*args, "--out", str(tmp_path / "bad"), "--wind", *bad])
