"""The LQR in a steady wind: the still-air design against the wind design, on the
validation split.

    python -m baselines.wind --cases 100 --out results/wind

The shipped LQR was designed in still air: its gains act on the inertial body velocities
(in a headwind it holds its scheduled speed over the ground, faster through the air),
and its EKF estimates only the vertical wind. :data:`baselines.controller.WIND_DESIGN`
flies the air mass instead (``wind_tau``, ``wind_walk``, ``wind_initial`` of
:class:`~baselines.controller.LQRController`). This flies both, the LQR + EKF on Landing
and ForcedLanding and the full-state LQR on Landing, over ``--cases`` cases per level
(light, moderate) of the v1 validation split in still air and in each of :data:`WINDS`
(the env's ``wind`` option, on top of each case's turbulence), and writes
``wind_validation.json`` and ``wind_validation.md``. Where a task has no wind design of
its own, the wind variant uses Landing's settings: that is what its choice was made on.
ForcedLanding's wind design includes its guidance's energy plan in the wind
(``LandingGuidance.wind_plan``, idle in the still-air design, which has no wind estimate
to plan with). The test split is never flown (``python -m agents.compare --wind`` scores
it).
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

from .controller import FULL_STATE_WIND_TAU, WIND_DESIGN, LQRController

LEVELS = ("light", "moderate")
# north, east, down (m/s; the landing tasks approach the mark flying north)
WINDS: dict[str, tuple[float, float, float]] = {
    "still air": (0.0, 0.0, 0.0),
    "8 m/s headwind": (-8.0, 0.0, 0.0),
    "5 m/s tailwind": (5.0, 0.0, 0.0),
    "6 m/s crosswind": (0.0, 6.0, 0.0),
}
# (task, estimator) flown
FLOWN = (("Landing", "ekf"), ("Landing", "none"), ("ForcedLanding", "ekf"),
         ("ForcedLanding", "none"))
STILL_AIR = {"wind_tau": 0.0, "wind_walk": 0.0, "wind_initial": 0.0}


def variants(task: str, estimator: str) -> dict[str, dict[str, float]]:
    """The two designs of a task's controller, as LQRController keywords (the full-state
    LQR's lag: ForcedLanding's default, :data:`FULL_STATE_WIND_TAU`, else the filter's)."""
    tau, walk, initial = WIND_DESIGN.get(task, WIND_DESIGN["Landing"])
    if estimator != "ekf":
        tau = FULL_STATE_WIND_TAU.get(task, tau)
    wind = {"wind_tau": tau}
    if estimator == "ekf":
        wind.update(wind_walk=walk, wind_initial=initial)
    return {"still-air design": STILL_AIR, "wind design": wind}


def study(cases: int, progress: bool = True) -> list[dict[str, Any]]:
    """One row per (task, estimator, design, wind): the success at each level."""
    rows = []
    jobs = [(t, e, name, kw, wname, w) for t, e in FLOWN
            for name, kw in variants(t, e).items() for wname, w in WINDS.items()]
    t0 = time.perf_counter()
    for k, (task, est, name, kw, wname, wind) in enumerate(jobs):
        ctrl = LQRController(task, est, wind_tau=kw.get("wind_tau"),
                             wind_walk=kw.get("wind_walk"), wind_initial=kw.get("wind_initial"))
        res = evaluate_batch(ctrl, task, LEVELS, cases, env_kwargs={"wind": wind},
                             set_version="v1", split="validation")
        success = np.array([r["success"] for r in res], float).reshape(len(LEVELS), cases)
        rows.append({"task": task, "controller": ctrl.name, "design": name, **kw,
                     "wind": wname, "wind_ned": list(wind),
                     **{lv: float(success[i].mean()) for i, lv in enumerate(LEVELS)}})
        if progress:
            done = time.perf_counter() - t0
            left = done / (k + 1) * (len(jobs) - k - 1)
            print(f"{task:13s} {ctrl.name:17s} {name:16s} {wname:16s} "
                  + " ".join(f"{lv} {rows[-1][lv]:.2f}" for lv in LEVELS)
                  + f"  ({k + 1}/{len(jobs)}, about {left / 60:.1f} min left)", flush=True)
    return rows


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="baselines.wind", description=__doc__.splitlines()[0])
    p.add_argument("--cases", type=int, default=100, help="validation cases per level")
    p.add_argument("--out", default="results/wind")
    args = p.parse_args(argv)
    if not 1 <= args.cases <= 1000:
        p.error("--cases must be in [1, 1000]")
    t0 = time.perf_counter()
    rows = study(args.cases)
    wall = time.perf_counter() - t0
    command = "python -m baselines.wind " + " ".join(argv if argv is not None else sys.argv[1:])
    dest = Path(args.out)
    dest.mkdir(parents=True, exist_ok=True)
    record = {"split": "v1 validation", "cases_per_level": args.cases, "rows": rows,
              "wall_clock_s": round(wall, 1), "command": command}
    (dest / "wind_validation.json").write_text(json.dumps(record, indent=1) + "\n")
    md = ["# The LQR in a steady wind: still-air design against wind design (validation)", "",
          f"Success on {args.cases} v1 validation cases per level (light / moderate), each "
          "in still air and in a steady wind on top of its turbulence; `" + command
          + f"`; {wall / 60:.1f} min. The designs: `baselines/wind.py`.", "",
          "| task | controller | wind | still-air design | wind design |",
          "|---|---|---|---|---|"]
    for task, est in FLOWN:
        for wname in WINDS:
            sel = {r["design"]: r for r in rows if r["task"] == task
                   and r["wind"] == wname and (r["controller"] == "LQR + EKF") == (est == "ekf")}
            cells = [" / ".join(f"{100 * sel[d][lv]:.0f}" for lv in LEVELS) + " %"
                     for d in ("still-air design", "wind design")]
            md.append(f"| {task} | {sel['wind design']['controller']} | {wname} | "
                      + " | ".join(cells) + " |")
    (dest / "wind_validation.md").write_text("\n".join(md) + "\n")
    print("\n".join(md[4:]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
