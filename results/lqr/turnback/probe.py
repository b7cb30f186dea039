"""Fly one change to the shipped ForcedLanding guidance on the v1 validation split.

    python results/lqr/turnback/probe.py TAG '{"constant": value, ...}' [FIRST:END] [--out DIR]
        [--wind N E D] [--full-state]

The LQR + EKF with ``GUIDANCE["ForcedLanding"]`` and the constants in the JSON object
replaced flies validation cases FIRST to END - 1 (default 0:200) at light and moderate
turbulence. Prints the success per level and, once a run tagged ``base_FIRST_END`` (the
shipped guidance, '{}') is in DIR, the cases won and lost against it; writes each case's
outcome to ``DIR/probe_TAG.json`` (DIR default: runs/probes, not tracked). ``--wind``
adds a steady wind (m/s north, east, down; the approach flies north), ``--full-state``
flies the LQR without its filter. The test split is never flown.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np

from alsr_gym.evaluation import evaluate_batch
from baselines.controller import GUIDANCE, LQRController

LEVELS = ("light", "moderate")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("tag")
    p.add_argument("changes", nargs="?", default="{}", help="JSON object of constants")
    p.add_argument("cases", nargs="?", default="0:200", help="FIRST:END")
    p.add_argument("--out", default="runs/probes")
    p.add_argument("--wind", type=float, nargs=3, default=None, metavar=("N", "E", "D"))
    p.add_argument("--full-state", action="store_true")
    a = p.parse_args()
    first, end = (int(v) for v in a.cases.split(":"))
    changes = json.loads(a.changes)
    guidance = dataclasses.replace(GUIDANCE["ForcedLanding"], **changes)
    t0 = time.time()
    estimator = "none" if a.full_state else "ekf"
    env_kwargs = {"wind": tuple(a.wind)} if a.wind else None
    res = evaluate_batch(LQRController("ForcedLanding", estimator, guidance=guidance),
                         "ForcedLanding", list(LEVELS), end, env_kwargs=env_kwargs,
                         split="validation", set_version="v1")
    success = {lev: [int(bool(e["success"])) for e in res[i * end + first:(i + 1) * end]]
               for i, lev in enumerate(LEVELS)}
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / f"probe_{a.tag}.json").write_text(json.dumps(
        {"changes": changes, "cases": [first, end], "success": success}))
    base_file = out / f"probe_base_{first}_{end}.json"
    base = (json.loads(base_file.read_text())["success"]
            if base_file.exists() and a.tag != f"base_{first}_{end}" else None)
    line = [f"{a.tag} {changes} cases {first}-{end - 1}:"]
    for lev, s in success.items():
        s_ = np.array(s)
        text = f"{lev} {100 * s_.mean():.1f} %"
        if base is not None:
            b = np.array(base[lev])
            won, lost = int(((s_ == 1) & (b == 0)).sum()), int(((s_ == 0) & (b == 1)).sum())
            text += f" (won {won}, lost {lost})"
        line.append(text)
    print(" ".join(line), f"{time.time() - t0:.0f} s", flush=True)


if __name__ == "__main__":
    main()
