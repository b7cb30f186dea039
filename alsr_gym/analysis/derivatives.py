"""Stability and control derivatives at a trim point, split by component.

The table a flight-dynamics text gives (Padfield, *Helicopter Flight Dynamics*, ch. 4;
Etkin & Reid, ch. 4): each dimensional derivative as the sum of what the rotor, the
horizontal stabiliser, the fins, the fuselage, the propeller and the rigid-body
remainder contribute.

Method
------
The kernel adds the components' forces and moments, so the Jacobian of the model is the
sum of the components' Jacobians. Every contribution is a difference of two
linearisations (:func:`.linearize`, central differences) at the *same* state and
controls (the trim is held fixed, never re-trimmed):

- ``rotor``: full minus the rotor removed (``rotor.min_speed`` above the rotor speed:
  the kernel's stalled rotor has no force, torque or gyroscopic moment);
- ``tail`` (horizontal stabiliser with its elevons): full minus ``tail.hs_area = 0``;
- ``fin`` (the three fins with the rudder): full minus ``tail.vs_area = 0``;
- ``fuselage``: full minus ``airframe.drag_area = 0``;
- ``propeller``: full minus the thrust line moved to the c.g.
  (``thrust_x = thrust_z = 0``), plus the thrust's own force: T_prop is commanded, so
  its state derivatives are 0 and it has control derivatives only;
- ``remainder``: the bare airframe, every component removed: the kinematic terms of
  Etkin's force equations (X_q = -w_0, Z_q = u_0, Y_p = w_0, Y_r = -u_0, ...), the
  gyroscopic coupling omega x (I omega) (zero in straight flight) and gravity (which
  acts on theta and phi only, outside this table). The bare airframe's only control
  derivative is the thrust through the c.g., which is credited to the propeller, so the
  remainder has no control derivatives.

Each contribution comes from its own linearisation, so their sum equals the full
model's Jacobian only if the components really are additive: the test suite checks it
(to 1e-9 of max(1, |derivative|)), which catches any interaction a kernel change might
add (a rotor wake on the tail, say).

Normalised form and symbols
---------------------------
Force rows X, Y, Z are the A and B rows of u, v, w: (1/m) dX/d(.) plus the kinematic
terms, m/s^2 per unit. The moment rows are the body-axis moment derivatives
themselves, with the inertia coupling of the A matrix undone: the A rows of p, q, r are
I^-1 d(M - omega x I omega)/d(.), so ``I @ A[p:r]`` gives dL, dM, dN (N m per unit) and
``L_v = (1/I_xx) dL/dv``, ``M_q = (1/I_yy) dM/dq``, ``N_r = (1/I_zz) dN/dr`` (Padfield's
normalisation, *not* Etkin's primed L'_v, N'_v, which mix L and N through I_xz). The row
Q is the rotor-speed equation: ``Q_Omega = d(Omega_dot)/dOmega``, ``Q_u = d(Omega_dot)/du``.

Variables: u, v, w (m/s), p, q, r, Omega (rad/s); controls theta0, A1, B1, rudder
``rud`` (rad), ``elev`` (both elevons together, + trailing edge up, rad), ``ail``
(differential elevon, delta_L = +delta_a, delta_R = -delta_a, rad) and the propeller
thrust ``T`` (N). A derivative is named ``<row>_<variable>``: ``X_u``, ``M_q``,
``L_v``, ``Q_Omega``, ``M_B1``, ``N_rud``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np

from ..dynamics import N_CONTROLS, derivatives
from ..dynamics import ControlIdx as C
from ..dynamics import StateIdx as S
from ..params import AircraftParams
from .linearize import linearize
from .trim import TrimResult

COMPONENTS = ("rotor", "tail", "fin", "fuselage", "propeller", "remainder")
COMPONENT_TITLES = MappingProxyType(
    {
        "rotor": "rotor",
        "tail": "horizontal tail",
        "fin": "fins",
        "fuselage": "fuselage",
        "propeller": "propeller",
        "remainder": "remainder",
    }
)
# the components removed one at a time (the remainder is all of them removed)
_REMOVABLE = ("rotor", "tail", "fin", "fuselage", "propeller")

ROWS = ("X", "Y", "Z", "L", "M", "N", "Q")
_ROW_UNITS = ("m/s^2", "m/s^2", "m/s^2", "rad/s^2", "rad/s^2", "rad/s^2", "rad/s^2")

STATE_VARIABLES = ("u", "v", "w", "p", "q", "r", "Omega")
_STATE_INDEX = (S.U, S.V, S.W, S.P, S.Q, S.R, S.OMEGA)
_STATE_UNITS = ("m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "rad/s")

CONTROL_VARIABLES = ("theta0", "A1", "B1", "elev", "ail", "rud", "T")
_CONTROL_UNITS = ("rad", "rad", "rad", "rad", "rad", "rad", "N")


def _control_mix() -> np.ndarray:
    """Columns: each named control as a combination of the 7 kernel controls."""
    mix = np.zeros((N_CONTROLS, len(CONTROL_VARIABLES)))
    mix[C.THETA0, 0] = 1.0
    mix[C.A1, 1] = 1.0
    mix[C.B1, 2] = 1.0
    mix[C.ELEVON_L, 3] = mix[C.ELEVON_R, 3] = 1.0
    mix[C.ELEVON_L, 4], mix[C.ELEVON_R, 4] = 1.0, -1.0
    mix[C.RUDDER, 5] = 1.0
    mix[C.THRUST, 6] = 1.0
    return mix


_MIX = _control_mix()
VARIABLES = STATE_VARIABLES + CONTROL_VARIABLES
_VAR_UNITS = _STATE_UNITS + _CONTROL_UNITS

# units of (row unit) / (variable unit), the rad of a rate or a control left implicit
_UNIT = {
    ("m/s^2", "m/s"): "1/s",
    ("m/s^2", "rad/s"): "m/s",
    ("m/s^2", "rad"): "m/s^2",
    ("m/s^2", "N"): "1/kg",
    ("rad/s^2", "m/s"): "1/(m s)",
    ("rad/s^2", "rad/s"): "1/s",
    ("rad/s^2", "rad"): "1/s^2",
    ("rad/s^2", "N"): "1/(kg m)",
}

# the derivatives :meth:`ComponentDerivatives.to_markdown` tabulates by default
TABLE_ENTRIES = (
    "X_u", "X_w", "X_q", "X_Omega",
    "Z_u", "Z_w", "Z_q", "Z_Omega",
    "M_u", "M_w", "M_q", "M_Omega",
    "Q_u", "Q_w", "Q_q", "Q_Omega",
    "Y_v", "Y_p", "Y_r",
    "L_v", "L_p", "L_r",
    "N_v", "N_p", "N_r",
    "X_theta0", "Z_theta0", "M_theta0", "Q_theta0",
    "X_B1", "Z_B1", "M_B1", "L_B1", "Q_B1",
    "Y_A1", "L_A1", "N_A1",
    "Z_elev", "M_elev", "L_ail", "N_ail",
    "Y_rud", "L_rud", "N_rud",
    "X_T", "M_T",
)  # fmt: skip


def _parse(name: str) -> tuple[int, int]:
    row, _, var = name.partition("_")
    if row not in ROWS or var not in VARIABLES:
        raise KeyError(
            f"unknown derivative {name!r}: expected <row>_<variable> with row in {ROWS} "
            f"and variable in {VARIABLES}"
        )
    return ROWS.index(row), VARIABLES.index(var)


def derivative_unit(name: str) -> str:
    """SI unit of a normalised derivative, e.g. ``"1/s"`` for ``"M_q"``."""
    i, j = _parse(name)
    return _UNIT[(_ROW_UNITS[i], _VAR_UNITS[j])]


def without(params: AircraftParams, component: str) -> AircraftParams:
    """``params`` with one component's forces removed (``"all"``: the bare airframe).

    The rotor is removed by a stall speed above any rotor speed it will see, the tail
    and fins by zero area, the fuselage by zero drag area and the propeller's moment
    by moving its thrust line to the c.g.
    """
    if component == "all":
        for name in _REMOVABLE:
            params = without(params, name)
        return params
    if component == "rotor":
        stall = 1e3 * max(params.rotor.nominal_speed, params.rotor.min_speed)
        return replace(params, rotor=replace(params.rotor, min_speed=stall))
    if component == "tail":
        return replace(params, tail=replace(params.tail, hs_area=0.0))
    if component == "fin":
        return replace(params, tail=replace(params.tail, vs_area=0.0))
    if component == "fuselage":
        return replace(params, airframe=replace(params.airframe, drag_area=0.0))
    if component == "propeller":
        return replace(params, propulsion=replace(params.propulsion, thrust_x=0.0, thrust_z=0.0))
    raise ValueError(f"without: unknown component {component!r}; choose from {_REMOVABLE}")


def _normalised(x0: np.ndarray, u0: np.ndarray, params: AircraftParams) -> np.ndarray:
    """The (7 rows, 14 variables) normalised derivatives of the model ``params``."""
    lm = linearize(x0, u0, params)
    jac = np.concatenate([lm.A[:, list(_STATE_INDEX)], lm.B @ _MIX], axis=1)
    ms = params.mass
    inertia = np.array([[ms.ixx, 0.0, -ms.ixz], [0.0, ms.iyy, 0.0], [-ms.ixz, 0.0, ms.izz]])
    # undo A's I^-1: body-axis moments, each over its own moment of inertia
    moments = inertia @ jac[S.P : S.R + 1]
    moments /= np.array([ms.ixx, ms.iyy, ms.izz])[:, None]
    return np.concatenate([jac[S.U : S.W + 1], moments, jac[S.OMEGA : S.OMEGA + 1]])


@dataclass(frozen=True)
class ComponentDerivatives:
    """Normalised derivatives at one trim point, by component.

    Attributes
    ----------
    airspeed : float
        Trim airspeed, m/s.
    flight_path_angle, turn_rate : float
        The trim's flight-path angle (rad) and turn rate (rad/s).
    alpha : float
        Trim angle of attack, rad.
    x0, u0 : ndarray
        Trim state (13,) and controls (7,), SI.
    parts : ndarray, shape (6, 7, 14)
        Contribution of each of :data:`COMPONENTS` to each derivative, rows
        :data:`ROWS`, columns :data:`VARIABLES`.
    total : ndarray, shape (7, 14)
        The full model's derivatives (its own linearisation, not the sum of ``parts``).
    """

    airspeed: float
    flight_path_angle: float
    turn_rate: float
    alpha: float
    x0: np.ndarray
    u0: np.ndarray
    parts: np.ndarray
    total: np.ndarray

    def value(self, name: str, component: str = "total") -> float:
        """One derivative, e.g. ``value("M_q", "tail")``; SI (see :func:`derivative_unit`)."""
        i, j = _parse(name)
        if component == "total":
            return float(self.total[i, j])
        if component not in COMPONENTS:
            raise KeyError(f"unknown component {component!r}; choose from {COMPONENTS}")
        return float(self.parts[COMPONENTS.index(component), i, j])

    def breakdown(self, name: str) -> dict[str, float]:
        """One derivative by component, and its ``"total"``."""
        out = {c: self.value(name, c) for c in COMPONENTS}
        out["total"] = self.value(name)
        return out

    def to_markdown(self, names: Sequence[str] = TABLE_ENTRIES, *, digits: int = 4) -> str:
        """A markdown table: a row per derivative, a column per component and the total.

        A contribution below 1e-8 of max(1, |total|) is shown as 0: the
        finite-difference noise of a part that vanishes.
        """
        head = ["derivative", *(COMPONENT_TITLES[c] for c in COMPONENTS), "total", "unit"]
        where = f"V = {self.airspeed:g} m/s"
        if self.flight_path_angle != 0.0:
            where += f", gamma = {math.degrees(self.flight_path_angle):.2f} deg"
        if self.turn_rate != 0.0:
            where += f", turn rate = {math.degrees(self.turn_rate):.2f} deg/s"
        lines = [
            f"{where}: alpha = {math.degrees(self.alpha):.2f} deg, "
            f"Omega = {self.x0[S.OMEGA]:g} rad/s",
            "",
            "| " + " | ".join(head) + " |",
            "|" + "|".join(["---"] + ["---:"] * (len(head) - 2) + ["---"]) + "|",
        ]
        for name in names:
            vals = self.breakdown(name)
            floor = 1e-8 * max(1.0, abs(vals["total"]))
            cells = [_fmt(vals[c], floor, digits) for c in (*COMPONENTS, "total")]
            lines.append(f"| {name} | " + " | ".join(cells) + f" | {derivative_unit(name)} |")
        return "\n".join(lines)


def _fmt(value: float, floor: float, digits: int) -> str:
    return "0" if abs(value) < floor else f"{value:.{digits}g}"


def component_derivatives(params: AircraftParams, trim_result: TrimResult) -> ComponentDerivatives:
    """Split the derivatives at a trim point into the components' contributions.

    Parameters
    ----------
    params : AircraftParams
        The model that was trimmed.
    trim_result : TrimResult
        A successful trim of ``params`` (:func:`alsr_gym.analysis.trim`); its state and
        controls are held for every linearisation.

    Returns
    -------
    ComponentDerivatives

    Raises
    ------
    ValueError
        If the trim failed, or its point is no equilibrium of ``params`` (a trim of
        other parameters).
    """
    if not trim_result.success:
        raise ValueError(f"component_derivatives: needs a successful trim ({trim_result.message})")
    x0, u0 = trim_result.x, trim_result.u
    xd = derivatives(x0, u0, params)
    balance = xd[[S.U, S.V, S.W, S.P, S.Q, S.R, S.OMEGA]]
    if np.max(np.abs(balance)) > 1e-6:
        raise ValueError(
            "component_derivatives: the trim point is not an equilibrium of these "
            f"parameters (largest rate {np.max(np.abs(balance)):.2e}); trim them first"
        )
    total = _normalised(x0, u0, params)
    parts = np.zeros((len(COMPONENTS), *total.shape))
    for k, name in enumerate(_REMOVABLE):
        parts[k] = total - _normalised(x0, u0, without(params, name))
    bare = _normalised(x0, u0, without(params, "all"))
    n_states = len(STATE_VARIABLES)
    parts[COMPONENTS.index("remainder"), :, :n_states] = bare[:, :n_states]
    # the bare airframe's only control derivative is the thrust through the c.g.
    parts[COMPONENTS.index("propeller"), :, n_states:] += bare[:, n_states:]
    return ComponentDerivatives(
        airspeed=float(trim_result.airspeed),
        flight_path_angle=float(trim_result.flight_path_angle),
        turn_rate=float(trim_result.turn_rate),
        alpha=float(trim_result.alpha),
        x0=x0.copy(),
        u0=u0.copy(),
        parts=parts,
        total=total,
    )


@dataclass(frozen=True)
class SignNote:
    """Why a derivative has its sign: the text, and the signs it states.

    ``signs`` maps a component (or ``"total"``) to the stated sign, +1 or -1, that holds
    for the presets ``alsr_av`` and ``alsr_av_paper`` at 34, 53 and 75 m/s.
    """

    text: str
    signs: Mapping[str, int]


def _note(text: str, signs: Mapping[str, int] | None = None) -> SignNote:
    return SignNote(text=text, signs=MappingProxyType(dict(signs or {})))


# Checked against the numbers of the v1 presets alsr_av and alsr_av_paper at 34, 53 and
# 75 m/s (tests/analysis/test_component_derivatives.py). Both fly with every physics
# option on, and the signs below are theirs, not the v0 presets' (alsr_av_v0, ...). The
# teeter stop is on, but at these trims the disc sits 0.06-0.21 rad inside it (tilt
# 0.003-0.145 rad, stop 0.209 rad), so the hub carries no moment and the rotor's
# moments are r_hub x its forces: L = -z_h Y, M = z_h X - x_h Z, N = x_h Y, with the hub
# 0.58-0.65 m above and 0.11-0.16 m behind the c.g. The fin centre is above the c.g.
# (z_v = -0.23 / -0.31 m), unlike v0's inverted fin below it.
SIGN_NOTES: Mapping[str, SignNote] = MappingProxyType(
    {
        "X_u": _note(
            "Drag grows with speed: the fuselage's -1/2 rho f (V + u^2/V) / m, the rotor's "
            "H force and disc blow-back (a1s grows with mu), the tail's drag. As on any "
            "aircraft.",
            {"rotor": -1, "tail": -1, "fuselage": -1, "total": -1},
        ),
        "X_w": _note(
            "The autorotating disc is tilted back, so the thrust that w adds has a rearward "
            "part: rotor X_w < 0, unlike a wing's (and this tail's) lift increment, which "
            "is normal to a flow inclined by alpha and so tilts forward (> 0).",
            {"rotor": -1, "tail": 1, "total": -1},
        ),
        "X_q": _note(
            "The total is the kinematic -w_0 (remainder); the rotor's part is positive: "
            "the disc lags the pitching shaft (flapping q/Omega), i.e. tilts forward "
            "relative to it, tilting the thrust forward. The lag goes as 1/gamma, so the "
            "v1 Lock numbers (3.5-4.0, v0's ~1.9-2.0) halve it.",
            {"rotor": 1, "remainder": -1, "total": -1},
        ),
        "Z_u": _note(
            "Rotor thrust grows with speed (Z_u < 0), less so the faster it flies. The "
            "tail's part, 2 Z_tail / (m V) plus the lift lost as u lowers the tail's "
            "angle at fixed w, is positive except where the tail carries enough up load "
            "(alsr_av at 34 m/s); the total turns slightly positive at 75 m/s. No fixed "
            "sign for the tail or the total.",
            {"rotor": -1, "fuselage": -1},
        ),
        "Z_w": _note(
            "Heave damping: rotor thrust (the largest part, as on a helicopter), tail lift "
            "and fuselage drag all oppose w.",
            {"rotor": -1, "tail": -1, "fuselage": -1, "total": -1},
        ),
        "Z_q": _note(
            "The total is the kinematic u_0 (remainder); the tail's 1/2 rho V S a x_h / m "
            "< 0: a nose-up rate moves the tail at x_h < 0 down, raising its lift.",
            {"tail": -1, "remainder": 1, "total": 1},
        ),
        "M_u": _note(
            "Speed stability, a rotorcraft term (a conventional aircraft's M_u is ~0): the "
            "rotor's drag X_u acting at the hub above the c.g. (z_h X_u > 0), i.e. the disc "
            "blowing back with speed, pitches the nose up. The tail's part has no fixed "
            "sign (negative for alsr_av at 34 m/s only, like its Z_u).",
            {"rotor": 1, "total": 1},
        ),
        "M_w": _note(
            "Static stability comes from the tail, 1/2 rho V S a x_h / I_yy (x_h < 0). The "
            "rotor's part has no fixed sign: z_h X_w > 0 (the rearward thrust increment at "
            "the hub above the c.g., a helicopter's angle-of-attack instability) against "
            "-x_h Z_w < 0 (the thrust increment at the hub behind the c.g.). alsr_av's "
            "(x_h = -0.11 m) is positive at all three speeds; alsr_av_paper's (x_h = "
            "-0.16 m) positive at 34 m/s and negative at 53 and 75 m/s. v0's hub, less "
            "far behind the c.g., made it positive throughout.",
            {"tail": -1, "total": -1},
        ),
        "M_q": _note(
            "Pitch damping: the tail's -1/2 rho V S a x_h^2 / I_yy (the larger part, "
            "1.0-3.5x the rotor's, more so the faster) and the rotor's flap lag "
            "(z_h X_q < 0 with the disc lagging the pitching shaft), less the thrust "
            "change at the hub behind the c.g. (-x_h Z_q > 0). The rotor's part is a "
            "third to a half of v0's: the Lock number nearly doubled, halving the lag.",
            {"rotor": -1, "tail": -1, "total": -1},
        ),
        "X_Omega": _note(
            "A faster rotor makes more thrust along the tilted-back disc and more H "
            "force: more drag.",
            {"rotor": -1, "total": -1},
        ),
        "Z_Omega": _note(
            "Thrust grows with the tip speed (Omega R)^2: more lift.",
            {"rotor": -1, "total": -1},
        ),
        "M_Omega": _note(
            "The added thrust acts at the hub behind the c.g. (-x_h Z_Omega < 0, nose "
            "down) and outweighs its rearward part at the hub above it (z_h X_Omega > 0): "
            "M_Omega < 0, by a small margin for alsr_av at 34 m/s (-0.005 1/s, the two "
            "terms within 15 % of each other). v0's hub, less far behind the c.g., gave it "
            "no fixed sign.",
            {"rotor": -1, "total": -1},
        ),
        "Q_u": _note(
            "More speed drives the rotor, through the advance ratio (the in-plane part, the "
            "larger one up to 53 m/s) and the upflow that the shaft's 5 deg aft tilt makes "
            "of u (w_s = u sin i_M + w cos i_M, the larger one at 75 m/s).",
            {"rotor": 1, "total": 1},
        ),
        "Q_w": _note(
            "Upflow through the disc drives an autorotating rotor: normal acceleration "
            "spins it up (the autogyro's rotor-speed/load-factor coupling).",
            {"rotor": 1, "total": 1},
        ),
        "Q_Omega": _note(
            "Rotor-speed stability of autorotation: a faster rotor sees a smaller inflow "
            "angle lambda = w_s / (Omega R), so less driving torque.",
            {"rotor": -1, "total": -1},
        ),
        "Q_theta0": _note(
            "No fixed sign: more collective adds profile drag (slows the rotor) but also "
            "thrust, whose product with the upflow drives it; alsr_av's is negative at "
            "34 m/s and positive at 53 and 75 m/s, alsr_av_paper's positive at all three. "
            "A helicopter in autorotation has Q_theta0 < 0.",
        ),
        "Y_v": _note(
            "Side-force damping: the fins (nearly all of it), the fuselage and the rotor, "
            "whose disc the hub-wind flapping blows back away from the sideslip, tilting "
            "the thrust against v (with alsr_av's TPP side force, a few per cent more).",
            {"rotor": -1, "fin": -1, "fuselage": -1, "total": -1},
        ),
        "L_v": _note(
            "Both parts are now dihedral. The rotor's -z_h Y_v: solved in the hub-wind "
            "frame, the flapping blows the disc back away from the sideslip and its thrust "
            "tilts against v at the hub above the c.g. (4-6x the body-axes flapping's "
            "L_v). The fin centre is above the c.g. (z_v < 0), so its side force "
            "-1/2 rho u S a v acts above it: -z_v Y_v < 0, the larger part. L_v < 0: "
            "positive effective dihedral (a sideslip to the right rolls the aircraft left), "
            "as on a conventional aircraft; v0's inverted fin below the c.g. gave "
            "L_v > 0.",
            {"rotor": -1, "fin": -1, "total": -1},
        ),
        "L_p": _note(
            "Roll damping: the rotor's disc lags the rolling shaft and tilts the thrust "
            "sideways at the hub height (-z_h Y_p, most of it); the stabiliser halves at "
            "+-y_e see p y_e as upwash (-1/2 rho V S a y_e^2 cos 2 alpha_e / I_xx, the "
            "tail_rate_velocity option, 0 in v0); the fin adds -1/2 rho u S a z_v^2 / I_xx.",
            {"rotor": -1, "tail": -1, "fin": -1, "total": -1},
        ),
        "L_r": _note(
            "Yaw rate sweeps the aft fin sideways and its side force acts above the c.g.: "
            "a right roll for a right yaw (-x_v z_v Y_v / I_xx > 0), as on a "
            "conventional aircraft (v0's fin below the c.g. gave L_r < 0). The rotor adds "
            "0.32-0.34 1/s (0.001-0.002 in v0): the hub-wind flapping sees the shaft-axes "
            "roll rate p cos i_M - r sin i_M, so a yaw rate acts on the disc as a roll "
            "rate to the left (about -L_p tan i_M). The tail's part (differential lift of the "
            "halves from r y_e) follows the sign of the tail load: no fixed sign.",
            {"rotor": 1, "fin": 1, "total": 1},
        ),
        "N_v": _note(
            "Weathercock stability from the fins, -1/2 rho u S a x_v / I_zz with x_v < 0; "
            "the rotor's part is negligible.",
            {"fin": 1, "total": 1},
        ),
        "N_p": _note(
            "The fin above the c.g. sees a sideslip -p z_v > 0 when rolling right: its "
            "force to the left behind the c.g. yaws the nose right, N_p > 0 (v0's fin "
            "below the c.g. gave N_p < 0). The rotor's x_h Y_p (hub aft, Y_p < 0) is "
            "positive as well; the stabiliser's part is small and negative, adverse yaw: "
            "the down-going half's lift tilts forward with its upwash.",
            {"rotor": 1, "tail": -1, "fin": 1, "total": 1},
        ),
        "N_r": _note(
            "Yaw damping from the fins, -1/2 rho u S a x_v^2 / I_zz, and a little from "
            "the stabiliser halves' differential drag (the outer half of the yaw is "
            "faster).",
            {"tail": -1, "fin": -1, "total": -1},
        ),
        "X_theta0": _note(
            "Collective adds thrust along the tilted-back disc: drag.",
            {"rotor": -1, "total": -1},
        ),
        "Z_theta0": _note("Collective adds thrust: lift.", {"rotor": -1, "total": -1}),
        "M_theta0": _note(
            "The added thrust's rearward part acts at the hub above the c.g., nose up "
            "(z_h X_theta0 > 0); the thrust itself at the hub behind the c.g. takes back "
            "56-88 % of it (-x_h Z_theta0 < 0). Nose up.",
            {"rotor": 1, "total": 1},
        ),
        "M_B1": _note(
            "Positive B1 tilts the disc forward (X_B1 > 0) at the hub above the c.g.: "
            "nose down. B1 is the longitudinal cyclic here, A1 the lateral.",
            {"rotor": -1, "total": -1},
        ),
        "Q_B1": _note(
            "Tilting the disc forward reduces the upflow through it: the rotor slows.",
            {"rotor": -1, "total": -1},
        ),
        "L_A1": _note(
            "Positive A1 tilts the disc to the right (Y_A1 > 0) at the hub above the "
            "c.g.: roll right.",
            {"rotor": 1, "total": 1},
        ),
        "M_elev": _note(
            "Elevons positive trailing edge up (the kernel's convention): down force on "
            "the tail, nose up; so M_elev > 0 and Z_elev > 0, the opposite sign of the "
            "usual trailing-edge-down-positive M_delta_e.",
            {"tail": 1, "total": 1},
        ),
        "L_ail": _note(
            "delta_L = +delta_a raises the left trailing edge (less lift on the left) and "
            "lowers the right: roll left.",
            {"tail": -1, "total": -1},
        ),
        "N_rud": _note(
            "Positive rudder is nose right: the fin force to the left behind the c.g.",
            {"fin": 1, "total": 1},
        ),
        "L_rud": _note(
            "That fin force to the left acts above the c.g.: it rolls left, against the "
            "turn, as a conventional fin does (v0's fin below the c.g. rolled into it).",
            {"fin": -1, "total": -1},
        ),
        "M_T": _note(
            "z_p / I_yy, no fixed sign: alsr_av's thrust line is 6 mm above the c.g. "
            "(thrust_z < 0, nose down, M_T ~ -5e-5), alsr_av_paper's 74 mm below it "
            "(nose up).",
        ),
    }
)


def markdown_tables(results: Sequence[ComponentDerivatives], *, notes: bool = True) -> str:
    """One table per trim point, then the sign notes of :data:`SIGN_NOTES`."""
    blocks = [r.to_markdown() for r in results]
    if notes:
        blocks.append("\n".join(f"- **{k}**: {n.text}" for k, n in SIGN_NOTES.items()))
    return "\n\n".join(blocks)
