"""How a step ends an episode: success, the one-off loss-of-control penalty, termination.

What counts as a loss of control is :func:`tracked_env.task.loss_of_control.loss_of_control`; this
module decides what follows from it. Vectorised over the batch.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numba import njit

from .. import ground as C

if TYPE_CHECKING:  # annotations only: kernels never see the config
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


#: Row of each :class:`Outcome` field in the kernel's (7, N) output.
FIRST_LOSS, HAD_LOSS, IS_SUCCESS, TERMINATED, STRIKE, FIRST_STRIKE, HAD_STRIKE = (
    Outcome._fields.index(f)
    for f in (
        "first_loss", "had_loss", "is_success", "terminated", "strike", "first_strike",
        "had_strike",
    )
)  # fmt: skip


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
            :func:`~tracked_env.task.loss_of_control.loss_of_control`.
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
    n = lost.shape[0]
    stop_on_loss = cfg.events.terminate_on_loss_of_control
    # where every loss of control ends the episode, a numerical one adds nothing
    numerical = lost if stop_on_loss else loss_of_control == "numerical"
    out = np.empty((len(Outcome._fields), n), dtype=np.bool_)
    judge(
        lost, numerical, had_loss, progress, C.course_length(courses),
        cfg.course.kind != "open", stop_on_loss, cfg.events.terminate_on_cone_strike,
        np.zeros(n, dtype=bool) if strike is None else strike,
        np.zeros(n, dtype=bool) if had_strike is None else had_strike, out,
    )  # fmt: skip
    return Outcome(*out)


@njit(cache=True)
def judge(
    lost, numerical, had_loss, progress, length, has_end, stop_on_loss, stop_on_strike,
    strike, had_strike, out,
):  # fmt: skip
    """The rules of :func:`judge_step` for each vehicle b, into ``out`` (7, N), one row
    per :class:`Outcome` field in its order. ``lost`` / ``numerical``: (N,) bool, control
    lost / a numerical failure at this step; ``length`` (N,) [m] the courses' finish;
    ``has_end``: not open ground; ``stop_on_loss`` / ``stop_on_strike``: the events'
    ``terminate_on_*`` switches."""
    for b in range(lost.shape[0]):
        ever_lost = had_loss[b] or lost[b]
        ever_struck = had_strike[b] or strike[b]
        reached_end = has_end and progress[b] >= length[b]
        out[FIRST_LOSS, b] = lost[b] and not had_loss[b]
        out[HAD_LOSS, b] = ever_lost
        out[IS_SUCCESS, b] = reached_end and not ever_lost and not ever_struck
        out[TERMINATED, b] = (
            (lost[b] and stop_on_loss)
            or numerical[b]
            or reached_end
            or (strike[b] and stop_on_strike)
        )
        out[STRIKE, b] = strike[b]
        out[FIRST_STRIKE, b] = strike[b] and not had_strike[b]
        out[HAD_STRIKE, b] = ever_struck
