"""PPO training on the batched SB3 VecEnv, with observation normalisation saved with the
model, evaluation on the fixed sets during training, checkpoints, resume and TensorBoard.

Output folder layout::

    OUT/config.json         the PPOConfig, seed, versions
    OUT/model.zip           final (or interrupted) model
    OUT/vecnormalize.pkl    observation-normalisation statistics for model.zip
    OUT/best/               best model on the fixed evaluation cases so far
    OUT/checkpoints/        periodic checkpoints (model + statistics)
    OUT/learning_curve.csv  timesteps, wall time, eval success, eval return
    OUT/tb/                 TensorBoard logs
"""

from __future__ import annotations

import csv
import json
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from .config import PPOConfig
from .evaluate import evaluate, summarize


def make_vec_env(config: PPOConfig, seed: int, n_envs: int | None = None) -> Any:
    """The batched SB3 VecEnv of a task (residual-LQR wrapped if the config says so)."""
    from alsr_gym.envs.sb3 import AutogyroSB3VecEnv

    venv = AutogyroSB3VecEnv(config.task, n_envs or config.n_envs, seed=seed, **config.env_kwargs)
    if config.residual:
        from .residual import ResidualLQRVecEnv

        venv = ResidualLQRVecEnv(venv, config.residual_scale)
    return venv


class PPOPolicy:
    """A trained PPO model with its frozen normalisation statistics, as a controller."""

    name = "PPO"

    def __init__(
        self,
        model: Any,
        obs_rms: Any,
        clip_obs: float = 10.0,
        epsilon: float = 1e-8,
        residual_scale: float | None = None,
        task: str | None = None,
    ) -> None:
        self.model = model
        self.mean = np.asarray(obs_rms.mean)
        self.std = np.sqrt(np.asarray(obs_rms.var) + epsilon)
        self.clip = clip_obs
        self.residual_scale = residual_scale
        self.base: Any = None
        if residual_scale is not None:
            from baselines.controller import LQRController

            self.base = LQRController.for_task(task or "Stabilize")
            self.name = "residual PPO"

    def reset(self) -> None:
        if self.base is not None:
            self.base.reset()

    def predict(
        self,
        obs: np.ndarray,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        o = np.clip((np.asarray(obs) - self.mean) / self.std, -self.clip, self.clip)
        a, _ = self.model.predict(o.astype(np.float32), deterministic=deterministic)
        if self.base is not None:
            base, _ = self.base.predict(obs)
            a = np.clip(base + self.residual_scale * a, -1.0, 1.0)
        return np.asarray(a, dtype=np.float32), state

    @classmethod
    def load(cls, folder: str | Path, which: str = "model") -> PPOPolicy:
        """Load ``folder/model.zip`` (or ``best/model.zip`` with ``which="best"``)."""
        import pickle

        from stable_baselines3 import PPO

        folder = Path(folder)
        sub = folder / "best" if which == "best" else folder
        model = PPO.load(sub / "model.zip", device="cpu")
        with open(sub / "vecnormalize.pkl", "rb") as f:
            vn = pickle.load(f)
        # checkpoints and best/ live inside the run folder, next to its config.json
        cfg_path = next(p / "config.json" for p in (folder, *folder.parents)
                        if (p / "config.json").exists())
        cfg = json.loads(cfg_path.read_text())["config"]
        scale = cfg["residual_scale"] if cfg.get("residual") else None
        return cls(model, vn.obs_rms, vn.clip_obs, vn.epsilon, scale, cfg["task"])


def _save(model: Any, venv: Any, folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    model.save(folder / "model.zip")
    venv.save(str(folder / "vecnormalize.pkl"))


def train(
    config: PPOConfig,
    seed: int,
    out: str | Path,
    *,
    resume: str | Path | None = None,
    timesteps: int | None = None,
    progress_bar: bool = True,
    verbose: int = 0,
) -> dict[str, Any]:
    """Train PPO on ``config.task``; Ctrl-C saves a checkpoint and returns.

    Returns a summary dict (timesteps, wall time, final evaluation).
    """
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import VecNormalize

    torch.set_num_threads(1)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    total = int(timesteps or config.total_timesteps)
    venv = make_vec_env(config, seed)
    if resume is not None:
        venv = VecNormalize.load(str(Path(resume) / "vecnormalize.pkl"), venv)
        venv.training = True
        model = PPO.load(Path(resume) / "model.zip", env=venv, device="cpu")
    else:
        venv = VecNormalize(
            venv, norm_obs=True, norm_reward=True, clip_obs=10.0, gamma=config.gamma
        )
        model = PPO(
            "MlpPolicy",
            venv,
            n_steps=config.n_steps,
            batch_size=config.batch_size,
            n_epochs=config.n_epochs,
            learning_rate=config.learning_rate,
            gamma=config.gamma,
            gae_lambda=config.gae_lambda,
            clip_range=config.clip_range,
            ent_coef=config.ent_coef,
            vf_coef=config.vf_coef,
            max_grad_norm=config.max_grad_norm,
            seed=seed,
            device="cpu",
            verbose=verbose,
            tensorboard_log=str(out / "tb"),
            policy_kwargs={"net_arch": list(config.net_arch), "log_std_init": config.log_std_init},
        )
    meta = {
        "config": config.to_dict(),
        "seed": seed,
        "resumed_from": str(resume) if resume else None,
        "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
    }
    (out / "config.json").write_text(json.dumps(meta, indent=1))
    curve_path = out / "learning_curve.csv"
    new_curve = not curve_path.exists() or resume is None
    t_start = time.perf_counter()
    best = {"score": -np.inf}

    class FixedSetEval(BaseCallback):
        """Evaluate on the fixed cases every ``eval_freq`` steps; keep the best model."""

        def __init__(self) -> None:
            super().__init__()
            self.next_eval = config.eval_freq

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next_eval:
                self.next_eval += config.eval_freq
                self._evaluate()
            return True

        def _evaluate(self) -> None:
            pol = PPOPolicy(
                self.model,
                venv.obs_rms,
                venv.clip_obs,
                venv.epsilon,
                config.residual_scale if config.residual else None,
                config.task,
            )
            res = evaluate(
                pol,
                config.task,
                config.eval_turbulence,
                config.eval_cases,
                {k: v for k, v in config.env_kwargs.items() if k != "turbulence"},
            )
            s = summarize(res)
            ret = s.metrics["return"][0]
            score = s.success + 1e-4 * ret
            row = [
                self.num_timesteps,
                round(time.perf_counter() - t_start, 1),
                round(s.success, 4),
                round(ret, 3),
            ]
            with open(curve_path, "a", newline="") as f:
                csv.writer(f).writerow(row)
            self.logger.record("eval/success", s.success)
            self.logger.record("eval/return", ret)
            if score > best["score"]:
                best["score"] = score
                _save(self.model, venv, out / "best")
            if verbose or os.environ.get("ALSR_VERBOSE"):
                print(
                    f"eval at {self.num_timesteps}: success {s.success:.2f}, return {ret:.1f}",
                    flush=True,
                )

    class Checkpoint(BaseCallback):
        def __init__(self, every: int) -> None:
            super().__init__()
            self.every = every
            self.next = every

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next:
                self.next += self.every
                _save(self.model, venv, out / "checkpoints" / f"step_{self.num_timesteps}")
            return True

    if new_curve:
        with open(curve_path, "w", newline="") as f:
            csv.writer(f).writerow(["timesteps", "wall_s", "eval_success", "eval_return"])
    evaluator = FixedSetEval()
    start_steps = int(model.num_timesteps)
    interrupted = False
    try:
        model.learn(
            total_timesteps=total,
            callback=[evaluator, Checkpoint(config.eval_freq * 2)],
            progress_bar=progress_bar,
            reset_num_timesteps=resume is None,
            tb_log_name="ppo",
        )
    except KeyboardInterrupt:
        interrupted = True
        print("interrupted: saving a checkpoint", flush=True)
    wall = time.perf_counter() - t_start
    _save(model, venv, out)
    if not interrupted:
        evaluator._evaluate()
    meta.update(
        {
            "timesteps": int(model.num_timesteps),
            "wall_clock_s": round(wall, 1),
            "interrupted": interrupted,
            "env_steps_per_s": round((model.num_timesteps - start_steps) / max(wall, 1e-9), 1),
        }
    )
    (out / "config.json").write_text(json.dumps(meta, indent=1))
    return meta
