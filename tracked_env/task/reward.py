"""What a step is worth: the reward's terms, each reported in ``info``.

Per control step of ``dt`` seconds (weights from :class:`~tracked_env.config.RewardConfig`),
with ``ds`` the metres gained along the centreline and ``v_t`` the demanded pace:

- ``reward_pace`` = ``-w_t * (1 - min(ds, v_t dt) / (v_t dt)) * dt``: the time lost
  against the pace, per second: zero at or above the pace, ``-w_t dt`` standing
  still, more going backwards. Going faster than the pace earns nothing;
- ``reward_progress`` = ``w_p * ds``: optional shaping per metre (default 0);
- ``reward_lateral`` = ``-w_l * (e / half width)^2 * dt``: off-centre, per second
  (zero on open ground, which has no centreline);
- ``reward_loss_of_control`` = ``-w_c`` on the episode's first loss of control only;
- ``reward_finish`` = ``+w_f`` on reaching the end without ever losing control.

The reward is their sum, in that order. The trade-off, with the defaults (w_t 1/s,
w_c 60, w_f 10) and the 60 s time limit: an episode at the pace scores about
``w_f``; every second lost to the pace costs 1, so a corner taken slower costs
time; standing still until the time limit scores -60, less than finishing at any
pace within the limit (at least ``w_f - 60 + L / v_t``, L the course length); a loss
of control scores at most ``-w_c = -60`` plus the time lost before it, less than any
finish. So crawling never beats keeping the pace where it is safe, stopping never
beats finishing, and a loss of control costs more than any slowness.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..config import EnvConfig

#: The ``info`` names of the terms, in the order they are summed.
REWARD_TERMS = (
    "reward_pace",
    "reward_progress",
    "reward_lateral",
    "reward_loss_of_control",
    "reward_finish",
)


class RewardTerms(NamedTuple):
    """One step's reward terms, each (N,)."""

    pace: np.ndarray
    progress: np.ndarray
    lateral: np.ndarray
    loss_of_control: np.ndarray
    finish: np.ndarray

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
    cfg: EnvConfig,
) -> RewardTerms:
    """The step's reward terms of every vehicle.

    Args:
        progress_gain: (N,) [m] progress along the centreline made in the step.
        target_speed: (N,) [m/s] the demanded pace.
        lateral_error: (N,) [m] distance left of the centreline after the step.
        first_loss: (N,) bool: the episode's first loss of control happened this step.
        finished: (N,) bool: reached the end this step, never out of control.
        cfg: the weights (``cfg.reward``), the road width and ``control_dt``.
    """
    rw = cfg.reward
    if cfg.course.kind == "open":
        lateral = np.zeros(progress_gain.shape[0])
    else:
        half_w = 0.5 * cfg.course.road_width
        lateral = -rw.lateral * (lateral_error / half_w) ** 2 * cfg.control_dt
    dt = cfg.control_dt
    at_pace = target_speed * dt  # [m] the progress the pace asks for in a step
    pace = -rw.pace * (1.0 - np.minimum(progress_gain, at_pace) / at_pace) * dt
    return RewardTerms(
        pace=pace,
        progress=rw.progress * progress_gain,
        lateral=lateral,
        loss_of_control=-rw.loss_of_control * first_loss,
        finish=rw.finish * finished,
    )
