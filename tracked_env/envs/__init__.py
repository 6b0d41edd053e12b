"""Gymnasium env classes: single-vehicle envs and native vector envs."""

from .corner_env import CornerEnv, CornerGearEnv
from .vector_env import CornerGearVectorEnv, CornerVectorEnv

__all__ = ["CornerEnv", "CornerGearEnv", "CornerGearVectorEnv", "CornerVectorEnv"]
