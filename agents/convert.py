"""Convert pickle checkpoints (SB3 ``model.zip`` + ``vecnormalize.pkl``) to plain data.

    python -m agents.convert RUN [RUN ...] --trusted [--remove-pickles]

Reading a pickle checkpoint runs code from it, which is why the project's loaders refuse
them; this converter is the one place that reads them, and only with ``--trusted`` (for
files you made yourself or got from someone you trust). Each run folder's
``model.zip``/``vecnormalize.pkl`` becomes ``RUN/model/`` and those of ``best/`` and
``checkpoints/step_N/`` are converted in place; the weights and statistics are copied bit
for bit, and the converted policy is checked to give the same actions as the original.
"""

from __future__ import annotations

import argparse
import json
import pickle
import sys
from pathlib import Path
from typing import Any

import numpy as np

from . import checkpoint, sb3_state
from .config import PPOConfig


def _legacy_pairs(run: Path) -> list[tuple[Path, Path]]:
    """(folder holding model.zip + vecnormalize.pkl, destination checkpoint folder)."""
    pairs = []
    if (run / "model.zip").exists():
        pairs.append((run, run / "model"))
    for sub in [run / "best", *sorted((run / "checkpoints").glob("step_*"))]:
        if (sub / "model.zip").exists() and not (sub / checkpoint.MANIFEST).exists():
            pairs.append((sub, sub))
    return pairs


def convert_one(src: Path, dest: Path, config: PPOConfig, seed: int) -> float:
    """Convert one pickle checkpoint; returns the largest action difference (0 expected)."""
    from stable_baselines3 import PPO

    from .ppo import PPOPolicy

    for f in checkpoint.LEGACY:
        if not (src / f).exists():
            raise FileNotFoundError(f"{src}: no {f}")
    model = PPO.load(src / "model.zip", device="cpu")  # runs code from the file (trusted)
    with open(src / "vecnormalize.pkl", "rb") as fh:
        vn = pickle.load(fh)  # likewise
    obs_space, _ = sb3_state.spaces(config)
    if model.observation_space.shape != obs_space.shape:
        raise ValueError(f"{src}: observation shape {model.observation_space.shape}, "
                         f"the config's task has {obs_space.shape}")
    if np.shape(vn.obs_rms.mean) != obs_space.shape:
        raise ValueError(f"{src}: vecnormalize.pkl is for observations of shape "
                         f"{np.shape(vn.obs_rms.mean)}, not {obs_space.shape}")
    sb3_state.save(dest, model, vn, config, seed)
    # the same actions from the original and the converted policy, bit for bit
    old = PPOPolicy(model, vn.obs_rms, vn.clip_obs, vn.epsilon,
                    config.residual_scale if config.residual else None, config.task)
    new = PPOPolicy.load(dest)
    rng = np.random.default_rng(0)
    obs = rng.uniform(-3.0, 3.0, (256, obs_space.shape[0]))
    a_old = np.array([old.predict(o)[0] for o in obs]) if config.residual else old.predict(obs)[0]
    a_new = np.array([new.predict(o)[0] for o in obs]) if config.residual else new.predict(obs)[0]
    return float(np.max(np.abs(a_old - a_new)))


def convert_run(run: str | Path, remove_pickles: bool = False) -> list[Path]:
    run = Path(run)
    cfg_path = run / "config.json"
    if not cfg_path.exists():
        raise FileNotFoundError(f"{run}: no config.json (the config of the run is needed)")
    meta: dict[str, Any] = json.loads(cfg_path.read_text())
    config = PPOConfig.from_dict(meta["config"])
    seed = int(meta.get("seed", 0))
    pairs = _legacy_pairs(run)
    if not pairs:
        raise FileNotFoundError(f"{run}: no model.zip to convert")
    done = []
    for src, dest in pairs:
        diff = convert_one(src, dest, config, seed)
        if diff != 0.0:
            raise RuntimeError(f"{src}: converted policy differs by {diff} in its actions")
        if remove_pickles:
            for f in checkpoint.LEGACY:
                (src / f).unlink()
        print(f"{src} -> {dest} (actions identical)")
        done.append(dest)
    return done


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", help="run folders holding model.zip and vecnormalize.pkl")
    p.add_argument("--trusted", action="store_true",
                   help="required: you trust these files (reading them runs code from them)")
    p.add_argument("--remove-pickles", action="store_true",
                   help="delete model.zip and vecnormalize.pkl once converted and checked")
    args = p.parse_args(argv)
    if not args.trusted:
        p.error("reading a pickle checkpoint runs code from it; pass --trusted if you trust "
                "these files")
    try:
        for run in args.runs:
            convert_run(run, args.remove_pickles)
    except (OSError, ValueError, RuntimeError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
