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


@pytest.mark.parametrize(("item", "message"), [
    ("nope=1", "not a LandingGuidance constant"),
    ("weave_floor=high", "expected NAME=NUMBER"),
    ("weave_angle=0.2", "also in --params"),
])
def test_bad_set_is_refused(item: str, message: str,
                            capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        tune.main(["--task", "ForcedLanding", "--params", "weave_angle", "--set", item])
    assert e.value.code == 2
    assert message in capsys.readouterr().err


def test_set_holds_a_constant_in_every_trial(tmp_path: Path) -> None:
    pytest.importorskip("optuna")
    tune.main(["--task", "ForcedLanding", "--trials", "1", "--cases", "1",
               "--params", "weave_angle", "--set", "weave_floor=55", "--out", str(tmp_path)])
    record = json.loads((tmp_path / "guidance_forcedlanding.json").read_text())
    assert record["held"] == {"weave_floor": 55.0}
    assert record["guidance"] == {**asdict(GUIDANCE["ForcedLanding"]), "weave_floor": 55.0}
