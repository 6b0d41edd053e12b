"""The pace-relative action of a learned driver on ``CVRT-Corner-v0`` in SB3's form.

The map and its Gymnasium wrappers live in :mod:`tracked_env.wrappers` (any library can
stack them); this module adds what SB3 needs and the names hyperparameter files use:

- :class:`VecPaceResidual`: the map on an SB3 ``VecEnv`` of the native batch (what
  ``python -m train.ppo`` trains with), reading the pace from the raw observation;
- :data:`WRAPPERS`: the ``env_wrapper`` values that select the map in a hyperparameter
  file or a run's ``config.yml`` (the RL Zoo imports the class the value names);
  :class:`PaceResidual` is the older name of
  :class:`tracked_env.wrappers.PaceRelativeAction`, kept for the runs that recorded it.
"""

from __future__ import annotations

from stable_baselines3.common.vec_env import VecEnvWrapper

from tracked_env.wrappers import PaceAction, PaceRelativeAction

from .base import env_config

#: the ``env_wrapper`` value of the shipped hyperparameters
WRAPPER = "tracked_env.wrappers.PaceRelativeAction"
#: every ``env_wrapper`` value that selects the pace-relative action (the first is current)
WRAPPERS = (WRAPPER, "agents.pace_action.PaceResidual")

PaceResidual = PaceRelativeAction


class VecPaceResidual(VecEnvWrapper):
    """Batch form over an SB3 VecEnv of raw (un-normalised) observations."""

    def __init__(self, venv):
        super().__init__(venv)
        self.pace = PaceAction.of(env_config(venv))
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
