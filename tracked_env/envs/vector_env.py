"""Native Gymnasium vector env: N vehicles advanced by one kernel call per step.

Gymnasium's three autoreset modes, chosen by the constructor kwarg ``autoreset_mode``
(an :class:`~gymnasium.vector.AutoresetMode` or its value; through
``gymnasium.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point",
autoreset_mode=...)``) and shown in ``metadata["autoreset_mode"]``: ``SAME_STEP`` (the
default; the last observation and info in ``info["final_obs"]`` and
``info["final_info"]``, each with its ``_key`` mask), ``NEXT_STEP`` (the next ``step``
ignores the ended env's action and resets it, reward 0) and ``DISABLED`` (reset the
envs you choose with ``reset(options={"reset_mask": mask})`` or
:meth:`DrivingVectorEnv.reset_each`; stepping an ended episode raises ``ResetNeeded``).
The results equal ``gymnasium.vector.SyncVectorEnv(..., autoreset_mode=...)`` over N
single envs; the time limit (``max_episode_steps``) is applied here. All the vehicles
that reset in a step start in one batched call, each drawing from its own env's
generator. Each mode in full: docs/environments.md, "Vectorisation and Stable-Baselines3"."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.error import ResetNeeded
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..config import EpisodeOptions, make_config, parse_options
from ..task import DrivingTask
from ..task.actions import action_space, check_actions
from .common import (
    COURSE_KWARGS,
    LANE_CHANGE_KWARGS,
    RENDER_MODES,
    check_render_mode,
    observation_space,
    with_defaults,
)

AUTORESET_MODES = (AutoresetMode.SAME_STEP, AutoresetMode.NEXT_STEP, AutoresetMode.DISABLED)


def _with_masks(info: dict[str, np.ndarray], mask: np.ndarray) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for k, v in info.items():
        out[k] = v
        out[f"_{k}"] = mask.copy()
    return out


def _autoreset_mode(mode: AutoresetMode | str) -> AutoresetMode:
    for m in AUTORESET_MODES:
        if mode == m or mode == m.value:
            return m
    valid = [m.value for m in AUTORESET_MODES]
    raise ValueError(f"autoreset_mode must be an AutoresetMode or one of {valid}, got {mode!r}")


class DrivingVectorEnv(VectorEnv):
    """``num_envs`` vehicles of any of the env ids in one batch.

    Args:
        num_envs: N, the number of vehicles.
        max_episode_steps: the time limit in steps (None: none; ``make_vec`` passes
            the registered 600).
        render_mode: None or ``"rgb_array"`` (a tuple of N frames).
        autoreset_mode: ``AutoresetMode.SAME_STEP`` (default), ``NEXT_STEP`` or
            ``DISABLED``, or their values ``"SameStep"`` / ``"NextStep"`` /
            ``"Disabled"`` (see the module docstring).
        **kwargs: the single env's constructor kwargs.
    """

    metadata = {"render_modes": RENDER_MODES, "autoreset_mode": AutoresetMode.SAME_STEP}
    action_mode = "tracks"
    course_defaults: dict = {}  # the env id's own kwargs, under the user's

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int | None = None,
        render_mode: str | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.SAME_STEP,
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
        check_render_mode(render_mode)
        self.autoreset_mode = _autoreset_mode(autoreset_mode)
        self.num_envs = int(num_envs)
        self.max_episode_steps = max_episode_steps
        self.render_mode = render_mode
        self.cfg = make_config(self.action_mode, **with_defaults(self, kwargs))
        self.task = DrivingTask(self.cfg, self.num_envs)
        self.single_action_space = action_space(self.cfg)
        self.single_observation_space = observation_space(self.task.obs_dim)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.metadata = {
            **self.metadata,
            "render_fps": round(1.0 / self.cfg.control_dt),
            "autoreset_mode": self.autoreset_mode,
        }
        self.rngs = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self.elapsed = np.zeros(self.num_envs, dtype=np.int64)
        # envs whose episode ended: NEXT_STEP resets them next step, DISABLED refuses
        # to step until they are reset
        self._pending = np.zeros(self.num_envs, dtype=bool)
        self._started = False
        self._paths: list[list[tuple[float, float]]] = [[] for _ in range(self.num_envs)]
        self._renderer = None

    def _seed(self, seed: int | list[int | None] | None, mask: np.ndarray | None = None) -> None:
        """New generators for the envs of ``mask`` (default all) that get a seed."""
        if seed is None:
            return
        if isinstance(seed, (int, np.integer)):
            seeds: list[int | None] = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed list must have {self.num_envs} entries, got {len(seeds)}")
        for i, s in enumerate(seeds):
            if s is not None and (mask is None or mask[i]):
                self.rngs[i] = seeding.np_random(s)[0]

    def _start(self, idx: np.ndarray, opts: list[EpisodeOptions]) -> None:
        """New episodes for envs ``idx``, in one batched reset of the task."""
        self.task.reset(idx, [self.rngs[i] for i in idx], opts)
        self.elapsed[idx] = 0
        states = self.task.batch.states
        for i in idx:
            self._paths[i] = [(states[i, 0], states[i, 1])]

    def reset(self, *, seed=None, options: dict | None = None):
        """Reset every env; ``seed`` int s seeds env i with s + i (as SyncVectorEnv).

        ``options["reset_mask"]`` (a bool array of N, Gymnasium's partial reset)
        resets only those envs; the other options apply to each of them."""
        options = dict(options) if options else {}
        mask = options.pop("reset_mask", None)
        return self.reset_each(seed, [options or None] * self.num_envs, mask=mask)

    def reset_each(self, seed, options: list[dict | None], mask=None):
        """Reset the envs of ``mask`` (default: all), env i with its own ``options[i]``
        and, for a list ``seed``, its own seed (the SB3 adapter's and the evaluation's
        route). Returns every env's observation and info, the others unchanged."""
        if len(options) != self.num_envs:
            raise ValueError(f"options list must have {self.num_envs} entries, got {len(options)}")
        if mask is None:
            mask = np.ones(self.num_envs, dtype=bool)
        mask = np.asarray(mask)
        if mask.shape != (self.num_envs,) or mask.dtype != bool:
            raise ValueError(
                f"reset_mask must be a bool array of shape ({self.num_envs},), got {mask!r}"
            )
        if not mask.all() and not self._started:
            raise ResetNeeded(f"{type(self).__name__}: reset every env once before a partial reset")
        idx = np.flatnonzero(mask)
        parsed = [parse_options(options[i], self.cfg) for i in idx]  # check before resetting
        self._seed(seed, mask)
        self._start(idx, parsed)
        self._pending[idx] = False
        self._started = True
        info = self.task.info()
        return self.task.observe(), _with_masks(info, np.ones(self.num_envs, dtype=bool))

    @property
    def episodes(self) -> list[dict]:
        """Each env's current episode conditions: course geometry and friction scenario."""
        return [self.task.episode(i) for i in range(self.num_envs)]

    def step(self, actions):
        if not self._started:
            raise ResetNeeded(f"{type(self).__name__}: call reset() before step()")
        a = check_actions(actions, self.cfg, self.num_envs, single=False)
        if self.autoreset_mode == AutoresetMode.DISABLED and self._pending.any():
            ended = np.flatnonzero(self._pending).tolist()
            raise ResetNeeded(
                f"{type(self).__name__}: the episodes of envs {ended} have ended and "
                f"autoreset is disabled: reset them first "
                f"(reset(options={{'reset_mask': mask}}) or reset_each(..., mask=mask))"
            )
        obs, reward, terminated = self.task.step(a)
        self.elapsed += 1
        if self.max_episode_steps is None:
            truncated = np.zeros(self.num_envs, dtype=bool)
        else:
            # as gymnasium's TimeLimit: truncated at the limit even if it also terminated
            truncated = self.elapsed >= self.max_episode_steps
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            return self._next_step_autoreset(obs, reward, terminated, truncated)
        if self.autoreset_mode == AutoresetMode.DISABLED:
            self._pending = terminated | truncated
            info = self.task.info()
            self._record_paths(info)
            return (
                obs,
                reward,
                terminated,
                truncated,
                _with_masks(info, np.ones(self.num_envs, bool)),
            )
        return self._same_step_autoreset(obs, reward, terminated, truncated)

    def _same_step_autoreset(self, obs, reward, terminated, truncated):
        info = self.task.info()
        all_envs = np.ones(self.num_envs, dtype=bool)
        done = terminated | truncated
        self._record_paths(info)
        if not done.any():
            return obs, reward, terminated, truncated, _with_masks(info, all_envs)
        idx = np.flatnonzero(done)
        final_obs = np.full(self.num_envs, None, dtype=object)
        for i in idx:
            final_obs[i] = obs[i]
        final_info = _with_masks(info, done)
        self._start(idx, [EpisodeOptions()] * idx.size)
        out = _with_masks(self.task.info(), all_envs)
        out["final_obs"], out["_final_obs"] = final_obs, done.copy()
        out["final_info"], out["_final_info"] = final_info, done.copy()
        return self.task.observe(), reward, terminated, truncated, out

    def _next_step_autoreset(self, obs, reward, terminated, truncated):
        pending = self._pending
        if pending.any():  # these envs ended last step: this step resets them instead
            idx = np.flatnonzero(pending)
            self._start(idx, [EpisodeOptions()] * idx.size)
            obs = self.task.observe()
            reward = np.where(pending, 0.0, reward)
            terminated = terminated & ~pending
            truncated = truncated & ~pending
        info = self.task.info()
        self._record_paths(info, ~pending)
        self._pending = terminated | truncated
        return obs, reward, terminated, truncated, _with_masks(info, np.ones(self.num_envs, bool))

    def _record_paths(self, info: dict, which: np.ndarray | None = None) -> None:
        if self.render_mode is None:
            return
        for i in range(self.num_envs) if which is None else np.flatnonzero(which):
            self._paths[i].append((info["x"][i], info["y"][i]))

    def render(self):
        """A tuple of ``num_envs`` top-down frames (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            return None
        from .rendering import Renderer

        if self._renderer is None:
            self._renderer = Renderer()
        return tuple(
            self._renderer.frame(self.task, i, np.asarray(self._paths[i]))
            for i in range(self.num_envs)
        )


class CornerVectorEnv(DrivingVectorEnv):
    """``num_envs`` vehicles of ``CVRT-Corner-v0`` in one batch."""


class CornerGearVectorEnv(DrivingVectorEnv):
    """``num_envs`` vehicles of ``CVRT-CornerGear-v0`` in one batch."""

    action_mode = "gear"


class CourseVectorEnv(DrivingVectorEnv):
    """``num_envs`` vehicles of ``CVRT-Course-v0`` in one batch."""

    course_defaults = COURSE_KWARGS


class LaneChangeVectorEnv(DrivingVectorEnv):
    """``num_envs`` vehicles of ``CVRT-LaneChange-v0`` in one batch."""

    course_defaults = LANE_CHANGE_KWARGS
