"""Stable-Baselines3 ``VecEnv`` over the native batch (the only module importing SB3).

``make_vec_env(env_id, n_envs)`` gives SB3 the N vehicles of one
:class:`~tracked_env.envs.DrivingVectorEnv`: one kernel call per step, no processes.
SB3's conventions hold: same-step autoreset, ``infos[i]["terminal_observation"]``,
``infos[i]["TimeLimit.truncated"]``, the reset info in ``reset_infos``; seeds from
``seed()`` and options from ``set_options()`` are used at the next ``reset()`` only.
``metadata`` gives the env's ``render_fps`` (1 / control_dt) and its one render mode,
``rgb_array``, so ``VecVideoRecorder`` writes videos at the env's own pace.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper, VecMonitor

from ..envs.common import info_rows
from ..envs.vector_env import DrivingVectorEnv
from .pace_relative import PaceRelativeMap, env_config


class DrivingSB3VecEnv(VecEnv):
    """SB3 ``VecEnv`` adapter around a native vector env (no physics here)."""

    def __init__(self, venv: DrivingVectorEnv):
        if venv.autoreset_mode != AutoresetMode.SAME_STEP:  # SB3's VecEnv convention
            raise ValueError(
                f"the SB3 adapter needs a same-step autoreset vector env, got {venv.autoreset_mode}"
            )
        self.venv = venv
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)
        self.render_mode = venv.render_mode
        self.spec = venv.spec  # VecMonitor names the env id in its file's header from it
        # SB3's base advertises "human" beside "rgb_array" (through OpenCV) and no frame
        # rate, so its VecVideoRecorder would write 30 fps: give the native env's own.
        self.metadata = {
            "render_modes": list(venv.metadata["render_modes"]),
            "render_fps": venv.metadata["render_fps"],
        }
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


#: Recorded by ``VecMonitor`` in every episode's entry (and monitor.csv column).
MONITOR_INFO_KEYWORDS = ("is_success", "loss_of_control")


def _refuse(name: str, value: Any, why: str) -> None:
    if value:  # None or empty: SB3's own default, nothing asked
        raise ValueError(f"make_vec_env: {name}={value!r} is not supported: {why}")


def make_vec_env(
    env_id: str,
    n_envs: int = 1,
    seed: int | None = None,
    start_index: int = 0,
    monitor_dir: str | os.PathLike | None = None,
    wrapper_class: Callable[[gym.Env], gym.Env] | None = None,
    env_kwargs: Mapping[str, Any] | None = None,
    vec_env_cls: type | None = None,
    vec_env_kwargs: Mapping[str, Any] | None = None,
    monitor_kwargs: Mapping[str, Any] | None = None,
    wrapper_kwargs: Mapping[str, Any] | None = None,
    *,
    monitor: bool = True,
    **kwargs: Any,
) -> VecEnv:
    """An SB3 ``VecEnv`` of ``n_envs`` vehicles of ``env_id`` in one native batch.

    The arguments are those of SB3's ``stable_baselines3.common.env_util.make_vec_env``,
    in its order, with its meaning where the native batch has one:

    - ``seed``: env i is seeded with seed + i at the first reset (``VecEnv.seed``), and
      the action space with seed + start_index, as SB3 does.
    - ``start_index``: the rank of the first env. As in SB3 it does *not* move the reset
      seeds (SB3 uses the rank only for the action-space seed and the monitor file
      name): for episodes disjoint from another ``make_vec_env``, pass another ``seed``.
    - ``env_kwargs``: the env's constructor kwargs as a dict, as SB3 takes them; the
      same kwargs may also be given directly (``make_vec_env(id, 4, friction=0.3)``),
      a name given both ways is a ``ValueError``.
    - ``monitor_dir``: ``VecMonitor`` writes ``monitor_dir/monitor.csv`` (one file for
      the batch, where SB3 writes one ``<rank>.monitor.csv`` per env; SB3's
      ``load_results(monitor_dir)`` reads either).
    - ``monitor_kwargs``: passed to ``VecMonitor``; ``info_keywords`` are recorded
      beside :data:`MONITOR_INFO_KEYWORDS` (``is_success``, ``loss_of_control``), which
      are always recorded.
    - ``wrapper_class`` / ``wrapper_kwargs``, ``vec_env_cls`` / ``vec_env_kwargs``:
      refused with a ``ValueError`` unless None or empty. The N vehicles are one
      object, so there is no per-env ``gym.Env`` to wrap; and this is its own
      ``VecEnv``, not a ``DummyVecEnv`` / ``SubprocVecEnv`` of env factories (for
      those, use SB3's ``make_vec_env`` over ``gymnasium.make``, which works too).
    - ``monitor`` (ours, keyword only): wrap in ``VecMonitor`` (default), as SB3 always
      wraps each env in ``Monitor``; False for the bare adapter.

    Unlike SB3's, the render mode stays None unless ``render_mode="rgb_array"`` is given.
    """
    import tracked_env  # noqa: F401  (registers the ids)

    _refuse("wrapper_class", wrapper_class, "the native batch has no per-env gym.Env to wrap")
    _refuse("wrapper_kwargs", wrapper_kwargs, "there is no wrapper_class to pass them to")
    _refuse("vec_env_cls", vec_env_cls, "the native batch is its own VecEnv (DrivingSB3VecEnv)")
    _refuse("vec_env_kwargs", vec_env_kwargs, "there is no vec_env_cls to pass them to")
    if not monitor and (monitor_dir is not None or monitor_kwargs):
        raise ValueError(
            "make_vec_env: monitor_dir / monitor_kwargs given with monitor=False; "
            "drop them or keep the VecMonitor (monitor=True)"
        )
    both = sorted(set(env_kwargs or {}) & set(kwargs))
    if both:
        raise ValueError(f"make_vec_env: {both} given both in env_kwargs and as keywords")
    env_kwargs = {**(env_kwargs or {}), **kwargs}

    venv = gym.make_vec(
        env_id, num_envs=n_envs, vectorization_mode="vector_entry_point", **env_kwargs
    )
    vec: VecEnv = DrivingSB3VecEnv(venv.unwrapped if hasattr(venv, "unwrapped") else venv)
    if seed is not None:
        vec.seed(seed)
        vec.action_space.seed(seed + start_index)  # SB3: the first env's, seed + rank
    return _monitored(vec, monitor_dir, monitor_kwargs) if monitor else vec


def _monitored(
    vec: VecEnv, monitor_dir: str | os.PathLike | None, monitor_kwargs: Mapping[str, Any] | None
) -> VecMonitor:
    """``vec`` in a ``VecMonitor`` recording :data:`MONITOR_INFO_KEYWORDS` and any
    ``info_keywords`` asked, writing ``monitor_dir/monitor.csv`` if a folder is given."""
    kw = dict(monitor_kwargs or {})
    extra = tuple(k for k in kw.pop("info_keywords", ()) if k not in MONITOR_INFO_KEYWORDS)
    filename = kw.pop("filename", None)
    if monitor_dir is not None:
        if filename is not None:
            raise ValueError(
                "make_vec_env: monitor_dir and monitor_kwargs['filename'] both name the "
                "monitor file; give one"
            )
        os.makedirs(monitor_dir, exist_ok=True)
        filename = os.path.join(os.fspath(monitor_dir), "monitor.csv")
    mon = VecMonitor(vec, filename=filename, info_keywords=MONITOR_INFO_KEYWORDS + extra, **kw)
    mon.metadata = vec.metadata  # SB3's wrapper base would advertise "human" again
    return mon


class VecPaceRelativeAction(VecEnvWrapper):
    """The pace-relative action (:class:`PaceRelativeMap`) on an SB3 ``VecEnv`` of raw
    (un-normalised) observations: what ``python -m train.ppo`` trains with."""

    def __init__(self, venv):
        super().__init__(venv)
        self.pace = PaceRelativeMap.of(env_config(venv))
        self._obs = None

    def reset(self):
        self._obs = self.venv.reset()
        return self._obs

    def step_async(self, actions):
        self.venv.step_async(self.pace.env_action(actions, self._obs))

    def step_wait(self):
        obs, reward, done, infos = self.venv.step_wait()
        self._obs = obs  # after an autoreset: the new episode's first observation
        return obs, reward, done, infos
