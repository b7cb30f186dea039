"""The autorotating rotor: Prouty's closed form with a Glauert inflow (MODEL.md section 3).

Symbols (all non-dimensional unless a unit is given)

==============  =================================================================
mu              advance ratio sqrt(u_s^2 + v_s^2) / (Omega R), in the shaft plane
lambda_s        freestream inflow through the shaft plane w_s / (Omega R), + up
nu              mean induced inflow v_i / (Omega R), + down
lambda'         inflow through the tip-path plane lambda_s + mu a1s - nu, + up
theta_0         collective, rad; A1, B1 lateral and longitudinal cyclic, rad
a1s, b1s        longitudinal (+ aft) and lateral (+ right) disc tilt, rad
p/Omega, q/Omega  body rates over rotor speed
a, sigma        blade lift slope (1/rad), solidity; gamma_b Lock number
C_T, C_H, C_Q   thrust, H-force (+ aft, downwind) and torque (+ decelerating)
                coefficients on rho A_disk (Omega R)^2 (and R for C_Q)
==============  =================================================================

Frames: shaft axes are body axes pitched back by the shaft tilt i_M; the flapping
solution is in the hub-wind frame (x downwind-opposite, rotated by the hub sideslip
beta_h), and is applied as body tilts as the paper's Eq. (1) does. The rotor turns
counter-clockwise seen from above for ``direction = +1``; mirroring the direction flips
the p/Omega and q/Omega cross terms and the sign of the inflow term of b1s.

``lambda_s`` uses w_s / (Omega R) (exact for any shaft angle) where the paper writes
mu alpha_s; the two agree to first order in alpha_s.
"""

from __future__ import annotations

import math

import numba as nb

_NEWTON_TOL = 1e-13
_NEWTON_MAX_ITER = 60
_NEWTON_MAX_STEP = 0.05


@nb.njit(cache=True)
def rotor_closed_form(
    mu: float,
    lam_s: float,
    theta0: float,
    a1_cyc: float,
    b1_cyc: float,
    pbar: float,
    qbar: float,
    ct_fixed: float,
    a: float,
    sigma: float,
    lock: float,
    cd0: float,
    cd2: float,
    direction: float,
    a1s_derived: bool,
    b1s_factor: float,
    nu0: float,
    cd_on_collective: bool = False,
    kappa_i: float = 1.0,
) -> tuple[float, float, float, float, float, float, float, int, bool]:
    """Closed-form rotor coefficients with the inflow and a1s solved together.

    Parameters are scalars as in the module table; ``ct_fixed`` is NaN for the live
    inflow (nu from the rotor's own C_T) or the fixed weight coefficient
    W / (rho A (Omega R)^2) for the paper's hover-value inflow. ``nu0`` warm-starts
    the Newton iteration (NaN: cold start). The profile drag is
    c_d = cd0 + cd2 x^2 with x the mean blade angle of attack 6 C_T/sigma / a, or the
    collective theta_0 when ``cd_on_collective``. ``kappa_i`` is the induced-power factor
    (1: ideal uniform momentum inflow).

    Returns
    -------
    (C_T/sigma, C_H/sigma, C_Q/sigma, a1s, b1s, nu, lambda', iterations, converged)
    """
    mu2 = mu * mu
    # a1s = A0 + A_nu nu (Prouty; first-term denominator printed or derived)
    den1 = (1.0 - 0.5 * mu2) if a1s_derived else (1.0 + 0.5 * mu2)
    den2 = 1.0 - 0.5 * mu2
    a0 = (
        mu / den1 * (8.0 / 3.0 * theta0 + 2.0 * lam_s)
        - (1.0 + 1.5 * mu2) / den2 * b1_cyc
        + (-16.0 / lock * qbar + direction * pbar) / den2
    )
    a_nu = -2.0 * mu / den1
    # lambda' = lambda_s + mu a1s - nu = L0 + L_nu nu
    l0 = lam_s + mu * a0
    l_nu = mu * a_nu - 1.0
    # C_T/sigma = kT (c_theta theta0 + c_lambda lambda')
    k_t = a / (4.0 * (1.0 + 1.5 * mu2))
    c_th = 2.0 / 3.0 - 2.0 / 3.0 * mu2 + 1.5 * mu2 * mu2
    c_la = 1.0 - 0.5 * mu2
    live = math.isnan(ct_fixed)

    # Glauert momentum inflow nu = kappa_i C_T / (2 sqrt(mu^2 + lambda'^2)), valid at all
    # TPP angles, kappa_i the induced-power factor of a non-uniform wake; solved by a
    # damped Newton iteration on f(nu) = 2 nu S - C_T.
    if math.isnan(nu0):
        lam = l0
        ct = sigma * k_t * (c_th * theta0 + c_la * lam) if live else ct_fixed
        nu = kappa_i * ct / (2.0 * math.sqrt(mu2 + lam * lam + 1e-4))
    else:
        nu = nu0
    converged = False
    it = 0
    while it < _NEWTON_MAX_ITER:
        it += 1
        lam = l0 + l_nu * nu
        s = math.sqrt(mu2 + lam * lam + 1e-12)
        if live:
            ct = kappa_i * sigma * k_t * (c_th * theta0 + c_la * lam)
            dct = kappa_i * sigma * k_t * c_la * l_nu
        else:
            ct = kappa_i * ct_fixed
            dct = 0.0
        f = 2.0 * nu * s - ct
        df = 2.0 * s + 2.0 * nu * lam * l_nu / s - dct
        if abs(df) < 1e-12:
            df = 1e-12 if df >= 0.0 else -1e-12
        step = f / df
        if step > _NEWTON_MAX_STEP:
            step = _NEWTON_MAX_STEP
        elif step < -_NEWTON_MAX_STEP:
            step = -_NEWTON_MAX_STEP
        nu -= step
        if abs(step) < _NEWTON_TOL:
            converged = True
            break

    a1s = a0 + a_nu * nu
    lam = l0 + l_nu * nu
    ct_s = k_t * (c_th * theta0 + c_la * lam)
    # profile-drag polar on the mean blade angle of attack 6 C_T/sigma / a, or on the
    # collective (the paper: c_d "virtually always increases with increasing collective")
    alpha_mean = theta0 if cd_on_collective else 6.0 * ct_s / a
    cd = cd0 + cd2 * alpha_mean * alpha_mean
    # torque, + decelerating (Prouty)
    cq_s = cd / 8.0 * (1.0 + mu2) - k_t * lam * (
        theta0 / 3.0 * (2.0 - mu2) + lam * (1.0 + 0.5 * mu2)
    )
    # H-force from the energy balance C_H = [cd/8 (1 + 3 mu^2) - lambda' C_T - C_Q] / mu,
    # with the common factor mu^2 cancelled so it stays finite as mu -> 0
    ch_s = mu * (cd / 4.0 + k_t * lam * (theta0 * (1.0 / 3.0 - 1.5 * mu2) + lam))
    # lateral flapping: inflow-gradient term and rate terms (Prouty)
    b1s = a1_cyc + (direction * b1s_factor * nu + (-16.0 / lock * pbar - direction * qbar)) / (
        1.0 + 0.5 * mu2
    )
    return ct_s, ch_s, cq_s, a1s, b1s, nu, lam, it, converged
