"""Why PPO misses Recovery: which recovered criteria its unsuccessful episodes never meet.

    python -m agents.recovery_misses --cases 50 --out results/ppo

Flies each shipped PPO Recovery seed (``checkpoints/v1/ppo_recovery_s*``) over ``--cases``
cases of the v1 validation split at each level and, for every episode that is not a
success, checks the task's recovered criteria (wings level within 5 deg, body rates under
5 deg/s, the rotor in its 90-110 % band, airspeed 30-78 m/s, sink under 5 m/s: all of
them held for 2 s) over the episode's last 2 s: a criterion counts as the miss's when it
is unmet in more than half of those steps (one miss can count under several). The
airspeed is the measured one (the observation's air data), the rest the true state.

Writes ``misses_recovery.json`` (each miss: seed, level, case, the env's reason, the
criteria unmet, the mean airspeed) and ``misses_recovery.md`` (counts per seed and
level). The test split is never flown.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from alsr_gym.envs.flight import ned_velocity

_DEG = math.pi / 180.0
LEVELS = ("none", "light", "moderate")
HOLD_STEPS = 100  # the recovered criteria's 2 s at 50 Hz
CRITERIA = ("airspeed < 30 m/s", "sink >= 5 m/s", "bank >= 5 deg", "rates >= 5 deg/s",
            "rotor out of band")


def unmet(x: np.ndarray, airspeed: np.ndarray, omega_nominal: float) -> list[str]:
    """The recovered criteria unmet in more than half of the steps of true states x
    (T, 13) with measured airspeeds (T,)."""
    vd = np.array([ned_velocity(xi)[2] for xi in x])
    fails = {
        "airspeed < 30 m/s": airspeed < 30.0,
        "sink >= 5 m/s": np.abs(vd) >= 5.0,
        "bank >= 5 deg": np.abs(x[:, 9]) >= 5 * _DEG,
        "rates >= 5 deg/s": (np.abs(x[:, 3:6]) >= 5 * _DEG).any(axis=1),
        "rotor out of band": (x[:, 12] < 0.9 * omega_nominal)
        | (x[:, 12] > 1.1 * omega_nominal),
    }
    return [k for k in CRITERIA if fails[k].mean() > 0.5]


class _Recorder:
    """A batched controller, with every step's true states and measured airspeeds kept
    (the state and observation it acts on)."""

    batched = True

    def __init__(self, policy: Any, scaling: Any) -> None:
        self.policy, self.scaling = policy, scaling
        self.states: list[np.ndarray] = []
        self.speeds: list[np.ndarray] = []
        self._x: np.ndarray | None = None

    def reset(self) -> None:
        self.policy.reset()

    def update_info(self, info: dict[str, Any]) -> None:
        self._x = np.asarray(info["state"], dtype=float)  # a copy each step

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        assert self._x is not None, "update_info first"
        self.states.append(self._x)
        self.speeds.append(self.scaling.decode(obs)[0][:, 0])
        return self.policy.predict(obs, state, episode_start, deterministic)


def level_misses(policy: Any, level: str, cases: int) -> list[tuple[int, str, list[str], float]]:
    """(case, the env's reason, the criteria unmet, the mean measured airspeed) of each
    unsuccessful episode of ``policy`` on ``cases`` validation cases at ``level``, all
    flown in one batch (:func:`alsr_gym.evaluation.evaluate_batch`; row i is case i)."""
    from alsr_gym.envs.batch import make_options
    from alsr_gym.envs.models import observation_scaling
    from alsr_gym.evaluation import evaluate_batch
    from alsr_gym.params import preset

    opts = make_options("Recovery", {})
    rec = _Recorder(policy, observation_scaling(opts))
    res = evaluate_batch(rec, "Recovery", level, cases, set_version="v1", split="validation")
    X, V = np.stack(rec.states), np.stack(rec.speeds)
    omega_nominal = preset(opts.preset).rotor.nominal_speed
    out = []
    for i, r in enumerate(res):
        if r["success"]:
            continue
        lo = max(0, r["steps"] - HOLD_STEPS)
        x, v = X[lo : r["steps"], i], V[lo : r["steps"], i]
        out.append((i, str(r["reason"]), unmet(x, v, omega_nominal), float(v.mean())))
    return out


def main(argv: list[str] | None = None) -> int:
    from .compare import agent_folders
    from .ppo import PPOPolicy

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cases", type=int, default=50)
    p.add_argument("--out", default="results/ppo")
    p.add_argument("--checkpoints", default="checkpoints/v1")
    args = p.parse_args(argv)
    if not 1 <= args.cases <= 1000:
        p.error(f"--cases must be in [1, 1000], got {args.cases}")
    found = agent_folders("ppo", "Recovery", Path(args.checkpoints))
    if not found:
        p.error(f"no ppo_recovery_s* checkpoints in {args.checkpoints}")
    t0 = time.perf_counter()
    misses: list[dict[str, Any]] = []
    counts: dict[tuple[Any, str], Counter[str]] = {}
    n_miss: dict[tuple[Any, str], int] = {}
    for seed, folder in found:
        policy = PPOPolicy.load(folder)
        for level in LEVELS:
            key = (seed, level)
            found_here = level_misses(policy, level, args.cases)
            n_miss[key] = len(found_here)
            counts[key] = Counter(c for _, _, which, _ in found_here for c in which)
            misses += [{"seed": seed, "level": level, "case": case, "reason": reason,
                         "unmet": which, "airspeed": round(speed, 2)}
                        for case, reason, which, speed in found_here]
            print(f"seed {seed} {level}: {n_miss[key]} misses {dict(counts[key])}", flush=True)
    wall = time.perf_counter() - t0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "misses_recovery.json").write_text(json.dumps(misses, indent=1) + "\n")
    lines = [
        "# Recovery: PPO's misses on the validation split, by the criteria unmet",
        "",
        f"{args.cases} v1 validation cases per level and seed; "
        f"`python -m agents.recovery_misses --cases {args.cases} --out {args.out}`; "
        f"{wall:.0f} s. A miss counts under each recovered criterion it leaves unmet in "
        "more than half of its last 2 s (see `agents/recovery_misses.py`).",
        "",
        "| seed | level | misses | " + " | ".join(CRITERIA) + " | median airspeed (m/s) |",
        "|---|---|---|" + "---|" * len(CRITERIA) + "---|",
    ]
    for (seed, level), c in counts.items():
        speeds = [m["airspeed"] for m in misses if m["seed"] == seed and m["level"] == level]
        med = f"{np.median(speeds):.1f}" if speeds else "-"
        lines.append(f"| s{seed} | {level} | {n_miss[seed, level]} | "
                     + " | ".join(str(c.get(k, 0)) for k in CRITERIA) + f" | {med} |")
    (out / "misses_recovery.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out / 'misses_recovery.md'} ({wall:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
