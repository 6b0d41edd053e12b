env_id: CVRT-CornerGear-v0
env_kwargs:
  reward_finish: 45
  reward_late: 3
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
  ent_coef: 0.01
  vf_coef: 0.5
  max_grad_norm: 0.5
  use_sde: false
  sde_sample_freq: -1
  rollout_buffer_class: null
  rollout_buffer_kwargs: null
  target_kl: null
  stats_window_size: 100
  policy_kwargs: dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh)
eval:
  episodes: 500
  seed: 1000003
  results:
    ppo:
      episodes: 500
      successes: 370
      success_rate: 0.74
      success_ci:
      - 0.6998260397638378
      - 0.7765142768146172
      losses_of_control: 130
      loc_rate: 0.26
      loc_ci:
      - 0.22348572318538285
      - 0.3001739602361623
      by_kind:
        numerical: 0
        rollover: 1
        spin_out: 28
        road_departure: 101
      truncated: 0
      mean_speed: 8.414323515188663
      mean_time_s: 8.416799999999986
    gear:
      episodes: 500
      successes: 276
      success_rate: 0.552
      success_ci:
      - 0.508179738010616
      - 0.5950273305813826
      losses_of_control: 224
      loc_rate: 0.448
      loc_ci:
      - 0.4049726694186174
      - 0.4918202619893841
      by_kind:
        numerical: 0
        rollover: 3
        spin_out: 34
        road_departure: 187
      truncated: 0
      mean_speed: 7.2964961587526105
      mean_time_s: 9.92239999999999
run:
  status: finished
  num_timesteps: 4005888
  train_wall_time_s: 295.72
  segments:
  - - 0
    - 4005888
    - 295.72
  started_utc: '2026-12-15T02:36:16.713533+00:00'
  versions:
    python: 3.11.7
    numpy: 2.4.6
    numba: 0.68.1
    gymnasium: 1.4.0
    stable-baselines3: 2.9.2
    torch: 2.13.0+cpu
    tracked-env: 0.1.0
  command: python -m train.ppo --env CVRT-CornerGear-v0 --timesteps 4000000 --env-kwargs
    reward_finish=45 reward_late=3 --out /tmp/exp/I --eval-episodes 500 --eval-seed
    1000003 --no-progress-bar
  steps_per_s: 13546.2
