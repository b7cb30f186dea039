"""PPO agents for the ALSR envs (stable-baselines3): configs, env factories, callbacks,
training and evaluation. Needs the ``rl`` extra."""

import os

# Evaluation and training work on 13x13 matrices and small networks, where a threaded BLAS
# only adds contention (measured: the EKF ran several times slower with it); this applies
# when agents is imported before numpy, as ``python -m agents.compare`` does.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
