"""Compiled helpers shared by the env core and the task units: the counter-based random
stream, angle wrapping, the attitude's direction cosines and the air-relative velocity."""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..dynamics.kernel import air_velocity, dcm


@nb.njit(cache=True, error_model="numpy")
def _mix(z: np.uint64) -> np.uint64:
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@nb.njit(cache=True, error_model="numpy")
def gauss_pair(key: np.uint64, step: int, channel: int) -> tuple[float, float]:
    """Two standard normal draws, pair number (step, channel) of stream ``key``.

    SplitMix64 of the counter gives two uniforms; Box-Muller turns them into two
    independent normals.
    """
    c = np.uint64(step) * np.uint64(64) + np.uint64(channel)
    a = _mix(key + c * np.uint64(0x9E3779B97F4A7C15))
    b = _mix(a ^ np.uint64(0xD1B54A32D192ED03))
    u1 = ((a >> np.uint64(11)) + np.uint64(1)) * (1.0 / 9007199254740993.0)
    u2 = (b >> np.uint64(11)) * (1.0 / 9007199254740992.0)
    rad = math.sqrt(-2.0 * math.log(u1))
    ang = 2.0 * math.pi * u2
    return rad * math.cos(ang), rad * math.sin(ang)


@nb.njit(cache=True, error_model="numpy")
def wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@nb.njit(cache=True, error_model="numpy")
def set_dcm(x: np.ndarray, c: np.ndarray) -> None:
    """Store the direction cosines body <- NED of state x in c (9,), row by row."""
    c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8] = dcm(x[9], x[10], x[11])


@nb.njit(cache=True, error_model="numpy")
def b2n(c: np.ndarray, u: float, v: float, w: float) -> tuple[float, float, float]:
    """Body -> NED with stored direction cosines (see :func:`set_dcm`): C_bn^T (u, v, w)."""
    return (c[0] * u + c[3] * v + c[6] * w,
            c[1] * u + c[4] * v + c[7] * w,
            c[2] * u + c[5] * v + c[8] * w)


@nb.njit(cache=True, error_model="numpy")
def air(x: np.ndarray, c: np.ndarray, wind: np.ndarray) -> tuple[float, float, float, float]:
    """Air-relative body velocity and airspeed of state x in the NED wind."""
    ua, va, wa = air_velocity(x[0], x[1], x[2], c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7],
                              c[8], wind)
    return ua, va, wa, math.sqrt(ua * ua + va * va + wa * wa)


@nb.njit(cache=True, error_model="numpy")
def ned_velocity(x: np.ndarray) -> tuple[float, float, float]:
    """NED velocity (north, east, down), m/s, of a state x (13,)."""
    c = np.empty(9)
    set_dcm(x, c)
    return b2n(c, x[0], x[1], x[2])
