"""Train a PPO agent on an ALSR task.

    python train.py --task Recovery --timesteps 4000000 --seed 0 --out runs/recovery

Ctrl-C saves a checkpoint (OUT/model.zip); ``--resume OUT`` continues from it. The same
seed and config reproduce a run (single-threaded torch on the CPU).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys

from agents.config import CONFIGS


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", required=True, choices=sorted(CONFIGS))
    p.add_argument("--timesteps", type=int, default=None, help="default: the task config's")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--resume", default=None, help="folder of a checkpoint to continue")
    p.add_argument("--n-envs", type=int, default=None)
    p.add_argument("--residual", action="store_true", help="PPO on top of the LQR SAS")
    p.add_argument("--eval-freq", type=int, default=None)
    p.add_argument("--eval-cases", type=int, default=None)
    p.add_argument("--lr", type=float, default=None, help="learning rate")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=JSON",
        help="override any PPOConfig field, e.g. --set gamma=0.995",
    )
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--verbose", type=int, default=0)
    args = p.parse_args(argv)

    from agents.ppo import train

    cfg = CONFIGS[args.task]
    changes: dict[str, object] = {}
    if args.n_envs:
        changes["n_envs"] = args.n_envs
    if args.residual:
        changes["residual"] = True
    if args.eval_freq:
        changes["eval_freq"] = args.eval_freq
    if args.eval_cases:
        changes["eval_cases"] = args.eval_cases
    if args.lr:
        changes["learning_rate"] = args.lr
    for item in args.set:
        key, _, value = item.partition("=")
        if key not in {f.name for f in dataclasses.fields(cfg)}:
            p.error(f"unknown config field {key!r}")
        changes[key] = json.loads(value)
    if "net_arch" in changes:
        changes["net_arch"] = tuple(changes["net_arch"])  # type: ignore[arg-type]
    cfg = dataclasses.replace(cfg, **changes)  # type: ignore[arg-type]
    meta = train(
        cfg,
        args.seed,
        args.out,
        resume=args.resume,
        timesteps=args.timesteps,
        progress_bar=not args.no_progress,
        verbose=args.verbose,
    )
    print(
        json.dumps(
            {k: meta[k] for k in ("timesteps", "wall_clock_s", "env_steps_per_s", "interrupted")}
        )
    )
    return 130 if meta["interrupted"] else 0


if __name__ == "__main__":
    sys.exit(main())
