"""baselines.wind: the study flies what it says and writes its tables."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("filterpy")

from baselines import wind
from baselines.controller import WIND_DESIGN


def test_the_variants_are_the_still_air_and_the_wind_design() -> None:
    tau, walk, initial = WIND_DESIGN["Landing"]
    v = wind.variants("Landing", "ekf")
    assert v["still-air design"] == {"wind_tau": 0.0, "wind_walk": 0.0, "wind_initial": 0.0}
    assert v["wind design"] == {"wind_tau": tau, "wind_walk": walk, "wind_initial": initial}
    assert wind.variants("Landing", "none")["wind design"] == {"wind_tau": tau}  # no filter


def test_the_study_writes_every_row(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(wind, "FLOWN", (("Landing", "none"),))
    monkeypatch.setattr(wind, "WINDS", {"still air": (0.0, 0.0, 0.0),
                                        "8 m/s headwind": (-8.0, 0.0, 0.0)})
    assert wind.main(["--cases", "2", "--out", str(tmp_path)]) == 0
    rec = json.loads((tmp_path / "wind_validation.json").read_text())
    assert len(rec["rows"]) == 4 and rec["split"] == "v1 validation"
    assert {r["wind"] for r in rec["rows"]} == {"still air", "8 m/s headwind"}
    md = (tmp_path / "wind_validation.md").read_text()
    assert md.count("| Landing | LQR (full state) |") == 2
    with pytest.raises(SystemExit):
        wind.main(["--cases", "0", "--out", str(tmp_path)])
