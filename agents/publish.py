"""Copy finished training runs into ``checkpoints/v1/`` and record their published metrics.

    python -m agents.publish runs/v1/ppo_stabilize_s0 runs/v1/residual_landing_s2 ...
        [--dest checkpoints/v1] [--which best]

For each run: its checkpoint ``best/`` (the best on the v1 validation split during
training; ``--which model``: the final one) as ``model/`` (plain data, see
docs/checkpoints.md), its ``config.json`` (config, seed, wall clock, throughput, with the
env version and which checkpoint was shipped added) and ``learning_curve.csv`` are
copied to ``DEST/<run name>/``; every run is checked before anything is written; the
shipped model is scored on 20 light-turbulence cases of the validation split and the
figures go to ``DEST/published.json``, which ``tests/training`` checks. A run whose
``config.json`` records other package versions than this install's, or none, is shipped
with a warning naming them: its training may not reproduce here. (The first
release's checkpoints in ``checkpoints/`` were published from ``model/`` on the v0 set.)
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

from alsr_gym import ENV_VERSION
from alsr_gym.evaluation import evaluate_batch, summarize

from .ppo import PPOPolicy
from .provenance import version_differences

FILES = ("config.json", "learning_curve.csv")
CASES = 20
LEVEL = "light"
SET = ("v1", "validation")


def check_run(run: Path, which: str = "model") -> None:
    """Raise unless ``run`` is a finished run folder with a usable ``which`` checkpoint."""
    if not run.is_dir():
        raise FileNotFoundError(f"{run}: no such run folder")
    for f in FILES:
        if not (run / f).exists():
            raise FileNotFoundError(f"{run}: no {f}")
    PPOPolicy.load(run, which=which)  # verifies run/<which> (hashes, task, shapes)


def publish(runs: list[str], dest: str | Path = "checkpoints/v1",
            which: str = "best") -> dict[str, dict[str, object]]:
    from . import checkpoint

    if not runs:
        raise ValueError("no runs to publish")
    srcs = [Path(r) for r in runs]
    for src in srcs:
        check_run(src, which)
    dest = Path(dest)
    dest.mkdir(exist_ok=True)
    path = dest / "published.json"
    published = json.loads(path.read_text()) if path.exists() else {}
    for src in srcs:
        out = dest / src.name
        ck = checkpoint.read(src / which)
        with tempfile.TemporaryDirectory(dir=dest, prefix=f".{src.name}.tmp-") as tmp:
            stage = Path(tmp) / src.name
            stage.mkdir()
            for f in FILES:
                shutil.copy2(src / f, stage / f)
            meta = json.loads((stage / "config.json").read_text())
            meta.setdefault("env_version", ENV_VERSION)
            meta["shipped"] = (f"{which}/ of the run (at {ck.num_timesteps} steps"
                               + (", the best on the v1 validation split)" if which == "best"
                                  else ", the final one)"))
            checkpoint.write_json_atomic(stage / "config.json", meta)
            checkpoint.write(stage / "model", ck.manifest, ck.arrays, ck.documents)
            old = dest / f".{src.name}.old"
            shutil.rmtree(old, ignore_errors=True)
            if out.exists():
                os.rename(out, old)
            os.rename(stage, out)
            shutil.rmtree(old, ignore_errors=True)
        differs = version_differences(meta)
        if differs:
            # shipped all the same (its evaluation reproduces from the weights), but its
            # training, by its config and seed, gives another agent on this install
            print(f"warning: {src.name}: its training may not reproduce on this install "
                  f"({'; '.join(differs)})", file=sys.stderr)
        pol = PPOPolicy.load(out)
        task = ck.task
        s = summarize(evaluate_batch(pol, task, LEVEL, CASES, set_version=SET[0], split=SET[1]))
        published[src.name] = {"task": task, "turbulence": LEVEL, "cases": CASES,
                               "success": s.success, "return": s.metrics["return"][0],
                               "env_version": ENV_VERSION, "evaluation_set": " ".join(SET)}
        print(f"{src.name}: success {s.success:.2f}, return {s.metrics['return'][0]:.2f}")
        text = json.dumps(published, indent=1, sort_keys=True)
        checkpoint.write_bytes_atomic(path, text.encode())
    return published


def rescore(dest: str | Path, only: str | None = None) -> dict[str, dict[str, object]]:
    """Re-evaluate the entries of ``DEST/published.json`` (those whose name starts with
    ``only``, e.g. ``residual``) on the cases and env version each records, and rewrite
    their figures: for when something a checkpoint flies with changed (the residual
    agents' LQR base)."""
    from alsr_gym import ENV_PRESETS

    from . import checkpoint

    path = Path(dest) / "published.json"
    published = json.loads(path.read_text())
    for name, e in sorted(published.items()):
        if only is not None and not name.startswith(only):
            continue
        version = str(e["env_version"])
        set_version, _, split = str(e.get("evaluation_set", "v0")).partition(" ")
        pol = PPOPolicy.load(Path(dest) / name, base_preset=ENV_PRESETS[version])
        s = summarize(evaluate_batch(pol, str(e["task"]), str(e["turbulence"]),
                                     int(e["cases"]), version=version,
                                     set_version=set_version, split=split or None))
        print(f"{name}: success {e['success']:.2f} -> {s.success:.2f}, return "
              f"{e['return']:.2f} -> {s.metrics['return'][0]:.2f}")
        e["success"], e["return"] = s.success, s.metrics["return"][0]
    checkpoint.write_bytes_atomic(path, json.dumps(published, indent=1, sort_keys=True).encode())
    return published


def main(argv: list[str] | None = None) -> int:
    import argparse

    p = argparse.ArgumentParser(prog="agents.publish", description=__doc__.splitlines()[0],
                                usage="python -m agents.publish RUN [RUN ...] [--dest DIR] "
                                "[--which best|model]")
    p.add_argument("runs", nargs="*")
    p.add_argument("--dest", default="checkpoints/v1")
    p.add_argument("--which", default="best", choices=("best", "model"))
    p.add_argument("--rescore", action="store_true",
                   help="re-evaluate DEST/published.json's entries (RUN: name prefixes)")
    try:
        args = p.parse_args(sys.argv[1:] if argv is None else argv)
    except SystemExit as e:
        return int(e.code or 0)
    if args.rescore:
        try:
            for prefix in args.runs or [None]:
                rescore(args.dest, prefix)
        except (OSError, ValueError, KeyError) as e:
            print(f"agents.publish: error: {e}", file=sys.stderr)
            return 2
        return 0
    if not args.runs:
        print("usage: python -m agents.publish RUN [RUN ...] [--dest DIR] [--which best|model]",
              file=sys.stderr)
        return 2
    try:
        publish(args.runs, args.dest, args.which)
    except (OSError, ValueError) as e:
        print(f"agents.publish: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
