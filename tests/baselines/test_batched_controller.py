"""The batched LQR + EKF: its filter against filterpy's, its Jacobians against the
model's linearisation, its rows against one controller per aircraft, and the batched
evaluation against the one-episode-at-a-time runner."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("filterpy")

import alsr_gym  # noqa: F401  (registers the ids)
from alsr_gym.analysis import linearize, trim
from alsr_gym.envs import evaluation_set
from alsr_gym.envs.flight import ned_velocity
from alsr_gym.evaluation import ZeroPolicy, evaluate, evaluate_batch, run_episode
from alsr_gym.params import preset
from baselines.controller import (
    N_EKF,
    LQRController,
    StateEstimator,
    ekf_predict_update,
    ned_velocity_batch,
)
from baselines.lqr import schedule

SET = {"set_version": "v1", "split": "validation"}


def test_ekf_predict_update_is_filterpys() -> None:
    """The compiled covariance prediction and sequential Joseph update equal filterpy's
    ExtendedKalmanFilter predict (covariance) and update on random filters with a
    diagonal R (nonlinear measurement given by its value and Jacobian), an uninformative
    measurement (a zero row of H) included."""
    from filterpy.kalman import ExtendedKalmanFilter

    rng = np.random.default_rng(3)
    m, nx, nz = 4, 6, 5
    a = rng.normal(size=(m, nx, nx))
    ps = a @ a.transpose(0, 2, 1) + nx * np.eye(nx)
    phis = np.eye(nx) + 0.1 * rng.normal(size=(m, nx, nx))
    b = rng.normal(size=(nx, nx))
    q = 0.01 * (b @ b.T)
    rs = rng.uniform(0.2, 2.0, size=(m, nz))
    xs, zs, hxs = rng.normal(size=(m, nx)), rng.normal(size=(m, nz)), rng.normal(size=(m, nz))
    hs = rng.normal(size=(m, nz, nx))
    hs[1, 2] = 0.0  # filter 1's third measurement says nothing
    zs[1, 2] = hxs[1, 2] = 0.0
    x, p = ekf_predict_update(xs, ps, phis, q, zs, hxs, hs, rs)
    for i in range(m):
        kf = ExtendedKalmanFilter(dim_x=nx, dim_z=nz)
        kf.x, kf.P, kf.F, kf.Q, kf.R = np.zeros(nx), ps[i].copy(), phis[i], q, np.diag(rs[i])
        kf.predict()
        kf.x = xs[i].copy()  # the state's prediction is the model's, not F x
        kf.update(zs[i], HJacobian=lambda _x, i=i: hs[i], Hx=lambda _x, i=i: hxs[i])
        np.testing.assert_allclose(x[i], kf.x, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(p[i], kf.P, rtol=1e-9, atol=1e-12)
    # and the test can fail: without the prediction the covariance is another
    _, p2 = ekf_predict_update(xs, ps, np.tile(np.eye(nx), (m, 1, 1)), q, zs, hxs, hs, rs)
    assert np.max(np.abs(p2 - p)) > 1e-3
    with pytest.raises(ValueError, match="do not agree"):
        ekf_predict_update(xs, ps, phis, q, zs, hxs, hs, rs[:, :-1])


def test_ekf_jacobians_are_the_models_linearisation() -> None:
    """In still air the filter's state and output Jacobians are linearize's A and C
    (the aircraft's 13 states), and the wind enters the air data with the opposite sign
    of the body velocity it stands in for."""
    params = preset("alsr_av")
    tr = trim(params, 45.0, -7 * math.pi / 180).raise_if_failed()
    est = StateEstimator("alsr_av", 0.02)
    x = np.zeros((1, N_EKF))
    x[0, :13] = tr.x
    f, h = est.jacobians(x, tr.u[None, :])
    lin = linearize(tr.x, tr.u, params)
    np.testing.assert_allclose(f[0, :13, :13], lin.A, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(h[0, :13, :13], lin.C, rtol=1e-5, atol=1e-6)
    assert np.all(f[0, 13:] == 0.0)  # the wind is a random walk
    # a down wind of dw changes the airspeed as a body velocity change of -R^T [0 0 dw]
    th = tr.x[10]
    expected = -(-math.sin(th) * h[0, 0, 0] + math.cos(th) * h[0, 0, 2])
    assert h[0, 0, 15] == pytest.approx(expected, rel=1e-4)


def test_ned_velocity_batch_matches_the_cores() -> None:
    rng = np.random.default_rng(0)
    x = rng.normal(size=(20, 13)) * np.r_[30, 5, 5, 1, 1, 1, 100, 100, 100, 1, 0.5, 3, 10]
    got = ned_velocity_batch(x)
    for i in range(len(x)):
        np.testing.assert_allclose(got[i], ned_velocity(x[i]), rtol=1e-12, atol=1e-12)


def test_schedule_at_many_is_at() -> None:
    sched = schedule("Landing")
    speeds = np.array([20.0, 34.0, 40.5, 47.3, 60.0, 80.0])
    k, xt, ut = sched.at_many(speeds)
    for i, v in enumerate(speeds):
        k1, x1, u1 = sched.at(float(v))
        np.testing.assert_allclose(k[i], k1, rtol=0, atol=1e-14)
        np.testing.assert_allclose(xt[i], x1, rtol=0, atol=1e-12)
        np.testing.assert_allclose(ut[i], u1, rtol=0, atol=1e-14)


@pytest.mark.parametrize("task", ["Stabilize", "Recovery", "Landing", "ForcedLanding"])
@pytest.mark.parametrize("estimator", ["none", "ekf"])
def test_batched_rows_fly_as_one_controller_each(task: str, estimator: str) -> None:
    """A batch of aircraft flown by one controller (a row each, the batch refilled as
    episodes end) gives every case's episode exactly as one controller on one env."""
    one = evaluate(LQRController(task, estimator), task, "moderate", 4, **SET)
    batch = evaluate_batch(LQRController(task, estimator), task, "moderate", 4, **SET,
                           max_envs=3)
    for a, b in zip(one, batch, strict=True):
        assert a["success"] == b["success"] and a["steps"] == b["steps"]
        assert a["return"] == pytest.approx(b["return"], rel=1e-9, abs=1e-9)


def test_evaluate_batch_is_evaluate_for_open_loop() -> None:
    """The batched runner reproduces the serial one bit for bit (a stateless policy),
    at several levels at once and with fewer slots than cases."""
    for task in ("Recovery", "Landing"):
        one = (evaluate(ZeroPolicy(), task, "light", 5, **SET)
               + evaluate(ZeroPolicy(), task, "severe", 5, **SET))
        batch = evaluate_batch(ZeroPolicy(), task, ("light", "severe"), 5, **SET, max_envs=4)
        assert len(batch) == 10
        for a, b in zip(one, batch, strict=True):
            assert a.keys() == b.keys()
            for key in a:
                if isinstance(a[key], float) and math.isnan(a[key]):
                    assert math.isnan(b[key])
                else:
                    assert a[key] == b[key], key


def test_evaluate_batch_records_the_states_run_episode_records() -> None:
    """record=True: each case's true states, from the reset to the last step (steps + 1
    rows), as run_episode records them, with fewer slots than cases (a slot refilled)."""
    cases = evaluation_set("Recovery", "light", 3, "v1", "validation")
    env = gym.make("ALSR/Recovery-v1")
    one = [run_episode(env, ZeroPolicy(), s, o, record=True) for s, o in cases]
    batch = evaluate_batch(ZeroPolicy(), "Recovery", "light", 3, **SET, max_envs=2,
                           record=True)
    for a, b in zip(one, batch, strict=True):
        assert b["states"].shape == (b["steps"] + 1, 13)
        np.testing.assert_array_equal(a["states"], b["states"])
    assert "states" not in evaluate_batch(ZeroPolicy(), "Recovery", "light", 1, **SET)[0]


def test_evaluate_batch_refuses_a_one_at_a_time_controller() -> None:
    class Single:
        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            return np.zeros(7), state

    with pytest.raises(ValueError, match="does not act on batches"):
        evaluate_batch(Single(), "Stabilize", "none", 1)


def test_body_to_ned_is_the_rotation_of_ned_velocity_batch() -> None:
    from baselines.controller import body_to_ned

    rng = np.random.default_rng(1)
    x = rng.normal(size=(20, 13)) * np.r_[30, 5, 5, 1, 1, 1, 100, 100, 100, 1, 0.5, 3, 10]
    rot = body_to_ned(x)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", rot, x[:, :3]), ned_velocity_batch(x),
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(rot @ rot.transpose(0, 2, 1), np.broadcast_to(np.eye(3), rot.shape),
                               atol=1e-12)


def _fly(ctrl: LQRController, wind: tuple[float, float, float], steps: int,
         task: str = "Landing", seed: int = 5,
         **kw: object) -> tuple[LQRController, np.ndarray, float]:
    """``steps`` steps of ``task`` in a steady wind, no turbulence: the controller, the
    last true state and the start's heading offset (true less observed heading)."""
    import gymnasium as gym

    from alsr_gym.envs.models import observation_scaling

    env = gym.make(f"ALSR/{task}-v1", wind=wind, turbulence="none", **kw)
    obs, info = env.reset(seed=seed)
    offset = float(info["state"][11] - observation_scaling(env).decode(obs[None])[0][0, 6])
    ctrl.reset()
    for _ in range(steps):
        ctrl.update_info(info)
        act, _ = ctrl.predict(obs)
        obs, _, term, trunc, info = env.step(act)
        assert not (term or trunc)
    return ctrl, np.asarray(info["state"], float), offset


def _heading_frame(w: np.ndarray, offset: float) -> np.ndarray:
    """A north-east-down vector in the frame of the observed heading (turned by -offset)."""
    c, s = math.cos(offset), math.sin(offset)
    return np.array([c * w[0] + s * w[1], -s * w[0] + c * w[1], w[2]])


def test_the_steady_wind_the_controller_subtracts_is_the_winds() -> None:
    """With ``wind_tau`` the full-state LQR's wind (inertial velocity less the air data,
    in the frame of the observed heading, which is relative to the start's) is the env's
    steady wind in that frame; without sensor noise, exactly."""
    wind = np.array([-8.0, 3.0, 0.0])
    ctrl, _, offset = _fly(LQRController("Landing", "none", wind_tau=20.0), tuple(wind), 100,
                           sensor_noise=0.0)
    assert abs(offset) > 0.01  # a start heading off the reference: the frames differ
    np.testing.assert_allclose(ctrl._wind[0], _heading_frame(wind, offset), atol=1e-6)


def test_the_ekf_estimates_a_crosswind_where_its_design_says() -> None:
    """A 6 m/s crosswind, sensor noise on. With ``wind_walk`` the filter's horizontal wind
    converges (within 0.5 m/s after 10 s) on the wind its model can see: the ground
    velocity (GPS axes) less the air velocity turned by the *observed* heading. In
    straight flight the start's heading offset is indistinguishable from a crosswind, so
    that is the wind plus the offset's share of the airspeed (about 3 m/s here), not the
    wind itself. With ``wind_walk`` and ``wind_initial`` 0 the filter holds the horizontal wind at
    zero."""
    from baselines.controller import body_to_ned

    wind = np.array([0.0, 6.0, 0.0])
    on, x, offset = _fly(LQRController("Landing", "ekf", wind_walk=0.1, wind_initial=3.0),
                         tuple(wind), 500)
    off, _, _ = _fly(LQRController("Landing", "ekf", wind_tau=0.0, wind_walk=0.0,
                                   wind_initial=0.0), tuple(wind), 500)
    rot = body_to_ned(x[None])[0]
    air_body = x[:3] - rot.T @ wind
    seen = x.copy()
    seen[11] -= offset  # the observed heading
    apparent = ned_velocity_batch(x[None])[0] - body_to_ned(seen[None])[0] @ air_body
    np.testing.assert_allclose(on.estimator.x[0, 13:15], apparent[:2], atol=0.5)
    assert np.hypot(*off.estimator.x[0, 13:15]) < 0.05


def test_the_forced_landing_filter_estimates_the_wind_itself() -> None:
    """ForcedLanding starts heading for the mark, so the filter flies the true heading (the
    start's bearing to the mark added to the observed one) and its horizontal wind, turned
    into the frame of the observed heading, converges on the env's steady wind in that
    frame (within 0.5 m/s after 10 s; sensor noise on), not on the wind plus the heading
    offset's share of the airspeed that the Landing filter sees."""
    wind = np.array([0.0, 6.0, 0.0])
    ctrl, _, offset = _fly(LQRController("ForcedLanding", "ekf"), tuple(wind), 500,
                           task="ForcedLanding", seed=0)
    assert abs(offset) > 0.02  # the start's heading off north: the frames differ
    np.testing.assert_allclose(ctrl._filter_wind()[0, :2], _heading_frame(wind, offset)[:2],
                               atol=0.5)


@pytest.mark.parametrize("kw", [{"wind_tau": -1.0}, {"wind_walk": float("nan")},
                                {"wind_initial": True}])
def test_wind_options_must_be_finite_and_not_negative(kw: dict) -> None:
    with pytest.raises(ValueError, match="must be a finite number >= 0"):
        LQRController("Landing", "ekf", **kw)


def test_the_wind_designs_are_the_defaults_where_chosen() -> None:
    """WIND_DESIGN is the default of the LQR + EKF on Landing and ForcedLanding,
    FULL_STATE_WIND_TAU the full-state LQR's on ForcedLanding; Landing's full-state LQR and
    the other tasks fly the still-air design unless asked; an explicit 0 turns it off."""
    from baselines.controller import FULL_STATE_WIND_TAU, WIND_DESIGN

    for task in ("Landing", "ForcedLanding"):
        tau, walk, initial = WIND_DESIGN[task]
        ekf = LQRController(task, "ekf")
        assert ekf.wind_tau == tau and ekf.estimator is not None
        assert ekf.estimator.Q[13, 13] == pytest.approx((walk * ekf.dt) ** 2)
        assert ekf.estimator.wind_initial == initial
        assert LQRController(task, "ekf", wind_tau=0.0).wind_tau == 0.0
        assert LQRController(task, "none", wind_tau=0.0).wind_tau == 0.0
    assert LQRController("Landing", "none").wind_tau == 0.0
    assert LQRController("ForcedLanding", "none").wind_tau == FULL_STATE_WIND_TAU[
        "ForcedLanding"] > 0
    rec = LQRController("Recovery", "ekf")
    assert rec.wind_tau == 0.0 and rec.estimator is not None and rec.estimator.Q[13, 13] == 0.0


def test_reference_offset_moves_the_gains_reference_only() -> None:
    """``reference_offset``: a zero offset changes nothing; an offset on the forward
    speed moves the command by the gains times it (the unclipped action is linear in
    it: half the offset, half the change); a wrongly shaped or non-finite one is
    refused."""
    from baselines.controller import NZ

    env = gym.make("ALSR/Stabilize-v1", turbulence="none")
    obs, _ = env.reset(seed=3)
    obs2 = np.stack([obs, obs])

    def first_action(offset: np.ndarray | None) -> np.ndarray:
        ctrl = LQRController("Stabilize", "ekf")
        ctrl.reference_offset = offset
        return np.asarray(ctrl.predict(obs2)[0], dtype=np.float64)

    none = first_action(None)
    np.testing.assert_array_equal(first_action(np.zeros((2, NZ))), none)
    off = np.zeros((2, NZ))
    off[:, 0] = [0.2, 0.1]  # m/s of forward speed
    moved = first_action(off)
    d = moved - none
    assert np.abs(d[0]).max() > 1e-4  # the speed offset acts
    np.testing.assert_allclose(d[1], 0.5 * d[0], atol=2e-6)  # float32 actions
    ctrl = LQRController("Stabilize", "ekf")
    for bad in (np.zeros((2, NZ - 1)), np.full((2, NZ), np.nan)):
        ctrl.reference_offset = bad
        with pytest.raises(ValueError, match="reference_offset"):
            ctrl.predict(obs2)
