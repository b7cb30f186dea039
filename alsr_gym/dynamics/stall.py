"""Blade stall for the compiled rotor: a tabulated correction to the closed form.

The closed form (:mod:`.rotor`) assumes attached flow. With the option
``ModelOptions.rotor_stall`` the kernel adds to each of its outputs the difference
between the numerical blade-element rotor with the preset's aerofoil (stall at
c_l,max, Viterna-Corrigan post-stall, reverse flow; :mod:`alsr_gym.analysis.blade_element`)
and the same blade-element rotor under the closed form's own small-angle assumptions,
both solved completely (teeter equilibrium and Glauert inflow) at the same inputs:

    y_stall(X) = y_closed(X) + [y_BE,aerofoil(X) - y_BE,small(X)]

for y in (C_T/sigma, C_H/sigma, C_Q/sigma, C_Y/sigma, a1s, b1s, nu, lambda'). Where no
section reaches the stall angle the two blade-element solutions differ only by the exact
inflow angles and the reverse-flow circle; where the retreating blade stalls the
difference is the stall's thrust loss, its extra blow-back and its drag.

Why three inputs suffice. In the frame the flapping is solved in, the blade pitch
relative to the tip-path plane is theta_0 - (A1 - b1s) cos psi - (B1 + a1s) sin psi and
the inflow through it lambda' = (lambda_s - mu B1) + mu (B1 + a1s) - nu. The teeter
equilibrium fixes the TPP-relative cyclic (A1 - b1s, B1 + a1s), so at zero body rates
the blade-element solution depends on the inputs only through

    X = (mu, Lambda = lambda_s - mu B1, theta_0)

and the lateral cyclic shifts b1s one for one. The table is therefore three-dimensional;
body rates and ground effect act through the closed form (their linear terms), not
through the table. The table is built for one set of the constants that enter the
blade-element solution (lift slope, c_l,max, drag polar, aspect ratio, solidity,
kappa_i, inflow-gradient factor): :func:`table_key` names them, and
:func:`alsr_gym.analysis.stall_table.stall_table` builds, caches and checks it.

Layout of the flat float64 table the kernel reads: a header of :data:`HEADER` numbers
(n, first value, step for each of mu, Lambda, theta_0; then the number of outputs)
followed by the corrections in C order (mu, Lambda, theta_0, output). Inputs outside the
grid are clamped to its edge (the kernel flags it in ``D.STALL_CLAMPED``).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path
from typing import Any

import numba as nb
import numpy as np

OUTPUTS = ("ct", "ch", "cq", "cy", "a1s", "b1s", "nu", "lam")
"""Order of the corrections in the table (coefficients on sigma; tilts in rad)."""
N_OUT = len(OUTPUTS)
HEADER = 10

# the grid: advance ratio, Lambda = lambda_s - mu B1, collective (rad)
MU_GRID = (0.0, 0.05, 17)  # 0 ... 0.80
LAMBDA_GRID = (-0.10, 0.01, 51)  # -0.10 ... 0.40
THETA0_GRID = (math.radians(-3.0), math.radians(0.75), 29)  # -3 ... 18 deg

NO_TABLE = np.zeros(HEADER)
"""The table passed to the kernel when the stall option is off (never read)."""


def grid_axes() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The three grid axes (mu, Lambda, theta_0)."""
    return tuple(  # type: ignore[return-value]
        first + step * np.arange(n) for first, step, n in (MU_GRID, LAMBDA_GRID, THETA0_GRID)
    )


def flatten(corrections: np.ndarray) -> np.ndarray:
    """The kernel's flat table from corrections of shape (n_mu, n_Lambda, n_theta, N_OUT)."""
    shape = (MU_GRID[2], LAMBDA_GRID[2], THETA0_GRID[2], N_OUT)
    if corrections.shape != shape:
        raise ValueError(f"stall corrections must have shape {shape}, got {corrections.shape}")
    if not np.all(np.isfinite(corrections)):
        raise ValueError("stall corrections must be finite")
    head = []
    for first, step, n in (MU_GRID, LAMBDA_GRID, THETA0_GRID):
        head += [float(n), first, step]
    head.append(float(N_OUT))
    flat = np.concatenate([np.array(head), corrections.ravel()])
    flat.setflags(write=False)
    return flat


@nb.njit(cache=True, error_model="numpy")
def _axis(tab: np.ndarray, k: int, value: float) -> tuple[int, float, bool]:
    n = int(tab[3 * k])
    first, step = tab[3 * k + 1], tab[3 * k + 2]
    s = (value - first) / step
    clamped = False
    if s < 0.0:
        s, clamped = 0.0, True
    elif s > n - 1:
        s, clamped = float(n - 1), True
    i = min(int(s), n - 2)
    return i, s - i, clamped


@nb.njit(cache=True, error_model="numpy")
def stall_correction(
    tab: np.ndarray, mu: float, lam_x: float, theta0: float
) -> tuple[float, float, float, float, float, float, float, float, bool]:
    """Trilinear interpolation of the corrections at (mu, Lambda, theta_0).

    Returns the :data:`OUTPUTS` corrections and whether an input was outside the grid
    (clamped to its edge).
    """
    i, fi, c1 = _axis(tab, 0, mu)
    j, fj, c2 = _axis(tab, 1, lam_x)
    k, fk, c3 = _axis(tab, 2, theta0)
    n_l, n_t = int(tab[3]), int(tab[6])
    d0 = d1 = d2 = d3 = d4 = d5 = d6 = d7 = 0.0
    for di in range(2):
        wi = fi if di == 1 else 1.0 - fi
        for dj in range(2):
            wj = fj if dj == 1 else 1.0 - fj
            for dk in range(2):
                w = wi * wj * (fk if dk == 1 else 1.0 - fk)
                b = HEADER + (((i + di) * n_l + (j + dj)) * n_t + (k + dk)) * N_OUT
                d0 += w * tab[b]
                d1 += w * tab[b + 1]
                d2 += w * tab[b + 2]
                d3 += w * tab[b + 3]
                d4 += w * tab[b + 4]
                d5 += w * tab[b + 5]
                d6 += w * tab[b + 6]
                d7 += w * tab[b + 7]
    return d0, d1, d2, d3, d4, d5, d6, d7, c1 or c2 or c3


def table_key(params: object) -> dict[str, float | str]:
    """The constants the blade-element solution depends on, which a table is built for."""
    r, o = params.rotor, params.options  # type: ignore[attr-defined]
    return {
        "lift_slope": float(r.lift_slope),
        "cl_max": float(r.cl_max),
        "cd0": float(r.cd0),
        "cd2": float(r.cd2),
        "aspect_ratio": float(r.radius / r.chord),
        "solidity": float(r.solidity),
        "induced_power_factor": float(r.induced_power_factor),
        "b1s_inflow_factor": float(o.b1s_inflow_factor),
        "profile_drag": str(o.profile_drag),
    }


PACKAGE_DIR = Path(__file__).resolve().parent / "stall_tables"
"""Where the package ships tables (``<digest>.npz``)."""
_MEMORY: dict[str, np.ndarray] = {}


def digest(key: dict[str, float | str]) -> str:
    """The file name stem of the table of ``key``."""
    text = json.dumps({k: (round(v, 10) if isinstance(v, float) else v) for k, v in key.items()},
                      sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def cache_dir() -> Path:
    """Where tables built on this machine are kept (``$ALSR_GYM_CACHE``, default
    ``~/.cache/alsr_gym``)."""
    return Path(os.environ.get("ALSR_GYM_CACHE", Path.home() / ".cache" / "alsr_gym"))


def table_paths(params: Any) -> tuple[Path, Path]:
    """(shipped, cached) paths of the table of ``params``."""
    dig = digest(table_key(params))
    return PACKAGE_DIR / f"{dig}.npz", cache_dir() / f"stall_{dig}.npz"


def load(path: Path, key: dict[str, float | str]) -> np.ndarray | None:
    """The flat table stored at ``path`` if it was built for ``key``, else None."""
    if not path.is_file():
        return None
    with np.load(path) as z:
        if digest(json.loads(str(z["key"]))) != digest(key):
            return None
        return flatten(np.asarray(z["corrections"], dtype=float))


def table_for(params: Any) -> np.ndarray:
    """The table the kernel reads for ``params`` (:data:`NO_TABLE` with the option off).

    Raises
    ------
    FileNotFoundError
        When no table was built for these rotor constants; the message says how to build
        one (``alsr_gym.analysis.stall_table.install``, about a minute on two cores).
    """
    if not params.options.rotor_stall:
        return NO_TABLE
    key = table_key(params)
    dig = digest(key)
    if dig in _MEMORY:
        return _MEMORY[dig]
    for path in table_paths(params):
        tab = load(path, key)
        if tab is not None:
            _MEMORY[dig] = tab
            return tab
    raise FileNotFoundError(
        "no blade-stall table for these rotor constants "
        f"({', '.join(f'{k}={v}' for k, v in key.items())}); build one with "
        "alsr_gym.analysis.stall_table.install(params) (about a minute on two cores; cached "
        f"in {cache_dir()})"
    )
