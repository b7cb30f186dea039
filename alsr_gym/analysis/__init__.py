"""Trim, linearisation, modal analysis, sweeps, calibration and the paper report."""

from .linearize import LinearModel, linearize
from .modes import MODE_NAMES, MODE_TITLES, ModalAnalysis, Mode, characteristics, modes
from .trim import TrimResult, trim

__all__ = [
    "MODE_NAMES",
    "MODE_TITLES",
    "LinearModel",
    "ModalAnalysis",
    "Mode",
    "TrimResult",
    "characteristics",
    "linearize",
    "modes",
    "trim",
]
