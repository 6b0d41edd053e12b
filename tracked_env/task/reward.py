"""What a step is worth: the reward's terms, each reported in ``info``.

Per control step of ``dt`` seconds (weights from :class:`~tracked_env.config.RewardConfig`),
with ``ds`` the metres gained along the centreline, ``v_t`` the demanded pace and ``L``
the course length:

- ``reward_pace`` = ``-w_t * (1 - min(ds, v_t dt) / (v_t dt)) * dt``: the time lost
  against the pace, per second (zero at or above it, ``-w_t dt`` standing still);
- ``reward_progress`` = ``w_p * min(ds, v_t dt) / v_t``: progress in seconds of the
  pace (a whole course is worth ``w_p L / v_t`` however fast it is driven; metres
  beyond the pace earn nothing, reversing loses what it undoes);
- ``reward_overspeed`` = ``-w_o * max(0, ds / (v_t dt) - 1) * dt``: driving faster than
  the pace asks, per second and per unit of excess (1.5 times the pace for a second
  costs ``w_o / 2``): the pace is the one a study asks about, not a minimum;
- ``reward_lateral`` = ``-w_l * (e / half width)^2 * dt``: off-centre, per second
  (zero on open ground, which has no centreline);
- ``reward_loss_of_control`` = ``-w_c`` on the episode's first loss of control only;
- ``reward_finish`` = ``+w_f`` on reaching the end without ever losing control;
- ``reward_late`` = ``-min(w_late * max(0, t - L / v_t), w_f)`` on that same step:
  every second behind the pace at the finish, up to the whole bonus;
- ``reward_cone_strike`` = ``-w_s`` on the episode's first cone strike (courses with
  gates; the finish is forfeit too, as after a loss of control).

The reward is their sum, in that order. There is no cost per step of living, so
ending an episode early is never a way out. The trade-off, with the defaults (w_p 1,
w_f 45, w_late 3/s, w_c 20): finishing at the pace scores ``L / v_t + 45``; every
second behind it costs 3, so a corner taken slower costs time; finishing however late
scores at least ``L / v_t`` (the charge stops at the bonus), at least what stopping
short of the end scores, so stopping is never better than finishing; a loss of
control forfeits the finish and costs 20 more, worse than any slowness and worse than
stopping.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..config import EnvConfig

#: The ``info`` names of the terms, in the order they are summed.
REWARD_TERMS = (
    "reward_pace",
    "reward_progress",
    "reward_overspeed",
    "reward_lateral",
    "reward_loss_of_control",
    "reward_finish",
    "reward_late",
    "reward_cone_strike",
)


class RewardTerms(NamedTuple):
    """One step's reward terms, each (N,)."""

    pace: np.ndarray
    progress: np.ndarray
    overspeed: np.ndarray
    lateral: np.ndarray
    loss_of_control: np.ndarray
    finish: np.ndarray
    late: np.ndarray
    cone_strike: np.ndarray

    @classmethod
    def zeros(cls, n: int) -> RewardTerms:
        return cls(*(np.zeros(n) for _ in cls._fields))

    def total(self) -> np.ndarray:
        """The reward (N,): the terms summed in :data:`REWARD_TERMS` order."""
        return sum(self)

    def as_info(self) -> dict[str, np.ndarray]:
        """The terms under their ``info`` names (copies)."""
        return {k: v.copy() for k, v in zip(REWARD_TERMS, self, strict=True)}


def reward_terms(
    progress_gain: np.ndarray,
    target_speed: np.ndarray,
    lateral_error: np.ndarray,
    first_loss: np.ndarray,
    finished: np.ndarray,
    late_s: np.ndarray,
    cfg: EnvConfig,
    first_strike: np.ndarray | None = None,
) -> RewardTerms:
    """The step's reward terms of every vehicle.

    Args:
        progress_gain: (N,) [m] progress along the centreline made in the step.
        target_speed: (N,) [m/s] the demanded pace.
        lateral_error: (N,) [m] distance left of the centreline after the step.
        first_loss: (N,) bool: the episode's first loss of control happened this step.
        finished: (N,) bool: reached the end this step, never out of control.
        late_s: (N,) [s] time behind the pace: elapsed time less ``L / v_t`` (charged
            only where ``finished``).
        cfg: the weights (``cfg.reward``), the road width and ``control_dt``.
        first_strike: (N,) bool: the episode's first cone strike happened this step
            (None: none can, the course has no gates).
    """
    rw = cfg.reward
    n = progress_gain.shape[0]
    if cfg.course.kind == "open":
        lateral = np.zeros(progress_gain.shape[0])
    else:
        half_w = 0.5 * cfg.course.road_width
        lateral = -rw.lateral * (lateral_error / half_w) ** 2 * cfg.control_dt
    at_pace = target_speed * cfg.control_dt  # [m] the progress the pace asks for in a step
    kept = np.minimum(progress_gain, at_pace) / at_pace  # share of the pace kept, <= 1
    return RewardTerms(
        pace=-rw.pace * (1.0 - kept) * cfg.control_dt,
        progress=rw.progress * np.minimum(progress_gain, at_pace) / target_speed,
        overspeed=-rw.overspeed * np.maximum(progress_gain / at_pace - 1.0, 0.0) * cfg.control_dt,
        lateral=lateral,
        loss_of_control=-rw.loss_of_control * first_loss,
        finish=rw.finish * finished,
        # capped at the bonus: however late, finishing never scores below stopping
        late=-np.minimum(rw.late * np.maximum(late_s, 0.0), rw.finish) * finished,
        cone_strike=np.zeros(n) if first_strike is None else -rw.cone_strike * first_strike,
    )
