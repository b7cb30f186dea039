"""Names, units and bounds of the states, controls and outputs, in the paper's order.

One table per vector; the env spaces, the docs and the labels of linear models are all
generated from these tables, so an index is never written as a bare number elsewhere.

States x (13): body velocities u, v, w (m/s, inertial, in body axes x fwd, y right,
z down), body rates p, q, r (rad/s), flat-Earth NED position x_e, y_e, z_e (m; z_e is
down, so altitude h = -z_e), Euler angles phi, theta, psi (rad; 3-2-1 yaw-pitch-roll),
rotor speed Omega (rad/s).

Controls u (7): rudder delta_r (rad, + nose right), left and right elevons delta_eL,
delta_eR (rad, + trailing edge up), propeller thrust T_prop (N), collective theta_0,
lateral cyclic A1 and longitudinal cyclic B1 (rad; blade pitch
theta = theta_0 - A1 cos psi_b - B1 sin psi_b, +A1 raises b1s, +B1 lowers a1s).

Outputs y (13): airspeed V (m/s), angle of attack alpha, sideslip beta (rad), p, q, r,
psi, theta, phi, x_e, y_e, altitude -z_e, Omega.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np


class StateIdx(IntEnum):
    """Index of each state in x (the paper's order)."""

    U = 0
    V = 1
    W = 2
    P = 3
    Q = 4
    R = 5
    XE = 6
    YE = 7
    ZE = 8
    PHI = 9
    THETA = 10
    PSI = 11
    OMEGA = 12


class ControlIdx(IntEnum):
    """Index of each control in u (the paper's order)."""

    RUDDER = 0
    ELEVON_L = 1
    ELEVON_R = 2
    THRUST = 3
    THETA0 = 4
    A1 = 5
    B1 = 6


class OutputIdx(IntEnum):
    """Index of each output in y (the paper's order, as linmod returns it)."""

    AIRSPEED = 0
    ALPHA = 1
    BETA = 2
    P = 3
    Q = 4
    R = 5
    PSI = 6
    THETA = 7
    PHI = 8
    XE = 9
    YE = 10
    ALTITUDE = 11
    OMEGA = 12


@dataclass(frozen=True)
class VariableSpec:
    """Name, unit, description and physical bounds of one variable (SI)."""

    name: str
    unit: str
    description: str
    low: float
    high: float
    display_unit: str = ""
    display_scale: float = 1.0


_D = math.pi / 180.0

STATE_SPEC: tuple[VariableSpec, ...] = (
    VariableSpec("u", "m/s", "body x velocity", -20.0, 120.0),
    VariableSpec("v", "m/s", "body y velocity", -50.0, 50.0),
    VariableSpec("w", "m/s", "body z velocity", -50.0, 50.0),
    VariableSpec("p", "rad/s", "roll rate", -4.0, 4.0, "deg/s", 1 / _D),
    VariableSpec("q", "rad/s", "pitch rate", -4.0, 4.0, "deg/s", 1 / _D),
    VariableSpec("r", "rad/s", "yaw rate", -4.0, 4.0, "deg/s", 1 / _D),
    VariableSpec("x_e", "m", "north position", -5000.0, 5000.0),
    VariableSpec("y_e", "m", "east position", -5000.0, 5000.0),
    VariableSpec("z_e", "m", "down position (altitude = -z_e)", -3000.0, 10.0),
    VariableSpec("phi", "rad", "bank angle", -math.pi, math.pi, "deg", 1 / _D),
    VariableSpec("theta", "rad", "pitch angle", -math.pi / 2, math.pi / 2, "deg", 1 / _D),
    VariableSpec("psi", "rad", "heading", -math.pi, math.pi, "deg", 1 / _D),
    VariableSpec("Omega", "rad/s", "rotor speed", 0.0, 150.0),
)

CONTROL_SPEC: tuple[VariableSpec, ...] = (
    VariableSpec("delta_r", "rad", "rudder (+ nose right)", -60 * _D, 60 * _D, "deg", 1 / _D),
    VariableSpec("delta_eL", "rad", "left elevon (+ TE up)", -60 * _D, 60 * _D, "deg", 1 / _D),
    VariableSpec("delta_eR", "rad", "right elevon (+ TE up)", -60 * _D, 60 * _D, "deg", 1 / _D),
    VariableSpec("T_prop", "N", "propeller thrust along +x body", 0.0, 1500.0),
    VariableSpec("theta_0", "rad", "rotor collective", -2 * _D, 16 * _D, "deg", 1 / _D),
    VariableSpec("A1", "rad", "lateral cyclic", -10 * _D, 10 * _D, "deg", 1 / _D),
    VariableSpec("B1", "rad", "longitudinal cyclic", -10 * _D, 10 * _D, "deg", 1 / _D),
)

OUTPUT_SPEC: tuple[VariableSpec, ...] = (
    VariableSpec("V", "m/s", "airspeed", 0.0, 120.0),
    VariableSpec("alpha", "rad", "angle of attack", -math.pi, math.pi, "deg", 1 / _D),
    VariableSpec("beta", "rad", "sideslip", -math.pi / 2, math.pi / 2, "deg", 1 / _D),
    STATE_SPEC[StateIdx.P],
    STATE_SPEC[StateIdx.Q],
    STATE_SPEC[StateIdx.R],
    STATE_SPEC[StateIdx.PSI],
    STATE_SPEC[StateIdx.THETA],
    STATE_SPEC[StateIdx.PHI],
    STATE_SPEC[StateIdx.XE],
    STATE_SPEC[StateIdx.YE],
    VariableSpec("h", "m", "altitude -z_e", -10.0, 3000.0),
    STATE_SPEC[StateIdx.OMEGA],
)

N_STATES = len(StateIdx)
N_CONTROLS = len(ControlIdx)
N_OUTPUTS = len(OutputIdx)

STATE_NAMES: tuple[str, ...] = tuple(s.name for s in STATE_SPEC)
CONTROL_NAMES: tuple[str, ...] = tuple(s.name for s in CONTROL_SPEC)
OUTPUT_NAMES: tuple[str, ...] = tuple(s.name for s in OUTPUT_SPEC)


def bounds(spec: tuple[VariableSpec, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of a spec table as two float64 arrays."""
    return (np.array([s.low for s in spec]), np.array([s.high for s in spec]))


def markdown_table(spec: tuple[VariableSpec, ...]) -> str:
    """The spec table as Markdown (for the docs and reports)."""
    rows = ["| # | name | unit | description | low | high |", "|---|---|---|---|---|---|"]
    for i, s in enumerate(spec):
        rows.append(f"| {i} | {s.name} | {s.unit} | {s.description} | {s.low:g} | {s.high:g} |")
    return "\n".join(rows)
