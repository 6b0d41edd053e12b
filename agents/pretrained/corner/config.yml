env_id: CVRT-Corner-v0
env_kwargs:
  reward_late: 3
seed: 0
n_envs: 64
timesteps: 2506752
timesteps_requested: 2500000
hyperparams:
  n_envs: 64
  n_timesteps: 2506752
  normalize: true
  policy: MlpPolicy
  learning_rate: lin_3e-4
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  clip_range_vf: null
  normalize_advantage: true
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  use_sde: false
  sde_sample_freq: -1
  rollout_buffer_class: null
  rollout_buffer_kwargs: null
  target_kl: null
  stats_window_size: 100
  policy_kwargs: dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh,
    log_std_init=-2.0)
  env_wrapper: agents.pace_action.PaceResidual
eval:
  episodes: 500
  seed: 1000003
  results:
    ppo:
      episodes: 500
      successes: 451
      success_rate: 0.902
      success_ci:
      - 0.8727939491335183
      - 0.9250760811353939
      losses_of_control: 49
      loc_rate: 0.098
      loc_ci:
      - 0.07492391886460623
      - 0.12720605086648182
      by_kind:
        numerical: 0
        rollover: 0
        spin_out: 0
        road_departure: 49
      truncated: 0
      mean_speed: 6.0239941252759275
      mean_time_s: 13.084599999999977
    path:
      episodes: 500
      successes: 338
      success_rate: 0.676
      success_ci:
      - 0.6337715143893493
      - 0.7155447177681845
      losses_of_control: 162
      loc_rate: 0.324
      loc_ci:
      - 0.2844552822318157
      - 0.3662284856106508
      by_kind:
        numerical: 0
        rollover: 3
        spin_out: 2
        road_departure: 157
      truncated: 0
      mean_speed: 7.475699287831427
      mean_time_s: 10.123799999999989
run:
  status: finished
  num_timesteps: 2506752
  train_wall_time_s: 186.54
  segments:
  - - 0
    - 2506752
    - 186.54
  started_utc: '2026-12-15T00:52:45.471608+00:00'
  versions:
    python: 3.11.7
    numpy: 2.4.6
    numba: 0.68.1
    gymnasium: 1.4.0
    stable-baselines3: 2.9.2
    torch: 2.13.0+cpu
    tracked-env: 0.1.0
  command: python -m train.ppo --env CVRT-Corner-v0 --timesteps 2500000 --env-kwargs
    reward_late=3 --out runs/corner-k --eval-episodes 500 --no-progress-bar
  steps_per_s: 13438.1
