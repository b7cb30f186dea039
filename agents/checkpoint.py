"""Checkpoints that load without running code from the file, written atomically.

A checkpoint is a folder of plain data::

    checkpoint.json     the manifest: format, task, timesteps, the PPOConfig, the spaces,
                        an optional evaluation score, and the SHA-256 of every other file
    policy.npz          policy weights (the torch state_dict as arrays)
    optimizer.npz       optimizer state, for resuming (its hyperparameters in the manifest)
    vecnormalize.json   observation and return normalisation statistics

Arrays are read with ``np.load(allow_pickle=False)`` and documents with ``json``, so a
file cannot carry code; a file whose hash disagrees with the manifest is refused.

Saving builds a complete folder beside the target (``.NAME.tmp-PID-N``), fsyncs it, then
swaps it in with two renames (target -> ``.NAME.prev``, new -> target) and removes
``.NAME.prev``. At every instant the target or ``.NAME.prev`` is a complete checkpoint, so a
SIGKILL at any moment loses at most the save in progress, and :func:`read` falls back to
``.NAME.prev``. SIGINT is deferred while a checkpoint is written.

This module needs numpy only (the torch side is :mod:`agents.sb3_state`).
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import itertools
import json
import math
import os
import shutil
import signal
import threading
import time
import warnings
import zipfile
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

FORMAT = "alsr-checkpoint/1"
MANIFEST = "checkpoint.json"
REQUIRED = ("policy.npz", "vecnormalize.json")
LEGACY = ("model.zip", "vecnormalize.pkl")
_counter = itertools.count()


class CheckpointError(ValueError):
    """A checkpoint that exists but cannot be used (incomplete, corrupt, unsafe, mismatched)."""


@dataclass
class Checkpoint:
    """A verified checkpoint read from ``path``."""

    path: Path
    manifest: dict[str, Any]
    arrays: dict[str, dict[str, np.ndarray]]
    documents: dict[str, Any]
    notes: list[str] = field(default_factory=list)

    @property
    def task(self) -> str:
        return str(self.manifest["task"])

    @property
    def num_timesteps(self) -> int:
        return int(self.manifest["num_timesteps"])


# ------------------------------------------------------------------ signals
class _Deferred:
    def __init__(self) -> None:
        self.hits = 0


class InterruptGuard:
    """SIGINT policy of a training run (see :func:`interrupt_guard`)."""

    def __init__(self) -> None:
        self.hits = 0
        self.stopping = False  # once set, interrupts are only counted
        self.pending = False  # the first interrupt came during a save


_guard: InterruptGuard | None = None
_saving = 0


def _in_main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


@contextlib.contextmanager
def interrupt_guard() -> Iterator[InterruptGuard]:
    """The first Ctrl-C raises KeyboardInterrupt (held until a checkpoint being written is
    complete); later ones, and any once ``guard.stopping`` is set, are only counted, so
    the final save always finishes."""
    global _guard
    g = InterruptGuard()
    if not _in_main_thread() or _guard is not None:
        yield g
        return

    def handler(signum: int, frame: Any) -> None:
        g.hits += 1
        if g.hits == 1 and not g.stopping:
            if _saving:
                g.pending = True
                return
            raise KeyboardInterrupt
        print("\ninterrupt received: finishing the checkpoint first (kill -9 is safe too: "
              "the previous checkpoint is kept)", flush=True)

    old = signal.signal(signal.SIGINT, handler)
    _guard = g
    try:
        yield g
    finally:
        _guard = None
        signal.signal(signal.SIGINT, old)


@contextlib.contextmanager
def sigint_deferred(reraise: bool = True, what: str = "a checkpoint") -> Iterator[_Deferred]:
    """Hold SIGINT while the block runs; re-raise it afterwards if ``reraise``.

    Inside :func:`interrupt_guard` the guard decides; outside the main thread (where
    Python cannot set handlers) this does nothing.
    """
    global _saving
    d = _Deferred()
    if _guard is not None or _saving or not _in_main_thread():
        g = _guard
        _saving += 1
        try:
            yield d
        finally:
            _saving -= 1
        if g is not None and g.pending and not _saving:
            g.pending = False
            if not g.stopping:
                raise KeyboardInterrupt
        return

    def handler(signum: int, frame: Any) -> None:
        d.hits += 1
        print(f"\ninterrupt received while writing {what}; it is finished first "
              "(kill -9 is safe too: the previous checkpoint is kept)", flush=True)

    old = signal.signal(signal.SIGINT, handler)
    _saving += 1
    try:
        yield d
    finally:
        _saving -= 1
        signal.signal(signal.SIGINT, old)
    if d.hits and reraise:
        raise KeyboardInterrupt


# ------------------------------------------------------------ atomic files
def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write_bytes_atomic(path: str | Path, data: bytes) -> None:
    """Write ``path`` through a temporary file in its folder, fsync, ``os.replace``."""
    path = Path(path)
    tmp = path.parent / f".{path.name}.tmp-{os.getpid()}-{next(_counter)}"
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    _fsync_dir(path.parent)


def write_json_atomic(path: str | Path, doc: Any) -> None:
    write_bytes_atomic(path, (json.dumps(doc, indent=1, allow_nan=False) + "\n").encode())


def _npz_bytes(arrays: Mapping[str, np.ndarray]) -> bytes:
    buf = io.BytesIO()
    for name, a in arrays.items():
        if np.asarray(a).dtype.hasobject:
            raise TypeError(f"array {name!r} has dtype object; only numeric arrays are stored")
    np.savez(buf, **{k: np.asarray(v) for k, v in arrays.items()})  # type: ignore[arg-type]
    return buf.getvalue()


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


# -------------------------------------------------------------------- write
def prev_path(path: Path) -> Path:
    return path.parent / f".{path.name}.prev"


def write(
    path: str | Path,
    manifest: Mapping[str, Any],
    arrays: Mapping[str, Mapping[str, np.ndarray]],
    documents: Mapping[str, Any],
) -> Path:
    """Write a checkpoint folder at ``path`` atomically (see the module docstring).

    ``arrays`` maps ``*.npz`` file names to their arrays, ``documents`` maps ``*.json``
    file names to JSON-serialisable values; the manifest gets the format and the hashes.
    """
    path = Path(path)
    missing = [f for f in REQUIRED if f not in arrays and f not in documents]
    if missing:
        raise ValueError(f"a checkpoint needs {missing}")
    blobs: dict[str, bytes] = {name: _npz_bytes(a) for name, a in arrays.items()}
    for name, doc in documents.items():
        blobs[name] = (json.dumps(doc, indent=1, allow_nan=False) + "\n").encode()
    man = {**manifest, "format": FORMAT, "saved": time.strftime("%Y-%m-%dT%H:%M:%S"),
           "files": {name: _sha256(b) for name, b in blobs.items()}}
    blobs[MANIFEST] = (json.dumps(man, indent=1, allow_nan=False) + "\n").encode()
    path.parent.mkdir(parents=True, exist_ok=True)
    with sigint_deferred(what=f"the checkpoint {path}"):
        for stale in path.parent.glob(f".{path.name}.tmp-*"):
            shutil.rmtree(stale, ignore_errors=True)
        tmp = path.parent / f".{path.name}.tmp-{os.getpid()}-{next(_counter)}"
        tmp.mkdir()
        for name, data in blobs.items():  # the manifest last: it commits the folder
            with open(tmp / name, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
        _fsync_dir(tmp)
        prev = prev_path(path)
        if path.exists():
            if _problem(path) is None:
                shutil.rmtree(prev, ignore_errors=True)
                os.rename(path, prev)
            else:  # a broken target: keep .prev, the last good one
                shutil.rmtree(path)
        os.rename(tmp, path)
        _fsync_dir(path.parent)
        shutil.rmtree(prev, ignore_errors=True)
    return path


# --------------------------------------------------------------------- read
def _problem(path: Path) -> str | None:
    """Why ``path`` is not a complete checkpoint (None if it is one)."""
    try:
        _read_one(path)
    except (OSError, CheckpointError) as e:
        return str(e)
    return None


def _read_one(path: Path) -> Checkpoint:
    if not path.is_dir():
        raise FileNotFoundError(f"{path}: no such checkpoint folder")
    mpath = path / MANIFEST
    if not mpath.exists():
        legacy = [f for f in LEGACY if (path / f).exists()]
        if legacy:
            raise CheckpointError(
                f"{path} holds a pickle checkpoint ({', '.join(legacy)}), which can run code "
                "when loaded; it is not read. Convert a file you trust with "
                f"`python -m agents.convert {path} --trusted` (see docs/checkpoints.md)"
            )
        raise FileNotFoundError(f"{path}: no {MANIFEST} (not a checkpoint, or incomplete)")
    try:
        man = json.loads(mpath.read_bytes())
    except (ValueError, UnicodeDecodeError) as e:
        raise CheckpointError(f"{mpath}: not valid JSON ({e})") from None
    if not isinstance(man, dict) or man.get("format") != FORMAT:
        got = man.get("format") if isinstance(man, dict) else type(man).__name__
        raise CheckpointError(f"{mpath}: format {got!r}, expected {FORMAT!r}")
    for key, kind in (("task", str), ("num_timesteps", int), ("files", dict), ("config", dict)):
        if not isinstance(man.get(key), kind) or isinstance(man.get(key), bool):
            raise CheckpointError(f"{mpath}: {key!r} missing or not a {kind.__name__}")
    files: dict[str, Any] = man["files"]
    for f in REQUIRED:
        if f not in files:
            raise CheckpointError(f"{mpath}: lists no {f}")
    arrays: dict[str, dict[str, np.ndarray]] = {}
    documents: dict[str, Any] = {}
    for name, digest in files.items():
        if not isinstance(name, str) or "/" in name or name.startswith("."):
            raise CheckpointError(f"{mpath}: bad file name {name!r}")
        fpath = path / name
        if not fpath.exists():
            raise CheckpointError(f"{path}: {name} is missing (an incomplete checkpoint)")
        data = fpath.read_bytes()
        if _sha256(data) != digest:
            raise CheckpointError(
                f"{fpath}: contents do not match the manifest (corrupt, truncated or replaced)"
            )
        if name.endswith(".npz"):
            arrays[name] = _load_npz(fpath, data)
        elif name.endswith(".json"):
            try:
                documents[name] = json.loads(data)
            except (ValueError, UnicodeDecodeError) as e:
                raise CheckpointError(f"{fpath}: not valid JSON ({e})") from None
        else:
            raise CheckpointError(f"{mpath}: unsupported file type {name!r}")
    return Checkpoint(path, man, arrays, documents)


def _load_npz(fpath: Path, data: bytes) -> dict[str, np.ndarray]:
    if data[:1] == b"\x80":  # the pickle protocol-2+ opcode
        raise CheckpointError(f"{fpath}: is a pickle, which can run code; refused")
    if data[:4] != b"PK\x03\x04" and data[:4] != b"PK\x05\x06":
        raise CheckpointError(f"{fpath}: not a readable .npz (not a zip archive)")
    try:
        with np.load(io.BytesIO(data), allow_pickle=False) as z:
            out = {k: z[k] for k in z.files}
    except ValueError as e:
        if "allow_pickle" in str(e) or "Object arrays" in str(e):
            raise CheckpointError(
                f"{fpath}: holds pickled Python objects, which can run code; refused"
            ) from None
        raise CheckpointError(f"{fpath}: not a readable .npz ({e})") from None
    except (OSError, zipfile.BadZipFile, EOFError) as e:
        raise CheckpointError(f"{fpath}: not a readable .npz ({e})") from None
    for k, a in out.items():
        if a.dtype.kind not in "fiub":
            raise CheckpointError(f"{fpath}: array {k!r} has dtype {a.dtype}, expected numbers")
        if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
            raise CheckpointError(f"{fpath}: array {k!r} is not finite")
    return out


def read(path: str | Path) -> Checkpoint:
    """Read and verify the checkpoint at ``path``, falling back to ``.NAME.prev``.

    Raises FileNotFoundError when there is none, CheckpointError (a ValueError) when what
    is there cannot be used; the message says which files and why.
    """
    path = Path(path)
    prev = prev_path(path)
    try:
        return _read_one(path)
    except (OSError, CheckpointError) as e:
        first = e
    if prev.is_dir():
        try:
            ck = _read_one(prev)
        except (OSError, CheckpointError) as e:
            raise CheckpointError(f"{first}; and the previous copy: {e}") from None
        note = f"{path}: {first}; using the previous complete checkpoint {prev}"
        warnings.warn(note, stacklevel=2)
        ck.notes.append(note)
        return ck
    raise first


def score_of(path: str | Path) -> float:
    """The evaluation score recorded in a checkpoint, -inf if none can be read."""
    try:
        ck = read(path)
    except (OSError, CheckpointError):
        return -math.inf
    s = ck.manifest.get("score")
    return float(s) if isinstance(s, (int, float)) and math.isfinite(s) else -math.inf


def candidates(run: Path) -> list[Path]:
    """The checkpoints a run folder may resume from: ``model/`` and ``checkpoints/*``."""
    out = [run / "model"]
    ck = run / "checkpoints"
    if ck.is_dir():
        names = {p.name for p in ck.iterdir() if not p.name.startswith(".")}
        names |= {p.name[1:-5] for p in ck.glob(".*.prev")}
        out += [ck / n for n in sorted(names)]
    return out


def latest(folder: str | Path) -> Checkpoint:
    """The newest usable checkpoint of a run folder (or the checkpoint ``folder`` itself).

    Unusable candidates are skipped with a note; when none is usable the error lists each
    candidate and why.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder}: no such folder to resume from")
    if (folder / MANIFEST).exists() or prev_path(folder).is_dir():
        return read(folder)
    found: list[Checkpoint] = []
    why: list[str] = []
    for c in candidates(folder):
        if not c.exists() and not prev_path(c).exists():
            continue
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                found.append(read(c))
        except (OSError, CheckpointError) as e:
            why.append(str(e))
    if not found:
        legacy = [f for f in LEGACY if (folder / f).exists()]
        if legacy and not why:
            _read_one(folder)  # raises the legacy-format message
        detail = "; ".join(why) if why else "no model/ or checkpoints/ folder"
        raise FileNotFoundError(f"{folder}: no usable checkpoint to resume from ({detail})")
    best = max(found, key=lambda c: c.num_timesteps)
    best.notes += [f"skipped: {w}" for w in why]
    return best
