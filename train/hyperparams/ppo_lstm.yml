# RecurrentPPO (sb3-contrib) per env id, in the RL Zoo's layout and under its name for the
# algorithm: every entry is what `python -m rl_zoo3.train --algo ppo_lstm --env ID
# --gym-packages waveglider -conf train/hyperparams/ppo_lstm.yml` reads as it is (the policy,
# the observation and reward normalisation, the budget n_timesteps and n_envs, and the
# algorithm's keyword arguments in stable-baselines3 names). `python -m train.train --algo
# ppo_lstm --env ID` reads the same entry (train/config.py), its n_envs included when no
# --num-envs is given; flags and a --config file override. Observations and rewards are
# normalised (VecNormalize, its gamma the algorithm's) for every entry, as for PPO.
# The memory is the LSTM's: the observation has no motion history unless a run asks for one
# (env_kwargs: {motion_history: N} in a --config file). The critic has an LSTM of its own
# (enable_critic_lstm): in a sea whose wave phase is not observed the value of a state
# depends on the history as much as the action does, and a feed-forward critic would only
# see the present observation; it costs training time alone, the deployed policy is the
# actor's. Budgets, batches, gamma and lambda are those of PPO's entries for the same ids
# (ppo.yml), not the result of a search of their own.

# The committed RecurrentPPO run: residual on the tuned wave-aware controller of
# train/results/guidance.json (which reads the last step's rates, hence one step of motion
# history), 1 M env steps, against PPO's residual run of the same id at the same budget
# (its learning curve) and its 5 M steps (docs/training.md). Other ids: `python -m
# train.train --algo ppo_lstm --env ID --config run.yaml` with these values.
WaveGliderWings-v2:
  policy: MlpLstmPolicy
  normalize: {norm_obs: true, norm_reward: true}
  env_kwargs: {motion_history: 1}
  n_timesteps: 1000000
  n_envs: 64
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  learning_rate: 3.0e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs: {net_arch: [64, 64], lstm_hidden_size: 64, enable_critic_lstm: true}
