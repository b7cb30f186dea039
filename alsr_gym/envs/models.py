"""The env's public models: actuators, sensors, observation and action scaling.

What a controller designed outside the env needs to know of it (the LQR and its EKF in
``baselines/``): the first-order actuators it steps, the sensors it measures through, how
an observation decodes to physical values and how a physical command encodes to an
action. Every function takes a made env (``gym.make``, wrapped or not; the vector and SB3
envs too) or its :class:`~.batch.EnvOptions`, and returns frozen values read from the
env's own definitions, so they are the numbers the env steps with (a test ties them to
one env step). Arrays are read-only, SI and radians, in ``CONTROL_NAMES`` /
``OUTPUT_NAMES`` order.

The numbers come from the env's declarations (:mod:`.sensors`, the actuator and action
tables of :mod:`.batch`); a controller reads this module.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..dynamics import CONTROL_NAMES, OUTPUT_NAMES
from ..params import preset
from . import batch as _batch
from . import sensors
from .batch import EnvOptions
from .layout import N_FEATURES, Cfg
from .sensors import RadarAltimeter

# the env measures y (13) and, for the task features, the sink rate and the ground speed
MEASURED_NAMES: tuple[str, ...] = (*OUTPUT_NAMES, "sink_rate", "ground_speed")


def env_options(env: Any) -> EnvOptions:
    """The validated options of an ALSR env (or ``env`` itself when it is EnvOptions).

    Parameters
    ----------
    env : gymnasium.Env, VectorEnv, the SB3 VecEnv or EnvOptions
        A made env, wrapped or not (read through ``env.unwrapped``).

    Raises
    ------
    TypeError
        When ``env`` is not an ALSR env.
    """
    if isinstance(env, EnvOptions):
        return env
    for candidate in (env, getattr(env, "unwrapped", None)):
        opts = getattr(candidate, "options", None)
        if isinstance(opts, EnvOptions):
            return opts
    raise TypeError(
        f"expected an ALSR env (gym.make('ALSR/...')) or EnvOptions, got {type(env).__name__}"
    )


def _frozen(a: Any) -> np.ndarray:
    out = np.array(a, dtype=float)
    out.setflags(write=False)
    return out


def _cfg(opts: EnvOptions) -> np.ndarray:
    return _batch._cfg_vector(opts, preset(opts.preset))


@dataclass(frozen=True, eq=False)
class ActuatorModel:
    """The seven first-order actuators the env steps each control step.

    Over a step of ``dt`` the env moves each actuator by
    ``a+ = a + (1 - exp(-dt / tau)) (c - a)`` from its command ``c`` (clipped to
    ``[low, high]``), limits the move to ``rate_limit dt`` and clips ``a+`` to
    ``[low, high]``; the aircraft sees ``a+`` over the step. With ``enabled`` False the
    actuator is at its (clipped) command at once.

    Attributes
    ----------
    names : tuple of str
        Control names (7).
    time_constant : ndarray, shape (7,)
        First-order time constants tau, s.
    rate_limit : ndarray, shape (7,)
        Largest rate, rad/s (thrust N/s).
    low, high : ndarray, shape (7,)
        Position limits, rad (thrust N).
    enabled : bool
        The env's ``actuators`` option.
    """

    names: tuple[str, ...]
    time_constant: np.ndarray
    rate_limit: np.ndarray
    low: np.ndarray
    high: np.ndarray
    enabled: bool

    def lag_factor(self, dt: float) -> np.ndarray:
        """Share of the command error closed over one step ``dt`` (s), shape (7,):
        ``1 - exp(-dt / tau)``, or ones when the actuators are off."""
        if not self.enabled:
            return np.ones(len(self.names))
        return 1.0 - np.exp(-dt / self.time_constant)


def actuator_model(env: Any) -> ActuatorModel:
    """The actuators of an env or EnvOptions (see :class:`ActuatorModel`)."""
    opts = env_options(env)
    cfg = _cfg(opts)
    return ActuatorModel(
        names=CONTROL_NAMES,
        time_constant=_frozen(_batch._TAU),
        rate_limit=_frozen(cfg[Cfg.RATE : Cfg.RATE + 7]),
        low=_frozen(cfg[Cfg.ACT_LO : Cfg.ACT_LO + 7]),
        high=_frozen(cfg[Cfg.ACT_HI : Cfg.ACT_HI + 7]),
        enabled=bool(opts.actuators),
    )


@dataclass(frozen=True, eq=False)
class SensorModel:
    """What the env measures: each of :data:`MEASURED_NAMES` (y, then the sink rate and
    the ground speed of the task features) plus a bias drawn once per episode from
    N(0, bias_std^2) and white noise N(0, noise_std^2) at every step.

    Attributes
    ----------
    names : tuple of str
        The measured quantities (15).
    noise_std, bias_std : ndarray, shape (15,)
        Standard deviations in each quantity's SI unit, already scaled by ``scale``.
    scale : float
        The env's ``sensor_noise`` option (0: perfect sensors).
    radar : RadarAltimeter
        The landing tasks' radar altimeter (its range, beam and noise, before ``scale``;
        :mod:`alsr_gym.envs.sensors`).
    """

    names: tuple[str, ...]
    noise_std: np.ndarray
    bias_std: np.ndarray
    scale: float
    radar: RadarAltimeter = sensors.RADAR


def sensor_model(env: Any) -> SensorModel:
    """The sensors of an env or EnvOptions (see :class:`SensorModel`)."""
    opts = env_options(env)
    k = float(opts.sensor_noise)
    return SensorModel(
        names=MEASURED_NAMES,
        noise_std=_frozen(k * sensors.NOISE_STD),
        bias_std=_frozen(k * sensors.BIAS_STD),
        scale=k,
    )


@dataclass(frozen=True, eq=False)
class ObservationScaling:
    """How an observation decodes: ``obs = (value - center) / scale``, clipped to +-10.

    Layout: the 13 measured outputs y (:data:`~alsr_gym.dynamics.OUTPUT_NAMES`; heading
    relative to the episode's reference), the 7 actuator positions, the 6 task features
    (the task unit's ``features``, centred at 0).

    Attributes
    ----------
    output_center, output_scale : ndarray, shape (13,)
        Of y, SI.
    actuator_center, actuator_scale : ndarray, shape (7,)
        Of the actuator positions (the action scaling's, see :func:`action_scaling`).
    feature_names : tuple of str
        The task's features (6).
    feature_scale : ndarray, shape (6,)
        Of the task features, SI.
    """

    output_center: np.ndarray
    output_scale: np.ndarray
    actuator_center: np.ndarray
    actuator_scale: np.ndarray
    feature_names: tuple[str, ...]
    feature_scale: np.ndarray

    @property
    def n_outputs(self) -> int:
        return len(self.output_center)

    def feature_index(self, name: str) -> int:
        """Position of a task feature by name (ValueError naming the task's features)."""
        if name not in self.feature_names:
            raise ValueError(f"no task feature {name!r}; the task has {self.feature_names}")
        return self.feature_names.index(name)

    def decode(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Physical (y (13,), actuator positions (7,), task features (6,)) of one
        observation (26,), or of a batch (n, 26) row by row; values the env clipped stay
        clipped."""
        n = self.n_outputs
        y = obs[..., :n] * self.output_scale + self.output_center
        act = obs[..., n : n + 7] * self.actuator_scale + self.actuator_center
        feat = obs[..., n + 7 : n + 7 + N_FEATURES] * self.feature_scale
        return y, act, feat


def observation_scaling(env: Any) -> ObservationScaling:
    """The observation scaling of an env or EnvOptions (see :class:`ObservationScaling`)."""
    opts = env_options(env)
    cfg = _cfg(opts)
    features = opts.spec.features
    return ObservationScaling(
        output_center=_frozen(sensors.OUTPUT_CENTER),
        output_scale=_frozen(sensors.OUTPUT_SCALE),
        actuator_center=_frozen(cfg[Cfg.ACT_CENTER : Cfg.ACT_CENTER + 7]),
        actuator_scale=_frozen(cfg[Cfg.ACT_SCALE : Cfg.ACT_SCALE + 7]),
        feature_names=tuple(f.name for f in features),
        feature_scale=_frozen([f.scale for f in features]),
    )


@dataclass(frozen=True, eq=False)
class ActionScaling:
    """How an action in [-1, 1] maps to the physical commands.

    For each driven control j (``indices``), command ``c_j = offset_j + a_j scale_j``,
    where the offset is the episode's trim control in ``delta`` mode and ``center`` in
    ``absolute`` mode; the controls not driven stay at the trim. Commands are then clipped
    to the actuators' position limits.

    Attributes
    ----------
    mode : {"delta", "absolute"}
    indices : tuple of int
        The controls the action drives, in action order (``ControlIdx``).
    names : tuple of str
        Their names.
    center, scale : ndarray, shape (7,)
        Per control, SI (``center`` is the offset of ``absolute`` mode).
    """

    mode: str
    indices: tuple[int, ...]
    names: tuple[str, ...]
    center: np.ndarray
    scale: np.ndarray

    def offset(self, trim: np.ndarray) -> np.ndarray:
        """The command at action 0, shape (7,), given the episode's trim controls (7,)."""
        return np.asarray(trim) if self.mode == "delta" else self.center

    def encode(self, command: np.ndarray, trim: np.ndarray) -> np.ndarray:
        """The action (k,), unclipped, that commands ``command`` (7,) on the driven
        controls (batches (n, 7) row by row, ``trim`` (n, 7) or (7,))."""
        return ((command - self.offset(trim)) / self.scale)[..., list(self.indices)]

    def decode(self, action: np.ndarray, trim: np.ndarray) -> np.ndarray:
        """The commands (7,) of an action (k,) before the position limits, as the env
        forms them."""
        cmd = np.array(trim, dtype=float)
        idx = list(self.indices)
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        cmd[idx] = self.offset(trim)[idx] + a * self.scale[idx]
        return cmd


def action_scaling(env: Any) -> ActionScaling:
    """The action scaling of an env or EnvOptions (see :class:`ActionScaling`)."""
    opts = env_options(env)
    cfg = _cfg(opts)
    idx = tuple(opts.control_indices)
    return ActionScaling(
        mode=opts.action_mode,
        indices=idx,
        names=tuple(CONTROL_NAMES[i] for i in idx),
        center=_frozen(cfg[Cfg.ACT_CENTER : Cfg.ACT_CENTER + 7]),
        scale=_frozen(cfg[Cfg.ACT_SCALE : Cfg.ACT_SCALE + 7]),
    )


__all__ = [
    "MEASURED_NAMES",
    "ActionScaling",
    "ActuatorModel",
    "ObservationScaling",
    "SensorModel",
    "action_scaling",
    "actuator_model",
    "env_options",
    "observation_scaling",
    "sensor_model",
]
