"""Adapters of the envs to other libraries: the pace-relative action as Gymnasium
wrappers (any RL library) and Stable-Baselines3's VecEnv (the only SB3 import)."""
