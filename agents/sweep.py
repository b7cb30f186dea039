"""Seed-by-configuration training sweeps through Ray: one command on a laptop or a cluster.

    python -m agents.sweep --tasks Stabilize Recovery --agents ppo residual --seeds 0 1 2 \\
        --out runs/v1 [--workers 2] [--address auto | ray://head:10001] [--set KEY=JSON ...]

Each job trains one agent (``ppo``: plain PPO; ``residual``: PPO on the LQR + EKF) on one
task with one seed and the task's config (:data:`agents.config.CONFIGS`, ``--set``
overriding fields) into ``OUT/<agent>_<task>_s<seed>/`` (:func:`agents.ppo.train`: one
torch thread per job). Without ``--address`` Ray starts an embedded local instance of
``--workers`` CPUs (default: all of this machine's); with one, the jobs go to that
cluster (whose workers must have this package installed). The sweep is resumable: a
finished job is skipped, an interrupted one continues from its newest checkpoint. Jobs
are started longest first; progress and the estimated time left (from every job's steps,
the running ones' read from their learning curves) are printed as jobs finish and every
5 min, and ``OUT/sweep.json`` lists every job's outcome.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

from .config import CONFIGS, PPOConfig, residual_config

AGENTS = ("ppo", "residual")
THREAD_VARS = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
               "MKL_NUM_THREADS")


@dataclasses.dataclass(frozen=True)
class Job:
    """One training run of a sweep."""

    agent: str
    task: str
    seed: int
    config: PPOConfig

    @property
    def name(self) -> str:
        return f"{self.agent}_{self.task.lower()}_s{self.seed}"


def job_config(agent: str, task: str, changes: dict[str, Any]) -> PPOConfig:
    """The config of an agent on a task: the task's (:func:`agents.config.residual_config`
    for ``residual``), then ``changes`` (PPOConfig fields)."""
    if agent not in AGENTS:
        raise ValueError(f"unknown agent {agent!r}; choose one of {AGENTS}")
    base = residual_config(task) if agent == "residual" else CONFIGS[task]
    return dataclasses.replace(base, **changes)


def state_of(folder: Path, config: PPOConfig) -> str:
    """``done`` (trained to the config's steps), ``partial`` (can resume) or ``new``."""
    meta_path = folder / "config.json"
    if not meta_path.exists():
        return "new"
    try:
        meta = json.loads(meta_path.read_text())
    except ValueError:
        return "partial"
    finished = meta.get("timesteps", 0) >= config.total_timesteps and not meta.get(
        "interrupted", True
    )
    return "done" if finished else "partial"


def run_job(job: Job, out: str) -> dict[str, Any]:
    """Train one job to its config's step count (resuming what a previous sweep left)."""
    from . import checkpoint
    from .ppo import train

    folder = Path(out) / job.name
    state = state_of(folder, job.config)
    if state == "done":
        return {"job": job.name, "state": "done before", "wall_clock_s": 0.0}
    resume = None
    steps = None
    if state == "partial":
        try:
            ck = checkpoint.latest(folder)
            resume, steps = folder, max(1, job.config.total_timesteps - ck.num_timesteps)
        except (OSError, ValueError):
            resume = None  # nothing usable: start afresh
    meta = train(job.config, job.seed, folder, resume=resume, timesteps=steps,
                 overwrite=resume is None and folder.exists(), progress_bar=False)
    return {"job": job.name, "state": "interrupted" if meta["interrupted"] else "trained",
            "timesteps": meta["timesteps"], "wall_clock_s": meta["wall_clock_s"]}


# seconds between progress lines while no job finishes
PROGRESS_EVERY_S = 300.0


def steps_recorded(folder: Path) -> int:
    """The steps a run folder's learning curve has reached, 0 without one: a running job's
    progress where the driver can read its folder (on a cluster without a shared folder
    the running jobs count as not started, and the estimate waits for them to finish)."""
    try:
        rows = (folder / "learning_curve.csv").read_text().splitlines()
        return int(rows[-1].split(",")[0])
    except (OSError, ValueError, IndexError):
        return 0


def time_left(elapsed: float, done: float, total: float) -> str:
    """The estimate of the time left, from the steps trained so far (of every job, the
    running ones' included: jobs run side by side) at the rate so far."""
    if done <= 0:
        return "time left not known yet"
    return f"about {elapsed * max(total - done, 0.0) / done / 60:.0f} min left"


def jobs_of(tasks: list[str], agents: list[str], seeds: list[int],
            changes: dict[str, Any]) -> list[Job]:
    jobs = [Job(a, t, s, job_config(a, t, changes)) for a in agents for t in tasks for s in seeds]
    # longest first (residual runs step an LQR per env): the last jobs to start are short
    cost = {"ppo": 1.0, "residual": 2.5}
    return sorted(jobs, key=lambda j: -cost[j.agent] * j.config.total_timesteps)


def sweep(jobs: list[Job], out: Path, workers: int | None, address: str | None) -> list[Any]:
    """Run ``jobs`` through Ray; returns their outcomes in finishing order."""
    import ray

    out.mkdir(parents=True, exist_ok=True)
    # one thread per job for the compiled core and BLAS, set before a worker imports them:
    # a job's batched EKF and Jacobians slowed several-fold with threads competing
    env = {"env_vars": {v: "1" for v in THREAD_VARS}}
    if address is None:
        ray.init(num_cpus=workers or os.cpu_count(), include_dashboard=False,
                 log_to_driver=False, runtime_env=env)
    else:
        ray.init(address=address, log_to_driver=False, runtime_env=env)
    remote = ray.remote(num_cpus=1, max_retries=0)(run_job)
    todo = [j for j in jobs if state_of(out / j.name, j.config) != "done"]
    print(f"sweep: {len(jobs)} jobs, {len(jobs) - len(todo)} already done, "
          f"{len(todo)} to run on {int(ray.cluster_resources().get('CPU', 0))} CPUs", flush=True)
    # the steps each job still has to train (a resumed one continues from its curve's)
    start = {j.name: steps_recorded(out / j.name) for j in todo}
    work = {j.name: max(j.config.total_timesteps - start[j.name], 1) for j in todo}
    pending = {remote.remote(j, str(out)): j for j in todo}
    t0 = time.perf_counter()
    outcomes: list[Any] = []
    try:
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1, timeout=PROGRESS_EVERY_S)
            if ready:
                job = pending.pop(ready[0])
                try:
                    res = ray.get(ready[0])
                except Exception as e:
                    res = {"job": job.name, "state": f"failed: {e}"}
                outcomes.append(res)
                (out / "sweep.json").write_text(json.dumps(outcomes, indent=1) + "\n")
                head = f"sweep: {len(outcomes)}/{len(todo)} {res['job']} {res['state']}"
            else:
                head = f"sweep: {len(outcomes)}/{len(todo)} done"
            running = {j.name for j in pending.values()}
            done = sum(work[n] if n not in running else
                       min(max(steps_recorded(out / n) - start[n], 0), work[n])
                       for n in work)
            elapsed = time.perf_counter() - t0
            print(f"{head} ({elapsed / 60:.1f} min so far, "
                  f"{time_left(elapsed, done, sum(work.values()))})", flush=True)
    finally:
        ray.shutdown()
    return outcomes


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="agents.sweep", description=__doc__.splitlines()[0])
    p.add_argument("--tasks", nargs="+", default=sorted(CONFIGS), choices=sorted(CONFIGS))
    p.add_argument("--agents", nargs="+", default=list(AGENTS), choices=AGENTS)
    p.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    p.add_argument("--out", default="runs/v1")
    p.add_argument("--workers", type=int, default=None,
                   help="CPUs of the embedded Ray instance (default all)")
    p.add_argument("--address", default=None,
                   help="an existing Ray cluster (e.g. auto or ray://head:10001)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=JSON",
                   help="override a PPOConfig field in every job")
    args = p.parse_args(argv)
    from .ppo import MAX_SEED

    if any(not 0 <= s < MAX_SEED for s in args.seeds):
        p.error(f"--seeds must be in [0, {MAX_SEED})")
    if args.workers is not None and args.workers < 1:
        p.error("--workers must be >= 1")
    changes: dict[str, Any] = {}
    fields = {f.name for f in dataclasses.fields(PPOConfig)} - {"task", "residual"}
    for item in args.set:
        key, eq, value = item.partition("=")
        if not eq or key not in fields:
            p.error(f"--set {item!r}: expected KEY=JSON with KEY one of {sorted(fields)}")
        try:
            changes[key] = json.loads(value)
        except json.JSONDecodeError:
            p.error(f"--set {item!r}: the value is not JSON")
    if isinstance(changes.get("net_arch"), list):
        changes["net_arch"] = tuple(changes["net_arch"])
    try:
        jobs = jobs_of(args.tasks, args.agents, args.seeds, changes)
    except (TypeError, ValueError) as e:
        p.error(str(e))
    outcomes = sweep(jobs, Path(args.out), args.workers, args.address)
    failed = [o for o in outcomes if str(o.get("state", "")).startswith("failed")]
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
