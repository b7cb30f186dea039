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


def fly(policy: Any, seed: int, options: dict[str, Any], env: Any) -> tuple[bool, str,
                                                                               np.ndarray,
                                                                               np.ndarray]:
    """One episode: (success, reason, true states (T, 13), measured airspeeds (T,))."""
    from alsr_gym.envs.models import observation_scaling

    scaling = observation_scaling(env)
    obs, info = env.reset(seed=seed, options=options)
    policy.reset()
    states, speeds, start = [], [], True
    while True:
        action, _ = policy.predict(obs[None, :], None, np.array([start]), True)
        start = False
        obs, _, term, trunc, info = env.step(np.asarray(action[0], dtype=np.float32))
        states.append(info["state"])
        speeds.append(float(scaling.decode(obs)[0][0]))
        if term or trunc:
            m = env.unwrapped.episode_metrics()
            return bool(m["success"]), str(m["reason"]), np.array(states), np.array(speeds)


def main(argv: list[str] | None = None) -> int:
    import gymnasium as gym

    import alsr_gym  # noqa: F401  (registers the ids)
    from alsr_gym.envs import evaluation_set
    from alsr_gym.params import preset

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
    env = gym.make("ALSR/Recovery-v1")
    omega_nominal = preset("alsr_av").rotor.nominal_speed
    misses: list[dict[str, Any]] = []
    counts: dict[tuple[Any, str], Counter[str]] = {}
    n_miss: dict[tuple[Any, str], int] = {}
    for seed, folder in found:
        policy = PPOPolicy.load(folder)
        for level in LEVELS:
            key = (seed, level)
            counts[key], n_miss[key] = Counter(), 0
            for case, (ep_seed, opts) in enumerate(
                    evaluation_set("Recovery", level, args.cases, "v1", "validation")):
                ok, reason, x, v = fly(policy, ep_seed, opts, env)
                if ok:
                    continue
                which = unmet(x[-HOLD_STEPS:], v[-HOLD_STEPS:], omega_nominal)
                n_miss[key] += 1
                counts[key].update(which)
                misses.append({"seed": seed, "level": level, "case": case, "reason": reason,
                               "unmet": which,
                               "airspeed": round(float(v[-HOLD_STEPS:].mean()), 2)})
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
