"""The autorotating rotor: Prouty's closed form with a Glauert inflow (docs/model.md).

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
import numpy as np

_NEWTON_TOL = 1e-13
_NEWTON_MAX_ITER = 60
_NEWTON_MAX_STEP = 0.05


@nb.njit(cache=True, error_model="numpy")
def ground_effect_factor(height_ratio: float, mu: float, nu: float) -> float:
    """Induced-velocity factor in ground effect (Cheeseman & Bennett 1955, ARC R&M 3021).

    The image of the rotor's source in the ground lowers the induced velocity by
    (R / 4z)^2, and the skewed wake of forward flight by cos^2 of its skew angle,
    tan(chi) = mu / nu: v_IGE / v_OGE = 1 - (R / 4z)^2 / (1 + (mu / nu)^2). At constant
    power this is their thrust ratio T_IGE / T_OGE = 1 / (factor). ``height_ratio`` is the
    hub height over R, floored at 0.5 (the method's lower limit; below it the factor is
    held at its value there).
    """
    z = max(height_ratio, 0.5)
    image = (0.25 / z) ** 2
    skew = mu * mu / max(nu * nu, 1e-12)
    return 1.0 - image / (1.0 + skew)


# Hub heights (over R) above which ground effect is below 0.4 % and is not evaluated.
GROUND_EFFECT_CEILING = 4.0


@nb.njit(cache=True, error_model="numpy")
def _solve_inflow(
    nu: float,
    l0: float,
    l_nu: float,
    mu2: float,
    theta0: float,
    k_t: float,
    c_th: float,
    c_la: float,
    sigma: float,
    ct_fixed: float,
    kappa: float,
    kg: float,
) -> tuple[float, int, bool]:
    """Damped Newton iteration on the Glauert momentum balance for nu.

    f(nu) = 2 (nu / kg) sqrt(mu^2 + lambda_w^2) - kappa C_T, where the wake carries the
    free-air induced inflow nu / kg and lambda_w = lambda' + nu - nu / kg; ``kg`` is the
    ground-effect factor (1 out of ground effect), so that nu = kg nu_free at any mu.
    """
    live = math.isnan(ct_fixed)
    converged = False
    it = 0
    dl_w = l_nu + 1.0 - 1.0 / kg
    while it < _NEWTON_MAX_ITER:
        it += 1
        lam = l0 + l_nu * nu
        lam_w = lam + nu - nu / kg
        s = math.sqrt(mu2 + lam_w * lam_w + 1e-12)
        if live:
            ct = kappa * sigma * k_t * (c_th * theta0 + c_la * lam)
            dct = kappa * sigma * k_t * c_la * l_nu
        else:
            ct = kappa * ct_fixed
            dct = 0.0
        f = 2.0 * nu / kg * s - ct
        df = 2.0 * s / kg + 2.0 * nu / kg * lam_w * dl_w / s - dct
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
    return nu, it, converged


@nb.njit(cache=True, error_model="numpy")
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
    height_ratio: float = math.inf,
) -> tuple[float, float, float, float, float, float, float, float, int, bool]:
    """Closed-form rotor coefficients with the inflow and a1s solved together.

    Parameters are scalars as in the module table; ``ct_fixed`` is NaN for the live
    inflow (nu from the rotor's own C_T) or the fixed weight coefficient
    W / (rho A (Omega R)^2) for the paper's hover-value inflow. ``nu0`` warm-starts
    the Newton iteration (NaN: cold start). The profile drag is
    c_d = cd0 + cd2 x^2 with x the mean blade angle of attack 6 C_T/sigma / a, or the
    collective theta_0 when ``cd_on_collective``. ``kappa_i`` is the induced-power factor
    (1: ideal uniform momentum inflow). ``height_ratio`` is the hub height above the
    ground over R (``inf``: out of ground effect; see :func:`ground_effect_factor`).

    The flapping, the cyclic and the rates are in whatever frame the caller resolves
    them (the shaft axes, or the hub-wind axes whose x is the in-plane wind); C_H is
    along that frame's -x and C_Y along its +y.

    Returns
    -------
    (C_T/sigma, C_H/sigma, C_Q/sigma, C_Y/sigma, a1s, b1s, nu, lambda', iterations,
    converged)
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
    # TPP angles, kappa_i the induced-power factor of a non-uniform wake
    if math.isnan(nu0):
        lam = l0
        ct = sigma * k_t * (c_th * theta0 + c_la * lam) if live else ct_fixed
        nu = kappa_i * ct / (2.0 * math.sqrt(mu2 + lam * lam + 1e-4))
    else:
        nu = nu0
    nu, it, converged = _solve_inflow(
        nu, l0, l_nu, mu2, theta0, k_t, c_th, c_la, sigma, ct_fixed, kappa_i, 1.0
    )
    if height_ratio < GROUND_EFFECT_CEILING:
        # in ground effect the induced velocity falls by the Cheeseman-Bennett factor,
        # whose wake skew is taken from the free-air solution (one pass)
        kg = ground_effect_factor(height_ratio, mu, nu)
        nu, it2, converged2 = _solve_inflow(
            nu * kg, l0, l_nu, mu2, theta0, k_t, c_th, c_la, sigma, ct_fixed, kappa_i, kg
        )
        it += it2
        converged = converged and converged2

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
    # side force in the TPP, + toward the advancing side: the cos-psi harmonic of the
    # blade in-plane force F = c_d U_T^2 - a (theta U_T + U_P) U_P with
    # U_T = r + mu sin psi, U_P = lambda' - g r cos psi (g = b1s_factor nu, the linear
    # inflow gradient) and the pitch relative to the TPP
    # theta = theta0 - th1c cos psi - th1s sin psi, integrated over r in [0, 1]:
    # C_Y/sigma = -a/2 [theta0 g/6 + th1c lambda'/4 - th1s mu g/16 + lambda' g/2]
    # (profile drag has no cos-psi harmonic; coning is zero on a teetering hub)
    g = b1s_factor * nu
    th1c = direction * (a1_cyc - b1s)
    th1s = b1_cyc + a1s
    cy_s = -direction * 0.5 * a * (
        theta0 * g / 6.0 + th1c * lam / 4.0 - th1s * mu * g / 16.0 + lam * g / 2.0
    )
    return ct_s, ch_s, cq_s, cy_s, a1s, b1s, nu, lam, it, converged


# the validity grid: equal-area annuli and uniform azimuths, their trigonometry tabulated
_GRID_R = np.sqrt((np.arange(12) + 0.5) / 12)
_GRID_PSI = 2.0 * np.pi * (np.arange(24) + 0.5) / 24
_GRID_SIN = np.sin(_GRID_PSI)
_GRID_COS = np.cos(_GRID_PSI)


@nb.njit(cache=True, error_model="numpy")
def blade_flow_state(
    mu: float,
    lam: float,
    g: float,
    theta0: float,
    th1c: float,
    th1s: float,
    alpha_stall: float,
) -> tuple[float, float, float]:
    """Where the closed form's attached-flow assumption fails on the disc.

    Blade-section angle of attack alpha = theta + atan(U_P / U_T) in the TPP (the
    symbols of :func:`rotor_closed_form`) on a 12 x 24 grid of equal-area annuli and
    azimuths. Near the edge of the reverse-flow circle alpha is always large but the
    section carries no load, so the stalled share is weighted by the section's dynamic
    pressure U_T^2. Returns (stalled share of the disc's dynamic-pressure-weighted
    area, |alpha| > ``alpha_stall``; reverse-flow fraction of the disc area, U_T < 0,
    mu^2 / 4 exactly for mu <= 1, to the grid's resolution; largest |alpha| on the outer
    half of the span, r >= 0.5, rad).
    """
    stalled = 0.0
    loaded = 0.0
    reverse = 0
    worst = 0.0
    n_r, n_psi = _GRID_R.size, _GRID_PSI.size
    for j in range(n_psi):
        sp, cp = _GRID_SIN[j], _GRID_COS[j]
        pitch = theta0 - th1c * cp - th1s * sp
        for i in range(n_r):
            r = _GRID_R[i]
            u_t = r + mu * sp
            if u_t <= 0.0:
                reverse += 1
                continue
            alpha = abs(pitch + math.atan((lam - g * r * cp) / u_t))
            q = u_t * u_t
            loaded += q
            if alpha > alpha_stall:
                stalled += q
            if r >= 0.5 and alpha > worst:
                worst = alpha
    frac = stalled / loaded if loaded > 0.0 else 1.0
    return frac, reverse / (n_r * n_psi), worst
