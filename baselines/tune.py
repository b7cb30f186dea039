"""Tune the landing guidance on the validation split (Optuna, TPE sampler, seeded).

    python -m baselines.tune --task Landing --trials 120 --cases 60 --out results/lqr
    python -m baselines.tune --task ForcedLanding --params weave_angle weave_floor ...

(``--params``: a second-stage study of those constants alone, the others held at the
shipped guidance's, as ``results/lqr/sturns/`` ran.)

Each trial flies the LQR + EKF with one :class:`~baselines.controller.LandingGuidance`
over ``--cases`` cases of the v1 validation split at light and moderate turbulence (one
batch: :func:`alsr_gym.evaluation.evaluate_batch`) and scores the mean success rate plus
a hundredth of a partial credit that guides the search while nothing succeeds: the share
of touchdown criteria met (sink rate, ground speed, distance), graded by how near each
came on ForcedLanding (:func:`alsr_gym.evaluation.touchdown_credit`). The test split is
never flown. Writes ``guidance_<task>.json`` (the best constants, the study's budget,
seed and wall clock, the command) and ``guidance_<task>.md`` (the ten best trials); the
constants shipped in :data:`baselines.controller.GUIDANCE` are that file's. Needs the
``tune`` extra (optuna).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from alsr_gym.evaluation import evaluate_batch, touchdown_credit

from .controller import GUIDANCE, LandingGuidance, LQRController

_DEG = math.pi / 180.0
LEVELS = ("light", "moderate")
# the search space: (low, high) per constant, per task
_LANDING: dict[str, tuple[float, float]] = {
    "approach_speed": (34.0, 46.0),
    "aim_short": (0.0, 160.0),
    "flare_time": (0.0, 4.0),
    "flare_height": (1.0, 12.0),
    "flare_target": (-3.0, 0.0),
    "flare_speed": (22.0, 36.0),
    "flare_pitch": (0.0, 12 * _DEG),
    "flare_ramp": (0.0, 3.0),
    "flare_tau_min": (0.4, 3.0),
}
SPACES: dict[str, dict[str, tuple[float, float]]] = {
    "Landing": _LANDING,
    # engine out: the speed is the guidance's (energy, between approach_speed and
    # speed_max; no slower than dive_speed below dive_height), the path stretched by a
    # leg stretch_angle off the bearing to the mark while the glide would overshoot, and
    # an attitude flare (the pitch reference rising at flare_rate to flare_pitch, the
    # collective cushion below cushion_height), S-turns while still high off the stretch
    "ForcedLanding": {
        "approach_speed": (32.0, 42.0), "aim_short": (0.0, 250.0),
        "flare_time": (0.0, 3.0), "flare_height": (3.0, 25.0),
        "flare_pitch": (0.0, 25 * _DEG), "flare_rate": (5 * _DEG, 45 * _DEG),
        "speed_rate": (0.5, 5.0), "dive_height": (0.0, 100.0), "dive_speed": (32.0, 46.0),
        "speed_max": (36.0, 60.0), "stretch_angle": (30 * _DEG, 100 * _DEG),
        "stretch_floor": (50.0, 250.0), "stretch_speed": (30.0, 42.0),
        "turn_rate": (0.05, 0.2), "final_height": (10.0, 80.0),
        "flare_collective": (0.0, 8 * _DEG), "flare_ramp": (0.05, 1.0),
        "cushion_height": (0.8, 5.0), "flare_sink_gain": (0.0, 0.12),
        "flare_tau_min": (0.5, 3.0),
        "weave_angle": (0.0, 35 * _DEG), "weave_floor": (20.0, 150.0),
        "weave_margin": (-0.2, 0.3),
    },
}


def score(task: str, guidance: LandingGuidance, cases: int, estimator: str = "ekf",
          split: str = "validation") -> tuple[float, dict[str, float]]:
    """Mean success over :data:`LEVELS` on ``cases`` cases of a v1 split, and per level."""
    ctrl = LQRController(task, estimator, guidance=guidance)
    res = evaluate_batch(ctrl, task, LEVELS, cases, set_version="v1", split=split)
    per = {lv: float(np.mean([r["success"] for r in res[k * cases:(k + 1) * cases]]))
           for k, lv in enumerate(LEVELS)}
    # partial credit, below one success: the share of the touchdown criteria met (sink
    # rate, ground speed, distance from the mark) over the episodes, graded on ForcedLanding
    return float(np.mean(list(per.values()))) + 0.01 * touchdown_credit(task, res), per


def study(task: str, trials: int, cases: int, seed: int, estimator: str,
          params: list[str] | None = None, fixed: dict[str, float] | None = None) -> Any:
    """The Optuna study over the task's space, or (``params``) over those constants
    alone, the others held at the shipped guidance's; ``fixed``: constants held at these
    values instead (in every trial, the shipped first one too)."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=min(20, trials))
    st = optuna.create_study(direction="maximize", sampler=sampler)
    shipped = {**asdict(GUIDANCE.get(task, LandingGuidance())), **(fixed or {})}
    space = {k: SPACES[task][k] for k in (params or SPACES[task])}
    st.enqueue_trial({k: v for k, v in shipped.items() if k in space})  # shipped first
    held = shipped if params else dict(fixed or {})  # a full study: from the defaults
    t0 = time.perf_counter()

    def objective(trial: Any) -> float:
        g = LandingGuidance(**{**held, **{k: trial.suggest_float(k, lo, hi)
                                          for k, (lo, hi) in space.items()}})
        value, per = score(task, g, cases, estimator)
        trial.set_user_attr("per_level", per)
        trial.set_user_attr("guidance", asdict(g))
        done = trial.number + 1
        elapsed = time.perf_counter() - t0
        best = max(value, st.best_value if done > 1 else value)
        print(f"tune {task}: trial {done}/{trials} success {per} (best {best:.3f}; "
              f"{elapsed / 60:.1f} min, about {elapsed / done * (trials - done) / 60:.1f} "
              "min left)", flush=True)
        return value

    st.optimize(objective, n_trials=trials)
    return st


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="baselines.tune", description=__doc__.splitlines()[0])
    p.add_argument("--task", default="Landing", choices=sorted(GUIDANCE))
    p.add_argument("--trials", type=int, default=120)
    p.add_argument("--cases", type=int, default=60, help="validation cases per level")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--estimator", default="ekf", choices=("ekf", "none"))
    p.add_argument("--params", nargs="+", metavar="NAME",
                   help="tune these constants alone, the others held at the shipped "
                        "guidance's (default: the task's whole space from the defaults)")
    p.add_argument("--set", nargs="+", default=[], metavar="NAME=VALUE",
                   help="hold these constants at these values (not tuned)")
    p.add_argument("--out", default="results/lqr")
    args = p.parse_args(argv)
    fixed: dict[str, float] = {}
    names = {f for f in asdict(LandingGuidance())}
    for item in args.set:
        name, _, value = item.partition("=")
        try:
            fixed[name] = float(value)
        except ValueError:
            p.error(f"--set {item!r}: expected NAME=NUMBER")
        if name not in names:
            p.error(f"--set {name!r}: not a LandingGuidance constant")
        if name in (args.params or ()):
            p.error(f"--set {name!r}: also in --params (held or tuned, not both)")
    if args.trials < 1 or not 1 <= args.cases <= 1000:
        p.error("--trials must be >= 1 and --cases in [1, 1000]")
    unknown = sorted(set(args.params or ()) - set(SPACES[args.task]))
    if unknown:
        p.error(f"--params: not in {args.task}'s space: {', '.join(unknown)} "
                f"(the space: {', '.join(SPACES[args.task])})")
    try:
        import optuna  # noqa: F401
    except ImportError:
        p.error("needs optuna: pip install 'alsr-gym[tune]'")
    t0 = time.perf_counter()
    st = study(args.task, args.trials, args.cases, args.seed, args.estimator, args.params,
               fixed)
    wall = time.perf_counter() - t0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    best = st.best_trial
    record = {
        "task": args.task,
        "guidance": best.user_attrs["guidance"],
        "tuned": sorted(best.params),
        "held": fixed,
        "validation_success": best.user_attrs["per_level"],
        "objective": best.value,
        "study": {"sampler": "TPE", "seed": args.seed, "trials": args.trials,
                  "cases_per_level": args.cases, "levels": list(LEVELS),
                  "estimator": args.estimator, "split": "v1 validation"},
        "wall_clock_s": round(wall, 1),
        "command": "python -m baselines.tune " + " ".join(argv if argv is not None
                                                         else sys.argv[1:]),
    }
    (out / f"guidance_{args.task.lower()}.json").write_text(json.dumps(record, indent=1) + "\n")
    cols = args.params or list(SPACES[args.task])
    ranked = sorted((t for t in st.trials if t.value is not None), key=lambda t: -t.value)
    md = [f"# {args.task} guidance: the ten best of {args.trials} trials", "",
          f"TPE (seed {args.seed}), LQR + {args.estimator}, {args.cases} v1 validation cases "
          f"per level; {wall / 60:.1f} min. `{record['command']}`", "",
          "| trial | " + " | ".join(LEVELS) + " | " + " | ".join(cols) + " |",
          "|---" * (1 + len(LEVELS) + len(cols)) + "|"]
    for t in ranked[:10]:
        per = t.user_attrs["per_level"]
        md.append(f"| {t.number} | " + " | ".join(f"{100 * per[lv]:.0f} %" for lv in LEVELS)
                  + " | " + " | ".join(f"{t.params[k]:.3g}" for k in cols) + " |")
    (out / f"guidance_{args.task.lower()}.md").write_text("\n".join(md) + "\n")
    print(f"best: {best.params} -> {best.user_attrs['per_level']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
