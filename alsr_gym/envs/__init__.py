"""Gymnasium environments of the ALSR AV: Stabilize, Recovery and Landing (namespace ALSR)."""

from .base import AutogyroEnv, LandingEnv, RecoveryEnv, StabilizeEnv
from .core import REASON_TEXT, Reason
from .evaluation import (
    EVALUATION_LEVELS,
    EVALUATION_SEEDS,
    EVALUATION_VERSION,
    EVALUATION_VERSIONS,
    SPLITS,
    evaluation_set,
)
from .tasks import TASKS
from .vector import AutogyroVectorEnv

__all__ = [
    "EVALUATION_LEVELS",
    "EVALUATION_SEEDS",
    "EVALUATION_VERSION",
    "EVALUATION_VERSIONS",
    "REASON_TEXT",
    "SPLITS",
    "TASKS",
    "AutogyroEnv",
    "AutogyroVectorEnv",
    "LandingEnv",
    "Reason",
    "RecoveryEnv",
    "StabilizeEnv",
    "evaluation_set",
]
