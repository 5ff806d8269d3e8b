# PPO per env id, in the RL Zoo's layout: every entry is what `python -m rl_zoo3.train --algo
# ppo --env ID --gym-packages waveglider -conf train/hyperparams/ppo.yml` reads as it is (the
# policy, the observation and reward normalisation, the budget of the committed model
# n_timesteps and n_envs, and the algorithm's keyword arguments in stable-baselines3 names).
# `python -m train.train --env ID` reads the same entry (train/config.py); flags and a
# --config file override. Observations and rewards are normalised (VecNormalize, its gamma the
# algorithm's) for every entry, as the committed models were trained.
# How these were chosen: docs/training.md (the search of train/search.py).

# The defaults of the transit ids (and the base of the others).
.transit: &transit
  policy: MlpPolicy
  normalize: {norm_obs: true, norm_reward: true}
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

# From the search `python -m train.search --env WaveGliderWings-v1 --trials 4 --timesteps
# 100000` (4 trials; this one scored 8.26 against 7.51 for the defaults on the tuning seeds).
WaveGliderWings-v1:
  <<: *transit
  gamma: 0.995
  gae_lambda: 0.98
  ent_coef: 0.001
  policy_kwargs: {net_arch: [128, 128]}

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

# The regular-wave ids (the committed ppo_wings and ppo_propeller runs).
WaveGliderWings-v0:
  <<: *transit
  n_timesteps: 1000000

WaveGlider-v0:
  <<: *transit
  n_timesteps: 600000

# The fast ids: 64 envs per batch (the Rust batch's cost per env step falls with its size, and
# PPO's per-step overhead with it). The anchor is where the Optuna searches started (their
# trial 0); each entry is its search's winner (train/results/search/ppo_<id>.json,
# docs/training.md), its motion history included. Their committed runs
# (train/results/*_residual/run.json) also record the residual scale on the tuned controller,
# a run setting rather than an algorithm argument.
.fast: &fast
  <<: *transit
  env_kwargs: {motion_history: 4}
  n_timesteps: 5000000
  n_envs: 64
  n_steps: 128
  batch_size: 2048
  n_epochs: 5

# Optuna trial 7 of 16 (train/results/search/ppo_WaveGliderWings-v2.json), residual 0.25.
WaveGliderWings-v2:
  <<: *fast
  env_kwargs: {motion_history: 1}
  n_steps: 256
  batch_size: 4096
  n_epochs: 10
  learning_rate: 0.0005007639773312248
  gamma: 0.999
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.001
  policy_kwargs: {net_arch: [256, 256], log_std_init: 0.0}

# Optuna trial 11 of 16 (train/results/search/ppo_WaveGlider-v2.json), residual 0.1.
WaveGlider-v2:
  <<: *fast
  env_kwargs: {motion_history: 1}
  n_steps: 256
  batch_size: 4096
  n_epochs: 5
  learning_rate: 0.0015569469780931286
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.1
  ent_coef: 0.01
  policy_kwargs: {net_arch: [128, 128], log_std_init: -1.0}

# Optuna trial 2 of 16 (train/results/search/ppo_WaveGliderWaypoint-v1.json), residual 0.25.
WaveGliderWaypoint-v1:
  <<: *fast
  env_kwargs: {motion_history: 1}
  n_steps: 256
  batch_size: 4096
  n_epochs: 10
  learning_rate: 0.0006184249844308965
  gamma: 0.999
  gae_lambda: 0.95
  clip_range: 0.1
  ent_coef: 0.01
  policy_kwargs: {net_arch: [128, 128], log_std_init: 0.0}

# Optuna trial 13 of 16 (train/results/search/ppo_WaveGliderStation-v1.json), residual 0.25.
WaveGliderStation-v1:
  <<: *fast
  env_kwargs: {motion_history: 1}
  n_steps: 256
  batch_size: 4096
  n_epochs: 10
  learning_rate: 0.0009123632624304086
  gamma: 0.99
  gae_lambda: 0.9
  clip_range: 0.1
  ent_coef: 0.01
  policy_kwargs: {net_arch: [256, 256], log_std_init: 0.0}

# The tethered glider's ids: their paper-vehicle counterparts' searched settings
# (WaveGlider-v2, WaveGliderWaypoint-v1, WaveGliderStation-v1), not searched again, on a
# budget of 1.5M steps (transit) and 1M (waypoint, station): its physics step costs about
# 1.7× the fast ids'.
WaveGliderTethered-v0:
  <<: *fast
  env_kwargs: {motion_history: 1}
  n_timesteps: 1500000
  n_steps: 256
  batch_size: 4096
  n_epochs: 5
  learning_rate: 0.0015569469780931286
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.1
  ent_coef: 0.01
  policy_kwargs: {net_arch: [128, 128], log_std_init: -1.0}

WaveGliderTetheredWaypoint-v0:
  <<: *fast
  env_kwargs: {motion_history: 1}
  n_timesteps: 1000000
  n_steps: 256
  batch_size: 4096
  n_epochs: 10
  learning_rate: 0.0006184249844308965
  gamma: 0.999
  gae_lambda: 0.95
  clip_range: 0.1
  ent_coef: 0.01
  policy_kwargs: {net_arch: [128, 128], log_std_init: 0.0}

WaveGliderTetheredStation-v0:
  <<: *fast
  env_kwargs: {motion_history: 1}
  n_timesteps: 1000000
  n_steps: 256
  batch_size: 4096
  n_epochs: 10
  learning_rate: 0.0009123632624304086
  gamma: 0.99
  gae_lambda: 0.9
  clip_range: 0.1
  ent_coef: 0.01
  policy_kwargs: {net_arch: [256, 256], log_std_init: 0.0}
