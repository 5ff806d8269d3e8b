# SAC per env id, in the RL Zoo's layout: every entry is what `python -m rl_zoo3.train --algo
# sac --env ID --gym-packages waveglider -conf train/hyperparams/sac.yml` reads as it is (the
# policy, the observation and reward normalisation, the budget of the committed model
# n_timesteps and n_envs, and the algorithm's keyword arguments in stable-baselines3 names).
# `python -m train.train --algo sac --env ID` reads the same entry (train/config.py); flags and
# a --config file override. Observations and rewards are normalised (VecNormalize, its gamma
# the algorithm's), as the committed sac_wings_v1 was trained.

WaveGliderWings-v1:
  policy: MlpPolicy
  normalize: {norm_obs: true, norm_reward: true}
  n_timesteps: 150000
  n_envs: 4
  learning_rate: 3.0e-4
  buffer_size: 200000
  batch_size: 256
  gamma: 0.99
  train_freq: 4
  gradient_steps: 1
  learning_starts: 5000
  policy_kwargs: {net_arch: [64, 64]}
