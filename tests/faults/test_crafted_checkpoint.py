"""A crafted checkpoint whose pickle payload writes a marker file: loading it through every
project path refuses it with a clear error, and the payload never runs.

Positive controls first show that each payload is live (unpickling it the way the old
loaders did writes the marker).
"""

from __future__ import annotations

import base64
import io
import json
import pickle
import shutil
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from . import probes as P


class Payload:
    """Unpickling this runs code: it writes ``marker``."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self) -> tuple[Any, ...]:
        return (exec, (f"open({str(self.marker)!r}, 'w').write('payload ran')",))


def _legacy(folder: Path, marker: Path, run: Path | None = None) -> Path:
    """Old layout: vecnormalize.pkl a pickle, model.zip with SB3's serialised objects
    (with ``run``'s config.json and learning curve, as an old run folder had)."""
    import cloudpickle

    folder.mkdir(parents=True)
    for f in ("config.json", "learning_curve.csv"):
        if run is not None:
            shutil.copy2(run / f, folder / f)
    (folder / "vecnormalize.pkl").write_bytes(pickle.dumps(Payload(marker)))
    blob = base64.b64encode(cloudpickle.dumps(Payload(marker))).decode()
    data = {"policy_class": {":type:": "<class 'abc.ABCMeta'>", ":serialized:": blob}}
    with zipfile.ZipFile(folder / "model.zip", "w") as z:
        z.writestr("data", json.dumps(data))
        z.writestr("policy.pth", pickle.dumps(Payload(marker)))
    return folder


def _object_npz(marker: Path) -> bytes:
    buf = io.BytesIO()
    np.savez(buf, payload=np.array([Payload(marker)], dtype=object))
    return buf.getvalue()


def _new_format(fx: P.Fixtures, name: str, file: str, data: bytes) -> Path:
    run = fx.copy_run(name)
    for ck in [run / "model", run / "best", *(run / "checkpoints").iterdir()]:
        (ck / file).write_bytes(data)
        P.rehash(ck)  # a consistent manifest: only the loader can stop it
    return run


@pytest.fixture(scope="module")
def fx(tmp_path_factory: pytest.TempPathFactory) -> P.Fixtures:
    return P.build(Path(tmp_path_factory.mktemp("crafted")))


def _crafted(fx: P.Fixtures, marker: Path) -> dict[str, Path]:
    return {
        "legacy pickles": _legacy(fx.root / "legacy_payload", marker, fx.run),
        "object array in policy.npz": _new_format(fx, "obj_policy", "policy.npz",
                                                 _object_npz(marker)),
        "object array in optimizer.npz": _new_format(fx, "obj_opt", "optimizer.npz",
                                                    _object_npz(marker)),
        "pickle named policy.npz": _new_format(fx, "pkl_policy", "policy.npz",
                                              pickle.dumps(Payload(marker))),
    }


def test_the_payloads_are_live(tmp_path: Path) -> None:
    """Unpickled as the old loaders did, each payload writes its marker."""
    from stable_baselines3.common.save_util import json_to_data

    marker = tmp_path / "ran"
    legacy = _legacy(tmp_path / "legacy", marker)
    pickle.loads((legacy / "vecnormalize.pkl").read_bytes())
    assert marker.exists()
    marker.unlink()
    with zipfile.ZipFile(legacy / "model.zip") as z:
        json_to_data(z.read("data").decode())  # what PPO.load does with model.zip
    assert marker.exists()
    marker.unlink()
    np.load(io.BytesIO(_object_npz(marker)), allow_pickle=True)["payload"]
    assert marker.exists()


def _paths(fx: P.Fixtures, run: Path) -> dict[str, Callable[[], object]]:
    from agents import checkpoint, compare, publish, sb3_state

    def shelf() -> Path:
        d = fx.root / f"shelf_{run.name}"
        if not d.exists():
            d.mkdir()
            shutil.copytree(run, d / "ppo_stabilize")
        return d

    return {
        "PPOPolicy.load(run)": lambda: P.load(run),
        "PPOPolicy.load(run/model)": lambda: P.load(run / "model"),
        "checkpoint.latest(run)": lambda: checkpoint.latest(run),
        "sb3_state.to_sb3(run/model)": lambda: sb3_state.to_sb3(run / "model"),
        "train(resume=run)": lambda: P.resume_api(fx, run),
        "train.py --resume run": lambda: P.cli(fx, "--resume", str(run),
                                               out=str(fx.root / f"o_{run.name}")),
        "agents.compare": lambda: P.module_cli(compare.main, [
            "--out", str(fx.root / f"cmp_{run.name}"), "--checkpoints", str(shelf()),
            "--tasks", "Stabilize", "--levels", "none", "--cases", "1", "--no-plots",
            "--controllers", "ppo"]),
        "agents.publish": lambda: P.module_cli(publish.main, [str(run)]),
    }


REFUSED = r"pickle|refused|not a readable|no checkpoint|no usable checkpoint|no such"


def test_no_project_path_runs_the_payload(fx: P.Fixtures, tmp_path: Path) -> None:
    import re

    marker = tmp_path / "ran"
    tried = 0
    for what, run in _crafted(fx, marker).items():
        for path, call in _paths(fx, run).items():
            tried += 1
            with pytest.raises(P.CLEAR_TYPES) as err:
                try:
                    call()
                except P.CLEAR_TYPES:
                    raise
                else:
                    pytest.fail(f"{what} via {path}: accepted")
            assert re.search(REFUSED, str(err.value)), f"{what} via {path}: {err.value}"
            assert not marker.exists(), f"the payload ran: {what} via {path}"
    assert tried == 32
