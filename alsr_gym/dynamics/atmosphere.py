"""International Standard Atmosphere (ISO 2533 / US Standard Atmosphere 1976), 0-20 km.

Troposphere (lapse rate -6.5 K/km) to 11 km geopotential, isothermal layer to 20 km.
Altitudes are geometric (m above mean sea level), converted to geopotential with the
Earth radius 6 356 766 m. Below 0 m the tropospheric law is extrapolated (to -500 m).
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np

T0 = 288.15  # K
P0 = 101325.0  # Pa
RHO0 = 1.225  # kg/m^3
LAPSE = -0.0065  # K/m
R_AIR = 287.05287  # J/(kg K)
G0 = 9.80665  # m/s^2
GAMMA_AIR = 1.4
R_EARTH = 6356766.0  # m, for geopotential altitude
H_TROPOPAUSE = 11000.0  # m geopotential
T_TROPOPAUSE = T0 + LAPSE * H_TROPOPAUSE
P_TROPOPAUSE = P0 * (T_TROPOPAUSE / T0) ** (-G0 / (LAPSE * R_AIR))
H_MAX = 20000.0


@nb.njit(cache=True, error_model="numpy")
def isa_scalar(altitude: float) -> tuple[float, float, float]:
    """Temperature (K), pressure (Pa) and density (kg/m^3) at a geometric altitude (m)."""
    h = min(max(altitude, -500.0), H_MAX)
    hg = R_EARTH * h / (R_EARTH + h)
    if hg <= H_TROPOPAUSE:
        t = T0 + LAPSE * hg
        p = P0 * (t / T0) ** (-G0 / (LAPSE * R_AIR))
    else:
        t = T_TROPOPAUSE
        p = P_TROPOPAUSE * np.exp(-G0 * (hg - H_TROPOPAUSE) / (R_AIR * t))
    return t, p, p / (R_AIR * t)


class Atmosphere(NamedTuple):
    """ISA state; each field has the shape of the altitude passed in."""

    temperature: np.ndarray  # K
    pressure: np.ndarray  # Pa
    density: np.ndarray  # kg/m^3
    speed_of_sound: np.ndarray  # m/s


def isa(altitude: float | np.ndarray) -> Atmosphere:
    """ISA at geometric altitude(s), m, array of any shape, -500 to 20 000 m.

    Raises
    ------
    ValueError
        If an altitude is not finite or outside [-500, 20 000] m.
    """
    h = np.asarray(altitude, dtype=float)
    if not np.all(np.isfinite(h)):
        raise ValueError("isa: altitude must be finite")
    if np.any(h < -500.0) or np.any(h > H_MAX):
        raise ValueError("isa: altitude outside [-500, 20000] m")
    flat = h.ravel()
    out = np.empty((3, flat.size))
    for i in range(flat.size):
        out[:, i] = isa_scalar(float(flat[i]))
    t, p, rho = (a.reshape(h.shape) for a in out)
    return Atmosphere(t, p, rho, np.sqrt(GAMMA_AIR * R_AIR * t))
