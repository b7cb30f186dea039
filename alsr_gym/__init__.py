"""alsr-gym: the ALSR AV autorotating rotor/wing UAV as Gymnasium environments.

Subpackages: :mod:`alsr_gym.params` (vehicle parameters and presets),
:mod:`alsr_gym.dynamics` (the nonlinear model), :mod:`alsr_gym.analysis` (trim,
linearisation, modes, the paper report).

Env versions: ``v1`` (current) flies the re-identified physical preset ``alsr_av`` with
every physics option and ground effect; ``v0`` keeps the first release's preset
(``alsr_av_v0``, no ground effect) so that its published results stay reproducible.
"""

__version__ = "0.2.0"

from gymnasium.envs.registration import register as _register

ENV_VERSION = "v1"
ENV_PRESETS = {"v0": "alsr_av_v0", "v1": "alsr_av"}
_VERSION_KWARGS = {"v0": {"preset": "alsr_av_v0", "ground_effect": False}, "v1": {}}
_STEPS = {"Stabilize": 1500, "Recovery": 1000, "Landing": 3000}
ENV_IDS = tuple(f"ALSR/{t}-{ENV_VERSION}" for t in _STEPS)
LEGACY_ENV_IDS = tuple(f"ALSR/{t}-v0" for t in _STEPS)


def env_id(task: str, version: str = ENV_VERSION) -> str:
    """The registered id of ``task`` ("Stabilize", "Recovery", "Landing") at ``version``."""
    if task not in _STEPS:
        raise ValueError(f"unknown task {task!r}; choose one of {sorted(_STEPS)}")
    if version not in _VERSION_KWARGS:
        versions = sorted(_VERSION_KWARGS)
        raise ValueError(f"unknown env version {version!r}; choose one of {versions}")
    return f"ALSR/{task}-{version}"


for _version, _kwargs in _VERSION_KWARGS.items():
    for _task, _steps in _STEPS.items():
        _register(
            id=env_id(_task, _version),
            entry_point=f"alsr_gym.envs.base:{_task}Env",
            vector_entry_point=f"alsr_gym.envs.vector:make_{_task.lower()}_vector",
            max_episode_steps=_steps,
            kwargs=dict(_kwargs),
        )
