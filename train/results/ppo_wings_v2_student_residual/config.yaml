algo: ppo
checkpoint_freq: 250000
curve_freq: 250000
env_id: WaveGliderWings-v2
env_kwargs:
  motion_history: 4
env_threads: 2
eval_freq: 0
frame_stack: 1
hyperparameters:
  learning_rate: lin_0.0005007639773312248
name: ppo_wings_v2_student_residual
num_envs: 64
out: /work/long-out
privileged: false
progress: false
propeller: false
residual: 0.1
residual_base_gains: null
residual_base_run: /work/long-out/dagger_wings_v2_h4
seed: 0
timesteps: 1000000
torch_threads: 1
