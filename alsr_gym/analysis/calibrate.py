"""Fit chosen unknown parameters, within physical bounds, to every published number.

Residuals (each divided by the paper's tolerance, so 1 means "at the tolerance"):

- Table 1, at each of the three airspeeds: theta, theta_0, A1, B1 over 0.5 deg, and
  T_prop over 3 % of the paper's value;
- Table 2, at 53 m/s: real and imaginary parts of each of the six modes over
  10 % of |lambda_paper|, and each mode's stability (the sign of its real part) as a
  one-sided residual, zero once right by a fifth of the paper's real part;
- Tables 4-6 (autogyro rows), at each trim: dp/dt per deg of A1, dq/dt per deg of B1,
  dr/dt per deg of rudder over 10 %; the 34 m/s elevator value over 15 %;
- Fig. 2: the sign of the nonlinear model's rotor-speed change 1 s after a +0.25 deg
  collective step from each trim, as a one-sided residual that is zero once the sign is
  right by :data:`FIG2_MARGIN`;
- physical constraints as one-sided penalties (:func:`physical_constraints`): a rigid
  body's inertia with the rotor's and the fuselage's height spread, and a rotor polar
  inertia no less than its blades' plus a hub's.

Each target group has a weight. The solver is bounded least squares; each evaluation
re-trims the three points (warm-started from the last evaluation) and re-linearises.
The result carries the local uncertainty of each parameter (from the residual Jacobian,
in the sense "the change that moves the residuals by one tolerance unit"), the singular
values of the scaled Jacobian and the parameters the data leave unconstrained.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from scipy import optimize

from ..dynamics import ControlIdx as C
from ..dynamics import StateIdx as S
from ..dynamics import rk4_step
from ..params import AircraftParams
from .linearize import linearize
from .modes import MODE_NAMES, modes
from .paper import (
    CONTROL_TABLE,
    ELEVATOR_34,
    FIG2_SIGNS,
    FIG2_STEP_DEG,
    FIG2_WINDOW,
    TABLE1,
    TABLE2,
    TABLE2_AIRSPEED,
)
from .sweeps import control_effectiveness
from .trim import TrimResult, trim

# Fig. 2 residual: the sign must be right by this much rotor speed, rad/s
FIG2_MARGIN = 0.02
# Smallest I_xx + I_yy - I_zz of a body with height (2 sum m z^2): the rotor (about 25 kg
# at 0.65 m above the c.g.) gives 21 kg m^2, a 280 kg fuselage with a 0.15 m radius of
# gyration in z another 13; 30 kg m^2 is a floor, not an estimate.
MIN_INERTIA_HEIGHT_SPREAD = 30.0
# A hub's own polar inertia on top of the blades' (a ~10 kg hub and controls at 0.2 m)
MIN_HUB_POLAR_INERTIA = 0.5

_DEG = math.pi / 180.0


@dataclass(frozen=True)
class Unknown:
    """A parameter to fit: dotted path (``"rotor.cd2"``), bounds, and why those bounds."""

    path: str
    lower: float
    upper: float
    reason: str = ""


# Derived unknowns that keep a physical constraint satisfied by construction (the fit
# moves the slack, never across the constraint): applied after every plain path.
#   mass.izz_slack: I_zz = I_xx + I_yy - MIN_INERTIA_HEIGHT_SPREAD - slack (slack >= 0)
#   rotor.polar_inertia_slack: J = N I_beta + MIN_HUB_POLAR_INERTIA + slack (slack >= 0)
DERIVED_PATHS = ("mass.izz_slack", "rotor.polar_inertia_slack")


def get_param(params: AircraftParams, path: str) -> float:
    """Value of a dotted parameter path such as ``"mass.ixx"`` (or a derived slack)."""
    if path == "mass.izz_slack":
        m = params.mass
        return m.ixx + m.iyy - MIN_INERTIA_HEIGHT_SPREAD - m.izz
    if path == "rotor.polar_inertia_slack":
        r = params.rotor
        return r.polar_inertia - r.n_blades * r.blade_flap_inertia() - MIN_HUB_POLAR_INERTIA
    obj: Any = params
    for part in path.split("."):
        obj = getattr(obj, part)
    return float(obj)


def set_param(params: AircraftParams, path: str, value: float) -> AircraftParams:
    """A copy of ``params`` with the dotted ``path`` set to ``value`` (validated)."""
    if path == "mass.izz_slack":
        m = params.mass
        izz = m.ixx + m.iyy - MIN_INERTIA_HEIGHT_SPREAD - value
        return replace(params, mass=replace(m, izz=izz))
    if path == "rotor.polar_inertia_slack":
        r = params.rotor
        j = r.n_blades * r.blade_flap_inertia() + MIN_HUB_POLAR_INERTIA + value
        return replace(params, rotor=replace(r, polar_inertia=j))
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
    """Apply several dotted-path values at once (derived slacks last)."""
    values = dict(values)
    if "mass.izz_slack" in values:
        # the inertias in one step, so that no intermediate set breaks the triangle rule
        m = params.mass
        ixx = values.pop("mass.ixx", m.ixx)
        iyy = values.pop("mass.iyy", m.iyy)
        izz = ixx + iyy - MIN_INERTIA_HEIGHT_SPREAD - values.pop("mass.izz_slack")
        values.pop("mass.izz", None)
        params = replace(params, mass=replace(m, ixx=ixx, iyy=iyy, izz=izz))
    for path, v in sorted(values.items(), key=lambda kv: kv[0] in DERIVED_PATHS):
        params = set_param(params, path, v)
    return params


@dataclass(frozen=True)
class Weights:
    """Weights of the target groups."""

    trim_angles: float = 1.0
    trim_thrust: float = 1.0
    eigenvalues: float = 1.0
    stability: float = 1.0
    control: float = 1.0
    fig2: float = 1.0
    constraints: float = 10.0


# The live inflow's induced-velocity feedback damps the rotor-speed loop, so no physical
# live-inflow parameter set has the paper's unstable phugoid (docs/model.md): its fit does
# not weight the stability signs, which would otherwise trade every other target for it.
LIVE_WEIGHTS = Weights(stability=0.0)


def physical_constraints(params: AircraftParams) -> dict[str, float]:
    """Margins of the physical constraints (>= 0 when satisfied), in kg m^2.

    The body-axis inertias of a rigid body satisfy I_xx + I_yy - I_zz = 2 sum m z^2 and
    the two other permutations (2 sum m y^2, 2 sum m x^2): each moment no larger than the
    sum of the other two, by the body's spread along the third axis. Floors:

    - ``vertical spread``: 2 sum m z^2 >= MIN_INERTIA_HEIGHT_SPREAD (rotor and fuselage
      height);
    - ``lateral spread``: 2 sum m y^2 >= J (the rotor alone, averaged over a turn, has
      sum m y^2 = J / 2);
    - ``longitudinal spread``: 2 sum m x^2 >= J (likewise);
    - ``J >= blades + hub``: J - N I_beta - MIN_HUB_POLAR_INERTIA.

    I_xz is left out of the sums (it is a few per cent of I_xx in every preset).
    """
    m, r = params.mass, params.rotor
    j = r.polar_inertia
    blades = r.n_blades * r.blade_flap_inertia()
    return {
        "vertical spread": m.ixx + m.iyy - m.izz - MIN_INERTIA_HEIGHT_SPREAD,
        "lateral spread": m.ixx + m.izz - m.iyy - j,
        "longitudinal spread": m.iyy + m.izz - m.ixx - j,
        "J >= blades + hub": j - blades - MIN_HUB_POLAR_INERTIA,
    }


def fig2_response(
    params: AircraftParams,
    tr: TrimResult,
    step_deg: float = FIG2_STEP_DEG,
    duration: float = FIG2_WINDOW,
    dt: float = 0.01,
) -> np.ndarray:
    """Rotor-speed change (rad/s) after a collective step from the trim ``tr``.

    The nonlinear model (RK4 at ``dt``), controls held at trim plus the step; returns
    Omega(t) - Omega_trim at t = dt, 2 dt, ..., ``duration`` (s).
    """
    x = tr.x.copy()
    u = tr.u.copy()
    u[C.THETA0] += step_deg * _DEG
    n = round(duration / dt)
    out = np.empty(n)
    for k in range(n):
        x = rk4_step(x, u, params, dt)
        out[k] = x[S.OMEGA] - tr.x[S.OMEGA]
    return out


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
    uncertainty : dict
        Local 1-sigma of each unknown (its units): the change that, with the others
        re-adjusted, moves the weighted residuals by one tolerance unit, from
        (J^T J)^-1 of the residual Jacobian J at the optimum (pseudo-inverse).
    singular_values : list of float
        Of J with each column scaled by its unknown's bound range, largest first.
    at_bounds : list of str
        Unknowns within 1e-6 of their range of a bound.
    unconstrained : list of str
        Unknowns whose 1-sigma exceeds half their bound range: the data do not fix them.
    constraints : dict
        :func:`physical_constraints` margins at the optimum (>= 0: satisfied).
    """

    params: AircraftParams
    values: dict[str, float]
    residuals: dict[str, float]
    cost: float
    success: bool
    evaluations: int
    seconds: float
    uncertainty: dict[str, float] = field(default_factory=dict)
    singular_values: list[float] = field(default_factory=list)
    at_bounds: list[str] = field(default_factory=list)
    unconstrained: list[str] = field(default_factory=list)
    constraints: dict[str, float] = field(default_factory=dict)

    def report(self) -> str:
        """A plain-text table of the fitted values and the residuals."""
        lines = ["fitted parameters:"]
        lines += [f"  {k:32s} = {v:.6g}" for k, v in self.values.items()]
        lines.append("residuals (tolerance units; |r| <= 1 is within the paper tolerance):")
        lines += [
            f"  {k:32s} {v:+.3f}{'' if abs(v) <= 1 else '   <-- outside'}"
            for k, v in self.residuals.items()
        ]
        if self.uncertainty:
            lines.append("1-sigma (one tolerance unit of the weighted residuals):")
            lines += [f"  {k:32s} +- {v:.3g}" for k, v in self.uncertainty.items()]
            lines.append(
                "singular values (range-scaled Jacobian): "
                + ", ".join(f"{v:.3g}" for v in self.singular_values)
            )
            lines.append(f"at a bound: {', '.join(self.at_bounds) or 'none'}")
            lines.append(f"unconstrained by the data: {', '.join(self.unconstrained) or 'none'}")
        lines += [f"constraint {k}: margin {v:+.3g}" for k, v in self.constraints.items()]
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
        names += [f"eig.{m}.sign" for m in MODE_NAMES]
        for crow in CONTROL_TABLE:
            v = round(crow.airspeed)
            names += [f"ctrl{v}.dp/dA1", f"ctrl{v}.dq/dB1", f"ctrl{v}.dr/drudder"]
        names.append("ctrl34.dq/delevator")
        names += [f"fig2.{round(crow.airspeed)}.sign" for crow in CONTROL_TABLE]
        names += [
            "constraint.vertical spread",
            "constraint.lateral spread",
            "constraint.longitudinal spread",
            "constraint.J",
        ]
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
        # one linearisation per trim serves Table 2 (53 m/s is Table 1's middle row) and
        # Tables 4-6
        lins = [linearize(tr.x, tr.u, p) for tr in trims]
        if abs(TABLE1[1].airspeed - TABLE2_AIRSPEED) < 1e-9:
            lin53 = lins[1]
        else:
            tr53 = trim(p, TABLE2_AIRSPEED)
            lin53 = linearize(tr53.x, tr53.u, p)
        try:
            ma = modes(lin53)
            signs = []
            for m in MODE_NAMES:
                target = TABLE2[m]
                got = ma[m].eigenvalue
                s = w.eigenvalues / (0.1 * abs(target))
                res += [s * (got.real - target.real), s * (got.imag - target.imag)]
                # the paper's stability, one-sided: right by a fifth of its real part
                margin = 0.2 * abs(target.real)
                signs.append(
                    w.stability
                    * max(0.0, margin - math.copysign(1.0, target.real) * got.real)
                    / margin
                )
            res += signs
        except (ValueError, KeyError, np.linalg.LinAlgError):
            res += [1e3] * (3 * len(MODE_NAMES))
        # Tables 4-6 and the elevator, from the linearisation at each trim
        elevator = 0.0
        for lin, crow in zip(lins, CONTROL_TABLE, strict=True):
            ce = control_effectiveness(lin)
            for key, target in (
                ("dp/dA1", crow.dp_da1),
                ("dq/dB1", crow.dq_db1),
                ("dr/drudder", crow.dr_drudder),
            ):
                res.append(w.control * (ce[key] - target) / (0.1 * abs(target)))
            if crow is CONTROL_TABLE[0]:
                elevator = ce["dq/d(elevator)"]
        res.append(w.control * (elevator - ELEVATOR_34) / (0.15 * ELEVATOR_34))
        # Fig. 2 signs, one-sided
        for tr, sign in zip(trims, FIG2_SIGNS, strict=True):
            d_omega = float(fig2_response(p, tr)[-1])
            res.append(w.fig2 * max(0.0, FIG2_MARGIN - sign * d_omega) / FIG2_MARGIN)
        # physical constraints, one-sided (1 = 1 kg m^2 short)
        for margin in physical_constraints(p).values():
            res.append(w.constraints * max(0.0, -margin))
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


def score(params: AircraftParams) -> dict[str, float]:
    """Every calibration residual of ``params`` (unweighted, in tolerance units)."""
    return _Objective(params, [], Weights(), None).unweighted(np.zeros(0))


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
    jac = np.asarray(sol.jac)
    span = hi - lo
    sv = np.linalg.svd(jac * span, compute_uv=False)
    cov = np.linalg.pinv(jac.T @ jac, rcond=1e-12)
    sigma = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    names = [u.path for u in unknowns]
    return CalibrationResult(
        params=fitted,
        values={u.path: float(v) for u, v in zip(unknowns, z, strict=True)},
        residuals=res,
        cost=float(sol.cost),
        success=all(abs(v) <= 1 for v in res.values()),
        evaluations=obj.evaluations,
        seconds=time.perf_counter() - obj.t0,
        uncertainty={n: float(v) for n, v in zip(names, sigma, strict=True)},
        singular_values=[float(v) for v in sv],
        at_bounds=[
            n
            for n, v, a, b in zip(names, z, lo, hi, strict=True)
            if v <= a + 1e-6 * (b - a) or v >= b - 1e-6 * (b - a)
        ],
        unconstrained=[
            n for n, sg, sp in zip(names, sigma, span, strict=True) if sg > 0.5 * sp
        ],
        constraints=physical_constraints(fitted),
    )


def print_progress(line: str) -> None:
    """Progress printer for :func:`calibrate` that flushes (for long runs)."""
    print(line, file=sys.stderr, flush=True)


# The unknowns fitted for the presets, with bounds from physical plausibility.
DEFAULT_UNKNOWNS: tuple[Unknown, ...] = (
    Unknown("rotor.lift_slope", 5.0, 6.3, "thin aerofoil 2 pi less thickness/3-D losses"),
    Unknown("mass.mass", 280.0, 330.0, "~300 kg estimate with 170 lb of fuel"),
    Unknown(
        "rotor.induced_power_factor",
        1.05,
        1.30,
        "non-uniform wake: 1.15 typical in hover and 1.1-1.2 edgewise (Leishman)",
    ),
    Unknown("rotor.cd0", 0.008, 0.045, "blunt elliptical section: above a NACA 0012's 0.008"),
    Unknown("rotor.cd2", 0.1, 1.5, "drag rise with blade AoA (Prouty's polar has ~0.4/rad^2)"),
    Unknown("rotor.lock_number", 1.5, 6.0, "heavy rigid blades: below a helicopter's 6-10"),
    Unknown("rotor.polar_inertia", 10.0, 20.0, "poorly identified, 10-17; >= blades + hub"),
    Unknown("rotor.hub_x", -0.40, 0.05, "hub slightly aft of the c.g. (paper)"),
    Unknown("rotor.hub_z", -1.0, -0.4, "hub above the c.g. on a short mast"),
    Unknown("airframe.drag_area", 0.05, 0.15, "clean 300 kg UAV fuselage, hub and tail"),
    Unknown("tail.hs_area", 0.4, 1.0, "0.70 m^2 layout estimate +- 40 %"),
    Unknown("tail.hs_incidence", -6 * _DEG, 2 * _DEG, "small, leading edge down"),
    Unknown("tail.elevon_effectiveness", 0.15, 0.6, "flap chord ratio 0.15-0.35 (Etkin)"),
    Unknown("tail.vs_area", 0.8, 1.8, "net of three fins, 1.25 +- 40 %"),
    Unknown("tail.vs_z", -0.5, 0.3, "inverted central fin: centre of pressure near the c.g."),
    Unknown("propulsion.thrust_z", -0.2, 0.3, "thrust line within 0.3 m of the c.g."),
    Unknown("mass.ixx", 12.0, 45.0, "radii of gyration 0.2-0.4 m for a slender body"),
    Unknown("mass.iyy", 70.0, 180.0, "radii of gyration 0.5-0.75 m"),
    Unknown("mass.izz", 80.0, 200.0, "radii of gyration 0.5-0.8 m"),
    Unknown("mass.ixz", -5.0, 20.0, "small product of inertia"),
    Unknown(
        "options.b1s_inflow_factor",
        1.0,
        1.6,
        "longitudinal inflow gradient kappa_x at a wake skew of ~95 deg: Coleman"
        " tan(chi/2) 1.09, Drees 1.17, White-Blake 1.41, Pitt-Peters 1.6",
    ),
)

# Parameters the published data cannot tell apart from others (the Jacobian of the full
# set above has singular values down to 0.2 of 1600 and marginal 1-sigma wider than the
# bounds for 15 of 21): fixed at their physical estimates, so the fit is not free to trade
# them. Mass with the thrust ~ weight estimate; the blade lift slope with the Lock number
# and the collective; the stabiliser area with the elevon effectiveness and incidence;
# I_xz with I_zz. (The fin area stays free: the rudder rows of Tables 4-6 fix it.)
FIXED_FOR_IDENTIFIABILITY: tuple[str, ...] = (
    "mass.mass",
    "rotor.lift_slope",
    "tail.hs_area",
    "mass.ixz",
)

IDENTIFIABLE_UNKNOWNS: tuple[Unknown, ...] = (
    *(
        u
        for u in DEFAULT_UNKNOWNS
        if u.path not in (*FIXED_FOR_IDENTIFIABILITY, "mass.izz", "rotor.polar_inertia")
    ),
    Unknown(
        "mass.izz_slack",
        0.0,
        80.0,
        "I_zz below I_xx + I_yy - 30 kg m^2 (a rigid body with the rotor's and the"
        " fuselage's height)",
    ),
    Unknown(
        "rotor.polar_inertia_slack",
        0.0,
        6.0,
        "J above its blades' N I_beta (equal for blades in the disc plane, tip masses"
        " included) and a 0.5 kg m^2 hub: up to a 30 kg rotor/wing hub fairing at a 0.45 m"
        " radius of gyration",
    ),
)


def full_physics_start(variant: str) -> AircraftParams:
    """Start of the re-identification with every switchable physics option on.

    The v0 preset of ``variant`` ("live" or "paper") with the hub-wind flapping, the tail
    rate terms, the teeter stop and (live only) the rotor side force switched on (ground
    effect stays off: the paper's trims are out of it), and the parameters the v0 fit
    parked at limits moved to physical values: a rigid-body inertia set with height, J
    above the blades' and a hub's, the fixed identifiability set at its estimates,
    kappa_i and the inflow gradient inside their literature ranges.
    """
    from ..params.presets import alsr_av_paper_v0, alsr_av_v0

    if variant not in ("live", "paper"):
        raise ValueError(f"variant must be 'live' or 'paper', got {variant!r}")
    p = alsr_av_v0() if variant == "live" else alsr_av_paper_v0()
    # The TPP side force is physics (the live preset has it), but Table 1's lateral cyclic
    # A1 can only be met without it (it moves A1 by +1.1 to +1.9 deg, and the live fit
    # misses A1 by 1.4-1.7 deg at every speed), so the paper's own model cannot have had
    # it: the paper preset leaves it out.
    p = replace(
        p,
        options=replace(
            p.options,
            flapping_axes="hub_wind",
            tail_rate_velocity=True,
            rotor_side_force=variant == "live",
            flap_stop=True,
            # both keep the paper's printed a1s denominator (1 + mu^2/2): blade-element
            # theory gives (1 - mu^2/2), but with it the live re-identification could not
            # trim at 75 m/s and missed Table 1's B1 by 3.1-3.2 deg at 34 and 53 m/s
            # (docs/model.md); Table 1 was computed with the printed form
        ),
    )
    return with_values(
        p,
        {
            "mass.izz": 100.0,
            "mass.iyy": 105.0,
            "mass.ixx": 28.0,
            "mass.ixz": 0.0,
            "mass.mass": 300.0,
            "rotor.lift_slope": 5.73,
            "tail.hs_area": 0.70,
            "rotor.lock_number": 3.0,
            "rotor.polar_inertia": 8.5,
            "rotor.induced_power_factor": 1.2,
            "options.b1s_inflow_factor": 1.4,
        },
    )
