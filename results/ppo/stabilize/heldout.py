"""PPO Stabilize's five seeds on v1 validation cases 50-249 (moderate and severe).

    python results/ppo/stabilize/heldout.py ROOT WHICH [SEEDS]

ROOT holds ``ppo_stabilize_s<seed>`` run or checkpoint folders (``checkpoints/v1``: WHICH
``model``); WHICH is ``best`` or ``model`` (``PPOPolicy.load``); SEEDS a string of digits
(default 01234). Cases 0-49 are the ones a run selected on with
``eval_turbulence`` moderate, so they are left out. See ``README.md`` beside it.
"""

import sys

import numpy as np

from agents.ppo import PPOPolicy
from alsr_gym.evaluation import evaluate_batch

root, which = sys.argv[1], sys.argv[2]
out = []
for s in [int(x) for x in (sys.argv[3] if len(sys.argv) > 3 else "01234")]:
    pol = PPOPolicy.load(f"{root}/ppo_stabilize_s{s}", which=which)
    res = evaluate_batch(pol, "Stabilize", ["moderate", "severe"], 250, split="validation",
                         set_version="v1")
    mod = np.array([r["success"] for r in res[:250]])[50:]
    sev = np.array([r["success"] for r in res[250:]])[50:]
    out.append((mod.mean(), sev.mean()))
    print(f"s{s}: moderate cases 50-249 {mod.mean():.3f}, severe {sev.mean():.3f}", flush=True)
print("mean", np.mean(out, axis=0))
