"""Classical baselines: the LQR stability augmentation system and its state estimator.

Needs the ``control`` extra (python-control, filterpy): ``pip install 'alsr-gym[control]'``.
"""

import os
from importlib.util import find_spec

# found, not imported: python-control takes a second to import and is needed only to design
if find_spec("control") is None or find_spec("filterpy") is None:
    raise ImportError("baselines needs the 'control' extra: pip install 'alsr-gym[control]'")

# 13x13 matrices: a threaded BLAS only adds contention (see agents/__init__.py)
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from .controller import GUIDANCE, LandingGuidance, LQRController  # noqa: E402
from .lqr import GainSchedule, design, dlqr, schedule  # noqa: E402

__all__ = ["GUIDANCE", "GainSchedule", "LQRController", "LandingGuidance", "design", "dlqr",
           "schedule"]
