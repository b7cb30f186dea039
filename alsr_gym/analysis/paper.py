"""The paper's published results (docs/model.md), for comparisons and calibration.

Table 1: level-flight trims (body u and w in m/s, angles in degrees, T_prop in N).
Table 2: eigenvalues at 53 m/s. Table 3: period, time to half (or double), cycles.
"""

from __future__ import annotations

import math
from types import MappingProxyType
from typing import NamedTuple


class Table1Row(NamedTuple):
    u: float  # m/s, body
    w: float  # m/s, body
    theta_deg: float
    t_prop: float  # N
    theta0_deg: float
    a1_deg: float
    b1_deg: float

    @property
    def airspeed(self) -> float:
        return math.hypot(self.u, self.w)


TABLE1: tuple[Table1Row, ...] = (
    Table1Row(34.0, 2.86, 4.80, 998.25, 6.11, -3.23, -4.48),
    Table1Row(53.0, 1.32, 1.43, 715.43, 7.28, -2.29, 2.95),
    Table1Row(75.0, 1.68, 1.28, 793.38, 8.85, -1.78, 7.75),
)

TABLE2 = MappingProxyType(
    {
        "phugoid": complex(0.0180, 0.3143),
        "short_period": complex(-1.7182, 6.8309),
        "spiral": complex(0.0049, 0.0),
        "roll": complex(-4.4661, 0.0),
        "dutch_roll": complex(-0.8467, 7.5284),
        "rotor_speed": complex(-0.5541, 0.0),
    }
)
"""Eigenvalues at 53 m/s (upper half-plane member of each pair), 1/s."""

TABLE2_ZETA_WN = MappingProxyType(
    {
        "phugoid": (-0.0573, 0.315),
        "short_period": (0.244, 7.04),
        "spiral": (-1.0, 0.0049),
        "roll": (1.0, 4.4661),
        "dutch_roll": (0.112, 7.58),
        "rotor_speed": (1.0, 0.5541),
    }
)

TABLE3 = MappingProxyType(
    {
        # period (s), t_half or t_double (s), cycles to half or double
        "phugoid": (19.989, 38.401, 1.916),
        "short_period": (0.920, 0.403, 0.437),
        "spiral": (math.nan, 140.194, math.nan),
        "roll": (math.nan, 0.155, math.nan),
        "dutch_roll": (0.835, 0.819, 0.978),
        "rotor_speed": (math.nan, 1.251, math.nan),
    }
)

TABLE2_AIRSPEED = TABLE1[1].airspeed


class ControlRow(NamedTuple):
    """Tables 4-6, autogyro rows: angular acceleration per degree (rad/s^2/deg)."""

    airspeed: float  # m/s, as the paper quotes it
    dp_da1: float
    dq_db1: float
    dr_drudder: float


CONTROL_TABLE: tuple[ControlRow, ...] = (
    ControlRow(34.0, 1.4155, -0.3511, 0.0334),
    ControlRow(53.0, 1.4373, -0.3233, 0.0807),
    ControlRow(75.0, 1.4556, -0.2838, 0.1616),
)
"""Tables 4-6 at the Table 1 trims (34, 53, 75 m/s), the autogyro configuration."""

ELEVATOR_34 = 0.0914
"""dq/dt per degree of both elevons together at 34 m/s, rad/s^2/deg."""

FIG2_STEP_DEG = 0.25
"""Fig. 2: the collective step from trim, deg."""

FIG2_SIGNS = (-1.0, 1.0, 1.0)
"""Fig. 2: the rotor slows at mu = 0.22 (34 m/s) and speeds up at 0.34 and 0.48."""

FIG2_WINDOW = 1.0
"""s after the step at which the sign of the rotor-speed change is read: the paper's
Eq. (6) explains the first response (the induced-inflow term), before the phugoid."""
