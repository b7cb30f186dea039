"""alsr-gym: the ALSR AV autorotating rotor/wing UAV as Gymnasium environments.

Subpackages: :mod:`alsr_gym.params` (vehicle parameters and presets),
:mod:`alsr_gym.dynamics` (the nonlinear model), :mod:`alsr_gym.analysis` (trim,
linearisation, modes, the paper report).
"""

__version__ = "0.1.0"
