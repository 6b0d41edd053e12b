"""Training: ``python -m train.ppo`` (SB3 PPO on the native batch, zoo-format
hyperparameters in ``train/hyperparams/ppo.yml``) and :func:`train.bench.measure`."""
