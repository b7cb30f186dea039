"""The batched simulation state shared by the single env and the vector envs.

:class:`AutogyroBatch` owns the arrays the compiled core steps, the validated options,
one ``np.random.Generator`` per env, and the reset logic; :class:`~.base.AutogyroEnv`
is a batch of one, :class:`~.vector.AutogyroVectorEnv` and the SB3 ``VecEnv`` are
batches of N. Because every env of a batch is reset and stepped by the same code with
its own generator, env i of a batch seeded ``s`` equals a single env seeded ``s + i``.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..dynamics import CONTROL_NAMES, CONTROL_SPEC, N_CONTROLS
from ..dynamics import ControlIdx as C
from ..dynamics import StateIdx as S
from ..dynamics.stall import table_for
from ..params import AircraftParams, preset
from . import core, sensors
from .core import N_OBS, N_TERMS, REASON_TEXT, Cfg, E, M, Reason
from .tasks import TASKS, TaskSpec, check_initial_state
from .turbulence import (
    TURBULENCE_LEVELS,
    dryden_discrete,
    stationary_factor,
    stationary_state,
)

_DEG = math.pi / 180.0
PARALLEL_THRESHOLD = 128

# actuator models: time constant (s), rate limit (unit/s)
_TAU = np.array([0.05, 0.05, 0.05, 0.3, 0.05, 0.05, 0.05])
_RATE = np.array([120 * _DEG, 120 * _DEG, 120 * _DEG, 2000.0, 30 * _DEG, 30 * _DEG, 30 * _DEG])
# sensor noise and bias (1 sigma) on y (13) then sink rate and ground speed, SI: the
# declared sensors (envs/sensors.py)
_NOISE_STD = sensors.NOISE_STD
_BIAS_STD = sensors.BIAS_STD


@dataclass(frozen=True)
class EnvOptions:
    """Every option of the ALSR envs (each a ``gym.make`` keyword).

    Attributes
    ----------
    preset : str
        Parameter preset (``alsr_av``: physical live inflow; ``alsr_av_paper``).
    control_rate : float
        Control steps per second (Hz).
    substeps : int
        RK4 steps per control step.
    action_mode : {"delta", "absolute"}
        ``delta``: actions are increments about the trim controls; ``absolute``: the
        actions span each control's range.
    controls : tuple of str or None
        Names of the controls the action drives (default all seven, in
        ``CONTROL_NAMES`` order); the others stay at trim.
    actuators : bool
        First-order lag, rate and position limits on every control.
    sensor_noise : float
        Scale on the nominal sensor noise and biases (0: perfect sensors).
    turbulence : str or tuple of str
        ``none``, ``light``, ``moderate``, ``severe``, ``random`` (one of the first three
        per episode), or several of the four levels, one drawn per episode (uniformly,
        from the episode's generator).
    wind : tuple of 3 floats
        Steady wind, NED, m/s.
    gusts : bool
        One discrete 1-cosine gust per episode (Stabilize and Recovery).
    randomize : bool
        Randomise mass (+-5 %), c.g. (+-3 cm), the mass spreads behind the inertias
        (sum m x^2, sum m y^2, sum m z^2) and rotor inertia (+-10 %) per episode.
    ground_effect : bool
        Simulate with the rotor's ground effect (Cheeseman-Bennett; ground plane z_e = 0).
        Trims, the task samplers and the references stay out of ground effect, as flown at
        altitude. Off in the v0 ids.
    radar_altimeter : bool
        The landing tasks' "radar height" feature from the radar altimeter
        (:mod:`.sensors`); off: the barometric altitude, as in the v0 ids.
    reward_weights : tuple of (str, float) pairs
        Weights that replace the task's own for the reward terms named (the names of
        ``info["reward_terms"]``; ``gym.make`` takes a dict): finite and >= 0. Only the
        reward changes; observations, endings and success are the task's. Default none.
    """

    task: str = "Stabilize"
    preset: str = "alsr_av"
    control_rate: float = 50.0
    substeps: int = 1
    action_mode: str = "delta"
    controls: tuple[str, ...] | None = None
    actuators: bool = True
    sensor_noise: float = 1.0
    turbulence: str | tuple[str, ...] = "light"
    wind: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gusts: bool = True
    randomize: bool = False
    ground_effect: bool = True
    radar_altimeter: bool = True
    reward_weights: tuple[tuple[str, float], ...] = ()
    render_mode: str | None = None
    max_episode_steps: int | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if self.task not in TASKS:
            raise ValueError(f"unknown task {self.task!r}; choose one of {sorted(TASKS)}")
        if not isinstance(self.preset, str):
            raise ValueError(f"preset must be a preset name (a string), got {self.preset!r}")
        preset(self.preset)  # raises on an unknown preset
        _real("control_rate", self.control_rate)
        if not (math.isfinite(self.control_rate) and 1.0 <= self.control_rate <= 1000.0):
            raise ValueError(f"control_rate must be in [1, 1000] Hz, got {self.control_rate!r}")
        if (isinstance(self.substeps, (bool, np.bool_))
                or not isinstance(self.substeps, (int, np.integer))
                or not 1 <= self.substeps <= 100):
            raise ValueError(f"substeps must be an int in [1, 100], got {self.substeps!r}")
        h = 1.0 / (self.control_rate * self.substeps)
        if h > MAX_RK4_STEP + 1e-12:
            need = math.ceil(1.0 / (self.control_rate * MAX_RK4_STEP) - 1e-9)
            raise ValueError(
                f"control_rate {self.control_rate!r} Hz with substeps {self.substeps} gives RK4 "
                f"steps of {h:.3g} s, above the {MAX_RK4_STEP} s the model is integrated "
                f"accurately with; use substeps >= {need}"
            )
        if not isinstance(self.action_mode, str) or self.action_mode not in ("delta", "absolute"):
            raise ValueError(f"action_mode must be 'delta' or 'absolute', got {self.action_mode!r}")
        if self.controls is not None:
            bad = [c for c in self.controls if c not in CONTROL_NAMES]
            if bad or not self.controls or len(set(self.controls)) != len(self.controls):
                raise ValueError(
                    f"controls must be distinct names from {CONTROL_NAMES}, got {self.controls!r}"
                )
        for name in ("actuators", "gusts", "randomize", "ground_effect", "radar_altimeter"):
            check_flag(name, getattr(self, name))
        _real("sensor_noise", self.sensor_noise)
        if not (math.isfinite(self.sensor_noise) and 0.0 <= self.sensor_noise <= 10.0):
            raise ValueError(f"sensor_noise must be in [0, 10], got {self.sensor_noise!r}")
        check_turbulence(self.turbulence, "turbulence")
        check_wind(self.wind, "wind")
        check_reward_weights(self.reward_weights, self.spec.term_names)
        if self.render_mode not in (None, "rgb_array", "human"):
            raise ValueError(
                f"render_mode must be None, 'rgb_array' or 'human', got {self.render_mode!r}"
            )
        if self.max_episode_steps is not None and (
            isinstance(self.max_episode_steps, (bool, np.bool_))
            or not isinstance(self.max_episode_steps, (int, np.integer))
            or self.max_episode_steps < 1
        ):
            raise ValueError(
                f"max_episode_steps must be None or an int >= 1, got {self.max_episode_steps!r}"
            )

    @property
    def spec(self) -> TaskSpec:
        return TASKS[self.task]

    @property
    def dt(self) -> float:
        return 1.0 / self.control_rate

    @property
    def control_indices(self) -> tuple[int, ...]:
        if self.controls is None:
            return tuple(range(N_CONTROLS))
        return tuple(sorted(CONTROL_NAMES.index(c) for c in self.controls))


def check_turbulence(value: Any, what: str) -> str | tuple[str, ...]:
    """A turbulence option: a level, ``random``, or a list of distinct levels to draw
    from (returned as a tuple)."""
    if isinstance(value, str):
        if value not in (*TURBULENCE_LEVELS, "random"):
            raise ValueError(f"{what} must be one of {(*TURBULENCE_LEVELS, 'random')} or a "
                             f"list of levels, got {value!r}")
        return value
    if isinstance(value, (list, tuple)):
        bad = [v for v in value if not isinstance(v, str) or v not in TURBULENCE_LEVELS]
        if not value or bad or len(set(value)) != len(value):
            raise ValueError(f"{what}: a list of turbulence levels must name distinct levels "
                             f"from {TURBULENCE_LEVELS}, at least one, got {list(value)!r}")
        return tuple(value)
    raise ValueError(f"{what} must be a level name or a list of them, got {value!r}")


def make_options(task: str, kwargs: Mapping[str, Any]) -> EnvOptions:
    """Validated options from ``gym.make`` keywords; an unknown keyword is an error."""
    allowed = {f for f in EnvOptions.__dataclass_fields__ if f != "task"}
    unknown = sorted(set(kwargs) - allowed)
    if unknown:
        raise TypeError(
            f"unknown option(s) {unknown} for ALSR/{task}; valid options: {sorted(allowed)}"
        )
    kw = dict(kwargs)
    if kw.get("controls") is not None:
        if isinstance(kw["controls"], str):
            raise ValueError(
                f"controls must be a list of control names, got the string {kw['controls']!r}"
            )
        kw["controls"] = tuple(kw["controls"])
    if "wind" in kw:
        kw["wind"] = tuple(check_wind(kw["wind"], "wind"))
    if "turbulence" in kw:
        kw["turbulence"] = check_turbulence(kw["turbulence"], "turbulence")
    if isinstance(kw.get("reward_weights"), Mapping):
        kw["reward_weights"] = tuple(kw["reward_weights"].items())
    return EnvOptions(task=task, **kw)


def check_reward_weights(value: Any, names: tuple[str, ...]) -> None:
    """``reward_weights``: (term name, weight) pairs with the task's term names, each once,
    the weights finite and >= 0."""
    if not isinstance(value, tuple) or not all(
        isinstance(p, tuple) and len(p) == 2 and isinstance(p[0], str) for p in value
    ):
        raise ValueError(
            "reward_weights must be a dict of reward-term names to weights (or a tuple of "
            f"(name, weight) pairs), got {value!r}"
        )
    seen = [n for n, _ in value]
    unknown = sorted(set(seen) - set(names))
    if unknown:
        raise ValueError(f"reward_weights: unknown reward term(s) {unknown}; this task's "
                         f"terms are {list(names)}")
    if len(set(seen)) != len(seen):
        raise ValueError(f"reward_weights names a term twice: {seen}")
    for n, w in value:
        _real(f"reward_weights[{n!r}]", w)
        if not (math.isfinite(w) and w >= 0.0):
            raise ValueError(f"reward_weights[{n!r}] must be finite and >= 0, got {w!r}")


# The largest RK4 step (s). Measured with the default preset: the fastest eigenvalue of
# the linearised model over the trim envelope and the task start states is |lambda| =
# 10.6 1/s (74 m/s), so RK4's stability limit (|lambda h| < 2.79) is h = 0.26 s; one RK4
# step per control step diverged at 3 Hz (h = 0.33 s) in random-action episodes of every
# task, and 5 s of open-loop flight from an upset is off by 0.1 m/s at h = 0.2 s and by
# 4e-4 m/s at 0.05 s against h = 2.5 ms. 0.05 s keeps a factor 5 from the stability limit.
MAX_RK4_STEP = 0.05
# largest steady wind (m/s), as an option and per reset
MAX_WIND = 30.0


def _real(name: str, value: Any) -> None:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.number)):
        raise ValueError(f"{name} must be a real number, got {value!r}")


def check_flag(name: str, value: Any) -> bool:
    """``value`` if it is a real boolean (True, False, numpy bools), else a ValueError."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(
            f"{name} must be True or False, got {value!r} ({type(value).__name__}); strings "
            "such as 'no' and numbers are not accepted"
        )
    return bool(value)


def check_wind(value: Any, name: str) -> np.ndarray:
    """Three finite NED components (m/s) under :data:`MAX_WIND`."""
    try:
        w = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        w = None
    if (
        isinstance(value, str)
        or w is None
        or w.shape != (3,)
        or not np.all(np.isfinite(w))
        or np.linalg.norm(w) > MAX_WIND
    ):
        raise ValueError(
            f"{name} must be 3 finite NED components (m/s) under {MAX_WIND} m/s, got {value!r}"
        )
    return w


def _seed_value(value: Any, name: str) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < 0:
        raise ValueError(f"{name} must be an int >= 0, got {value!r}")
    return int(value)


_RESET_KEYS = {"state", "trim_speed", "deviation", "turbulence", "disturbance_seed", "gust", "wind"}


def _cfg_vector(opts: EnvOptions, params: AircraftParams) -> np.ndarray:
    cfg = np.zeros(Cfg.SIZE)
    spec = opts.spec
    cfg[Cfg.DT] = opts.dt
    cfg[Cfg.SUBSTEPS] = opts.substeps
    cfg[Cfg.DELTA_MODE] = 1.0 if opts.action_mode == "delta" else 0.0
    cfg[Cfg.ACTUATORS] = 1.0 if opts.actuators else 0.0
    cfg[Cfg.NOISE] = opts.sensor_noise
    cfg[Cfg.TASK] = spec.task
    cfg[Cfg.OMEGA_NOM] = params.rotor.nominal_speed
    lo = np.array([s.low for s in CONTROL_SPEC])
    hi = np.array([s.high for s in CONTROL_SPEC])
    hi[C.THRUST] = params.propulsion.max_thrust
    cfg[Cfg.ACT_LO : Cfg.ACT_LO + 7] = lo
    cfg[Cfg.ACT_HI : Cfg.ACT_HI + 7] = hi
    cfg[Cfg.ACT_CENTER : Cfg.ACT_CENTER + 7] = 0.5 * (lo + hi)
    if opts.action_mode == "absolute":
        scale = 0.5 * (hi - lo)
    else:
        scale = np.array(
            [
                60 * _DEG,
                60 * _DEG,
                60 * _DEG,
                0.5 * params.propulsion.max_thrust,
                10 * _DEG,
                10 * _DEG,
                10 * _DEG,
            ]
        )
    cfg[Cfg.ACT_SCALE : Cfg.ACT_SCALE + 7] = scale
    # a task's own limits (the engine-out task holds the thrust at zero); the action and
    # observation scaling stay the aircraft's
    for j, low, high in spec.control_limits:
        cfg[Cfg.ACT_LO + j] = low
        cfg[Cfg.ACT_HI + j] = high
    cfg[Cfg.TAU : Cfg.TAU + 7] = 1.0 - np.exp(-opts.dt / _TAU)
    cfg[Cfg.RATE : Cfg.RATE + 7] = _RATE
    mask = np.zeros(7)
    mask[list(opts.control_indices)] = 1.0
    cfg[Cfg.MASK : Cfg.MASK + 7] = mask
    cfg[Cfg.NOISE_STD : Cfg.NOISE_STD + 15] = _NOISE_STD
    cfg[Cfg.W : Cfg.W + len(spec.weights)] = spec.weights
    for name, weight in opts.reward_weights:
        cfg[Cfg.W + spec.term_names.index(name)] = weight
    cfg[Cfg.TERMINAL_TERM] = int(spec.terms.TERMINAL)
    cfg[Cfg.GROUND_HANDLED] = 1.0 if spec.ground_handled else 0.0
    cfg[Cfg.RADAR] = 1.0 if opts.radar_altimeter else 0.0
    cfg[Cfg.FEATURE_SCALE : Cfg.FEATURE_SCALE + len(spec.features)] = [
        f.scale for f in spec.features
    ]
    cfg[Cfg.OMEGA_LOW] = 0.9 * params.rotor.nominal_speed
    cfg[Cfg.OMEGA_HIGH] = 1.1 * params.rotor.nominal_speed
    cfg.setflags(write=False)
    return cfg


@functools.lru_cache(maxsize=4096)
def _dryden_cached(
    level: str, altitude_10m: int, speed_1ms: int, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Discrete Dryden filters at 10 m / 1 m/s resolution, with their stationary factor."""
    coeffs = dryden_discrete(level, altitude_10m * 10.0, float(speed_1ms), dt)
    return coeffs, stationary_factor(coeffs)


def _randomized(params: AircraftParams, rng: np.random.Generator) -> AircraftParams:
    m, r, t, pr = params.mass, params.rotor, params.tail, params.propulsion
    k = rng.uniform(0.9, 1.1, 4)
    dx, dz = rng.uniform(-0.03, 0.03, 2)
    # the inertias through the body's spreads sum m x^2, sum m y^2, sum m z^2 (each
    # +-10 %), so that every draw is a rigid body (I_xx = S_y + S_z, ...) even for a
    # preset near the triangle inequality
    sx, sy, sz = (
        0.5 * (m.iyy + m.izz - m.ixx) * k[0],
        0.5 * (m.ixx + m.izz - m.iyy) * k[1],
        0.5 * (m.ixx + m.iyy - m.izz) * k[2],
    )
    mass = replace(
        m,
        mass=m.mass * rng.uniform(0.95, 1.05),
        ixx=sy + sz,
        iyy=sx + sz,
        izz=sx + sy,
    )
    # moving the c.g. by (dx, dz) moves every component by (-dx, -dz) in body axes
    rotor = replace(r, polar_inertia=r.polar_inertia * k[3], hub_x=r.hub_x - dx, hub_z=r.hub_z - dz)
    tail = replace(t, hs_x=t.hs_x - dx, hs_z=t.hs_z - dz, vs_x=t.vs_x - dx, vs_z=t.vs_z - dz)
    prop = replace(pr, thrust_x=pr.thrust_x - dx, thrust_z=pr.thrust_z - dz)
    return replace(params, mass=mass, rotor=rotor, tail=tail, propulsion=prop)


class AutogyroBatch:
    """N aircraft, their episode data and generators; stepped by :mod:`.core`."""

    def __init__(self, opts: EnvOptions, num_envs: int = 1) -> None:
        if (isinstance(num_envs, (bool, np.bool_)) or not isinstance(num_envs, (int, np.integer))
                or num_envs < 1):
            raise ValueError(f"num_envs must be an int >= 1, got {num_envs!r}")
        num_envs = int(num_envs)
        self.opts = opts
        self.n = num_envs
        self.params = preset(opts.preset)
        # what the kernel flies; trims and samplers use self.params (out of ground effect)
        self.sim_params = (
            replace(self.params, options=replace(self.params.options, ground_effect=True))
            if opts.ground_effect
            else self.params
        )
        self.cfg = _cfg_vector(opts, self.params)
        # the blade-stall table the kernel reads (a placeholder with the option off)
        self.stall_table = table_for(self.sim_params)
        self.spec = opts.spec
        self.max_steps = opts.max_episode_steps
        n = num_envs
        self.x = np.zeros((n, 13))
        self.act = np.zeros((n, 7))
        self.ep = np.zeros((n, E.SIZE))
        self.mem = np.zeros((n, M.SIZE))
        self.keys = np.zeros(n, dtype=np.uint64)
        self.pv = np.tile(self.sim_params.packed, (n, 1))
        self.obs = np.zeros((n, N_OBS))
        self.scratch = np.zeros((core.SCRATCH_ROWS, core.SCRATCH))
        self.reward = np.zeros(n)
        self.terms = np.zeros((n, N_TERMS))
        self.terminated = np.zeros(n, dtype=np.bool_)
        self.reason = np.zeros(n, dtype=np.int64)
        self.success = np.zeros(n, dtype=np.bool_)
        self.rngs = [np.random.default_rng() for _ in range(n)]
        self.levels = ["none"] * n
        self.action_idx = np.array(opts.control_indices)
        self._full_action = np.zeros((n, 7))
        self._all_controls = len(self.action_idx) == 7
        self._term_names = self.spec.term_names
        self.trajectories: list[list[np.ndarray]] = [[] for _ in range(n)]
        self.was_reset = np.zeros(n, dtype=np.bool_)

    # ----------------------------------------------------------------- reset
    def reset_env(
        self, i: int, seed: int | None = None, options: Mapping[str, Any] | None = None
    ) -> None:
        """Reset env i (its generator re-seeded when ``seed`` is given)."""
        if seed is not None:
            self.rngs[i] = np.random.default_rng(_seed_value(seed, "seed"))
        if options is not None and not isinstance(options, Mapping):
            raise ValueError(f"reset options must be a dict, got {type(options).__name__}")
        options = dict(options or {})
        unknown = sorted(set(options) - _RESET_KEYS)
        if unknown:
            raise ValueError(f"unknown reset option(s) {unknown}; valid: {sorted(_RESET_KEYS)}")
        rng = self.rngs[i]
        spec = self.spec
        params = _randomized(self.sim_params, rng) if self.opts.randomize else self.sim_params
        self.pv[i] = params.packed
        x0, u_trim, speed = spec.sample(self.params, rng)
        omega_nom = self.params.rotor.nominal_speed
        if "state" in options and ("trim_speed" in options or "deviation" in options):
            raise ValueError(
                "options['state'] replaces the initial state; it cannot be combined with "
                "'trim_speed' or 'deviation'"
            )
        if "trim_speed" in options:
            _real("options['trim_speed']", options["trim_speed"])
            speed = float(options["trim_speed"])
            if not (math.isfinite(speed) and 30.0 <= speed <= 78.0):
                raise ValueError(f"options['trim_speed'] must be in [30, 78] m/s, got {speed!r}")
            x0, u_trim = spec.trim_point(self.params, speed)
            x0 = x0.copy()
            if spec.place is not None:
                x0 = spec.place(x0)
        if "deviation" in options:
            dev = np.asarray(options["deviation"], dtype=float)
            if dev.shape != (13,) or not np.all(np.isfinite(dev)):
                raise ValueError("options['deviation'] must be 13 finite numbers")
            x0 = check_initial_state(
                x0 + dev, omega_nom, "the state of options['deviation'] (the start plus it)"
            )
        if "state" in options:
            x0 = check_initial_state(options["state"], omega_nom)
            v = float(np.linalg.norm(x0[:3]))
            speed = v
            _, u_trim = spec.trim_point(self.params, float(np.clip(v, 34.0, 75.0)))
        level = check_turbulence(options.get("turbulence", self.opts.turbulence),
                                 "options['turbulence']")
        if level == "random":
            level = str(rng.choice(["none", "light", "moderate"]))
        elif isinstance(level, tuple):
            level = str(rng.choice(list(level)))
        self.levels[i] = level
        dseed = options.get("disturbance_seed")
        if dseed is not None:
            dseed = _seed_value(dseed, "options['disturbance_seed']")
        drng = np.random.default_rng(dseed) if dseed is not None else rng
        ep = self.ep[i]
        ep[:] = 0.0
        ep[E.U_TRIM : E.U_TRIM + 7] = u_trim
        # the reference: the trim for Stabilize, the initial state otherwise
        xref = x0
        if spec.reference is not None:
            xref = spec.reference(self.params, x0, speed, "state" in options)
        ep[E.X_REF : E.X_REF + 13] = xref
        ep[E.V_REF] = speed
        wind = check_wind(options.get("wind", self.opts.wind), "options['wind']")
        ep[E.WIND_N : E.WIND_N + 3] = wind
        gust = check_flag(
            "options['gust']", options.get("gust", self.opts.gusts and spec.gusts)
        )
        if gust:
            ep[E.GUST_T0] = drng.uniform(2.0, 10.0)
            ep[E.GUST_TAU] = drng.uniform(20.0, 100.0) / max(speed, 20.0)
            amp = drng.uniform(2.0, 6.0)
            az = drng.uniform(0, 2 * math.pi)
            el = drng.uniform(-math.pi / 2, math.pi / 2)
            ep[E.GUST_N : E.GUST_N + 3] = amp * np.array(
                [math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)]
            )
        h0 = -x0[S.ZE]
        coeffs, factor = _dryden_cached(
            level, int(round(max(h0, 10.0) / 10.0)), int(round(max(speed, 20.0))), self.opts.dt
        )
        ep[E.DRYDEN : E.DRYDEN + 21] = coeffs
        ep[E.BIAS : E.BIAS + 15] = drng.normal(0.0, 1.0, 15) * _BIAS_STD
        ep[E.H0] = h0
        self.keys[i] = np.uint64(drng.integers(0, 2**63 - 1))
        mem = self.mem[i]
        mem[:] = 0.0
        mem[M.MIN_OMEGA] = x0[S.OMEGA]
        mem[M.TURB : M.TURB + 5] = stationary_state(coeffs, drng, factor)
        if spec.reset_memory is not None:
            spec.reset_memory(mem, x0, ep)
        self.x[i] = x0
        self.act[i] = u_trim
        self.terminated[i] = False
        self.reason[i] = Reason.NONE
        self.success[i] = False
        self.trajectories[i] = [x0[[S.XE, S.YE, S.ZE]].copy()]
        self.was_reset[i] = True
        core.observe_batch(
            np.array([i]),
            self.x,
            self.act,
            self.ep,
            self.mem,
            self.keys,
            self.cfg,
            self.obs,
            self.scratch,
        )

    # ------------------------------------------------------------------ step
    def check_actions(self, actions: Any, single: bool) -> np.ndarray:
        a = np.asarray(actions, dtype=np.float64)
        k = len(self.action_idx)
        want = (k,) if single else (self.n, k)
        if a.shape != want:
            raise ValueError(f"action must have shape {want}, got {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError(f"action must be finite, got {a}")
        return a

    def _core_args(self, actions: np.ndarray) -> tuple[np.ndarray, ...]:
        """The core's arguments for one step: the seven-control actions, then the arrays."""
        if self._all_controls:
            full = np.ascontiguousarray(actions.reshape(self.n, 7))
        else:
            full = self._full_action
            full[:, self.action_idx] = actions.reshape(self.n, -1)
        return (
            full,
            self.x,
            self.act,
            self.ep,
            self.mem,
            self.keys,
            self.pv,
            self.stall_table,
            self.cfg,
            self.obs,
            self.reward,
            self.terms,
            self.terminated,
            self.reason,
            self.success,
            self.scratch,
        )

    def _core(self) -> Any:
        return core.step_batch_parallel if self.n >= PARALLEL_THRESHOLD else core.step_batch

    def step(self, actions: np.ndarray) -> None:
        """Advance every env one control step (actions (N, k), float64; the core clips them
        to [-1, 1])."""
        self._core()(*self._core_args(actions))

    def step_out(self, actions: np.ndarray) -> core.StepOut:
        """:meth:`step`, returning fresh arrays (obs, reward, terminated, truncated, state,
        success) that the core's threads fill as they step (no copies afterwards)."""
        n = self.n
        out = (
            np.empty_like(self.obs),
            np.empty(n),
            np.empty(n, dtype=np.bool_),
            np.empty(n, dtype=np.bool_),
            np.empty_like(self.x),
            np.empty(n, dtype=np.bool_),
        )
        max_steps = -1 if self.max_steps is None else int(self.max_steps)
        self._core()(*self._core_args(actions), max_steps, out)
        return out

    def truncated(self) -> np.ndarray:
        if self.max_steps is None:
            return np.zeros(self.n, dtype=np.bool_)
        return (self.mem[:, M.STEP] >= self.max_steps) & ~self.terminated

    # ------------------------------------------------------------------ info
    def term_dict(self, i: int) -> dict[str, float]:
        """The weighted reward terms of env i's last step, by name."""
        names = self._term_names
        w = self.cfg[Cfg.W : Cfg.W + len(names)]
        return dict(zip(names, (w * self.terms[i, : len(names)]).tolist(), strict=True))

    def metrics(self, i: int) -> dict[str, Any]:
        mem, x = self.mem[i], self.x[i]
        out: dict[str, Any] = {
            "success": bool(self.success[i]),
            "reason": REASON_TEXT[Reason(int(self.reason[i]))] or "time limit",
            "episode_time": float(mem[M.TIME]),
            "altitude_loss": float(mem[M.MAX_ALT_LOSS]),
            "min_rotor_speed": float(mem[M.MIN_OMEGA]),
            "control_effort": float(mem[M.EFFORT]),
        }
        out.update(self.spec.metrics(mem, x, int(self.reason[i]), bool(self.success[i])))
        return out

    def record(self, i: int) -> None:
        self.trajectories[i].append(self.x[i, [S.XE, S.YE, S.ZE]].copy())


def sequence_of(value: Any, n: int, name: str) -> Sequence[Any]:
    """Broadcast a per-env seed (None, an int or a list of n ints or Nones) to a list of n."""
    if value is None:
        return [None] * n
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
        return [_seed_value(value, name) + i for i in range(n)]
    if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Sequence | np.ndarray):
        raise ValueError(
            f"{name} must be None, an int >= 0 or a list of {n} of them, got {value!r}"
        )
    vals = list(value)
    if len(vals) != n:
        raise ValueError(f"{name} must have {n} entries (one per env), got {len(vals)}")
    return [None if v is None else _seed_value(v, f"{name}[{k}]") for k, v in enumerate(vals)]
