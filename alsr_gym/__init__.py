"""alsr-gym: the ALSR AV autorotating rotor/wing UAV as Gymnasium environments.

Subpackages: :mod:`alsr_gym.params` (vehicle parameters and presets),
:mod:`alsr_gym.dynamics` (the nonlinear model), :mod:`alsr_gym.analysis` (trim,
linearisation, modes, the paper report).
"""

__version__ = "0.1.0"

from gymnasium.envs.registration import register as _register

ENV_IDS = ("ALSR/Stabilize-v0", "ALSR/Recovery-v0", "ALSR/Landing-v0")
_STEPS = {"Stabilize": 1500, "Recovery": 1000, "Landing": 3000}

for _task, _steps in _STEPS.items():
    _register(
        id=f"ALSR/{_task}-v0",
        entry_point=f"alsr_gym.envs.base:{_task}Env",
        vector_entry_point=f"alsr_gym.envs.vector:make_{_task.lower()}_vector",
        max_episode_steps=_steps,
    )
