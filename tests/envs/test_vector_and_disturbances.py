"""Vector envs equal single envs; Dryden spectra; fixed evaluation sets."""

import hashlib
import math

import gymnasium as gym
import numpy as np
import pytest
from scipy.signal import welch

from alsr_gym.envs import core, evaluation_set
from alsr_gym.envs.core import E, M
from alsr_gym.envs.turbulence import dryden_discrete, dryden_parameters, dryden_psd

N = 3


def _actions(steps: int) -> np.ndarray:
    return np.random.default_rng(11).uniform(-1, 1, (steps, N, 7)).astype(np.float32)


@pytest.mark.parametrize("env_id", ["ALSR/Landing-v1", "ALSR/Recovery-v1"])
def test_vector_env_equals_single_envs(env_id: str) -> None:
    """Gymnasium NEXT_STEP autoreset, across terminations and time limits."""
    kw = {"turbulence": "moderate", "max_episode_steps": 60}
    venv = gym.make_vec(env_id, num_envs=N, vectorization_mode="vector_entry_point", **kw)
    singles = [gym.make(env_id, **kw) for _ in range(N)]
    acts = _actions(400)
    vobs, _ = venv.reset(seed=100)
    sobs = [env.reset(seed=100 + i)[0] for i, env in enumerate(singles)]
    np.testing.assert_array_equal(vobs, np.array(sobs))
    pending = [False] * N
    ends = 0
    for a in acts:
        vo, vr, vte, vtr, _ = venv.step(a)
        for i, env in enumerate(singles):
            if pending[i]:
                o, _ = env.reset()
                r, te, tr = 0.0, False, False
                pending[i] = False
            else:
                o, r, te, tr, _ = env.step(a[i])
                pending[i] = te or tr
                ends += te or tr
            assert np.array_equal(vo[i], o) and vr[i] == r
            assert vte[i] == te and vtr[i] == tr
    assert ends >= 2 * N


def test_threaded_vector_step_equals_the_serial_one(monkeypatch: pytest.MonkeyPatch) -> None:
    """N above the threading threshold (and not a multiple of the thread count): the
    threaded core, one block of envs per thread, returns what the serial loop returns,
    and the arrays a step returns are the caller's (later steps do not write them)."""
    from alsr_gym.envs import batch

    n = batch.PARALLEL_THRESHOLD + 37
    kw = {"turbulence": "moderate", "max_episode_steps": 40}
    acts = np.random.default_rng(3).uniform(-1, 1, (90, n, 7)).astype(np.float32)

    def run() -> list[tuple[np.ndarray, ...]]:
        venv = gym.make_vec("ALSR/Recovery-v1", num_envs=n, **kw)
        venv.reset(seed=7)
        out = []
        for a in acts:
            o, r, te, tr, info = venv.step(a)
            out.append((o, r, te, tr, info["state"], info["success"], info["reason"]))
        return out

    threaded = run()
    kept = [tuple(np.copy(v) for v in step) for step in threaded]
    monkeypatch.setattr(batch, "PARALLEL_THRESHOLD", 10**9)
    serial = run()
    ends = 0
    for t, k, s in zip(threaded, kept, serial, strict=True):
        for a, b, c in zip(t, k, s, strict=True):
            assert np.array_equal(a, b) and np.array_equal(a, c)
        ends += int(t[2].sum() + t[3].sum())
    assert ends >= n  # every env ended at least once (autoreset exercised)


def test_sb3_vecenv_equals_single_envs() -> None:
    pytest.importorskip("stable_baselines3")
    from alsr_gym.envs.sb3 import AutogyroSB3VecEnv

    venv = AutogyroSB3VecEnv("Landing", N, seed=50, max_episode_steps=60)
    singles = [gym.make("ALSR/Landing-v1", max_episode_steps=60) for _ in range(N)]
    vobs = venv.reset()
    sobs = [env.reset(seed=50 + i)[0] for i, env in enumerate(singles)]
    np.testing.assert_allclose(vobs, np.array(sobs, dtype=np.float32))
    for a in _actions(200):
        vo, vr, vdone, vinfo = venv.step(a)
        for i, env in enumerate(singles):
            o, r, te, tr, _ = env.step(a[i])
            assert vr[i] == np.float32(r) and vdone[i] == (te or tr)
            if te or tr:
                np.testing.assert_array_equal(
                    vinfo[i]["terminal_observation"], o.astype(np.float32)
                )
                assert vinfo[i]["TimeLimit.truncated"] == (tr and not te)
                o, _ = env.reset()
            np.testing.assert_array_equal(vo[i], o.astype(np.float32))


def test_dryden_turbulence_matches_the_mil_spec() -> None:
    """Run the compiled filters for 2e5 steps and compare intensities and spectra."""
    level, h, v, dt = "moderate", 150.0, 50.0, 0.02
    sigma, length = dryden_parameters(level, h)
    ep = np.zeros(E.SIZE)
    mem = np.zeros(M.SIZE)
    ep[E.DRYDEN : E.DRYDEN + 21] = dryden_discrete(level, h, v, dt)
    x = np.zeros(13)  # wings level, heading north: body = NED axes
    wind = np.zeros(3)
    cbn = np.eye(3).ravel()  # direction cosines of wings level, heading north
    n = 400_000
    out = np.empty((n, 3))
    key = np.uint64(12345)
    for k in range(n):
        core._turbulence_step(ep, mem, key, k)
        core._wind(x, ep, mem, wind, cbn)
        out[k] = wind
    std = out.std(axis=0)
    # sampling error of a standard deviation: 1 / sqrt(2 N_eff), N_eff = T / (2 L / V);
    # allow 4 of those
    n_eff = n * dt / (2 * length / v)
    assert np.all(np.abs(std / sigma - 1) < 4 / np.sqrt(2 * n_eff)), (std, sigma)
    f, pxx = welch(out, fs=1 / dt, nperseg=4096, axis=0)
    omega = 2 * math.pi * f
    # one-sided PSD per Hz -> per rad/s
    measured = pxx.T / (2 * math.pi)
    theory = dryden_psd(omega, level, h, v)
    band = (omega > 0.05) & (omega < 20.0)
    ratio = measured[:, band] / theory[:, band]
    # averaged over octave-wide groups the estimate is within 15 % of the Dryden form
    edges = np.geomspace(0.05, 20.0, 9)
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        sel = (omega[band] >= lo) & (omega[band] < hi)
        if sel.sum() >= 3:
            np.testing.assert_allclose(ratio[:, sel].mean(axis=1), 1.0, rtol=0.15)


def test_dryden_intensity_table() -> None:
    """MIL-F-8785C low altitude: sigma_w = 0.1 W20, and u, v larger below 1000 ft."""
    s, L = dryden_parameters("light", 1000 * 0.3048)
    assert s[2] == pytest.approx(0.1 * 15 * 0.514444)
    assert s[0] == pytest.approx(s[2] / (0.177 + 0.000823 * 1000) ** 0.4)
    assert L[2] == pytest.approx(1000 * 0.3048)
    assert np.all(dryden_parameters("none", 100.0)[0] == 0)
    with pytest.raises(ValueError):
        dryden_parameters("extreme", 100.0)


def test_evaluation_sets_are_fixed() -> None:
    a = evaluation_set("Recovery", "moderate", 50)
    b = evaluation_set("Recovery", "moderate", 50)
    assert a == b and len({s for s, _ in a}) == 50
    assert evaluation_set("Recovery", "light", 5) != evaluation_set("Recovery", "moderate", 5)
    digest = hashlib.sha256(repr(evaluation_set("Landing", "severe", 1000)).encode()).hexdigest()
    # pinned: changing the cases needs a new EVALUATION_VERSION
    assert digest[:16] == PINNED_DIGEST


def test_v1_splits_are_disjoint_reserved_and_fixed() -> None:
    """v1's validation and test splits share no reset seed with each other (any task or
    level), lie in the reserved range, in their own halves, and never change."""
    from alsr_gym.envs import EVALUATION_SEEDS, SPLITS

    lo, hi = EVALUATION_SEEDS
    mid = (lo + hi) // 2
    seen: dict[str, set[int]] = {split: set() for split in SPLITS}
    for task in ("Stabilize", "Recovery", "Landing", "ForcedLanding"):
        for level in ("light", "moderate"):
            for split in SPLITS:
                cases = evaluation_set(task, level, 1000, "v1", split)
                seeds = [s for s, _ in cases]
                assert len(set(seeds)) == 1000
                assert all(o["turbulence"] == level for _, o in cases)
                if split == "validation":
                    assert lo <= min(seeds) and max(seeds) < mid
                else:
                    assert mid <= min(seeds) and max(seeds) < hi
                seen[split].update(seeds)
    assert not seen["validation"] & seen["test"]
    digest = hashlib.sha256(
        repr(evaluation_set("ForcedLanding", "moderate", 1000, "v1", "test")).encode()
    ).hexdigest()
    # pinned: changing the cases needs a new evaluation-set version
    assert digest[:16] == PINNED_DIGEST_V1_TEST


@pytest.mark.parametrize(
    ("args", "match"),
    [
        (("Landing", "light", 5, "v1"), "needs split"),
        (("Landing", "light", 5, "v1", "train"), "needs split"),
        (("Landing", "light", 5, "v0", "test"), "no splits"),
        (("Landing", "light", 5, "v2"), "unknown evaluation-set version"),
        (("Landing", "light", 0), "n must be"),
        (("Landing", "light", 2.5), "n must be"),
    ],
)
def test_evaluation_set_refuses_bad_requests(args: tuple, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        evaluation_set(*args)


PINNED_DIGEST = "28b9a8b9955ad581"
PINNED_DIGEST_V1_TEST = "53408ee90fb0f0ba"
