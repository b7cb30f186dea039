"""The compiled, batched env core: one step of N aircraft with actuators, wind, sensors
and the task's reward and termination.

The single env and the vector envs all call :func:`step_batch` (the single env with
N = 1), so they agree episode for episode by construction. Per-env data lives in a few
float arrays whose columns are named by the IntEnums below.

Randomness inside an episode (turbulence, sensor noise) comes from a counter-based
generator (SplitMix64 of the episode key and the step and channel) so it is identical
whether an env runs alone or in a batch, and parallel-safe; each episode's key, and every
other draw (initial state, biases, gusts, parameter randomisation), is drawn at reset from
the env's seeded ``np.random.Generator``.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..dynamics.kernel import RK4_WORK, flow_angles, rk4_work
from . import sensors
from .flight import air as _air
from .flight import b2n as _b2n
from .flight import gauss_pair, ned_velocity  # noqa: F401  (re-exported)
from .flight import set_dcm as _set_dcm
from .flight import wrap as _wrap
from .layout import (
    GOOD_ENDINGS,
    MAX_TERMS,
    N_FEATURES,
    REASON_TEXT,  # noqa: F401  (re-exported)
    Cfg,
    Channels,
    E,
    M,
    Reason,
)
from .tasks import registry
from .tasks.registry import Task  # noqa: F401  (re-exported)

N_OBS_Y = 13
N_OBS = N_OBS_Y + 7 + N_FEATURES
N_TERMS = MAX_TERMS
OBS_CLIP = 10.0
# per-thread scratch (a row per thread: temporaries only, so it stays in cache)
SCRATCH_DCM = 23  # direction cosines of the current state
SCRATCH_OBS = 32
SCRATCH = SCRATCH_OBS + RK4_WORK
SCRATCH_ROWS: int = nb.config.NUMBA_NUM_THREADS  # type: ignore[attr-defined]
"""Rows of the scratch array: one per thread the threaded step can run on."""
_GOOD_A, _GOOD_B = int(GOOD_ENDINGS[0]), int(GOOD_ENDINGS[1])
# wheels below the c.g.: ground contact for the tasks that do not judge it themselves
WHEEL_HEIGHT = 0.6


# observation scaling (center, half-range) of y, from the declared sensors
_Y_CENTER = np.array(sensors.OUTPUT_CENTER)
_Y_SCALE = np.array(sensors.OUTPUT_SCALE)
# the measured vector the task features read: y (13), sink rate, ground speed, then the
# radar altimeter's slant range
RADAR_Y = sensors.RADAR_INDEX
N_Y = sensors.RADAR_INDEX + 1
_RADAR_MAX = sensors.RADAR.max_range
_RADAR_COS_TILT = math.cos(sensors.RADAR.max_tilt)
_RADAR_NOISE_FLOOR = sensors.RADAR.noise_floor
_RADAR_NOISE_FRACTION = sensors.RADAR.noise_fraction
_RADAR_BIAS = sensors.RADAR.bias_std
# the radar's per-episode bias comes from the episode's stream at a step no episode reaches
_RADAR_BIAS_STEP = 1 << 40


@nb.njit(cache=True, error_model="numpy")
def _turbulence_step(ep: np.ndarray, mem: np.ndarray, key: np.uint64, step: int) -> None:
    o = E.DRYDEN
    t = M.TURB
    if ep[o] == 0.0 and ep[o + 1] == 0.0:
        return
    g0, g1 = gauss_pair(key, step, Channels.TURBULENCE)
    g2, g3 = gauss_pair(key, step, Channels.TURBULENCE + 1)
    g4, _ = gauss_pair(key, step, Channels.TURBULENCE + 2)
    mem[t] = ep[o] * mem[t] + ep[o + 1] * g0
    for k, j, e1, e2 in ((o + 3, t + 1, g1, g2), (o + 12, t + 3, g3, g4)):
        x1, x2 = mem[j], mem[j + 1]
        mem[j] = ep[k] * x1 + ep[k + 1] * x2 + ep[k + 4] * e1
        mem[j + 1] = ep[k + 2] * x1 + ep[k + 3] * x2 + ep[k + 5] * e1 + ep[k + 6] * e2


@nb.njit(cache=True, error_model="numpy")
def _wind(x: np.ndarray, ep: np.ndarray, mem: np.ndarray, out: np.ndarray, cbn: np.ndarray
          ) -> None:
    """NED wind: steady + 1-cosine gust + Dryden (body axes rotated to NED)."""
    out[0], out[1], out[2] = ep[E.WIND_N], ep[E.WIND_E], ep[E.WIND_D]
    tau = ep[E.GUST_TAU]
    if tau > 0.0:
        s = mem[M.TIME] - ep[E.GUST_T0]
        if 0.0 <= s <= 2.0 * tau:
            f = 0.5 * (1.0 - math.cos(math.pi * s / tau))
            out[0] += f * ep[E.GUST_N]
            out[1] += f * ep[E.GUST_E]
            out[2] += f * ep[E.GUST_D]
    o, t = E.DRYDEN, M.TURB
    ug = ep[o + 2] * mem[t]
    vg = ep[o + 10] * mem[t + 1] + ep[o + 11] * mem[t + 2]
    wg = ep[o + 19] * mem[t + 3] + ep[o + 20] * mem[t + 4]
    if ug != 0.0 or vg != 0.0 or wg != 0.0:
        vn, ve, vd = _b2n(cbn, ug, vg, wg)
        out[0] += vn
        out[1] += ve
        out[2] += vd


# A state beyond these is the integrator blowing up, not flight: the envelope ends an
# episode at 100 m/s airspeed and 1.5 x the nominal rotor speed, and one control step
# cannot carry a flying aircraft from there to 500 m/s, 50 rad/s body rates, 5 x the
# nominal rotor speed or a rotor turning backwards.
DIVERGED_SPEED = 500.0
DIVERGED_RATE = 50.0
DIVERGED_OMEGA = 5.0


@nb.njit(cache=True, error_model="numpy")
def _unphysical(x: np.ndarray, omega_nom: float) -> bool:
    v2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2]
    return (
        v2 > DIVERGED_SPEED * DIVERGED_SPEED
        or abs(x[3]) > DIVERGED_RATE
        or abs(x[4]) > DIVERGED_RATE
        or abs(x[5]) > DIVERGED_RATE
        or x[12] < 0.0
        or x[12] > DIVERGED_OMEGA * omega_nom
    )


@nb.njit(cache=True, error_model="numpy")
def _envelope(x: np.ndarray, vair: float, alpha: float, omega_nom: float) -> int:
    if x[12] < 0.5 * omega_nom:
        return Reason.ROTOR_SPEED_LOSS
    if x[12] > 1.5 * omega_nom:
        return Reason.ROTOR_OVERSPEED
    if (
        vair < 8.0
        or vair > 100.0
        or abs(x[10]) > 1.3
        or abs(alpha) > 1.2
        or -x[8] > 3000.0
        or abs(x[6]) > 8000.0
        or abs(x[7]) > 8000.0
    ):
        return Reason.ENVELOPE_EXIT
    return Reason.NONE


@nb.njit(cache=True, error_model="numpy")
def _step_one(
    i: int,
    action: np.ndarray,
    x: np.ndarray,
    act: np.ndarray,
    ep: np.ndarray,
    mem: np.ndarray,
    keys: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    cfg: np.ndarray,
    obs: np.ndarray,
    reward: np.ndarray,
    terms: np.ndarray,
    terminated: np.ndarray,
    reason: np.ndarray,
    success: np.ndarray,
    work: np.ndarray,
) -> None:
    dt = cfg[Cfg.DT]
    nsub = int(cfg[Cfg.SUBSTEPS])
    delta = cfg[Cfg.DELTA_MODE] > 0.5
    key = keys[i]
    step = int(mem[i, M.STEP])
    # 1. action -> commands -> actuators
    du2 = 0.0
    u = work[0:7]
    wind = work[7:10]
    xn = work[10:23]
    cbn = work[SCRATCH_DCM : SCRATCH_DCM + 9]
    _set_dcm(x[i], cbn)
    for j in range(7):
        a = min(max(action[i, j], -1.0), 1.0) if cfg[Cfg.MASK + j] > 0.5 else 0.0
        if delta:
            cmd = ep[i, E.U_TRIM + j] + a * cfg[Cfg.ACT_SCALE + j]
        else:
            cmd = (
                cfg[Cfg.ACT_CENTER + j] + a * cfg[Cfg.ACT_SCALE + j]
                if cfg[Cfg.MASK + j] > 0.5
                else ep[i, E.U_TRIM + j]
            )
        lo, hi = cfg[Cfg.ACT_LO + j], cfg[Cfg.ACT_HI + j]
        cmd = min(max(cmd, lo), hi)
        old = act[i, j]
        if cfg[Cfg.ACTUATORS] > 0.5:
            # exact first-order lag over the step (cfg holds 1 - exp(-dt / tau))
            new = old + cfg[Cfg.TAU + j] * (cmd - old)
            lim = cfg[Cfg.RATE + j] * dt
            new = min(max(new, old - lim), old + lim)
        else:
            new = cmd
        new = min(max(new, lo), hi)
        act[i, j] = new
        u[j] = new
        dn = (new - old) / cfg[Cfg.ACT_SCALE + j]
        du2 += dn * dn
    mem[i, M.EFFORT] += du2
    # 2. wind over the step, then 3. integrate
    _turbulence_step(ep[i], mem[i], key, step)
    _wind(x[i], ep[i], mem[i], wind, cbn)
    rk4_work(x[i], u, wind, pv[i], tab, dt, nsub, xn, work[SCRATCH_OBS:])
    mem[i, M.TIME] += dt
    mem[i, M.STEP] = step + 1
    finite = True
    for j in range(13):
        if not math.isfinite(xn[j]):
            finite = False
    why: int = Reason.NONE
    ok = False
    if not finite:
        why = Reason.DIVERGED
        for k in range(N_TERMS):
            terms[i, k] = 0.0
    else:
        x[i, :] = xn
        # air-relative speed and angle of attack after the step (wind held)
        _set_dcm(xn, cbn)
        ua, _, wa, vair = _air(xn, cbn, wind)
        alpha = math.atan2(wa, ua)
        for k in range(N_TERMS):
            terms[i, k] = 0.0
        why, ok = registry.step_terms(
            int(cfg[Cfg.TASK]), x[i], du2, vair, ep[i], mem[i], cfg, terms[i], cbn
        )
        h = -x[i, 8]
        mem[i, M.MIN_OMEGA] = min(mem[i, M.MIN_OMEGA], x[i, 12])
        mem[i, M.MAX_ALT_LOSS] = max(mem[i, M.MAX_ALT_LOSS], ep[i, E.H0] - h)
        if why == Reason.NONE:
            if h <= WHEEL_HEIGHT and cfg[Cfg.GROUND_HANDLED] < 0.5:
                why = Reason.GROUND_STRIKE
            else:
                why = _envelope(x[i], vair, alpha, cfg[Cfg.OMEGA_NOM])
        if _unphysical(xn, cfg[Cfg.OMEGA_NOM]):
            # finite but blown up: its own reason, never a touchdown or a recovery
            why = Reason.DIVERGED
            ok = False
    crash = why != Reason.NONE and why != _GOOD_A and why != _GOOD_B
    if crash:
        # -1, plus what the task grades a crash (ForcedLanding: a ground crash by its sink)
        k = int(cfg[Cfg.TERMINAL_TERM])
        terms[i, k] = -1.0 + min(terms[i, k], 0.0)
    if ok:
        mem[i, M.SUCCESS] = 1.0
    r = 0.0
    for k in range(N_TERMS):
        r += cfg[Cfg.W + k] * terms[i, k]
    reward[i] = r
    terminated[i] = why != Reason.NONE
    reason[i] = why
    success[i] = mem[i, M.SUCCESS] > 0.5
    observe(i, x, act, ep, mem, keys, cfg, obs, cbn, work[SCRATCH_OBS:])


@nb.njit(cache=True, error_model="numpy")
def observe(
    i: int,
    x: np.ndarray,
    act: np.ndarray,
    ep: np.ndarray,
    mem: np.ndarray,
    keys: np.ndarray,
    cfg: np.ndarray,
    obs: np.ndarray,
    cbn: np.ndarray,
    work: np.ndarray,
) -> None:
    """Scaled, noisy observation of env i (see the env docstring for the layout).

    ``cbn`` holds the direction cosines of env i's attitude (:func:`_set_dcm`).
    """
    xi = x[i]
    key = keys[i]
    step = int(mem[i, M.STEP])
    noise = cfg[Cfg.NOISE]
    # air data from the wind the aircraft flies in (steady + gust + turbulence)
    wind = work[0:3]
    _wind(xi, ep[i], mem[i], wind, cbn)
    ua, va, wa, vair = _air(xi, cbn, wind)
    y = work[3 : 3 + N_Y]
    y[0] = vair
    y[1], y[2] = flow_angles(ua, va, wa, vair)
    y[3], y[4], y[5] = xi[3], xi[4], xi[5]
    y[6] = _wrap(xi[11] - ep[i, E.X_REF + 11])
    y[7], y[8] = xi[10], xi[9]
    y[9], y[10], y[11], y[12] = xi[6], xi[7], -xi[8], xi[12]
    vn, ve, vd = _b2n(cbn, xi[0], xi[1], xi[2])
    y[13] = vd
    y[14] = math.sqrt(vn * vn + ve * ve)
    # radar altimeter: slant range to the flat ground along the body z axis, or no return
    # (the maximum range) beyond the range or outside the beam
    tilt = math.cos(xi[9]) * math.cos(xi[10])
    y[RADAR_Y] = _RADAR_MAX
    if tilt > _RADAR_COS_TILT and -xi[8] > 0.0:
        slant = -xi[8] / tilt
        if slant < _RADAR_MAX:
            y[RADAR_Y] = slant
            if noise > 0.0:
                gb, _ = gauss_pair(key, _RADAR_BIAS_STEP, Channels.RADAR)
                _, gs = gauss_pair(key, step, Channels.RADAR)
                y[RADAR_Y] += noise * (_RADAR_BIAS * gb + (
                    _RADAR_NOISE_FLOOR + _RADAR_NOISE_FRACTION * slant) * gs)
    if noise > 0.0:
        for j in range(0, N_OBS_Y + 2, 2):
            g0, g1 = gauss_pair(key, step, Channels.SENSORS + j)
            y[j] += noise * (ep[i, E.BIAS + j] + cfg[Cfg.NOISE_STD + j] * g0)
            if j + 1 < N_OBS_Y + 2:
                y[j + 1] += noise * (ep[i, E.BIAS + j + 1] + cfg[Cfg.NOISE_STD + j + 1] * g1)
    o = obs[i]
    for j in range(N_OBS_Y):
        o[j] = (y[j] - _Y_CENTER[j]) / _Y_SCALE[j]
    for j in range(7):
        o[N_OBS_Y + j] = (act[i, j] - cfg[Cfg.ACT_CENTER + j]) / cfg[Cfg.ACT_SCALE + j]
    f = N_OBS_Y + 7
    feat = work[3 + N_Y : 3 + N_Y + N_FEATURES]
    registry.features(int(cfg[Cfg.TASK]), y, ep[i], cfg, feat)
    for j in range(N_FEATURES):
        o[f + j] = feat[j] / cfg[Cfg.FEATURE_SCALE + j]
    for j in range(N_OBS):
        if not math.isfinite(o[j]):
            o[j] = 0.0
        o[j] = min(max(o[j], -OBS_CLIP), OBS_CLIP)


StepOut = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""What a vector env's step returns: (obs, reward, terminated, truncated, state, success)."""


@nb.njit(cache=True, error_model="numpy")
def _step_block(
    lo: int,
    hi: int,
    work: np.ndarray,
    action: np.ndarray,
    x: np.ndarray,
    act: np.ndarray,
    ep: np.ndarray,
    mem: np.ndarray,
    keys: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    cfg: np.ndarray,
    obs: np.ndarray,
    reward: np.ndarray,
    terms: np.ndarray,
    terminated: np.ndarray,
    reason: np.ndarray,
    success: np.ndarray,
    max_steps: int,
    out: StepOut | None,
) -> None:
    """Step envs lo..hi-1 with the scratch row ``work``. With ``out`` (fresh arrays),
    also write what a vector env returns, row by row while the row is in this thread's
    cache; ``max_steps`` < 0: no time limit. (``out=None`` compiles without that part.)"""
    for i in range(lo, hi):
        _step_one(i, action, x, act, ep, mem, keys, pv, tab, cfg, obs, reward, terms,
                  terminated, reason, success, work)
        if out is not None:
            o_obs, o_rew, o_term, o_trunc, o_x, o_succ = out
            o_obs[i, :] = obs[i, :]
            o_x[i, :] = x[i, :]
            o_rew[i] = reward[i]
            o_term[i] = terminated[i]
            o_trunc[i] = max_steps >= 0 and mem[i, M.STEP] >= max_steps and not terminated[i]
            o_succ[i] = success[i]


@nb.njit(cache=True, error_model="numpy")
def step_batch(
    action: np.ndarray,
    x: np.ndarray,
    act: np.ndarray,
    ep: np.ndarray,
    mem: np.ndarray,
    keys: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    cfg: np.ndarray,
    obs: np.ndarray,
    reward: np.ndarray,
    terms: np.ndarray,
    terminated: np.ndarray,
    reason: np.ndarray,
    success: np.ndarray,
    scratch: np.ndarray,
    max_steps: int = -1,
    out: StepOut | None = None,
) -> None:
    """Step every env (serial loop; scratch row 0). See :func:`_step_block` for
    ``max_steps`` and ``out``."""
    _step_block(0, x.shape[0], scratch[0], action, x, act, ep, mem, keys, pv, tab, cfg, obs,
                reward, terms, terminated, reason, success, max_steps, out)


@nb.njit(cache=True, parallel=True, error_model="numpy")
def step_batch_parallel(
    action: np.ndarray,
    x: np.ndarray,
    act: np.ndarray,
    ep: np.ndarray,
    mem: np.ndarray,
    keys: np.ndarray,
    pv: np.ndarray,
    tab: np.ndarray,
    cfg: np.ndarray,
    obs: np.ndarray,
    reward: np.ndarray,
    terms: np.ndarray,
    terminated: np.ndarray,
    reason: np.ndarray,
    success: np.ndarray,
    scratch: np.ndarray,
    max_steps: int = -1,
    out: StepOut | None = None,
) -> None:
    """:func:`step_batch` threaded: the envs in one contiguous block per scratch row,
    each block on one thread."""
    n, rows = x.shape[0], scratch.shape[0]
    for b in nb.prange(rows):
        _step_block(b * n // rows, (b + 1) * n // rows, scratch[b], action, x, act, ep, mem,
                    keys, pv, tab, cfg, obs, reward, terms, terminated, reason, success,
                    max_steps, out)


@nb.njit(cache=True, error_model="numpy")
def observe_batch(
    idx: np.ndarray,
    x: np.ndarray,
    act: np.ndarray,
    ep: np.ndarray,
    mem: np.ndarray,
    keys: np.ndarray,
    cfg: np.ndarray,
    obs: np.ndarray,
    scratch: np.ndarray,
) -> None:
    """Observations of the envs listed in ``idx`` (after a reset)."""
    for k in range(idx.shape[0]):
        i = idx[k]
        cbn = scratch[0, SCRATCH_DCM : SCRATCH_DCM + 9]
        _set_dcm(x[i], cbn)
        observe(i, x, act, ep, mem, keys, cfg, obs, cbn, scratch[0, SCRATCH_OBS:])
