"""PPO agents for the ALSR envs (stable-baselines3): configs, env factories, callbacks,
training and evaluation. Needs the ``rl`` extra."""
