# PPO hyperparameters per env id, in the RL Zoo's layout: the algorithm's keyword arguments
# (stable-baselines3 names) beside the budget of the committed model (n_timesteps, n_envs).
# `python -m train.train --env ID` reads the entry of ID; flags and a --config file override.
# Observations and rewards are normalised (VecNormalize, gamma as below) for every entry.
# How these were chosen: train/README.md ("Hyperparameters").

WaveGliderWings-v1: &transit
  n_timesteps: 300000
  n_envs: 16
  n_steps: 256
  batch_size: 512
  n_epochs: 10
  learning_rate: 3.0e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs: {net_arch: [64, 64]}

WaveGlider-v1:
  <<: *transit

WaveGliderStation-v0:
  <<: *transit
  n_timesteps: 400000
  n_steps: 480

WaveGliderWaypoint-v0:
  <<: *transit
  n_timesteps: 600000
  n_steps: 512
  gamma: 0.995
  gae_lambda: 0.98
