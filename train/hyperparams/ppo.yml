# PPO hyperparameters in RL Baselines3 Zoo format, keyed by env id. Read by
# `python -m train.ppo` and by `python -m rl_zoo3.train --algo ppo --env ENV_ID
# --gym-packages tracked_env -conf train/hyperparams/ppo.yml`.
#
# Chosen for throughput on 2 cores as much as for learning: 64 vehicles in one native
# batch (one kernel call per step), rollouts of 64 x 128 = 8192 steps, few large
# minibatches (4 of 2048) over 5 epochs, a 64-64 network. SB3's defaults (2048-step
# rollouts of one env, minibatches of 64, 10 epochs) spend most of the wall time in
# the update.
CVRT-Corner-v0:
  # the policy's belt speeds are relative to the demanded pace (tracked_env.adapters.pace_relative):
  # an untrained policy drives straight at the pace instead of braking to a stop
  env_wrapper: tracked_env.adapters.pace_relative.PaceRelativeAction
  n_envs: 64
  n_timesteps: !!float 2e6
  policy: MlpPolicy
  normalize: true
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  ent_coef: 0.0
  clip_range: 0.2
  max_grad_norm: 0.5
  vf_coef: 0.5
  policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh, log_std_init=-2.0)"

CVRT-CornerGear-v0:
  n_envs: 64
  n_timesteps: !!float 2e6
  policy: MlpPolicy
  normalize: true
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  ent_coef: 0.01
  clip_range: 0.2
  max_grad_norm: 0.5
  vf_coef: 0.5
  policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh)"

# The other courses, with the corner's settings (the same observation and actions).
CVRT-Course-v0:
  env_wrapper: tracked_env.adapters.pace_relative.PaceRelativeAction
  n_envs: 64
  n_timesteps: !!float 2e6
  policy: MlpPolicy
  normalize: true
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  ent_coef: 0.0
  clip_range: 0.2
  max_grad_norm: 0.5
  vf_coef: 0.5
  policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh, log_std_init=-2.0)"

CVRT-LaneChange-v0:
  env_wrapper: tracked_env.adapters.pace_relative.PaceRelativeAction
  n_envs: 64
  n_timesteps: !!float 2e6
  policy: MlpPolicy
  normalize: true
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  ent_coef: 0.0
  clip_range: 0.2
  max_grad_norm: 0.5
  vf_coef: 0.5
  policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh, log_std_init=-2.0)"
