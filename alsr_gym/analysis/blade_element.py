"""A numerical blade-element rotor with a real aerofoil: the reference for the closed form.

The compiled model uses Prouty's closed form (:mod:`alsr_gym.dynamics.rotor`): linear lift,
small inflow angles, a uniform profile drag and no reverse flow. This module integrates the
same teetering rotor numerically, element by element, with

* the exact section velocities and inflow angle phi = atan2(U_P, U_T), so the reverse-flow
  region (U_T < 0, the circle of diameter mu on the retreating side) is flown backwards;
* an aerofoil with stall at ``cl_max``: lift a alpha below the stall angle, above it the
  post-stall model of Viterna & Corrigan (1982, NASA CP-2230; c_l and c_d to 90 deg from
  the flat plate's c_d,max = 1.11 + 0.018 AR, matched at the stall angle); the section is
  the ALSR AV's elliptical, fore-aft symmetric one, so in reverse flow (alpha beyond
  +-90 deg) it behaves as at alpha -+ 180 deg;
* the disc tilt (a1s, b1s) from the teeter equilibrium (the cos and sin harmonics of the
  hinge moment vanish) and the Glauert inflow from the integrated thrust, solved together.

``small_angle=True`` replaces the aerofoil and the exact angles by the closed form's own
assumptions (c_l = a (theta + U_P / U_T) with the dynamic pressure of U_T, uniform c_d,
reverse flow integrated as forward flow); the closed form then agrees to rounding
(``tests/unit/test_rotor_bem.py``), which shows the two implementations are the same
physics. The comparison is made at zero body rates (the rate terms of the flapping are the
same linear terms in both and are left out).

Conventions as in :mod:`alsr_gym.dynamics.rotor`: non-dimensional radius r in [0, 1],
azimuth psi from over the tail, counter-clockwise seen from above; pitch relative to the
tip-path plane theta = theta0 - (A1 - b1s) cos psi - (B1 + a1s) sin psi; U_T = r + mu sin
psi, U_P = lambda' - g r cos psi (+ up), lambda' = lambda_s + mu a1s - nu, g the linear
inflow gradient b1s_factor nu. Loads per element are normalised by rho c (Omega R)^2 R / 2.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from scipy import optimize

_N_R = 24
_N_PSI = 144
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(_N_R)
_R = 0.5 * (_NODES + 1.0)
_WR = 0.5 * _WEIGHTS
_PSI = np.linspace(0.0, 2.0 * np.pi, _N_PSI, endpoint=False)


@dataclass(frozen=True)
class Aerofoil:
    """Section lift and drag with stall (Viterna-Corrigan post-stall).

    Attributes
    ----------
    lift_slope : float
        a, 1/rad.
    cl_max : float
        Lift coefficient at stall; the stall angle is cl_max / a.
    cd : float
        Attached-flow profile drag coefficient (the closed form's polar value).
    aspect_ratio : float
        Blade R / c, for the post-stall flat-plate drag c_d,max = 1.11 + 0.018 AR.
    """

    lift_slope: float
    cl_max: float
    cd: float
    aspect_ratio: float

    @property
    def stall_angle(self) -> float:
        return self.cl_max / self.lift_slope

    def coefficients(self, alpha: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """c_l, c_d at any angle of attack (rad), fore-aft symmetric section."""
        # reverse flow: the symmetric section at alpha +- pi is the section at alpha
        a = (np.asarray(alpha) + 0.5 * np.pi) % np.pi - 0.5 * np.pi
        s = np.sign(a)
        x = np.abs(a)
        xs = self.stall_angle
        cd_max = 1.11 + 0.018 * self.aspect_ratio
        cls, cds = self.cl_max, self.cd
        kl = (cls - cd_max * math.sin(xs) * math.cos(xs)) * math.sin(xs) / math.cos(xs) ** 2
        kd = (cds - cd_max * math.sin(xs) ** 2) / math.cos(xs)
        sx = np.maximum(np.sin(x), 1e-9)
        cl_post = 0.5 * cd_max * np.sin(2.0 * x) + kl * np.cos(x) ** 2 / sx
        cd_post = cd_max * np.sin(x) ** 2 + kd * np.cos(x)
        attached = x <= xs
        cl = s * np.where(attached, self.lift_slope * x, cl_post)
        cd = np.where(attached, cds, np.maximum(cd_post, cds))
        return cl, cd


@dataclass(frozen=True)
class BladeElementResult:
    """Rotor coefficients (on rho A (Omega R)^2 over sigma) and the solved flow.

    ``stalled_area``: share of the disc area outside the reverse-flow circle past the
    stall angle; ``reverse_area``: share with U_T < 0.
    """

    ct: float
    ch: float
    cq: float
    cy: float
    a1s: float
    b1s: float
    nu: float
    lam: float
    stalled_area: float
    reverse_area: float
    converged: bool


def _loads(
    mu: float,
    lam_s: float,
    theta0: float,
    a1c: float,
    b1c: float,
    nu: float,
    g: float,
    a1s: float,
    b1s: float,
    foil: Aerofoil,
    small_angle: bool,
) -> dict[str, float]:
    r = _R[:, None]
    psi = _PSI[None, :]
    sp, cp = np.sin(psi), np.cos(psi)
    lam = lam_s + mu * a1s - nu
    theta = theta0 - (a1c - b1s) * cp - (b1c + a1s) * sp
    u_t = r + mu * sp
    u_p = lam - g * r * cp
    if small_angle:
        a = foil.lift_slope
        thrust = a * (theta * u_t**2 + u_p * u_t)
        force = foil.cd * u_t**2 - a * (theta * u_t + u_p) * u_p
        stalled = np.zeros_like(u_t, dtype=bool)
    else:
        speed = np.sqrt(u_t**2 + u_p**2)
        alpha = theta + np.arctan2(u_p, u_t)
        cl, cd = foil.coefficients(alpha)
        # lift normal to the local velocity, drag along it
        thrust = speed * (cl * u_t + cd * u_p)
        force = speed * (cd * u_t - cl * u_p)
        wrapped = np.abs((alpha + 0.5 * np.pi) % np.pi - 0.5 * np.pi)
        stalled = (wrapped > foil.stall_angle) & (u_t > 0)

    def rint(f: np.ndarray) -> np.ndarray:
        return np.sum(_WR[:, None] * f, axis=0)

    moment = rint(r * thrust)
    area = np.broadcast_to(_WR[:, None] * r, u_t.shape)  # r dr weights: disc area
    return {
        "ct": 0.5 * float(np.mean(rint(thrust))),
        "cq": 0.5 * float(np.mean(rint(r * force))),
        "ch": 0.5 * float(np.mean(rint(force) * np.sin(_PSI))),
        "cy": -0.5 * float(np.mean(rint(force) * np.cos(_PSI))),
        "m_cos": 2.0 * float(np.mean(moment * np.cos(_PSI))),
        "m_sin": 2.0 * float(np.mean(moment * np.sin(_PSI))),
        "lam": float(lam),
        "stalled": float(np.sum(area * stalled) / np.sum(area)),
        "reverse": float(np.sum(area * (u_t < 0)) / np.sum(area)),
    }


def blade_element_rotor(
    mu: float,
    lam_s: float,
    theta0: float,
    a1c: float,
    b1c: float,
    foil: Aerofoil,
    sigma: float,
    b1s_factor: float = 1.0,
    kappa_i: float = 1.0,
    small_angle: bool = False,
    nu: float | None = None,
    start: tuple[float, float, float] | None = None,
) -> BladeElementResult:
    """Solve the teeter equilibrium and the Glauert inflow of the blade-element rotor.

    Parameters are the closed form's (:func:`alsr_gym.dynamics.rotor.rotor_closed_form`,
    counter-clockwise rotor, zero body rates; ``a1c``, ``b1c`` the lateral and
    longitudinal cyclic A1, B1 in the frame the flapping is solved in). With ``nu`` given
    the inflow is held and only the tilt is solved. ``start``: (a1s, b1s, nu) to begin.
    """

    def resid(z: np.ndarray) -> np.ndarray:
        a1s, b1s = z[0], z[1]
        n = z[2] if nu is None else nu
        out = _loads(mu, lam_s, theta0, a1c, b1c, n, b1s_factor * n, a1s, b1s, foil, small_angle)
        r = [out["m_cos"], out["m_sin"]]
        if nu is None:
            ct = sigma * out["ct"]
            r.append(2.0 * n * math.sqrt(mu**2 + out["lam"] ** 2) - kappa_i * ct)
        return np.asarray(r)

    z0 = np.asarray(start if start is not None else (0.05, 0.0, 0.03), dtype=float)
    if nu is not None:
        z0 = z0[:2]
    with warnings.catch_warnings():
        # fsolve warns of slow progress when it starts at the solution; the residual
        # below is the judge
        warnings.simplefilter("ignore", RuntimeWarning)
        sol = optimize.fsolve(resid, z0, xtol=1e-12)
    n = float(sol[2]) if nu is None else float(nu)
    out = _loads(
        mu, lam_s, theta0, a1c, b1c, n, b1s_factor * n, float(sol[0]), float(sol[1]), foil,
        small_angle,
    )
    # judged on the residual itself (fsolve reports "no progress" when it starts converged)
    ok = bool(np.all(np.isfinite(sol))) and float(np.max(np.abs(resid(sol)))) < 1e-9
    return BladeElementResult(
        ct=out["ct"],
        ch=out["ch"],
        cq=out["cq"],
        cy=out["cy"],
        a1s=float(sol[0]),
        b1s=float(sol[1]),
        nu=n,
        lam=out["lam"],
        stalled_area=out["stalled"],
        reverse_area=out["reverse"],
        converged=bool(ok),
    )
