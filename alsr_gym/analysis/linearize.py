"""Linearisation about an operating point, in the paper's orders (as MATLAB's linmod).

A = df/dx, B = df/du, C = dg/dx, D = dg/du with f the state derivatives and g the
outputs y, by central differences. The step for variable j is
``h_j = step * max(1, |z_j|)`` (relative for large values, absolute below 1), with
``step = 1e-6`` by default: the truncation error O(h^2 f''') and the rounding error
O(eps |f| / h) balance near h ~ eps^(1/3) ~ 6e-6, and the kernel's inflow converges to
1e-13, well below the perturbation. All 2 (13 + 7) perturbed points go through one
batched call of the dynamics.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..dynamics import (
    CONTROL_SPEC,
    N_CONTROLS,
    N_OUTPUTS,
    N_STATES,
    OUTPUT_SPEC,
    STATE_SPEC,
    derivatives,
    outputs,
)
from ..params import AircraftParams


@dataclass(frozen=True)
class LinearModel:
    """dx = A dx + B du, dy = C dx + D du about (x0, u0).

    Attributes
    ----------
    A, B, C, D : ndarray
        Shapes (13, 13), (13, 7), (13, 13), (13, 7), SI units (per second for A, B).
    x0, u0, y0 : ndarray
        Operating point, shapes (13,), (7,), (13,).
    state_names, input_names, output_names : tuple of str
    state_units, input_units, output_units : tuple of str
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    x0: np.ndarray
    u0: np.ndarray
    y0: np.ndarray
    state_names: tuple[str, ...] = tuple(s.name for s in STATE_SPEC)
    input_names: tuple[str, ...] = tuple(s.name for s in CONTROL_SPEC)
    output_names: tuple[str, ...] = tuple(s.name for s in OUTPUT_SPEC)
    state_units: tuple[str, ...] = tuple(s.unit for s in STATE_SPEC)
    input_units: tuple[str, ...] = tuple(s.unit for s in CONTROL_SPEC)
    output_units: tuple[str, ...] = tuple(s.unit for s in OUTPUT_SPEC)

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of A, 1/s."""
        return np.linalg.eigvals(self.A)

    def to_control(self) -> Any:
        """A python-control ``StateSpace`` (needs the ``control`` extra)."""
        try:
            import control
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError(
                "to_control() needs python-control: pip install 'alsr-gym[control]'"
            ) from exc
        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            inputs=list(self.input_names),
            outputs=list(self.output_names),
            states=list(self.state_names),
        )


def numerical_jacobians(
    f: Any, x0: np.ndarray, u0: np.ndarray, step: float, scheme: str
) -> tuple[np.ndarray, np.ndarray]:
    """Jacobians (df/dx, df/du) of a batched ``f(xs (M, nx), us (M, nu)) -> (M, ny)``.

    The same differencing that :func:`linearize` uses, for any batched function.
    """
    nx, nu = x0.size, u0.size
    z0 = np.concatenate([x0, u0])
    h = step * np.maximum(1.0, np.abs(z0))
    eye = np.eye(nx + nu) * h
    if scheme == "central":
        zs = np.concatenate([z0 + eye, z0 - eye])
    else:
        zs = np.concatenate([z0 + eye, z0[None, :]])
    vals = f(zs[:, :nx], zs[:, nx:])
    n = nx + nu
    if scheme == "central":
        jac = (vals[:n] - vals[n:]).T / (2.0 * h)
    else:
        jac = (vals[:n] - vals[n]).T / h
    return jac[:, :nx], jac[:, nx:]


def linearize(
    x0: np.ndarray,
    u0: np.ndarray,
    params: AircraftParams,
    *,
    step: float = 1e-6,
    scheme: str = "central",
) -> LinearModel:
    """Linearise the nonlinear model about (x0, u0).

    Parameters
    ----------
    x0 : array_like, shape (13,)
        Operating state, SI (usually a trim point).
    u0 : array_like, shape (7,)
        Operating controls, rad and N.
    params : AircraftParams
    step : float
        Relative perturbation (see the module docstring).
    scheme : {"central", "forward"}
        Finite-difference scheme (forward is for cross-checks).

    Returns
    -------
    LinearModel
    """
    x0 = np.asarray(x0, dtype=float)
    u0 = np.asarray(u0, dtype=float)
    if x0.shape != (N_STATES,) or u0.shape != (N_CONTROLS,):
        raise ValueError(f"linearize: x0 must be (13,) and u0 (7,), got {x0.shape}, {u0.shape}")
    if not (np.isfinite(step) and 0 < step < 1e-1):
        raise ValueError(f"linearize: step must be in (0, 0.1), got {step!r}")
    if scheme not in ("central", "forward"):
        raise ValueError(f"linearize: unknown scheme {scheme!r}")
    a, b = numerical_jacobians(lambda xs, us: derivatives(xs, us, params), x0, u0, step, scheme)
    c, d = numerical_jacobians(lambda xs, us: outputs(xs, us, params), x0, u0, step, scheme)
    y0 = outputs(x0, u0, params)
    assert c.shape == (N_OUTPUTS, N_STATES)
    return LinearModel(A=a, B=b, C=c, D=d, x0=x0.copy(), u0=u0.copy(), y0=y0)
