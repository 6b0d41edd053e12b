"""Gymnasium env classes: single-vehicle envs and native vector envs."""

from .corner_env import CornerEnv, CornerGearEnv, CourseEnv, LaneChangeEnv
from .vector_env import (
    CornerGearVectorEnv,
    CornerVectorEnv,
    CourseVectorEnv,
    LaneChangeVectorEnv,
)

__all__ = [
    "CornerEnv",
    "CornerGearEnv",
    "CornerGearVectorEnv",
    "CornerVectorEnv",
    "CourseEnv",
    "CourseVectorEnv",
    "LaneChangeEnv",
    "LaneChangeVectorEnv",
]
