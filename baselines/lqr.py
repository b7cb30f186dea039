"""LQR stability augmentation designed from the model's own linearisation.

Design (per task, per airspeed of a grid over 34-75 m/s):

1. trim (:func:`alsr_gym.analysis.trim`, level; the landing design trims on the 7 deg
   glide path) and linearise (:func:`alsr_gym.analysis.linearize`);
2. keep the design states z = [u, v, w, p, q, r, phi, theta, psi, h, y_e, Omega] (the
   rotor speed is a state of the design), discretise exactly (zero-order hold) at the
   env's control step, and append the seven first-order actuators exactly as the env
   steps them (a+ = a + alpha (c - a), then the aircraft sees a+ over the step; alpha
   from the env's public actuator model, :func:`alsr_gym.envs.models.actuator_model`),
   so the design model is z+ = Phi z + Gamma a+;
3. weight by Bryson's rule, Q = diag(1 / z_max^2), R = diag(1 / c_max^2), from the stated
   largest acceptable deviations :data:`MAX_DEVIATION` and commands :data:`MAX_COMMAND`;
4. solve the discrete Riccati equation with python-control's ``dlqr``, over the controls
   the env lets the controller drive (all seven by default; the others keep zero gains
   and stay at trim, their actuators remain states of the model).

The gains, trims and design models are scheduled on airspeed by linear interpolation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from scipy.linalg import expm

from alsr_gym.analysis import LinearModel, linearize, modes, trim
from alsr_gym.dynamics import CONTROL_NAMES
from alsr_gym.dynamics import ControlIdx as C
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.envs.batch import EnvOptions
from alsr_gym.envs.models import ActuatorModel, actuator_model
from alsr_gym.params import AircraftParams, preset

_DEG = math.pi / 180.0
DESIGN_STATES = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "h", "y_e", "Omega")
_IDX = [S.U, S.V, S.W, S.P, S.Q, S.R, S.PHI, S.THETA, S.PSI, S.ZE, S.YE, S.OMEGA]
_SIGN = np.array([1, 1, 1, 1, 1, 1, 1, 1, 1, -1, 1, 1], dtype=float)  # h = -z_e
NZ = len(DESIGN_STATES)
GRID = (34.0, 39.0, 44.0, 49.0, 53.0, 58.0, 63.0, 68.0, 75.0)
LANDING_GRID = (34.0, 38.0, 42.0, 46.0, 50.0, 55.0, 60.0)
# the engine-out landing: power-off glides (the slowest that trims is about 30 m/s)
FORCED_LANDING_GRID = (30.0, 34.0, 38.0, 42.0, 46.0, 50.0, 54.0, 58.0)
# the engine-out flare's design (its own gains on the same power-off trims)
FLARE = "ForcedLanding flare"
GRIDS = {"Landing": LANDING_GRID, "ForcedLanding": FORCED_LANDING_GRID,
         FLARE: FORCED_LANDING_GRID}

# Bryson's rule: the largest acceptable deviation of each design state, per task
# (inf: not regulated). SI units.
MAX_DEVIATION: dict[str, tuple[float, ...]] = {
    #            u    v    w    p         q         r         phi      theta    psi
    #            h     y_e    Omega
    "Stabilize": (
        2.0,
        3.0,
        3.0,
        10 * _DEG,
        10 * _DEG,
        10 * _DEG,
        3 * _DEG,
        3 * _DEG,
        8 * _DEG,
        10.0,
        math.inf,
        4.0,
    ),
    # Recovery: the pitch and yaw rates held tighter (5 and 3 deg/s, from 10): the task
    # counts a recovery only after 2 s with every body rate under 5 deg/s, and in severe
    # turbulence the yaw rate (then the pitch rate) was what kept the upsets from it.
    # Validation cases 0-299, severe: 45 -> 96 % recovered (moderate 99.7 % both);
    # confirmed on cases 300-599: 43 -> 98 % (moderate 99.7 -> 100 %). 2 deg/s recovers
    # 99 % but spends the rotor-only design's cyclic on the yaw (3 of 10 light upsets)
    "Recovery": (
        4.0,
        3.0,
        4.0,
        10 * _DEG,
        5 * _DEG,
        3 * _DEG,
        5 * _DEG,
        8 * _DEG,
        math.inf,
        math.inf,
        math.inf,
        3.0,
    ),
    "Landing": (
        1.0,
        3.0,
        3.0,
        10 * _DEG,
        10 * _DEG,
        10 * _DEG,
        3 * _DEG,
        3 * _DEG,
        5 * _DEG,
        1.0,
        5.0,
        4.0,
    ),
}
# The engine-out landing: the approach leaves the height free (a glider manages its
# energy by its speed, which the guidance picks: flying slower to climb back to a path
# would steepen the glide) and holds the rotor speed tighter (without thrust the
# collective trades rotor speed for pitch); the flare regulates the height as Landing.
# The bank is held tighter too (1 deg, from 3): the engine-out approach turns (the
# stretch, the turn back, the S-turns) and its bank reference is a coordinated turn's; at 3
# deg it flew 95 % of a 30-38 deg reference (median, light turbulence), at 1 deg 98 %, and
# the bank in the flare is smaller (90th percentile 19 -> 17 deg). LQR + EKF, validation
# cases 0-199 per level, light / moderate: 88.0 / 67.5 -> 91.0 / 71.0 % (0.7-2 deg all
# 88.5-91 / 71-72 %); cases 200-499, which chose nothing: 87.0 / 61.7 -> 91.3 / 67.0 %.
_FORCED_LANDING = {6: 1 * _DEG, 9: math.inf, 11: 1.0}  # phi, h, Omega: Landing's otherwise
MAX_DEVIATION["ForcedLanding"] = tuple(
    _FORCED_LANDING.get(i, v) for i, v in enumerate(MAX_DEVIATION["Landing"])
)
MAX_DEVIATION[FLARE] = (
    5.0,
    3.0,
    5.0,
    10 * _DEG,
    10 * _DEG,
    10 * _DEG,
    3 * _DEG,
    2 * _DEG,
    5 * _DEG,
    math.inf,
    5.0,
    2.0,
)
# the largest acceptable command deviation: rudder, elevons, thrust, theta_0, A1, B1
MAX_COMMAND = (15 * _DEG, 15 * _DEG, 15 * _DEG, 300.0, 2 * _DEG, 2 * _DEG, 2 * _DEG)


def _bryson(max_values: tuple[float, ...]) -> np.ndarray:
    return np.diag([0.0 if math.isinf(v) else 1.0 / v**2 for v in max_values])


@dataclass(frozen=True)
class DesignPoint:
    """One point of the schedule."""

    airspeed: float
    x_trim: np.ndarray  # (13,)
    u_trim: np.ndarray  # (7,)
    linear: LinearModel
    A_d: np.ndarray  # (19, 19) discrete augmented design model [z; a]
    B_d: np.ndarray  # (19, 7)
    K: np.ndarray  # (7, 19): c - u_trim = -K [z - z_trim; a - u_trim]

    def closed_loop_discrete(self) -> np.ndarray:
        return self.A_d - self.B_d @ self.K


def regulated_states(task: str) -> list[int]:
    """Indices of the design states a task regulates (finite :data:`MAX_DEVIATION`)."""
    return [i for i, v in enumerate(MAX_DEVIATION[task]) if math.isfinite(v)]


@lru_cache(maxsize=16)
def env_actuators(preset_name: str = "alsr_av", enabled: bool = True) -> ActuatorModel:
    """The env's actuator model for a preset (``enabled``: the env's ``actuators`` option)."""
    return actuator_model(EnvOptions(preset=preset_name, actuators=enabled))


def design_model(
    lin: LinearModel, dt: float, actuators: ActuatorModel | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Exact discrete augmented model (19 x 19, 19 x 7) at step ``dt`` (s) with the
    env's actuators (default: the default env's)."""
    a = lin.A[np.ix_(_IDX, _IDX)] * np.outer(_SIGN, _SIGN)
    b = lin.B[_IDX, :] * _SIGN[:, None]
    return _with_actuators(a, b, dt, actuators)


def _with_actuators(
    a: np.ndarray, b: np.ndarray, dt: float, actuators: ActuatorModel | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Exact ZOH of (a, b) at ``dt`` with the env's seven first-order actuators appended."""
    n = a.shape[0]
    m = np.zeros((n + 7, n + 7))
    m[:n, :n], m[:n, n:] = a * dt, b * dt
    e = expm(m)
    phi, gam = e[:n, :n], e[:n, n:]
    alpha = (actuators or env_actuators()).lag_factor(dt)
    ad = np.zeros((n + 7, n + 7))
    bd = np.zeros((n + 7, 7))
    ad[:n, :n] = phi
    ad[:n, n:] = gam * (1.0 - alpha)
    ad[n:, n:] = np.diag(1.0 - alpha)
    bd[:n, :] = gam * alpha
    bd[n:, :] = np.diag(alpha)
    return ad, bd


def closed_loop_with_flap_lag(
    point: DesignPoint, params: AircraftParams, dt: float = 0.02, tau: float | None = None
) -> np.ndarray:
    """Discrete closed-loop eigenvalues of the design point's gain on the plant whose disc
    tilt lags by the flap time constant (:mod:`alsr_gym.analysis.flapping`).

    The controller never sees the two flap states; everything else is as designed.
    """
    from alsr_gym.analysis.flapping import flap_lag_linear

    lag = flap_lag_linear(params, point.x_trim, point.u_trim, tau)
    idx = [*_IDX, 13, 14]
    sign = np.concatenate([_SIGN, [1.0, 1.0]])
    a = lag.A[np.ix_(idx, idx)] * np.outer(sign, sign)
    b = lag.B[idx, :] * sign[:, None]
    ad, bd = _with_actuators(a, b, dt)
    k = np.zeros((7, NZ + 2 + 7))
    k[:, :NZ] = point.K[:, :NZ]
    k[:, NZ + 2 :] = point.K[:, NZ:]
    return np.linalg.eigvals(ad - bd @ k)


def dlqr(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Discrete LQR gain by python-control (``dlqr``: the discrete Riccati equation)."""
    import control

    k, _, _ = control.dlqr(a, b, q, r)
    return np.asarray(k)


def design(
    params: AircraftParams,
    task: str,
    airspeed: float,
    dt: float = 0.02,
    controls: tuple[int, ...] | None = None,
    actuators: ActuatorModel | None = None,
) -> DesignPoint:
    """Trim, linearise, discretise and solve the LQR at one airspeed.

    Parameters
    ----------
    params : AircraftParams
    task : {"Stabilize", "Recovery", "Landing"}
    airspeed : float
        Trim airspeed, m/s.
    dt : float
        Control step, s.
    controls : tuple of int, optional
        The controls the controller drives (``ControlIdx``; default all seven); the
        others get zero gains.
    actuators : ActuatorModel, optional
        The env's actuators (default: the default env's, see :func:`env_actuators`).

    Raises
    ------
    ValueError
        When the Riccati problem has no stabilising solution with these controls, or the
        closed loop of the regulated states is not stable.
    """
    cols = list(range(len(C))) if controls is None else sorted(controls)
    if task in ("ForcedLanding", FLARE):
        # engine out: the power-off glide, and no thrust to drive
        tr = trim(params, airspeed, power_off=True).raise_if_failed()
        cols = [c for c in cols if c != C.THRUST]
    else:
        gamma = -7 * _DEG if task == "Landing" else 0.0
        tr = trim(params, airspeed, gamma).raise_if_failed()
    lin = linearize(tr.x, tr.u, params)
    ad, bd = design_model(lin, dt, actuators)
    q = np.zeros((NZ + 7, NZ + 7))
    q[:NZ, :NZ] = _bryson(MAX_DEVIATION[task])
    # a small weight on the actuator states keeps the Riccati problem well posed
    q[NZ:, NZ:] = 1e-6 * _bryson(MAX_COMMAND)
    r = _bryson(MAX_COMMAND)
    # unregulated integrators (heading, height, cross-track) never feed back: leave them
    # out of the Riccati problem (their gains are zero)
    keep = regulated_states(task) + list(range(NZ, NZ + 7))
    k = np.zeros((7, NZ + 7))
    a_k, b_k = ad[np.ix_(keep, keep)], bd[np.ix_(keep, cols)]
    try:
        gain = dlqr(a_k, b_k, q[np.ix_(keep, keep)], r[np.ix_(cols, cols)])
    except (ValueError, ArithmeticError) as e:  # numpy's LinAlgError; slycot's arithmetic
        raise ValueError(
            f"no LQR for {task} at {airspeed:g} m/s, dt {dt:g} s with the controls "
            f"{_names(cols)}: {e}"
        ) from None
    worst = float(np.abs(np.linalg.eigvals(a_k - b_k @ gain)).max())
    # an uncontrollable integrator sits at |z| = 1 to rounding: refuse it with a margin
    if not worst < 1.0 - 1e-9:
        raise ValueError(
            f"the LQR for {task} at {airspeed:g} m/s, dt {dt:g} s with the controls "
            f"{_names(cols)} leaves the regulated states unstable (largest |z| {worst:.4f})"
        )
    k[np.ix_(cols, keep)] = gain
    return DesignPoint(airspeed, tr.x, tr.u, lin, ad, bd, k)


def _names(cols: list[int]) -> list[str]:
    return [CONTROL_NAMES[i] for i in cols]


@dataclass(frozen=True)
class GainSchedule:
    """Design points over airspeed and their linear interpolation (``controls``: the
    driven controls, None for all; ``actuators``: the env's, None for the default's)."""

    task: str
    dt: float
    points: tuple[DesignPoint, ...]
    controls: tuple[int, ...] | None = None
    actuators: ActuatorModel | None = None

    @property
    def speeds(self) -> np.ndarray:
        return np.array([p.airspeed for p in self.points])

    def _weights(self, airspeed: float) -> tuple[int, float]:
        v = self.speeds
        s = float(np.clip(airspeed, v[0], v[-1]))
        k = int(np.clip(np.searchsorted(v, s) - 1, 0, len(v) - 2))
        return k, (s - v[k]) / (v[k + 1] - v[k])

    def at(self, airspeed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(K (7, 19), x_trim (13,), u_trim (7,)) interpolated at ``airspeed`` (m/s)."""
        k, x, u = self.at_many(np.array([airspeed], dtype=float))
        return k[0], x[0], u[0]

    def at_many(self, airspeeds: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`at` for a batch of airspeeds (n,): K (n, 7, 19), x_trim (n, 13),
        u_trim (n, 7)."""
        v = self.speeds
        s = np.clip(np.asarray(airspeeds, dtype=float), v[0], v[-1])
        k = np.clip(np.searchsorted(v, s) - 1, 0, len(v) - 2)
        f = (s - v[k]) / (v[k + 1] - v[k])
        gains, xs, us = self._stacked()
        g = 1.0 - f
        return (
            g[:, None, None] * gains[k] + f[:, None, None] * gains[k + 1],
            g[:, None] * xs[k] + f[:, None] * xs[k + 1],
            g[:, None] * us[k] + f[:, None] * us[k + 1],
        )

    def _stacked(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        cached = self.__dict__.get("_stack")
        if cached is None:
            cached = (
                np.stack([p.K for p in self.points]),
                np.stack([p.x_trim for p in self.points]),
                np.stack([p.u_trim for p in self.points]),
            )
            object.__setattr__(self, "_stack", cached)  # frozen: a derived cache
        return cached

    def closed_loop_check(
        self, params: AircraftParams, airspeed: float, regulated: bool = False
    ) -> tuple[np.ndarray, np.ndarray]:
        """Open- and closed-loop discrete eigenvalues at any airspeed with the scheduled K.

        With ``regulated``, only of the regulated states and the actuators (the unregulated
        integrators keep their eigenvalue 1 and never feed back).
        """
        d = design(params, self.task, airspeed, self.dt, self.controls, self.actuators)
        k, _, _ = self.at(airspeed)
        a_open, a_closed = d.A_d, d.A_d - d.B_d @ k
        if regulated:
            keep = regulated_states(self.task) + list(range(NZ, NZ + 7))
            a_open, a_closed = a_open[np.ix_(keep, keep)], a_closed[np.ix_(keep, keep)]
        return np.linalg.eigvals(a_open), np.linalg.eigvals(a_closed)


@lru_cache(maxsize=8)
def schedule(
    task: str,
    preset_name: str = "alsr_av",
    dt: float = 0.02,
    controls: tuple[int, ...] | None = None,
    actuators: bool = True,
) -> GainSchedule:
    """The gain schedule of a task (cached) at control step ``dt`` (s), driving
    ``controls`` (``ControlIdx``, None: all seven) through the env's actuators
    (``actuators``: the env option of that name). Raises ValueError where no stable
    design exists (see :func:`design`)."""
    params = preset(preset_name)
    grid = GRIDS.get(task, GRID)
    act = env_actuators(preset_name, actuators)
    cols = None if controls is None else tuple(sorted(controls))
    points = tuple(design(params, task, v, dt, cols, act) for v in grid)
    return GainSchedule(task, dt, points, cols, act)


def closed_loop_modes(point: DesignPoint) -> Any:
    """Named modes of the continuous closed loop (actuators taken as ideal)."""
    lin = point.linear
    k_z = point.K[:, :NZ] * _SIGN[None, :]  # back to x coordinates
    k_full = np.zeros((7, 13))
    k_full[:, _IDX] = k_z
    a_cl = lin.A - lin.B @ k_full
    return modes(LinearModel(A=a_cl, B=lin.B, C=lin.C, D=lin.D, x0=lin.x0, u0=lin.u0, y0=lin.y0))


__all__ = [
    "DESIGN_STATES",
    "GRID",
    "MAX_COMMAND",
    "MAX_DEVIATION",
    "C",
    "DesignPoint",
    "GainSchedule",
    "closed_loop_modes",
    "closed_loop_with_flap_lag",
    "design",
    "design_model",
    "dlqr",
    "schedule",
]
