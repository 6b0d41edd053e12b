"""Stable-Baselines3 ``VecEnv`` over the native batch (the only module importing SB3).

``make_vec_env(env_id, n_envs)`` gives SB3 the N vehicles of one
:class:`~tracked_env.envs.CornerVectorEnv`: one kernel call per step, no processes.
SB3's conventions hold: same-step autoreset, ``infos[i]["terminal_observation"]``,
``infos[i]["TimeLimit.truncated"]``, the reset info in ``reset_infos``; seeds from
``seed()`` and options from ``set_options()`` are used at the next ``reset()`` only.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv, VecMonitor

from .envs.common import info_rows
from .envs.vector_env import CornerVectorEnv


class CornerSB3VecEnv(VecEnv):
    """SB3 ``VecEnv`` adapter around a native vector env (no physics here)."""

    def __init__(self, venv: CornerVectorEnv):
        if venv.autoreset_mode != AutoresetMode.SAME_STEP:  # SB3's VecEnv convention
            raise ValueError(
                f"the SB3 adapter needs a same-step autoreset vector env, got {venv.autoreset_mode}"
            )
        self.venv = venv
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)
        self.render_mode = venv.render_mode
        self._actions: np.ndarray | None = None

    def reset(self):
        obs, info = self.venv.reset_each(self._seeds, [o or None for o in self._options])
        self.reset_infos = info_rows(info, range(self.num_envs))
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self):
        obs, reward, terminated, truncated, info = self.venv.step(self._actions)
        done = terminated | truncated
        infos = info_rows(info, range(self.num_envs))
        if done.any():
            final = info["final_info"]
            for i in np.flatnonzero(done):
                self.reset_infos[i] = infos[i]
                row = info_rows(final, [i])[0]
                row["terminal_observation"] = info["final_obs"][i]
                row["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                infos[i] = row
        for i in np.flatnonzero(~done):
            infos[i]["TimeLimit.truncated"] = False
        return obs, reward.astype(np.float32), done, infos

    def close(self) -> None:
        self.venv.close()

    def get_images(self):
        frames = self.venv.render()
        return list(frames) if frames is not None else [None] * self.num_envs

    # The batch is one object; what SB3 asks of "each env" is answered per index.
    def _attr_of(self, attr_name: str, i: int) -> Any:
        if attr_name in ("observation_space", "action_space"):
            return getattr(self.venv, f"single_{attr_name}")
        if attr_name == "episode":
            return self.venv.task.episode(i)
        return getattr(self.venv, attr_name)

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        return [self._attr_of(attr_name, i) for i in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        """Sets the attribute on the batch: it is one object, so for every env at once."""
        setattr(self.venv, attr_name, value)

    def env_method(
        self, method_name: str, *method_args, indices=None, **method_kwargs
    ) -> list[Any]:
        """``render`` gives each env's own frame; other methods are the batch's, called once."""
        idx = list(self._get_indices(indices))
        if method_name == "render":
            frames = self.venv.render()
            return [None if frames is None else frames[i] for i in idx]
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result for _ in idx]

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices=None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]


def make_vec_env(
    env_id: str,
    n_envs: int = 1,
    seed: int | None = None,
    monitor: bool = True,
    **env_kwargs: Any,
) -> VecEnv:
    """An SB3 ``VecEnv`` of ``n_envs`` vehicles of ``env_id`` in one native batch.

    ``seed``: env i is seeded with seed + i at the first reset. ``monitor``: wrap in
    ``VecMonitor`` (episode return/length, ``is_success`` and ``loss_of_control``
    recorded), as SB3's own ``make_vec_env`` does with ``Monitor``.
    """
    import tracked_env  # noqa: F401  (registers the ids)

    venv = gym.make_vec(
        env_id, num_envs=n_envs, vectorization_mode="vector_entry_point", **env_kwargs
    )
    vec: VecEnv = CornerSB3VecEnv(venv.unwrapped if hasattr(venv, "unwrapped") else venv)
    if seed is not None:
        vec.seed(seed)
    if monitor:
        vec = VecMonitor(vec, info_keywords=("is_success", "loss_of_control"))
    return vec
