"""The one implementation of the autogyro-mode equations, as a compiled scalar kernel.

:func:`evaluate` computes the 13 state derivatives (and diagnostics) of one aircraft;
everything else (the batched :func:`alsr_gym.dynamics.derivatives`, RK4, trim,
linearisation, the envs) calls it, through the batch loops at the end of this file.

Frames and signs
----------------
Body axes x forward, y right, z down, origin at the c.g.; NED Earth axes (flat Earth);
Euler angles 3-2-1 (psi, theta, phi). Inertia in Etkin's convention (off-diagonal
-I_xz). Forces in N, moments in N m about the c.g., positive by the right-hand rule
about body axes. Each component's force acts at its own point r (body axes, m) and its
moment is r x F. Wind is a NED vector (m/s, the velocity of the air); every
aerodynamic surface sees the air-relative velocity (u, v, w) - C_bn w_ned + omega x r.

Components (docs/model.md)
-------------------------------
- rotor: Prouty closed form with Glauert inflow (:mod:`.rotor`), forces by Eq. (1) with
  H's z part and the cos b1s factors kept, moment r_hub x F, dOmega/dt = -Q_M / J;
  options: flapping in the hub-wind frame, the TPP side force, Cheeseman-Bennett ground
  effect, the teeter stop with its hub moment (``ModelOptions``);
- fuselage: drag -1/2 rho |V| f (u_a, v_a, w_a) at the c.g.;
- horizontal stabiliser: two halves with the left and right elevon (optionally seeing
  the p y and r y velocities of their spanwise position), lift
  q_t S/2 a sin(alpha_e) cos(alpha_e) (a alpha_e to first order, bounded past stall),
  alpha_e = alpha_t + i_HS - tau_e delta_e, drag c_d0 + C_flat sin^2(alpha_e);
- fins: side force q_v S a sin(alpha_f) cos(alpha_f), alpha_f = -beta_v - tau_r delta_r;
- propeller: T_prop along +x body at (x_p, 0, z_p);
- gravity; optional rigid-rotor gyroscopic moment -omega x (J Omega n_shaft).

A rotor turning slower than ``min_speed`` is stalled: it produces no force or torque
and its speed stays put, with ``diag[D.STALLED] = 1``, so a stopped rotor never divides
by zero.
"""

from __future__ import annotations

import math
from enum import IntEnum

import numba as nb
import numpy as np

from ..params.layout import P
from .atmosphere import isa_scalar
from .rotor import blade_flow_state, rotor_closed_form
from .stall import stall_correction

# Normal-force coefficient of a flat plate broadside on, for tail drag past stall.
_FLAT_PLATE_CD = 1.2
_EULER_COS_MIN = 1e-6


class D(IntEnum):
    """Index of each diagnostic that :func:`evaluate` writes."""

    RHO = 0
    AIRSPEED = 1
    ALPHA = 2
    BETA = 3
    MU = 4
    LAMBDA_S = 5
    CT_SIGMA = 6
    CH_SIGMA = 7
    CQ_SIGMA = 8
    A1S = 9
    B1S = 10
    NU = 11
    LAMBDA_TPP = 12
    THRUST = 13
    H_FORCE = 14
    TORQUE = 15
    STALLED = 16
    CONVERGED = 17
    ITERATIONS = 18
    MU_CLIPPED = 19
    FX = 20
    FY = 21
    FZ = 22
    MX = 23
    MY = 24
    MZ = 25
    CY_SIGMA = 26
    SIDE_FORCE = 27
    HEIGHT_RATIO = 28
    TEETER = 29
    AT_STOP = 30
    STALLED_FRACTION = 31
    REVERSE_FRACTION = 32
    ALPHA_MAX = 33
    HUB_MX = 34
    HUB_MY = 35
    FLAP_FRAME_ANGLE = 36
    STALL_CLAMPED = 37


N_DIAG = len(D)


@nb.njit(cache=True, error_model="numpy")
def _cross(
    ax: float, ay: float, az: float, bx: float, by: float, bz: float
) -> tuple[float, float, float]:
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@nb.njit(cache=True, error_model="numpy")
def dcm(phi: float, theta: float, psi: float) -> tuple[float, float, float, float, float,
                                                      float, float, float, float]:
    """Direction cosines body <- NED (3-2-1 Euler angles), row by row: c11 .. c33."""
    sph, cph = math.sin(phi), math.cos(phi)
    sth, cth = math.sin(theta), math.cos(theta)
    sps, cps = math.sin(psi), math.cos(psi)
    return (cth * cps, cth * sps, -sth,
            sph * sth * cps - cph * sps, sph * sth * sps + cph * cps, sph * cth,
            cph * sth * cps + sph * sps, cph * sth * sps - sph * cps, cph * cth)


@nb.njit(cache=True, error_model="numpy")
def air_velocity(u: float, v: float, w: float, c11: float, c12: float, c13: float, c21: float,
                 c22: float, c23: float, c31: float, c32: float, c33: float,
                 wind: np.ndarray) -> tuple[float, float, float]:
    """Body-axis velocity relative to the air: (u, v, w) - C_bn wind_ned, m/s."""
    wn, we, wd = wind[0], wind[1], wind[2]
    return (u - (c11 * wn + c12 * we + c13 * wd),
            v - (c21 * wn + c22 * we + c23 * wd),
            w - (c31 * wn + c32 * we + c33 * wd))


@nb.njit(cache=True, error_model="numpy")
def flow_angles(ua: float, va: float, wa: float, vair: float) -> tuple[float, float]:
    """Angle of attack and sideslip (rad) of the air-relative velocity."""
    alpha = math.atan2(wa, ua)
    beta = math.asin(min(1.0, max(-1.0, va / vair))) if vair > 1e-9 else 0.0
    return alpha, beta


@nb.njit(cache=True, error_model="numpy")
def control_trig(u: np.ndarray, pv: np.ndarray) -> tuple[float, float, float, float, float,
                                                        float]:
    """Sine and cosine of the incidence each control surface adds: left and right
    stabiliser halves (incidence minus elevon), then the fin (rudder).

    They depend on the controls only, so an integrator that holds the controls over a
    step computes them once (:func:`rk4_work`).
    """
    al = pv[P.HS_INC] - pv[P.TAU_E] * u[1]
    ar = pv[P.HS_INC] - pv[P.TAU_E] * u[2]
    af = -pv[P.TAU_R] * u[0]
    return math.sin(al), math.cos(al), math.sin(ar), math.cos(ar), math.sin(af), math.cos(af)


@nb.njit(cache=True, error_model="numpy")
def _surface_xz(
    rho: float, ut: float, wt: float, area: float, slope: float, sd: float, cd_: float,
    cd0: float,
) -> tuple[float, float]:
    """Force (x, z body) of a lifting surface in the body x-z plane; ``sd``, ``cd_`` are
    the sine and cosine of the incidence its control adds (:func:`control_trig`)."""
    v2 = ut * ut + wt * wt
    if v2 < 1e-12:
        return 0.0, 0.0
    vv = math.sqrt(v2)
    # angle ae = atan2(wt, ut) + the control's incidence, by the angle-sum formulas (no atan2)
    s0, c0 = wt / vv, ut / vv
    sa = s0 * cd_ + c0 * sd
    ca = c0 * cd_ - s0 * sd
    cl = slope * sa * ca
    cd = cd0 + _FLAT_PLATE_CD * sa * sa
    qs = 0.5 * rho * v2 * area
    # lift normal to the local velocity, drag along the air's motion
    return qs * (cl * wt - cd * ut) / vv, qs * (-cl * ut - cd * wt) / vv


@nb.njit(cache=True, error_model="numpy")
def evaluate(
    x: np.ndarray,
    u: np.ndarray,
    wind: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    xdot: np.ndarray,
    diag: np.ndarray,
) -> None:
    """State derivatives of one aircraft (see :func:`evaluate_core`)."""
    evaluate_core(x, u, wind, pv, tab, xdot, diag, True, control_trig(u, pv))


@nb.njit(cache=True, error_model="numpy")
def evaluate_core(
    x: np.ndarray,
    u: np.ndarray,
    wind: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    xdot: np.ndarray,
    diag: np.ndarray,
    diagnostics: bool,
    trig: tuple[float, float, float, float, float, float],
) -> None:
    """State derivatives of one aircraft.

    Parameters
    ----------
    x : ndarray, shape (13,)
        State, SI (see :mod:`.spec`).
    u : ndarray, shape (7,)
        Controls, rad and N.
    wind : ndarray, shape (3,)
        Wind velocity in NED, m/s.
    pv : ndarray, shape (N_PARAMS,)
        Packed parameters (:func:`alsr_gym.params.pack`).
    tab : ndarray
        The blade-stall table (:func:`.stall.table_for`), read only
        with the ``rotor_stall`` option.
    xdot : ndarray, shape (13,)
        Output: dx/dt.
    diag : ndarray, shape (N_DIAG,)
        Output: diagnostics indexed by :class:`D`.
    diagnostics : bool
        Write ``diag`` (skipped inside RK4, whose stages read only ``xdot``).
    trig : tuple of 6 floats
        :func:`control_trig` of ``u``.
    """
    ub, vb, wb = x[0], x[1], x[2]
    p, q, r = x[3], x[4], x[5]
    ze = x[8]
    phi, th, psi = x[9], x[10], x[11]
    om = x[12]
    t_prop, th0, a1c, b1c = u[3], u[4], u[5], u[6]

    sph, cph = math.sin(phi), math.cos(phi)
    sth, cth = math.sin(th), math.cos(th)
    c11, c12, c13, c21, c22, c23, c31, c32, c33 = dcm(phi, th, psi)
    ua, va, wa = air_velocity(ub, vb, wb, c11, c12, c13, c21, c22, c23, c31, c32, c33, wind)

    if pv[P.ISA_VARYING] > 0.5:
        rho = isa_scalar(pv[P.FIELD_ELEVATION] - ze)[2]
    else:
        rho = pv[P.RHO_FIELD]

    vair2 = ua * ua + va * va + wa * wa
    vair = math.sqrt(vair2)

    # fuselage drag at the c.g.
    kf = -0.5 * rho * vair * pv[P.DRAG_AREA]
    fx, fy, fz = kf * ua, kf * va, kf * wa
    mx, my, mz = 0.0, 0.0, 0.0

    # horizontal stabiliser, two halves, each with its elevon (+ TE up = nose up)
    xh, zh = pv[P.HS_X], pv[P.HS_Z]
    ye = pv[P.ELEVON_ARM]
    # each half at (x_h, +-y_e, z_h) sees (u, v, w) + omega x r; the p y and r y parts
    # (tail roll damping, differential drag) only with the tail_rate_velocity option
    yrate = pv[P.TAIL_RATES]
    for side in range(2):
        yy = -ye if side == 0 else ye
        ut = ua + q * zh - yrate * r * yy
        wt = wa - q * xh + yrate * p * yy
        sfx, sfz = _surface_xz(
            rho, ut, wt, 0.5 * pv[P.HS_AREA], pv[P.HS_SLOPE], trig[2 * side],
            trig[2 * side + 1], pv[P.HS_CD0],
        )
        fx += sfx
        fz += sfz
        cx, cy, cz = _cross(xh, yy, zh, sfx, 0.0, sfz)
        mx += cx
        my += cy
        mz += cz

    # vertical fins with rudder (+ nose right): the x-z surface routine on (x, -y)
    xv, zv = pv[P.VS_X], pv[P.VS_Z]
    ut = ua + q * zv
    vt = va + r * xv - p * zv
    sfx, sfy_neg = _surface_xz(
        rho, ut, -vt, pv[P.VS_AREA], pv[P.VS_SLOPE], trig[4], trig[5], 0.0
    )
    sfy = -sfy_neg
    fx += sfx
    fy += sfy
    cx, cy, cz = _cross(xv, 0.0, zv, sfx, sfy, 0.0)
    mx += cx
    my += cy
    mz += cz

    # propeller thrust along +x body, offset thrust line
    fx += t_prop
    cx, cy, cz = _cross(pv[P.PROP_X], 0.0, pv[P.PROP_Z], t_prop, 0.0, 0.0)
    mx += cx
    my += cy
    mz += cz

    # rotor
    rr = pv[P.R]
    hx, hz = pv[P.HUB_X], pv[P.HUB_Z]
    i_m = pv[P.I_M]
    uh = ua + q * hz
    vh = va + r * hx - p * hz
    wh = wa - q * hx
    ci, si = pv[P.COS_I_M], pv[P.SIN_I_M]
    u_s = uh * ci - wh * si
    w_s = uh * si + wh * ci
    v_s = vh
    u_plane = math.sqrt(u_s * u_s + v_s * v_s)
    # hub sideslip beta_h = atan2(v_s, u_s), kept as its cosine and sine
    if u_plane > 1e-9:
        cbh, sbh = u_s / u_plane, v_s / u_plane
    else:
        cbh, sbh = 1.0, 0.0
    omdot = 0.0
    if diagnostics:
        for k in range(N_DIAG):
            diag[k] = 0.0
    if om >= pv[P.OMEGA_MIN]:
        tip = om * rr
        mu = u_plane / tip
        lam_s = w_s / tip
        mu_c = min(mu, pv[P.MU_MAX])
        a_disk = pv[P.A_DISK]
        sigma = pv[P.SIGMA]
        ct_fixed = np.nan
        if pv[P.INFLOW_PAPER] > 0.5:
            # paper: hover-value inflow from the weight, v_h^2 = W / (2 rho A)
            ct_fixed = pv[P.MASS] * pv[P.GRAVITY] / (rho * a_disk * tip * tip)
        # the flapping is solved in the hub-wind frame (x along the in-plane wind, so a
        # sideslip blows the disc back away from it: rotor dihedral; rates resolved in
        # shaft axes) or, as the paper's Eq. (1) does, with body rates in body-aligned
        # axes; cyclic and rates rotate by the hub sideslip beta_h
        if pv[P.FLAP_HUB_WIND] > 0.5:
            cw, sw = cbh, sbh
            p_s = p * ci - r * si
        else:
            cw, sw = 1.0, 0.0
            p_s = p
        q_s = q
        a1w = a1c * cw - b1c * sw
        b1w = a1c * sw + b1c * cw
        pw = p_s * cw + q_s * sw
        qw = -p_s * sw + q_s * cw
        # hub height over R above the ground plane z_e = 0 (ground effect)
        hgt = math.inf
        if pv[P.GROUND_EFFECT] > 0.5:
            hgt = -(ze + c13 * hx + c33 * hz) / rr
        ct_s, ch_s, cq_s, cy_s, a1f, b1f, nu, lam, iters, conv = rotor_closed_form(
            mu_c,
            lam_s,
            th0,
            a1w,
            b1w,
            pw / om,
            qw / om,
            ct_fixed,
            pv[P.LIFT_SLOPE],
            sigma,
            pv[P.LOCK],
            pv[P.CD0],
            pv[P.CD2],
            pv[P.DIRECTION],
            pv[P.A1S_DERIVED] > 0.5,
            pv[P.B1S_FACTOR],
            np.nan,
            pv[P.CD_ON_COLLECTIVE] > 0.5,
            pv[P.KAPPA_I],
            hgt,
        )
        if pv[P.ROTOR_STALL] > 0.5:
            # blade stall, post-stall and reverse flow: the blade-element solution's
            # difference from the attached-flow one at (mu, lambda_s - mu B1, theta_0),
            # tabulated (:mod:`.stall`); the lateral terms mirror with the direction
            dct, dch, dcq, dcy, da1, db1, dnu, dlam, clamp = stall_correction(
                tab, mu_c, lam_s - mu_c * b1w, th0
            )
            dirn = pv[P.DIRECTION]
            ct_s += dct
            ch_s += dch
            cq_s += dcq
            cy_s += dirn * dcy
            a1f += da1
            b1f += dirn * db1
            nu += dnu
            lam += dlam
            if diagnostics:
                diag[D.STALL_CLAMPED] = 1.0 if clamp else 0.0
        # disc tilt back in shaft axes
        a1s = a1f * cw + b1f * sw
        b1s = -a1f * sw + b1f * cw
        qdyn = rho * a_disk * tip * tip
        thrust = ct_s * sigma * qdyn
        hforce = ch_s * sigma * qdyn
        yforce = cy_s * sigma * qdyn * pv[P.SIDE_FORCE]
        torque = cq_s * sigma * qdyn * rr  # rho A_blades (Omega R)^2 R
        # teetering hub: the disc tilt relative to the shaft is limited by the flapping
        # stop; beyond it the blades ride on the stop and the hub carries the aerodynamic
        # moment that would have tilted the disc further. A disc held off its equilibrium
        # by d sees a cyclic pitch of d and a 1/rev flap moment of (N/2) I_beta Omega^2
        # gamma/8 per rad, 90 deg ahead of the tilt it drives (the precession of a disc
        # of angular momentum along -z for direction +1): an aft excess gives a left
        # rolling moment, a right excess a nose-up one. On the stop the q/Omega and
        # p/Omega terms of the flapping then give exactly the rigid rotor's gyroscopic
        # moment N I_beta Omega q and hub damping -(N/2) gamma/8 I_beta Omega p.
        teeter = math.sqrt(a1s * a1s + b1s * b1s)
        hub_mx, hub_my = 0.0, 0.0
        stop = pv[P.TEETER_STOP]
        if pv[P.FLAP_STOP] > 0.5 and teeter > stop:
            k_hub = pv[P.DIRECTION] * pv[P.FLAP_STOP_GAIN] * rho * om * om
            excess = (teeter - stop) / teeter
            hub_mx = -k_hub * a1s * excess
            hub_my = k_hub * b1s * excess
            a1s -= a1s * excess
            b1s -= b1s * excess
            if diagnostics:
                diag[D.AT_STOP] = 1.0
        dd = a1s + i_m
        sd, cd = math.sin(dd), math.cos(dd)
        sb, cb = math.sin(b1s), math.cos(b1s)
        # rotor force in body axes, paper Eq. (1) with H's z part and cos b1s kept; the
        # side force along the TPP's y axis of the hub-wind frame
        rfx = -thrust * sd * cb - hforce * cd * cbh - yforce * cd * sbh
        rfy = thrust * sb - hforce * sbh + yforce * cbh
        rfz = -thrust * cd * cb + hforce * sd * cbh + yforce * sd * sbh
        fx += rfx
        fy += rfy
        fz += rfz
        cx, cy, cz = _cross(hx, 0.0, hz, rfx, rfy, rfz)
        # hub moment from the stop, shaft axes -> body axes
        mx += cx + hub_mx * ci
        my += cy + hub_my
        mz += cz - hub_mx * si
        # frictionless shaft: the torque only decelerates the rotor
        omdot = -torque / pv[P.J_ROTOR]
        if pv[P.GYRO] > 0.5:
            hmag = pv[P.DIRECTION] * pv[P.J_ROTOR] * om
            gx, gy, gz = _cross(p, q, r, -si * hmag, 0.0, -ci * hmag)
            mx -= gx
            my -= gy
            mz -= gz
        if diagnostics:
            diag[D.MU_CLIPPED] = 1.0 if mu > pv[P.MU_MAX] else 0.0
            diag[D.MU] = mu
            diag[D.LAMBDA_S] = lam_s
            diag[D.CT_SIGMA] = ct_s
            diag[D.CH_SIGMA] = ch_s
            diag[D.CQ_SIGMA] = cq_s
            diag[D.CY_SIGMA] = cy_s
            diag[D.A1S] = a1s
            diag[D.B1S] = b1s
            diag[D.NU] = nu
            diag[D.LAMBDA_TPP] = lam
            diag[D.THRUST] = thrust
            diag[D.H_FORCE] = hforce
            diag[D.SIDE_FORCE] = yforce
            diag[D.TORQUE] = torque
            diag[D.HEIGHT_RATIO] = hgt
            diag[D.TEETER] = teeter
            diag[D.HUB_MX] = hub_mx
            diag[D.HUB_MY] = hub_my
            diag[D.CONVERGED] = 1.0 if conv else 0.0
            diag[D.ITERATIONS] = iters
            # the angle from shaft axes to the frame the flapping was solved in (beta_h
            # for the hub-wind frame, 0 otherwise), so the closed form can be re-run outside
            diag[D.FLAP_FRAME_ANGLE] = math.atan2(sw, cw)
            # validity of the attached-flow closed form: stalled and reverse-flow disc
            # fractions and the largest blade angle of attack, in the frame it was solved
            g = pv[P.B1S_FACTOR] * nu
            th1c = pv[P.DIRECTION] * (a1w - b1f)
            th1s = b1w + a1f
            sf, rf, am = blade_flow_state(mu_c, lam, g, th0, th1c, th1s, pv[P.ALPHA_STALL])
            diag[D.STALLED_FRACTION] = sf
            diag[D.REVERSE_FRACTION] = rf
            diag[D.ALPHA_MAX] = am
    elif diagnostics:
        diag[D.STALLED] = 1.0
        diag[D.CONVERGED] = 1.0
        diag[D.STALLED_FRACTION] = 1.0

    # gravity
    m = pv[P.MASS]
    g = pv[P.GRAVITY]
    fx += -m * g * sth
    fy += m * g * sph * cth
    fz += m * g * cph * cth

    # rigid body, Etkin & Reid, with I_xz
    ixx, iyy, izz, ixz = pv[P.IXX], pv[P.IYY], pv[P.IZZ], pv[P.IXZ]
    xdot[0] = r * vb - q * wb + fx / m
    xdot[1] = p * wb - r * ub + fy / m
    xdot[2] = q * ub - p * vb + fz / m
    hwx = ixx * p - ixz * r
    hwy = iyy * q
    hwz = izz * r - ixz * p
    gx, gy, gz = _cross(p, q, r, hwx, hwy, hwz)
    lr, mr, nr = mx - gx, my - gy, mz - gz
    gam = ixx * izz - ixz * ixz
    xdot[3] = (izz * lr + ixz * nr) / gam
    xdot[4] = mr / iyy
    xdot[5] = (ixz * lr + ixx * nr) / gam
    # navigation: NED velocity = C_bn^T (u, v, w)
    xdot[6] = c11 * ub + c21 * vb + c31 * wb
    xdot[7] = c12 * ub + c22 * vb + c32 * wb
    xdot[8] = c13 * ub + c23 * vb + c33 * wb
    # Euler-angle kinematics (singular at theta = +-90 deg: cos theta is floored)
    cth_s = cth
    if abs(cth_s) < _EULER_COS_MIN:
        cth_s = _EULER_COS_MIN if cth_s >= 0.0 else -_EULER_COS_MIN
    qsr = q * sph + r * cph
    xdot[9] = p + qsr * sth / cth_s
    xdot[10] = q * cph - r * sph
    xdot[11] = qsr / cth_s
    xdot[12] = omdot

    if diagnostics:
        diag[D.RHO] = rho
        diag[D.AIRSPEED] = vair
        diag[D.ALPHA], diag[D.BETA] = flow_angles(ua, va, wa, vair)
        diag[D.FX] = fx
        diag[D.FY] = fy
        diag[D.FZ] = fz
        diag[D.MX] = mx
        diag[D.MY] = my
        diag[D.MZ] = mz


VALIDITY = (D.MU, D.CT_SIGMA, D.STALLED_FRACTION, D.REVERSE_FRACTION, D.ALPHA_MAX)
"""The diagnostics that say where the attached-flow rotor is valid, in ``validity_one`` order."""
_VALIDITY_IDX = np.array([int(d) for d in VALIDITY], dtype=np.int64)


@nb.njit(cache=True, error_model="numpy")
def validity_one(
    x: np.ndarray, u: np.ndarray, wind: np.ndarray, pv: np.ndarray, tab: np.ndarray,
    work: np.ndarray, out: np.ndarray,
) -> None:
    """The :data:`VALIDITY` diagnostics of one aircraft into ``out`` (5,).

    ``work`` is scratch of at least 13 + N_DIAG floats.
    """
    xdot = work[:13]
    diag = work[13 : 13 + N_DIAG]
    evaluate_core(x, u, wind, pv, tab, xdot, diag, True, control_trig(u, pv))
    for k in range(_VALIDITY_IDX.size):
        out[k] = diag[_VALIDITY_IDX[k]]


@nb.njit(cache=True, error_model="numpy")
def outputs_one(
    x: np.ndarray, u: np.ndarray, wind: np.ndarray, pv: np.ndarray, y: np.ndarray
) -> None:
    """Output vector y (13,) of one aircraft (paper order, see :mod:`.spec`).

    Only the air data need the wind; nothing else of the model is evaluated.
    """
    c11, c12, c13, c21, c22, c23, c31, c32, c33 = dcm(x[9], x[10], x[11])
    ua, va, wa = air_velocity(x[0], x[1], x[2], c11, c12, c13, c21, c22, c23, c31, c32, c33,
                              wind)
    vair = math.sqrt(ua * ua + va * va + wa * wa)
    y[0] = vair
    y[1], y[2] = flow_angles(ua, va, wa, vair)
    y[3] = x[3]
    y[4] = x[4]
    y[5] = x[5]
    y[6] = x[11]
    y[7] = x[10]
    y[8] = x[9]
    y[9] = x[6]
    y[10] = x[7]
    y[11] = -x[8]
    y[12] = x[12]


@nb.njit(cache=True, error_model="numpy")
def outputs_batch(
    x: np.ndarray, u: np.ndarray, wind: np.ndarray, pv: np.ndarray, y: np.ndarray
) -> None:
    """Batch loop of :func:`outputs_one`: x (N, 13), u (N, 7), wind (N, 3) -> y (N, 13)."""
    for i in range(x.shape[0]):
        outputs_one(x[i], u[i], wind[i], pv, y[i])


@nb.njit(cache=True, error_model="numpy")
def derivatives_batch(
    x: np.ndarray,
    u: np.ndarray,
    wind: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    xdot: np.ndarray,
    diag: np.ndarray,
) -> None:
    """Serial batch loop: x (N, 13), u (N, 7), wind (N, 3) -> xdot (N, 13), diag (N, N_DIAG)."""
    for i in range(x.shape[0]):
        evaluate(x[i], u[i], wind[i], pv, tab, xdot[i], diag[i])


@nb.njit(cache=True, parallel=True, error_model="numpy")
def derivatives_batch_parallel(
    x: np.ndarray,
    u: np.ndarray,
    wind: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    xdot: np.ndarray,
    diag: np.ndarray,
) -> None:
    """Threaded batch loop over the same kernel (for large N)."""
    for i in nb.prange(x.shape[0]):
        evaluate(x[i], u[i], wind[i], pv, tab, xdot[i], diag[i])


@nb.njit(cache=True, error_model="numpy")
def xdot_batch(
    x: np.ndarray, u: np.ndarray, wind: np.ndarray, pv: np.ndarray, tab: np.ndarray,
    xdot: np.ndarray,
) -> None:
    """Serial batch of the state derivatives alone: :func:`derivatives_batch` without the
    diagnostics (whose validity scan of the disc costs about seven times the rest)."""
    unused = np.empty(N_DIAG)
    for i in range(x.shape[0]):
        evaluate_core(x[i], u[i], wind[i], pv, tab, xdot[i], unused, False,
                      control_trig(u[i], pv))


@nb.njit(cache=True, parallel=True, error_model="numpy")
def xdot_batch_parallel(
    x: np.ndarray, u: np.ndarray, wind: np.ndarray, pv: np.ndarray, tab: np.ndarray,
    xdot: np.ndarray,
) -> None:
    """Threaded :func:`xdot_batch`."""
    unused = np.empty(N_DIAG)  # never written: the diagnostics are off
    for i in nb.prange(x.shape[0]):
        evaluate_core(x[i], u[i], wind[i], pv, tab, xdot[i], unused, False,
                      control_trig(u[i], pv))


@nb.njit(cache=True, error_model="numpy")
def rk4_work(
    x: np.ndarray,
    u: np.ndarray,
    wind: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    dt: float,
    substeps: int,
    out: np.ndarray,
    work: np.ndarray,
) -> None:
    """:func:`rk4_one` with caller-provided scratch ``work`` (>= 65 + N_DIAG floats)."""
    h = dt / substeps
    k1 = work[0:13]
    k2 = work[13:26]
    k3 = work[26:39]
    k4 = work[39:52]
    tmp = work[52:65]
    dg = work[65 : 65 + N_DIAG]
    for j in range(13):
        out[j] = x[j]
    trig = control_trig(u, pv)
    for _ in range(substeps):
        evaluate_core(out, u, wind, pv, tab, k1, dg, False, trig)
        for j in range(13):
            tmp[j] = out[j] + 0.5 * h * k1[j]
        evaluate_core(tmp, u, wind, pv, tab, k2, dg, False, trig)
        for j in range(13):
            tmp[j] = out[j] + 0.5 * h * k2[j]
        evaluate_core(tmp, u, wind, pv, tab, k3, dg, False, trig)
        for j in range(13):
            tmp[j] = out[j] + h * k3[j]
        evaluate_core(tmp, u, wind, pv, tab, k4, dg, False, trig)
        for j in range(13):
            out[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])


RK4_WORK = 65 + N_DIAG


@nb.njit(cache=True, error_model="numpy")
def rk4_one(
    x: np.ndarray,
    u: np.ndarray,
    wind: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    dt: float,
    substeps: int,
    out: np.ndarray,
) -> None:
    """Advance one aircraft by ``dt`` seconds with ``substeps`` classical RK4 steps.

    Controls and wind are held over the step.
    """
    rk4_work(x, u, wind, pv, tab, dt, substeps, out, np.empty(RK4_WORK))


@nb.njit(cache=True, error_model="numpy")
def rk4_batch(
    x: np.ndarray,
    u: np.ndarray,
    wind: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    dt: float,
    substeps: int,
    out: np.ndarray,
) -> None:
    """Serial batch of :func:`rk4_one`."""
    for i in range(x.shape[0]):
        rk4_one(x[i], u[i], wind[i], pv, tab, dt, substeps, out[i])


@nb.njit(cache=True, parallel=True, error_model="numpy")
def rk4_batch_parallel(
    x: np.ndarray,
    u: np.ndarray,
    wind: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    dt: float,
    substeps: int,
    out: np.ndarray,
) -> None:
    """Threaded batch of :func:`rk4_one`."""
    for i in nb.prange(x.shape[0]):
        rk4_one(x[i], u[i], wind[i], pv, tab, dt, substeps, out[i])
