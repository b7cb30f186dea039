"""Copy finished training runs into ``checkpoints/`` and record their published metrics.

    python -m agents.publish runs/ppo_stabilize runs/residual_landing ...

For each run: ``model.zip``, ``vecnormalize.pkl``, ``config.json`` (config, seed, wall
clock, throughput) and ``learning_curve.csv`` are copied to ``checkpoints/<run name>/``;
the final model (not the best-on-evaluation one, which was picked on the evaluation cases
themselves) is scored on 20 light-turbulence cases and the figures go to
``checkpoints/published.json``, which ``tests/training`` checks.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

from .evaluate import evaluate, summarize
from .ppo import PPOPolicy

FILES = ("model.zip", "vecnormalize.pkl", "config.json", "learning_curve.csv")
CASES = 20
LEVEL = "light"


def publish(runs: list[str], dest: str | Path = "checkpoints") -> dict[str, dict[str, object]]:
    dest = Path(dest)
    dest.mkdir(exist_ok=True)
    path = dest / "published.json"
    published = json.loads(path.read_text()) if path.exists() else {}
    for run in runs:
        src = Path(run)
        out = dest / src.name
        out.mkdir(exist_ok=True)
        for f in FILES:
            shutil.copy2(src / f, out / f)
        pol = PPOPolicy.load(out)
        task = json.loads((out / "config.json").read_text())["config"]["task"]
        s = summarize(evaluate(pol, task, LEVEL, CASES))
        published[src.name] = {"task": task, "turbulence": LEVEL, "cases": CASES,
                               "success": s.success, "return": s.metrics["return"][0]}
        print(f"{src.name}: success {s.success:.2f}, return {s.metrics['return'][0]:.2f}")
    path.write_text(json.dumps(published, indent=1, sort_keys=True))
    return published


if __name__ == "__main__":
    publish(sys.argv[1:])
