"""Gymnasium env classes: single-vehicle envs and native vector envs."""

from .single_env import CornerEnv, CornerGearEnv, CourseEnv, DrivingEnv, LaneChangeEnv
from .vector_env import (
    CornerGearVectorEnv,
    CornerVectorEnv,
    CourseVectorEnv,
    DrivingVectorEnv,
    LaneChangeVectorEnv,
)

__all__ = [
    "CornerEnv",
    "CornerGearEnv",
    "CornerGearVectorEnv",
    "CornerVectorEnv",
    "DrivingEnv",
    "DrivingVectorEnv",
    "CourseEnv",
    "CourseVectorEnv",
    "LaneChangeEnv",
    "LaneChangeVectorEnv",
]
