"""How a step ends an episode: success, the one-off loss-of-control penalty, termination.

What counts as a loss of control is :func:`tracked_env.events.loss_of_control`; this
module decides what follows from it. Vectorised over the batch.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .. import course as C
from ..config import EnvConfig


class Outcome(NamedTuple):
    """The consequences of one control step, each (N,)."""

    first_loss: np.ndarray  # bool: the episode's first loss of control (penalised once)
    had_loss: np.ndarray  # bool: control lost at this or an earlier step of the episode
    is_success: np.ndarray  # bool: reached the end, never out of control, no cone struck
    terminated: np.ndarray  # bool: the episode ends here
    strike: np.ndarray  # bool: a cone struck at this step
    first_strike: np.ndarray  # bool: the episode's first cone strike (penalised once)
    had_strike: np.ndarray  # bool: a cone struck at this or an earlier step


def judge_step(
    loss_of_control: np.ndarray,
    had_loss: np.ndarray,
    progress: np.ndarray,
    courses: np.ndarray,
    cfg: EnvConfig,
    strike: np.ndarray | None = None,
    had_strike: np.ndarray | None = None,
) -> Outcome:
    """The step's outcome.

    Args:
        loss_of_control: (N,) object, the step's kind (or None), from
            :func:`~tracked_env.events.loss_of_control`.
        had_loss: (N,) bool, control lost earlier in the episode.
        progress: (N,) [m] along the centreline after the step.
        courses: (N, NCOURSE) the course rows (their length is the finish).
        cfg: ``events.terminate_on_loss_of_control`` and the course kind.
        strike: (N,) bool, a cone struck at this step (None: a course without gates).
        had_strike: (N,) bool, a cone struck earlier in the episode.

    An episode terminates on a loss of control (unless ``terminate_on_loss_of_control``
    is off; a ``"numerical"`` failure always ends it: its state cannot go on), on a cone
    strike (unless ``terminate_on_cone_strike`` is off) and on reaching the end of the
    course (never on open ground). Success is reaching the end with neither.
    """
    lost = loss_of_control != None  # noqa: E711 (object array of str/None)
    first_loss = lost & ~had_loss
    had_loss = had_loss | lost
    n = lost.shape[0]
    strike = np.zeros(n, dtype=bool) if strike is None else strike
    had_strike = np.zeros(n, dtype=bool) if had_strike is None else had_strike
    first_strike = strike & ~had_strike
    had_strike = had_strike | strike
    reached_end = (progress >= C.course_length(courses)) & (cfg.course.kind != "open")
    finished = reached_end & ~had_loss & ~had_strike
    stop_on_loss = lost & cfg.events.terminate_on_loss_of_control
    stop_on_strike = strike & cfg.events.terminate_on_cone_strike
    terminated = stop_on_loss | (loss_of_control == "numerical") | reached_end | stop_on_strike
    return Outcome(first_loss, had_loss, finished, terminated, strike, first_strike, had_strike)
