"""Callbacks: the task's statistics in the SB3 logger, and saving on a signal.

:class:`TaskStats` reads the episode-end infos (``infos[i]["episode"]`` from
``VecMonitor``, with the step info at done) of every episode that ends during a
rollout, and records at the rollout's end, under ``task/``:

- ``episodes``: episodes ended during the rollout;
- ``success_rate``: share with ``is_success``;
- ``loc_rate``, ``loc_<kind>``: share that lost control, in total and by kind (every
  kind of :data:`tracked_env.events.LOC_KINDS`, so each curve exists from the start);
- ``mean_speed`` [m/s]: the info's ``mean_speed`` at done where the task provides it,
  else ``progress / sim_time``, averaged over episodes;
- ``ep_<term>``: mean per-episode sum of every ``reward_*`` term the infos carry (the
  task names them; nothing here depends on which exist).

These are statistics of the *stochastic* training policy; the deterministic policy the
final evaluation runs can differ either way (on the shipped models: about the same for
``corner``, much worse for ``gear``, whose sampled steer duty-cycles; see the README).
"""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from tracked_env.events import LOC_KINDS

REWARD_PREFIX = "reward_"


def episode_mean_speed(info: dict) -> float:
    """[m/s] the episode's mean speed from its step info at done (NaN if unknown)."""
    if "mean_speed" in info:
        return float(info["mean_speed"])
    t = float(info.get("sim_time", 0.0))
    return float(info["progress"]) / t if t > 0 and "progress" in info else math.nan


class TaskStats(BaseCallback):
    """Success, loss-of-control and speed of the episodes ended in each rollout."""

    def __init__(self, verbose: int = 0):
        super().__init__(verbose)
        self._terms: np.ndarray | None = None  # (n_envs, n_terms) running sums
        self._names: list[str] = []
        self._reset_window()

    def _reset_window(self) -> None:
        self.ended = 0
        self.successes = 0
        self.kinds: dict[str, int] = defaultdict(int)
        self.speeds: list[float] = []
        self.term_sums: dict[str, list[float]] = defaultdict(list)

    def _on_step(self) -> bool:
        infos = self.locals["infos"]
        dones = self.locals["dones"]
        if self._terms is None:
            self._names = sorted(k for k in infos[0] if k.startswith(REWARD_PREFIX))
            self._terms = np.zeros((len(infos), len(self._names)))
        if self._names:
            self._terms += [[float(info.get(k, 0.0)) for k in self._names] for info in infos]
        for i in np.flatnonzero(dones):
            info = infos[i]
            if "episode" not in info:
                continue
            self.ended += 1
            self.successes += bool(info.get("is_success", False))
            kind = info.get("loss_of_control")
            if kind is not None:
                self.kinds[str(kind)] += 1
            speed = episode_mean_speed(info)
            if math.isfinite(speed):
                self.speeds.append(speed)
            for j, name in enumerate(self._names):
                self.term_sums[name].append(float(self._terms[i, j]))
            self._terms[i] = 0.0
        return True

    def _on_rollout_end(self) -> None:
        if self.ended:
            n = self.ended
            self.logger.record("task/episodes", n)
            self.logger.record("task/success_rate", self.successes / n)
            self.logger.record("task/loc_rate", sum(self.kinds.values()) / n)
            for kind in sorted(set(LOC_KINDS) | set(self.kinds)):
                self.logger.record(f"task/loc_{kind}", self.kinds.get(kind, 0) / n)
            if self.speeds:
                self.logger.record("task/mean_speed", float(np.mean(self.speeds)))
            for name, sums in self.term_sums.items():
                self.logger.record(f"task/ep_{name[len(REWARD_PREFIX) :]}", float(np.mean(sums)))
        self._reset_window()


class StopWhen(BaseCallback):
    """Interrupts training (as Ctrl-C does: the run saves and can be resumed) before the
    first rollout after ``requested()`` returns True, so every rollout counted has been
    trained on; how a run trained as a Ray task is stopped (``train.seeds``)."""

    def __init__(self, requested):
        super().__init__()
        self.requested = requested

    def _on_step(self) -> bool:
        return True

    def _on_rollout_start(self) -> None:
        if self.requested():
            raise KeyboardInterrupt
