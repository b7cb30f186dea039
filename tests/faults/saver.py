"""Save checkpoints in a loop until killed (the subprocess of the kill sweep).

    python -m tests.faults.saver FOLDER SEED [naive]

Generation g fills every array and statistic with g, so a checkpoint mixing two saves is
detected. Before each file-system step of :func:`agents.checkpoint.write` it prints the
step's name (so the parent knows where a kill landed) and sleeps a random 0-2 ms to widen
the windows; after each completed save it prints ``saved g``. ``naive`` writes the files
in place instead (the way the old saves did), the control that shows the sweep can fail.
"""

from __future__ import annotations

import os
import shutil
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from agents import checkpoint

N_OBS = 26


def arrays_of(g: int) -> dict[str, dict[str, np.ndarray]]:
    return {
        "policy.npz": {"w0": np.full((256, 256), g, np.float32), "b0": np.full(256, g, np.float32)},
        "optimizer.npz": {"0.exp_avg": np.full((256, 256), g, np.float32)},
    }


def documents_of(g: int) -> dict[str, Any]:
    rms = {"mean": [float(g)] * N_OBS, "var": [1.0] * N_OBS, "count": float(g)}
    return {"vecnormalize.json": {"task": "Stabilize", "obs_rms": rms, "generation": g}}


def generation(ck: checkpoint.Checkpoint) -> int:
    """The generation of a checkpoint; raises if its files come from different saves."""
    g = ck.num_timesteps
    gens = {int(a.flat[0]) for arrs in ck.arrays.values() for a in arrs.values()}
    gens |= {int(a.min()) for arrs in ck.arrays.values() for a in arrs.values()}
    gens |= {int(a.max()) for arrs in ck.arrays.values() for a in arrs.values()}
    gens.add(int(ck.documents["vecnormalize.json"]["generation"]))
    gens.add(int(ck.documents["vecnormalize.json"]["obs_rms"]["mean"][0]))
    if gens != {g}:
        raise AssertionError(f"{ck.path}: a checkpoint mixing generations {sorted(gens | {g})}")
    return g


def _instrument(rng: np.random.Generator) -> None:
    def wrap(name: str, fn: Any) -> Any:
        def inner(*args: Any, **kwargs: Any) -> Any:
            print(f"phase {name}", flush=True)
            time.sleep(rng.uniform(0.0, 0.002))
            return fn(*args, **kwargs)

        return inner

    checkpoint.os.rename = wrap("rename", os.rename)  # type: ignore[attr-defined]
    checkpoint.os.fsync = wrap("fsync", os.fsync)  # type: ignore[attr-defined]
    checkpoint.shutil.rmtree = wrap("rmtree", shutil.rmtree)  # type: ignore[attr-defined]


def naive_write(path: Path, manifest: dict[str, Any], arrays: dict[str, Any],
                documents: dict[str, Any]) -> None:
    """Overwrite each file in place, the manifest last (no temporary copy, no swap)."""
    import hashlib
    import io
    import json

    path.mkdir(parents=True, exist_ok=True)
    blobs = {}
    for name, arrs in arrays.items():
        buf = io.BytesIO()
        np.savez(buf, **arrs)
        blobs[name] = buf.getvalue()
    for name, doc in documents.items():
        blobs[name] = json.dumps(doc).encode()
    files = {n: hashlib.sha256(b).hexdigest() for n, b in blobs.items()}
    blobs[checkpoint.MANIFEST] = json.dumps(
        {**manifest, "format": checkpoint.FORMAT, "files": files}).encode()
    for name, data in blobs.items():
        with open(path / name, "wb") as f:
            for k in range(0, len(data), 65536):
                f.write(data[k : k + 65536])
                f.flush()
                os.fsync(f.fileno())


def main() -> None:
    folder, seed = Path(sys.argv[1]), int(sys.argv[2])
    write = naive_write if sys.argv[3:] == ["naive"] else checkpoint.write
    rng = np.random.default_rng(seed)
    target = folder / "model"
    try:
        g = generation(checkpoint.read(target)) + 1
    except FileNotFoundError:
        g = 1
    _instrument(rng)
    while True:
        write(target, {"task": "Stabilize", "num_timesteps": g, "config": {}},
                         arrays_of(g), documents_of(g))
        print(f"saved {g}", flush=True)
        g += 1


if __name__ == "__main__":
    main()
