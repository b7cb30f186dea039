"""How far the residual agents moved from their base: the size of their corrections.

    python -m agents.residual_sizes --out results/residual

Flies each shipped residual agent (``checkpoints/v1/residual_<task>_s<seed>``) and an
untrained network of its configuration (the same architecture and initial log std, fresh
weights) over ``--cases`` cases of the v1 validation split per task at ``--level``
turbulence, deterministic, and records at every step the base controller's action and the
scaled correction added to it (:func:`correction_sizes`). Writes
``residual_sizes.md`` and ``residual_sizes.json``: per task, the median and 95th
percentile of |correction| and of |base action| over the steps (in the action's [-1, 1]
units, the mean over the seven controls), the ratio of their sums, the success, and the
policy's log std against the untrained network's. With ``--noise SD ...``, also whether
corrections of such sizes change outcomes at all (:func:`outcome_flips`): the base flown
with seeded Gaussian noise of each SD added to its actions (0.041 is the residual's
exploration noise in training, 0.3 x exp(-2)), the cases won and lost against the base
alone; ``--hold K`` holds each draw K control steps (correlated noise), ``--no-sizes``
flies only the noise runs. The test split is never flown.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from alsr_gym.evaluation import evaluate_batch

from .ppo import PPOPolicy

TASKS = ("Stabilize", "Recovery", "Landing", "ForcedLanding")


class _Recorder:
    """A residual :class:`PPOPolicy` that keeps each step's base action and correction;
    it acts exactly as the policy does."""

    batched = True

    def __init__(self, policy: PPOPolicy) -> None:
        if policy.base is None or policy.residual_scale is None:
            raise ValueError("correction_sizes: not a residual policy")
        self.policy = policy
        self.base: list[np.ndarray] = []
        self.correction: list[np.ndarray] = []

    def reset(self) -> None:
        self.policy.reset()

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        p = self.policy
        assert p.base is not None and p.residual_scale is not None
        a = p.network_action(obs, episode_start, deterministic)
        base, _ = p.base.predict(obs, None, episode_start)
        correction = p.residual_scale * a  # as PPOPolicy.predict forms it (float32)
        self.base.append(np.asarray(base, dtype=float))
        self.correction.append(np.asarray(correction, dtype=float))
        return np.asarray(np.clip(base + correction, -1.0, 1.0), dtype=np.float32), state


def correction_sizes(policy: PPOPolicy, task: str, level: str, n_cases: int,
                     split: str = "validation") -> dict[str, Any]:
    """Fly ``policy`` (residual) over ``n_cases`` cases of ``split`` (v1) at ``level``:
    ``correction`` and ``base`` (each {"median", "p95"}: per control, of the absolute
    values over every step), ``ratio`` (sum of |correction| over sum of |base|),
    ``success`` and ``steps``."""
    rec = _Recorder(policy)
    res = evaluate_batch(rec, task, [level], n_cases, split=split, set_version="v1")
    base, corr = np.concatenate(rec.base), np.concatenate(rec.correction)

    def stats(v: np.ndarray) -> dict[str, list[float]]:
        return {"median": np.median(np.abs(v), axis=0).round(4).tolist(),
                "p95": np.percentile(np.abs(v), 95, axis=0).round(4).tolist()}

    return {"correction": stats(corr), "base": stats(base),
            "ratio": float(np.abs(corr).sum() / max(np.abs(base).sum(), 1e-12)),
            "success": float(np.mean([bool(r["success"]) for r in res])),
            "steps": int(len(base))}


class _Noisy:
    """The residual's base with seeded Gaussian noise of ``sd`` added to its actions, a
    fresh draw every ``hold`` steps (1: white; more: held, so correlated in time)."""

    batched = True

    def __init__(self, task: str, sd: float, seed: int, hold: int = 1) -> None:
        from .residual import lqr_base

        if not isinstance(hold, int) or isinstance(hold, bool) or hold < 1:
            raise ValueError(f"hold must be an int >= 1 (steps), got {hold!r}")
        self.base = lqr_base(task)
        self.sd = float(sd)
        self.hold = hold
        self.rng = np.random.default_rng(seed)
        self._noise: np.ndarray | None = None
        self._step = 0

    def reset(self) -> None:
        self.base.reset()
        self._noise, self._step = None, 0

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        a, _ = self.base.predict(obs, None, episode_start)
        a = np.asarray(a, dtype=float)
        if self.sd <= 0:
            return np.asarray(a, dtype=np.float32), state
        if self._noise is None or self._noise.shape != a.shape or self._step % self.hold == 0:
            self._noise = self.sd * self.rng.standard_normal(a.shape)
        self._step += 1
        return np.asarray(np.clip(a + self._noise, -1.0, 1.0), dtype=np.float32), state


def outcome_flips(task: str, level: str, n_cases: int, sds: list[float],
                  seeds: tuple[int, ...] = (1, 2), hold: int = 1) -> list[dict[str, Any]]:
    """The base (LQR + EKF) over ``n_cases`` v1 validation cases at ``level``, alone and
    with Gaussian noise of each SD in ``sds`` (one seeded draw per seed in ``seeds``, held
    ``hold`` steps) added to its actions: each noisy run's success and the cases it won
    and lost against the base alone."""
    def fly(sd: float, seed: int) -> np.ndarray:
        res = evaluate_batch(_Noisy(task, sd, seed, hold), task, [level], n_cases,
                             split="validation", set_version="v1")
        return np.array([bool(r["success"]) for r in res])

    base = fly(0.0, 0)
    out = []
    for sd in sds:
        for seed in seeds:
            s = fly(sd, seed)
            out.append({"task": task, "sd": sd, "hold": hold, "seed": seed,
                        "base_success": float(base.mean()),
                        "success": float(s.mean()), "won": int((s & ~base).sum()),
                        "lost": int((~s & base).sum())})
    return out


def untrained_like(policy: PPOPolicy, seed: int) -> PPOPolicy:
    """A copy of ``policy`` whose network has fresh weights (torch seed ``seed``): its
    architecture, initial log std, observation normalisation and base are kept."""
    import copy

    import torch

    fresh = copy.copy(policy)
    torch.manual_seed(seed)
    fresh.model = type(policy.model)(**policy.model._get_constructor_parameters())
    fresh.model.set_training_mode(False)
    return fresh


def _log_std(policy: PPOPolicy) -> float:
    return float(policy.model.log_std.detach().numpy().mean())


def _mean(v: list[float]) -> float:
    return float(np.mean(v))


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--tasks", nargs="+", default=list(TASKS), choices=TASKS)
    p.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2, 3, 4])
    p.add_argument("--level", default="moderate")
    p.add_argument("--cases", type=int, default=20)
    p.add_argument("--checkpoints", default="checkpoints/v1")
    p.add_argument("--noise", nargs="*", type=float, default=[],
                   help="SDs of the noise added to the base (outcome_flips)")
    p.add_argument("--hold", type=int, default=1,
                   help="control steps each noise draw is held (1: white noise)")
    p.add_argument("--no-sizes", action="store_true",
                   help="only the noise runs (no checkpoints flown)")
    p.add_argument("--out", default="runs/residual_sizes")
    a = p.parse_args(argv)
    args = argv if argv is not None else sys.argv[1:]
    t0 = time.time()
    rows: list[dict[str, Any]] = []
    for task in a.tasks if not a.no_sizes else []:
        for seed in a.seeds:
            policy = PPOPolicy.load(f"{a.checkpoints}/residual_{task.lower()}_s{seed}")
            for kind, pol in (("trained", policy), ("untrained", untrained_like(policy, seed))):
                r = correction_sizes(pol, task, a.level, a.cases)
                rows.append({"task": task, "seed": seed, "network": kind,
                             "log_std": _log_std(pol), **r})
                print(f"{task} s{seed} {kind}: |correction| median "
                      f"{_mean(r['correction']['median']):.4f}, success {r['success']:.2f} "
                      f"({time.time() - t0:.0f} s)", flush=True)
    flips = [f for task in a.tasks
             for f in outcome_flips(task, a.level, a.cases, a.noise, hold=a.hold)]
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "residual_sizes.json").write_text(json.dumps(
        {"level": a.level, "cases": a.cases, "split": "v1 validation", "rows": rows,
         "noise": flips}, indent=1))
    lines = [
        "# Residual PPO: how large its corrections are",
        "",
        f"{a.cases} v1 validation cases per task at {a.level} turbulence, deterministic; "
        f"`python -m agents.residual_sizes {' '.join(args)}`; "
        f"{time.time() - t0:.0f} s. "
        "The correction: the scaled network action added to the base (LQR + EKF) action, "
        "in the action's [-1, 1] units; each size the mean over the seven controls of the "
        "per-control median (or 95th percentile) of the absolute value over every step, "
        "then the mean over the seeds. The untrained network: the same configuration with "
        "fresh weights (`untrained_like`).",
    ] if rows else [
        "# Residual PPO's base under noise",
        "",
        f"{a.cases} v1 validation cases per task at {a.level} turbulence; "
        f"`python -m agents.residual_sizes {' '.join(args)}`; {time.time() - t0:.0f} s.",
    ]
    if rows:
        lines += [
            "",
            "| task | network | seeds | correction, median / p95 | base action, median / "
            "p95 | sum of the corrections' sizes over the base's | log std | success |",
            "|---|---|---|---|---|---|---|---|",
        ]
    for task in a.tasks if rows else []:
        for kind in ("trained", "untrained"):
            sel = [r for r in rows if r["task"] == task and r["network"] == kind]
            med = np.mean([_mean(r["correction"]["median"]) for r in sel])
            p95 = np.mean([_mean(r["correction"]["p95"]) for r in sel])
            bmed = np.mean([_mean(r["base"]["median"]) for r in sel])
            bp95 = np.mean([_mean(r["base"]["p95"]) for r in sel])
            ratio = np.mean([r["ratio"] for r in sel])
            ls = [r["log_std"] for r in sel]
            succ = [r["success"] for r in sel]
            lines.append(
                f"| {task} | {kind} | {len(sel)} | {med:.4f} / {p95:.4f} | {bmed:.3f} / "
                f"{bp95:.3f} | {ratio:.3f} | {min(ls):.2f} to {max(ls):.2f} | "
                f"{min(succ):.2f} to {max(succ):.2f} |")
    if flips:
        lines += [
            "",
            ("Do corrections of these sizes change outcomes? " if rows else "")
            + "The base alone and with seeded "
            "Gaussian noise of each SD added to its actions, "
            + (f"a fresh draw every {a.hold} control steps" if a.hold > 1
               else "a fresh draw at every control step")
            + " (0.041: the residual's exploration noise in training); cases won / lost "
            "against the base:",
            "",
            "| task | base success | noise SD | held (steps) | seed | success | won | lost |",
            "|---|---|---|---|---|---|---|---|",
        ]
        lines += [f"| {f['task']} | {f['base_success']:.2f} | {f['sd']:g} | {f['hold']} | "
                  f"{f['seed']} | {f['success']:.2f} | {f['won']} | {f['lost']} |"
                  for f in flips]
    (out / "residual_sizes.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out / 'residual_sizes.md'}")


if __name__ == "__main__":
    main()
