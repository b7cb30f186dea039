"""Score controllers on the fixed evaluation sets (compatibility name).

The runner lives in :mod:`alsr_gym.evaluation` (core dependencies only), shared by
``agents`` and ``baselines``; this module re-exports it for code written against
``agents.evaluate``.
"""

from alsr_gym.evaluation import (
    Controller,
    RandomPolicy,
    Summary,
    ZeroPolicy,
    evaluate,
    evaluate_batch,
    run_episode,
    summarize,
    timed,
    wilson,
)

__all__ = [
    "Controller",
    "RandomPolicy",
    "Summary",
    "ZeroPolicy",
    "evaluate",
    "evaluate_batch",
    "run_episode",
    "summarize",
    "timed",
    "wilson",
]
