"""The main job's machinery: worker processes give the tables one process gives, the
progress line says the time left, and the run is recorded with its command."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("stable_baselines3")
pytest.importorskip("control")

from agents import compare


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
    md = (tmp_path / "two" / "comparison.md").read_text()
    assert "Written by `python -m agents.compare" in md


def test_tasks_must_exist_in_the_env_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        compare.main(["--env-version", "v0", "--tasks", "ForcedLanding", "--no-plots"])
    assert "no v0 env ids" in capsys.readouterr().err
