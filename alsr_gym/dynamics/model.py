"""Public, validated, batched entry points to the compiled kernel (:mod:`.kernel`).

Every function takes a single aircraft (x of shape (13,)) or a batch (x of shape
(N, 13)) and returns arrays of the matching shape. Controls and wind broadcast: one
u of shape (7,) or one wind of shape (3,) is applied to the whole batch.
"""

from __future__ import annotations

import numpy as np

from ..params import AircraftParams
from . import kernel
from .kernel import N_DIAG, D
from .spec import N_CONTROLS, N_OUTPUTS, N_STATES
from .stall import table_for

# Batches at least this large go to the threaded loops.
PARALLEL_THRESHOLD = 256

_ZERO_WIND = np.zeros(3)
_ZERO_WIND.setflags(write=False)


def _as_batch(name: str, a: object, width: int, n: int | None) -> np.ndarray:
    arr = np.asarray(a, dtype=np.float64)
    if arr.ndim == 1:
        if arr.shape[0] != width:
            raise ValueError(f"{name} must have shape ({width},) or (N, {width}), got {arr.shape}")
        arr = arr[None, :]
    elif arr.ndim != 2 or arr.shape[1] != width:
        raise ValueError(f"{name} must have shape ({width},) or (N, {width}), got {arr.shape}")
    if n is not None and arr.shape[0] != n:
        if arr.shape[0] != 1:
            raise ValueError(f"{name} has {arr.shape[0]} rows but x has {n}")
        arr = np.broadcast_to(arr, (n, width))
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise ValueError(f"{name} is not finite (first bad entry at row {bad[0]}, column {bad[1]})")
    return np.ascontiguousarray(arr)


def _prepare(
    x: object, u: object, wind: object | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
    xa = np.asarray(x, dtype=np.float64)
    single = xa.ndim == 1
    xb = _as_batch("x", xa, N_STATES, None)
    n = xb.shape[0]
    ub = _as_batch("u", u, N_CONTROLS, n)
    wb = _as_batch("wind", _ZERO_WIND if wind is None else wind, 3, n)
    return xb, ub, wb, single


def _check_params(params: AircraftParams) -> np.ndarray:
    if not isinstance(params, AircraftParams):
        raise TypeError(f"params must be an AircraftParams, got {type(params).__name__}")
    return params.packed


def _evaluate(
    x: object, u: object, params: AircraftParams, wind: object | None
) -> tuple[np.ndarray, np.ndarray, bool]:
    """Validated batch evaluation: (dx/dt (N, 13), diagnostics (N, N_DIAG), single)."""
    pv = _check_params(params)
    xb, ub, wb, single = _prepare(x, u, wind)
    out = np.empty_like(xb)
    diag = np.empty((xb.shape[0], N_DIAG))
    if xb.shape[0] >= PARALLEL_THRESHOLD:
        kernel.derivatives_batch_parallel(xb, ub, wb, pv, table_for(params), out, diag)
    else:
        kernel.derivatives_batch(xb, ub, wb, pv, table_for(params), out, diag)
    return out, diag, single


def derivatives(
    x: np.ndarray, u: np.ndarray, params: AircraftParams, wind: np.ndarray | None = None
) -> np.ndarray:
    """State derivatives dx/dt of the autogyro-mode model.

    Parameters
    ----------
    x : array_like, shape (13,) or (N, 13)
        States in the order of :class:`~alsr_gym.dynamics.StateIdx`, SI units.
    u : array_like, shape (7,) or (N, 7)
        Controls in the order of :class:`~alsr_gym.dynamics.ControlIdx`, rad and N.
    params : AircraftParams
        Vehicle parameters.
    wind : array_like, shape (3,) or (N, 3), optional
        Wind velocity in NED axes, m/s (default calm).

    Returns
    -------
    ndarray, shape like x
        dx/dt in SI units per second.

    Raises
    ------
    ValueError
        If an input has the wrong shape or a non-finite entry (the message says which).
    """
    pv = _check_params(params)
    xb, ub, wb, single = _prepare(x, u, wind)
    out = np.empty_like(xb)
    # the derivatives alone: the same kernel as diagnostics(), with its validity scan off
    if xb.shape[0] >= PARALLEL_THRESHOLD:
        kernel.xdot_batch_parallel(xb, ub, wb, pv, table_for(params), out)
    else:
        kernel.xdot_batch(xb, ub, wb, pv, table_for(params), out)
    return out[0] if single else out


def diagnostics(
    x: np.ndarray, u: np.ndarray, params: AircraftParams, wind: np.ndarray | None = None
) -> dict[str, np.ndarray]:
    """Rotor and airframe quantities behind :func:`derivatives`.

    Returns a dict keyed by the lower-case names of :class:`~alsr_gym.dynamics.kernel.D`
    (``"ct_sigma"``, ``"a1s"``, ``"b1s"``, ``"nu"``, ``"thrust"`` (N), ``"torque"``
    (N m), ``"stalled"`` (1.0 when the rotor speed is below ``min_speed``),
    ``"converged"``, ``"fx"``... (total body forces and moments, N and N m)); each value is
    a scalar for a single state or an (N,) array for a batch.
    """
    _, diag, single = _evaluate(x, u, params, wind)
    return {d.name.lower(): (diag[0, d] if single else diag[:, d].copy()) for d in D}


def outputs(
    x: np.ndarray, u: np.ndarray, params: AircraftParams, wind: np.ndarray | None = None
) -> np.ndarray:
    """Output vector y (the paper's order, :class:`~alsr_gym.dynamics.OutputIdx`).

    Parameters
    ----------
    x : array_like, shape (13,) or (N, 13)
        States, SI.
    u : array_like, shape (7,) or (N, 7)
        Controls, rad and N (y does not depend on them; kept for linmod's D matrix).
    params : AircraftParams
    wind : array_like, shape (3,) or (N, 3), optional
        NED wind, m/s; V, alpha and beta are air-relative.

    Returns
    -------
    ndarray, shape (13,) or (N, 13)
        [V (m/s), alpha, beta, p, q, r, psi, theta, phi (rad, rad/s), x_e, y_e, h (m),
        Omega (rad/s)].
    """
    pv = _check_params(params)
    xb, ub, wb, single = _prepare(x, u, wind)
    y = np.empty((xb.shape[0], N_OUTPUTS))
    kernel.outputs_batch(xb, ub, wb, pv, y)
    return y[0] if single else y


def rk4_step(
    x: np.ndarray,
    u: np.ndarray,
    params: AircraftParams,
    dt: float,
    substeps: int = 1,
    wind: np.ndarray | None = None,
) -> np.ndarray:
    """Advance the state by ``dt`` seconds with ``substeps`` fixed RK4 steps.

    Parameters
    ----------
    x : array_like, shape (13,) or (N, 13)
        States, SI.
    u : array_like, shape (7,) or (N, 7)
        Controls held over the step, rad and N.
    params : AircraftParams
    dt : float
        Step, s (> 0).
    substeps : int
        Number of RK4 sub-steps of dt / substeps each (>= 1).
    wind : array_like, shape (3,) or (N, 3), optional
        NED wind held over the step, m/s.

    Returns
    -------
    ndarray, shape like x
    """
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be finite and > 0, got {dt!r}")
    if int(substeps) != substeps or substeps < 1:
        raise ValueError(f"substeps must be an int >= 1, got {substeps!r}")
    pv = _check_params(params)
    xb, ub, wb, single = _prepare(x, u, wind)
    out = np.empty_like(xb)
    tab = table_for(params)
    if single:
        kernel.rk4_one(xb[0], ub[0], wb[0], pv, tab, float(dt), int(substeps), out[0])
        return out[0]
    if xb.shape[0] >= PARALLEL_THRESHOLD:
        kernel.rk4_batch_parallel(xb, ub, wb, pv, tab, float(dt), int(substeps), out)
    else:
        kernel.rk4_batch(xb, ub, wb, pv, tab, float(dt), int(substeps), out)
    return out
