"""Behaviour behind the fixes: resume keeps the best score, --overwrite replaces a run,
publish copies a verified checkpoint, the SB3 VecEnv resets only the envs asked for, and a
blown-up integration ends the episode as "diverged"."""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from alsr_gym.dynamics import StateIdx as S

from . import probes as P


@pytest.fixture(scope="module")
def fx(tmp_path_factory: pytest.TempPathFactory) -> P.Fixtures:
    return P.build(Path(tmp_path_factory.mktemp("integrity")))


def _train(out: Path, **kw: object) -> dict[str, object]:
    from agents.ppo import train

    with contextlib.redirect_stdout(io.StringIO()):
        return train(P.tiny_config(), 0, out, progress_bar=False, **kw)  # type: ignore[arg-type]


def test_resume_keeps_the_best_score(fx: P.Fixtures) -> None:
    """A best/ scored higher than any tiny run can reach survives the evaluations of a
    resumed leg (before the fix the best score restarted at -inf)."""
    run = fx.copy_run("best_kept")
    man_path = run / "best" / "checkpoint.json"
    man = json.loads(man_path.read_text())
    man["score"] = 5.0  # success is at most 1
    man_path.write_text(json.dumps(man))
    before = man["num_timesteps"]
    meta = _train(run, resume=run, timesteps=256)  # evaluates at least twice
    after = json.loads(man_path.read_text())
    assert meta["timesteps"] >= before + 256
    assert (after["num_timesteps"], after["score"]) == (before, 5.0)
    rows = (run / "learning_curve.csv").read_text().splitlines()
    assert len(rows) >= 4  # the resumed leg's evaluations were appended


def test_a_resumed_run_keeps_the_record_of_its_earlier_legs(fx: P.Fixtures) -> None:
    """Each resume appends the leg before it (its start, commit, versions, steps and wall
    clock, ending at the checkpoint resumed from) to ``legs``; before, a resume replaced
    the run's record and the first leg's commit and versions were lost."""
    run = fx.copy_run("legs")
    first = json.loads((run / "config.json").read_text())
    _train(run, resume=run, timesteps=128)
    second = json.loads((run / "config.json").read_text())
    (leg,) = second["legs"]
    assert leg["to"] == first["timesteps"]  # resumed from the run's newest checkpoint
    assert {k: leg[k] for k in ("started", "commit", "packages", "timesteps",
                                "wall_clock_s")} == {
        k: first[k] for k in ("started", "commit", "packages", "timesteps", "wall_clock_s")}
    assert second["resumed_from"] is not None
    # resumed from an older periodic checkpoint: the leg ends there, not where it stopped
    older = min((run / "checkpoints").iterdir(), key=lambda p: int(p.name.split("_")[1]))
    _train(run, resume=older, timesteps=128)
    third = json.loads((run / "config.json").read_text())
    assert [lg["started"] for lg in third["legs"]] == [first["started"], second["started"]]
    assert third["legs"][1]["to"] == int(older.name.split("_")[1])
    assert "legs" not in first  # a run from scratch has none


def test_overwrite_replaces_a_run(fx: P.Fixtures) -> None:
    run = fx.copy_run("overwritten")
    old = (run / "learning_curve.csv").read_text()
    (run / "checkpoints" / "step_999999").mkdir()  # a leftover that must go
    with pytest.raises(FileExistsError, match="already holds"):
        _train(run, timesteps=128)
    _train(run, timesteps=128, overwrite=True)
    assert not (run / "checkpoints" / "step_999999").exists()
    assert (run / "learning_curve.csv").read_text() != old
    assert json.loads((run / "config.json").read_text())["resumed_from"] is None


def test_publish_copies_a_verified_checkpoint(fx: P.Fixtures, monkeypatch: pytest.MonkeyPatch,
                                              tmp_path: Path) -> None:
    from agents import checkpoint, publish

    monkeypatch.setattr(publish, "CASES", 1)
    with contextlib.redirect_stdout(io.StringIO()):
        out = publish.publish([str(fx.run)], dest=tmp_path / "shelf", which="model")
    entry = out[fx.run.name]
    assert entry["task"] == "Stabilize" and entry["cases"] == 1
    shipped = checkpoint.read(tmp_path / "shelf" / fx.run.name / "model")
    original = checkpoint.read(fx.run / "model")
    assert shipped.manifest["files"] == original.manifest["files"]  # same bytes
    left = {p.name for p in (tmp_path / "shelf").iterdir()}
    assert left == {fx.run.name, "published.json"}  # no temporary folders left behind


def test_publish_warns_when_the_training_does_not_reproduce_here(
        fx: P.Fixtures, monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """A run recorded on this install publishes silently; one trained on another numpy,
    or before runs recorded their versions, is shipped with a warning that says so."""
    import shutil

    from agents import publish

    monkeypatch.setattr(publish, "CASES", 1)
    run = tmp_path / fx.run.name
    shutil.copytree(fx.run, run)
    meta = json.loads((run / "config.json").read_text())

    def published_with(packages: dict[str, str | None] | None) -> str:
        m = dict(meta)
        if packages is None:
            m.pop("packages", None)
        else:
            m["packages"] = packages
        (run / "config.json").write_text(json.dumps(m))
        err = io.StringIO()
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
            publish.publish([str(run)], dest=tmp_path / "shelf", which="model")
        return err.getvalue()

    assert published_with(meta["packages"]) == ""
    assert f"{run.name}: its training may not reproduce on this install" in (
        published_with({**meta["packages"], "numpy": "1.26.4"}))
    assert f"numpy: trained on 1.26.4, installed {np.__version__}" in (
        published_with({**meta["packages"], "numpy": "1.26.4"}))
    assert "(no version record)" in published_with(None)


def test_sb3_env_method_reset_honours_indices() -> None:
    from alsr_gym.envs.sb3 import AutogyroSB3VecEnv

    venv = AutogyroSB3VecEnv("Stabilize", 3, seed=0, turbulence="none")
    venv.reset()
    for _ in range(20):
        venv.step(np.full((3, 7), 0.3, np.float32))
    x = venv.batch.x.copy()
    obs = venv.env_method("reset", 123, indices=[1])
    assert np.array_equal(venv.batch.x[[0, 2]], x[[0, 2]])  # the others untouched
    fresh = AutogyroSB3VecEnv("Stabilize", 1, seed=123, turbulence="none")
    first = fresh.reset()
    assert np.array_equal(venv.batch.x[1], fresh.batch.x[0])
    np.testing.assert_array_equal(obs[0], first[0])


def test_residual_env_method_reset_restarts_its_base_controller() -> None:
    from agents.residual import ResidualLQRVecEnv
    from alsr_gym.envs.sb3 import AutogyroSB3VecEnv

    venv = ResidualLQRVecEnv(AutogyroSB3VecEnv("Stabilize", 2, seed=0, turbulence="none"), 0.3)
    venv.reset()
    for _ in range(5):
        venv.step(np.zeros((2, 7), np.float32))
    obs = venv.env_method("reset", indices=[0])
    assert venv._obs is not None
    np.testing.assert_array_equal(venv._obs[0], obs[0])


@pytest.mark.parametrize("task", ["Stabilize", "Recovery", "Landing"])
def test_a_blown_up_state_ends_as_diverged(task: str) -> None:
    """A finite but absurd state after a step (what a too-large RK4 step produced, e.g.
    u = -68 km/s) is "diverged", never a rotor-speed loss, a recovery or a touchdown."""
    env = gym.make(f"ALSR/{task}-v1", turbulence="none", sensor_noise=0.0)
    env.reset(seed=0)
    b = env.unwrapped.batch  # type: ignore[attr-defined]
    b.x[0, S.U], b.x[0, S.W] = -68_000.0, 3_000.0
    b.x[0, S.ZE] = -0.7  # at the ground: a Landing would otherwise score a touchdown
    _, _, terminated, _, info = env.step(np.zeros(7, np.float32))
    assert terminated
    assert info["reason"] == "diverged"
    assert not info["success"]


def test_a_too_large_step_is_refused_and_the_limit_flies() -> None:
    with pytest.raises(ValueError, match="RK4 steps of 0.333 s"):
        gym.make("ALSR/Recovery-v1", control_rate=3)
    # at the limit (20 Hz, one RK4 step) a zero-action episode ends for a physical reason
    env = gym.make("ALSR/Recovery-v1", control_rate=20, turbulence="none")
    env.reset(seed=0)
    while True:
        _, _, te, tr, info = env.step(np.zeros(7, np.float32))
        if te or tr:
            break
    assert info.get("reason") != "diverged"
    assert np.all(np.abs(info["state"][:3]) < 200.0)


def test_to_sb3_gives_the_same_actions_without_unpickling() -> None:
    from agents import sb3_state
    from agents.ppo import PPOPolicy

    model = sb3_state.to_sb3(P.SHIPPED / "ppo_stabilize" / "model")
    policy = PPOPolicy.load(P.SHIPPED / "ppo_stabilize")
    obs = np.random.default_rng(0).uniform(-2.0, 2.0, (16, 26)).astype(np.float32)
    a_sb3, _ = model.predict(obs, deterministic=True)
    a_own, _ = policy.model.predict(obs, deterministic=True)
    np.testing.assert_array_equal(a_sb3, a_own)


def test_load_falls_back_to_the_previous_copy(fx: P.Fixtures) -> None:
    """A save killed between its two renames leaves only .model.prev: both a run-folder
    and a checkpoint-folder load find it, with a warning."""
    import os

    run = fx.copy_run("mid_swap")
    os.rename(run / "model", run / ".model.prev")
    with pytest.warns(UserWarning, match="previous complete checkpoint"):
        P.load(run)
    with pytest.warns(UserWarning, match="previous complete checkpoint"):
        P.load(run / "model")


def test_convert_turns_a_trusted_pickle_run_into_plain_data(fx: P.Fixtures,
                                                           tmp_path: Path) -> None:
    """An old-format run (SB3 model.zip + pickled VecNormalize) converts bit for bit."""
    import shutil

    from stable_baselines3.common.vec_env import VecNormalize

    from agents import checkpoint, convert, sb3_state
    from alsr_gym.envs.sb3 import AutogyroSB3VecEnv

    old = tmp_path / "old_run"
    old.mkdir()
    for f in ("config.json", "learning_curve.csv"):
        shutil.copy2(fx.run / f, old / f)
    ck = checkpoint.read(fx.run / "model")
    sb3_state.to_sb3(fx.run / "model").save(old / "model.zip")
    vn = VecNormalize(AutogyroSB3VecEnv("Stabilize", 1, turbulence="none"))
    sb3_state.apply_normalizer(sb3_state.normalizer(ck), vn)
    vn.save(str(old / "vecnormalize.pkl"))
    with contextlib.redirect_stdout(io.StringIO()):
        convert.convert_run(old, remove_pickles=True)
    new = checkpoint.read(old / "model")
    for name, arrays in ck.arrays.items():
        assert new.arrays[name].keys() == arrays.keys()
        assert all(np.array_equal(new.arrays[name][k], a) for k, a in arrays.items())
    assert new.documents["vecnormalize.json"]["obs_rms"] == ck.documents[
        "vecnormalize.json"]["obs_rms"]
    assert not (old / "model.zip").exists() and not (old / "vecnormalize.pkl").exists()
