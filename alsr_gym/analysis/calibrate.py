"""Fit chosen unknown parameters, within physical bounds, to the paper's tables.

Residuals (each divided by the paper's tolerance, so 1 means "at the tolerance"):

- Table 1, at each of the three airspeeds: theta, theta_0, A1, B1 over 0.5 deg, and
  T_prop over 3 % of the paper's value;
- Table 2, at 53 m/s: real and imaginary parts of each of the six modes over
  10 % of |lambda_paper|.

Each target group has a weight. The solver is bounded least squares; each evaluation
re-trims the three points (warm-started from the last evaluation) and re-linearises.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy import optimize

from ..params import AircraftParams
from .linearize import linearize
from .modes import MODE_NAMES, modes
from .paper import TABLE1, TABLE2, TABLE2_AIRSPEED
from .trim import trim

_DEG = math.pi / 180.0


@dataclass(frozen=True)
class Unknown:
    """A parameter to fit: dotted path (``"rotor.cd2"``), bounds, and why those bounds."""

    path: str
    lower: float
    upper: float
    reason: str = ""


def get_param(params: AircraftParams, path: str) -> float:
    """Value of a dotted parameter path such as ``"mass.ixx"``."""
    obj: Any = params
    for part in path.split("."):
        obj = getattr(obj, part)
    return float(obj)


def set_param(params: AircraftParams, path: str, value: float) -> AircraftParams:
    """A copy of ``params`` with the dotted ``path`` set to ``value`` (validated)."""
    parts = path.split(".")
    changes: dict[str, Any]
    if len(parts) == 1:
        changes = {parts[0]: value}
        return replace(params, **changes)
    if len(parts) != 2:
        raise ValueError(f"parameter path {path!r} is too deep")
    head, name = parts
    changes = {head: replace(getattr(params, head), **{name: value})}
    return replace(params, **changes)


def with_values(params: AircraftParams, values: Mapping[str, float]) -> AircraftParams:
    """Apply several dotted-path values at once."""
    for path, v in values.items():
        params = set_param(params, path, v)
    return params


@dataclass(frozen=True)
class Weights:
    """Weights of the target groups."""

    trim_angles: float = 1.0
    trim_thrust: float = 1.0
    eigenvalues: float = 1.0


@dataclass(frozen=True)
class CalibrationResult:
    """The fit and how good it is.

    Attributes
    ----------
    params : AircraftParams
        The fitted parameters.
    values : dict
        Fitted value of each unknown.
    residuals : dict
        Each named residual in tolerance units (|r| <= 1: within the paper tolerance).
    cost : float
        1/2 sum of squared weighted residuals.
    success : bool
        Every residual within tolerance.
    evaluations : int
    seconds : float
    """

    params: AircraftParams
    values: dict[str, float]
    residuals: dict[str, float]
    cost: float
    success: bool
    evaluations: int
    seconds: float

    def report(self) -> str:
        """A plain-text table of the fitted values and the residuals."""
        lines = ["fitted parameters:"]
        lines += [f"  {k:32s} = {v:.6g}" for k, v in self.values.items()]
        lines.append("residuals (tolerance units; |r| <= 1 is within the paper tolerance):")
        lines += [
            f"  {k:32s} {v:+.3f}{'' if abs(v) <= 1 else '   <-- outside'}"
            for k, v in self.residuals.items()
        ]
        lines.append(f"cost {self.cost:.4g}, {self.evaluations} evaluations, {self.seconds:.1f} s")
        return "\n".join(lines)


class _Objective:
    def __init__(
        self,
        base: AircraftParams,
        unknowns: Sequence[Unknown],
        weights: Weights,
        progress: Callable[[str], None] | None,
    ) -> None:
        self.base = base
        self.unknowns = list(unknowns)
        self.weights = weights
        self.progress = progress
        self.warm: dict[int, np.ndarray] = {}
        self.evaluations = 0
        self.best = math.inf
        self.t0 = time.perf_counter()
        self.names = self._names()

    @staticmethod
    def _names() -> list[str]:
        names = []
        for row in TABLE1:
            v = round(row.u)
            names += [
                f"trim{v}.theta",
                f"trim{v}.T_prop",
                f"trim{v}.theta_0",
                f"trim{v}.A1",
                f"trim{v}.B1",
            ]
        for m in MODE_NAMES:
            names += [f"eig.{m}.re", f"eig.{m}.im"]
        names.append("J >= N I_beta")
        return names

    def params_for(self, z: np.ndarray) -> AircraftParams:
        return with_values(
            self.base, {u.path: float(v) for u, v in zip(self.unknowns, z, strict=True)}
        )

    def residuals(self, z: np.ndarray) -> np.ndarray:
        self.evaluations += 1
        try:
            p = self.params_for(z)
        except ValueError:
            return np.full(len(self.names), 1e3)
        w = self.weights
        res: list[float] = []
        trims = []
        for i, row in enumerate(TABLE1):
            tr = trim(p, row.airspeed, initial=self.warm.get(i))
            if not tr.success:
                tr = trim(p, row.airspeed)
            if tr.success:
                self.warm[i] = np.array(list(tr.unknowns.values()))
            trims.append(tr)
            ang = w.trim_angles / (0.5 * _DEG)
            res += [
                ang * (tr.x[10] - row.theta_deg * _DEG),
                w.trim_thrust * (tr.u[3] - row.t_prop) / (0.03 * row.t_prop),
                ang * (tr.u[4] - row.theta0_deg * _DEG),
                ang * (tr.u[5] - row.a1_deg * _DEG),
                ang * (tr.u[6] - row.b1_deg * _DEG),
            ]
            if not tr.success:
                res[-5:] = [r + 50.0 for r in res[-5:]]
        tr53 = (
            trims[1]
            if abs(TABLE1[1].airspeed - TABLE2_AIRSPEED) < 1e-9
            else trim(p, TABLE2_AIRSPEED)
        )
        try:
            ma = modes(linearize(tr53.x, tr53.u, p))
            for m in MODE_NAMES:
                target = TABLE2[m]
                got = ma[m].eigenvalue
                s = w.eigenvalues / (0.1 * abs(target))
                res += [s * (got.real - target.real), s * (got.imag - target.imag)]
        except (ValueError, KeyError, np.linalg.LinAlgError):
            res += [1e3] * (2 * len(MODE_NAMES))
        # physical consistency: the rotor's polar inertia holds at least its blades' flap
        # inertia about the teeter axis (J >= N I_beta); a one-sided penalty
        blades = p.rotor.n_blades * p.rotor.blade_flap_inertia()
        res.append(max(0.0, blades - p.rotor.polar_inertia) / (0.02 * p.rotor.polar_inertia))
        out = np.asarray(res)
        cost = 0.5 * float(out @ out)
        if cost < self.best:
            self.best = cost
        if self.progress is not None and self.evaluations % 25 == 0:
            self.progress(
                f"calibrate: {self.evaluations:5d} evaluations, best cost "
                f"{self.best:10.4f}, {time.perf_counter() - self.t0:6.1f} s"
            )
        return out

    def unweighted(self, z: np.ndarray) -> dict[str, float]:
        saved = self.weights
        self.weights = Weights()
        try:
            r = self.residuals(z)
        finally:
            self.weights = saved
        return dict(zip(self.names, (float(v) for v in r), strict=True))


def calibrate(
    base: AircraftParams,
    unknowns: Sequence[Unknown],
    *,
    weights: Weights | None = None,
    max_evaluations: int = 4000,
    progress: Callable[[str], None] | None = None,
) -> CalibrationResult:
    """Fit ``unknowns`` of ``base`` to Table 1 and Table 2.

    Parameters
    ----------
    base : AircraftParams
        Starting point; also supplies every parameter that is not fitted.
    unknowns : sequence of Unknown
        Parameters to fit with their bounds; the start is clipped into the bounds.
    weights : Weights, optional
    max_evaluations : int
        Limit on objective evaluations (each: three trims and one linearisation).
    progress : callable, optional
        Receives a progress line every 25 evaluations (e.g. ``print``).

    Returns
    -------
    CalibrationResult
        Its residuals are unweighted, in tolerance units.
    """
    if not unknowns:
        raise ValueError("calibrate: give at least one unknown")
    for u in unknowns:
        if not u.lower < u.upper:
            raise ValueError(f"calibrate: bounds of {u.path} are empty")
        get_param(base, u.path)  # raises AttributeError on a misspelt path
    obj = _Objective(base, unknowns, weights or Weights(), progress)
    lo = np.array([u.lower for u in unknowns])
    hi = np.array([u.upper for u in unknowns])
    z0 = np.clip([get_param(base, u.path) for u in unknowns], lo, hi)
    sol = optimize.least_squares(
        obj.residuals,
        z0,
        bounds=(lo, hi),
        x_scale=hi - lo,
        diff_step=1e-5,
        max_nfev=max_evaluations,
        method="trf",
        ftol=1e-12,
        xtol=1e-12,
        gtol=1e-12,
    )
    z = np.asarray(sol.x)
    res = obj.unweighted(z)
    fitted = obj.params_for(z)
    return CalibrationResult(
        params=fitted,
        values={u.path: float(v) for u, v in zip(unknowns, z, strict=True)},
        residuals=res,
        cost=float(sol.cost),
        success=all(abs(v) <= 1 for v in res.values()),
        evaluations=obj.evaluations,
        seconds=time.perf_counter() - obj.t0,
    )


def print_progress(line: str) -> None:
    """Progress printer for :func:`calibrate` that flushes (for long runs)."""
    print(line, file=sys.stderr, flush=True)


# The unknowns fitted for the presets, with bounds from physical plausibility.
DEFAULT_UNKNOWNS: tuple[Unknown, ...] = (
    Unknown("rotor.lift_slope", 5.0, 6.3, "thin aerofoil 2 pi less thickness/3-D losses"),
    Unknown("mass.mass", 280.0, 330.0, "~300 kg estimate with 170 lb of fuel"),
    Unknown("rotor.induced_power_factor", 1.0, 1.6, "non-uniform wake: 1.1-1.3 typical"),
    Unknown("rotor.cd0", 0.008, 0.045, "blunt elliptical section: above a NACA 0012's 0.008"),
    Unknown("rotor.cd2", 0.1, 1.5, "drag rise with blade AoA (Prouty's polar has ~0.4/rad^2)"),
    Unknown("rotor.lock_number", 1.5, 6.0, "heavy rigid blades: below a helicopter's 6-10"),
    Unknown("rotor.polar_inertia", 10.0, 20.0, "MODEL.md s.5: poorly identified, 10-17"),
    Unknown("rotor.hub_x", -0.40, 0.05, "hub slightly aft of the c.g. (paper)"),
    Unknown("rotor.hub_z", -1.0, -0.4, "hub above the c.g. on a short mast"),
    Unknown("airframe.drag_area", 0.05, 0.15, "clean 300 kg UAV fuselage, hub and tail"),
    Unknown("tail.hs_area", 0.4, 1.0, "MODEL.md s.5 0.70 +- 40 %"),
    Unknown("tail.hs_incidence", -6 * _DEG, 2 * _DEG, "small, leading edge down"),
    Unknown("tail.vs_area", 0.8, 1.8, "net of three fins, 1.25 +- 40 %"),
    Unknown("tail.vs_z", -0.5, 0.3, "inverted central fin: centre of pressure near the c.g."),
    Unknown("propulsion.thrust_z", -0.2, 0.3, "thrust line within 0.3 m of the c.g."),
    Unknown("mass.ixx", 12.0, 45.0, "radii of gyration 0.2-0.4 m for a slender body"),
    Unknown("mass.iyy", 70.0, 180.0, "radii of gyration 0.5-0.75 m"),
    Unknown("mass.izz", 80.0, 200.0, "radii of gyration 0.5-0.8 m"),
    Unknown("mass.ixz", -5.0, 20.0, "small product of inertia"),
    Unknown("options.b1s_inflow_factor", 1.0, 2.5, "inflow-gradient factor, MODEL.md s.3"),
)
