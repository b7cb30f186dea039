"""The LQR SAS as a controller with SB3's policy interface, with task guidance and an
optional extended Kalman filter on the nonlinear model.

Guidance (classical, on top of the SAS, giving the references it tracks):

- Stabilize: the episode's trim (airspeed, altitude, heading) read from the task features.
- Recovery: wings level and the scheduled trim at the current airspeed (clamped to
  38-70 m/s), no altitude or heading hold, rotor speed back to nominal; while the rotor is
  below 90 % the collective is biased down to spin it up (rotor-speed protection).
- Landing: track a 7 deg path aimed ``aim_short`` before the mark at ``approach_speed``
  and the runway centre line; the flare starts on the time to touchdown (radar height
  over sink rate) or a height, follows an exponential height reference whose time
  constant is the time to touchdown at its start, and ramps the speed and pitch
  references (:class:`LandingGuidance`, constants tuned on the validation split).
- ForcedLanding: energy guidance on the power-off glide design: at every step the glide
  speed whose trimmed glide ratio reaches the aim point from the flare's height, between
  ``approach_speed`` and ``speed_max``, the height free (a glider below its path must fly
  faster, not pitch up). A start too high for even the slow glide (the power-off glides
  reach 2.5:1 at 30 m/s to 4:1 at 58 m/s; the speed above ``approach_speed`` counts as
  height to lose) is met by stretching the path: a leg ``stretch_angle`` off the bearing
  to the mark until the glide, after the turn back, reaches the aim point; then homing on
  the mark, wings level from ``final_height`` down. Turns are coordinated: an outer loop
  on the heading gives the bank (1.5 x the heading error, at most the bank of a turn at
  ``turn_rate``, or at ``turn_back_rate`` off the stretching leg while the error exceeds
  ``turn_back_error``) and the SAS tracks it with the turn's yaw and pitch rates. The
  flare is an attitude flare with its own gains: the pitch reference rises at
  ``flare_rate`` to ``flare_pitch`` (plus ``flare_sink_gain`` times the sink above a
  constant time-to-touchdown profile), the collective by ``flare_collective`` over
  ``flare_ramp`` s from ``cushion_height`` down, the speed, vertical speed, heading,
  height and rotor speed left free; below ``put_down_height``, with the mark less than
  ``put_down_distance`` ahead and no tailwind (``put_down_tailwind``), the pitch
  reference is ``put_down_pitch`` lower, which ends a float in ground effect sooner. In
  the wind the filter estimates (``wind_plan``) the plan reads the glides' ratios over
  the ground towards the mark, crabs the heading so that the track holds the wanted
  direction, flies slower through the air by the tailwind and does not let a tailwind
  lengthen the stretch. (The open-loop optimum of the flare from a 36 m/s glide, found
  by :mod:`baselines.flare_search`, is such a late, fast rotation, about 25 deg in the
  last second, with the collective raised 4-5 deg on the rotor speed the rotation built
  up.)
- Recovery's bank and pitch errors are saturated (:data:`ATTITUDE_ERROR_LIMIT`).

The state comes from the true state (``estimator="none"``, via ``update_info``) or from
an extended Kalman filter (:class:`StateEstimator`) that knows about wind: it estimates the
vertical wind (on the landing tasks the horizontal wind too, :data:`WIND_DESIGN`) with
the 13 states, predicts by integrating the nonlinear model in that wind with the measured
actuator positions, and fuses the air data, attitude, GPS, sink rate, ground speed and,
on the landing tasks, the radar altimeter. In a steady wind the landing tasks' LQR + EKF
act on the air-relative body velocities (``wind_tau``; ForcedLanding's with the filter's
wind estimate, :data:`FILTER_AIR_WIND`). ForcedLanding starts heading for the mark, so
its filter flies the true heading (the observed one plus the start's bearing to the mark)
and estimates the wind itself rather than the wind plus the heading offset's share. The
controller acts on one aircraft or on a batch (``predict`` on (n, k) observations: one
independent controller per row, restarted where ``episode_start`` is set), so a whole evaluation set
or a residual agent's training batch flies through one call per step.

Everything the controller knows of the env comes from its public models
(:mod:`alsr_gym.envs.models`: observation decode, action scaling, sensors, actuators) and
its options; :meth:`LQRController.from_env` builds the controller for a made env (any
control rate, ``delta`` or ``absolute`` actions, a control subset where the design can
stabilise with it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numba as nb
import numpy as np
from scipy.linalg import expm

from alsr_gym.dynamics import ControlIdx as C
from alsr_gym.dynamics import StateIdx as S
from alsr_gym.dynamics import derivatives, outputs, rk4_step
from alsr_gym.envs.batch import EnvOptions
from alsr_gym.envs.models import (
    SensorModel,
    action_scaling,
    env_options,
    observation_scaling,
    sensor_model,
)
from alsr_gym.params import preset

from .lqr import _IDX, _SIGN, FLARE, NZ, schedule

_DEG = math.pi / 180.0
GLIDE = 7 * _DEG


@dataclass(frozen=True)
class LandingGuidance:
    """The landing guidance's constants (see the module docstring).

    The approach tracks a straight path aimed ``aim_short`` before the mark at
    ``approach_speed``. The flare starts when the time to touchdown (the height above
    the ground over the sink rate) falls below ``flare_time``, or at ``flare_height``
    at the latest. From there the height reference follows an exponential towards
    ``flare_target`` whose time constant is the time to touchdown at the start (so the
    reference sink rate starts at the aircraft's and falls in proportion to the height:
    a constant time to touchdown), and the speed and pitch references move, over
    ``flare_ramp`` seconds, to ``flare_speed`` and ``flare_pitch`` above the trim.
    """

    approach_speed: float = 38.0  # m/s (ForcedLanding: the slowest glide speed it picks)
    aim_short: float = 100.0  # m: the path aims this far short of the mark (the float)
    flare_time: float = 0.0  # s of time to touchdown that start the flare (0: height only)
    flare_height: float = 5.0  # m: the flare starts at this height at the latest
    flare_target: float = -1.0  # m: aim the exponential below the ground so it completes
    flare_speed: float = 26.0  # m/s: below the slowest trim, bleeds speed in the flare
    flare_pitch: float = 7 * _DEG  # nose-up offset in the flare
    flare_ramp: float = 0.0  # s over which the speed and pitch references move
    flare_tau_min: float = 0.8  # s: the exponential's time constant at the least
    speed_rate: float = 0.0  # m/s^2: the approach speed reference's rate limit (0: none)
    # ForcedLanding: below dive_height the glide speeds up to at least dive_speed, the
    # kinetic energy the flare trades for lift (0: no dive)
    dive_height: float = 0.0  # m
    dive_speed: float = 42.0  # m/s
    # an attitude flare (flare_rate > 0, ForcedLanding): from the flare's start the pitch
    # reference rises at flare_rate from the pitch there to flare_pitch (absolute, not an
    # offset), and the speed, vertical speed and height are left free: the power-off
    # glide's sink is arrested by rotating the aircraft, not by tracking a height
    flare_rate: float = 0.0  # rad/s
    flare_collective: float = 0.0  # rad: the attitude flare's collective rise (flare_ramp s)
    flare_sink_gain: float = 0.0  # rad per m/s of sink above height / flare_tau_min
    cushion_height: float = 3.0  # m: ... from this height above the ground
    # ForcedLanding's path stretching (stretch_angle > 0): while the glide at
    # stretch_speed would overshoot the aim point from here (and above stretch_floor),
    # fly stretch_angle off the bearing to the mark, to the side the aircraft started on,
    # else home on the mark; the heading reference turns at turn_rate at most and is held
    # from the flare on. (stretch_angle 0: the straight line from the start to the mark.)
    stretch_angle: float = 0.0  # rad
    stretch_floor: float = 80.0  # m
    stretch_speed: float = 0.0  # m/s: the glide whose reach ends the stretch (0: approach)
    speed_max: float = 78.0  # m/s: the engine-out plan's fastest glide (short of the mark)
    final_height: float = 30.0  # m: wings level and the heading held below it (ForcedLanding)
    turn_rate: float = 0.1  # rad/s
    # S-turns (weave_angle > 0, with the stretch): off the stretching leg and above
    # weave_floor, while the glide at approach_speed would still overshoot by more than
    # weave_margin of glide ratio, the heading swings weave_angle either side of the
    # bearing to the mark (the height lost in the swings, the track kept on the mark)
    weave_angle: float = 0.0  # rad
    weave_floor: float = 60.0  # m
    weave_margin: float = 0.1
    # the engine-out plan in the wind (wind_plan > 0, with the stretch and a wind
    # estimate: the filter's horizontal one, else the lag of wind_tau): the glide ratios
    # over the ground towards the mark in wind_plan times that wind (the tail component
    # speeds the ground, the cross one costs it the crab's share), the heading crabbed so
    # that the track holds the wanted direction, the speed floors lower by the tailwind,
    # and the stretch's reach never longer than in still air (0: the still-air plan)
    wind_plan: float = 0.0
    # the put-down (put_down_pitch > 0): in the flare, below put_down_height, with the mark
    # less than put_down_distance ahead along the heading (or behind), the pitch reference
    # is put_down_pitch lower, so that a float in ground effect (after lift, or from a
    # flare begun near the mark) ends sooner
    put_down_distance: float = 0.0  # m
    put_down_height: float = 0.0  # m
    put_down_pitch: float = 0.0  # rad
    # ... and only while the ground speed exceeds the airspeed by less than this (m/s; 0:
    # always): in a tailwind the touchdown's ground-speed limit binds, and the put-down's
    # lower nose stops the float bleeding the speed
    put_down_tailwind: float = 0.0
    # the rotor speed as the energy plan's last lever (rotor_gain > 0, with the stretch):
    # where even the glide speeds' ratios cannot meet the glide the aim point needs (off
    # the stretching leg and out of the flare), the rotor-speed reference moves rotor_gain
    # rad/s per unit of glide ratio short of it, at most rotor_span either way and
    # rotor_rate rad/s per s, and the trim collective rotor_collective rad per rad/s with
    # it: the power-off trims glide about 3.1:1 at 110 rad/s (a 4 deg collective) and
    # 3.6:1 at 92 rad/s (8 deg) at 40 m/s, against 3.4:1 at 100 rad/s, so a rotor spun up
    # steepens a glide that is too high and a slower one stretches a glide that is short
    rotor_gain: float = 0.0  # rad/s per unit of glide ratio
    rotor_span: float = 0.0  # rad/s
    rotor_rate: float = 2.0  # rad/s^2
    rotor_collective: float = 0.0  # rad per rad/s
    # the turn back (turn_back_rate > 0): off the stretching leg, while the heading is more
    # than turn_back_error off the one wanted (the mark far off the nose where a close
    # start's stretching leg ends), the bank may reach that of a turn at turn_back_rate
    # instead of turn_rate; within it the turn_rate cap holds again
    turn_back_rate: float = 0.0  # rad/s (0: turn_rate throughout)
    turn_back_error: float = 60 * _DEG  # rad

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"LandingGuidance.{f.name} must be a finite number, got {v!r}")
        if (self.flare_tau_min <= 0 or self.approach_speed <= 0 or self.flare_height < 0
                or self.flare_time < 0 or self.flare_ramp < 0 or self.speed_rate < 0
                or self.flare_rate < 0 or self.stretch_angle < 0 or self.turn_rate <= 0
                or not 0 <= self.weave_angle < math.pi / 2 or self.wind_plan < 0
                or self.put_down_height < 0 or self.put_down_pitch < 0
                or self.put_down_tailwind < 0 or self.rotor_gain < 0 or self.rotor_span < 0
                or self.rotor_rate <= 0 or self.turn_back_rate < 0
                or not 0 <= self.turn_back_error <= math.pi):
            raise ValueError("LandingGuidance: flare_tau_min and approach_speed must be > 0; "
                             "flare_height, flare_time, flare_ramp, speed_rate, flare_rate, "
                             "stretch_angle, wind_plan, rotor_gain, rotor_span and the "
                             "put_down constants but its distance, turn_back_rate >= 0; "
                             "turn_rate and rotor_rate > 0; weave_angle in [0, pi/2); "
                             "turn_back_error in [0, pi]")


# the guidance of each landing task (tuned on the validation split, see baselines.tune)
GUIDANCE: dict[str, LandingGuidance] = {
    # the best of 150 TPE trials on 60 v1 validation cases per level (light, moderate):
    # results/lqr/guidance_landing.json (97 / 92 % there)
    "Landing": LandingGuidance(
        approach_speed=34.27, aim_short=81.47, flare_time=0.4677, flare_height=6.943,
        flare_target=-0.6588, flare_speed=27.91, flare_pitch=0.1483, flare_ramp=0.8878,
        flare_tau_min=1.414,
    ),
    # the best of 160 TPE trials on 30 v1 validation cases per level (success, then a
    # hundredth of how near the touchdowns came to the criteria):
    # results/lqr/guidance_forcedlanding.json (90 / 53 % there; 85 / 52 % on 100 cases),
    # then S-turns, stretch_speed 35 m/s and turn_rate 0.19 rad/s, chosen by hand probes
    # and two 7-constant studies (results/lqr/sturns/: 89 / 66 % on 600 validation cases
    # per level, from 83 / 57 %); the plan in the estimated wind (results/wind/); the
    # put-down, chosen on validation cases 0-199 (91.0 / 71.0 -> 93.0 / 75.0 %; a plateau
    # over 15-45 m, 8-30 m and 3-4 deg) and confirmed on cases 200-499 (91.3 / 67.0 ->
    # 93.0 / 69.7 %): on the 500, 9 light and 20 moderate cases won, 0 and 4 lost; not in
    # a tailwind (validation, a 5 m/s one: 61 / 39 -> 56 / 35 % without the guard, the
    # losses touching down at 30.1-30.6 m/s over the ground; 61 / 39 % with it); the
    # rotor-speed lever, chosen on validation cases 0-199 (93.0 / 75.0 -> 95.0 / 78.0 %;
    # gains 10-20 rad/s and spans 5-10 rad/s all 94-95 / 78-79 %) and confirmed on cases
    # 200-499 (93.0 / 69.7 -> 94.7 / 74.7 %), its collective the power-off trims' -0.23 deg
    # per rad/s about 100 rad/s (36-44 m/s); the turn back's bank, chosen on validation
    # cases 0-199 (95.0 / 78.0 -> 97.0 / 81.5 %; 0.21-0.24 rad/s beyond 45-60 deg, 0.26
    # beyond 50-60 and 0.28-0.30 beyond 60 deg all 96-97.5 / 79.5-81.5 %) and confirmed on
    # cases 200-599 (95.2 / 73.5 -> 97.0 / 75.5 %: 9 light and 17 moderate cases won, 2
    # and 9 lost; results/lqr/turnback/)
    "ForcedLanding": LandingGuidance(
        approach_speed=38.93, aim_short=114.8, flare_time=1.783, flare_height=22.7,
        flare_pitch=0.04161, flare_rate=0.6991, speed_rate=2.177, dive_height=82.01,
        dive_speed=40.13, speed_max=41.34, stretch_angle=0.929, stretch_floor=166.8,
        stretch_speed=35.0, turn_rate=0.19, final_height=21.3,
        flare_collective=0.03996, flare_ramp=0.1444, cushion_height=4.393,
        flare_sink_gain=0.1117, flare_tau_min=1.359,
        weave_angle=0.35, weave_floor=40.0, weave_margin=0.0, wind_plan=1.0,
        put_down_distance=30.0, put_down_height=8.0, put_down_pitch=3 * _DEG,
        put_down_tailwind=2.0, rotor_gain=15.0, rotor_span=5.0, rotor_collective=-0.004,
        turn_back_rate=0.24, turn_back_error=60 * _DEG,
    ),
}

# Recovery: the bank and pitch errors the SAS acts on are saturated at 25 and 15 deg. The
# gains are linear; a 30-90 deg upset would otherwise drive every control to its limit at
# once, and through the actuators' rate limits excite a roll-pitch limit cycle (roll rates
# of 150-250 deg/s) that leaves the envelope within 2 s: 6 of 200 still-air validation
# upsets did so without the limits, none with them (chosen on the v1 validation split).
ATTITUDE_ERROR_LIMIT: dict[str, tuple[float, float]] = {"Recovery": (25 * _DEG, 15 * _DEG)}

# the task features the guidance reads (besides the sink rate)
_GUIDANCE_FEATURES = {
    "Stabilize": ("V - V_ref", "h - h_ref"),
    "Recovery": (),
    "Landing": ("distance to go (north)", "radar height"),
    "ForcedLanding": ("distance to go (north)", "radar height", "cross-track error"),
}
# the EKF relinearises every JACOBIAN_PERIOD seconds (10 steps at 50 Hz)
JACOBIAN_PERIOD = 0.2
N_EKF = 16  # the EKF's states: the aircraft's 13, the wind (north, east, down)
N_Z = 16  # its measurements: y (13), sink rate, ground speed, radar slant range
_WRAP = (6, 8)  # heading and bank: innovations wrapped to [-pi, pi)
_FD_STEP = 1e-6  # relative step of the Jacobians' central differences (as linearize)


def _wrap(a: np.ndarray) -> np.ndarray:
    """Angles wrapped to [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def wind_components(wind: np.ndarray, track: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The horizontal wind of each row ((n, 3), north, east, down) along a track direction
    ((n,), rad from north) and across it (positive to the track's right): (tail, cross)."""
    c, s = np.cos(track), np.sin(track)
    return wind[:, 0] * c + wind[:, 1] * s, wind[:, 1] * c - wind[:, 0] * s


def ground_glide_ratios(speed: np.ndarray, ratio: np.ndarray, wind: np.ndarray,
                        track: np.ndarray) -> np.ndarray:
    """The still-air glides (airspeed ``speed`` (m,), glide ratio ``ratio`` (m,)) flown
    along ``track`` (n,) in the horizontal ``wind`` (n, 3): their ratios over the ground
    (n, m), the ground speed along the track over the sink. The heading crabs into the
    cross wind, which costs the track its share of the horizontal airspeed (held to a
    tenth of it at least); the vertical wind is left out."""
    slope = np.sqrt(1.0 + ratio**2)
    v_h, sink = speed * ratio / slope, speed / slope
    tail, cross = wind_components(wind, track)
    along = np.sqrt(np.maximum(v_h**2 - cross[:, None]**2, (0.1 * v_h) ** 2)) + tail[:, None]
    return np.maximum(along, 0.0) / sink


def _rows_interp(x: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """np.interp row by row: x (n,), xp (n, m) non-decreasing in each row, fp (m,)."""
    m = xp.shape[1]
    k = np.clip((xp <= x[:, None]).sum(axis=1) - 1, 0, m - 2)
    x0 = np.take_along_axis(xp, k[:, None], axis=1)[:, 0]
    x1 = np.take_along_axis(xp, k[:, None] + 1, axis=1)[:, 0]
    f = np.clip((x - x0) / np.maximum(x1 - x0, 1e-12), 0.0, 1.0)
    return fp[k] + f * (fp[k + 1] - fp[k])


def _body_to_ned_entries(x: np.ndarray) -> tuple[tuple[np.ndarray, ...], ...]:
    """The body-to-NED rotation's entries (rows of three (n,) arrays) of states (n, 13)."""
    sph, cph = np.sin(x[:, S.PHI]), np.cos(x[:, S.PHI])
    sth, cth = np.sin(x[:, S.THETA]), np.cos(x[:, S.THETA])
    sps, cps = np.sin(x[:, S.PSI]), np.cos(x[:, S.PSI])
    return ((cth * cps, sph * sth * cps - cph * sps, cph * sth * cps + sph * sps),
            (cth * sps, sph * sth * sps + cph * cps, cph * sth * sps - sph * cps),
            (-sth, sph * cth, cph * cth))


def ned_velocity_batch(x: np.ndarray) -> np.ndarray:
    """NED velocity (n, 3) of states (n, 13): the body velocity turned by the attitude."""
    u, v, w = x[:, S.U], x[:, S.V], x[:, S.W]
    return np.stack([a * u + b * v + c * w for a, b, c in _body_to_ned_entries(x)], axis=1)


def body_to_ned(x: np.ndarray) -> np.ndarray:
    """The rotation matrices (n, 3, 3) from body to north-east-down axes of states x
    (n, 13): ``body_to_ned(x) @ x[i, :3]`` is :func:`ned_velocity_batch`'s row i."""
    return np.stack([np.stack(row, 1) for row in _body_to_ned_entries(x)], axis=1)


class StateEstimator:
    """Extended Kalman filters on the nonlinear model for n aircraft at once, each with
    16 states: the 13 of the model and the wind (north, east, down), a random walk of
    ``wind_walk`` (horizontal, default :data:`WIND_WALK`) and :data:`WIND_WALK_DOWN`
    (vertical) m/s per second, from ``wind_initial`` (default :data:`WIND_INITIAL`) and
    :data:`WIND_INITIAL_DOWN` m/s of uncertainty.

    Measurements (16): y (13), the sink rate, the ground speed (where the task observes
    it: ``ground_speed``) and the radar altimeter's slant range h / (cos phi cos theta)
    (``radar``: the landing tasks; used only while it has a return); the noise and bias
    of the env's sensor model make the measurement covariance. The prediction integrates
    the model (``substeps`` RK4 steps, as the env) in the estimated wind with the
    controls held over the step; the Jacobians (central
    differences, every :data:`JACOBIAN_PERIOD` s) are discretised by the matrix
    exponential. The covariance prediction and the Joseph-form update are filterpy's
    ``ExtendedKalmanFilter``'s, with the measurements (whose noise is uncorrelated)
    folded in one at a time, compiled, row by row (:func:`ekf_predict_update`; the tests
    check it against filterpy's).
    """

    def __init__(
        self,
        preset_name: str,
        dt: float,
        sensors: SensorModel | None = None,
        substeps: int = 1,
        radar: bool = False,
        ground_speed: bool = False,
        wind_walk: float = 0.0,
        wind_initial: float = 0.0,
    ) -> None:
        self.params = preset(preset_name)
        self.dt = dt
        self.substeps = substeps
        self.radar = radar
        self.ground_speed = ground_speed
        sensors = sensors or sensor_model(EnvOptions(preset=preset_name))
        self.sensors = sensors
        nominal = sensor_model(EnvOptions(preset=preset_name, sensor_noise=1.0))
        var = sensors.noise_std[:15] ** 2 + sensors.bias_std[:15] ** 2
        # near-perfect sensors: keep the innovation covariance invertible
        floor = 1e-6 * (nominal.noise_std[:15] ** 2 + nominal.bias_std[:15] ** 2)
        self.r_base = np.maximum(var, floor)
        walk = wind_walk or WIND_WALK
        self.wind_initial = wind_initial or WIND_INITIAL
        acc = np.array([1.5, 1.5, 1.5, 0.3, 0.3, 0.3, 0.05, 0.05, 0.05, 0.01, 0.01, 0.01, 2.0,
                        walk, walk, WIND_WALK_DOWN])
        self.Q = np.diag((acc * dt) ** 2)
        self._every = max(1, round(JACOBIAN_PERIOD / dt))
        self.resize(0)

    def resize(self, n: int) -> None:
        """Hold n filters (all unstarted)."""
        self.x = np.zeros((n, N_EKF))
        self.P = np.zeros((n, N_EKF, N_EKF))
        self._phi = np.tile(np.eye(N_EKF), (n, 1, 1))
        self._h = np.zeros((n, N_Z, N_EKF))
        self._count = np.zeros(n, dtype=np.int64)

    def reset(self, rows: np.ndarray, z: np.ndarray) -> None:
        """Start the filters ``rows`` from measurements z (len(rows), 16): air data to
        body velocity, the rest as measured, no wind."""
        x = np.zeros((len(rows), N_EKF))
        v, alpha, beta = z[:, 0], z[:, 1], z[:, 2]
        x[:, S.U] = v * np.cos(alpha) * np.cos(beta)
        x[:, S.V] = v * np.sin(beta)
        x[:, S.W] = v * np.sin(alpha) * np.cos(beta)
        x[:, S.P], x[:, S.Q], x[:, S.R] = z[:, 3], z[:, 4], z[:, 5]
        x[:, S.PSI], x[:, S.THETA], x[:, S.PHI] = z[:, 6], z[:, 7], z[:, 8]
        x[:, S.XE], x[:, S.YE], x[:, S.ZE], x[:, S.OMEGA] = z[:, 9], z[:, 10], -z[:, 11], z[:, 12]
        self.x[rows] = x
        self.P[rows] = np.diag(np.r_[1, 1, 1, 0.01, 0.01, 0.01, 4, 4, 1, 0.01, 0.01, 0.01, 1.0,
                                     self.wind_initial**2, self.wind_initial**2,
                                     WIND_INITIAL_DOWN**2])
        self._count[rows] = 0

    # ----------------------------------------------------------------- the model
    def _wind(self, x: np.ndarray) -> np.ndarray:
        return x[:, 13:16]

    def propagate(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The prediction of states (m, 15) over one step with controls u (m, 7)."""
        out = x.copy()
        out[:, :13] = rk4_step(x[:, :13], u, self.params, self.dt, self.substeps,
                               wind=self._wind(x))
        return out

    def measure(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The measurements (m, 16) the states (m, 15) predict."""
        xs = x[:, :13]
        vel = ned_velocity_batch(xs)
        # beyond the beam the radar has no return; keep the prediction finite there
        level = np.maximum(np.cos(xs[:, S.PHI]) * np.cos(xs[:, S.THETA]), 0.1)
        slant = -xs[:, S.ZE] / level
        return np.column_stack([outputs(xs, u, self.params, wind=self._wind(x)), vel[:, 2],
                                np.hypot(vel[:, 0], vel[:, 1]), slant])

    def jacobians(self, x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(F (m, 15, 15), H (m, 16, 15)): the continuous state Jacobian and the
        measurement Jacobian at states x (m, 15), by central differences."""
        m = len(x)
        h = _FD_STEP * np.maximum(1.0, np.abs(x))  # (m, 15)
        pert = np.einsum("mj,jk->mjk", h, np.eye(N_EKF))  # row j perturbs state j
        pts = np.concatenate([x[:, None, :] + pert, x[:, None, :] - pert], axis=1)
        flat = pts.reshape(-1, N_EKF)
        uu = np.repeat(u, 2 * N_EKF, axis=0)
        f = np.zeros((len(flat), N_EKF))
        f[:, :13] = derivatives(flat[:, :13], uu, self.params, wind=self._wind(flat))
        g = self.measure(flat, uu)
        f4 = f.reshape(m, 2, N_EKF, N_EKF)
        g4 = g.reshape(m, 2, N_EKF, N_Z)
        jf = ((f4[:, 0] - f4[:, 1]) / (2 * h[:, :, None])).transpose(0, 2, 1)
        jg = ((g4[:, 0] - g4[:, 1]) / (2 * h[:, :, None])).transpose(0, 2, 1)
        return jf, jg

    def step(self, rows: np.ndarray, z: np.ndarray, u: np.ndarray,
             radar_ok: np.ndarray) -> np.ndarray:
        """Predict the filters ``rows`` with the controls u (m, 7) held over the last step,
        then update them with z (m, 16); ``radar_ok`` (m,): the radar had a return.
        Returns their aircraft states (m, 13)."""
        # every filter (the usual case after the first step): views, not copies
        sel: slice | np.ndarray = (slice(None) if np.array_equal(rows, np.arange(len(self.x)))
                                   else rows)
        x, P = self.x[sel], self.P[sel]
        due = self._count[sel] % self._every == 0
        if due.any():
            relin = rows[due]
            jf, jh = self.jacobians(self.x[relin], u[due])
            self._phi[relin] = expm(jf * self.dt)
            self._h[relin] = jh
        self._count[sel] += 1
        phi, H = self._phi[sel], self._h[sel].copy()
        x = self.propagate(x, u)
        hx = self.measure(x, u)
        zz = z.copy()
        for k in _WRAP:
            zz[:, k] = hx[:, k] + _wrap(zz[:, k] - hx[:, k])
        # what the task does not measure, or a radar without a return: no information (a
        # zero row of H, which the update skips)
        H[~(radar_ok & self.radar), 15, :] = 0.0
        if not self.ground_speed:
            H[:, 14, :] = 0.0
        r = np.tile(np.r_[self.r_base, 1.0], (len(rows), 1))  # R's diagonal
        radar = self.sensors.radar
        scale = self.sensors.scale
        r_std = scale * radar.noise_std(np.abs(z[:, 15]))
        r[:, 15] = np.maximum(r_std**2 + (scale * radar.bias_std) ** 2, 1e-8)
        x, P = ekf_predict_update(x, P, phi, self.Q, zz, hx, H, r)
        if isinstance(sel, slice):
            self.x, self.P = x, P  # new arrays: no copy back
        else:
            self.x[rows], self.P[rows] = x, P
        return x[:, :13].copy()


def ekf_predict_update(x: np.ndarray, P: np.ndarray, phi: np.ndarray, Q: np.ndarray,
                       z: np.ndarray, hx: np.ndarray, H: np.ndarray,
                       r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The covariance prediction and Joseph-form update of m filters with uncorrelated
    measurement noise (filterpy's ``ExtendedKalmanFilter.predict`` covariance and
    ``update``, which the tests check it against): x (m, nx) the predicted states, P
    (m, nx, nx) the covariances before the prediction, phi (m, nx, nx) the transition
    matrices, Q (nx, nx) the process noise, z and hx (m, nz) the measurements and their
    prediction, H (m, nz, nx) the measurement Jacobians, r (m, nz) the measurement
    variances (the diagonal of R). Returns the updated (x, P).

    The measurements are folded in one at a time (compiled, row by row), each with the
    scalar Joseph update; with a diagonal R that is the batch update in exact arithmetic
    (to rounding in floating point), with no matrix inverse, in about a quarter of the
    time numpy's batched matrix form took here. A measurement row of H that is all zero
    carries no information and is skipped."""
    n, nx = x.shape
    if not (P.shape == phi.shape == (n, nx, nx) and Q.shape == (nx, nx) and hx.shape == z.shape
            and z.shape[0] == n and H.shape == (n, z.shape[1], nx) and r.shape == z.shape):
        raise ValueError(
            f"ekf_predict_update: shapes x {x.shape}, P {P.shape}, phi {phi.shape}, Q "
            f"{Q.shape}, z {z.shape}, hx {hx.shape}, H {H.shape}, r {r.shape} do not agree"
        )
    x_out = np.empty_like(x, dtype=np.float64)
    p_out = np.empty_like(P, dtype=np.float64)
    args = [np.ascontiguousarray(a, dtype=np.float64) for a in (x, P, phi, Q, z, hx, H, r)]
    _ekf_rows(args[0], args[1], args[2], args[3], args[4], args[5], args[6], args[7],
              x_out, p_out)
    return x_out, p_out


@nb.njit(cache=True, error_model="numpy")
def _ekf_rows(x: np.ndarray, P: np.ndarray, phi: np.ndarray, Q: np.ndarray, z: np.ndarray,
              hx: np.ndarray, H: np.ndarray, r: np.ndarray, x_out: np.ndarray,
              p_out: np.ndarray) -> None:
    """:func:`ekf_predict_update`'s loop over the filters (the inner loops run along rows,
    so they vectorise)."""
    n, nx = x.shape
    nz = z.shape[1]
    a = np.empty((nx, nx))
    ft = np.empty((nx, nx))
    ph = np.empty(nx)
    k = np.empty(nx)
    mh = np.empty(nx)
    for i in range(n):
        fi, pi, pp = phi[i], P[i], p_out[i]
        # P <- phi P phi^T + Q
        for c in range(nx):
            for d in range(nx):
                a[c, d] = 0.0
                ft[c, d] = fi[d, c]
            for e in range(nx):
                w = fi[c, e]
                for d in range(nx):
                    a[c, d] += w * pi[e, d]
        for c in range(nx):
            for d in range(nx):
                pp[c, d] = Q[c, d]
            for e in range(nx):
                w = a[c, e]
                for d in range(nx):
                    pp[c, d] += w * ft[e, d]
        xi = x_out[i]
        for c in range(nx):
            xi[c] = x[i, c]
        for j in range(nz):
            h = H[i, j]
            # the innovation about the prediction (h and hx are linearised there), and
            # P h as h^T P (P symmetric), over h's nonzero entries
            y = z[i, j] - hx[i, j]
            informative = False
            for c in range(nx):
                ph[c] = 0.0
            for c in range(nx):
                w = h[c]
                if w != 0.0:
                    informative = True
                    y -= w * (xi[c] - x[i, c])
                    for d in range(nx):
                        ph[d] += w * pp[c, d]
            if not informative:  # a zero row of H: no information
                continue
            hph = 0.0
            for c in range(nx):
                hph += h[c] * ph[c]
            s = hph + r[i, j]
            for c in range(nx):
                k[c] = ph[c] / s
                xi[c] += k[c] * y
            # Joseph: (I - k h) P (I - k h)^T + r k k^T = M - (M h) k^T + r k k^T with
            # M = P - k (P h)^T and M h = P h - k (h P h)
            for c in range(nx):
                mh[c] = ph[c] - k[c] * hph
            rj = r[i, j]
            for c in range(nx):
                kc, mc, rk = k[c], mh[c], rj * k[c]
                for d in range(nx):
                    pp[c, d] = pp[c, d] - kc * ph[d] - mc * k[d] + rk * k[d]


# The designs for a steady wind, (wind_tau s, wind_walk m/s per s, wind_initial m/s) of
# LQRController, by task (the LQR + EKF only). Landing, on 100 v1 validation cases per
# level (light / moderate, results/wind/): in an 8 m/s headwind 0.83 / 0.72 -> 0.88 / 0.78,
# a 5 m/s tailwind 0.68 / 0.45 -> 0.76 / 0.41, a 6 m/s crosswind 0.41 / 0.41 -> 0.96 / 0.88;
# in still air 0.970 / 0.853 -> 0.970 / 0.830 on 300 cases (37 of the 300 moderate ones
# changed, 22 lost and 15 won: sign test p = 0.32). ForcedLanding, with its filter on the
# true heading, the filter's wind for the air-relative velocities (FILTER_AIR_WIND) and
# its energy plan in the wind (LandingGuidance.wind_plan): still air 0.87 / 0.63 ->
# 0.90 / 0.65 (300 cases: 0.88 / 0.68 both), headwind 0.44 / 0.39 -> 0.89 / 0.69,
# tailwind 0.68 / 0.47 -> 0.59 / 0.34, crosswind 0.33 / 0.24 -> 0.73 / 0.59 (Landing's
# settings alone cost it 4 / 6 points in still air). The full-state LQR: see
# FULL_STATE_WIND_TAU. `python -m baselines.wind`.
WIND_DESIGN: dict[str, tuple[float, float, float]] = {
    "Landing": (20.0, 0.1, 3.0), "ForcedLanding": (20.0, 0.1, 3.0)}
# The tasks whose LQR + EKF take the air-relative body velocities with the filter's own
# horizontal wind estimate (it converges in about 5 s) instead of the 20 s lag of the
# difference between the inertial velocity and the air data: ForcedLanding's energy plan
# flies airspeeds in the wind it estimates, and with the lag's slow start the airspeed
# flown and the plan's disagree for the first 20-30 s (validation, 100 cases per level,
# light / moderate, an 8 m/s headwind: 51 / 43 % with the lag, 89 / 69 % with the
# filter's estimate). Landing keeps its lag: its filter sees the wind plus the heading
# offset's share, and with that estimate it landed 97 / 85 % in still air, 92 / 69 % in
# the headwind, 24 / 27 % in a 5 m/s tailwind and 84 / 70 % in a 6 m/s crosswind, against
# the lag's 97 / 86, 88 / 78, 76 / 41 and 96 / 88 %.
FILTER_AIR_WIND = ("ForcedLanding",)
# The full-state LQR's lag (wind_tau, s) where it flies the wind design: on ForcedLanding
# the gains on the air-relative velocities and the energy plan in the lagged wind
# (validation, 100 cases per level, light / moderate, still-air design -> this: still air
# 87 / 58 -> 88 / 57 %, 8 m/s headwind 46 / 26 -> 85 / 70, 5 m/s tailwind 13 / 14 ->
# 52 / 34, 6 m/s crosswind 28 / 30 -> 73 / 54 %). Landing's full-state LQR lost in still
# air with it (96 / 91 -> 94 / 80 %) and keeps the still-air design.
FULL_STATE_WIND_TAU: dict[str, float] = {"ForcedLanding": 20.0}

# The wind's random walk (m/s per s) and its initial uncertainty (m/s). The vertical
# wind is estimated (the sink rate is inertial, the angle of attack air-relative: a
# vertical gust is their difference); on the Landing validation cases it lifts the
# moderate-turbulence success from 30 to 52-55 %. The horizontal wind is held at zero:
# the observed heading is relative to the episode's reference heading, unknown to the
# filter, and in straight flight a heading offset and a crosswind explain the GPS track
# equally; estimating it broke Recovery (random reference headings) and did not help
# Landing in still air (WIND_DESIGN estimates it for Landing in a steady wind: the
# estimate is then the wind plus the heading offset's share of the airspeed, the wind
# the filter's model can see, and the flight consistent with it; ForcedLanding's filter
# flies the true heading, known from the start's bearing to the mark, and sees the wind).
WIND_WALK = 0.0
WIND_INITIAL = 1e-3
WIND_WALK_DOWN = 3.0
WIND_INITIAL_DOWN = 1.0


class LQRController:
    """Gain-scheduled LQR SAS with task guidance (SB3 ``predict`` interface), for one
    aircraft or a batch.

    Parameters
    ----------
    task : {"Stabilize", "Recovery", "Landing", "ForcedLanding"}
    estimator : {"ekf", "none"}
        ``none``: the full-state variant (reads ``info["state"]`` via :meth:`update_info`).
    preset_name : str
        The preset the env flies; the design trims and linearises it.
    dt : float
        The env's control step, s (the design discretises at it).
    action_mode, controls, actuators, substeps, sensor_noise, radar_altimeter
        The env options of those names (see :class:`alsr_gym.envs.batch.EnvOptions`):
        the actions are formed for that mode and control subset, the design drives only
        those controls through those actuators, the EKF predicts with that many RK4 steps,
        weighs its measurements by that sensor noise and reads the radar altimeter where
        the env has one.
    guidance : LandingGuidance, optional
        The landing tasks' guidance constants (default :data:`GUIDANCE`).
    wind_tau, wind_walk, wind_initial : float, optional
        Flight in a steady wind (default: the task's :data:`WIND_DESIGN` with the EKF,
        :data:`FULL_STATE_WIND_TAU` without, 0 otherwise). ``wind_tau`` > 0: the gains
        act on the body velocities relative to the air mass (the inertial ones less a
        steady wind: the difference between them and the air data, low-passed over
        ``wind_tau`` s, or on the tasks of :data:`FILTER_AIR_WIND` the filter's
        horizontal estimate), and the Landing flare slows through the air by the
        tailwind (its limit is on the ground speed); 0 regulates the inertial body
        velocities, as in still air. ``wind_walk`` > 0 (EKF): the
        filter estimates the horizontal wind too, a random walk of that many m/s per
        second from ``wind_initial`` m/s of uncertainty; 0 estimates the vertical wind
        alone.

    :meth:`from_env` reads all of these from a made env. Raises ValueError for an option
    the env does not accept or a design the LQR cannot make (a control subset that cannot
    stabilise the task's regulated states).

    ``predict`` takes one observation (k,) or a batch (n, k): row i is aircraft i, with
    its own estimator and guidance state, restarted where ``episode_start[i]`` is set (or
    by :meth:`reset`, which restarts every row); a batch of another size starts afresh.

    ``reference_offset`` (None, or an (n, NZ) array for a batch of n rows) is added to
    the reference vector the gains act on, after the guidance made it (its columns the
    design states of :mod:`baselines.lqr`: u, v, w, p, q, r, bank, pitch, heading,
    altitude, cross-track position, rotor speed; SI): a hook for an agent that acts on
    the guidance rather than on the controls. Where the flare frees a state, its offset
    still applies.
    """

    batched = True

    def __init__(
        self,
        task: str,
        estimator: str = "ekf",
        preset_name: str = "alsr_av",
        dt: float = 0.02,
        *,
        action_mode: str = "delta",
        controls: tuple[str, ...] | None = None,
        actuators: bool = True,
        substeps: int = 1,
        sensor_noise: float = 1.0,
        radar_altimeter: bool = True,
        guidance: LandingGuidance | None = None,
        wind_tau: float | None = None,
        wind_walk: float | None = None,
        wind_initial: float | None = None,
    ) -> None:
        if estimator not in ("ekf", "none"):
            raise ValueError(f"estimator must be 'ekf' or 'none', got {estimator!r}")
        if task not in _GUIDANCE_FEATURES:
            raise ValueError(
                f"the LQR has a design and guidance for {sorted(_GUIDANCE_FEATURES)}, not "
                f"task {task!r}"
            )
        if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not dt > 0:
            raise ValueError(f"dt must be a positive number of seconds, got {dt!r}")
        if guidance is not None and not isinstance(guidance, LandingGuidance):
            raise TypeError(f"guidance must be a LandingGuidance, got {guidance!r}")
        design = (WIND_DESIGN.get(task, (0.0, 0.0, 0.0)) if estimator == "ekf"
                  else (FULL_STATE_WIND_TAU.get(task, 0.0), 0.0, 0.0))
        wind: list[float] = []
        for name, value, default in zip(("wind_tau", "wind_walk", "wind_initial"),
                                        (wind_tau, wind_walk, wind_initial), design,
                                        strict=True):
            if value is None:
                value = default
            elif (isinstance(value, bool) or not isinstance(value, (int, float))
                    or not math.isfinite(value) or value < 0):
                raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
            wind.append(float(value))
        wind_tau, wind_walk, wind_initial = wind
        opts = EnvOptions(
            task=task,
            preset=preset_name,
            control_rate=1.0 / dt,
            substeps=substeps,
            action_mode=action_mode,
            controls=None if controls is None else tuple(controls),
            actuators=actuators,
            sensor_noise=sensor_noise,
            radar_altimeter=radar_altimeter,
        )
        self.task = task
        self.options = opts
        self.wind_tau = float(wind_tau)
        # the filter estimates the horizontal wind (the engine-out plan's wind, wind_plan)
        self._ekf_wind = estimator == "ekf" and wind_walk > 0
        self._heading_from_mark = estimator == "ekf" and task == "ForcedLanding"
        # the body velocities relative to the air: less the filter's horizontal wind
        # estimate (FILTER_AIR_WIND), else less the lagged one
        self._air_from_filter = self._ekf_wind and task in FILTER_AIR_WIND
        self.controls = opts.control_indices
        self.sched = schedule(
            task, preset_name, dt, None if controls is None else self.controls, actuators
        )
        # the engine-out flare has its own gains (the height regulated)
        self.sched_flare = (
            schedule(FLARE, preset_name, dt, None if controls is None else self.controls,
                     actuators)
            if task == "ForcedLanding" else None
        )
        self.guidance = guidance or GUIDANCE.get(task, LandingGuidance())
        # ForcedLanding's design points are power-off glides: their ratios (horizontal over
        # vertical speed) at the design speeds, for the engine-out approach (increasing up
        # to their best); the powered tasks' trims have none
        self._glide_ratio = self._glide_speed = np.zeros(0)
        if task == "ForcedLanding":
            vel = ned_velocity_batch(np.stack([p.x_trim for p in self.sched.points]))
            ratio = np.hypot(vel[:, 0], vel[:, 1]) / np.maximum(vel[:, 2], 1e-6)
            best = int(np.argmax(ratio))
            self._glide_ratio = ratio[: best + 1]
            self._glide_speed = self.sched.speeds[: best + 1]
        self.observation = observation_scaling(opts)
        # the task features the guidance reads, by name (the measured sink rate is one)
        self._sink = self.observation.feature_index("sink rate")
        self._feature = {
            name: self.observation.feature_index(name) for name in _GUIDANCE_FEATURES[task]
        }
        # the ground speed and radar height, where the task observes them
        names = self.observation.feature_names
        self._gspeed = names.index("ground speed") if "ground speed" in names else None
        self._radar = names.index("radar height") if "radar height" in names else None
        self.actions = action_scaling(opts)
        self.dt = dt
        self.nominal_omega = preset(preset_name).rotor.nominal_speed
        sensors = sensor_model(opts)
        self._radar_range = sensors.radar.max_range
        self.estimator = (
            StateEstimator(preset_name, dt, sensors, substeps,
                           radar=self._radar is not None and radar_altimeter,
                           ground_speed=self._gspeed is not None, wind_walk=wind_walk,
                           wind_initial=wind_initial)
            if estimator == "ekf"
            else None
        )
        self.name = "LQR + EKF" if estimator == "ekf" else "LQR (full state)"
        self.reference_offset: np.ndarray | None = None
        self._resize(0)

    @classmethod
    def for_task(
        cls, task: str, estimator: str = "ekf", preset_name: str = "alsr_av"
    ) -> LQRController:
        return cls(task, estimator, preset_name=preset_name)

    @classmethod
    def from_env(cls, env: Any, estimator: str = "ekf") -> LQRController:
        """The controller for a made env: its task, preset, control rate, substeps, action
        mode, control subset, actuators, sensor noise and radar altimeter.

        Parameters
        ----------
        env : gymnasium.Env or EnvOptions
            ``gym.make("ALSR/...", ...)``, possibly wrapped by wrappers that keep its
            observations and actions (the time limit, the checkers, episode statistics),
            or its options (``env.unwrapped.options``; a vector env's options
            ``venv.options`` give the controller of all its envs, one row each).
        estimator : {"ekf", "none"}

        Raises
        ------
        TypeError
            ``env`` is not an ALSR env.
        ValueError
            A vector env object (pass its ``options``), a wrapper that changes the
            observations or actions, or a design the LQR cannot make.
        """
        import gymnasium as gym

        opts = env_options(env)
        if not isinstance(env, EnvOptions):
            n = getattr(env, "num_envs", getattr(getattr(env, "unwrapped", None), "num_envs", 1))
            if n != 1:
                raise ValueError(
                    f"LQRController.from_env: a vector env of {n} envs; build the controller "
                    "of all its envs from its options, LQRController.from_env(venv.options), "
                    "and call predict on the batch of observations"
                )
            e = env
            while isinstance(e, gym.Wrapper):
                if isinstance(e, (gym.ObservationWrapper, gym.ActionWrapper)) or (
                    e.observation_space != e.env.observation_space
                    or e.action_space != e.env.action_space
                ):
                    raise ValueError(
                        f"LQRController.from_env: the wrapper {type(e).__name__} changes the "
                        "observations or actions; the LQR reads and writes the ALSR env's "
                        "own (wrap the controller instead, or pass env.unwrapped)"
                    )
                e = e.env
        try:
            return cls(
                opts.task,
                estimator,
                opts.preset,
                opts.dt,
                action_mode=opts.action_mode,
                controls=opts.controls,
                actuators=opts.actuators,
                substeps=opts.substeps,
                sensor_noise=opts.sensor_noise,
                radar_altimeter=opts.radar_altimeter,
            )
        except ValueError as err:
            raise ValueError(f"LQRController.from_env: {err}") from None

    # ------------------------------------------------------------------ state
    def _resize(self, n: int) -> None:
        self._n = n
        self._started = np.zeros(n, dtype=np.bool_)
        self._u_env_trim = np.zeros((n, 7))
        self._flaring = np.zeros(n, dtype=np.bool_)
        self._flare_t = np.zeros(n)  # s since the flare started
        self._flare_h = np.zeros(n)  # the flare's height reference
        self._flare_tau = np.ones(n)  # its time constant
        self._pitch_offset = np.zeros(n)
        self._flare_theta = np.zeros(n)  # the attitude flare's pitch at its start
        self._h_agl = np.zeros(n)  # the height above the ground the guidance used
        self._cushion_t = np.zeros(n)  # s since the cushion started
        self._psi_offset = np.zeros(n)
        self._mark_heading = np.zeros(n)  # ForcedLanding: the start's heading (on the mark)
        self._wind = np.zeros((n, 3))  # the steady wind (north, east, down; heading frame)
        # the engine-out approach plan (ForcedLanding)
        self._started_plan = np.zeros(n, dtype=np.bool_)
        self._speed_started = np.zeros(n, dtype=np.bool_)
        self._v_cmd = np.zeros(n)
        self._plan_speed = np.zeros(n)
        self._plan_slope = np.zeros(n)
        self._plan_cross = np.zeros(n)
        self._plan_to_go = np.ones(n)
        self._plan_bearing = np.zeros(n)  # the bearing to the mark at the start (psi = 0)
        self._plan_side = np.ones(n)  # the side path stretching turns to
        self._psi_cmd = np.zeros(n)  # the heading reference (held in the flare)
        self._psi_rate = np.zeros(n)  # the coordinated turn's heading rate
        self._bank = np.zeros(n)  # and its bank
        self._omega_off = np.zeros(n)  # the rotor-speed reference's offset (rad/s)
        self._stretching = np.zeros(n, dtype=np.bool_)  # on the path-stretching leg
        self._weave_side = np.ones(n)  # the side the S-turn swings to next
        self._holding = np.zeros(n, dtype=np.bool_)  # wings level, the heading held
        self._true_state: np.ndarray | None = None
        if self.estimator is not None:
            self.estimator.resize(n)

    def reset(self) -> None:
        """Restart every row (the next ``predict`` starts new episodes)."""
        self._started[:] = False
        self._flaring[:] = False
        self._started_plan[:] = False
        self._speed_started[:] = False
        self._true_state = None

    def update_info(self, info: dict[str, Any]) -> None:
        """Receives each step's info; the full-state variant reads ``info["state"]``
        ((13,) or (n, 13))."""
        self._true_state = np.atleast_2d(np.asarray(info["state"], dtype=float))

    # ------------------------------------------------------------------ helpers
    def _measurements(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                      np.ndarray]:
        """(z (n, 16), actuator positions (n, 7), features (n, 6), radar return (n,))."""
        y, act, feat = self.observation.decode(obs)
        n = len(obs)
        # the measured sink rate, ground speed and radar sit among the task features
        gs = feat[:, self._gspeed] if self._gspeed is not None else np.zeros(n)
        radar = feat[:, self._radar] if self._radar is not None else np.zeros(n)
        ok = (radar < self._radar_range - 0.5) if self._radar is not None else np.zeros(n, bool)
        z = np.column_stack([y, feat[:, self._sink], gs, radar])
        return z, act, feat, ok

    def _state(self, z: np.ndarray, act: np.ndarray, new: np.ndarray,
               radar_ok: np.ndarray) -> np.ndarray:
        if self.estimator is None:
            if self._true_state is None or len(self._true_state) != self._n:
                raise RuntimeError("the full-state LQR needs update_info(info) each step")
            x = self._true_state.copy()
            # the controller works with the heading relative to the reference, as observed
            x[:, S.PSI] = np.where(new, z[:, 6], x[:, S.PSI] - self._psi_offset)
            return x
        est = self.estimator
        x = np.empty((self._n, 13))
        rows_new, rows_old = np.flatnonzero(new), np.flatnonzero(~new)
        if len(rows_new):
            est.reset(rows_new, z[rows_new])
            x[rows_new] = est.x[rows_new, :13]
        if len(rows_old):
            x[rows_old] = est.step(rows_old, z[rows_old], act[rows_old], radar_ok[rows_old])
        return x

    def _filter_wind(self) -> np.ndarray:
        """The filter's horizontal wind estimate (n, 3) in the heading frame (north and
        east of the filter's frame turned by the start's heading where it flies the true
        one, ``_mark_heading``, zero elsewhere; down 0)."""
        assert self.estimator is not None
        north, east = wind_components(self.estimator.x[:, 13:16], self._mark_heading)
        return np.column_stack([north, east, np.zeros(self._n)])

    def _air_relative(self, x: np.ndarray, z: np.ndarray, new: np.ndarray) -> np.ndarray:
        """The states with the body velocities relative to the air mass: the inertial ones
        less the steady wind, the difference between them and the air data (V, alpha,
        beta) low-passed over ``wind_tau`` s in the heading frame (restarted at each
        episode's first step)."""
        v, a, b = z[:, 0], z[:, 1], z[:, 2]
        air = np.column_stack([v * np.cos(a) * np.cos(b), v * np.sin(b),
                               v * np.sin(a) * np.cos(b)])
        rot = body_to_ned(x)
        w = np.einsum("nij,nj->ni", rot, x[:, :3] - air)
        # from the first step's difference (zero with the EKF, which starts from the air
        # data), a first-order lag: a running mean of the samples instead follows the
        # turbulence of the first seconds (the LQR + EKF on Landing without the filter's
        # horizontal wind, moderate turbulence, still air, 100 validation cases: 0.77
        # against this lag's 0.85 and the still-air design's 0.88)
        k = min(self.dt / self.wind_tau, 1.0)
        self._wind = np.where(new[:, None], w, self._wind + k * (w - self._wind))
        wind = self._wind
        if self._air_from_filter:
            wind = self._filter_wind()
            wind[:, 2] = self._wind[:, 2]
        out = x.copy()
        out[:, :3] -= np.einsum("nji,nj->ni", rot, wind)
        return out

    def _references(
        self, x: np.ndarray, z: np.ndarray, feat: np.ndarray, radar_ok: np.ndarray
    ) -> tuple[np.ndarray, ...]:
        """(V_ref, h_ref, psi_ref, y_ref, omega_ref), each (n,)."""
        n = self._n
        h = -x[:, S.ZE]
        omega = np.full(n, self.nominal_omega)
        zero = np.zeros(n)
        if self.task == "Stabilize":
            v_ref = z[:, 0] - feat[:, self._feature["V - V_ref"]]
            h_ref = z[:, 11] - feat[:, self._feature["h - h_ref"]]
            return v_ref, h_ref, zero, x[:, S.YE], omega
        if self.task == "Recovery":
            v = np.linalg.norm(x[:, :3], axis=1)
            return np.clip(v, 38.0, 70.0), h, x[:, S.PSI], x[:, S.YE], omega
        # landing: the approach path to the mark, then the flare
        g = self.guidance
        to_go = feat[:, self._feature["distance to go (north)"]]
        # the height above the ground: the radar's (slant range levelled) where it has a
        # return, else the estimate's
        level = np.cos(x[:, S.PHI]) * np.cos(x[:, S.THETA])
        h_agl = h if self.estimator is None else np.where(
            radar_ok, feat[:, self._feature["radar height"]] * level, h
        )
        self._h_agl = h_agl
        sink = np.maximum(z[:, 13], 1e-3)
        ttd = h_agl / sink
        start = ~self._flaring & ((h_agl <= g.flare_height) | (ttd <= g.flare_time))
        if start.any():
            self._flaring |= start
            self._flare_t[start] = 0.0
            self._flare_h[start] = h_agl[start]
            self._flare_tau[start] = np.maximum(ttd[start], g.flare_tau_min)
            self._flare_theta[start] = x[start, S.THETA]
        fl = self._flaring
        ramp = np.clip(self._flare_t / g.flare_ramp, 0.0, 1.0) if g.flare_ramp > 0 else 1.0
        if g.flare_rate > 0:
            # the attitude flare: the pitch reference itself (predict sets it absolute),
            # plus flare_sink_gain times the sink above a constant time-to-touchdown
            # profile (height / flare_tau_min), within the tail and nose limits
            theta = np.minimum(self._flare_theta + g.flare_rate * self._flare_t,
                               np.maximum(g.flare_pitch, self._flare_theta))
            if g.flare_sink_gain > 0:
                excess = sink - np.maximum(h_agl, 0.0) / g.flare_tau_min
                theta = np.clip(theta + g.flare_sink_gain * excess, -10 * _DEG, 20 * _DEG)
            self._pitch_offset = np.where(fl, theta, 0.0)
        else:
            self._pitch_offset = np.where(fl, ramp * g.flare_pitch, 0.0)
        if g.put_down_pitch > 0:
            # the mark's distance ahead along the heading: x's heading is relative to the
            # start's bearing to the mark where the filter flies the true one, else to
            # the episode's reference (the full-state LQR: its true offset)
            cross = (feat[:, self._feature["cross-track error"]]
                     if "cross-track error" in self._feature else zero)
            psi = x[:, S.PSI] + (self._mark_heading if self._heading_from_mark
                                 else self._psi_offset)
            ahead = to_go * np.cos(psi) + cross * np.sin(psi)
            put = fl & (h_agl < g.put_down_height) & (ahead < g.put_down_distance)
            if g.put_down_tailwind > 0:
                put &= z[:, 14] - z[:, 0] < g.put_down_tailwind
            self._pitch_offset = np.where(put, self._pitch_offset - g.put_down_pitch,
                                          self._pitch_offset)
        if self.task == "ForcedLanding":
            approach, slope, y_path, psi_ref = self._glide_plan(x, to_go, h, feat, sink)
        else:
            psi_ref = zero
            approach, y_path = np.full(n, g.approach_speed), zero
            slope = np.full(n, math.tan(GLIDE))
        if g.speed_rate > 0:
            # from the airspeed at the start towards the approach speed, rate-limited
            new = ~self._speed_started
            self._v_cmd[new] = z[new, 0]
            self._speed_started[:] = True
            step = g.speed_rate * self.dt
            self._v_cmd = self._v_cmd + np.clip(approach - self._v_cmd, -step, step)
            approach = self._v_cmd
        if g.flare_rate > 0:
            v_ref = np.where(fl, z[:, 0], approach)  # the attitude flare: the speed flown
        else:
            flare_speed = g.flare_speed
            if self.wind_tau > 0:
                # in a tailwind, as much slower through the air: the touchdown's limit is
                # on the ground speed
                tail, _ = wind_components(self._wind, x[:, S.PSI])
                flare_speed = g.flare_speed - np.maximum(tail, 0.0)
            v_ref = np.where(fl, approach + ramp * (flare_speed - approach), approach)
        # the approach path aims short of the mark by the flare's float
        h_path = np.maximum(slope * np.maximum(to_go - g.aim_short, 0.0)
                            + g.flare_height * 0.5, g.flare_height * 0.5)
        # the flare's height reference, one step along its exponential
        decay = np.exp(-self.dt / self._flare_tau)
        self._flare_h = np.where(fl, g.flare_target + (self._flare_h - g.flare_target) * decay,
                                 self._flare_h)
        self._flare_t = np.where(fl, self._flare_t + self.dt, self._flare_t)
        # the controller regulates its own height estimate: shift the flare's reference
        # by the estimate's offset from the measured height above the ground
        h_ref = np.where(fl, self._flare_h + (h - h_agl), h_path)
        if g.rotor_gain > 0:
            omega = omega + self._omega_off
        return v_ref, h_ref, psi_ref, y_path, omega

    def _glide_plan(
        self, x: np.ndarray, to_go: np.ndarray, h: np.ndarray, feat: np.ndarray,
        sink: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The engine-out approach of each row: (glide speed, path slope, cross-track
        reference y_e, heading reference). Energy guidance: at every step, the glide ratio
        that reaches the aim point from here (clipped to what the power-off trims reach)
        and the speed whose trimmed glide has it; laterally, the straight line from the
        start to the mark, or (``stretch_angle`` > 0) homing on the mark with the path
        stretched while even the glide at ``approach_speed`` would overshoot, and S-turns
        about the bearing to the mark (``weave_angle`` > 0) while still high after it."""
        g = self.guidance
        cross = feat[:, self._feature["cross-track error"]]
        new = ~self._started_plan
        if new.any():
            self._plan_cross[new] = cross[new]
            self._plan_to_go[new] = np.maximum(to_go[new], 1.0)
            self._plan_bearing[new] = np.arctan2(cross[new], to_go[new])
            self._plan_side[new] = np.where(cross[new] > 0.0, -1.0, 1.0)
            self._psi_cmd[new] = 0.0
            self._psi_rate[new] = 0.0
            self._bank[new] = 0.0
            self._stretching[new] = True
            self._weave_side[new] = -self._plan_side[new]
            self._holding[new] = False
            self._started_plan[new] = True
        lo, hi = self._glide_ratio[0], self._glide_ratio[-1]
        in_wind = g.wind_plan > 0 and (self._ekf_wind or self.wind_tau > 0)
        if g.stretch_angle > 0:
            dist = np.hypot(to_go, cross)
            # the energy height over the approach glide: the speed above approach_speed
            # is height the glide still has to lose
            v = np.maximum(np.linalg.norm(x[:, :3], axis=1), 1.0)
            h_energy = h + (v**2 - g.approach_speed**2) / (2 * 9.81)
            # the bearing to the mark, relative to the start's heading reference
            bearing = np.arctan2(cross, to_go) - self._plan_bearing
            if in_wind:
                # the wind: the filter's horizontal estimate where it makes one, else the
                # lagged difference between the inertial velocity and the air data
                wind = g.wind_plan * (self._filter_wind() if self._ekf_wind else self._wind)
                # the glides' ratios over the ground towards the mark, in the wind
                table = np.maximum.accumulate(ground_glide_ratios(
                    self._glide_speed, self._glide_ratio, wind, bearing), axis=1)
                lo, hi = table[:, 0], table[:, -1]
            ratio = np.clip((dist - g.aim_short) / np.maximum(h_energy - g.flare_height, 1.0),
                            lo, hi)
            speeds = self._glide_speed

            def ratio_at(speed: float | np.ndarray) -> np.ndarray | float:
                # the glide ratio at one speed for every row, or at each row's own
                if not in_wind:
                    return np.interp(speed, speeds, self._glide_ratio)
                k = np.clip(np.searchsorted(speeds, speed) - 1, 0, len(speeds) - 2)
                f = np.clip((speed - speeds[k]) / (speeds[k + 1] - speeds[k]), 0, 1)
                rows = np.arange(len(table))
                return table[rows, k] + f * (table[rows, k + 1] - table[rows, k])

            def heading_for(track: np.ndarray) -> np.ndarray:
                # the heading whose track is ``track``: crabbed into the cross wind
                if not in_wind:
                    return track
                _, across = wind_components(wind, track)
                return track - np.arcsin(np.clip(across / v, -0.5, 0.5))

            reach = ratio_at(g.stretch_speed or g.approach_speed)
            if in_wind:
                # a tailwind does not lengthen the stretch (the turn back ends it closer to
                # the mark than its still-air reach counts; chosen on the validation split)
                reach = np.minimum(reach, np.interp(g.stretch_speed or g.approach_speed,
                                                    speeds, self._glide_ratio))
            # the turn back to the mark takes |heading error| / turn_rate, at the sink of
            # the glide: end the stretch when the glide reaches from where that turn ends
            back = np.abs(_wrap(bearing - x[:, S.PSI]))
            # (half of it lost: the turn still closes on the mark); once ended, a stretch
            # restarts only on the bearing and clearly short of the reach
            h_turn = h_energy - g.flare_height - 0.5 * sink * back / g.turn_rate
            after = (dist - g.aim_short) / np.maximum(h_turn, 1.0)
            again = (ratio <= reach - 0.2) & (back < 10 * _DEG)
            stretch = (h > g.stretch_floor) & (after <= reach) & (self._stretching | again)
            self._stretching = stretch
            # the stretching leg is stretch_angle off the bearing to the mark
            want = bearing + np.where(stretch, self._plan_side * g.stretch_angle, 0.0)
            want = heading_for(want)
            if g.weave_angle > 0:
                # S-turns while still high off the stretch: the side flips once the
                # heading is within 3 deg of its swing
                r_floor = ratio_at(g.approach_speed)
                high = ((dist - g.aim_short) / np.maximum(h_energy - g.flare_height, 1.0)
                        < r_floor - g.weave_margin)
                weave = ~stretch & high & (h > g.weave_floor)
                swing = heading_for(bearing + self._weave_side * g.weave_angle)
                flip = weave & (np.abs(_wrap(swing - x[:, S.PSI])) < 3 * _DEG)
                self._weave_side = np.where(flip, -self._weave_side, self._weave_side)
                want = np.where(weave, heading_for(bearing + self._weave_side * g.weave_angle),
                                want)
            # an outer loop on the heading: a coordinated turn's bank, proportional to the
            # heading error, at most the bank of a turn at turn_rate, moving 10 deg/s at
            # most; wings level in the flare, its heading held from its start
            psi = x[:, S.PSI]
            err = _wrap(want - psi)
            most = np.arctan(v * g.turn_rate / 9.81)
            if g.turn_back_rate > 0:
                turning_back = ~stretch & (np.abs(err) > g.turn_back_error)
                most = np.where(turning_back, np.arctan(v * g.turn_back_rate / 9.81), most)
            # wings level from final_height down (no turn near the ground)
            level = self._flaring | (h < g.final_height)
            bank = np.where(level, 0.0, np.clip(1.5 * err, -most, most))
            db = 10 * _DEG * self.dt
            self._bank = self._bank + np.clip(bank - self._bank, -db, db)
            self._psi_rate = 9.81 * np.tan(self._bank) / v
            hold = level & (np.abs(self._bank) < 1e-9)
            self._psi_cmd = np.where(hold & self._holding, self._psi_cmd, psi)
            self._holding = hold
            psi_ref = self._psi_cmd
            y_path = x[:, S.YE]  # homing: no cross-track loop
        else:
            ratio = np.clip((to_go - g.aim_short) / np.maximum(h, 1.0), lo, hi)
        # no slower than approach_speed, nor than dive_speed below dive_height: the flare
        # needs the speed it trades for lift
        floor = np.where(h < g.dive_height, g.dive_speed, g.approach_speed)
        if g.stretch_angle > 0 and in_wind:
            # in a tailwind as much slower through the air (the touchdown's limit is on
            # the ground speed)
            tail, _ = wind_components(wind, bearing)
            floor = floor - np.maximum(tail, 0.0)
        glide = (_rows_interp(ratio, table, self._glide_speed)
                 if g.stretch_angle > 0 and in_wind
                 else np.interp(ratio, self._glide_ratio, self._glide_speed))
        speed = np.minimum(np.maximum(glide, floor), np.maximum(g.speed_max, floor))
        if g.stretch_angle <= 0:
            # the cross-track error shrinks in proportion to the distance to go
            wanted = self._plan_cross * np.clip(to_go / self._plan_to_go, 0.0, 1.0)
            y_path = x[:, S.YE] + cross - wanted
            psi_ref = np.zeros(self._n)
        if g.rotor_gain > 0 and g.stretch_angle > 0:
            # the rotor-speed lever: the glide ratio the aim point needs against the one
            # the chosen speed flies (over the ground towards the mark, in the wind plan)
            need = (dist - g.aim_short) / np.maximum(h_energy - g.flare_height, 1.0)
            flown = ratio_at(speed)
            want = np.where(stretch | self._flaring, 0.0,
                            np.clip(g.rotor_gain * (flown - need), -g.rotor_span, g.rotor_span))
            step = g.rotor_rate * self.dt
            self._omega_off = np.where(new, 0.0, self._omega_off
                                       + np.clip(want - self._omega_off, -step, step))
        return speed, 1.0 / ratio, y_path, psi_ref

    # -------------------------------------------------------------- interface
    def predict(
        self,
        obs: np.ndarray,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        obs = np.asarray(obs, dtype=float)
        single = obs.ndim == 1
        obs2 = np.atleast_2d(obs)
        n = len(obs2)
        if n != self._n:
            true = self._true_state
            self._resize(n)
            self._true_state = true
        if episode_start is not None:
            restart = np.broadcast_to(np.asarray(episode_start, dtype=np.bool_), (n,))
            self._started &= ~restart
            self._flaring &= ~restart
            self._started_plan &= ~restart
            self._speed_started &= ~restart
        z, act, feat, radar_ok = self._measurements(obs2)
        new = ~self._started
        if new.any():
            self._u_env_trim[new] = act[new]
            if self._true_state is not None and len(self._true_state) == n:
                self._psi_offset[new] = self._true_state[new, S.PSI] - z[new, 6]
        if self._heading_from_mark:
            # the engine-out start heads for the mark: its bearing at the first step is the
            # reference the observed heading is relative to, so the filter flies the true
            # heading, consistent with the GPS track (else a wind estimate takes up the
            # offset's share of the airspeed across the track, turning with the heading)
            to_go = feat[:, self._feature["distance to go (north)"]]
            cross = feat[:, self._feature["cross-track error"]]
            self._mark_heading[new] = np.arctan2(cross[new], to_go[new])
            z = z.copy()
            z[:, 6] += self._mark_heading
            x = self._state(z, act, new, radar_ok)
            x[:, S.PSI] -= self._mark_heading
            z[:, 6] -= self._mark_heading
        else:
            x = self._state(z, act, new, radar_ok)
        if self.wind_tau > 0:
            x = self._air_relative(x, z, new)
        self._started[:] = True
        v_ref, h_ref, psi_ref, y_ref, om_ref = self._references(x, z, feat, radar_ok)
        k, x_trim, u_trim = self.sched.at_many(v_ref)
        if self.sched_flare is not None and self._flaring.any():
            k_flare, _, _ = self.sched_flare.at_many(v_ref)
            k = np.where(self._flaring[:, None, None], k_flare, k)
        zs = x[:, _IDX] * _SIGN
        z_ref = x_trim[:, _IDX] * _SIGN
        z_ref[:, 8] = psi_ref  # heading
        if self.task == "ForcedLanding" and self.guidance.stretch_angle > 0:
            # the commanded turn, coordinated: its bank and yaw rate
            bank = self._bank
            z_ref[:, 6] = bank
            cos_theta = np.cos(x[:, S.THETA])
            z_ref[:, 4] = self._psi_rate * np.sin(bank) * cos_theta
            z_ref[:, 5] = self._psi_rate * np.cos(bank) * cos_theta
        z_ref[:, 9] = h_ref  # altitude
        z_ref[:, 10] = y_ref  # cross-track position
        z_ref[:, 11] = om_ref
        v_min = float(self.sched.speeds[0])
        # slower than the slowest trim: a speed offset
        z_ref[:, 0] += np.minimum(v_ref - v_min, 0.0)
        if self.task in GUIDANCE and self.guidance.flare_rate > 0:
            # the attitude flare: its pitch reference; the speed, vertical speed, heading,
            # height and rotor speed free (their errors zero), at the trim of the airspeed
            # flown
            fl = self._flaring
            z_ref[:, 7] = np.where(fl, self._pitch_offset, z_ref[:, 7])
            for col in (0, 2, 8, 9, 11):  # and the heading: wings level, not on course
                z_ref[:, col] = np.where(fl, zs[:, col], z_ref[:, col])
            # the cushion: below cushion_height the collective rises by flare_collective
            # over flare_ramp s, spending the rotor's energy (its speed left free) on thrust
            if self.guidance.flare_collective:
                g = self.guidance
                low = fl & (self._h_agl < g.cushion_height)
                self._cushion_t = np.where(low, self._cushion_t + self.dt, 0.0)
                rise = (np.clip(self._cushion_t / g.flare_ramp, 0.0, 1.0) if g.flare_ramp > 0
                        else low.astype(float))
                u_trim = u_trim.copy()
                u_trim[:, C.THETA0] += rise * g.flare_collective
        elif self.task in GUIDANCE:
            z_ref[:, 7] += self._pitch_offset  # nose up in the flare
        if self.task == "ForcedLanding" and self.guidance.rotor_collective:
            u_trim = u_trim.copy()
            u_trim[:, C.THETA0] += np.where(self._flaring, 0.0,
                                            self.guidance.rotor_collective * self._omega_off)
        if self.reference_offset is not None:
            off = np.asarray(self.reference_offset, dtype=float)
            if off.shape != z_ref.shape or not np.isfinite(off).all():
                raise ValueError(f"reference_offset must be a finite array of shape "
                                 f"{z_ref.shape}, got shape {off.shape}")
            z_ref = z_ref + off
        dz = zs - z_ref
        dz[:, 8] = _wrap(dz[:, 8])
        limits = ATTITUDE_ERROR_LIMIT.get(self.task)
        if limits is not None:
            # the bank and pitch errors the SAS acts on are saturated (see the constant)
            dz[:, 6] = np.clip(dz[:, 6], -limits[0], limits[0])
            dz[:, 7] = np.clip(dz[:, 7], -limits[1], limits[1])
        da = act - u_trim
        cmd = u_trim - np.einsum("nij,nj->ni", k, np.concatenate([dz, da], axis=1))
        if self.task == "Recovery":
            # rotor-speed protection: less collective spins the rotor up
            low = x[:, S.OMEGA] < 0.9 * self.nominal_omega
            cap = u_trim[:, C.THETA0] - 2 * _DEG
            cmd[:, C.THETA0] = np.where(low, np.minimum(cmd[:, C.THETA0], cap),
                                        cmd[:, C.THETA0])
        # delta mode: about the episode's trim, as the actuators sat at the start
        action = np.clip(self.actions.encode(cmd, self._u_env_trim), -1.0, 1.0)
        action = action.astype(np.float32)
        return (action[0] if single else action), state


__all__ = ["ATTITUDE_ERROR_LIMIT", "FILTER_AIR_WIND", "FULL_STATE_WIND_TAU", "GUIDANCE", "NZ",
           "WIND_DESIGN", "LQRController", "LandingGuidance", "StateEstimator", "body_to_ned",
           "ekf_predict_update", "ground_glide_ratios", "wind_components"]
