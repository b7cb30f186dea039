"""Modal analysis: eigenvalues, damping, frequency, times to half/double, and mode names.

The position states x_e, y_e and the heading psi never feed back in flat-Earth flight
(their columns of A are zero), nor does z_e in a constant atmosphere; their four zero roots
are set apart. The other nine states (u, v, w, p, q, r, phi, theta, Omega) carry the six
autogyro modes, named by participation factors (|left_k,i right_k,i|, independent of the
units of the states) with one mode per root by an optimal assignment:

=======================  ==========================  =======
mode                     states that characterise it  roots
=======================  ==========================  =======
phugoid                  u, theta (and Omega)         pair
short period             w, q                         pair
Dutch roll               v, r                         pair
rolling convergence      p                            real
spiral                   phi                          real
rotor speed              Omega                        real
=======================  ==========================  =======
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..dynamics import StateIdx as S
from .linearize import LinearModel

MODE_NAMES = ("phugoid", "short_period", "spiral", "roll", "dutch_roll", "rotor_speed")
MODE_TITLES = {
    "phugoid": "Phugoid",
    "short_period": "Short period",
    "spiral": "Spiral",
    "roll": "Rolling convergence",
    "dutch_roll": "Dutch roll",
    "rotor_speed": "Slow convergence (rotor speed)",
}
_OSCILLATORY = {
    "phugoid": True,
    "short_period": True,
    "dutch_roll": True,
    "spiral": False,
    "roll": False,
    "rotor_speed": False,
}
_CHARACTERISTIC = {
    "phugoid": (S.U, S.THETA),
    "short_period": (S.W, S.Q),
    "dutch_roll": (S.V, S.R),
    "roll": (S.P,),
    "spiral": (S.PHI,),
    "rotor_speed": (S.OMEGA,),
}
DYNAMIC_STATES = (S.U, S.V, S.W, S.P, S.Q, S.R, S.PHI, S.THETA, S.OMEGA)
ZERO_ROOT_STATES = (S.XE, S.YE, S.ZE, S.PSI)


@dataclass(frozen=True)
class Mode:
    """One mode of motion (a real root or a complex pair, upper half-plane member).

    Attributes
    ----------
    name : str
        One of :data:`MODE_NAMES`.
    eigenvalue : complex
        1/s.
    damping_ratio : float
        zeta = -Re / |lambda| (negative: unstable).
    natural_frequency : float
        omega_n = |lambda|, rad/s.
    period : float
        2 pi / |Im|, s (nan for a real root).
    time_to_half : float
        ln 2 / |Re| , s: time to half amplitude if stable, to double if unstable.
    cycles_to_half : float
        time_to_half / period (nan for a real root).
    stable : bool
    eigenvector : ndarray, shape (13,), complex
        Right eigenvector over all 13 states (zero on the set-apart states), scaled to
        unit largest component on the dynamic states in the units of the states.
    participation : ndarray, shape (9,)
        Participation factors on :data:`DYNAMIC_STATES` (sum 1).
    """

    name: str
    eigenvalue: complex
    damping_ratio: float
    natural_frequency: float
    period: float
    time_to_half: float
    cycles_to_half: float
    stable: bool
    eigenvector: np.ndarray
    participation: np.ndarray

    @property
    def title(self) -> str:
        return MODE_TITLES[self.name]


@dataclass(frozen=True)
class ModalAnalysis:
    """The six named modes and the set-apart zero roots of a linear model."""

    modes: dict[str, Mode]
    zero_roots: np.ndarray
    all_eigenvalues: np.ndarray

    def __getitem__(self, name: str) -> Mode:
        return self.modes[name]


def characteristics(eig: complex) -> tuple[float, float, float, float, float]:
    """(zeta, omega_n, period, time to half/double, cycles to half/double) of a root."""
    lam = complex(eig)
    wn = abs(lam)
    zeta = -lam.real / wn if wn > 0 else 1.0
    period = 2 * math.pi / abs(lam.imag) if abs(lam.imag) > 1e-12 else math.nan
    t_half = math.log(2) / abs(lam.real) if abs(lam.real) > 0 else math.inf
    cycles = t_half / period if math.isfinite(period) else math.nan
    return zeta, wn, period, t_half, cycles


def second_order_modes(a: np.ndarray) -> list[tuple[complex, float, float]]:
    """(eigenvalue, zeta, omega_n) of every root of A (upper half-plane for pairs)."""
    out = []
    for lam in np.linalg.eigvals(a):
        if lam.imag < -1e-12:
            continue
        z, wn, *_ = characteristics(lam)
        out.append((complex(lam), z, wn))
    return out


def modes(lin: LinearModel) -> ModalAnalysis:
    """Name the six autogyro modes of ``lin`` by eigenvector participation.

    Raises
    ------
    ValueError
        If the nine dynamic states do not have six distinct modes (for example a
        pair split into two real roots is still named, but nine roots must come out).
    """
    dyn = list(DYNAMIC_STATES)
    a = lin.A[np.ix_(dyn, dyn)]
    lam, right = np.linalg.eig(a)
    left = np.linalg.inv(right)  # rows: left eigenvectors with left @ right = I
    part = np.abs(left.T * right)  # participation[i, k] of state i in root k
    part /= part.sum(axis=0, keepdims=True)

    # one candidate per real root or conjugate pair
    cand = [k for k in range(lam.size) if lam[k].imag >= -1e-12]
    names = list(MODE_NAMES)
    score = np.zeros((len(names), len(cand)))
    for i, name in enumerate(names):
        rows = [dyn.index(s) for s in _CHARACTERISTIC[name]]
        for j, k in enumerate(cand):
            osc = abs(lam[k].imag) > 1e-9
            score[i, j] = part[rows, k].sum() - (0.0 if osc == _OSCILLATORY[name] else 1.0)
    # between the two longitudinal pairs, the phugoid is the slower one
    pairs = [j for j, k in enumerate(cand) if abs(lam[cand[j]].imag) > 1e-9]
    if len(pairs) >= 2:
        slow = min(pairs, key=lambda j: abs(lam[cand[j]]))
        score[names.index("phugoid"), slow] += 0.5
    rows_i, cols_j = linear_sum_assignment(-score)

    # the zero roots of the set-apart states (exactly zero columns when flat-Earth)
    zero_roots = np.linalg.eigvals(lin.A)
    zero_roots = zero_roots[np.argsort(np.abs(zero_roots))][: len(ZERO_ROOT_STATES)]

    out: dict[str, Mode] = {}
    for i, j in zip(rows_i, cols_j, strict=True):
        k = cand[j]
        eig = complex(lam[k])
        if abs(eig.imag) <= 1e-9:
            eig = complex(eig.real, 0.0)
        zeta, wn, period, t_half, cycles = characteristics(eig)
        vec = np.zeros(13, dtype=complex)
        vec[dyn] = right[:, k] / right[np.argmax(np.abs(right[:, k])), k]
        out[names[i]] = Mode(
            name=names[i],
            eigenvalue=eig,
            damping_ratio=zeta,
            natural_frequency=wn,
            period=period,
            time_to_half=t_half,
            cycles_to_half=cycles,
            stable=eig.real < 0,
            eigenvector=vec,
            participation=part[:, k].copy(),
        )
    ordered = {n: out[n] for n in MODE_NAMES if n in out}
    return ModalAnalysis(
        modes=ordered, zero_roots=zero_roots, all_eigenvalues=np.linalg.eigvals(lin.A)
    )
