"""ALSR/Landing: an autorotative approach and touchdown at a mark."""

from __future__ import annotations

import math
from typing import Any

import numba as nb
import numpy as np

from ...dynamics import StateIdx as S
from ...params import AircraftParams
from ..flight import b2n
from ..layout import Cfg, E, M, Reason, terms
from ..sensors import RADAR_INDEX
from .common import Feature, TaskUnit, trim_point

_DEG = math.pi / 180.0
ID = 2
GLIDE_PATH = 7.0 * _DEG  # rad, the approach path to the mark (also the trimmed descent)
TAN_GLIDE = math.tan(GLIDE_PATH)
SPEED_RANGE = (40.0, 55.0)
START_DISTANCE = (400.0, 700.0)  # m short of the mark
TRIM_SPEED_DISTANCE = 500.0  # m short of the mark for reset(options={"trim_speed": ...})
WHEEL_HEIGHT = 0.6  # m, wheels below the c.g.: ground contact
# touchdown grading
MAX_SINK = 2.5  # m/s for success
HARD_SINK = 3.5  # m/s: a hard landing
MAX_GROUND_SPEED = 30.0  # m/s
MAX_DISTANCE = 50.0  # m from the mark
MAX_BANK = 10.0 * _DEG
STRIKE_BANK = 15.0 * _DEG  # rotor strike
STRIKE_PITCH = 25.0 * _DEG  # tail strike
NOSE_DOWN = -10.0 * _DEG  # nose-first: hard landing

T = terms(("alive", "progress", "glide_path", "attitude", "rotor_band", "sink_rate",
           "terminal", "effort"))
WEIGHTS = (0.0, 1.0, 0.2, 0.2, 0.2, 0.2, 100.0, 0.05)

# running memory (shared with ForcedLanding, which judges its touchdown the same way)
TD_SINK = M.TASK + 0
TD_DIST = M.TASK + 1
TD_GSPEED = M.TASK + 2
PREV_DIST = M.TASK + 3
GROUND_CONTACT = (Reason.TOUCHDOWN, Reason.HARD_LANDING, Reason.ROTOR_STRIKE, Reason.TAIL_STRIKE)
# the endings of a task that judges its own ground contact
REASONS = (*GROUND_CONTACT, Reason.ROTOR_SPEED_LOSS, Reason.ROTOR_OVERSPEED,
           Reason.ENVELOPE_EXIT, Reason.DIVERGED)


@nb.njit(cache=True, error_model="numpy")
def touchdown(
    x: np.ndarray, vn: float, ve: float, vd: float, dist: float, mem: np.ndarray,
    max_distance: float, td_sink: int, td_dist: int, td_gspeed: int,
) -> tuple[int, bool, float]:
    """Judge a ground contact: (reason, success, terminal score in [-1, 1]); the sink rate,
    distance from the mark and ground speed are kept in ``mem`` at the given columns."""
    gspeed = math.sqrt(vn * vn + ve * ve)
    mem[td_sink] = vd
    mem[td_dist] = dist
    mem[td_gspeed] = gspeed
    if abs(x[9]) > STRIKE_BANK:
        return Reason.ROTOR_STRIKE, False, 0.0
    if x[10] > STRIKE_PITCH:
        return Reason.TAIL_STRIKE, False, 0.0
    if vd > HARD_SINK or x[10] < NOSE_DOWN:
        return Reason.HARD_LANDING, False, 0.0
    ok = vd <= MAX_SINK and gspeed <= MAX_GROUND_SPEED and dist <= max_distance and abs(
        x[9]) <= MAX_BANK
    # graded touchdown score: full marks for a success, otherwise credit for what was
    # achieved (sink rate, distance from the mark, ground speed)
    if ok:
        return Reason.TOUCHDOWN, True, 1.0
    return Reason.TOUCHDOWN, False, (
        0.5
        - 0.4 * min(vd / HARD_SINK, 1.0)
        - 0.6 * min(dist / 100.0, 1.0)
        - 0.4 * min(max(gspeed - MAX_GROUND_SPEED, 0.0) / 20.0, 1.0)
    )


@nb.njit(cache=True, error_model="numpy")
def step_terms(
    x: np.ndarray, du2: float, vair: float, ep: np.ndarray, mem: np.ndarray, cfg: np.ndarray,
    t: np.ndarray, cbn: np.ndarray,
) -> tuple[int, bool]:
    """Unweighted reward terms ``t`` and the task's own ending after a step."""
    deg = _DEG
    h = -x[8]
    vn, ve, vd = b2n(cbn, x[0], x[1], x[2])
    t[T.ALIVE] = 1.0
    t[T.EFFORT] = -du2
    dx = ep[E.MARK_X] - x[6]
    dy = ep[E.MARK_Y] - x[7]
    dist = math.sqrt(dx * dx + dy * dy)
    t[T.PROGRESS] = (mem[PREV_DIST] - dist) / 10.0  # progress toward the mark
    mem[PREV_DIST] = dist
    eh = (h - TAN_GLIDE * max(dx, 0.0) - 1.0) / 30.0
    t[T.GLIDE_PATH] = -min(eh * eh, 1.0)
    t[T.ATTITUDE] = -min(
        (x[9] / (15.0 * deg)) ** 2 + (x[3] ** 2 + x[4] ** 2 + x[5] ** 2) / (20.0 * deg) ** 2,
        1.0,
    )
    lo, hi = cfg[Cfg.OMEGA_LOW], cfg[Cfg.OMEGA_HIGH]
    t[T.ROTOR_BAND] = -min(max(0.0, lo - x[12], x[12] - hi) / 20.0, 1.0)
    t[T.SINK_RATE] = -min((max(0.0, vd - 4.0) / 4.0) ** 2, 1.0)
    if h <= WHEEL_HEIGHT:
        reason, ok, score = touchdown(x, vn, ve, vd, dist, mem, MAX_DISTANCE, TD_SINK, TD_DIST,
                                      TD_GSPEED)
        if reason == Reason.TOUCHDOWN:
            t[T.TERMINAL] = score
        return reason, ok
    return Reason.NONE, False


@nb.njit(cache=True, error_model="numpy")
def features(y: np.ndarray, ep: np.ndarray, cfg: np.ndarray, out: np.ndarray) -> None:
    """The task features (physical values, see :data:`FEATURES`) from the measured y."""
    out[0] = ep[E.MARK_X] - y[9]
    out[1] = ep[E.MARK_Y] - y[10]
    # the radar altimeter's height above the ground (the barometric altitude without it)
    out[2] = y[RADAR_INDEX] if cfg[Cfg.RADAR] > 0.5 else y[11]
    out[3] = y[13]
    out[4] = y[14]
    out[5] = y[11] - TAN_GLIDE * max(ep[E.MARK_X] - y[9], 0.0)


FEATURES = (
    Feature("distance to go (north)", "m", 300.0),
    Feature("cross-track error", "m", 50.0),
    Feature("radar height", "m", 50.0),
    Feature("sink rate", "m/s", 5.0),
    Feature("ground speed", "m/s", 30.0),
    Feature("height above the glide path", "m", 30.0),
)


def sample(
    params: AircraftParams, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, float]:
    """On the glide path to the mark at the origin, in a trimmed descent."""
    speed = float(rng.uniform(*SPEED_RANGE))
    x, u = trim_point(params, speed, -GLIDE_PATH)
    x = x.copy()
    dist = rng.uniform(*START_DISTANCE)
    x[S.XE] = -dist
    x[S.YE] = rng.uniform(-30.0, 30.0)
    x[S.ZE] = -(TAN_GLIDE * dist + rng.uniform(-10.0, 10.0))
    x[S.PSI] = rng.uniform(-5.0, 5.0) * _DEG
    return x, u, speed


def place(x0: np.ndarray) -> np.ndarray:
    x0[S.XE] = -TRIM_SPEED_DISTANCE
    x0[S.ZE] = -TRIM_SPEED_DISTANCE * TAN_GLIDE
    return x0


def reset_memory(mem: np.ndarray, x0: np.ndarray, ep: np.ndarray) -> None:
    mem[PREV_DIST] = math.hypot(x0[S.XE] - ep[E.MARK_X], x0[S.YE] - ep[E.MARK_Y])


def metrics(mem: np.ndarray, x: np.ndarray, reason: int, success: bool) -> dict[str, Any]:
    td = reason in GROUND_CONTACT
    return {
        "touchdown_sink_rate": float(mem[TD_SINK]) if td else float("nan"),
        "distance_from_mark": float(mem[TD_DIST]) if td else float(math.hypot(x[S.XE], x[S.YE])),
        "touchdown_ground_speed": float(mem[TD_GSPEED]) if td else float("nan"),
    }


UNIT = TaskUnit(
    name="Landing",
    task=ID,
    title="an autorotative approach and touchdown at a mark",
    description=(
        "Starts 400-700 m short of the mark (the origin), on a 7 deg glide path (+-10 m), in "
        "a trimmed descent at 40-55 m/s. Descend and touch down at the mark with a low sink "
        "rate, low ground speed and level attitude. Ground contact (wheels 0.6 m below the "
        "c.g.) decides: rotor strike (|bank| > 15 deg), tail strike (pitch > 25 deg), hard "
        "landing (sink > 3.5 m/s or pitch < -10 deg), or touchdown; success is a touchdown "
        "with sink <= 2.5 m/s, ground speed <= 30 m/s (the trim envelope starts at 34 m/s, "
        "so the flare must bleed speed), within 50 m of the mark and |bank| <= 10 deg."
    ),
    terms=T,
    weights=WEIGHTS,
    reward_doc=(
        "progress (metres closed on the mark / 10); glide_path; attitude; rotor_band; "
        "sink_rate (above 4 m/s); terminal: 1 for a successful touchdown, otherwise 0.5 - "
        "0.4 min(sink/3.5, 1) - 0.6 min(distance/100 m, 1) - 0.4 min((ground speed - 30)+/20, "
        "1), -1 on a crash or hard landing; effort."
    ),
    max_episode_steps=3000,
    altitude=0.0,
    speed_range=SPEED_RANGE,
    flight_path_angle=-GLIDE_PATH,
    features=FEATURES,
    reasons=REASONS,
    starting_doc="As in the description (no gust; turbulence and wind as configured).",
    episode_end_doc=(
        "Metrics: touchdown sink rate, ground speed, distance from the mark."
    ),
    sample=sample,
    metrics=metrics,
    ground_handled=True,
    gusts=False,
    place=place,
    reset_memory=reset_memory,
    history=("v1: the height feature is the radar altimeter's (50 m range, slant range within "
             "its beam, no return reads 50 m); before, the barometric altitude.",),
)
