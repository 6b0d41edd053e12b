"""Callbacks: the task's statistics in the SB3 logger and as short progress lines, and
stopping on request.

:class:`TaskStats` reads the episode-end infos (``infos[i]["episode"]`` from
``VecMonitor``, with the step info at done) of every episode that ends during a
rollout, and records at the rollout's end, under ``task/``: ``episodes``,
``success_rate``, ``loc_rate`` and ``loc_<kind>`` (every kind of
:data:`tracked_env.task.loss_of_control.LOC_KINDS`), ``strike_rate`` (cone strikes),
``timeout_rate`` (the four rates sum to 1), ``mean_speed`` [m/s] (the info's, else
``progress / sim_time``) and ``ep_<term>`` (the mean per-episode sum of every
``reward_*`` term the infos carry). SB3's own ``rollout/success_rate`` is dropped
(another window over the same rate). With ``line_every=N`` it also prints one line
over the episodes of every ``N`` rollouts. These are statistics of the *stochastic*
training policy; what each key means and how far they differ from the deterministic
policy's: docs/training.md."""

from __future__ import annotations

import math
from collections import Counter, defaultdict
from collections.abc import Callable

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from tracked_env.task.loss_of_control import LOC_KINDS

REWARD_PREFIX = "reward_"
#: progress lines a run prints when no interval is given
LINES_PER_RUN = 10


def episode_mean_speed(info: dict) -> float:
    """[m/s] the episode's mean speed from its step info at done (NaN if unknown)."""
    if "mean_speed" in info:
        return float(info["mean_speed"])
    t = float(info.get("sim_time", 0.0))
    return float(info["progress"]) / t if t > 0 and "progress" in info else math.nan


def line_interval(total_rollouts: int, lines: int = LINES_PER_RUN) -> int:
    """Rollouts between two progress lines: about ``lines`` lines over the run."""
    return max(1, round(total_rollouts / lines))


class Tally:
    """The episodes ended in a window of training: how they ended, their speeds,
    returns and reward-term sums."""

    def __init__(self):
        self.ended = 0
        self.successes = 0
        self.strikes = 0
        self.kinds: Counter[str] = Counter()
        self.speeds: list[float] = []
        self.returns: list[float] = []
        self.term_sums: dict[str, list[float]] = defaultdict(list)

    def add(self, info: dict, terms: dict[str, float]) -> None:
        self.ended += 1
        self.successes += bool(info.get("is_success", False))
        kind = info.get("loss_of_control")
        if kind is not None:
            self.kinds[str(kind)] += 1
        elif info.get("failure") == "cone_strike":  # a loss of control first on a tie
            self.strikes += 1
        speed = episode_mean_speed(info)
        if math.isfinite(speed):
            self.speeds.append(speed)
        self.returns.append(float(info["episode"]["r"]))
        for name, value in terms.items():
            self.term_sums[name].append(value)

    @property
    def losses(self) -> int:
        return sum(self.kinds.values())

    @property
    def timeouts(self) -> int:
        """Neither a success, a loss of control nor a cone strike at the episode's last
        step: an episode ends only by reaching the end (a success unless control was
        lost or a cone struck), by a failure, or by the time limit."""
        return self.ended - self.successes - self.losses - self.strikes


class TaskStats(BaseCallback):
    """Success, loss-of-control, cone-strike, time-out and speed of the episodes ended in each
    rollout (logged under ``task/``); with ``line_every``, a line every that many
    rollouts, written by ``write`` (default ``print``) out of ``total`` steps."""

    def __init__(
        self,
        line_every: int | None = None,
        total: int | None = None,
        write: Callable[[str], None] = print,
        verbose: int = 0,
    ):
        super().__init__(verbose)
        self.line_every, self.total, self.write = line_every, total, write
        self._terms: np.ndarray | None = None  # (n_envs, n_terms) running sums
        self._names: list[str] = []
        self.rollout = Tally()
        self.lines = Tally()
        self._rollouts = 0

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
            terms = {name: float(self._terms[i, j]) for j, name in enumerate(self._names)}
            self.rollout.add(info, terms)
            self.lines.add(info, terms)
            self._terms[i] = 0.0
        return True

    def _on_rollout_end(self) -> None:
        t = self.rollout
        if t.ended:
            n = t.ended
            self.logger.record("task/episodes", n)
            self.logger.record("task/success_rate", t.successes / n)
            self.logger.record("task/loc_rate", t.losses / n)
            self.logger.record("task/strike_rate", t.strikes / n)
            self.logger.record("task/timeout_rate", t.timeouts / n)
            for kind in sorted(set(LOC_KINDS) | set(t.kinds)):
                self.logger.record(f"task/loc_{kind}", t.kinds.get(kind, 0) / n)
            if t.speeds:
                self.logger.record("task/mean_speed", float(np.mean(t.speeds)))
            for name, sums in t.term_sums.items():
                self.logger.record(f"task/ep_{name[len(REWARD_PREFIX) :]}", float(np.mean(sums)))
        self.rollout = Tally()
        buffer = getattr(self.model, "ep_success_buffer", None)
        if buffer is not None:
            buffer.clear()  # SB3's rollout/success_rate: see the module docstring
        self._rollouts += 1
        if self.line_every and self._rollouts % self.line_every == 0:
            self.write(self.progress_line())
            self.lines = Tally()

    def progress_line(self) -> str:
        """The steps so far and how the episodes since the last line ended."""
        steps = f"{self.num_timesteps:,}" + (f"/{self.total:,}" if self.total else "")
        t = self.lines
        if not t.ended:
            return f"{steps} steps: no episode ended"
        n = t.ended
        speed = f", {np.mean(t.speeds):.2f} m/s" if t.speeds else ""
        return (
            f"{steps} steps, {n:,} episodes: success {t.successes / n:.3f}, "
            f"loss of control {t.losses / n:.3f}, cone strike {t.strikes / n:.3f}, "
            f"time-out {t.timeouts / n:.3f}{speed}, "
            f"return {np.mean(t.returns):.1f}"
        )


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
