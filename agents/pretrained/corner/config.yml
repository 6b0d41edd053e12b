env_id: CVRT-Corner-v0
env_kwargs:
  reward_finish: 30
  reward_late: 6
seed: 0
n_envs: 64
timesteps: 4005888
timesteps_requested: 4000000
hyperparams:
  n_envs: 64
  n_timesteps: 4005888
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
      successes: 407
      success_rate: 0.814
      success_ci:
      - 0.7775459059402153
      - 0.8456660082499298
      losses_of_control: 93
      loc_rate: 0.186
      loc_ci:
      - 0.1543339917500702
      - 0.22245409405978459
      by_kind:
        numerical: 0
        rollover: 2
        spin_out: 1
        road_departure: 90
      truncated: 0
      mean_speed: 7.69867768173874
      mean_time_s: 9.859199999999982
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
  num_timesteps: 4005888
  train_wall_time_s: 224.08
  segments:
  - - 0
    - 4005888
    - 224.08
  started_utc: '2026-12-15T01:57:48.723542+00:00'
  versions:
    python: 3.11.7
    numpy: 2.4.6
    numba: 0.68.1
    gymnasium: 1.4.0
    stable-baselines3: 2.9.2
    torch: 2.13.0+cpu
    tracked-env: 0.1.0
  command: python -m train.ppo --env CVRT-Corner-v0 --timesteps 4000000 --env-kwargs
    reward_finish=30 reward_late=6 --out /tmp/exp/B --eval-episodes 500 --eval-seed
    1000003 --no-progress-bar
  steps_per_s: 17877.0
