"""Kill a checkpoint save at random moments: the last good checkpoint always survives.

A subprocess saves checkpoints in a loop (``tests.faults.saver``) and is SIGKILLed after a
random delay, 32 times; after each kill the checkpoint is read back (falling back to the
previous copy if the kill hit the swap) and must be complete, unmixed, and no older than
the last save the subprocess reported finished. Then a real training run is SIGKILLed and
resumed, and one is stopped with two Ctrl-C's.
"""

from __future__ import annotations

import collections
import dataclasses
import os
import shutil
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from agents import checkpoint

from .saver import generation

ROOT = Path(__file__).resolve().parents[2]
KILLS = 32
SWEEP_SEED = 20261216


def _spawn(args: list[str]) -> subprocess.Popen[str]:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen(
        [sys.executable, *args], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
        text=True, env=env,
    )


def _wait_for(proc: subprocess.Popen[str], prefix: str, timeout: float) -> list[str]:
    """Read lines until one starts with ``prefix`` (or fail after ``timeout`` s)."""
    assert proc.stdout is not None
    lines: list[str] = []
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        line = proc.stdout.readline()
        if not line:
            break
        lines.append(line.rstrip())
        if line.startswith(prefix):
            return lines
    proc.kill()
    raise AssertionError(f"no {prefix!r} within {timeout} s; output: {lines[-20:]}")


def kill_sweep(folder: Path, kills: int, seed: int, naive: bool = False) -> dict[str, Any]:
    """SIGKILL the saver ``kills`` times at random moments; count lost checkpoints."""
    rng = np.random.default_rng(seed)
    phases: collections.Counter[str] = collections.Counter()
    lost, fallbacks, last_done = 0, 0, 0
    for k in range(kills):
        proc = _spawn(["-m", "tests.faults.saver", str(folder), str(k),
                       *(["naive"] if naive else [])])
        lines = _wait_for(proc, "saved", timeout=30.0)  # one complete save first
        time.sleep(rng.uniform(0.0, 0.25))
        proc.send_signal(signal.SIGKILL)
        out, _ = proc.communicate(timeout=30)
        lines += out.splitlines()
        done = [int(s.split()[1]) for s in lines if s.startswith("saved ")]
        last_done = max(done)
        tail = [s for s in lines if s.startswith(("phase", "saved"))]
        phases[tail[-1] if tail else "start"] += 1
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                g = generation(checkpoint.read(folder / "model"))
            except (OSError, checkpoint.CheckpointError, AssertionError):
                lost += 1
                if naive:  # start the next round from a clean folder
                    shutil.rmtree(folder / "model")
                continue
        fallbacks += bool(caught)
        # the surviving one is the last completed save or the one being committed
        if g not in (last_done, last_done + 1):
            lost += 1
    return {"kills": kills, "lost": lost, "fallbacks": fallbacks, "last_save": last_done,
            "phases": dict(phases)}


def test_sigkill_during_saves_never_loses_the_last_good_checkpoint(tmp_path: Path) -> None:
    r = kill_sweep(tmp_path / "run", KILLS, SWEEP_SEED)
    print(f"\nkill sweep: {r}")
    assert r["lost"] == 0
    # the kills landed inside the save (between its file-system steps), not only between
    # saves
    inside = sum(n for p, n in r["phases"].items() if p.startswith("phase"))
    assert inside >= KILLS // 2


def test_the_sweep_catches_in_place_saves(tmp_path: Path) -> None:
    """Control: the same sweep on saves that overwrite files in place loses checkpoints."""
    r = kill_sweep(tmp_path / "run", 8, SWEEP_SEED + 7, naive=True)
    print(f"\nin-place control: {r}")
    assert r["lost"] >= 2


TINY = dict(n_envs=4, n_steps=64, batch_size=128, n_epochs=1, eval_freq=256, eval_cases=1,
            env_kwargs={"turbulence": "none"})


def _train_cmd(out: Path, steps: int, *extra: str) -> list[str]:
    sets = [*extra, f"--set=n_steps={TINY['n_steps']}", f"--set=batch_size={TINY['batch_size']}",
            "--set=n_epochs=1", '--set=env_kwargs={"turbulence": "none"}']
    return ["train.py", "--task", "Stabilize", "--timesteps", str(steps), "--n-envs", "4",
            "--eval-freq", "256", "--eval-cases", "1", "--out", str(out), "--no-progress",
            "--verbose", "0", *sets]


def test_sigkill_during_training_then_resume(tmp_path: Path) -> None:
    """Killed at a random moment after its first checkpoint, a run resumes from the newest
    usable one."""
    from agents.config import CONFIGS
    from agents.ppo import train

    rng = np.random.default_rng(SWEEP_SEED + 1)
    out = tmp_path / "run"
    proc = _spawn(_train_cmd(out, 10**7))
    t_end = time.monotonic() + 120
    while not (out / "checkpoints").exists() and time.monotonic() < t_end:
        time.sleep(0.05)
    assert (out / "checkpoints").exists(), "no periodic checkpoint within 120 s"
    time.sleep(rng.uniform(0.0, 1.5))
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=30)
    ck = checkpoint.latest(out)
    cfg = dataclasses.replace(CONFIGS["Stabilize"], **TINY)  # type: ignore[arg-type]
    meta = train(cfg, 0, out, resume=out, timesteps=256, progress_bar=False)
    assert meta["timesteps"] >= ck.num_timesteps + 256
    assert checkpoint.read(out / "model").num_timesteps == meta["timesteps"]


@pytest.mark.parametrize("gap", [0.0, 0.02, 0.3])
def test_two_ctrl_c_still_leave_a_model(tmp_path: Path, gap: float) -> None:
    """A new run (no checkpoint of model/ yet) stopped by two Ctrl-C's ``gap`` s apart."""
    out = tmp_path / "run"
    # a large network makes the final save long enough (~0.1 s) for the second Ctrl-C
    proc = _spawn(_train_cmd(out, 10**7, "--set=net_arch=[1024,1024]"))
    t_end = time.monotonic() + 120
    # training under way: its first periodic checkpoint (not a fixed delay, which a busy
    # machine can outlast before the first step)
    while not (out / "checkpoints").exists() and time.monotonic() < t_end:
        time.sleep(0.05)
    assert (out / "checkpoints").exists(), "no periodic checkpoint within 120 s"
    proc.send_signal(signal.SIGINT)
    time.sleep(gap)
    proc.send_signal(signal.SIGINT)
    out_text, _ = proc.communicate(timeout=120)
    # 130 from train.py, or killed by the second SIGINT once train() had returned
    assert proc.returncode in (130, -signal.SIGINT), out_text[-2000:]
    ck = checkpoint.read(out / "model")
    assert ck.num_timesteps > 0
    assert "interrupted" in out_text
