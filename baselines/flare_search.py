"""Is a power-off landing possible? An open-loop search over flare control histories.

    python -m baselines.flare_search --speed 36 --height 40 --out results/lqr

From a trimmed power-off glide at ``--speed`` and ``--height`` over flat ground (still
air, no sensor noise, the env's actuators and ground effect: ``ALSR/ForcedLanding-v1``
with ``action_mode="absolute"``), scipy's differential evolution searches piecewise-
linear histories of the symmetric elevons, the collective and the longitudinal cyclic
(12 knots over 8 s, offsets from the glide's trim; the lateral cyclic holds the wings
level with a proportional-derivative loop) for a ground contact that meets the task's
touchdown criteria: sink <= 2.5 m/s, ground speed <= 30 m/s, |bank| <= 10 deg, pitch
between -10 and 25 deg (the distance from the mark is not asked: this is about the
flare). It prints the best touchdown per generation and writes
``flare_search_<speed>_<height>.json`` (the touchdown, the knots, the search's budget,
seed and wall clock, the command). The search, not a proof: finding none means none was
found.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from alsr_gym.dynamics import StateIdx as S
from alsr_gym.envs.layout import Reason
from alsr_gym.envs.models import action_scaling
from alsr_gym.envs.tasks.forced_landing import glide_trim
from alsr_gym.envs.vector import AutogyroVectorEnv
from alsr_gym.params import preset

_DEG = math.pi / 180.0
KNOTS = np.array([0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 8.0])  # s
CONTROLS = ("delta_eL+delta_eR", "theta_0", "B1")
HORIZON = 12.0  # s at most
GROUND = (Reason.TOUCHDOWN, Reason.HARD_LANDING, Reason.ROTOR_STRIKE, Reason.TAIL_STRIKE)


class FlareSearch:
    """Batched rollouts of control histories from one glide (``pop`` at a time)."""

    def __init__(self, speed: float, height: float, pop: int) -> None:
        params = preset("alsr_av")
        x, u = glide_trim(params, speed)
        x = x.copy()
        x[S.XE], x[S.YE], x[S.ZE], x[S.PSI] = -3.0 * height, 0.0, -height, 0.0
        self.x0, self.pop = x, pop
        self.env = AutogyroVectorEnv("ForcedLanding", pop, action_mode="absolute",
                                     turbulence="none", sensor_noise=0.0, gusts=False)
        sc = action_scaling(self.env)
        self.names = sc.names
        self.a_trim = sc.encode(u, u)
        dt = self.env.batch.opts.dt
        steps = np.arange(int(HORIZON / dt)) * dt
        # interpolation weights of the knots at every control step
        self.weights = np.stack([np.interp(steps, KNOTS, np.eye(len(KNOTS))[j])
                                 for j in range(len(KNOTS))], axis=1)

    def rollout(self, p: np.ndarray) -> np.ndarray:
        """Touchdown (sink, ground speed, pitch, bank, reason, time) of each history
        (rows of ``p``: 3 x 12 knot offsets in normalised action units)."""
        n = len(p)
        sched = np.zeros((self.pop, 3, len(KNOTS)))
        sched[:n] = p.reshape(n, 3, len(KNOTS))
        env, idx = self.env, {k: self.names.index(k) for k in self.names}
        env.reset(seed=0, options={"state": self.x0})
        out = np.full((self.pop, 6), np.nan)
        done = np.zeros(self.pop, dtype=np.bool_)
        dt = env.batch.opts.dt
        for k, w in enumerate(self.weights):
            v = sched @ w  # (pop, 3)
            a = np.tile(self.a_trim, (self.pop, 1))
            a[:, idx["delta_eL"]] += v[:, 0]
            a[:, idx["delta_eR"]] += v[:, 0]
            a[:, idx["theta_0"]] += v[:, 1]
            a[:, idx["B1"]] += v[:, 2]
            x = env.batch.x
            a[:, idx["A1"]] += -1.0 * x[:, S.PHI] - 0.3 * x[:, S.P]  # wings level
            _, _, term, trunc, _ = env.step(np.clip(a, -1.0, 1.0))
            for i in np.flatnonzero((term | trunc) & ~done):
                m = env.batch.metrics(int(i))
                out[i] = [m.get("touchdown_sink_rate", np.nan),
                          m.get("touchdown_ground_speed", np.nan),
                          m.get("touchdown_pitch", np.nan), m.get("touchdown_bank", np.nan),
                          float(env.batch.reason[i]), (k + 1) * dt]
            done |= term | trunc
            if done[:n].all():
                break
        return out[:n]


def cost(o: np.ndarray) -> np.ndarray:
    """0 for a touchdown that meets every criterion (with a small margin), growing with
    each criterion's excess; 20 for no ground contact."""
    sink, gs, pitch, bank, reason = o[:, 0], o[:, 1], o[:, 2], o[:, 3], o[:, 4]
    c = (np.maximum(sink - 2.3, 0) / 2.5 + np.maximum(gs - 29.5, 0) / 5
         + 10 * np.maximum(pitch - 24 * _DEG, 0) + 10 * np.maximum(-9 * _DEG - pitch, 0)
         + 10 * np.maximum(np.abs(bank) - 9 * _DEG, 0))
    ground = np.isin(reason, GROUND)
    return np.where(ground, np.nan_to_num(c, nan=20.0), 20.0)


def search(speed: float, height: float, generations: int, seed: int) -> dict[str, Any]:
    from scipy.optimize import differential_evolution

    popsize = 3
    dim = 3 * len(KNOTS)
    fs = FlareSearch(speed, height, popsize * dim)
    best: dict[str, Any] = {"cost": math.inf}

    def f(pt: np.ndarray) -> np.ndarray:
        o = fs.rollout(np.atleast_2d(pt.T))
        c = cost(o)
        i = int(np.argmin(c))
        if c[i] < best["cost"]:
            best.update(cost=float(c[i]), touchdown=o[i])
            print(f"cost {c[i]:.3f}: sink {o[i, 0]:.2f} m/s, ground speed {o[i, 1]:.1f} m/s, "
                  f"pitch {o[i, 2] / _DEG:.1f} deg, bank {o[i, 3] / _DEG:.1f} deg, "
                  f"{Reason(int(o[i, 4])).name.lower()} at {o[i, 5]:.2f} s", flush=True)
        return c

    r = differential_evolution(f, [(-0.7, 0.7)] * dim, popsize=popsize, maxiter=generations,
                               vectorized=True, updating="deferred", seed=seed,
                               polish=False, tol=0.0)
    o = fs.rollout(r.x[None])[0]
    return {"x": r.x, "touchdown": o, "cost": float(cost(o[None])[0])}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="baselines.flare_search",
                                description=__doc__.splitlines()[0])
    p.add_argument("--speed", type=float, default=36.0, help="glide speed, m/s (30-78)")
    p.add_argument("--height", type=float, default=40.0, help="start height, m")
    p.add_argument("--generations", type=int, default=200)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", default="results/lqr")
    args = p.parse_args(argv)
    if not 30.0 <= args.speed <= 78.0 or not 5.0 <= args.height <= 500.0:
        p.error("--speed must be in [30, 78] m/s and --height in [5, 500] m")
    if args.generations < 1:
        p.error("--generations must be >= 1")
    t0 = time.perf_counter()
    res = search(args.speed, args.height, args.generations, args.seed)
    wall = time.perf_counter() - t0
    o = res["touchdown"]
    ok = bool(res["cost"] == 0.0)
    record = {
        "glide_speed": args.speed, "start_height": args.height,
        "meets_the_criteria": ok,
        "touchdown": {"sink_rate": float(o[0]), "ground_speed": float(o[1]),
                      "pitch_deg": float(o[2] / _DEG), "bank_deg": float(o[3] / _DEG),
                      "reason": Reason(int(o[4])).name.lower(), "time_s": float(o[5])},
        "knots_s": KNOTS.tolist(), "controls": list(CONTROLS),
        "offsets": np.asarray(res["x"]).reshape(3, len(KNOTS)).round(4).tolist(),
        "search": {"method": "scipy differential_evolution", "generations": args.generations,
                   "popsize": 3, "seed": args.seed},
        "wall_clock_s": round(wall, 1),
        "command": "python -m baselines.flare_search " + " ".join(
            argv if argv is not None else sys.argv[1:]),
    }
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    name = out / f"flare_search_{args.speed:g}_{args.height:g}.json"
    name.write_text(json.dumps(record, indent=1) + "\n")
    print(f"{'meets' if ok else 'misses'} the touchdown criteria: {record['touchdown']} "
          f"({wall:.0f} s) -> {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
