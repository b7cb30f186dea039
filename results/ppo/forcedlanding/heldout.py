"""PPO ForcedLanding's three seeds on v1 validation cases 50-249 (light and moderate).

    python results/ppo/forcedlanding/heldout.py ROOT WHICH [SEEDS]

ROOT holds ``ppo_forcedlanding_s<seed>`` run or checkpoint folders (``checkpoints/v1``:
WHICH ``model``); WHICH is ``best`` or ``model`` (``PPOPolicy.load``); SEEDS a string of
digits (default 012). Light cases 0-49 are the ones a run selects its best model on, so
cases 0-49 are left out at both levels. See ``README.md`` beside it.
"""

import sys

import numpy as np

from agents.ppo import PPOPolicy
from alsr_gym.evaluation import evaluate_batch

root, which = sys.argv[1], sys.argv[2]
out = []
for s in [int(x) for x in (sys.argv[3] if len(sys.argv) > 3 else "012")]:
    pol = PPOPolicy.load(f"{root}/ppo_forcedlanding_s{s}", which=which)
    res = evaluate_batch(pol, "ForcedLanding", ["light", "moderate"], 250, split="validation",
                         set_version="v1")
    light = np.array([r["success"] for r in res[:250]])[50:]
    mod = np.array([r["success"] for r in res[250:]])[50:]
    down = [r for r in res if r["reason"] == "touchdown"]
    sink = np.median([r["touchdown_sink_rate"] for r in down]) if down else float("nan")
    out.append((light.mean(), mod.mean()))
    print(f"s{s}: cases 50-249 light {light.mean():.3f}, moderate {mod.mean():.3f}; "
          f"{len(down)} of {len(res)} graded touchdowns, median sink {sink:.1f} m/s",
          flush=True)
print("mean light / moderate", np.round(np.mean(out, axis=0), 3))
