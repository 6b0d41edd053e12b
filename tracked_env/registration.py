"""Registration of the env ids with Gymnasium (idempotent: safe to call twice)."""

from __future__ import annotations

import gymnasium as gym

#: Steps before truncation: 60 s at the default control_dt of 0.1 s.
MAX_EPISODE_STEPS = 600

ENV_IDS = {
    "CVRT-Corner-v0": ("CornerEnv", "CornerVectorEnv"),
    "CVRT-CornerGear-v0": ("CornerGearEnv", "CornerGearVectorEnv"),
    "CVRT-Course-v0": ("CourseEnv", "CourseVectorEnv"),
    "CVRT-LaneChange-v0": ("LaneChangeEnv", "LaneChangeVectorEnv"),
}


def register_envs() -> None:
    for env_id, (single, vector) in ENV_IDS.items():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point=f"tracked_env.envs:{single}",
            vector_entry_point=f"tracked_env.envs:{vector}",
            max_episode_steps=MAX_EPISODE_STEPS,
        )
