"""Classical baselines: the LQR stability augmentation system and its state estimator."""

from .controller import LQRController
from .lqr import GainSchedule, design, dlqr, schedule

__all__ = ["GainSchedule", "LQRController", "design", "dlqr", "schedule"]
