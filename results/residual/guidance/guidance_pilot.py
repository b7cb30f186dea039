"""Pilot: a residual on the guidance, not on the controls (ForcedLanding).

    python results/residual/guidance/guidance_pilot.py --out runs/gres [--steps 3000000]

The shipped residual adds a scaled correction to the LQR + EKF's actions, and neither
its training noise nor its corrections change a landing (``results/residual/``). This
one moves the references the gains act on instead (``LQRController.reference_offset``):
the network's action in [-1, 1]^4 times (3 m/s of forward speed, 10 deg of bank, 3 deg of
pitch, 5 rad/s of rotor speed) is added to the guidance's references at every step, the
base's action goes to the env unchanged. PPO with the residual ForcedLanding config's
hyperparameters (64 envs x 256-step rollouts), observations normalised as the shipped
agents'; the final network is scored (nothing selected), deterministic, on 50 light and
50 moderate v1 validation cases against the base alone. Not part of the package: a
one-off script, its result in ``results/residual/README.md`` (the JSON beside it).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecNormalize

from agents.config import residual_config
from agents.ppo import policy_action
from agents.residual import ResidualLQRVecEnv, lqr_base
from alsr_gym.envs.sb3 import AutogyroSB3VecEnv
from alsr_gym.evaluation import evaluate_batch
from baselines.controller import NZ

LEVELS = ["light", "moderate"]
TASK = "ForcedLanding"
# the reference channels moved (columns of the LQR's reference vector) and their scales
CHANNELS = {"forward speed": (0, 3.0), "bank": (6, np.radians(10.0)),
            "pitch": (7, np.radians(3.0)), "rotor speed": (11, 5.0)}


def offsets(actions: np.ndarray) -> np.ndarray:
    """The reference offsets (n, NZ) of network actions (n, 4) in [-1, 1]."""
    a = np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0)
    out = np.zeros((len(a), NZ))
    for k, (col, scale) in enumerate(CHANNELS.values()):
        out[:, col] = scale * a[:, k]
    return out


class GuidanceResidualVecEnv(ResidualLQRVecEnv):
    """The batched env flown by the LQR + EKF, the agent's action moving its references
    (the residual's wrapper, its base restarted with each env, but nothing added to the
    base's action)."""

    def __init__(self, venv: Any) -> None:
        super().__init__(venv, scale=0.0)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (len(CHANNELS),), np.float32)

    def step_async(self, actions: np.ndarray) -> None:
        assert self._obs is not None, "reset() first"
        self.base.reference_offset = offsets(np.reshape(actions, (self.num_envs, -1)))
        act, _ = self.base.predict(self._obs, None, self._start)
        self._start[:] = False
        self.venv.step_async(act)


class GuidanceResidualPolicy:
    """The trained network on the base's references, for ``evaluate_batch``."""

    name = "guidance residual"
    batched = True

    def __init__(self, model: Any, obs_rms: Any) -> None:
        self.model = model
        self.mean = np.asarray(obs_rms.mean)
        self.std = np.sqrt(np.asarray(obs_rms.var) + 1e-8)
        self.base = lqr_base(TASK)

    def reset(self) -> None:
        self.base.reset()

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        o = np.clip((np.asarray(obs) - self.mean) / self.std, -10.0, 10.0)
        a = policy_action(self.model, o.astype(np.float32), deterministic)
        self.base.reference_offset = offsets(np.reshape(a, (len(o), -1)))
        act, _ = self.base.predict(obs, None, episode_start)
        return np.asarray(act, dtype=np.float32), state


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--steps", type=int, default=3_000_000)
    p.add_argument("--log-std", type=float, default=-2.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--cases", type=int, default=50)
    a = p.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)
    config = dataclasses.replace(residual_config(TASK), n_steps=256, log_std_init=a.log_std)
    raw = AutogyroSB3VecEnv(TASK, config.n_envs, seed=a.seed, **config.env_kwargs)
    venv = VecNormalize(GuidanceResidualVecEnv(raw), norm_obs=True, norm_reward=True,
                        clip_obs=10.0, gamma=config.gamma)
    model = PPO("MlpPolicy", venv, seed=a.seed, device="cpu", **config.ppo_kwargs())
    t0 = time.time()
    model.learn(a.steps)
    wall = time.time() - t0
    policy = GuidanceResidualPolicy(model.policy, venv.obs_rms)
    policy.model.set_training_mode(False)
    scores, returns = {}, {}
    for name, ctrl in (("base", lqr_base(TASK)), ("guidance residual", policy)):
        res = evaluate_batch(ctrl, TASK, LEVELS, a.cases, split="validation",
                             set_version="v1")
        rows = {lev: res[i * a.cases:(i + 1) * a.cases] for i, lev in enumerate(LEVELS)}
        scores[name] = {lev: [bool(r["success"]) for r in rs] for lev, rs in rows.items()}
        returns[name] = {lev: [float(r["return"]) for r in rs] for lev, rs in rows.items()}
    lines = []
    for lev in LEVELS:
        b, r = np.array(scores["base"][lev]), np.array(scores["guidance residual"][lev])
        rb, rr = np.mean(returns["base"][lev]), np.mean(returns["guidance residual"][lev])
        lines.append(f"{lev}: base {b.mean():.2f}, guidance residual {r.mean():.2f} "
                     f"(won {int((r & ~b).sum())}, lost {int((~r & b).sum())}); mean "
                     f"return {rb:.1f} -> {rr:.1f}")
    print("\n".join(lines), f"\ntrained {a.steps} steps in {wall:.0f} s", flush=True)
    (out / "result.json").write_text(json.dumps({
        "task": TASK, "steps": a.steps, "log_std_init": a.log_std, "seed": a.seed,
        "cases": a.cases, "channels": {k: list(v) for k, v in CHANNELS.items()},
        "wall_clock_s": wall, "success": scores, "return": returns, "summary": lines},
        indent=1))
    model.save(out / "model.zip")
    venv.save(str(out / "vecnormalize.pkl"))


if __name__ == "__main__":
    main()
