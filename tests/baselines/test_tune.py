"""baselines.tune's command line: unknown constants refused, a subset study holding the
rest of the shipped guidance."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import pytest

from baselines import tune
from baselines.controller import GUIDANCE


def test_unknown_params_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        tune.main(["--task", "ForcedLanding", "--params", "weave_angle", "nope"])
    assert e.value.code == 2
    assert "not in ForcedLanding's space: nope" in capsys.readouterr().err


def test_a_subset_study_holds_the_other_constants(tmp_path: Path) -> None:
    pytest.importorskip("optuna")
    tune.main(["--task", "ForcedLanding", "--trials", "1", "--cases", "1",
               "--params", "weave_angle", "--out", str(tmp_path)])
    record = json.loads((tmp_path / "guidance_forcedlanding.json").read_text())
    shipped = asdict(GUIDANCE["ForcedLanding"])
    # the one trial is the shipped guidance (enqueued first): every constant as shipped
    assert record["tuned"] == ["weave_angle"]
    assert record["guidance"] == shipped
