"""Env API: checkers, registration from another project, options, seeding, reward sum."""

import os
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import alsr_gym
from alsr_gym.dynamics import StateIdx as S

IDS = alsr_gym.ENV_IDS


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_check_env(env_id: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make(env_id).unwrapped, skip_render_check=True)


@pytest.mark.parametrize("env_id", IDS)
def test_sb3_check_env(env_id: str) -> None:
    sb3 = pytest.importorskip("stable_baselines3.common.env_checker")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3.check_env(gym.make(env_id).unwrapped, warn=True)


def test_make_from_another_project(tmp_path) -> None:  # type: ignore[no-untyped-def]
    code = (
        "import gymnasium as gym\n"
        "env = gym.make('alsr_gym:ALSR/Recovery-v1')\n"
        "obs, info = env.reset(seed=0)\n"
        "print(obs.shape, env.spec.max_episode_steps)\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    assert out.stdout.strip() == "(26,) 1000"


def test_unknown_and_invalid_options_are_errors() -> None:
    with pytest.raises(TypeError, match="unknown option"):
        gym.make("ALSR/Stabilize-v1", turbulance="light")
    with pytest.raises(ValueError, match="turbulence"):
        gym.make("ALSR/Stabilize-v1", turbulence="stormy")
    with pytest.raises(ValueError, match="controls"):
        gym.make("ALSR/Stabilize-v1", controls=["B1", "flaps"])
    with pytest.raises(ValueError, match="control_rate"):
        gym.make("ALSR/Stabilize-v1", control_rate=0.0)
    env = gym.make("ALSR/Stabilize-v1")
    with pytest.raises(ValueError, match="unknown reset option"):
        env.reset(seed=0, options={"trim_sped": 50.0})
    with pytest.raises(ValueError, match="trim_speed"):
        env.reset(seed=0, options={"trim_speed": 500.0})
    with pytest.raises(ValueError, match="state"):
        env.reset(seed=0, options={"state": np.zeros(12)})


def test_a_list_of_turbulence_levels_draws_one_of_them_per_episode() -> None:
    """turbulence=[...]: each episode's level is one of the list's, drawn from the seeded
    generator (so the seed repeats the draws), every listed level turning up; the same
    levels through reset options and a JSON list as through gym.make."""
    def draws(**kw: object) -> list[str]:
        env = gym.make("ALSR/Stabilize-v1", **kw)
        out = [env.reset(seed=0)[1]["turbulence"]]
        out += [env.reset()[1]["turbulence"] for _ in range(59)]
        env.close()
        return out

    a = draws(turbulence=["light", "severe"])
    assert set(a) == {"light", "severe"} and 15 <= a.count("severe") <= 45  # binomial(60, 1/2)
    assert draws(turbulence=("light", "severe")) == a
    assert draws(turbulence=["moderate"]) == ["moderate"] * 60
    env = gym.make("ALSR/Stabilize-v1")
    got = {env.reset(seed=k, options={"turbulence": ["none", "severe"]})[1]["turbulence"]
           for k in range(20)}
    assert got == {"none", "severe"}
    with pytest.raises(ValueError, match="a list of turbulence levels"):
        env.reset(seed=0, options={"turbulence": ["light", "stormy"]})
    env.close()


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_or_misshapen_actions_raise(bad: float) -> None:
    env = gym.make("ALSR/Recovery-v1")
    env.reset(seed=0)
    a = np.zeros(7, dtype=np.float32)
    a[2] = bad
    with pytest.raises(ValueError, match="finite"):
        env.step(a)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(6, dtype=np.float32))


def test_control_subset_holds_the_rest_at_trim() -> None:
    env = gym.make("ALSR/Stabilize-v1", controls=["theta_0", "B1"], sensor_noise=0.0)
    assert env.action_space.shape == (2,)
    env.reset(seed=3)
    u_trim = env.unwrapped.batch.act[0].copy()
    env.step(np.array([0.5, -0.5], dtype=np.float32))
    act = env.unwrapped.batch.act[0]
    np.testing.assert_array_equal(act[[0, 1, 2, 3, 5]], u_trim[[0, 1, 2, 3, 5]])
    assert act[4] > u_trim[4] and act[6] < u_trim[6]


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_episode_bit_for_bit(env_id: str) -> None:
    def run() -> list[np.ndarray]:
        env = gym.make(env_id, turbulence="moderate", randomize=True)
        rng = np.random.default_rng(7)
        obs, _ = env.reset(seed=123)
        out = [obs]
        for _ in range(300):
            obs, r, te, tr, _ = env.step(rng.uniform(-0.3, 0.3, 7).astype(np.float32))
            out.append(np.append(obs, r))
            if te or tr:
                obs, _ = env.reset()
                out.append(obs)
        return out

    a, b = run(), run()
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    env = gym.make(env_id)
    o1, _ = env.reset(seed=1)
    o2, _ = env.reset(seed=2)
    assert not np.array_equal(o1, o2)


@pytest.mark.parametrize("env_id", IDS)
def test_reward_is_the_sum_of_its_terms(env_id: str) -> None:
    env = gym.make(env_id)
    env.reset(seed=5)
    rng = np.random.default_rng(0)
    for _ in range(400):
        _, r, te, tr, info = env.step(rng.uniform(-1, 1, 7).astype(np.float32))
        assert sum(info["reward_terms"].values()) == pytest.approx(r, rel=1e-12, abs=1e-12)
        if te or tr:
            assert "episode_metrics" in info or tr
            env.reset()


def test_terminated_carries_reason_and_metrics() -> None:
    env = gym.make("ALSR/Landing-v1", sensor_noise=0.0, turbulence="none")
    env.reset(seed=0)
    for _ in range(3000):
        _, _, te, tr, info = env.step(np.zeros(7, dtype=np.float32))
        if te or tr:
            break
    assert te and info["reason"] in ("touchdown", "hard landing", "rotor strike", "tail strike")
    m = info["episode_metrics"]
    assert {"success", "touchdown_sink_rate", "distance_from_mark", "control_effort"} <= set(m)
    assert np.isfinite(m["touchdown_sink_rate"])


def test_explicit_initial_state_and_info_state() -> None:
    env = gym.make("ALSR/Recovery-v1", sensor_noise=0.0)
    x = np.zeros(13)
    x[S.U], x[S.W], x[S.PHI], x[S.ZE], x[S.OMEGA] = 50.0, 2.0, 1.0, -400.0, 80.0
    _, info = env.reset(seed=0, options={"state": x})
    np.testing.assert_array_equal(info["state"], x)


def test_random_actions_never_give_non_finite_observations() -> None:
    """100 000 random-action steps over the three tasks, severe turbulence included."""
    rng = np.random.default_rng(1)
    steps = 0
    for k, env_id in enumerate(IDS * 2):
        env = gym.make(env_id, turbulence="severe" if k >= 3 else "random", randomize=k >= 3)
        env.reset(seed=k)
        for _ in range(16_700):
            obs, r, te, tr, _ = env.step(rng.uniform(-1, 1, 7).astype(np.float32))
            steps += 1
            assert np.all(np.isfinite(obs)) and np.isfinite(r)
            assert env.observation_space.contains(obs)
            if te or tr:
                env.reset()
    assert steps >= 100_000


def test_rgb_render() -> None:
    env = gym.make("ALSR/Landing-v1", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(20):
        env.step(np.zeros(7, dtype=np.float32))
    frame = env.render()
    assert frame.shape == (320, 480, 3) and frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 4


def test_record_video(tmp_path) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("moviepy")
    from gymnasium.wrappers import RecordVideo

    env = RecordVideo(
        gym.make("ALSR/Stabilize-v1", render_mode="rgb_array"),
        str(tmp_path),
        episode_trigger=lambda e: True,
        disable_logger=True,
    )
    env.reset(seed=0)
    for _ in range(30):
        env.step(np.zeros(7, dtype=np.float32))
    env.close()
    assert list(tmp_path.glob("*.mp4"))
