"""Why the LQR misses the power-off landing: every miss on the validation split, sorted.

    python -m baselines.misses --cases 100 --out results/lqr

Flies the LQR + EKF (the shipped :data:`~baselines.controller.GUIDANCE`) over ``--cases``
cases of the v1 validation split of ``ALSR/ForcedLanding-v1`` at light and moderate
turbulence, records every step's true state, the distance to the mark and whether the
flare has begun, and puts each episode that is not a success in one class
(:func:`classify`):

- ``off line``: when the aircraft passed 100 m the mark lay more than 25 deg off its
  heading (the turn back from the stretching leg still unfinished);
- ``flare departure``: the episode ended in the air or in a crash (the envelope left, a
  hard landing, a rotor strike) after a flare begun in a bank of more than 20 deg;
- ``long`` / ``short``: a touchdown past / short of the mark, measured along the heading
  at the flare's start, from a straight final;
- otherwise the env's reason.

Writes ``misses_forcedlanding.json`` (each miss: case, level, class, the env's reason,
the touchdown's distance from the mark, along and across the heading, and the flare's
start: :func:`touchdown_geometry`) and ``misses_forcedlanding.md`` (the counts per level,
and where the successes' and the misses' touchdowns and flares were). The test split is
never flown.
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

from alsr_gym.dynamics import StateIdx as S
from alsr_gym.evaluation import evaluate_batch

from .controller import LQRController, _wrap

_DEG = math.pi / 180.0
LEVELS = ("light", "moderate")
OFF_LINE_HEIGHT = 100.0  # m
OFF_LINE_ANGLE = 25 * _DEG
BANKED_FLARE = 20 * _DEG
CRASHES = ("left the flight envelope", "hard landing", "rotor strike")


def classify(x: np.ndarray, to_go: np.ndarray, cross: np.ndarray, flaring: np.ndarray,
             reason: str) -> str:
    """The class of one unsuccessful episode (see the module docstring) from its steps:
    true states x (T, 13), the distance to go (north) and cross-track position of the
    mark (T,) (the mark at (to_go, cross) north and east of the aircraft) and the flare
    flag (T,)."""
    h = -x[:, S.ZE]
    psi = x[:, S.PSI]
    k_flare = int(np.argmax(flaring)) if flaring.any() else len(x) - 1
    if reason in CRASHES and flaring.any() and abs(x[k_flare, S.PHI]) > BANKED_FLARE:
        return "flare departure"
    below = np.flatnonzero(h < OFF_LINE_HEIGHT)
    if len(below):
        k = int(below[0])
        if abs(_wrap(math.atan2(cross[k], to_go[k]) - psi[k])) > OFF_LINE_ANGLE:
            return "off line"
    if reason != "touchdown":
        return reason
    # the touchdown point past the mark, along the heading at the flare's start
    past = -(to_go[-1] * math.cos(psi[k_flare]) + cross[-1] * math.sin(psi[k_flare]))
    return "long" if past > 0 else "short"


def touchdown_geometry(x: np.ndarray, to_go: np.ndarray, cross: np.ndarray,
                       flaring: np.ndarray) -> dict[str, float]:
    """Where one episode (the arrays of :func:`classify`) ended against the mark and how
    its flare began: ``past_mark`` (m along the last step's heading, positive past the
    mark, negative short of it), ``right_of_mark`` (m across it, positive to the right),
    and at the flare's start (its first step; the last step where there was no flare)
    its height, the distance to the mark and the bank (deg)."""
    psi = float(x[-1, S.PSI])
    tg, cr = float(to_go[-1]), float(cross[-1])
    k = int(np.argmax(flaring)) if flaring.any() else len(x) - 1
    return {"past_mark": -(tg * math.cos(psi) + cr * math.sin(psi)),
            "right_of_mark": tg * math.sin(psi) - cr * math.cos(psi),
            "flare_height": float(-x[k, S.ZE]),
            "flare_distance": float(math.hypot(to_go[k], cross[k])),
            "flare_bank": float(math.degrees(x[k, S.PHI]))}


class _Recorder:
    """The controller, with every step's true state, mark position and flare flag kept."""

    batched = True

    def __init__(self, ctrl: LQRController) -> None:
        self.ctrl = ctrl
        self.states: list[np.ndarray] = []
        self.marks: list[np.ndarray] = []
        self.flaring: list[np.ndarray] = []
        self._x: np.ndarray | None = None
        names = ctrl.observation.feature_names
        self._mark = [names.index("distance to go (north)"), names.index("cross-track error")]

    def update_info(self, info: dict[str, Any]) -> None:
        self.ctrl.update_info(info)
        self._x = np.atleast_2d(np.asarray(info["state"], dtype=float)).copy()

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        out = self.ctrl.predict(obs, state, episode_start, deterministic)
        _, _, feat = self.ctrl.observation.decode(np.atleast_2d(obs))
        self.states.append(self._x if self._x is not None else np.zeros((len(feat), 13)))
        self.marks.append(feat[:, self._mark])
        self.flaring.append(self.ctrl._flaring.copy())
        return out


def misses(cases: int) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """(every episode's result, the misses with their classes) on ``cases`` validation
    cases per level."""
    rec = _Recorder(LQRController("ForcedLanding", "ekf"))
    res = evaluate_batch(rec, "ForcedLanding", LEVELS, cases, set_version="v1",
                         split="validation")  # one slot per case: row i is case i
    X, M, F = np.stack(rec.states), np.stack(rec.marks), np.stack(rec.flaring)
    out = []
    for i, r in enumerate(res):
        n = r["steps"]
        geo = touchdown_geometry(X[:n, i], M[:n, i, 0], M[:n, i, 1], F[:n, i])
        r.update({k: round(v, 1) for k, v in geo.items()})
        if r["success"]:
            continue
        cls = classify(X[:n, i], M[:n, i, 0], M[:n, i, 1], F[:n, i], r["reason"])
        out.append({"case": i % cases, "level": LEVELS[i // cases], "class": cls,
                    "reason": r["reason"],
                    "distance_from_mark": round(float(r["distance_from_mark"]), 1),
                    **{k: r[k] for k in geo}})
    return res, out


def _spread(values: list[float]) -> str:
    """'median [10th-90th percentile]' of a list, '-' when empty."""
    if not values:
        return "-"
    p10, p50, p90 = np.percentile(values, [10, 50, 90])
    return f"{p50:.0f} [{p10:.0f} to {p90:.0f}]"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="baselines.misses", description=__doc__.splitlines()[0])
    p.add_argument("--cases", type=int, default=100, help="validation cases per level")
    p.add_argument("--out", default="results/lqr")
    args = p.parse_args(argv)
    if not 1 <= args.cases <= 1000:
        p.error("--cases must be in [1, 1000]")
    t0 = time.perf_counter()
    print(f"baselines.misses: {len(LEVELS)} x {args.cases} validation cases ...", flush=True)
    res, out = misses(args.cases)
    wall = time.perf_counter() - t0
    counts = {lv: Counter(m["class"] for m in out if m["level"] == lv) for lv in LEVELS}
    success = {lv: float(np.mean([r["success"] for r in res[k * args.cases:
                                                             (k + 1) * args.cases]]))
               for k, lv in enumerate(LEVELS)}
    command = "python -m baselines.misses " + " ".join(argv if argv is not None
                                                       else sys.argv[1:])
    dest = Path(args.out)
    dest.mkdir(parents=True, exist_ok=True)
    record = {"task": "ForcedLanding", "controller": "LQR + EKF", "split": "v1 validation",
              "cases_per_level": args.cases, "success": success,
              "counts": {lv: dict(c) for lv, c in counts.items()}, "misses": out,
              "wall_clock_s": round(wall, 1), "command": command}
    (dest / "misses_forcedlanding.json").write_text(json.dumps(record, indent=1) + "\n")
    classes = sorted({m["class"] for m in out})
    md = ["# ForcedLanding: the LQR + EKF's misses on the validation split, by class", "",
          f"{args.cases} v1 validation cases per level; `{command}`; {wall:.0f} s. Classes: "
          "see `baselines/misses.py`.", "",
          "| class | " + " | ".join(LEVELS) + " |", "|---" * (1 + len(LEVELS)) + "|"]
    md += [f"| {c} | " + " | ".join(str(counts[lv][c]) for lv in LEVELS) + " |"
           for c in classes]
    md.append("| **misses** | " + " | ".join(str(sum(counts[lv].values())) for lv in LEVELS)
              + " |")
    md.append("| success | " + " | ".join(f"{100 * success[lv]:.0f} %" for lv in LEVELS)
              + " |")
    # where the episodes ended along and across the heading, and where their flares began
    md += ["", "Every episode's touchdown against the mark (m; median [10th to 90th "
           "percentile]; past the mark along the last heading, negative short of it; across "
           "it, positive right) and the distance from the mark at the flare's start:", "",
           "| level | episodes | n | past the mark | right of the mark | flare begun at |",
           "|---|---|---|---|---|---|"]
    for k, lv in enumerate(LEVELS):
        rows = res[k * args.cases:(k + 1) * args.cases]
        for name, keep in (("successes", True), ("misses", False)):
            sel = [r for r in rows if bool(r["success"]) == keep and r["reason"] == "touchdown"]
            md.append(f"| {lv} | {name} (touchdowns) | {len(sel)} | "
                      + " | ".join(_spread([r[f] for r in sel]) for f in
                                   ("past_mark", "right_of_mark", "flare_distance")) + " |")
    (dest / "misses_forcedlanding.md").write_text("\n".join(md) + "\n")
    print("\n".join(md[4:]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
