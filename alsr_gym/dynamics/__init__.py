"""The autogyro-mode dynamics of the ALSR AV: pure, batched functions of (x, u, params).

See :mod:`.kernel` for the frames, signs and components, :mod:`.rotor` for the rotor
symbols, and :mod:`.spec` for the state, control and output tables.
"""

from .atmosphere import Atmosphere, isa
from .kernel import N_DIAG, D
from .model import derivatives, diagnostics, outputs, rk4_step
from .spec import (
    CONTROL_NAMES,
    CONTROL_SPEC,
    N_CONTROLS,
    N_OUTPUTS,
    N_STATES,
    OUTPUT_NAMES,
    OUTPUT_SPEC,
    STATE_NAMES,
    STATE_SPEC,
    ControlIdx,
    OutputIdx,
    StateIdx,
    VariableSpec,
)

__all__ = [
    "CONTROL_NAMES",
    "CONTROL_SPEC",
    "N_CONTROLS",
    "N_DIAG",
    "N_OUTPUTS",
    "N_STATES",
    "OUTPUT_NAMES",
    "OUTPUT_SPEC",
    "STATE_NAMES",
    "STATE_SPEC",
    "Atmosphere",
    "ControlIdx",
    "D",
    "OutputIdx",
    "StateIdx",
    "VariableSpec",
    "derivatives",
    "diagnostics",
    "isa",
    "outputs",
    "rk4_step",
]
