"""The single Gymnasium env over the batched core (a batch of one)."""

from __future__ import annotations

import importlib.util
import sys
import textwrap
from collections.abc import Iterator, Mapping
from typing import Any

import gymnasium as gym
import numba.core.event as numba_event
import numpy as np

from ..dynamics import CONTROL_NAMES, N_DIAG
from ..dynamics.kernel import VALIDITY, validity_one
from .batch import AutogyroBatch, make_options
from .core import N_OBS, OBS_CLIP, REASON_TEXT, E, Reason
from .tasks import UNITS, TaskUnit

# info["rotor"]: the validity state of the attached-flow closed-form rotor
VALIDITY_KEYS = tuple(d.name.lower() for d in VALIDITY)

COMPILE_MESSAGE = "alsr_gym: compiling the physics kernel on first use (10-40 s; cached afterwards)"


class _CompileNotice(numba_event.Listener):
    """Says once on stderr that alsr_gym's kernel compiles: numba's "numba:compile" event
    fires only on a cache miss (a cold or stale cache), never on a load from the cache."""

    said = False

    def on_start(self, event: numba_event.Event) -> None:
        if self.said:
            return
        dispatcher = event.data["dispatcher"]
        if getattr(dispatcher, "py_func", None) is None:
            return
        if not dispatcher.py_func.__module__.startswith("alsr_gym."):
            return
        self.said = True
        print(COMPILE_MESSAGE, file=sys.stderr, flush=True)

    def on_end(self, event: numba_event.Event) -> None:
        pass


numba_event.register("numba:compile", _CompileNotice())


def render_modes() -> list[str]:
    """The render modes this install supports: "human" shows the frames in a matplotlib
    window (the ``plot`` extra); "rgb_array" needs numpy alone."""
    return ["rgb_array", "human"] if importlib.util.find_spec("matplotlib") else ["rgb_array"]


OBSERVATION_DOC = """
    Observation Space
    -----------------
    ``Box(-10, 10, (26,), float64)``, each entry scaled (value - center) / scale and
    clipped to +-10; the physical values are measured through the sensors (noise and a
    per-episode bias):

    ====  ==========================  ======  =============
    idx   quantity                    unit    center, scale
    ====  ==========================  ======  =============
    0     airspeed V                  m/s     50, 30
    1     angle of attack alpha       rad     0, 0.5
    2     sideslip beta               rad     0, 0.5
    3-5   body rates p, q, r          rad/s   0, 1
    6     heading psi - psi_ref       rad     0, pi
    7     pitch theta                 rad     0, 1
    8     bank phi                    rad     0, pi
    9-10  north, east position        m       0, 1000
    11    altitude h                  m       300, 300
    12    rotor speed Omega           rad/s   100, 30
    13-19 actuator positions          SI      the action scaling
    20-25 task features               SI      see the task
    ====  ==========================  ======  =============
"""


_REASON_TEXTS = [REASON_TEXT[r] for r in Reason]


class RotorValidity(Mapping[str, float]):
    """``info["rotor"]``: the rotor's validity state at one step, computed when first read.

    A read-only mapping with the keys :data:`VALIDITY_KEYS` (``mu``, ``ct_sigma``,
    ``stalled_fraction``, ``reverse_fraction``, ``alpha_max``), evaluated by the compiled
    model on the step's state, controls and steady wind the first time any key is read;
    pickles and copies as a plain dict. Costs nothing on the steps nobody looks at.
    """

    __slots__ = ("_args", "_values")

    def __init__(self, x: np.ndarray, u: np.ndarray, wind: np.ndarray, pv: np.ndarray,
                 table: np.ndarray) -> None:
        self._args: tuple[np.ndarray, ...] | None = (x, u, wind, pv.copy(), table)
        self._values: dict[str, float] | None = None

    def _dict(self) -> dict[str, float]:
        if self._values is None:
            assert self._args is not None
            x, u, wind, pv, table = self._args
            out = np.empty(len(VALIDITY))
            validity_one(x, u, wind, pv, table, np.empty(13 + N_DIAG), out)
            self._values = dict(zip(VALIDITY_KEYS, out.tolist(), strict=True))
            self._args = None
        return self._values

    def __getitem__(self, key: str) -> float:
        return self._dict()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(VALIDITY_KEYS)

    def __len__(self) -> int:
        return len(VALIDITY_KEYS)

    def __repr__(self) -> str:
        return repr(self._dict())

    def __reduce__(self) -> tuple[Any, ...]:
        return (dict, (self._dict(),))

    def __copy__(self) -> dict[str, float]:
        return dict(self._dict())

    def __deepcopy__(self, memo: dict[int, Any]) -> dict[str, float]:
        return dict(self._dict())


class AutogyroEnv(gym.Env[np.ndarray, np.ndarray]):
    """Base class of the ALSR AV tasks; see the task classes for the docs."""

    # without matplotlib "human" is not advertised: gym.make then applies Gymnasium's
    # HumanRendering wrapper over "rgb_array" (pygame), and check_env passes on a core install
    metadata = {"render_modes": render_modes(), "render_fps": 25}
    task_name = "Stabilize"

    def __init__(self, **kwargs: Any) -> None:
        self.options = make_options(self.task_name, kwargs)
        modes = render_modes()
        if self.options.render_mode == "human" and "human" not in modes:
            raise gym.error.DependencyNotInstalled(
                "render_mode='human' shows the frames with matplotlib, which is not installed: "
                "pip install 'alsr-gym[plot]' (render_mode='rgb_array' needs numpy alone)"
            )
        self.render_mode = self.options.render_mode
        self._batch = AutogyroBatch(self.options, 1)
        self.metadata = {
            **self.metadata,
            "render_modes": modes,
            "render_fps": int(round(self.options.control_rate)),
        }
        k = len(self._batch.action_idx)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (k,), np.float32)
        self.observation_space = gym.spaces.Box(-OBS_CLIP, OBS_CLIP, (N_OBS,), np.float64)
        self.control_names = tuple(CONTROL_NAMES[i] for i in self._batch.action_idx)
        self._renderer: Any = None
        self._ep_return = 0.0

    @property
    def batch(self) -> AutogyroBatch:
        """The underlying batch of one (state arrays, parameters, config)."""
        return self._batch

    @property
    def state(self) -> np.ndarray:
        """True aircraft state x (13,), SI (a copy)."""
        return self._batch.x[0].copy()

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is None and not hasattr(self, "_seeded"):
            # first reset without a seed: draw one from the Gymnasium generator
            seed = int(self.np_random.integers(0, 2**31 - 1))
        self._seeded = True
        self._batch.reset_env(0, seed, options)
        self._ep_return = 0.0
        return self._batch.obs[0].copy(), self._info(False)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        b = self._batch
        if not b.was_reset[0]:
            raise RuntimeError("step() called before reset(); call reset() first")
        if b.terminated[0]:
            raise RuntimeError("step() called after the episode terminated; call reset()")
        a = b.check_actions(action, single=True)
        b.step(a[None, :])
        if self.render_mode is not None:
            b.record(0)  # the flown path, for the renderer
        reward = float(b.reward[0])
        self._ep_return += reward
        terminated = bool(b.terminated[0])
        info = self._info(True)
        if terminated:
            info["episode_metrics"] = b.metrics(0)
        if self.render_mode == "human":
            self.render()
        return b.obs[0].copy(), reward, terminated, False, info

    def _rotor_validity(self, x: np.ndarray | None = None) -> RotorValidity:
        """Where the attached-flow rotor holds at the current state (steady wind only);
        ``x``: a copy of the state already made."""
        b = self._batch
        return RotorValidity(b.x[0].copy() if x is None else x, b.act[0].copy(),
                             b.ep[0, E.WIND_N : E.WIND_N + 3].copy(), b.pv[0],
                             b.stall_table)

    def _info(self, stepped: bool) -> dict[str, Any]:
        b = self._batch
        x = b.x[0].copy()
        info: dict[str, Any] = {
            "state": x,
            "turbulence": b.levels[0],
            "rotor": self._rotor_validity(x),
        }
        if stepped:
            info["reward_terms"] = b.term_dict(0)
            info["reason"] = _REASON_TEXTS[int(b.reason[0])]
            info["success"] = bool(b.success[0])
        return info

    def episode_metrics(self) -> dict[str, Any]:
        """Task metrics of the episode so far (also in ``info`` when it terminates)."""
        return self._batch.metrics(0)

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode")
            return None
        from .render import Renderer

        if not self._batch.was_reset[0]:
            raise RuntimeError("render() called before reset(); call reset() first")
        if self._renderer is None:
            self._renderer = Renderer(self.task_name)
        frame = self._renderer.draw(self._batch, 0)
        if self.render_mode == "human":
            self._renderer.show(frame)
            return None
        return frame

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


_COMMON_ARGS = (
    """
    Arguments
    ---------
    ``gym.make(id, **options)``; every option is validated and an unknown one is an error:
    ``preset`` ("alsr_av" physical, "alsr_av_paper"; v0: "alsr_av_v0"), ``control_rate`` (Hz, 50),
    ``substeps`` (RK4 steps per control step, 1), ``action_mode`` ("delta" about trim or
    "absolute"), ``controls`` (subset of control names), ``actuators`` (True),
    ``sensor_noise`` (scale, 1.0), ``turbulence`` ("none", "light", "moderate", "severe",
    "random" for one of the first three per episode, or a list of levels to draw from),
    ``wind`` (NED m/s), ``gusts`` (True), ``randomize`` (parameters per episode),
    ``ground_effect`` (True; rotor ground effect near the ground), ``radar_altimeter`` (True;
    the landing tasks' height feature from the radar altimeter), ``reward_weights`` (a dict
    of reward-term names to weights that replace the task's; only the reward changes),
    ``render_mode``
    ("rgb_array", numpy alone; "human", a matplotlib window, advertised only where
    matplotlib is installed: the ``plot`` extra).
    ``reset(seed=..., options=...)`` accepts ``state`` (13 states),
    ``trim_speed`` (m/s) and ``deviation`` (13), ``turbulence``, ``disturbance_seed``,
    ``gust`` (bool) and ``wind``.

    Action Space
    ------------
    ``Box(-1, 1, (k,))`` over the chosen controls, in the order rudder, left elevon, right
    elevon, propeller thrust, collective, lateral cyclic, longitudinal cyclic. In "delta"
    mode each is an increment about the trim: +-60 deg of flaps, +-T_max/2 of thrust,
    +-10 deg of rotor controls; in "absolute" mode it spans the control's range (flaps
    +-60 deg, thrust 0 to T_max = 1500 N, collective -2 to 16 deg, cyclics +-10 deg).
    Commands pass first-order actuators (0.05 s, thrust 0.3 s) with rate limits (flaps
    120 deg/s, rotor 30 deg/s, thrust 2000 N/s) and position limits.
"""
    + OBSERVATION_DOC
    + """
    Version History
    ---------------
    * v1: the re-identified model: preset ``alsr_av``, fitted to every published number
      under physical constraints and flown with the new physics options (flapping in the
      hub-wind frame, the rotor's TPP side force, the teeter stop and the hub moment it
      transmits, the tail surfaces' p, q, r velocity terms); rotor ground effect on
      (Cheeseman-Bennett, below a hub height of 4 R); ``info["rotor"]`` gives the
      attached-flow rotor's validity state at every step (mu, C_T/sigma, stalled and
      reverse-flow shares of the disc, largest blade angle of attack); an integrator
      blow-up ends the episode with its own reason, "diverged".
    * v0: the first release's model: preset ``alsr_av_v0`` (fitted to the paper's Tables
      1-2 only; body-axis flapping, none of the new physics options), no ground effect.
      Kept so that its published results stay reproducible; the v0 ids run the current
      code, so they report ``info["rotor"]`` and "diverged" too.
"""
)


def _rst_table(rows: list[tuple[str, ...]], head: tuple[str, ...]) -> str:
    widths = [max(len(r[k]) for r in [head, *rows]) for k in range(len(head))]
    rule = "    " + "  ".join("=" * w for w in widths)
    fmt = [("    " + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True))).rstrip()
           for r in [head, *rows]]
    return "\n".join([rule, fmt[0], rule, *fmt[1:], rule])


def task_doc(unit: TaskUnit, version: str = "v1") -> str:
    """The env docstring of a task, generated from its unit (and the common sections)."""
    w = unit.default_weights
    terms = _rst_table([(n, f"{w[n]:g}") for n in unit.term_names], ("term", "weight"))
    f0 = N_OBS - len(unit.features)
    feats = _rst_table(
        [(str(f0 + k), f.name, f.unit, f"{f.scale:g}") for k, f in enumerate(unit.features)],
        ("idx", "feature", "unit", "scale"),
    )
    reasons = ", ".join(f'"{REASON_TEXT[r]}"' for r in unit.reasons)
    wrap = textwrap.TextWrapper(width=92, initial_indent="    ", subsequent_indent="    ")
    history = "".join(f"\n    * {h}" for h in unit.history)
    return (
        f"ALSR/{unit.name}-{version}: {unit.title}.\n\n"
        "    Description\n    -----------\n" + wrap.fill(unit.description) + "\n\n"
        "    Rewards\n    -------\n"
        "    Weighted terms in ``info[\"reward_terms\"]``:\n\n" + terms + "\n\n"
        + wrap.fill(unit.reward_doc) + "\n\n"
        "    Starting State\n    --------------\n" + wrap.fill(unit.starting_doc) + "\n\n"
        "    Episode End\n    -----------\n"
        + wrap.fill(
            f"Terminated with ``info[\"reason\"]`` one of {reasons}; truncated at "
            f"{unit.max_episode_steps} steps. " + unit.episode_end_doc
        )
        + "\n\n    Task features (the last six observations)\n"
        "    -----------------------------------------\n" + feats + "\n"
        + (f"\n    Task version history\n    --------------------{history}\n"
           if history else "")
        + _COMMON_ARGS
    )


def _env_class(unit: TaskUnit) -> type[AutogyroEnv]:
    cls = type(f"{unit.name}Env", (AutogyroEnv,), {"task_name": unit.name,
                                                    "__doc__": task_doc(unit),
                                                    "__module__": __name__})
    return cls


# one env class per task unit, named as its ids' entry points (StabilizeEnv, ...)
for _unit in UNITS:
    globals()[f"{_unit.name}Env"] = _env_class(_unit)
StabilizeEnv = globals()["StabilizeEnv"]
RecoveryEnv = globals()["RecoveryEnv"]
LandingEnv = globals()["LandingEnv"]
