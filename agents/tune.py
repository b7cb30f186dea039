"""Optuna studies of PPO's hyperparameters per task, on the validation split, with pruning.

    python -m agents.tune --task Stabilize --trials 12 --steps 400000 --chunks 4 \\
        [--seed 0] [--cases 30] [--out runs/tune] [--workers 1 | --address ray://...] \\
        [--reward speed=0.05:1.0 ...] [--shipped-first]

Each trial samples a configuration (learning rate, epochs, gamma, lambda, clip range,
entropy coefficient, initial log std, network width; with ``--reward TERM=LO:HI`` also
the weights of those reward terms, log-uniform, the env option ``reward_weights``) around
the task's shipped config (:data:`agents.config.CONFIGS`), trains it for ``--steps``
environment steps in ``--chunks`` legs (:func:`agents.ppo.train`, resumed between legs)
and after each leg scores the policy on ``--cases`` cases of the v1 validation split at
light and moderate turbulence (batched; the test split is never flown): the mean
success, plus on the landing tasks a hundredth of the touchdowns' partial credit
(:func:`validation_score`). The score is reported to Optuna's median pruner, which stops
trials below the median of the earlier ones at the same leg.
``--shipped-first`` flies the shipped config as trial 0, the study's own baseline at its
seed. TPE sampler, seeded. With ``--workers`` > 1 or ``--address``, trials run in parallel as
Ray tasks (an embedded instance, or a cluster) sharing one Optuna study in the driver.

Writes (each trial's run folder ``OUT/<task>/trial_<n>/`` is removed at the end unless
``--keep-trials``) ``OUT/<task>/study.json`` (every trial: parameters, scores per leg, state, wall
clock; the best trial and the command) and ``OUT/<task>/best_config.json`` (the best
trial's full PPOConfig, loadable by ``train.py --set`` or
:meth:`agents.config.PPOConfig.from_dict`). Needs the ``tune`` extra (optuna, ray).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import shutil
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from alsr_gym.evaluation import TOUCHDOWN_TASKS

from .config import CONFIGS, PPOConfig

LEVELS = ("light", "moderate")


def parse_reward(task: str, specs: list[str]) -> dict[str, tuple[float, float]]:
    """``--reward`` arguments (``TERM=LO:HI``, 0 < LO < HI) as {term: (lo, hi)}, the
    terms checked against the task's reward terms."""
    from alsr_gym.envs.tasks import TASKS

    names = TASKS[task].term_names
    out: dict[str, tuple[float, float]] = {}
    for spec in specs:
        name, _, rng = spec.partition("=")
        lo_s, _, hi_s = rng.partition(":")
        try:
            lo, hi = float(lo_s), float(hi_s)
        except ValueError:
            raise ValueError(f"--reward {spec!r}: write TERM=LO:HI, e.g. speed=0.05:1.0") from None
        if name not in names:
            raise ValueError(f"--reward {spec!r}: {task} has no reward term {name!r}; its "
                             f"terms are {list(names)}")
        if name in out:
            raise ValueError(f"--reward names {name!r} twice")
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
            raise ValueError(f"--reward {spec!r}: the range must be finite with 0 < LO < HI")
        out[name] = (lo, hi)
    return out


def sample(trial: Any, base: PPOConfig,
           reward: dict[str, tuple[float, float]] | None = None) -> dict[str, Any]:
    """A configuration's changes from ``base``: Optuna's suggestions (and, with
    ``reward``, those terms' weights in the env's ``reward_weights``)."""
    width = trial.suggest_categorical("width", [64, 128, 256])
    changes: dict[str, Any] = {}
    if reward:
        weights = dict(base.env_kwargs.get("reward_weights", {}))
        weights.update({name: trial.suggest_float(f"reward_{name}", lo, hi, log=True)
                        for name, (lo, hi) in reward.items()})
        changes["env_kwargs"] = {**base.env_kwargs, "reward_weights": weights}
    return changes | {
        "learning_rate": trial.suggest_float("learning_rate", 5e-5, 1e-3, log=True),
        "n_epochs": trial.suggest_int("n_epochs", 3, 15),
        "gamma": trial.suggest_categorical("gamma", sorted({base.gamma, 0.99, 0.995, 0.999})),
        "gae_lambda": trial.suggest_float("gae_lambda", 0.9, 0.99),
        "clip_range": trial.suggest_float("clip_range", 0.1, 0.3),
        "ent_coef": trial.suggest_float("ent_coef", 1e-6, 1e-2, log=True),
        "log_std_init": trial.suggest_float("log_std_init", -3.0, -0.5),
        "net_arch": (width, width),
    }


def validation_score(run: Path, task: str, cases: int) -> float:
    """Mean success of a run's latest model over :data:`LEVELS` (validation split); on
    the landing tasks (:data:`~alsr_gym.evaluation.TOUCHDOWN_TASKS`) plus a hundredth of
    the touchdowns' partial credit (:func:`alsr_gym.evaluation.touchdown_credit`), as the
    guidance's studies score, which tells trials apart while few land."""
    from alsr_gym.evaluation import evaluate_batch, touchdown_credit

    from .ppo import PPOPolicy

    pol = PPOPolicy.load(run)
    res = evaluate_batch(pol, task, LEVELS, cases, set_version="v1", split="validation")
    success = float(np.mean([r["success"] for r in res]))
    if task not in TOUCHDOWN_TASKS:
        return success
    return success + 0.01 * touchdown_credit(task, res)


def run_trial(config: PPOConfig, seed: int, folder: str, steps: int, chunks: int,
              cases: int, report: Any = None) -> list[float]:
    """Train ``config`` for ``steps`` in ``chunks`` legs, scoring after each; ``report(k,
    score)`` returns True to stop (pruned). Returns the scores so far."""
    from .ppo import train

    out = Path(folder)
    if out.exists():
        shutil.rmtree(out)
    leg = max(1, steps // chunks)
    scores: list[float] = []
    for k in range(chunks):
        train(config, seed, out, resume=out if k else None, timesteps=leg, progress_bar=False)
        scores.append(validation_score(out, config.task, cases))
        if report is not None and report(k, scores[-1]):
            break
    return scores


def _remote_trial(config: PPOConfig, seed: int, folder: str, steps: int, chunks: int,
                  cases: int) -> list[float]:
    return run_trial(config, seed, folder, steps, chunks, cases)


def shipped_params(base: PPOConfig, reward: dict[str, tuple[float, float]] | None = None
                   ) -> dict[str, Any]:
    """``base``'s own values of the study's parameters (the trial that replays it); a
    reward term the config leaves at its default is given the task's default weight."""
    from alsr_gym.envs.tasks import TASKS

    weights = TASKS[base.task].default_weights
    weights.update(base.env_kwargs.get("reward_weights", {}))
    return {"width": base.net_arch[0], "learning_rate": base.learning_rate,
            "n_epochs": base.n_epochs, "gamma": base.gamma, "gae_lambda": base.gae_lambda,
            "clip_range": base.clip_range, "ent_coef": base.ent_coef,
            "log_std_init": base.log_std_init,
            **{f"reward_{name}": weights[name] for name in (reward or {})}}


def study(task: str, trials: int, steps: int, chunks: int, cases: int, seed: int, out: Path,
          workers: int, address: str | None,
          reward: dict[str, tuple[float, float]] | None = None,
          shipped_first: bool = False) -> Any:
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    base = CONFIGS[task]
    st = optuna.create_study(
        direction="maximize",
        sampler=optuna.samplers.TPESampler(seed=seed, n_startup_trials=min(5, trials)),
        pruner=optuna.pruners.MedianPruner(n_startup_trials=3, n_warmup_steps=0),
    )
    if shipped_first:  # the shipped config as trial 0, the study's own baseline
        st.enqueue_trial(shipped_params(base, reward))
    # a short leg's evaluations come more often than the config's
    eval_freq = max(1, steps // chunks)
    t0 = time.perf_counter()

    def config_of(trial: Any) -> PPOConfig:
        return dataclasses.replace(base, **sample(trial, base, reward), total_timesteps=steps,
                                   eval_freq=eval_freq, eval_cases=min(cases, base.eval_cases))

    finished = [0]

    def note(trial: Any, scores: list[float], state: str) -> None:
        finished[0] += 1
        done = finished[0]
        elapsed = time.perf_counter() - t0
        print(f"tune {task}: trial {trial.number} {state} after {len(scores)} legs, "
              f"validation {scores[-1] if scores else math.nan:.3f} ({done}/{trials} done, "
              f"{elapsed / 60:.1f} min, about {elapsed / max(done, 1) * (trials - done) / 60:.1f}"
              " min left)", flush=True)

    if workers <= 1 and address is None:
        def objective(trial: Any) -> float:
            cfg = config_of(trial)

            def report(k: int, score: float) -> bool:
                trial.report(score, k)
                return bool(trial.should_prune())

            scores = run_trial(cfg, seed, str(out / f"trial_{trial.number}"), steps, chunks,
                               cases, report)
            trial.set_user_attr("scores", scores)
            if len(scores) < chunks:
                note(trial, scores, "pruned")
                raise optuna.TrialPruned()
            note(trial, scores, "complete")
            return scores[-1]

        st.optimize(objective, n_trials=trials)
        return st
    # parallel: Ray tasks train whole trials (pruning after the fact: a trial whose
    # intermediate scores fall below the median is recorded as pruned)
    import ray

    from .sweep import THREAD_VARS

    env = {"env_vars": {v: "1" for v in THREAD_VARS}}
    if address is None:
        ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False,
                 runtime_env=env)
    else:
        ray.init(address=address, log_to_driver=False, runtime_env=env)
    remote = ray.remote(num_cpus=1, max_retries=0)(_remote_trial)
    try:
        pending: dict[Any, Any] = {}
        asked = 0
        while asked < trials or pending:
            while asked < trials and len(pending) < max(workers, 1):
                trial = st.ask()
                pending[remote.remote(config_of(trial), seed, str(out / f"trial_{trial.number}"),
                                      steps, chunks, cases)] = trial
                asked += 1
            ready, _ = ray.wait(list(pending), num_returns=1)
            trial = pending.pop(ready[0])
            scores = ray.get(ready[0])
            trial.set_user_attr("scores", scores)
            for k, s in enumerate(scores):
                trial.report(s, k)
            st.tell(trial, scores[-1])
            note(trial, scores, "complete")
    finally:
        ray.shutdown()
    return st


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="agents.tune", description=__doc__.splitlines()[0])
    p.add_argument("--task", required=True, choices=sorted(CONFIGS))
    p.add_argument("--trials", type=int, default=12)
    p.add_argument("--steps", type=int, default=400_000, help="environment steps per trial")
    p.add_argument("--chunks", type=int, default=4, help="legs (pruning points) per trial")
    p.add_argument("--cases", type=int, default=30, help="validation cases per level")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="runs/tune")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--address", default=None, help="an existing Ray cluster")
    p.add_argument("--keep-trials", action="store_true",
                   help="keep each trial's run folder (default: removed once scored)")
    p.add_argument("--reward", nargs="+", default=[], metavar="TERM=LO:HI",
                   help="also tune these reward terms' weights (log-uniform in [LO, HI])")
    p.add_argument("--shipped-first", action="store_true",
                   help="fly the task's shipped config as trial 0 (the study's baseline)")
    args = p.parse_args(argv)
    try:
        reward = parse_reward(args.task, args.reward)
    except ValueError as err:
        p.error(str(err))
    if args.trials < 1 or args.steps < 1 or not 1 <= args.chunks <= args.steps:
        p.error("--trials and --steps must be >= 1, --chunks in [1, --steps]")
    if not 1 <= args.cases <= 1000 or args.workers < 1:
        p.error("--cases must be in [1, 1000] and --workers >= 1")
    try:
        import optuna
    except ImportError:
        p.error("needs optuna: pip install 'alsr-gym[tune]'")
    out = Path(args.out) / args.task.lower()
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    st = study(args.task, args.trials, args.steps, args.chunks, args.cases, args.seed, out,
               args.workers, args.address, reward, args.shipped_first)
    wall = time.perf_counter() - t0
    complete = [t for t in st.trials if t.value is not None]
    if not complete:
        print("agents.tune: every trial was pruned", file=sys.stderr)
        return 1
    best = max(complete, key=lambda t: t.value)
    base = CONFIGS[args.task]

    # the best trial's parameters replayed through sample()
    changes = sample(optuna.trial.FixedTrial(best.params), base, reward)
    best_cfg = dataclasses.replace(base, **changes, version=f"{base.version}-tuned")
    command = "python -m agents.tune " + " ".join(argv if argv is not None else sys.argv[1:])
    record = {
        "task": args.task,
        "budget": {"trials": args.trials, "steps_per_trial": args.steps, "legs": args.chunks,
                   "validation_cases_per_level": args.cases, "levels": list(LEVELS),
                   "sampler": "TPE", "pruner": "median", "seed": args.seed,
                   "reward_weights": {k: list(v) for k, v in reward.items()},
                   "shipped_first": args.shipped_first,
                   "objective": ("mean success + 0.01 x touchdown partial credit"
                                 if args.task in TOUCHDOWN_TASKS else "mean success")},
        "best": {"trial": best.number, "validation_success": best.value,
                 "params": best.params},
        "trials": [{"number": t.number, "state": t.state.name, "params": t.params,
                    "scores": t.user_attrs.get("scores", [])} for t in st.trials],
        "wall_clock_s": round(wall, 1),
        "command": command,
    }
    (out / "study.json").write_text(json.dumps(record, indent=1) + "\n")
    (out / "best_config.json").write_text(json.dumps(best_cfg.to_dict(), indent=1) + "\n")
    if not args.keep_trials:
        for t in st.trials:
            shutil.rmtree(out / f"trial_{t.number}", ignore_errors=True)
    print(f"best trial {best.number}: validation {best.value:.3f} with {best.params}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
