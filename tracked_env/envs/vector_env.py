"""Native Gymnasium vector env: N vehicles advanced by one kernel call per step.

Autoreset is same-step (``AutoresetMode.SAME_STEP``): an env that terminates or
truncates is reset within the same ``step``; the observation returned is the new
episode's first, the last one is in ``info["final_obs"]`` and its info in
``info["final_info"]``, each with its ``_key`` mask, exactly as Gymnasium's
``SyncVectorEnv(..., autoreset_mode=SAME_STEP)`` over N single envs gives them.
The time limit (``max_episode_steps``) is applied here.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..actions import action_space, check_actions
from ..config import make_config, parse_options
from ..task import CornerTask


def _with_masks(info: dict[str, np.ndarray], mask: np.ndarray) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for k, v in info.items():
        out[k] = v
        out[f"_{k}"] = mask.copy()
    return out


class CornerVectorEnv(VectorEnv):
    """``num_envs`` vehicles of ``CVRT-Corner-v0`` (or the gear variant) in one batch."""

    metadata = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.SAME_STEP}
    action_mode = "tracks"

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int | None = None,
        render_mode: str | None = None,
        **kwargs: Any,
    ):
        if not (isinstance(num_envs, (int, np.integer)) and num_envs >= 1):
            raise ValueError(f"num_envs must be an int >= 1, got {num_envs!r}")
        if max_episode_steps is not None and not (
            isinstance(max_episode_steps, (int, np.integer)) and max_episode_steps >= 1
        ):
            raise ValueError(
                f"max_episode_steps must be None or an int >= 1, got {max_episode_steps!r}"
            )
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.num_envs = int(num_envs)
        self.max_episode_steps = max_episode_steps
        self.render_mode = render_mode
        self.cfg = make_config(self.action_mode, **kwargs)
        self.task = CornerTask(self.cfg, self.num_envs)
        self.single_action_space = action_space(self.cfg)
        self.single_observation_space = spaces.Box(
            -np.inf, np.inf, shape=(self.task.obs_dim,), dtype=np.float32
        )
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.cfg.control_dt)}
        self.rngs = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self.elapsed = np.zeros(self.num_envs, dtype=np.int64)
        self._paths: list[list[tuple[float, float]]] = [[] for _ in range(self.num_envs)]
        self._renderer = None

    def _seed(self, seed: int | list[int | None] | None) -> None:
        if seed is None:
            return
        if isinstance(seed, (int, np.integer)):
            seeds: list[int | None] = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed list must have {self.num_envs} entries, got {len(seeds)}")
        for i, s in enumerate(seeds):
            if s is not None:
                self.rngs[i] = seeding.np_random(s)[0]

    def _reset_one(self, i: int, opts) -> None:
        self.task.reset_vehicle(i, self.rngs[i], opts)
        self.elapsed[i] = 0
        self._paths[i] = [(self.task.batch.states[i, 0], self.task.batch.states[i, 1])]

    def reset(self, *, seed=None, options: dict | None = None):
        """Reset every env; ``seed`` int s seeds env i with s + i (as SyncVectorEnv)."""
        return self.reset_each(seed, [options] * self.num_envs)

    def reset_each(self, seed, options: list[dict | None]):
        """Reset every env, env i with its own ``options[i]`` (the SB3 adapter's route)."""
        if len(options) != self.num_envs:
            raise ValueError(f"options list must have {self.num_envs} entries, got {len(options)}")
        self._seed(seed)
        parsed = [parse_options(o, self.cfg) for o in options]  # check all before resetting
        for i, opts in enumerate(parsed):
            self._reset_one(i, opts)
        info = self.task.info()
        return self.task.observe(), _with_masks(info, np.ones(self.num_envs, dtype=bool))

    @property
    def episodes(self) -> list[dict]:
        """Each env's current episode conditions: course geometry and friction scenario."""
        return [self.task.episode(i) for i in range(self.num_envs)]

    def step(self, actions):
        a = check_actions(actions, self.cfg, self.num_envs, single=False)
        obs, reward, terminated = self.task.step(a)
        self.elapsed += 1
        if self.max_episode_steps is None:
            truncated = np.zeros(self.num_envs, dtype=bool)
        else:
            # as gymnasium's TimeLimit: truncated at the limit even if it also terminated
            truncated = self.elapsed >= self.max_episode_steps
        info = self.task.info()
        all_envs = np.ones(self.num_envs, dtype=bool)
        done = terminated | truncated
        if self.render_mode is not None:
            for i in range(self.num_envs):
                self._paths[i].append((info["x"][i], info["y"][i]))
        if not done.any():
            return obs, reward, terminated, truncated, _with_masks(info, all_envs)
        final_obs = np.full(self.num_envs, None, dtype=object)
        for i in np.flatnonzero(done):
            final_obs[i] = obs[i]
        final_info = _with_masks({k: v.copy() for k, v in info.items()}, done)
        opts = parse_options(None, self.cfg)
        for i in np.flatnonzero(done):
            self._reset_one(int(i), opts)
        obs = obs.copy()
        obs[done] = self.task.observe(done)
        out = _with_masks(self.task.info(), all_envs)
        out["final_obs"], out["_final_obs"] = final_obs, done.copy()
        out["final_info"], out["_final_info"] = final_info, done.copy()
        return obs, reward, terminated, truncated, out

    def render(self):
        """A tuple of ``num_envs`` top-down frames (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            return None
        from ..rendering import Renderer

        if self._renderer is None:
            self._renderer = Renderer()
        return tuple(
            self._renderer.frame(self.task, i, np.asarray(self._paths[i]))
            for i in range(self.num_envs)
        )


class CornerGearVectorEnv(CornerVectorEnv):
    """``num_envs`` vehicles of ``CVRT-CornerGear-v0`` in one batch."""

    action_mode = "gear"
