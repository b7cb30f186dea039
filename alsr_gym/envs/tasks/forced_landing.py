"""ALSR/ForcedLanding: engine out, an autorotative descent to a touchdown at a mark.

The autogyro's signature emergency: the propeller has stopped (thrust held at zero), the
rotor keeps autorotating, and the pilot glides from a few hundred metres to a field within
gliding range, manages the energy (the glide can be steepened by flying slower: the
power-off glide path is 14-22 deg from 60 down to 30 m/s on ``alsr_av``) and flares to
touch down at the mark. Graded on sink rate, ground speed, distance from the mark and
attitude at touchdown.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numba as nb
import numpy as np

from ...analysis.trim import trim
from ...dynamics import ControlIdx as C
from ...dynamics import StateIdx as S
from ...params import AircraftParams
from ..flight import b2n
from ..layout import Cfg, E, M, Reason, terms
from ..sensors import RADAR_INDEX
from . import landing
from .common import Feature, TaskUnit, interpolate

_DEG = math.pi / 180.0
ID = 3
SPEED_RANGE = (40.0, 55.0)
ALTITUDE_RANGE = (250.0, 400.0)  # m at the engine failure
# start distance from the mark over the height: the power-off glide ratio of alsr_av is
# 2.5 (30 m/s) to 4.0 (60 m/s), so 2.6-3.4 is inside the gliding range with room to
# steepen or stretch the glide
RANGE_OVER_HEIGHT = (2.6, 3.4)
CROSS_TRACK = 50.0  # m, lateral offset of the start
ENERGY_SLOPE = 1.0 / 3.0  # height over distance of the energy-management reference path
# the path reaches the ground AIM_SHORT short of the mark, where the flare's float begins
# (the LQR's tuned guidance aims 115 m short)
AIM_SHORT = 100.0  # m
# the energy term measures the energy height, h + (V^2 - ENERGY_SPEED^2) / 2g, against
# that path: on the height alone, PPO followed the path in a dive (50 -> 60 m/s), crossed
# the mark 30-70 m up with 40-100 m of energy height in its speed and floated 170-300 m
# past it
ENERGY_SPEED = 40.0  # m/s, the approach speed the flare starts from
GRAVITY = 9.81  # m/s^2
ENERGY_SCALE = 50.0  # m off that path at which the energy term is -1
# the energy term's floor, reached 150 m off the path. Capped at -1 (50 m off), the term
# did not tell a glide 50 m high from one 150 m high: PPO glided straight at the mark,
# stretched the glide by slowing down and crossed it 100-190 m high (the LQR + EKF's
# S-turns cross it 0-100 m up, below the path)
ENERGY_CAP = 5.0
MAX_DISTANCE = 75.0  # m from the mark for success (an unpowered arrival)
TRIM_SPEED_HEIGHT = 300.0  # m, start of reset(options={"trim_speed": ...})

T = terms(("progress", "energy", "attitude", "rotor_band", "sink_rate", "terminal",
           "effort"))
# per 50 Hz step: the energy and attitude terms weigh 0.02 so that the turns and S-turns an
# approach needs (banks of 30-35 deg, 30 s of them) cost less than a crash; at 0.2 a
# successful landing scored -90 to -300 and a dive into the ground near the mark -40
WEIGHTS = (1.0, 0.02, 0.02, 0.3, 0.2, 100.0, 0.05)
# the sink-rate term's flare profile: below 30 m the sink may exceed the touchdown limit
# by h / FLARE_TAU (the sink at which the ground is FLARE_TAU seconds away); the attitude
# flare of the LQR baseline sinks 13 m/s at 20 m, 7.4 at 10 m and 2.7 at 3 m, inside it
FLARE_TAU = 1.5  # s
FLARE_HEIGHT = 30.0  # m
# a crash on the ground (hard landing, rotor or tail strike) costs the crash penalty and up
# to HARD_GRADE more, growing with the square root of the sink rate over the hard-landing
# limit (full at HARD_SPAN above it): a gradient toward the flare that the flat crash
# penalty does not give, steepest near the limit (graded linearly, a crash at 7 m/s cost
# 9 points more than one at 3.5 m/s, and PPO's flares stopped at 5.6-6.1 m/s)
HARD_GRADE = 0.5
HARD_SPAN = 20.0  # m/s

# running memory: Landing's touchdown and distance slots, then the attitude at contact
TD_SINK, TD_DIST, TD_GSPEED, PREV_DIST = (landing.TD_SINK, landing.TD_DIST, landing.TD_GSPEED,
                                          landing.PREV_DIST)
TD_PITCH = M.TASK + 4
TD_BANK = M.TASK + 5


@nb.njit(cache=True, error_model="numpy")
def step_terms(
    x: np.ndarray, du2: float, vair: float, ep: np.ndarray, mem: np.ndarray, cfg: np.ndarray,
    t: np.ndarray, cbn: np.ndarray,
) -> tuple[int, bool]:
    """Unweighted reward terms ``t`` and the task's own ending after a step."""
    deg = _DEG
    h = -x[8]
    vn, ve, vd = b2n(cbn, x[0], x[1], x[2])
    t[T.EFFORT] = -du2
    dx = ep[E.MARK_X] - x[6]
    dy = ep[E.MARK_Y] - x[7]
    dist = math.sqrt(dx * dx + dy * dy)
    t[T.PROGRESS] = (mem[PREV_DIST] - dist) / 10.0
    mem[PREV_DIST] = dist
    # energy: the energy height against the reference path (too high overshoots, too low
    # falls short), scaled by 50 m: quadratic within 50 m of the path, linear beyond it down
    # to -ENERGY_CAP
    energy_h = h + (vair * vair - ENERGY_SPEED * ENERGY_SPEED) / (2.0 * GRAVITY)
    eh = abs(energy_h - ENERGY_SLOPE * max(dist - AIM_SHORT, 0.0)) / ENERGY_SCALE
    t[T.ENERGY] = -min(eh * eh if eh < 1.0 else 2.0 * eh - 1.0, ENERGY_CAP)
    t[T.ATTITUDE] = -min(
        (x[9] / (20.0 * deg)) ** 2 + (x[3] ** 2 + x[4] ** 2 + x[5] ** 2) / (20.0 * deg) ** 2,
        1.0,
    )
    lo, hi = cfg[Cfg.OMEGA_LOW], cfg[Cfg.OMEGA_HIGH]
    t[T.ROTOR_BAND] = -min(max(0.0, lo - x[12], x[12] - hi) / 20.0, 1.0)
    # a steep final approach is normal power off; below 30 m only the sink above the
    # flare profile is penalised, linearly up to 20 m/s above it
    if h < FLARE_HEIGHT:
        allowed = landing.MAX_SINK + h / FLARE_TAU
        t[T.SINK_RATE] = -min(max(0.0, vd - allowed) / 20.0, 1.0)
    if h <= landing.WHEEL_HEIGHT:
        mem[TD_PITCH] = x[10]
        mem[TD_BANK] = x[9]
        reason, ok, score = landing.touchdown(x, vn, ve, vd, dist, mem, MAX_DISTANCE, TD_SINK,
                                              TD_DIST, TD_GSPEED)
        if reason == Reason.TOUCHDOWN:
            t[T.TERMINAL] = score
        else:
            # a hard landing, rotor strike or tail strike: graded by the same sink (were
            # it the hard landing's alone, a strike would be the cheaper crash); added to
            # the crash penalty by the core
            # concave, so that the last m/s above the limit weigh most
            t[T.TERMINAL] = -HARD_GRADE * math.sqrt(
                min(max(vd - landing.HARD_SINK, 0.0) / HARD_SPAN, 1.0))
        return reason, ok
    return Reason.NONE, False


@nb.njit(cache=True, error_model="numpy")
def features(y: np.ndarray, ep: np.ndarray, cfg: np.ndarray, out: np.ndarray) -> None:
    """The task features (physical values, see :data:`FEATURES`) from the measured y."""
    dx = ep[E.MARK_X] - y[9]
    dy = ep[E.MARK_Y] - y[10]
    out[0] = dx
    out[1] = dy
    # the radar altimeter's height above the ground (the barometric altitude without it)
    out[2] = y[RADAR_INDEX] if cfg[Cfg.RADAR] > 0.5 else y[11]
    out[3] = y[13]
    out[4] = y[14]
    out[5] = y[11] - ENERGY_SLOPE * math.sqrt(dx * dx + dy * dy)


FEATURES = (
    Feature("distance to go (north)", "m", 500.0),
    Feature("cross-track error", "m", 50.0),
    Feature("radar height", "m", 50.0),
    Feature("sink rate", "m/s", 10.0),
    Feature("ground speed", "m/s", 30.0),
    Feature("height above the 1:3 path to the mark", "m", 50.0),
)


@functools.lru_cache(maxsize=16)
def glide_table(params: AircraftParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Power-off glide trims at every 1 m/s from 30 to 78 m/s: (speeds, x, u).

    Raises RuntimeError if a trim fails."""
    speeds = np.arange(30.0, 78.01, 1.0)
    xs, us = [], []
    for v in speeds:
        tr = trim(params, float(v), power_off=True).raise_if_failed()
        xs.append(tr.x)
        us.append(tr.u)
    return speeds, np.array(xs), np.array(us)


def glide_trim(params: AircraftParams, speed: float) -> tuple[np.ndarray, np.ndarray]:
    """The power-off glide trim at ``speed``, interpolated in the 1 m/s table."""
    x, u = interpolate(glide_table(params), speed)
    u[C.THRUST] = 0.0
    return x, u


def _aim(x: np.ndarray, height: float, dist: float, cross: float) -> np.ndarray:
    """Put a trimmed glide state ``dist`` m short of the mark, ``cross`` m to the side, at
    ``height``, flying toward the mark."""
    x = x.copy()
    x[S.XE] = -dist
    x[S.YE] = cross
    x[S.ZE] = -height
    x[S.PSI] = math.atan2(-cross, dist)
    return x


def sample(
    params: AircraftParams, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, float]:
    """Engine failure in a power-off glide, within gliding range of the mark."""
    speed = float(rng.uniform(*SPEED_RANGE))
    x, u = glide_trim(params, speed)
    height = float(rng.uniform(*ALTITUDE_RANGE))
    dist = height * float(rng.uniform(*RANGE_OVER_HEIGHT))
    cross = float(rng.uniform(-CROSS_TRACK, CROSS_TRACK))
    return _aim(x, height, dist, cross), u, speed


def place(x0: np.ndarray) -> np.ndarray:
    h = TRIM_SPEED_HEIGHT
    return _aim(x0, h, h * sum(RANGE_OVER_HEIGHT) / 2.0, 0.0)


def metrics(mem: np.ndarray, x: np.ndarray, reason: int, success: bool) -> dict[str, Any]:
    """Landing's touchdown metrics, with the pitch and bank at contact."""
    td = reason in landing.GROUND_CONTACT
    nan = float("nan")
    return {
        **landing.metrics(mem, x, reason, success),
        "touchdown_pitch": float(mem[TD_PITCH]) if td else nan,
        "touchdown_bank": float(mem[TD_BANK]) if td else nan,
    }


UNIT = TaskUnit(
    name="ForcedLanding",
    task=ID,
    title="engine out: an autorotative descent and touchdown at a mark",
    description=(
        "The propeller has failed (thrust held at zero). The ALSR AV starts in a power-off "
        "glide at 40-55 m/s, 250-400 m up, 2.6-3.4 times its height short of the mark (the "
        "origin; alsr_av glides 2.5:1 at 30 m/s to 4:1 at 60 m/s), up to 50 m to the side, "
        "heading for it. Manage the energy (fly slower to steepen the glide, faster to "
        "stretch it), flare, and touch down at the mark. Ground contact as in Landing "
        "(rotor strike, tail strike, hard landing or touchdown); success is a touchdown with "
        "sink <= 2.5 m/s, ground speed <= 30 m/s, within 75 m of the mark and |bank| <= "
        "10 deg."
    ),
    terms=T,
    weights=WEIGHTS,
    reward_doc=(
        "progress (metres closed on the mark / 10); energy: with e = |h + (V^2 - (40 m/s)^2)"
        " / 2g - max(d - 100 m, 0) / 3| / 50 m the energy height (V the airspeed) off a 1:3 "
        "path to the ground 100 m short of the mark, -e^2 within 50 m of it and -(2e - 1) "
        "beyond, down to -5 (150 m off); attitude; rotor_band; sink_rate (below 30 m: "
        "-min((sink - 2.5 m/s - h / 1.5 s) / 20 m/s, 1) where positive, the sink above a "
        "flare's profile); terminal as in Landing (1 for a successful touchdown, graded "
        "otherwise, -1 on a crash) and on a crash on the ground (hard landing, rotor or tail "
        "strike) -1 - 0.5 sqrt(min((sink - 3.5 m/s) / 20 m/s, 1)); effort. Weights per 50 Hz "
        "step: energy and attitude 0.02, so that a landing flown with the turns it needs "
        "outscores a crash."
    ),
    max_episode_steps=3000,
    altitude=300.0,
    speed_range=SPEED_RANGE,
    features=FEATURES,
    reasons=landing.REASONS,
    starting_doc="As in the description; the controls at the power-off glide trim.",
    episode_end_doc=(
        "Metrics: touchdown sink rate, ground speed, distance from the mark, pitch and bank."
    ),
    sample=sample,
    metrics=metrics,
    ground_handled=True,
    gusts=False,
    place=place,
    reset_memory=landing.reset_memory,
    trim_at=glide_trim,
    control_limits=((C.THRUST, 0.0, 0.0),),
    versions=("v1",),
    history=("v1: new.",),
)
